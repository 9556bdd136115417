"""One job skeleton for every scenario: the run directory, its lock, checkpoint and resume, summary last.

A job writes one run directory (docs/run-directory.md):

* it refuses a directory that holds a run of another configuration (finished or not) unless ``force``,
  which removes the old files first; the same configuration, finished, is reported done and left alone;
  unfinished, it resumes from its checkpoint;
* one writer at a time: ``.lock`` holds the writer's pid, a second job on the same directory is refused
  (a lock left by a killed process is taken over);
* ``config.toml`` first (with the scenario's ``kind``, so that ``crease run DIR/config.toml`` repeats the
  run), then per-step checkpoints, ``branch.nc``, fields and figures, and ``summary.json`` last: a
  directory without a summary is unfinished, whatever else it holds.

Checkpoint: ``checkpoint/stepNNNNNN/`` per accepted step, each written into a temporary directory and
renamed into place, so that a step is either complete or absent: ``record.npz`` (the step's
observables), ``controller.json`` (everything the driver needs to go on exactly as it would have),
and for the last two steps ``state.npz`` (the solution vector and what else the scenario saves). A
damaged step (a truncated or corrupted file) is discarded with a warning and the run resumes from the
last good one.
"""

from __future__ import annotations

import importlib
import json
import logging
import os
import shutil
import signal
import socket
import threading
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from crease import io
from crease.errors import ConfigError, WriteError

log = logging.getLogger(__name__)

LOCK = ".lock"
STATES_KEPT = 2
RESULT_FILES = (io.SUMMARY, io.BRANCH, io.CONFIG, "fields", "figures", io.CHECKPOINT)


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM during a job; the checkpoint is intact and the same command resumes."""


def preload(modules: Iterable[str]) -> threading.Thread:
    """Import ``modules`` in a background thread, started here; ``join`` it before the run uses them.

    A run needs its post-processing (xarray with dask's array check, scipy.optimize, matplotlib: about a
    second of imports) only at its end. NGSolve releases the GIL in assembly and factorisation, so
    imports made while the run computes take no wall time of their own. A module that fails to import
    is left for the run's own import to report where it is used."""
    names = tuple(modules)

    def load() -> None:
        for name in names:
            try:
                importlib.import_module(name)
            except Exception:  # noqa: BLE001 - reported by the run's own import of it
                log.debug("preload of %s failed", name, exc_info=True)

    thread = threading.Thread(target=load, name="crease-preload", daemon=True)
    thread.start()
    return thread


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def canonical_config(config: dict[str, Any]) -> dict[str, Any]:
    """A config as it reads back from config.toml (None dropped, tuples as lists, floats as floats)."""
    return tomllib.loads(io.toml_text(config))


# --- checkpoint ----------------------------------------------------------------------------------
@dataclass
class Resume:
    """What a checkpoint gives back: the records of steps 0..step, that step's state and controller."""

    step: int
    records: list[dict[str, Any]]
    state: dict[str, np.ndarray]
    controller: dict[str, Any]


