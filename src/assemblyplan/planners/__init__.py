"""The planner registry: a name, a frozen options dataclass and one ``solve`` per planner.

In the style of networkx's flow package: the front door (:func:`assemblyplan.api.plan`)
picks a planner by name, builds its options from keyword arguments, and calls
``solve(problem, options, budget) -> Outcome`` (:mod:`assemblyplan.planners.base`). Every
planner owns its parameters (compare OMPL's ``Planner::declareParam``): an option that the
chosen planner does not have is an error naming the option and the planner, never ignored.

Built in:

``translational``
    Complete translational disassembly (paper §4.3, §5.3): the group-move search for
    orthogonal (sub)assemblies, the D-node search otherwise; decoupling and peeling.
``dnodes``
    The same with the D-node search everywhere (paper §4.3).
``moves``
    The same with the group-move search everywhere (orthogonal assemblies only).
``mhanded``
    One-shot m-handed motions, taken apart recursively (paper §4.2).

Modules are imported when a planner is first used, so ``import assemblyplan`` stays cheap.

Examples
--------
>>> from assemblyplan import planners
>>> planners.names()
('translational', 'dnodes', 'moves', 'mhanded')
>>> planners.make_options("dnodes", order="depth").order
'depth'
>>> planners.make_options("translational", min_hands=True)
Traceback (most recent call last):
...
assemblyplan.errors.InputError: option 'min_hands' does not apply to planner 'translational' \
(its options: order, reduction, unbounded_test, decoupling, peeling)
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, fields
from typing import Any

from assemblyplan.errors import InputError

__all__ = ["PlannerInfo", "get", "make_options", "names", "option_names", "register"]


@dataclass(frozen=True)
class PlannerInfo:
    """One registry entry: where the planner's options class and ``solve`` live."""

    name: str
    module: str
    options: str
    solve: str
    summary: str

    def load(self) -> tuple[type, Any]:
        """The options dataclass and the ``solve`` function (imports the module)."""
        mod = importlib.import_module(self.module)
        return getattr(mod, self.options), getattr(mod, self.solve)


_REGISTRY: dict[str, PlannerInfo] = {}


def register(name: str, module: str, options: str, solve: str, summary: str) -> None:
    """Add a planner: ``module.options`` is its frozen options dataclass, ``module.solve``
    its ``solve(problem, options, budget) -> Outcome``."""
    if name in _REGISTRY:
        raise ValueError(f"a planner named {name!r} is registered already")
    _REGISTRY[name] = PlannerInfo(name, module, options, solve, summary)


def names() -> tuple[str, ...]:
    """The registered planners, in order of registration."""
    return tuple(_REGISTRY)


def get(name: str) -> PlannerInfo:
    """The entry of a planner; :class:`InputError` listing the names for an unknown one."""
    try:
        return _REGISTRY[name]
    except KeyError:
        raise InputError(
            f"unknown planner {name!r}; choose one of {', '.join(_REGISTRY)}"
        ) from None


def option_names(name: str) -> tuple[str, ...]:
    """The options of a planner, in the order of its dataclass."""
    return tuple(f.name for f in fields(get(name).load()[0]))


def make_options(name: str, **options: Any) -> Any:
    """The options of planner ``name`` from keyword arguments (defaults for the rest).

    Raises
    ------
    InputError
        For an option the planner does not have, or a value it does not accept.
    """
    cls, _ = get(name).load()
    known = [f.name for f in fields(cls)]
    for key in options:
        if key not in known:
            raise InputError(
                f"option {key!r} does not apply to planner {name!r} "
                f"(its options: {', '.join(known) or 'none'})"
            )
    try:
        return cls(**options)
    except (TypeError, ValueError) as exc:
        raise InputError(f"planner {name!r}: {exc}") from None


register(
    "translational",
    "assemblyplan.planners.sequential",
    "TranslationalOptions",
    "solve_translational",
    "coordinated straight-line moves, complete disassembly: group moves when orthogonal, "
    "the D-node search otherwise (paper §4.3, §5.3)",
)
register(
    "dnodes",
    "assemblyplan.planners.sequential",
    "DNodeOptions",
    "solve_dnodes",
    "the D-node search over configuration-space cells everywhere (paper §4.3)",
)
register(
    "moves",
    "assemblyplan.planners.sequential",
    "MovesOptions",
    "solve_moves",
    "exact group moves along the axes (orthogonal assemblies)",
)
register(
    "mhanded",
    "assemblyplan.planners.oneshot",
    "MHandedOptions",
    "solve_mhanded",
    "one simultaneous one-shot motion per step, fewest hands (paper §4.2)",
)
