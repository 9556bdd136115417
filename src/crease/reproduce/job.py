"""The ``crease reproduce`` job: the stages, then the table, the figures and the report, summary last.

``DIR`` is a run directory of its own (``crease.job``: lock, config.toml, summary.json last) holding
one run directory per stage (:mod:`crease.reproduce.stages`), ``figures/`` (PNG and PDF),
``report.html`` and ``summary.json`` (the stages with their times, the table's rows, the findings). A
rerun skips the finished stages; an interrupted stage resumes from its own checkpoint.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Callable

from crease import io
from crease.job import Job
from crease.reproduce.config import ReproduceConfig
from crease.reproduce.laws import Row, Saved, furrow_end, law_rows, opening_drift
from crease.reproduce.stages import STAGES, Background, Context, run_stage

log = logging.getLogger(__name__)

KIND = "reproduce"
REPORT = "report.html"


def _num(v, fmt=".4g") -> str:
    return "not determined" if v is None else format(v, fmt)


def findings(root: Path, stages: dict[str, dict], rows: list[Row], figures: dict[str, Path]) -> list[dict]:
    """The paragraphs on what this project finds other than the paper, with their figures."""
    saved = Saved(root, stages)
    by = {r.key: r for r in rows}
    out = []
    fur_s, fur = saved.summary("furrow"), saved.branch("furrow")
    cyc_s = saved.summary("cycle") or {}
    tr = cyc_s.get("transition") or {}
    end = furrow_end(fur, (fur_s or {}).get("stop_reason")) if fur is not None else None
    if end is not None:
        tip = (fur_s["fits"].get("tip_stretch") or {}) if fur_s else {}
        law = (f" The tip curvature is slaved to the stretch of the surface at the tip, "
               f"(κℓ)<sup>−1/2</sup> = c (λ<sub>tip</sub> − λ<sub>*</sub>) with c = {tip['c']:.3g} and "
               f"λ<sub>*</sub> = {tip['lambda_star']:.3f}, below the Biot stretch {tip['biot_stretch']:.4f} at which "
               f"a compressed flat surface is unstable: near the Biot stretch the tip sharpens at an almost fixed d, "
               f"so that κ(d) rises faster than (d<sub>c</sub> − d)<sup>−2</sup> and the free exponent of eq. (1) "
               f"depends on its window ({by['eq1'].shown})." if tip.get("c") is not None else "")
        cyc = (f" The furrow of the cycle (no surface tension) ends the same way, at its minimum of V with "
               f"κℓ = {tr['kappa_ell_at_db']:.3g} (d<sub>b</sub>/ℓ = {tr['d_b']:.4f})."
               if tr.get("kappa_ell_at_db") is not None and tr.get("furrow_end") == "volume_minimum" else "")
        out.append({"key": "furrow_end", "title": "The stable furrow ends at a minimum of V, at a finite curvature",
                    "text": (f"The paper's furrow sharpens until its curvature diverges at d<sub>c</sub>. The furrow of "
                             f"Fig. 3 here ends earlier: the inclusion volume passes a minimum at κℓ = "
                             f"{end['kappa_ell']:.3g} (V/V0 = {end['volume_fraction']:.4f}, d/ℓ = {end['d']:.4f}, tip "
                             f"stretch {end['tip_stretch']:.3f}), where the lowest eigenvalue of the "
                             f"volume-constrained Hessian crosses zero. Beyond it the furrow is unstable under volume "
                             f"control" + (f" (it is followed there in the tip stretch, to κℓ = "
                                           f"{end['kappa_ell_max_beyond']:.3g})" if end["kappa_ell_max_beyond"] else "")
                             + ", so an experiment, which controls the volume, snaps there into the crease: this is "
                               "d<sub>b</sub>, reached before κ diverges."
                             + law + cyc),
                    "figure": figures.get("finding-furrow-end"),
                    "caption": "(a) V/V0 against κℓ: the stable branch (filled) ends at the minimum of V; "
                               "(b) the tip-stretch law, with the Biot stretch."})
    sim = ((fur_s or {}).get("fits") or {}).get("similarity") or {}
    drift = opening_drift(sim)
    if drift is not None:
        out.append({"key": "opening", "title": "The opening a of the collapse drifts as the tip sharpens",
                    "text": (f"The paper collapses the profiles with one opening a. Fitted to each profile alone, "
                             f"a goes from {drift['a_first']:.3f} at κℓ = {drift['kappa_ell_first']:.3g} to "
                             f"{drift['a_last']:.3f} at κℓ = {drift['kappa_ell_last']:.3g} "
                             f"({100 * drift['slope_per_decade']:.0f} ± {100 * drift['slope_err']:.0f} % of the "
                             f"common a = {sim['a']:.3f} per decade of κ): the collapse with one a "
                             f"(RMS {sim['residual']:.3f} in η) is a compromise between profiles that approach the "
                             f"cusp only slowly, as the corrections to the local cusp form fade like κ<sup>−1/2</sup>."),
                    "figure": figures.get("finding-opening"),
                    "caption": "The opening of each profile against its tip curvature, and the common a."})
    eq2 = by.get("eq2")
    vl = (((cyc_s.get("fits") or {}).get("fold") or {}).get("volume_law")) or {}
    if eq2 is not None and eq2.verdict == "differs":
        volume = (f" With the load of the cycle, the volume, the square root holds where the fold vanishes: "
                  f"V/V0 = {vl['volume_fraction_0']:.4f} − {vl['slope']:.3g} L²/ℓ² on the {vl['n_points']} shortest "
                  f"folds, to {100 * vl['residual_relative']:.1f} % of their range of V."
                  if vl.get("residual_relative") is not None else "")
        out.append({"key": "fold_law", "title": "Eq. (2) on the cycle: the deflection of C is not the furrow's",
                    "text": (f"Fitted with its exponent free, the fold length of the cycle's creases grows as "
                             f"(d − d0)<sup>β</sup> with {eq2.shown}. Here d is the deflection of C, the visible "
                             f"point of the crease, which lies below the furrow's tip by about 2L at equal V, so "
                             f"that d − d0 carries a part linear in L and bends the law away from the square root "
                             f"over the folds computed." + volume),
                    "figure": figures.get("finding-fold-law"),
                    "caption": "(a) L against d − d0 on the crease branch, with the slope 1/2; (b) V/V0 against "
                               "L², with the volume law on the shortest folds."})
    mx = tr.get("maxwell") or {}
    if mx.get("crease_lower_everywhere") and tr.get("d0") is not None:
        text = (f"On the cycle the crease has the lower energy at every V where both branches exist (E<sub>furrow</sub> − "
                f"E<sub>crease</sub> up to {mx['energy_difference_max']:.2g} μℓ², against a remeshing noise of "
                f"{mx['energy_difference_noise']:.1g}): the two branches meet only where the fold vanishes, so the "
                f"Maxwell point, where their energies are equal, is d0/ℓ = {tr['d0']:.4f} itself, and the furrow is "
                f"metastable all the way from d0 to d<sub>b</sub>/ℓ = {_num(tr.get('d_b'))}.")
    elif mx.get("reason"):
        text = f"The Maxwell point of the cycle is not determined: {mx['reason']}."
    else:
        text = ("The Maxwell point of the cycle is not determined: "
                + (by["hysteresis"].reason or "the cycle gave no crease branch") + ".")
    out.append({"key": "maxwell", "title": "The cycle's Maxwell point coincides with d0", "text": text,
                "figure": figures.get("finding-maxwell"),
                "caption": "The energy difference of furrow and crease at equal V on the crease states of the cycle."})
    return out


def _done_text(rec: dict) -> str:
    if rec.get("reason"):
        return rec["reason"]
    return f"found finished ({rec['wall_s']:.0f} s)" if rec.get("reused") else f"{rec['wall_s']:.0f} s"


def _setting(cfg: ReproduceConfig) -> dict:
    m = cfg.resolved()
    return {"name": cfg.setting, "meshes": (f"crease C/T {m['fold_cusp_size']:g}/{m['fold_tip_size']:g} X_C; "
                                             f"furrow tip {m['furrow_tip_size']:g} ℓ, surface {m['furrow_surface_size']:g} ℓ; "
                                             f"cycle tip {m['cycle_tip_size']:g} ℓ, surface {m['cycle_surface_size']:g} ℓ, "
                                             f"refined crease {m['cycle_refined_size']:g} X_C")}


def write_report(root: Path, cfg: ReproduceConfig, records: list[dict], wall_s: float) -> dict:
    """Table, figures and report.html of the stage runs under ``root``; returns the summary's body."""
    from crease.reproduce.figures import write_figures
    from crease.reproduce.report import report_html

    by_name = {r["name"]: r for r in records}
    rows = law_rows(root, by_name)
    figures = write_figures(root, by_name)
    found = findings(root, by_name, rows, figures)
    extra = {p.relative_to(root).as_posix(): p for p in
             (root / "theory" / "exponents-0.8" / "figures" / "determinant.png",
              root / "theory" / "similarity" / "figures" / "similarity.png") if p.exists()}
    text = report_html(rows=rows, stages=records, figures=figures, findings=found, setting=_setting(cfg),
                       extra_figures=extra, wall_s=wall_s)
    io.write_text_atomic(root / REPORT, text)
    return {"table": [r.to_dict() for r in rows],
            "findings": [{k: v for k, v in f.items() if k not in ("figure", "text")} | {"text": f["text"]}
                         for f in found],
            "figures": sorted(p.relative_to(root).as_posix() for p in (root / "figures").glob("*.*")),
            "report": REPORT}