class Checkpoint:
    """Per-step resume data of one run (see the module docstring)."""

    def __init__(self, path: Path, meta: dict[str, Any]):
        self.path = Path(path)
        self.meta = io.jsonable(meta)

    def _step_dir(self, step: int) -> Path:
        return self.path / f"step{step:06d}"

    def save(self, step: int, record: dict[str, Any], state: dict[str, np.ndarray] | None,
             controller: dict[str, Any]) -> None:
        """Write step ``step`` as one unit (temporary directory, then a rename)."""
        final = self._step_dir(step)
        tmp = self.path / f".step{step:06d}.tmp"
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            meta = self.path / "meta.json"
            if not meta.exists():
                io.write_json_atomic(meta, self.meta)
            shutil.rmtree(tmp, ignore_errors=True)
            tmp.mkdir()
            io.write_npz_atomic(tmp / "record.npz", **{k: np.asarray(v) for k, v in record.items()})
            if state is not None:
                io.write_npz_atomic(tmp / "state.npz", **state)
            io.write_json_atomic(tmp / "controller.json", controller)
            shutil.rmtree(final, ignore_errors=True)
            os.replace(tmp, final)
        except OSError as exc:
            shutil.rmtree(tmp, ignore_errors=True)
            raise WriteError(f"cannot write the checkpoint of step {step} in {self.path} "
                             f"({getattr(exc, 'strerror', None) or exc})") from None
        for old in self._steps()[:-STATES_KEPT]:
            (self._step_dir(old) / "state.npz").unlink(missing_ok=True)

    def _steps(self) -> list[int]:
        if not self.path.is_dir():
            return []
        return sorted(int(p.name[4:]) for p in self.path.iterdir()
                      if p.is_dir() and p.name.startswith("step") and p.name[4:].isdigit())

    def matches(self) -> bool:
        """True if the checkpoint on disk was written by a run of this configuration."""
        try:
            return json.loads((self.path / "meta.json").read_text()) == self.meta
        except (OSError, ValueError):
            return False

    def load(self) -> Resume | None:
        """The last good step (contiguous from step 0) with a state, or None."""
        if not self.matches():
            return None
        records: list[dict[str, Any]] = []
        good: Resume | None = None
        for step in self._steps():
            if step != len(records):
                break
            d = self._step_dir(step)
            try:
                with np.load(d / "record.npz") as f:
                    rec = {k: (f[k] if f[k].ndim else f[k].item()) for k in f.files}
                controller = json.loads((d / "controller.json").read_text())
                state = None
                if (d / "state.npz").exists():
                    with np.load(d / "state.npz") as f:
                        state = {k: f[k].copy() for k in f.files}
            except Exception as exc:  # a damaged unit: zip/npz, json, or I/O errors alike
                log.warning("checkpoint step %d in %s is damaged (%s): resuming from the step before",
                            step, self.path, type(exc).__name__)
                break
            records.append(rec)
            if state is not None:
                good = Resume(step=step, records=list(records), state=state, controller=controller)
        return good

    def discard_after(self, step: int) -> None:
        """Remove the steps after ``step`` (a damaged or orphaned tail)."""
        for s in self._steps():
            if s > step:
                shutil.rmtree(self._step_dir(s), ignore_errors=True)

    def clear(self) -> None:
        shutil.rmtree(self.path, ignore_errors=True)


