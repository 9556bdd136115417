"""crease: elastic creases and furrows (Karpitschka, Eggers, Pandey & Snoeijer, PRL 2017)."""

from crease.errors import ConfigError, ConvergenceError, CreaseError

__version__ = "0.1.0"

__all__ = ["ConfigError", "ConvergenceError", "CreaseError", "__version__", "run_furrow"]


def __getattr__(name: str):
    # The solver imports NGSolve (slow); load it only when asked for.
    if name == "run_furrow":
        from crease.scenarios.furrow.job import run_furrow

        return run_furrow
    raise AttributeError(name)
