"""Benchmark: ``crease reproduce --quick`` from an empty directory, in its own process, with the time of
each stage (its ``summary.json``: ``stages[].wall_s``, the report's ``timing.report_s``).

Target (issue 18): under 5 minutes on 2 cores (300 s). The benchmark fails if the run fails, a stage fails,
or the table has a row without a verdict; the time is recorded with the load average beside it (the
machine may be shared), and ``target_met`` says whether it was under 300 s.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import run_process  # noqa: E402

TARGET_S = 300.0


def run() -> dict:
    with tempfile.TemporaryDirectory(prefix="crease-bench-reproduce-") as tmp:
        out = Path(tmp) / "quick"
        proc = run_process([sys.executable, "-m", "crease", "reproduce", "--quick", "--out", str(out),
                            "--no-progress"], timeout=3 * TARGET_S)
        keep = {k: proc[k] for k in ("process_wall_s", "peak_rss_mb", "load_1min")}
        if proc["returncode"] != 0 or not (out / "summary.json").exists():
            return {"error": f"exit {proc['returncode']}", "stderr": proc["stderr"][-3000:], **keep}
        summary = json.loads((out / "summary.json").read_text())
    stages = {s["name"]: {"wall_s": s["wall_s"], "cpu_s": s.get("cpu_s"), "status": s["status"], **({"reason": s["reason"]} if "reason" in s
                                                                          else {})} for s in summary["stages"]}
    failed = [n for n, s in stages.items() if s["status"] != "done"]
    return {"name": "reproduce_quick", **keep, "wall_s": summary["timing"]["wall_s"], "stages": stages,
            "report_s": summary["timing"]["report_s"], "verdicts": summary["verdicts"], "target_s": TARGET_S,
            "target_met": bool(proc["process_wall_s"] < TARGET_S), "failed_stages": failed,
            "passed": not failed and all(r["verdict"] for r in summary["table"])}


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
