"""Optional benchmark: ``crease furrow`` against a plain scikit-fem baseline of the same furrow (issue 18).

The baseline is not part of this repository: give its script with ``CREASE_PEER_BASELINE=/path/solve.py``
(a plain scikit-fem + scipy SuperLU solver of the plane-strain inclusion furrow, options ``--h-max``,
``--min-area-frac``, ``--quiet``, ``--out`` writing a JSON with ``wall_total``, ``mesh.ndofs_total`` and
the per-step ``steps.d_over_ell`` and ``steps.kappa_ell``). scikit-fem is installed with pip into its
own virtual environment (``CREASE_PEER_VENV``, default ``~/.cache/crease-bench/skfem-venv``), never
into crease's. Without the script, or when the install fails, the benchmark is skipped with the reason.

At each of the three sizes (S, M, L: ``fig2-plane --final-volume 0.8`` against ``--h-max 0.72, 0.21,
0.1``) both run in fresh processes, interleaved (crease, peer, crease, peer, ...), ``CREASE_PEER_REPEATS``
times (default 3; 1 for L), on the machine as it is (crease as the command a user types, ``crease furrow
... --out DIR``); then once more each with one other busy process on
it (``yes > /dev/null``, started and stopped here). Reported: the medians of the process wall times (a
user's command: Python start and imports included) and of the in-run walls, their ratio, the peak
resident memory, the DOFs, the final d/ell and kappa*ell of both and their relative difference, and the
load average. Target: crease at least 2x faster than the baseline at each size, quiet and busy, for the
same final state to 1 %.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import median, one_busy_process, run_process  # noqa: E402

PEER_ARGS = {"S": ["--h-max", "0.72"], "M": ["--h-max", "0.21"], "L": ["--h-max", "0.1"]}
# the baseline stops at the first step whose area fraction is below this (0.8 after round-off)
PEER_COMMON = ["--min-area-frac", "0.8008008", "--quiet"]
PACKAGES = ["scikit-fem", "scipy", "numpy", "gmsh"]


def peer_python() -> tuple[str | None, str]:
    """The baseline's interpreter (its venv made on first use), or None and the reason."""
    venv = Path(os.environ.get("CREASE_PEER_VENV", Path.home() / ".cache" / "crease-bench" / "skfem-venv"))
    py = venv / "bin" / "python"
    probe = [str(py), "-c", "import skfem, gmsh, scipy"]
    if py.exists() and subprocess.run(probe, capture_output=True).returncode == 0:
        return str(py), ""
    try:
        venv.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True, text=True)
        pip = subprocess.run([str(py), "-m", "pip", "install", "-q", *PACKAGES], capture_output=True, text=True)
    except (OSError, subprocess.CalledProcessError) as exc:
        return None, f"cannot make the baseline's venv in {venv}: {exc}"
    if pip.returncode != 0 or subprocess.run(probe, capture_output=True).returncode != 0:
        last = (pip.stderr.strip().splitlines() or ["(no output)"])[-1]
        return None, f"pip could not install {' '.join(PACKAGES)} into {venv}: {last}"
    return str(py), ""


def run_peer(py: str, script: str, size: str) -> dict:
    with tempfile.TemporaryDirectory(prefix="crease-peer-") as tmp:
        out = Path(tmp) / "peer.json"
        proc = run_process([py, script, *PEER_ARGS[size], *PEER_COMMON, "--out", str(out)], timeout=3600)
        if proc["returncode"] != 0 or not out.exists():
            return {"error": f"exit {proc['returncode']}", "stderr": proc["stderr"][-2000:]}
        data = json.loads(out.read_text())
    steps = data["steps"]
    return {"process_wall_s": proc["process_wall_s"], "wall_s": data["wall_total"],
            "peak_rss_mb": proc["peak_rss_mb"], "load_1min": proc["load_1min"],
            "dofs": data["mesh"]["ndofs_total"], "steps": data["n_steps"],
            "newton_iterations": data["total_newton_iters"],
            "final_area_fraction": steps["area_frac"][-1],
            "final_d_over_ell": steps["d_over_ell"][-1], "final_kappa_ell": steps["kappa_ell"][-1]}


def crease_command(size: str, out: Path) -> list[str]:
    """The ``crease furrow`` command of bench_furrow's case ``furrow_<size>``, as a user types it."""
    from bench_furrow import CASES

    kw = dict(CASES[f"furrow_{size}"])
    cmd = [str(Path(sys.executable).with_name("crease")), "furrow", "--preset", kw.pop("preset")]
    for name, value in kw.items():
        cmd += [f"--{name.replace('_', '-')}", str(value)]
    return [*cmd, "--no-progress", "--out", str(out)]


