"""Run a study on Dask: each point is one task that runs its scenario into its own run directory.

The study directory ``DIR`` is itself a run directory (``crease.job``: lock, ``config.toml`` with
``kind = "study"``, ``summary.json`` last) holding ``points/<name>/`` (one ordinary run directory per
point) and ``study.nc`` (``crease.study.dataset``), rewritten as points finish. A point whose run
directory holds its finished run is not submitted again; an unfinished one resumes from its own
checkpoint (its job does that); a failed one is run again by the next run of the study.

The client reads the points' files, so ``DIR`` must be on a filesystem the client and every worker see.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from crease import io
from crease.errors import ConfigError
from crease.job import LOCK, Job, _pid_alive, canonical_config
from crease.study.config import Point, Study, config_class

log = logging.getLogger(__name__)

KIND = "study"
POINTS = "points"
DATASET = "study.nc"
#: the shortest time between two rewrites of study.nc while the points run (s)
DATASET_EVERY_S = 5.0


# --- one point, on a worker ------------------------------------------------------------------------
def _run_furrow(cfg, out, threads):
    from crease.scenarios.furrow.job import run_furrow

    return run_furrow(cfg, out, progress=False, threads=threads).summary


def _run_fold(cfg, out, threads):
    from crease.scenarios.block.job import run_fold

    return run_fold(cfg, out, threads=threads)


def _run_cycle(cfg, out, threads):
    from crease.scenarios.cycle.job import run_cycle

    return run_cycle(cfg, out, threads=threads, progress=lambda text: None)


RUNS: dict[str, Callable] = {"furrow": _run_furrow, "fold": _run_fold, "cycle": _run_cycle}


def one_line(exc: BaseException) -> str:
    """An error as one line: crease's own errors as they are, others with their type."""
    from crease.errors import CreaseError

    text = (str(exc).strip().splitlines() or [""])[0]
    return text if isinstance(exc, CreaseError) else f"{type(exc).__name__}: {text}"


def run_point(scenario: str, config: dict[str, Any], out: str, threads: int) -> dict[str, Any]:
    """Run one point (a Dask task): its record, status ``done`` or ``failed`` with the one-line reason."""
    os.environ.setdefault("MPLBACKEND", "agg")
    # the fits' warnings are in each point's summary (their reasons); on a worker they would only clutter
    # (restored after: a point run in the caller's own process leaves its logging as it was)
    logger = logging.getLogger("crease")
    level = logger.level
    logger.setLevel(logging.ERROR)
    t = time.perf_counter()
    try:
        cfg = config_class(scenario).from_dict(config)
        summary = RUNS[scenario](cfg, out, threads)
        record = {"status": "done", "stop_reason": summary.get("stop_reason")}
    except Exception as exc:  # noqa: BLE001 - any failure of a point is its record, the others go on
        record = {"status": "failed", "reason": one_line(exc)}
    finally:
        logger.setLevel(level)
    return record | {"wall_s": time.perf_counter() - t}


# --- the study, on the client ----------------------------------------------------------------------
@dataclass
class PointState:
    """What the client knows of a point: its status (``done``, ``failed``, ``pending``), the reason of
    a failure, whether it was found finished, its wall time in this run."""

    point: Point
    path: Path
    status: str = "pending"
    reason: str | None = None
    reused: bool = False
    wall_s: float | None = None
    config: dict[str, Any] | None = field(default=None, repr=False)


def point_finished(path: Path, kind: str, config: dict[str, Any]) -> bool:
    """True if ``path`` holds the finished run of ``config`` (what its job would find done)."""
    rd = io.RunDirectory(path)
    if not rd.summary.exists():
        return False
    try:
        return tomllib.loads(rd.config.read_text()) == canonical_config({"kind": kind, **config})
    except (OSError, tomllib.TOMLDecodeError):
        return False


def point_states(study: Study, root: Path) -> list[PointState]:
    """Every point with what its run directory holds: done if finished, failed if its configuration
    breaks a rule between parameters, pending otherwise."""
    states = []
    for p in study.points():
        st = PointState(p, root / POINTS / p.name)
        try:
            st.config = study.point_config(p).to_dict()
        except ConfigError as exc:
            st.status, st.reason = "failed", str(exc)
        else:
            if point_finished(st.path, study.scenario, st.config):
                st.status, st.reused = "done", True
        states.append(st)
    return states


