"""The exception vocabulary of assemblyplan.

Exceptions are for misuse and bad input only; every outcome of an algorithm (bounded, empty,
numerical trouble, interlocked, unknown) is a status value, never an exception.

Examples
--------
>>> from assemblyplan.errors import InputError
>>> issubclass(InputError, ValueError)
True
"""

from __future__ import annotations

__all__ = ["AssemblyPlanError", "InputError", "SolverError", "VerificationError"]


class AssemblyPlanError(Exception):
    """Base class of every error raised by assemblyplan."""


class InputError(AssemblyPlanError, ValueError):
    """Bad input: the message names the argument (or file, part) and the fault."""


class SolverError(AssemblyPlanError, RuntimeError):
    """The LP back end itself failed to load a model (never a verdict on the model)."""


class VerificationError(AssemblyPlanError, RuntimeError):
    """A planner produced a plan that the independent verifier rejects: an internal error."""
