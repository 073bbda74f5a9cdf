"""The Python front door: ``load``, ``plan``, ``verify``.

:func:`plan` makes one :class:`~assemblyplan.budget.Budget` (or takes the caller's), compiles
the assembly once (:class:`~assemblyplan.planners.base.Problem`), runs the planner chosen by
name from the registry (:mod:`assemblyplan.planners`) with its own options, and has the
independent verifier check every plan with a motion before it is returned: a plan that fails
verification is never returned (:class:`~assemblyplan.errors.VerificationError`). No planning
strategy lives here.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.api import plan
>>> sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]
>>> asm = make_assembly("row", 2, [planar_part("A", sq(0, 0)), planar_part("B", sq(1, 0)),
...                                planar_part("C", sq(2, 0))])
>>> p = plan(asm, "mhanded")
>>> p.verdict.value, p.verified, p.extra["hands"], p.extra["groups"]
('disassemblable', True, 1, [['A', 'B'], ['C']])
>>> plan(asm, "mhanded", order="depth")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: option 'order' does not apply to planner 'mhanded' \
(its options: heuristic, search, min_hands, unbounded_test)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import assemblyplan.planners as planners
from assemblyplan.budget import Budget
from assemblyplan.errors import InputError, VerificationError
from assemblyplan.planners.base import Solve
from assemblyplan.plans import Plan, PlanNode, Verdict
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["load", "plan", "run", "single_part_plan", "verify"]


def load(
    path: Any,
    *,
    base: str | None = None,
    budget: Budget | None = None,
    limits: Any = None,
    overlap: float | None = None,
) -> Assembly:
    """Read an assembly: a file (``.json``, ``.svg``, ``.xmpuzzle``, or a mesh file ``.stl``,
    ``.obj``, ``.ply``, ``.off`` as one part), a folder of mesh files (one part per file,
    named by its stem, sorted by name), or a list of mesh files (one part each, in the order
    given); see :func:`assemblyplan.io.load` and :mod:`assemblyplan.io.mesh`.

    Parameters
    ----------
    path : str, os.PathLike or sequence of them
        One path, or a list of mesh files.
    base : str or None
        The part held fixed instead of the file's base (default: the file's, else the first
        part).
    budget : Budget or None
        Reading draws on it (:class:`~assemblyplan.budget.Exhausted` propagates).
    limits : Limits or None
        The :class:`~assemblyplan.limits.Limits` (default ones when ``None``).
    overlap : float or None
        The interpenetration depth allowed for every pair (paper §6, file units; a JSON
        file's listed pairs keep theirs), for JSON and mesh input.

    Raises
    ------
    InputError
        Any fault of the input (naming the file, the part and the fault), or a ``base`` that
        is not a part.

    Examples
    --------
    >>> load([])
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: no mesh files given
    """
    import os

    from assemblyplan.io import load as _load
    from assemblyplan.io.mesh import load_mesh_files, load_mesh_folder
    from assemblyplan.limits import DEFAULT_LIMITS

    limits = DEFAULT_LIMITS if limits is None else limits
    if isinstance(path, str | os.PathLike):
        from pathlib import Path

        if Path(path).is_dir():
            return load_mesh_folder(path, base=base, limits=limits, budget=budget, overlap=overlap)
        asm = _load(path, budget=budget, limits=limits, overlap=overlap)
    else:
        return load_mesh_files(list(path), base=base, limits=limits, budget=budget, overlap=overlap)
    if base is None or base == asm.base:
        return asm
    if base not in asm.names:
        where = asm.source or asm.name
        names = ", ".join(asm.names)
        raise InputError(f"{where}: the base {base!r} is not a part (parts: {names})")
    return replace(asm, base=base)


def verify(
    assembly: Assembly,
    plan: Plan,
    tol: Tolerance = DEFAULT_TOLERANCE,
    *,
    time_left: float | None = None,
) -> Any:
    """Check a plan with the independent verifier (:func:`assemblyplan.checker.verify`);
    ``time_left`` bounds the re-check of a certificate, never that of a motion."""
    from assemblyplan.checker import verify as _verify

    return _verify(assembly, plan, tol=tol, time_left=time_left)


def plan(
    assembly: Assembly,
    method: str = "translational",
    *,
    time_limit: float | None = None,
    budget_cells: int | None = None,
    budget: Budget | None = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
    **options: Any,
) -> Plan:
    """Plan the disassembly of an assembly and verify the plan.

    Parameters
    ----------
    assembly : Assembly
    method : str
        A planner of the registry (:func:`assemblyplan.planners.names`): ``"translational"``
        (default), ``"dnodes"``, ``"moves"`` or ``"mhanded"``.
    time_limit : float or None
        Seconds for everything (with ``budget_cells``, the budget made here).
    budget_cells : int or None
        Most cells (D-nodes, m-handed cells, move configurations) tested in all.
    budget : Budget or None
        A budget made by the caller (for example one that already paid for loading); not
        together with ``time_limit`` or ``budget_cells``.
    progress : callable or None
        Called with search statistics now and then.
    tol : Tolerance
        The thresholds of every decision, for the planner and the verifier.
    **options
        The planner's options (its options dataclass, e.g.
        :class:`assemblyplan.planners.sequential.TranslationalOptions`); one the planner does
        not have is an :class:`InputError`.

    Returns
    -------
    Plan
        ``verified`` is True for every plan returned with a motion; ``reason`` says why an
        ``unknown`` verdict is unknown.

    Raises
    ------
    InputError
        Unknown planner or option, or a bad budget.
    VerificationError
        The planner produced a plan the verifier rejects (an internal error, never a result).
    """
    t0 = time.perf_counter()
    opts = planners.make_options(method, **options)
    if budget is None:
        try:
            budget = Budget(time_limit, budget_cells, progress=progress)
        except ValueError as exc:
            raise InputError(str(exc)) from None
    elif time_limit is not None or budget_cells is not None:
        raise InputError("give either a budget or time_limit / budget_cells, not both")
    elif progress is not None:
        budget.progress = progress
    _, solve = planners.get(method).load()
    return run(assembly, solve, opts, budget, tol, method=method, t0=t0)


def run(
    assembly: Assembly,
    solve: Solve,
    options: Any,
    budget: Budget,
    tol: Tolerance = DEFAULT_TOLERANCE,
    *,
    method: str | None = None,
    t0: float | None = None,
) -> Plan:
    """Run one ``solve(problem, options, budget)`` on an assembly and verify its plan.

    :func:`plan` runs the registry's planners through it; the benchmarks run the switches that
    exist only to compare (the facets engine, graph-and-LP cells, the paper's cell order)
    through it, so their plans are verified the same way. An assembly of one part never
    reaches ``solve``: it is ``disassemblable`` with nothing to do (:func:`single_part_plan`,
    ``extra["decided_by"]``), verified like any other plan.

    Examples
    --------
    >>> from assemblyplan.budget import Budget
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> from assemblyplan.planners.split import SplitOptions, plan_split
    >>> sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]
    >>> asm = make_assembly("two", 2, [planar_part("A", sq(0)), planar_part("B", sq(1))])
    >>> p = run(asm, plan_split, SplitOptions(engine="facets"), Budget())
    >>> p.verdict.value, p.verified, p.extra["engine"]
    ('disassemblable', True, 'dnodes')
    """
    from assemblyplan.planners.base import Problem

    t0 = time.perf_counter() if t0 is None else t0

    def check(asm: Assembly, candidate: Plan) -> bool:
        return bool(verify(asm, candidate, tol).ok)

    problem = Problem(assembly, tol, check)
    if len(assembly.parts) == 1:  # nothing to take apart: no planner runs
        result = single_part_plan(assembly)
    else:
        result = solve(problem, options, budget).plan()
    seconds = dict(result.stats.seconds)
    if "compile" in problem.timing:  # every (sub)assembly's constraints, whichever phase asked
        seconds["compile"] = problem.timing["compile"]
    if result.tree is not None and not result.verified:
        t = time.perf_counter()
        report = verify(assembly, result, tol, time_left=budget.time_left())
        seconds["verify"] = time.perf_counter() - t
        if not report.ok:
            raise VerificationError(
                "the planner produced a plan that fails verification: "
                + "; ".join(report.failures[:5])
            )
        result = replace(result, verified=True)
    seconds["total"] = time.perf_counter() - t0
    extra = {"method": method, **result.extra} if method is not None else dict(result.extra)
    return replace(
        result,
        stats=result.stats.with_seconds(**seconds),
        extra=extra,
        assembly=_identity(assembly),
    )


SINGLE_PART = "a single part: nothing to take apart"
"""``extra["decided_by"]`` of the plan of an assembly of one part."""


def single_part_plan(assembly: Assembly) -> Plan:
    """The plan of an assembly of one part: ``disassemblable`` with nothing to do.

    One node holding the part, one waypoint at the origin, the part's escape velocity zero
    (it is one group by itself); not yet verified (:func:`run` has the verifier check it like
    any other plan).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> one = make_assembly("one", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]])])
    >>> p = single_part_plan(one)
    >>> p.verdict.value, p.tree.parts, p.tree.path, p.tree.escape, p.extra["decided_by"]
    ('disassemblable', ('A',), ({'A': (0.0, 0.0)},), {'A': (0.0, 0.0)}, 'a single part: \
nothing to take apart')
    >>> q = plan(one, "dnodes")
    >>> q.verdict.value, q.verified, q.extra["method"]
    ('disassemblable', True, 'dnodes')
    """
    (name,) = assembly.names
    origin = (0.0,) * assembly.dimension
    tree = PlanNode((name,), ({name: origin},), {name: origin})
    return Plan(Verdict.DISASSEMBLABLE, tree, extra={"decided_by": SINGLE_PART})


def _identity(assembly: Assembly) -> dict[str, Any]:
    """Which assembly a plan belongs to (checked by the verifier)."""
    from assemblyplan.checker import fingerprint

    return {
        "name": assembly.name,
        "parts": list(assembly.names),
        "fingerprint": fingerprint(assembly),
    }
