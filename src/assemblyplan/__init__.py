"""assemblyplan: can an assembly of rigid parts be taken apart by translations, and how?

The reference implementation of Schwarzer, Schweikard and Joskowicz, "Efficient Linear
Unboundedness Testing: Algorithm and Applications to Translational Assembly Planning"
(IJRR 19(9), 2000). The front door is :func:`load`, :func:`plan` and :func:`verify`
(:mod:`assemblyplan.api`); the certified linear unboundedness test of §3 is here too.

Names are imported lazily, so that ``import assemblyplan`` is cheap and the command line can
configure the process (BLAS threads) before numpy loads.

Examples
--------
>>> import assemblyplan
>>> callable(assemblyplan.plan), callable(assemblyplan.verify), callable(assemblyplan.load)
(True, True, True)
>>> abs(assemblyplan.unboundedness_test([[1.0, 0.0], [-1.0, 0.0]]).direction).round(9).tolist()
[0.0, 1.0]
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_LAZY = {
    "load": "assemblyplan.api",
    "plan": "assemblyplan.api",
    "verify": "assemblyplan.api",
    "Assembly": "assemblyplan.problem",
    "Plan": "assemblyplan.plans",
    "Verdict": "assemblyplan.plans",
    "unboundedness_test": "assemblyplan.lp.unboundedness",
    "check_result": "assemblyplan.lp.unboundedness",
    "feasible_point": "assemblyplan.lp.feasibility",
    "UStatus": "assemblyplan.lp.outcome",
    "UnboundednessResult": "assemblyplan.lp.outcome",
    "LPStatus": "assemblyplan.lp.status",
    "Tolerance": "assemblyplan.tolerance",
    "InputError": "assemblyplan.errors",
}

__all__ = [
    "Assembly",
    "InputError",
    "LPStatus",
    "Plan",
    "Tolerance",
    "UStatus",
    "UnboundednessResult",
    "Verdict",
    "check_result",
    "feasible_point",
    "load",
    "plan",
    "unboundedness_test",
    "verify",
]

if TYPE_CHECKING:
    from assemblyplan.api import load, plan, verify
    from assemblyplan.errors import InputError
    from assemblyplan.lp.feasibility import feasible_point
    from assemblyplan.lp.outcome import UnboundednessResult, UStatus
    from assemblyplan.lp.status import LPStatus
    from assemblyplan.lp.unboundedness import check_result, unboundedness_test
    from assemblyplan.plans import Plan, Verdict
    from assemblyplan.problem import Assembly
    from assemblyplan.tolerance import Tolerance


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'assemblyplan' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*__all__, "__version__"])
