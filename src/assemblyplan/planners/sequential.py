"""The translational planners of the registry: ``translational``, ``dnodes`` and ``moves``.

Sequences of coordinated straight-line moves (paper §4.3) taken apart completely (§5.3):
each planner is a frozen options dataclass and a ``solve(problem, options, budget)`` that
runs the split strategies of :mod:`assemblyplan.planners.split` (decoupling, peeling,
fallback) over the complete disassembly of :mod:`assemblyplan.planners.complete`. They
differ in the search every (sub)assembly gets: ``translational`` the group moves when it is
orthogonal and the D-node search otherwise, ``dnodes`` always the D-node search, ``moves``
always the group moves (orthogonal assemblies only).

Examples
--------
>>> from assemblyplan.budget import Budget
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.planners.base import Problem
>>> from assemblyplan.planners.sequential import DNodeOptions, solve_dnodes
>>> sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]
>>> asm = make_assembly("two", 2, [planar_part("A", sq(0)), planar_part("B", sq(1))])
>>> out = solve_dnodes(Problem(asm), DNodeOptions(order="depth"), Budget())
>>> out.verdict.value, out.tree.groups()
('disassemblable', [['A'], ['B']])
>>> DNodeOptions(order="sideways")
Traceback (most recent call last):
...
ValueError: order must be one of breadth, depth, best; got 'sideways'
"""

from __future__ import annotations

from dataclasses import dataclass

from assemblyplan.budget import Budget
from assemblyplan.errors import InputError
from assemblyplan.planners.base import Outcome, Problem
from assemblyplan.planners.split import SplitOptions, plan_split

__all__ = [
    "DNodeOptions",
    "MovesOptions",
    "TranslationalOptions",
    "solve_dnodes",
    "solve_moves",
    "solve_translational",
]

ORDERS = ("breadth", "depth", "best")
UNBOUNDED_TESTS = ("new", "simple")


def _choice(name: str, value: object, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(choices)}; got {value!r}")


@dataclass(frozen=True)
class TranslationalOptions:
    """Options of the ``translational`` planner.

    Attributes
    ----------
    order : {"breadth", "depth", "best"}
        The D-node search's order: breadth first (fewest cell changes), depth first
        (successors built as they are taken, the parts that moved last first; fast when a
        long way leads out, plans straightened afterwards) or best first (the most open
        D-node first). Every order is exhaustive before it says "interlocked".
    reduction : bool
        D-node reduction (paper §4.3.5); off keeps every obstacle in every D-node.
    unbounded_test : {"new", "simple"}
        The unboundedness test of the D-node search (paper §3.3 or §3.2).
    decoupling : bool
        Split at a part that separates the interaction graph (paper §5.3), plan the groups
        one by one and check the combined plan (planning them together when it fails).
    peeling : bool
        With ``decoupling``, where no single part splits the graph: peel off the groups that
        the base and up to two parts separate, each among all the parts held still
        (assemblies of 8 parts or more; :mod:`assemblyplan.planners.peel`).
    """

    order: str = "breadth"
    reduction: bool = True
    unbounded_test: str = "new"
    decoupling: bool = True
    peeling: bool = True

    def __post_init__(self) -> None:
        _choice("order", self.order, ORDERS)
        _choice("unbounded_test", self.unbounded_test, UNBOUNDED_TESTS)

    def split(self, engine: str) -> SplitOptions:
        """The split strategies' options with this search engine."""
        return SplitOptions(
            engine=engine,
            order=self.order,
            reduction=self.reduction,
            unbounded_test=self.unbounded_test,
            decoupling=self.decoupling,
            peeling=self.peeling,
        )


@dataclass(frozen=True)
class DNodeOptions(TranslationalOptions):
    """Options of the ``dnodes`` planner (as :class:`TranslationalOptions`)."""


@dataclass(frozen=True)
class MovesOptions:
    """Options of the ``moves`` planner.

    Attributes
    ----------
    decoupling, peeling : bool
        As for :class:`TranslationalOptions`.
    """

    decoupling: bool = True
    peeling: bool = True

    def split(self, engine: str) -> SplitOptions:
        """The split strategies' options with this search engine."""
        return SplitOptions(engine=engine, decoupling=self.decoupling, peeling=self.peeling)


def solve_translational(problem: Problem, options: TranslationalOptions, budget: Budget) -> Outcome:
    """Group moves for orthogonal (sub)assemblies, the D-node search otherwise."""
    return plan_split(problem, options.split("auto"), budget)


def solve_dnodes(problem: Problem, options: DNodeOptions, budget: Budget) -> Outcome:
    """The D-node search for every (sub)assembly (paper §4.3)."""
    return plan_split(problem, options.split("dnodes"), budget)


def solve_moves(problem: Problem, options: MovesOptions, budget: Budget) -> Outcome:
    """The group-move search for every (sub)assembly; orthogonal assemblies only."""
    from assemblyplan.planners.moves import is_orthogonal

    if not is_orthogonal(problem.translational()):
        where = problem.assembly.source or problem.assembly.name
        raise InputError(
            f"{where}: planner 'moves' needs an orthogonal assembly (unions of axis-aligned "
            "boxes) without an overlap allowance; use 'translational' or 'dnodes'"
        )
    return plan_split(problem, options.split("moves"), budget)
