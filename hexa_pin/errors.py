"""One exception family for everything hexa-pin refuses.

Every message names the offending value and what is allowed, so that the CLI can print it
as a single line (exit status 2) and an API user can catch one base class.
"""

from __future__ import annotations


class HexaPinError(Exception):
    """Base class of every error hexa-pin raises on purpose: catch it to handle anything
    hexa-pin refuses. The subclasses say what kind: InvalidDesignError and InvalidInputError
    (both also ValueError), UnreachablePoseError, SingularPoseError, ConvergenceError,
    ModelFileError, VerificationError, OutputInUseError, MissingDependencyError.

    Args:
        message: one line naming the offending value and what is allowed (and, where it
            helps, the fix); the CLI prints it as it is, with exit status 2.
    """


class InvalidDesignError(HexaPinError, ValueError):
    """A design vector or physical parameter outside what the mechanism allows."""


class InvalidInputError(HexaPinError, ValueError):
    """A malformed argument: wrong shape, not finite, not a rotation, unknown option."""


class UnreachablePoseError(HexaPinError):
    """A platform pose that the legs of the design cannot reach."""


class SingularPoseError(HexaPinError):
    """A pose at (or numerically at) a serial or parallel singularity."""


class ConvergenceError(HexaPinError):
    """An iterative solver (forward kinematics, projection) did not converge."""


class ModelFileError(HexaPinError):
    """A model, closure, run or checkpoint file that is missing, malformed or inconsistent."""


class VerificationError(HexaPinError):
    """A cross-check between two independent methods exceeded its tolerance."""


class OutputInUseError(HexaPinError):
    """An output folder or file that another process is writing (it holds the lock)."""


class MissingDependencyError(HexaPinError):
    """An optional package that a feature needs is not installed; the message says how."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread (`hexa_pin.cli`) so that a command ends as on
    Ctrl-C: its outputs consistent, its last checkpoint written, then exit status 143."""


def interruption(exc: KeyboardInterrupt) -> tuple[int, str]:
    """(exit status, word) for an interrupt: 143 "terminated" for SIGTERM, else 130
    "interrupted" (128 + the signal's number, as shells report it)."""
    return (143, "terminated") if isinstance(exc, Terminated) else (130, "interrupted")


def require(module: str, extra: str, feature: str) -> object:
    """Import optional `module` for `feature`, or raise MissingDependencyError naming the
    one-line install (`pip install "hexa-pin[extra]"`)."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingDependencyError(
            f"{feature} needs {module.split('.')[0]}: pip install \"hexa-pin[{extra}]\""
        ) from None
