"""Experiments into the same analysis as simulations: shadowgraph profiles and tracked particles.

- :mod:`crease.experiment.images`: image sequences (TIFF stacks, folders of PNG/TIFF; 8/16 bit).
- :mod:`crease.experiment.shadowgraph`: per frame the gel-air edge (sub-pixel contour), the tip, the
  deflection ``d`` and the tip curvature ``kappa`` (model-free local fit at the tip, blur-corrected),
  with the cusp-curve (similarity-shape) fit beside it (``kappa_cusp``, ``a``).
- :mod:`crease.experiment.particles`: particle location and linking (trackpy), displacement field, fold
  length ``L``.
- :mod:`crease.experiment.sequence`: an analysed sequence -> a run directory (``branch.nc``,
  ``summary.json`` with the fits of :mod:`crease.analysis.furrow`, figures), and overlays of several runs.
- :mod:`crease.experiment.synthetic`: synthetic shadowgraphs and particle images with ground truth.
- :mod:`crease.analysis.honest`: the fits written only where determined (``null`` with a reason).
- :mod:`crease.experiment.checks`: allowed ranges of the options, writable output folders.

Command line: ``crease analyze shadowgraph|particles`` and ``crease synth shadowgraph|particles``.
User guide: ``docs/experiment.md``.
"""

__all__ = [
    "FoldMeasurement", "FrameResult", "ImageSequence", "ParticleOptions", "ShadowgraphOptions",
    "analyse_frame", "analyse_particles", "analyse_shadowgraph", "find_edge", "measure_fold",
    "open_sequence", "track_particles",
]

#: where each name lives: imported on first use (the modules import scipy; the command line imports
#: this package for its shared options, and a simulation command needs none of them)
_HOMES = {
    "ImageSequence": "images", "open_sequence": "images",
    "FoldMeasurement": "particles", "ParticleOptions": "particles", "measure_fold": "particles",
    "track_particles": "particles",
    "FrameResult": "shadowgraph", "ShadowgraphOptions": "shadowgraph", "analyse_frame": "shadowgraph",
    "find_edge": "shadowgraph",
    "analyse_shadowgraph": "sequence", "analyse_particles": "sequence", "overlay_figure": "sequence",
}


def __getattr__(name: str):
    if name in _HOMES:
        import importlib

        return getattr(importlib.import_module(f"crease.experiment.{_HOMES[name]}"), name)
    raise AttributeError(name)
