"""BurrTools puzzles end to end: plan every stored assembly, count moves as BurrTools does.

A ``.xmpuzzle`` file (:mod:`assemblyplan.io.xmpuzzle`) stores problems, each with solutions:
placements of voxel pieces, some with BurrTools' own disassembly (``<separation>``). For every
selected solution this module builds the 3D assembly, runs the translational planner (paper §4.3
and §5.3 complete disassembly; for voxel pieces the exact group-move search of
:mod:`assemblyplan.planners.moves`, with the problem's piece groups allowed to stay together),
has the plan verified (:func:`assemblyplan.api.plan` never returns an unverified motion), and
rewrites it as a BurrTools separation tree, which gives the numbers BurrTools users know:

* ``moves``: the moves of our first separation in BurrTools' sense (one group sliding along one
  axis is one move; the removing move counts), the first number of the level string: the count
  of :meth:`~assemblyplan.plans.PlanNode.moves`, the one count of the text summary and of the
  plan's ``moves`` too;
* ``level``: BurrTools' level string of our whole plan (``"4.9.3"``);
* ``stored_moves`` / ``stored_level``: the same of the stored separation, when there is one, and
  ``within_stored``: whether our first separation needs no more moves than the stored one
  (BurrTools' first separation is a fewest-moves one, so equality is the expected answer).

A problem with a piece range (``min`` < ``max``) or optional pieces lists more pieces than a
solution places: each stored assembly is planned with the pieces it places, and the others are
named in ``PuzzleResult.unplaced`` and in the plan's ``extra["unplaced"]``. A stored assembly
that cannot be built (no ``<assembly>``, overlapping pieces, ...) is a
:class:`~assemblyplan.errors.InputError` of :func:`plan_solution`; :func:`try_plan_solution`
returns it as a :class:`PuzzleFault` instead, so that batches go on with the rest.

With ``fewest=True`` the plain breadth-first move search is also run on the whole assembly (no
backtracking over separations) to report the fewest moves to the first separation, which the
complete plan may exceed when its first choice of separation left a group stuck.

Examples
--------
>>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
>>> from assemblyplan.puzzles import plan_puzzle
>>> text = '''<puzzle version="2"><shapes>
...   <voxel x="3" y="1" z="2" name="Base" type="0">#_####</voxel>
...   <voxel x="1" y="1" z="1" name="Peg" type="0">#</voxel>
... </shapes><problems><problem><shapes><shape id="0" count="1"/><shape id="1" count="1"/>
... </shapes><solutions><solution><assembly>0 0 0 0 1 0 0 0</assembly></solution>
... </solutions></problem></problems></puzzle>'''
>>> [r] = plan_puzzle(parse_xmpuzzle(text, "peg.xmpuzzle"))
>>> r.plan.verdict.value, r.plan.verified, r.moves, r.level
('disassemblable', True, 1, '1')
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from assemblyplan.api import plan as plan_assembly
from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.errors import InputError
from assemblyplan.io.xmpuzzle import (
    Puzzle,
    Separation,
    first_separation_moves,
    level_string,
    separation_from_plan,
    solution_assembly,
    unplaced_pieces,
)
from assemblyplan.planners.moves import is_orthogonal, search_moves
from assemblyplan.plans import Plan
from assemblyplan.problem import Assembly
from assemblyplan.steps import count_moves

__all__ = [
    "PuzzleFault",
    "PuzzleResult",
    "plan_puzzle",
    "plan_solution",
    "select_solutions",
    "try_plan_solution",
]


@dataclass(frozen=True)
class PuzzleResult:
    """One stored assembly of a puzzle, planned.

    Attributes
    ----------
    problem, solution : int
        Indices from 0, in file order.
    assembly : Assembly
    plan : Plan
        Verified when it has a motion; ``plan.extra["burrtools"]`` repeats the numbers below.
    separation : Separation or None
        Our plan as BurrTools' separation tree (``None`` when the plan has no motion, or moves
        that are not whole-voxel group moves along the axes).
    moves : int or None
        BurrTools moves of our first separation (:meth:`~assemblyplan.plans.PlanNode.moves` of
        the plan's root, equal to ``separation``'s root states - 1), when ``separation`` is
        not ``None``.
    level : str or None
        BurrTools' level string of our plan.
    stored_moves, stored_level : int or str or None
        The same of the separation stored in the file, when there is one.
    fewest_moves : int or None
        With ``fewest``: the fewest moves to the first separation (breadth-first move search).
    seconds : float
        Building the assembly, planning and verifying.
    unplaced : tuple of str
        The pieces the stored solution leaves unplaced (by part name), not in ``assembly``.
    """

    problem: int
    solution: int
    assembly: Assembly
    plan: Plan
    separation: Separation | None
    moves: int | None
    level: str | None
    stored_moves: int | None
    stored_level: str | None
    fewest_moves: int | None
    seconds: float
    unplaced: tuple[str, ...] = ()

    @property
    def within_stored(self) -> bool | None:
        """Whether our first separation needs no more moves than the stored one (or None)."""
        if self.moves is None or self.stored_moves is None:
            return None
        return self.moves <= self.stored_moves

    def summary(self) -> dict[str, Any]:
        """The BurrTools numbers as a JSON-ready dict."""
        return {
            "problem": self.problem,
            "solution": self.solution,
            "moves": self.moves,
            "level": self.level,
            "stored_moves": self.stored_moves,
            "stored_level": self.stored_level,
            "within_stored": self.within_stored,
            "fewest_moves": self.fewest_moves,
        }


@dataclass(frozen=True)
class PuzzleFault:
    """A stored assembly that could not be planned.

    Attributes
    ----------
    problem, solution : int
        Indices from 0, in file order.
    error : str
        The fault, starting with the file, the problem and the solution.
    stored_moves, stored_level : int or str or None
        The numbers of the disassembly stored in the file, when there is one (a solution
        without ``<assembly>`` may still store its ``<separationInfo>``).
    """

    problem: int
    solution: int
    error: str
    stored_moves: int | None = None
    stored_level: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict: ``problem``, ``solution``, ``error`` and the stored numbers."""
        return {
            "problem": self.problem,
            "solution": self.solution,
            "error": self.error,
            "stored_moves": self.stored_moves,
            "stored_level": self.stored_level,
        }