def run_reproduce(config: ReproduceConfig | None = None, out: str | Path = "runs/reproduce", *, threads: int = 2,
                  force: bool = False, progress: Callable | None = None) -> dict:
    """Run the stages of ``config`` into ``out`` and write the report; returns the summary.

    ``progress(stage, status, text)`` is told of each stage's start (``status`` 'start'), its lines of
    progress ('step') and its end ('done', 'failed')."""
    from crease.fe.parallel import check_threads

    cfg = config or ReproduceConfig()
    cfg.validate()
    check_threads(threads)
    root = Path(out)
    t0 = time.perf_counter()
    tell = progress or (lambda stage, status, text: log.info("%s: %s %s", stage, status, text))
    job = Job(KIND, cfg.resolved(), root, force=force)
    with job:
        if (summary := job.done()) is not None:
            return summary
        # with two threads or more, the stages with a command (the cycle, the longest) run in their own
        # process on one core while the others share the rest
        background = {s.name: s for s in STAGES if s.command is not None and threads >= 2}
        fg_threads = threads - 1 if background else threads

        def context(name: str, n: int) -> Context:
            return Context(threads=n, force=force, say=lambda text: tell(name, "step", text))

        running = {}
        try:
            for stage in background.values():
                tell(stage.name, "start", stage.title + " (own process)")
                running[stage.name] = Background(stage, cfg, root, context(stage.name, 1))
            done = {}
            for stage in STAGES:
                if stage.name in background:
                    continue
                for bg in running.values():
                    bg.check()
                tell(stage.name, "start", stage.title)
                done[stage.name] = rec = run_stage(stage, cfg, root, context(stage.name, fg_threads))
                tell(stage.name, rec["status"], _done_text(rec))
            for name, bg in running.items():
                done[name] = rec = bg.wait()
                tell(name, rec["status"], _done_text(rec))
        except BaseException:
            for bg in running.values():
                bg.stop()
            raise
        records = [done[s.name] for s in STAGES]
        tell("report", "start", "table, figures, report.html")
        t = time.perf_counter()
        body = write_report(root, cfg, records, t - t0)
        report_s = time.perf_counter() - t
        tell("report", "done", f"{report_s:.0f} s")
        verdicts = [r["verdict"] for r in body["table"]]
        summary = {"kind": KIND, "setting": cfg.setting, "config": cfg.resolved(),
                   "stages": records,
                   "verdicts": {v: verdicts.count(v) for v in ("agrees", "differs", "not determined")},
                   **body,
                   "timing": {"wall_s": time.perf_counter() - t0, "report_s": report_s,
                              **{f"{r['name']}_s": r["wall_s"] for r in records},
                              "cpu_s": {r["name"]: r.get("cpu_s") for r in records}},
                   "versions": io.versions()}
        return job.finish(summary)
