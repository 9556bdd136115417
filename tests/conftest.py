import os
import warnings

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "agg")


@pytest.fixture
def rng():
    return np.random.default_rng(20170613)


@pytest.fixture(scope="session", autouse=True)
def _ngsolve_threads():
    try:
        import ngsolve as ngs
    except ImportError:  # pragma: no cover
        return
    from crease.fe.parallel import set_threads

    set_threads(2)


@pytest.fixture
def raise_on_fp_errors():
    """Floating-point errors raise (for tests that fit or analyse data: no silent NaN or inf):
    numpy's invalid/divide/overflow raise, and any RuntimeWarning (scipy's included) is an error."""
    with np.errstate(all="raise", under="ignore"), warnings.catch_warnings():
        warnings.filterwarnings("error", category=RuntimeWarning)
        yield
