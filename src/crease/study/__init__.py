"""Studies: one scenario over a grid of its parameters on Dask, one run directory per point.

``crease.study.config`` reads and checks a study file, ``crease.study.runner`` runs its points (a
LocalCluster, or the scheduler of an existing cluster) and ``crease.study.dataset`` combines their
summaries into one xarray dataset indexed by the parameters (docs/study.md).
"""
