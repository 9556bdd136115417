"""Run one benchmark case in a fresh process and measure it as a user's run would be measured.

``measure(module, case, args)`` starts ``python benchmarks/<module>.py --child CASE [ARGS...]`` in a new
process (imports included, nothing cached from another case), reads the JSON the child prints last and
adds the child's process wall time and peak resident memory (its ``VmHWM``: that process alone), and the
machine's load average when it ended. Each benchmark module's ``child(case, args)`` does the work;
``run_process`` measures any other command the same way (the peer baseline).
"""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _vm_hwm_mb(pid: int | str = "self") -> float | None:
    """The peak resident memory of process ``pid`` (``VmHWM`` of /proc/PID/status, MB), None once it has
    exited. (Not ``ru_maxrss``: Linux carries the parent's resident size at the fork into the child's,
    so a benchmark started from a large process would report the parent's size.)"""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def run_process(cmd: list[str], *, env: dict | None = None, timeout: float = 3600.0) -> dict:
    """Run ``cmd``; its stdout, stderr, exit code, wall time and peak resident memory (that process
    alone, MB: its ``VmHWM``, read as it runs)."""
    import tempfile

    full_env = dict(os.environ, MPLBACKEND="agg", **(env or {}))
    with tempfile.TemporaryFile("w+") as fo, tempfile.TemporaryFile("w+") as fe:
        t = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=fo, stderr=fe, env=full_env, text=True)
        deadline = time.monotonic() + timeout
        peak = 0.0
        while True:
            peak = max(peak, _vm_hwm_mb(proc.pid) or 0.0)  # monotone while it runs; gone once it exits
            pid, status, _ = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() > deadline:
                proc.kill()
                pid, status, _ = os.wait4(proc.pid, 0)
                break
            time.sleep(0.05)
        wall = time.perf_counter() - t
        proc.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        out, err = fo.read(), fe.read()
    return {"stdout": out, "stderr": err, "returncode": proc.returncode, "process_wall_s": wall,
            "peak_rss_mb": peak, "load_1min": os.getloadavg()[0],
            "timed_out": time.monotonic() > deadline}


def measure(module: str, case: str, args: list[str] | None = None, *, env: dict | None = None,
            timeout: float = 3600.0) -> dict:
    """Run ``benchmarks/<module>.py --child CASE [ARGS]`` and return its JSON result with the
    process's ``process_wall_s``, ``peak_rss_mb`` and the load average when it ended."""
    cmd = [sys.executable, str(HERE / f"{module}.py"), "--child", case, *(args or [])]
    proc = run_process(cmd, env=env, timeout=timeout)
    keep = {k: proc[k] for k in ("process_wall_s", "peak_rss_mb", "load_1min")}
    if proc["timed_out"]:
        return {"error": f"timed out after {timeout:.0f} s", "stderr": proc["stderr"][-2000:], **keep}
    if proc["returncode"] != 0:
        return {"error": f"exit {proc['returncode']}", "stderr": proc["stderr"][-4000:], **keep}
    lines = [ln for ln in proc["stdout"].strip().splitlines() if ln.startswith("{")]
    if not lines:
        return {"error": "no JSON result", "stdout": proc["stdout"][-2000:], **keep}
    return {**json.loads(lines[-1]), **keep}


def peak_rss_mb() -> float:
    """This process's peak resident memory so far (MB, ``VmHWM``)."""
    return _vm_hwm_mb() or 0.0


def child_main(run_child) -> None:
    """``python module.py --child CASE [ARGS]``: print ``run_child(case, args)`` as the last line of
    JSON."""
    i = sys.argv.index("--child")
    case, args = sys.argv[i + 1], sys.argv[i + 2:]
    print(json.dumps(run_child(case, args)), flush=True)


@contextlib.contextmanager
def one_busy_process():
    """One other busy process on the machine while the block runs (``yes > /dev/null``)."""
    busy = subprocess.Popen(["yes"], stdout=subprocess.DEVNULL)
    try:
        yield
    finally:
        busy.kill()
        busy.wait()


def median(values):
    vals = sorted(v for v in values if v is not None)
    if not vals:
        return None
    n = len(vals)
    return vals[n // 2] if n % 2 else 0.5 * (vals[n // 2 - 1] + vals[n // 2])


def power_law(sizes, times) -> dict:
    """Least-squares fit of time = c * size^p in log-log: p, c and the sizes used."""
    import numpy as np

    x, y = np.log(np.asarray(sizes, dtype=float)), np.log(np.asarray(times, dtype=float))
    p, lc = np.polyfit(x, y, 1)
    return {"p": float(p), "c": float(np.exp(lc)), "sizes": [float(s) for s in sizes],
            "values": [float(t) for t in times]}


def tangent_timings(newton, repeats: int = 3) -> dict:
    """One assembly of ``newton``'s tangent at its state and one factorisation of it on its free DOFs,
    with UMFPACK and with ``sparsecholesky`` (medians of ``repeats``); a factorisation whose solve
    returns non-finite values is reported unusable."""
    import statistics

    import numpy as np

    form = newton.form

    def timed(fn):
        ts, out = [], None
        for _ in range(repeats):
            t = time.perf_counter()
            out = fn()
            ts.append(time.perf_counter() - t)
        return statistics.median(ts), out

    t_asm, _ = timed(lambda: form.AssembleLinearization(newton.state.vec))
    out = {"reference_dofs": newton.state.space.ndof, "assembly_s": t_asm}
    rhs = np.where(newton.free, newton.residual(), 0.0)
    for name in ("umfpack", "sparsecholesky"):
        t_fac, inv = timed(lambda: form.mat.Inverse(newton._free_bits, inverse=name))
        out[f"{name}_factor_s"] = t_fac
        out[f"{name}_usable"] = bool(np.all(np.isfinite(newton._apply(inv, rhs))))
    return out


def run_in_temporary(prefix: str, run) -> tuple[dict, float]:
    """``(run(DIR), wall seconds)`` with DIR a run directory in a temporary directory removed after."""
    import tempfile

    t = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix=prefix) as tmp:
        summary = run(Path(tmp) / "run")
    return summary, time.perf_counter() - t
