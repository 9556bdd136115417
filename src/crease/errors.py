"""Exceptions raised by crease: every failure names what went wrong and where."""


class CreaseError(Exception):
    """Base class of all crease errors."""


class ConfigError(CreaseError, ValueError):
    """A parameter is outside its allowed range; the message names it and the range."""


class ConvergenceError(CreaseError, RuntimeError):
    """A nonlinear solve did not converge; the message says which step and why."""

    def __init__(self, message: str, *, step: int | None = None, reason: str = "solver failure"):
        super().__init__(message)
        self.step = step
        self.reason = reason


class ImageError(CreaseError, ValueError):
    """An image cannot be read or analysed; the message names the file and frame."""


class WriteError(CreaseError, OSError):
    """A result file could not be written (full disk, file-size limit, permissions); names the file."""