def run_crease(size: str) -> dict:
    """The user's command in a fresh process (its start, imports and exit included); the in-run
    numbers from the run's summary.json."""
    with tempfile.TemporaryDirectory(prefix="crease-peer-") as tmp:
        out = Path(tmp) / "run"
        proc = run_process(crease_command(size, out), timeout=3600)
        if proc["returncode"] != 0 or not (out / "summary.json").exists():
            return {"error": f"exit {proc['returncode']}", "stderr": proc["stderr"][-2000:]}
        s = json.loads((out / "summary.json").read_text())
    t = s["timing"]
    return {"process_wall_s": proc["process_wall_s"], "wall_s": t["wall_s"], "peak_rss_mb": proc["peak_rss_mb"],
            "load_1min": proc["load_1min"], "dofs": s["mesh"]["dofs"], "steps": s["steps"],
            "newton_iterations": t["newton_iterations"], "final_d_over_ell": s["final"]["d_over_ell"],
            "final_kappa_ell": s["final"]["kappa_ell"]}


def _summary(crease: list[dict], peer: list[dict]) -> dict:
    ok_c = [r for r in crease if "error" not in r]
    ok_p = [r for r in peer if "error" not in r]
    if not ok_c or not ok_p:
        return {"error": "a run failed", "crease": crease, "peer": peer}

    def med(rows, key):
        return median([r[key] for r in rows])

    c, p = ok_c[-1], ok_p[-1]
    out = {
        "runs": len(ok_c),
        "crease_process_wall_s": med(ok_c, "process_wall_s"), "peer_process_wall_s": med(ok_p, "process_wall_s"),
        "crease_wall_s": med(ok_c, "wall_s"), "peer_wall_s": med(ok_p, "wall_s"),
        "crease_peak_rss_mb": med(ok_c, "peak_rss_mb"), "peer_peak_rss_mb": med(ok_p, "peak_rss_mb"),
        "crease_dofs": c["dofs"], "peer_dofs": p["dofs"],
        "crease_steps": c["steps"], "peer_steps": p["steps"],
        "crease_newton_iterations": c["newton_iterations"], "peer_newton_iterations": p["newton_iterations"],
        "crease_final_d_over_ell": c["final_d_over_ell"], "peer_final_d_over_ell": p["final_d_over_ell"],
        "crease_final_kappa_ell": c["final_kappa_ell"], "peer_final_kappa_ell": p["final_kappa_ell"],
        "load_1min": [r["load_1min"] for r in ok_c + ok_p],
    }
    out["speedup_process"] = out["peer_process_wall_s"] / out["crease_process_wall_s"]
    out["speedup_run"] = out["peer_wall_s"] / out["crease_wall_s"]
    out["d_rel_difference"] = abs(out["crease_final_d_over_ell"] / out["peer_final_d_over_ell"] - 1)
    out["kappa_rel_difference"] = abs(out["crease_final_kappa_ell"] / out["peer_final_kappa_ell"] - 1)
    out["same_final_state_1pct"] = bool(out["d_rel_difference"] <= 0.01 and out["kappa_rel_difference"] <= 0.01)
    out["target_2x_met"] = bool(out["speedup_process"] >= 2.0)
    return out


def compare(py: str, script: str, size: str, repeats: int) -> dict:
    crease, peer = [], []
    for _ in range(repeats):
        crease.append(run_crease(size))
        peer.append(run_peer(py, script, size))
    return _summary(crease, peer)


def run() -> dict:
    script = os.environ.get("CREASE_PEER_BASELINE")
    if not script:
        return {"skipped": "CREASE_PEER_BASELINE (the baseline's solve.py) is not set"}
    if not Path(script).is_file():
        return {"skipped": f"CREASE_PEER_BASELINE={script} is not a file"}
    py, why = peer_python()
    if py is None:
        return {"skipped": why}
    repeats = int(os.environ.get("CREASE_PEER_REPEATS", "3"))
    sizes = os.environ.get("CREASE_PEER_SIZES", "S M L").split()
    out: dict = {"quiet": {}, "busy": {}}
    for size in sizes:
        out["quiet"][size] = compare(py, script, size, repeats if size != "L" else 1)
    with one_busy_process():
        for size in sizes:
            out["busy"][size] = compare(py, script, size, 1)
    return out


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
