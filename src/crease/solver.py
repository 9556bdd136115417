"""Newton's method: the shared implementation lives in ``crease.fe.newton``."""

from crease.fe.newton import Border, Newton, NewtonOptions, NewtonReport, set_boundary_values

NewtonSolver = Newton

__all__ = ["Border", "Newton", "NewtonOptions", "NewtonReport", "NewtonSolver", "set_boundary_values"]