# --- the job -------------------------------------------------------------------------------------
@dataclass
class Job:
    """One run of a scenario (``kind``) with ``config`` (its ``to_dict()``) into the directory ``out``.

    Use as a context manager: ``status`` is 'new', 'resume' or 'done' after entering."""

    kind: str
    config: dict[str, Any]
    out: Path | str
    force: bool = False
    checkpoint_meta: dict[str, Any] = field(default_factory=dict)
    status: str = "new"
    #: the solver threads of a run (``crease.fe.parallel``): checked at once, set on entering an
    #: unfinished run
    threads: int | None = None

    def __post_init__(self) -> None:
        if self.threads is not None:
            from crease.fe.parallel import check_threads

            check_threads(self.threads)
        self.run = io.RunDirectory(Path(self.out))
        self.config = canonical_config({"kind": self.kind, **self.config})
        self.checkpoint = Checkpoint(self.run.checkpoint, {"config": self.config, **self.checkpoint_meta})
        self._locked = False
        self._old_handlers: dict[int, Any] = {}

    @classmethod
    def of(cls, kind: str, config, out: Path | str, *, force: bool = False, threads: int | None = None,
           **kwargs) -> "Job":
        """The job of a config dataclass (``crease.params.Config``), validated first."""
        config.validate()
        return cls(kind, config.to_dict(), out, force=force, threads=threads, **kwargs)

    # --- opening ---------------------------------------------------------------------------------
    def __enter__(self) -> "Job":
        self.run.check_writable()
        self._lock()
        try:
            self._decide()
            if self.status != "done":
                io.write_toml_atomic(self.run.config, self.config)
                if self.threads is not None:
                    from crease.fe.parallel import set_threads

                    set_threads(self.threads)
        except BaseException:
            self._unlock()
            raise
        self._catch_signals()
        return self

    def __exit__(self, *exc) -> None:
        self._restore_signals()
        self._unlock()

    def _lock(self) -> None:
        path = self.run.path / LOCK
        me = f"{os.getpid()} {socket.gethostname()}\n"
        for _ in range(2):
            try:
                fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                try:
                    pid, host = path.read_text().split()
                    alive = host != socket.gethostname() or _pid_alive(int(pid))
                except (OSError, ValueError):
                    pid, alive = "?", False
                if alive:
                    raise ConfigError(f"--out: another crease run (pid {pid}) is writing to '{self.run.path}'; "
                                      "wait for it or choose another --out") from None
                path.unlink(missing_ok=True)  # left by a killed run
                continue
            with os.fdopen(fd, "w") as f:
                f.write(me)
            self._locked = True
            return
        raise ConfigError(f"--out: cannot lock '{self.run.path}'")

    def _unlock(self) -> None:
        if self._locked:
            (self.run.path / LOCK).unlink(missing_ok=True)
            self._locked = False

    def _stored_config(self) -> dict[str, Any] | None:
        try:
            return tomllib.loads(self.run.config.read_text())
        except (OSError, tomllib.TOMLDecodeError):
            return None

    def _differences(self, stored: dict[str, Any] | None) -> str:
        if stored is None:
            return "no readable config.toml"
        keys = sorted(set(stored) | set(self.config))
        diff = [k for k in keys if stored.get(k) != self.config.get(k)]
        return "differs in " + ", ".join(diff[:6]) + (" ..." if len(diff) > 6 else "")

    def _decide(self) -> None:
        stored = self._stored_config()
        finished = self.run.summary.exists()
        has_run = finished or self.run.checkpoint.exists() or stored is not None
        same = stored == self.config
        if self.force and has_run:
            self._remove_old_run()
            self.status = "new"
            return
        if finished:
            if not same:
                raise ConfigError(f"--out: '{self.run.path}' holds a finished run of another configuration "
                                  f"({self._differences(stored)}); use --force to replace it, or another --out")
            self.status = "done"
            return
        if self.run.checkpoint.exists() and not same:
            raise ConfigError(f"--out: '{self.run.path}' holds an unfinished run of another configuration "
                              f"({self._differences(stored)}); use --force to replace it, or another --out")
        if same and self.run.checkpoint.exists():
            self.status = "resume"  # the checkpoint itself is checked when it is loaded (``resume``)
            return
        # an unfinished run with no usable checkpoint (killed before its first step): start afresh
        self._remove_old_run()
        self.status = "new"

    def _remove_old_run(self) -> None:
        for name in RESULT_FILES:
            p = self.run.path / name
            if p.is_dir():
                shutil.rmtree(p)
            else:
                p.unlink(missing_ok=True)

    # --- signals ---------------------------------------------------------------------------------
    def _catch_signals(self) -> None:
        def handler(signum, frame):
            raise Interrupted(f"interrupted by {signal.Signals(signum).name}: the run stopped at its last "
                              f"checkpoint; run the same command again to resume")

        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                self._old_handlers[sig] = signal.signal(sig, handler)
            except ValueError:  # not in the main thread (a Dask worker): leave the handlers alone
                pass

    def _restore_signals(self) -> None:
        for sig, h in self._old_handlers.items():
            signal.signal(sig, h)
        self._old_handlers.clear()

    # --- results ---------------------------------------------------------------------------------
    def resume(self) -> Resume | None:
        """The checkpoint to go on from (status 'resume'), with its damaged tail discarded."""
        if self.status != "resume":
            return None
        res = self.checkpoint.load()
        if res is None:
            log.warning("no usable checkpoint in %s: starting afresh", self.run.checkpoint)
            self.checkpoint.clear()
            return None
        self.checkpoint.discard_after(res.step)
        return res

    def finished_summary(self) -> dict[str, Any]:
        return json.loads(self.run.summary.read_text())

    def done(self) -> dict[str, Any] | None:
        """The summary of the finished run of this configuration (status 'done', logged), else None."""
        if self.status != "done":
            return None
        log.info("%s holds this finished run (--force reruns it)", self.run.path)
        return self.finished_summary()

    def finish(self, summary: dict[str, Any]) -> dict[str, Any]:
        """Write the summary (last) and remove the checkpoint; the branch and fields are written before."""
        io.write_json_atomic(self.run.summary, summary)
        self.checkpoint.clear()
        return summary
