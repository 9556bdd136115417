"""``make bench``: run every benchmark and write benchmarks/results.json (atomically).

Each ``benchmarks/bench_*.py`` module has a ``run() -> dict`` (the simulation benchmarks run each case in
a fresh process: ``_child.py``); a benchmark that fails (raises, or reports ``passed: False``) records
its error without stopping the others, and the command then exits non-zero naming the failures. An
optional benchmark that cannot run says why (``skipped``). The machine's load average is recorded
before and after each benchmark: the times are only comparable under the same load.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import sys
import time
import traceback
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=HERE / "results.json")
    ap.add_argument("--only", nargs="*",
                    help="benchmark module names (e.g. bench_furrow); the others' entries in --out are kept")
    args = ap.parse_args()

    from crease.io import versions, write_json_atomic

    results: dict = {"machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
                     "versions": versions(), "benchmarks": {}}
    if args.only and args.out.is_file():  # keep the entries of the benchmarks not run now
        old = json.loads(args.out.read_text())
        results["benchmarks"] = old.get("benchmarks", {})
        results["load_average"] = old.get("load_average", {})
    for path in sorted(HERE.glob("bench_*.py")):
        if args.only and path.stem not in args.only:
            continue
        t = time.perf_counter()
        load_before = os.getloadavg()
        try:
            spec = importlib.util.spec_from_file_location(path.stem, path)
            mod = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(mod)
            results["benchmarks"][path.stem] = mod.run()
        except Exception as exc:  # keep the other benchmarks
            results["benchmarks"][path.stem] = {"error": f"{type(exc).__name__}: {exc}",
                                                "traceback": traceback.format_exc()}
        results.setdefault("load_average", {})[path.stem] = {"before": load_before, "after": os.getloadavg()}
        print(f"{path.stem}: {time.perf_counter() - t:.1f} s", flush=True)
        write_json_atomic(args.out, results)
    write_json_atomic(args.out, results)
    print(f"wrote {args.out}")
    failed = sorted(failures(results["benchmarks"]))
    if failed:
        print(f"error: benchmark(s) failed: {', '.join(failed)} (see {args.out})", file=sys.stderr)
        sys.exit(1)


def failures(benchmarks: dict, prefix: str = "") -> list[str]:
    """Names of the entries (nested one level) that hold an ``error`` or ``passed: False``."""
    out = []
    for name, res in benchmarks.items():
        if not isinstance(res, dict):
            continue
        if "error" in res or res.get("passed") is False:
            out.append(prefix + name)
        elif "passed" not in res:
            out += failures(res, prefix=f"{prefix}{name}.")
    return out


if __name__ == "__main__":
    main()