def running_text(path: Path) -> str | None:
    """The progress of a point being written (its lock held by a live process): its last checkpoint
    step; None if no process holds it."""
    try:
        pid, host = (path / LOCK).read_text().split()
    except (OSError, ValueError):
        return None
    import socket

    if host == socket.gethostname() and not _pid_alive(int(pid)):
        return None
    steps = [int(p.name[4:]) for p in (path / io.CHECKPOINT).glob("step*") if p.name[4:].isdigit()]
    if not steps:
        return "starting"
    return f"step {max(steps)}" + _record_text(path / io.CHECKPOINT / f"step{max(steps):06d}" / "record.npz")


#: the load of a step's record shown beside its number (the scenarios' own names)
SHOWN = (("volume_fraction", "V/V0"), ("d", "d/ell"), ("stretch", "lambda"), ("fold_length", "L"))


def _record_text(path: Path) -> str:
    import numpy as np

    try:
        with np.load(path) as rec:
            return "".join(f"  {label} {float(rec[key]):.4g}" for key, label in SHOWN
                           if key in rec.files and rec[key].ndim == 0)
    except Exception:  # noqa: BLE001 - a step being replaced: its number is enough
        return ""


def _write_dataset(study: Study, root: Path, states: list[PointState], cache: dict[str, dict]) -> None:
    from crease.study.dataset import study_dataset

    for st in states:
        if st.status == "done" and st.point.name not in cache:
            cache[st.point.name] = json.loads((st.path / io.SUMMARY).read_text())
    io.write_dataset_atomic(root / DATASET, study_dataset(study, states, cache))


