"""Benchmark: ``crease study`` of the example study (examples/study_furrow.toml: four coarse plane-strain
furrows) on a LocalCluster of 1 and of 2 workers, against the same points run one after another in
one process (``run_furrow``, one thread each), each in a fresh process (``_child``).

Reported: the wall time of each (the whole process: Python start, imports, the cluster), the speed-up
of 2 workers over 1 (the ideal is 2; on a machine shared with other work it is what the free cores
allow: the load average is beside each time, and the same points split over two plain processes at
once give the speed-up the machine allowed), the overhead of the study machinery per point (1 worker
against the points in turn, both on one core) and its fixed part (a LocalCluster of one worker started and
closed), a rerun of the finished study (it computes nothing), and what one point costs: its wall
time, the peak memory of a process running the points, the disk of its run directory.
Run directly: ``python benchmarks/bench_study.py``.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import child_main, measure, run_process  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "study_furrow.toml"


def _du(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())


def child(case: str, args: list[str]) -> dict:
    if case == "sequential":
        from crease.scenarios.furrow.job import run_furrow
        from crease.study.config import Study

        study, out = Study.read(EXAMPLE), Path(args[0])
        start, step = (int(a) for a in args[1:3]) if len(args) > 1 else (0, 1)
        walls, disk = [], []
        t = time.perf_counter()
        for p in study.points()[start::step]:
            path = out / p.name
            t_point = time.perf_counter()
            run_furrow(study.point_config(p), path, progress=False, threads=1)
            walls.append(time.perf_counter() - t_point)
            disk.append(_du(path))
        return {"wall_s": time.perf_counter() - t, "point_wall_s": walls, "point_disk_bytes": disk}
    if case == "cluster_start":
        t = time.perf_counter()
        from crease.study.runner import _cluster

        client, cluster = _cluster(None, 1)
        t_up = time.perf_counter()
        client.close()
        cluster.close()
        return {"start_s": t_up - t, "close_s": time.perf_counter() - t_up}
    raise SystemExit(f"unknown case {case}")


def _study(out: Path, workers: int) -> dict:
    proc = run_process([sys.executable, "-m", "crease", "study", str(EXAMPLE), "--out", str(out), "--workers",
                        str(workers), "--no-progress"], timeout=1200)
    keep = {k: proc[k] for k in ("process_wall_s", "peak_rss_mb", "load_1min")}
    if proc["returncode"] != 0:
        return {"error": f"exit {proc['returncode']}", "stderr": proc["stderr"][-3000:], **keep}
    if "holds this finished study" in proc["stdout"]:
        return {**keep, "found_finished": True}
    summary = json.loads((out / "summary.json").read_text())
    return {**keep, "study_wall_s": summary["timing"]["wall_s"], "done": summary["done"],
            "point_wall_s": [p["wall_s"] for p in summary["by_point"]]}


def run() -> dict:
    with tempfile.TemporaryDirectory(prefix="crease-bench-study-") as tmp:
        tmp = Path(tmp)
        seq = measure("bench_study", "sequential", [str(tmp / "sequential")])
        # what the machine gives two processes at once now: the points split over two plain processes
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(2) as pool:
            t = time.perf_counter()
            halves = list(pool.map(lambda i: measure("bench_study", "sequential",
                                                     [str(tmp / f"half{i}"), str(i), "2"]), range(2)))
            pair = {"process_wall_s": time.perf_counter() - t, "halves": halves}
        start = measure("bench_study", "cluster_start")
        one = _study(tmp / "w1", 1)
        two = _study(tmp / "w2", 2)
        rerun = _study(tmp / "w2", 2)
        disk = _du(tmp / "w2")
    runs = {"sequential": seq, "two_processes": pair, "cluster_start": start, "workers_1": one, "workers_2": two, "rerun": rerun}
    failed = [k for k, v in runs.items() if "error" in v]
    failed += [f"two_processes[{i}]" for i, h in enumerate(halves) if "error" in h]
    if failed:
        return {**runs, "error": f"failed: {', '.join(failed)}"}
    n = len(seq["point_wall_s"])
    return {
        **runs,
        "points": n,
        "speedup_2_over_1": one["process_wall_s"] / two["process_wall_s"],
        "speedup_2_over_1_study": one["study_wall_s"] / two["study_wall_s"],
        "speedup_ideal": 2.0,
        # the same split over two plain processes: the speed-up the machine allowed at the time
        "speedup_two_processes": seq["process_wall_s"] / pair["process_wall_s"],
        "overhead_per_point_s": (one["process_wall_s"] - seq["process_wall_s"]) / n,
        "rerun_s": rerun["process_wall_s"],
        "point": {"wall_s_median": sorted(seq["point_wall_s"])[n // 2],
                  "disk_mb": sorted(seq["point_disk_bytes"])[n // 2] / 1e6,
                  "process_peak_rss_mb": seq["peak_rss_mb"]},
        "study_disk_mb": disk / 1e6,
        "passed": one["done"] == two["done"] == n and rerun.get("found_finished", False),
    }


if __name__ == "__main__":
    if "--child" in sys.argv:
        child_main(child)
    else:
        print(json.dumps(run(), indent=2))