def _stored_numbers(puzzle: Puzzle, problem: int, solution: int) -> tuple[int | None, str | None]:
    """BurrTools moves and level of the disassembly stored with a solution (or ``None``)."""
    if not 0 <= problem < len(puzzle.problems):
        return None, None
    sols = puzzle.problems[problem].solutions
    if not 0 <= solution < len(sols):
        return None, None
    stored = sols[solution]
    tree: Any = stored.separation or stored.separation_info or None
    if tree is None:
        return None, None
    return first_separation_moves(tree), level_string(tree)


def select_solutions(puzzle: Puzzle, problem: int = 0, solution: int | None = None) -> list[int]:
    """The solution indices to plan: ``[solution]``, or every stored one when ``None``.

    Raises
    ------
    InputError
        No such problem or solution, or a problem without stored solutions.
    """
    where = f"{puzzle.source}"
    if not 0 <= problem < len(puzzle.problems):
        raise InputError(
            f"{where}: no problem {problem} (the file has {len(puzzle.problems)}, from 0)"
        )
    sols = puzzle.problems[problem].solutions
    if not sols:
        raise InputError(
            f"{where}: problem {problem} stores no solutions (solve it in BurrTools first)"
        )
    if solution is None:
        return [s.index for s in sols]
    if not 0 <= solution < len(sols):
        raise InputError(
            f"{where}: problem {problem} has no solution {solution} ({len(sols)} stored, from 0)"
        )
    return [solution]