def _cluster(scheduler: str | None, workers: int):
    """A Dask client: on the scheduler at ``scheduler``, or on a LocalCluster of ``workers`` processes
    of one thread each (the nanny gives each one OMP/MKL/OpenBLAS thread)."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as exc:
            raise ConfigError(f"--scheduler: cannot connect to '{scheduler}' ({exc})") from None
    # the scheduler's and workers' lines would run through the progress display; what matters of them
    # (a point that failed, a worker lost) is in the points' records
    logging.getLogger("distributed").setLevel(logging.ERROR)
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


def default_workers() -> int:
    """The cores this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def run_study(study: Study, out: Path | str, *, scheduler: str | None = None, workers: int | None = None,
              force: bool = False, progress: Callable[[list[PointState], dict[str, str]], None] | None = None,
              ) -> dict[str, Any]:
    """Run (or go on with) ``study`` into ``out``; returns the study's summary.

    ``progress(states, running)`` is called as the points go (``running``: name -> its progress)."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ConfigError(f"--workers must be an integer >= 1 (got {workers})")
    if workers is not None and scheduler is not None:
        raise ConfigError("--workers is for the local cluster; the workers of --scheduler are its own")
    root = Path(out)
    t_start = time.perf_counter()
    job = Job(KIND, study.to_dict(), root, force=force)
    stored = job._stored_config()
    if stored is not None and stored != job.config and not force:
        # the job would start an unfinished study of another configuration afresh over its points
        raise ConfigError(f"--out: '{root}' holds another study ({job._differences(stored)}); use --force to "
                          "replace it (its points too), or another --out")
    with job:
        if force:
            shutil.rmtree(root / POINTS, ignore_errors=True)
            (root / DATASET).unlink(missing_ok=True)
        states = point_states(study, root)
        todo = [st for st in states if st.status == "pending"]
        # finished, and nothing to run again (a point failing a rule between parameters fails again)
        if job.status == "done" and not todo:
            log.info("%s holds this finished study (--force reruns it)", root)
            if progress is not None:
                progress(states, {})
            return job.finished_summary() | {"found_finished": True}
        job.run.summary.unlink(missing_ok=True)  # a study whose points failed on their run goes on
        io.write_toml_atomic(job.run.config, job.config)
        cache: dict[str, dict] = {}
        _write_dataset(study, root, states, cache)
        cluster_info = {"scheduler": scheduler or "local", "workers": 0}
        if todo:
            cluster_info = _submit(study, todo, states, root, cache, scheduler,
                                   min(workers or default_workers(), len(todo)), progress)
        elif progress is not None:
            progress(states, {})
        _write_dataset(study, root, states, cache)
        summary = study_summary(study, states, cluster_info, time.perf_counter() - t_start)
        job.finish(summary)
    return summary


def _submit(study, todo, states, root, cache, scheduler, workers, progress) -> dict[str, Any]:
    from distributed import wait

    import uuid

    client, cluster = _cluster(scheduler, workers)
    try:
        # a key of its own per submission: another study on the same scheduler may have the same names
        run = uuid.uuid4().hex[:8]
        futures = {client.submit(run_point, study.scenario, st.config, str(st.path), study.threads,
                                 key=f"crease-point-{st.point.name}-{run}", pure=False): st for st in todo}
        info = {"scheduler": scheduler or "local", "workers": len(client.scheduler_info().get("workers", {}))}
        pending = set(futures)
        written = time.monotonic()
        while pending:
            try:
                done, pending = wait(pending, timeout=0.5, return_when="FIRST_COMPLETED")
            except TimeoutError:
                done = set()
            for fut in done:
                st = futures[fut]
                try:
                    rec = fut.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker (KilledWorker) fails its point only
                    rec = {"status": "failed", "reason": one_line(exc)}
                st.status, st.reason, st.wall_s = rec["status"], rec.get("reason"), rec.get("wall_s")
                if st.status == "failed":
                    log.warning("point %s failed: %s", st.point.name, st.reason)
                else:
                    log.info("point %s: done, %s (%.1f s)", st.point.name, rec.get("stop_reason"), st.wall_s)
            if progress is not None:
                progress(states, {st.point.name: running_text(st.path) or "waiting"
                                  for st in (futures[f] for f in pending)})
            if done and time.monotonic() - written > DATASET_EVERY_S:
                _write_dataset(study, root, states, cache)
                written = time.monotonic()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return info


def study_summary(study: Study, states: list[PointState], cluster: dict, wall_s: float) -> dict[str, Any]:
    """The study's summary.json: counts, the failed points with their reasons, each point's record."""
    count = {s: sum(st.status == s for st in states) for s in ("done", "failed", "pending")}
    return {
        "kind": KIND,
        "scenario": study.scenario,
        "points": len(states),
        "done": count["done"],
        "failed": count["failed"],
        "reused": sum(st.reused for st in states),
        "axes": {k: (len(v) if k == "point" else v) for k, v in study.axes.items()},
        "failures": [{"point": st.point.name, "reason": st.reason} for st in states if st.status == "failed"],
        "by_point": [{"point": st.point.name, "path": st.path.relative_to(st.path.parent.parent).as_posix(),
                      "status": st.status, "reused": st.reused, "wall_s": st.wall_s,
                      **({"reason": st.reason} if st.reason else {})} for st in states],
        "dataset": DATASET,
        "cluster": cluster,
        "timing": {"wall_s": wall_s, "points_wall_s": sum(st.wall_s or 0.0 for st in states)},
        "versions": io.versions(),
    }


# --- crease study --status -----------------------------------------------------------------------
def study_status(out: Path | str) -> dict[str, Any]:
    """What ``out`` holds, without running anything: the counts of points done, failed (with the
    reasons the last run recorded), running (with their progress), unfinished and not started."""
    root = Path(out)
    rd = io.RunDirectory(root)
    try:
        stored = tomllib.loads(rd.config.read_text())
    except (OSError, tomllib.TOMLDecodeError):
        raise ConfigError(f"--status: '{root}' holds no study (no readable {io.CONFIG})") from None
    if stored.pop("kind", None) != KIND:
        raise ConfigError(f"--status: '{root}' holds a run, not a study (kind is not '{KIND}')")
    study = Study.from_dict(stored, source=str(rd.config))
    recorded = _recorded_failures(root)
    points = []
    for st in point_states(study, root):
        text = None
        if st.status == "pending":
            text = running_text(st.path)
            if text is not None:
                st.status = "running"
            elif st.point.name in recorded:
                st.status, st.reason = "failed", recorded[st.point.name]
            elif (st.path / io.CHECKPOINT).exists():
                st.status = "unfinished"
            else:
                st.status = "not started"
        points.append({"point": st.point.name, "status": st.status, "reason": st.reason, "progress": text})
    count = {s: sum(p["status"] == s for p in points)
             for s in ("done", "failed", "running", "unfinished", "not started")}
    study_lock = running_text(root) is not None
    return {"path": str(root), "scenario": study.scenario, "points": len(points), **count,
            "finished": rd.summary.exists() and not study_lock, "running_now": study_lock, "by_point": points}


def _recorded_failures(root: Path) -> dict[str, str]:
    """The failures the last run of the study recorded in study.nc (its ``failure`` variable)."""
    if not (root / DATASET).exists():
        return {}
    try:
        ds = io.read_dataset(root / DATASET)
    except Exception:  # noqa: BLE001 - an unreadable study.nc records nothing
        return {}
    out = {}
    for name, status, reason in zip(ds["point_name"].values.ravel(), ds["status"].values.ravel(),
                                    ds["failure"].values.ravel()):
        if status == "failed":
            out[str(name)] = str(reason)
    return out
