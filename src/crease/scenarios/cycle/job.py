"""The ``crease cycle`` job: the hysteresis loop of paper Fig. 2 (stages in ``crease.scenarios.cycle.stages``).

config -> furrow mesh and model -> the furrow branch to d_b -> the crease on the inclusion mesh (seed,
jump, deflate, re-inflate to d0) -> back to the furrow and re-inflated -> records -> run directory
(``crease.job``: checkpoint after every stage, summary last) -> fits (``crease.analysis.cycle``) and
figure (``crease.plots.cycle``) from the saved branch.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np
import xarray as xr

from crease import io
from crease.errors import ConvergenceError
from crease.fold.observables import fold_observables
from crease.job import Job
from crease.scenarios.cycle.config import CycleConfig, tip_creased
from crease.scenarios.cycle.stages import (CreaseBranch, CycleRecord, crease_record, furrow_record,
                                           seed_state_index)

log = logging.getLogger(__name__)

KIND = "cycle"
BRANCH_CODES = {"furrow": 0, "crease": 1}
DIRECTION_CODES = {"deflate": 0, "inflate": 1}


def records_to_dataset(records: list[CycleRecord], cfg: CycleConfig) -> xr.Dataset:
    """Cycle records (units ell, mu) -> ``branch.nc`` in SI units, one step per equilibrium in the order of
    the cycle."""
    ell, mu = cfg.ell, cfg.modulus

    def col(name, scale=1.0):
        return np.array([getattr(r, name) for r in records], dtype=float) * scale

    variables = {
        "d": (col("d", ell), "m", "deflection of the visible surface on the axis (the furrow's tip, the "
              "crease's cusp point C), positive inward"),
        "kappa": (col("kappa") / ell, "1/m", "tip curvature of the furrow (NaN on the crease: tip radius 0)"),
        "fold_length": (col("fold_length", ell), "m", "fold length L (0 on the furrow)"),
        "fold_reference_length": (col("fold_reference_length", ell), "m", "reference length X_C of the fold"),
        "pressure": (col("pressure", mu), "Pa", "inclusion pressure minus atmospheric"),
        "volume_fraction": (col("volume_fraction"), "1", "V / V0"),
        "energy": (col("energy", mu * ell**2), "J/m", "elastic energy of the whole body per unit depth"),
        "tip_stretch": (col("tip_stretch"), "1", "surface stretch at the furrow's tip (NaN on the crease)"),
        "min_eigenvalue": (col("min_eigenvalue"), "1", "lowest eigenvalue of the constrained Hessian in "
                           "units of mu/ell^2 (furrow; NaN where not computed)"),
        "edge_intensity": (col("edge_intensity", mu * np.sqrt(ell)), "Pa m^(1/2)",
                           "intensity K of the s^-1/2 traction at C (0 on the crease branch)"),
        "max_penetration": (col("max_penetration", ell), "m", "largest penetration of the symmetry line"),
        "max_tension": (col("max_tension", mu), "Pa", "largest tensile contact traction"),
        "dofs": (col("dofs"), "1", "degrees of freedom"),
        "branch": (np.array([BRANCH_CODES[r.branch] for r in records], dtype=float), "1",
                   "branch: 0 furrow, 1 crease"),
        "direction": (np.array([DIRECTION_CODES[r.direction] for r in records], dtype=float), "1",
                      "0 on deflation, 1 on re-inflation"),
    }
    parameters = {"ell": (ell, "m", "length unit: the gap between inclusion and free surface"),
                  "mu": (mu, "Pa", "shear modulus"), "radius": (cfg.radius * 1e-3, "m", "inclusion radius R"),
                  "wall_tension": (cfg.wall_tension, "N/m", "tension of the inclusion wall")}
    ds = io.branch_dataset(KIND, [r.step for r in records], variables, parameters=parameters,
                           attrs={"geometry": "plane", "material": cfg.material}, step_name="equilibrium along the cycle")
    for name, codes in (("branch", BRANCH_CODES), ("direction", DIRECTION_CODES)):
        ds[name] = ds[name].astype(np.int8)
        ds[name].attrs.update(flag_values=np.array(list(codes.values()), dtype=np.int8),
                              flag_meanings=" ".join(codes))
    return ds


#: V/V0 at which the inclusion counts as drained: a furrow still stable there ends the run
#: (``no_crease_before_drained``); below it the liquid is a thin film whose collapse the model does not follow
DRAINED = 0.1

PHASES = ("furrow", "seed", "jump", "deflate", "inflate", "return", "done")


class CycleRun:
    """The stages of the cycle as a resumable sequence of phases (``PHASES``).

    Every solved state is one checkpoint step (``crease.job``): the furrow's deflation steps, then each
    crease (those on the way from the seed to the crease of V_b are steps too, outside the cycle's records,
    ``in_cycle`` False). A step's controller says which phase comes next and holds what the phases
    found (``transition``), the crease's X_C, mesh grading and volume history; its state the crease's
    solution vector. The furrow's states (for the seed and the return) are kept in
    ``checkpoint/furrow_states.npz``. The return to the furrow is the last phase and is redone if
    interrupted."""

    def __init__(self, cfg: CycleConfig, job: Job, say):
        from crease.geometry.inclusion import inclusion_mesh
        from crease.scenarios.furrow.model import InclusionModel

        self.cfg, self.job, self.say = cfg, job, say
        dom = cfg.domain
        t = time.perf_counter()
        mesh = inclusion_mesh(dom, tip_size=cfg.tip_size, surface_size=cfg.surface_size,
                              refine_width=cfg.refine_width, order=2)
        self.furrow = InclusionModel(mesh=mesh, domain=dom, geometry="plane", wall_tension=cfg.wall_tension_nd,
                                     material=cfg.gel)
        self.timing: dict[str, float] = {"furrow_mesh_s": time.perf_counter() - t}
        self.records: list[CycleRecord] = []  # the cycle's states, in order
        self.path: list[CycleRecord] = []  # the creases from the seed to V_b
        self.furrow_states: np.ndarray | None = None  # the deflation's solution vectors and volumes
        self.furrow_volumes: np.ndarray | None = None
        self.furrow_count = 0  # deflation states of the furrow among the records
        self.transition: dict = {}
        self.stop = {"reason": "complete", "message": "the loop is closed"}
        self.phase = "furrow"
        self.step = 0  # checkpoint steps written
        self.crease = None
        self.history: list[tuple[float, float]] = []
        self.resumed_from: int | None = None

    # --- checkpoint ----------------------------------------------------------------------------------
    @property
    def _states_file(self) -> Path:
        return self.job.run.checkpoint / "furrow_states.npz"

    def controller(self) -> dict:
        c = self.crease
        return {"phase": self.phase, "transition": self.transition, "stop": self.stop, "timing": self.timing,
                "furrow_count": self.furrow_count, "history": self.history,
                "crease": None if c is None else {"xc": c.fold_reference_length, "grading": asdict(c.mesh_options),
                                                  "ndof": c.ndof}}

    def save(self, rec: CycleRecord, *, in_cycle: bool, state: dict[str, np.ndarray] | None) -> None:
        if in_cycle:
            self.records.append(rec)
        else:
            self.path.append(rec)
        self.job.checkpoint.save(self.step, {**rec.to_dict(), "in_cycle": in_cycle}, state, self.controller())
        self.step += 1

    def save_crease(self, rec: CycleRecord, *, in_cycle: bool) -> None:
        self.history = self.walk.history[-2:]
        self.save(rec, in_cycle=in_cycle, state=self._crease_state())

    def _crease_state(self) -> dict[str, np.ndarray]:
        c = self.crease
        return {"vec": c.vec.copy(), "volume": np.array(c.model.v_target.Get())}

    def restore(self, res) -> None:
        """Go on from the checkpoint ``res`` (``crease.job.Resume``)."""
        from crease.geometry.grading import FoldGrading
        from crease.scenarios.furrow.crease import InclusionCrease

        ctl = res.controller
        for r in res.records:
            rec = CycleRecord(**{k: v for k, v in r.items() if k != "in_cycle"})
            (self.records if r["in_cycle"] else self.path).append(rec)
        self.step = res.step + 1
        self.phase, self.transition, self.stop = ctl["phase"], ctl["transition"], ctl["stop"]
        self.timing.update(ctl["timing"])
        self.furrow_count = ctl["furrow_count"]
        self.history = [tuple(h) for h in ctl["history"]]
        with np.load(self._states_file) as f:
            self.furrow_states, self.furrow_volumes = f["states"].copy(), f["volumes"].copy()
        if ctl["crease"] is not None:
            c = ctl["crease"]
            crease = InclusionCrease(self.cfg.domain, c["xc"], FoldGrading(**c["grading"]), material=self.cfg.gel,
                                     wall_tension=self.cfg.wall_tension_nd)
            if crease.ndof != c["ndof"]:  # rebuilt on the mesh it was solved on, or the run restarts
                raise ConvergenceError(f"the checkpointed crease (X_C = {c['xc']:g} ell) meshed to {crease.ndof} "
                                       f"DOFs, not {c['ndof']}: run again with --force", reason="resume")
            crease.vec[:] = res.state["vec"]
            crease.model.v_target.Set(float(res.state["volume"]))
            self.crease = crease
            self.walk = CreaseBranch(crease, ratio=self.cfg.fold_step)
            self.walk.history = list(self.history)
        else:
            self.furrow.state.vec.FV().NumPy()[:] = res.state["vec"]
        self.resumed_from = res.step
        self.say(f"resuming from checkpoint step {res.step} (next: {self.phase})")

    # --- the phases ----------------------------------------------------------------------------------
    def run(self) -> None:
        while self.phase != "done":
            t = time.perf_counter()
            phase = self.phase
            try:
                getattr(self, f"_{phase}")()
            except ConvergenceError as exc:
                if phase in ("furrow", "return"):
                    raise
                if phase == "deflate":  # beyond V_b the crease branch is shown only: the loop goes on
                    self._end_deflation(exc)
                else:
                    self.stop = {"reason": "crease_failure", "message": f"{phase}: {exc}"}
                    self.phase = "done"
            key = f"{phase}_s"
            self.timing[key] = self.timing.get(key, 0.0) + time.perf_counter() - t

    def _furrow(self) -> None:
        """1. The furrow branch to its end (the first minimum of V, a loss of stability or the tip folding,
        whichever first): d_b, V_b."""
        from crease.scenarios.furrow.branch import FurrowBranch

        cfg, furrow = self.cfg, self.furrow
        branch = FurrowBranch(furrow, final_volume=DRAINED, max_curvature=1e4, initial_step=min(0.02, cfg.max_step),
                              max_step=cfg.max_step, min_step=1e-6, max_steps=500, control="tip",
                              stop_at_volume_minimum=True)
        states = [furrow.state.vec.FV().NumPy().copy()]
        recs = [branch.observe(0, 1.0, 0)]

        def furrow_step(rec):
            recs.append(rec)
            states.append(furrow.state.vec.FV().NumPy().copy())
            self.say(f"furrow: step {rec.step}, V/V0 {rec.volume_fraction:.4f}, d/ell {rec.d:.4f}, "
                     f"kappa*ell {rec.kappa:.3g}")

        end = branch.run(prev=recs[0], on_step=furrow_step)
        self.transition["furrow_last"] = furrow_last(recs[-1], end)
        if branch.control_turns:  # tip control stalled before a minimum of V: the furrow went on in V
            self.transition["furrow_control_turns"] = branch.control_turns
        self.furrow_states = np.array(states)
        self.furrow_volumes = np.array([r.volume for r in recs])
        self._states_file.parent.mkdir(parents=True, exist_ok=True)
        io.write_npz_atomic(self._states_file, states=self.furrow_states, volumes=self.furrow_volumes)
        self.furrow_count = len(recs)
        unfolded = self._last_unfolded(end, recs)
        if end.reason == "volume_minimum":
            k_b = int(np.argmin([r.volume_fraction for r in recs]))
        elif end.reason == "loss_of_stability":
            k_b = len(recs) - 2  # the last stable state
        elif unfolded is not None and self._tip_creased(end, recs[unfolded]):
            k_b = unfolded  # the last state before the tip folded
        else:
            k_b = None
        if k_b is None:
            reason = "no_crease_before_drained" if end.reason == "target_reached" else end.reason
            self.stop = {"reason": reason, "message": (
                f"the inclusion drained (V/V0 = {DRAINED:g}) before the furrow ended: no crease forms"
                if reason == "no_crease_before_drained" else f"the furrow branch ended by {end.reason}: {end.message}")}
            self.phase = "done"
        else:
            rb = recs[k_b]
            self.transition.update(d_b=rb.d, volume_fraction_b=rb.volume_fraction, kappa_ell_at_db=rb.kappa,
                                   furrow_end=end.reason)
            self.say(f"furrow ends ({end.reason}) at d_b/ell = {rb.d:.5f}, V/V0 = {rb.volume_fraction:.5f}")
            self.transition["seed_state"] = seed_state_index([r.tip_stretch for r in recs[:k_b + 1]],
                                                             cfg.seed_tip_stretch)
            self.phase = "seed"
        ndof = furrow.space.ndof
        # the states are in furrow_states.npz: a step's own state only where the run resumes, the last
        for i, (r, vec) in enumerate(zip(recs, states)):
            self.save(furrow_record(i, r, "deflate", ndof), in_cycle=True,
                      state={"vec": vec} if i == len(recs) - 1 else None)

    @staticmethod
    def _last_unfolded(end, recs) -> int | None:
        """The index in ``recs`` of the last state before the fold that ended the furrow: the one before
        the last (which folded), or the last itself where the fold was found by a stall beyond it (the
        stop names it, ``last_unfolded_step``); None if there is none."""
        step = end.details.get("last_unfolded_step") if end.details else None
        if step is not None and recs and recs[-1].step == step:
            return len(recs) - 1
        return len(recs) - 2 if len(recs) > 1 else None

    @staticmethod
    def _tip_creased(end, last) -> bool:
        """The furrow ended by its tip folding at the creasing compression (``tip_creased``)."""
        return (end.reason == "surface_folding" and end.where is not None and last is not None
                and tip_creased(end.where[0], last.tip_stretch))

    def _seed(self) -> None:
        """2. A first crease seeded on a furrow state less compressed than the creasing threshold, its
        volume found by K = 0."""
        from crease.fold.creased import solved_on_a_mesh
        from crease.fe.materials import MooneyRivlin, NeoHookean
        from crease.geometry.grading import mesh_variants
        from crease.scenarios.furrow.crease import SEED_LAYER, SEED_TIP, InclusionCrease

        cfg, furrow = self.cfg, self.furrow
        i_seed = self.transition["seed_state"]
        furrow.state.vec.FV().NumPy()[:] = self.furrow_states[i_seed]
        furrow.v_target.Set(float(self.furrow_volumes[i_seed]))

        # Mooney-Rivlin is seeded as the neo-Hookean solid, which it is in plane strain up to the discrete
        # C2 (J - 1)^2, and carried to its own energy at K = 0 (as crease fold seeds every material,
        # crease.scenarios.block.model.solve_crease): on the default cycle the neo-Hookean seed carried to
        # it took 3 minutes, the seed of Mooney-Rivlin itself had not converged after 9
        seed_material = NeoHookean(mu=cfg.gel.mu) if isinstance(cfg.gel, MooneyRivlin) else cfg.gel

        def seeded(grading):
            push = replace(grading, tip_size=max(SEED_TIP, grading.tip_size),  # coarser at T, finer in the layer
                           layer_size=min(SEED_LAYER, grading.layer_size))
            crease = InclusionCrease(cfg.domain, cfg.seed_fold_length, push, material=seed_material,
                                     wall_tension=cfg.wall_tension_nd)
            crease.seed_from(furrow)
            crease.solve_equilibrium()
            return crease.carried_to(grading=grading, material=cfg.gel)

        crease = solved_on_a_mesh(mesh_variants(cfg.crease_grading), seeded,
                                  f"the seed of X_C = {cfg.seed_fold_length:g} ell")
        self.say(f"crease seeded at X_C = {cfg.seed_fold_length:g} ell: V/V0 = {crease.volume_fraction:.5f}")
        self.crease = crease
        self.walk = CreaseBranch(crease, ratio=cfg.fold_step)
        self.phase = "jump"
        self._after_crease(crease_record(len(self.records), crease, "deflate"))

    def _deflate(self) -> None:
        """3-4. The fold grown (X_C up by ``fold_step``): first until V falls to V_b, the crease the furrow
        snaps to at d_b (the states on the way, at V > V_b, are not visited on deflation: the re-inflation
        retraces them), then on the crease branch to ``final_volume``; ``_after_crease`` tells the two
        phases apart."""
        self.crease = self.walk.grow()
        self._after_crease(crease_record(len(self.records), self.crease, "deflate"))

    _jump = _deflate

    def _end_deflation(self, exc: ConvergenceError) -> None:
        """End the deflation beyond V_b, whose next crease failed, at the last crease recorded, and
        re-inflate from it (``transition["deflation_end"]``). A failed ``grow`` leaves that crease as it was
        (``carried_to`` solves a new model on its own mesh); the walk may have moved on to a crease of a
        halved step, which is no record, so it is set back. Its checkpoint step is written again with the
        new phase."""
        c, rec = self.crease, self.records[-1]
        self.transition["deflation_end"] = {
            "volume_fraction": rec.volume_fraction, "fold_reference_length": rec.fold_reference_length,
            "reason": " ".join(str(exc).split())}
        self.say(f"the deflation on the crease branch ends at V/V0 = {rec.volume_fraction:.5f}, "
                 f"X_C = {rec.fold_reference_length:.5g} ell (the next crease did not converge); re-inflating")
        self.walk.crease, self.walk.history = c, list(self.history)
        self.phase = "inflate"
        self.job.checkpoint.save(self.step - 1, {**rec.to_dict(), "in_cycle": True}, self._crease_state(),
                                 self.controller())

    def _inflate(self) -> None:
        """5. Re-inflate on the crease branch (X_C shrinking) until L < ``min_fold_length``."""
        self.crease = self.walk.shrink()
        self._after_crease(crease_record(len(self.records), self.crease, "inflate"))

    def _after_crease(self, rec: CycleRecord) -> None:
        """Decide the next phase from the crease just solved, and checkpoint it."""
        cfg, tr = self.cfg, self.transition
        v, in_cycle = rec.volume_fraction, True
        if self.phase == "jump":
            if v > tr["volume_fraction_b"]:
                in_cycle = False
            else:
                tr["fold_length_at_db"] = fold_length_at_volume(self.path + [rec], tr["volume_fraction_b"])
                self.say(f"the crease at V_b: L = {rec.fold_length:.4g} ell; refining C and T to {cfg.refined_size:g} X_C")
                tr["crease_at_db"] = self._refined(self.crease)
                self.phase = "deflate"
        if self.phase == "deflate" and in_cycle and v <= cfg.final_volume:
            self.phase = "inflate"
            self.walk.history = self.walk.history[-2:]
        elif self.phase == "inflate" and rec.fold_length <= cfg.min_fold_length:
            self.phase = "return"
        self.save_crease(rec, in_cycle=in_cycle)

    def _refined(self, crease) -> dict:
        try:
            return refined_crease_fits(crease, self.cfg.refined_size)
        except ConvergenceError as exc:
            return {"exponent": None, "reason": f"the refined crease did not converge: {exc}"}

    def _return(self) -> None:
        """6. The furrow at the volume where the fold vanished (its tip radius jumps from 0 to a finite
        value), re-inflated in V to V0."""
        from crease.analysis.cycle import fold_vanishing_volume
        from crease.scenarios.furrow.branch import FurrowBranch

        cfg, furrow = self.cfg, self.furrow
        v0 = fold_vanishing_volume(self.records)
        deflation = self.records[: self.furrow_count]
        above = [i for i, r in enumerate(deflation) if r.volume_fraction >= v0]
        furrow.state.vec.FV().NumPy()[:] = self.furrow_states[above[-1] if above else 0]
        back = FurrowBranch(furrow, final_volume=1.0, max_curvature=1e4, initial_step=0.02, max_step=cfg.max_step,
                            min_step=1e-6, max_steps=500, control="volume", start_volume=v0)
        back.set_load(v0)
        rep = back.solver.solve()
        rec0 = back.observe(0, v0, rep.iterations)
        inflate = [rec0]
        back.run(prev=rec0, on_step=inflate.append)
        ndof = furrow.space.ndof
        self.records += [furrow_record(len(self.records) + i, r, "inflate", ndof) for i, r in enumerate(inflate)]
        self.transition["tip_radius_jump_at_d0"] = 1.0 / rec0.kappa if rec0.kappa > 0 else None
        self.say(f"back on the furrow at V/V0 = {v0:.5f} (tip radius {1 / rec0.kappa:.3g} ell), re-inflated to V0")
        self.phase = "done"


def run_cycle(config: CycleConfig | None = None, out: str | Path = "runs/cycle", *, threads: int = 2,
              force: bool = False, progress=None) -> dict:
    """Run the cycle of ``config`` into the run directory ``out`` (resuming an interrupted one); returns
    the summary. ``progress``: a callable taking one line of text (default: the log)."""
    from crease.analysis.cycle import analyse_cycle
    from crease.plots.cycle import cycle_figure

    cfg = config or CycleConfig()
    t_start = time.perf_counter()
    job = Job.of(KIND, cfg, out, force=force, threads=threads)
    with job:
        if (summary := job.done()) is not None:
            return summary
        run = CycleRun(cfg, job, progress or (lambda text: log.info("%s", text)))
        resumed = job.resume()
        if resumed is not None:
            run.restore(resumed)
        run.run()
        records, transition, timing = run.records, dict(run.transition), run.timing
        transition.pop("seed_state", None)
        io.write_dataset_atomic(job.run.branch, records_to_dataset(records, cfg))
        ds = io.read_dataset(job.run.branch)
        fits, found = analyse_cycle(ds)
        transition.update(found)
        job.run.figures.mkdir(exist_ok=True)
        cycle_figure(ds, fits, transition, job.run.figures / "cycle.png")
        timing["wall_s"] = time.perf_counter() - t_start
        summary = {"kind": KIND, "stop_reason": run.stop["reason"], "stop_message": run.stop["message"],
                   "fits": fits, "transition": transition, "steps": len(records),
                   "case": f"R/ell = {cfg.radius / cfg.gap:.4g}, plane strain, {cfg.material}, wall tension "
                           f"{cfg.wall_tension:g} N/m, no surface tension (the paper's crease has none)",
                   "units": {"length": "ell", "ell_m": cfg.ell, "mu_Pa": cfg.modulus},
                   "resumed_from_step": run.resumed_from,
                   "timing": timing, "versions": io.versions()}
        return job.finish(summary)


def furrow_last(rec, end) -> dict:
    """The furrow's last state and how its branch ended (``transition.furrow_last``): where a run ends
    without a crease, its measured reason (the wall's hoop stretch, an element's det F, the tip stretch).
    The branch's stop is ``stop_reason`` (not ``reason``, which a study reads as why a number beside it
    is not determined)."""
    return {"stop_reason": end.reason, "volume_fraction": rec.volume_fraction, "d_over_ell": rec.d,
            "kappa_ell": rec.kappa, "tip_stretch": rec.tip_stretch, "wall_min_stretch": rec.wall_min_stretch,
            "min_det_F": rec.min_det_F, "foot_min_det_F": rec.foot_min_det_F,
            "min_surface_stretch": rec.min_surface_stretch,
            "where": list(end.where) if end.where is not None else None}


def fold_length_at_volume(path: list[CycleRecord], volume_fraction: float) -> float:
    """L at V/V0 = ``volume_fraction`` on a path of creases (interpolated between the two that bracket it,
    L^2 linear in V as the fold-length law has it)."""
    V = np.array([r.volume_fraction for r in path])
    L2 = np.array([r.fold_length for r in path]) ** 2
    o = np.argsort(V)
    return float(np.sqrt(np.interp(volume_fraction, V[o], L2[o])))


def refined_crease_fits(crease, size: float) -> dict:
    """Refine C and T of ``crease`` a decade at a time down to ``size`` X_C (K = 0 again on each mesh),
    measuring on each mesh how the stretches near T approach the fold solution (SP) (``tip_stretch_error``),
    then fit the cusp above C and the traction along T-C
    (``crease.analysis.block.cusp_fits``)."""
    from crease.analysis.block import cusp_fits

    model = crease
    g = model.mesh_options
    cusp, tip = g.cusp_size, g.tip_size
    levels = [{"tip_size": tip, "cusp_size": cusp, "tip_stretch_error": tip_stretch_error(model),
               "volume_fraction": model.volume_fraction}]
    while cusp > size * (1 + 1e-9) or tip > size * (1 + 1e-9):
        cusp, tip = max(cusp / 10, size), max(tip / 10, size)
        model = model.carried_to(grading=replace(g, cusp_size=cusp, tip_size=tip))
        levels.append({"tip_size": tip, "cusp_size": cusp, "tip_stretch_error": tip_stretch_error(model),
                       "volume_fraction": model.volume_fraction})
    ob = fold_observables(model)
    o, t = np.argsort(ob.profile_x), np.argsort(ob.traction_distance)
    step = xr.Dataset({"profile_x": ("p", ob.profile_x[o]), "profile_y": ("p", ob.profile_y[o]),
                       "traction_distance": ("c", ob.traction_distance[t]), "traction": ("c", ob.traction[t]),
                       "fold_length": ob.fold_length})
    fits = cusp_fits(step)
    m = model.contact_metrics()
    return {**fits, "fold_length": ob.fold_length, "volume_fraction": model.volume_fraction,
            "max_penetration": m.max_penetration, "max_tension": m.max_tension, "dofs": model.ndof,
            "cusp_size": cusp, "tip_size": tip, "refinement": levels}


def tip_stretch_error(model) -> float:
    """RMS deviation of the principal stretches from (SP)'s sqrt2 and 1/sqrt2 at R = 1e-4 ... 1e-3 X_C
    from T, on the rays Theta = pi/8, pi/4, 3 pi/8."""
    from crease.fold.observables import tip_fields

    R = model.fold_reference_length * np.logspace(-4, -3, 5)
    e = []
    for angle in (np.pi / 8, np.pi / 4, 3 * np.pi / 8):
        st = tip_fields(model, R, angle=angle).stretches
        e += [st[:, 0] / np.sqrt(2) - 1, st[:, 1] * np.sqrt(2) - 1]
    return float(np.sqrt(np.mean(np.square(e))))
