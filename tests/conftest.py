import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "agg")


#: the modules whose tests check the long runs made once per session (the fixtures below): one worker
LONG_RUNS = {"test_fold_default.py", "test_cycle.py", "test_reproduce.py"}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """With pytest-xdist (``make test``: ``-n 2 --dist loadgroup``) each test file runs in one worker, so
    that its module fixtures are made once, and the files of ``LONG_RUNS`` all in one, so that the
    session's long runs are made once."""
    for item in items:
        if item.get_closest_marker("xdist_group") is None:
            name = item.path.name
            item.add_marker(pytest.mark.xdist_group("long-runs" if name in LONG_RUNS else name))


@pytest.fixture
def usage_error(tmp_path):
    """``usage_error(command, args, name)``: ``crease COMMAND --out DIR ARGS`` exits with 2, its stderr one
    line naming ``name``, and leaves no summary in DIR."""
    def check(command: str, args: list[str], name: str) -> None:
        out = tmp_path / "run"
        proc = subprocess.run([sys.executable, "-m", "crease", command, "--out", str(out), *args],
                              capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2, proc.stderr
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and name in lines[0], proc.stderr
        assert not (out / "summary.json").exists()

    return check


@pytest.fixture
def rng():
    return np.random.default_rng(20170613)


@pytest.fixture(scope="session", autouse=True)
def _ngsolve_threads():
    try:
        import ngsolve as ngs
    except ImportError:  # pragma: no cover
        return
    from crease.fe.parallel import set_threads

    set_threads(2)


@pytest.fixture
def raise_on_fp_errors():
    """Floating-point errors raise (for tests that fit or analyse data: no silent NaN or inf):
    numpy's invalid/divide/overflow raise, and any RuntimeWarning (scipy's included) is an error."""
    with np.errstate(all="raise", under="ignore"), warnings.catch_warnings():
        warnings.filterwarnings("error", category=RuntimeWarning)
        yield


# --- the long runs, made once per session and shared by the slow tests that check them -----------------
@pytest.fixture(scope="session")
def fold_default_runs(tmp_path_factory):
    """``crease fold`` on its default as a user runs it, with --threads 1 and 2: {threads: (out, summary)}.
    (``crease reproduce --quick`` runs the same crease: its test reuses the run of 2 threads.)"""
    runs = {}
    for threads in (1, 2):
        out = tmp_path_factory.mktemp(f"fold-t{threads}") / "run"
        env = dict(os.environ, MPLBACKEND="agg")
        proc = subprocess.run([sys.executable, "-m", "crease", "fold", "--threads", str(threads), "--out",
                               str(out)], capture_output=True, text=True, env=env, timeout=900)
        assert proc.returncode == 0, proc.stderr[-2000:]
        runs[threads] = (out, json.loads((out / "summary.json").read_text()))
    return runs


class _Stop(KeyboardInterrupt):
    pass


@pytest.fixture(scope="session")
def quick_cycle(tmp_path_factory):
    """``crease cycle`` as ``crease reproduce --quick`` runs it, interrupted once (right after the crease
    the furrow snaps to is found, before it is refined) and resumed. Also what a resumed run rebuilds
    from the checkpoint at the interruption: the last saved crease's record against the one recomputed
    on the rebuilt mesh, and the residual there."""
    from crease.io import read_dataset
    from crease.job import Job
    from crease.reproduce.config import ReproduceConfig
    from crease.reproduce.stages import cycle_config
    from crease.scenarios.cycle.job import KIND, CycleRun, run_cycle
    from crease.scenarios.cycle.stages import crease_record

    cfg = cycle_config(ReproduceConfig(quick=True))
    out = tmp_path_factory.mktemp("cycle") / "run"

    def interrupt(text):
        if text.startswith("the crease at V_b"):
            raise _Stop

    with pytest.raises(_Stop):
        run_cycle(cfg, out, progress=interrupt)
    assert not (out / "summary.json").exists()
    job = Job(KIND, cfg.to_dict(), out)
    with job:
        res = job.checkpoint.load()
        run = CycleRun(cfg, job, lambda text: None)
        run.restore(res)
        saved = {k: v for k, v in res.records[-1].items() if k != "in_cycle"}
        rebuilt = crease_record(saved["step"], run.crease, saved["direction"]).to_dict()
        run.crease.newton.set_fixed(run.crease._fold_fixed())  # the fold held, as in every crease solve
        merit = run.crease.newton.merit(None)[0]
    summary = run_cycle(cfg, out)
    return {"config": cfg, "summary": summary, "ds": read_dataset(out / "branch.nc"), "out": out,
            "saved": saved, "rebuilt": rebuilt, "merit": merit, "phase": res.controller["phase"]}
