"""Threads: NGSolve's task threads for assembly, and one thread for the BLAS under the direct solvers.

The BLAS threads under UMFPACK change the round-off of a factorisation with their number, and they
collapse when another process holds a core (one 20k-DOF factorisation: 0.3 s alone, up to 10 s beside a
busy process); one BLAS thread gives the same results on every machine and holds up when the machine
is shared, as a Dask worker's is.
"""

from __future__ import annotations

from crease.errors import ConfigError

MAX_THREADS = 256


def check_threads(threads) -> int:
    """``threads`` as an int in [1, MAX_THREADS], or a one-line ``ConfigError`` naming ``--threads``."""
    if isinstance(threads, bool) or not isinstance(threads, int) or not 1 <= threads <= MAX_THREADS:
        raise ConfigError(f"--threads must be an integer in [1, {MAX_THREADS}] (got {threads})")
    return threads


def set_threads(threads: int) -> None:
    """Assemble with ``threads`` NGSolve threads; limit every loaded BLAS to one thread."""
    import ngsolve as ngs
    import scipy.sparse.linalg  # noqa: F401 - load scipy's BLAS so that the limit covers it too
    from threadpoolctl import threadpool_limits

    ngs.SetNumThreads(check_threads(threads))
    threadpool_limits(limits=1, user_api="blas")