def plan_solution(
    puzzle: Puzzle,
    problem: int = 0,
    solution: int = 0,
    *,
    fewest: bool = False,
    method: str = "translational",
    time_limit: float | None = None,
    budget_cells: int | None = None,
    budget: Budget | None = None,
    progress: Any = None,
    **options: Any,
) -> PuzzleResult:
    """Plan one stored assembly with one budget (``budget``, or one made of ``time_limit``
    and ``budget_cells``); ``options`` go to :func:`assemblyplan.api.plan`."""
    t0 = time.perf_counter()
    if budget is None:
        try:
            budget = Budget(time_limit, budget_cells, progress=progress)
        except ValueError as exc:
            raise InputError(str(exc)) from None
    asm = solution_assembly(puzzle, problem, solution, skip_unplaced=True, budget=budget)
    unplaced = unplaced_pieces(puzzle, problem, solution)
    # a piece peeled off the others held still may take more moves than BurrTools' fewest
    if method != "mhanded":
        options.setdefault("peeling", False)
    result = plan_assembly(asm, method, budget=budget, **options)
    stored_moves, stored_level = _stored_numbers(puzzle, problem, solution)
    sep = None
    if result.verdict == "disassemblable" and result.tree is not None:
        try:
            sep = separation_from_plan(puzzle, problem, solution, result.tree)
        except ValueError:
            sep = None  # e.g. diagonal moves of the D-node engine
    fewest_moves = None
    if fewest:
        system = compile_translational(asm)
        if is_orthogonal(system):
            r = search_moves(system, budget=budget)
            if r.verdict == "disassemblable":
                # the configurations after each move start with the first: then the escape
                fewest_moves = count_moves(len(r.path) - 1, True)
    out = PuzzleResult(
        problem,
        solution,
        asm,
        result,
        sep,
        None if sep is None or result.tree is None else result.tree.moves(),
        None if sep is None else level_string(sep),
        stored_moves,
        stored_level,
        fewest_moves,
        time.perf_counter() - t0,
        unplaced,
    )
    extra = {**result.extra, "burrtools": out.summary(), "unplaced": list(unplaced)}
    return replace(out, plan=replace(result, extra=extra))


def try_plan_solution(
    puzzle: Puzzle, problem: int = 0, solution: int = 0, **options: Any
) -> PuzzleResult | PuzzleFault:
    """:func:`plan_solution`, with a stored assembly that cannot be built or planned (an
    :class:`~assemblyplan.errors.InputError`) returned as a :class:`PuzzleFault`.

    Examples
    --------
    >>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes>'
    ...     '<problems><problem><shapes><shape id="0" count="2"/></shapes><solutions>'
    ...     '<solution><separationInfo>2 0 0</separationInfo></solution></solutions>'
    ...     '</problem></problems></puzzle>', "info.xmpuzzle")
    >>> fault = try_plan_solution(p)
    >>> print(fault.error)  # doctest: +NORMALIZE_WHITESPACE
    info.xmpuzzle: problem 0: solution 0: stores no <assembly>, only <separationInfo>, the
    disassembly's state counts: the pieces' placements are unknown
    >>> fault.stored_level
    '1'
    """
    try:
        return plan_solution(puzzle, problem, solution, **options)
    except InputError as exc:
        moves, level = _stored_numbers(puzzle, problem, solution)
        return PuzzleFault(problem, solution, str(exc), moves, level)


def plan_puzzle(
    puzzle: Puzzle,
    problem: int = 0,
    solutions: Sequence[int] | None = None,
    *,
    fewest: bool = False,
    **options: Any,
) -> list[PuzzleResult]:
    """Plan the selected stored assemblies of a problem (default: every one), in file order."""
    chosen = list(solutions) if solutions is not None else select_solutions(puzzle, problem)
    return [plan_solution(puzzle, problem, k, fewest=fewest, **options) for k in chosen]
