"""What every planner is given and what it answers: :class:`Problem` and :class:`Outcome`.

A planner of the registry (:mod:`assemblyplan.planners`) is one function
``solve(problem, options, budget) -> Outcome`` (compare OMPL's ``Planner::solve``): the
``Problem`` holds the assembly, the one :class:`~assemblyplan.tolerance.Tolerance` and the
constraints compiled from them (once, when first asked for), and the independent plan check
that split strategies use to accept a combined plan; the ``options`` are the planner's own
frozen dataclass; the :class:`~assemblyplan.budget.Budget` bounds everything it runs.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.planners.base import Problem
>>> sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]
>>> problem = Problem(make_assembly("two", 2, [planar_part("A", sq(0)), planar_part("B", sq(1))]))
>>> problem.translational() is problem.translational()  # compiled once
True
>>> problem.sub(["B"]).assembly.names
('B',)
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

from assemblyplan.budget import Budget
from assemblyplan.plans import Plan, PlanNode, Stats, Verdict
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

if TYPE_CHECKING:
    from assemblyplan.constraints.mhanded import MHandedSystem
    from assemblyplan.constraints.translational import TranslationalSystem

__all__ = ["Check", "Outcome", "Problem", "Solve"]

Check = Callable[[Assembly, Plan], bool]
"""The independent plan check (the verifier, injected by the front door)."""


def _no_check(assembly: Assembly, plan: Plan) -> bool:
    return False


@dataclass(frozen=True, eq=False)
class Problem:
    """An assembly to take apart, with the tolerance and the plan check to use.

    Attributes
    ----------
    assembly : Assembly
    tol : Tolerance
    check : callable
        ``check(assembly, plan) -> bool``: does the plan hold? The front door passes the
        independent verifier; the planners never import it (``docs/design.md``, "The house as it
        stands"). Without one,
        every combined plan is refused and the split strategies plan together.
    offsets : mapping or None
        Where the parts are now (user units), for a sub-problem in a displaced placement.
    """

    assembly: Assembly
    tol: Tolerance = DEFAULT_TOLERANCE
    check: Check = field(default=_no_check, repr=False)
    offsets: Mapping[str, tuple[float, ...]] | None = None

    timing: dict[str, float] = field(default_factory=dict, repr=False, compare=False)
    """Seconds spent compiling (``"compile"``), shared with every sub-problem."""
    parent: Problem | None = field(default=None, repr=False, compare=False)
    """The problem this is a sub-problem of (:meth:`sub`): when its constraints are compiled
    and all boxes, this one's are derived from them instead of compiled again."""

    _compiled: dict[str, Any] = field(default_factory=dict, init=False, repr=False)

    def translational(self, budget: Budget | None = None) -> TranslationalSystem:
        """The translational constraints (paper §4.3), compiled on first use (``budget``
        checked while compiling)."""
        if "translational" not in self._compiled:
            from assemblyplan.constraints.translational import compile_translational

            t = time.perf_counter()
            try:
                system = self._derived() or compile_translational(
                    self.assembly, self.offsets, self.tol, budget
                )
            finally:
                self._timed(t)
            self._compiled["translational"] = system
        return self._compiled["translational"]

    def _derived(self) -> TranslationalSystem | None:
        """This sub-problem's constraints from its parent's, if they are compiled already and
        all boxes, and the tolerance is the parent's
        (:func:`~assemblyplan.constraints.translational.restrict`)."""
        parent = self.parent
        if parent is None or parent.tol != self.tol or "translational" not in parent._compiled:
            return None
        from assemblyplan.constraints.translational import restrict

        whole = parent.assembly
        parts = [whole.index(n) for n in self.assembly.names]
        return restrict(
            parent._compiled["translational"], parts, whole.index(self.assembly.base), self.offsets
        )

    def mhanded(self, budget: Budget | None = None) -> MHandedSystem:
        """The m-handed direction constraints (paper §4.2), compiled on first use."""
        if "mhanded" not in self._compiled:
            from assemblyplan.constraints.mhanded import compile_mhanded

            t = time.perf_counter()
            try:
                self._compiled["mhanded"] = compile_mhanded(self.assembly, self.tol, budget)
            finally:
                self._timed(t)
        return self._compiled["mhanded"]

    def _timed(self, since: float) -> None:
        self.timing["compile"] = self.timing.get("compile", 0.0) + time.perf_counter() - since

    def sub(
        self,
        names: Sequence[str],
        *,
        base: str | None = None,
        offsets: Mapping[str, tuple[float, ...]] | None = None,
    ) -> Problem:
        """The sub-problem of some parts (same tolerance and check)."""
        sub = self.assembly.subassembly(list(names))
        if base is not None:
            from dataclasses import replace

            sub = replace(sub, base=base)
        return Problem(sub, self.tol, self.check, offsets, self.timing, self)

    def with_assembly(self, assembly: Assembly) -> Problem:
        """The same tolerance and check for another assembly."""
        return Problem(assembly, self.tol, self.check, timing=self.timing)


@dataclass(frozen=True)
class Outcome:
    """A planner's answer, before the front door verifies it.

    Attributes
    ----------
    verdict : Verdict
    tree : PlanNode or None
        The plan tree (``None`` when nothing is to be shown).
    stuck : tuple of tuple of str
        Groups not taken apart: proved interlocked, except those in ``undecided``.
    undecided : tuple of tuple of str
        Stuck groups whose search gave out (no proof either way).
    stats : Stats
        Counters of everything the planner ran.
    reason : str or None
        Why the verdict is ``unknown``.
    certificate : mapping or None
        Evidence for ``interlocked`` / ``partial`` that the verifier re-checks.
    details : mapping
        Planner-specific facts written beside the standard keys of the plan file (engine,
        hands, velocities, splits, the first separation's counters ...).
    verified : bool
        The planner already ran the problem's check on this very tree (a split strategy
        must, to accept a combined plan).
    """

    verdict: Verdict
    tree: PlanNode | None
    stuck: tuple[tuple[str, ...], ...] = ()
    undecided: tuple[tuple[str, ...], ...] = ()
    stats: Stats = field(default_factory=Stats)
    reason: str | None = None
    certificate: Mapping[str, Any] | None = None
    details: Mapping[str, Any] = field(default_factory=dict)
    verified: bool = False

    def __post_init__(self) -> None:
        if (self.verdict is Verdict.UNKNOWN) != (self.reason is not None):
            raise ValueError(f"an unknown outcome needs a reason, and only it has one: {self}")

    def plan(self) -> Plan:
        """The :class:`~assemblyplan.plans.Plan` of this outcome (not yet verified)."""
        extra = dict(self.details)
        if self.undecided:
            extra["undecided"] = [list(u) for u in self.undecided]
        return Plan(
            self.verdict,
            self.tree,
            self.verified,
            self.stuck,
            self.stats,
            extra,
            self.reason,
            self.certificate,
        )


class Solve(Protocol):
    """``solve(problem, options, budget) -> Outcome``: one planner."""

    def __call__(self, problem: Problem, options: Any, budget: Budget) -> Outcome: ...
