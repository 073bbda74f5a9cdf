"""Complete translational disassembly (paper §5.3): search, separate, recurse.

The search (the D-node search of :mod:`assemblyplan.planners.translational` and
:mod:`assemblyplan.planners.floorgraph`, or the group moves of
:mod:`assemblyplan.planners.moves`) finds a path to an unbounded cell; along its direction
the parts of equal velocity form groups that come apart. Each group of more than one part is
then a new assembly in its current (displaced) placement and is solved the same way, unless
the assembly's ``groups`` allow its parts to stay together.

An orthogonal assembly on a lattice is taken apart in one compiled frame instead
(:mod:`assemblyplan.planners.move_tree`: the same recursion, nothing compiled per group).

A group proved interlocked where it was left is a proof that no complete disassembly exists
(removing parts only removes obstacles, and every motion of the group among the others is a
motion of the group alone): the search stops there, with the verdict ``partial``, and does not
try other separations. Only when a group was left undecided by a solver (not by the budget,
which every later try would share) does the search of its parent go on to the next unbounded
cell with a different separation.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.planners.base import Problem
>>> from assemblyplan.planners.complete import disassemble
>>> sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]
>>> asm = make_assembly("row", 2, [planar_part(n, sq(i, 0)) for i, n in enumerate("ABC")])
>>> out = disassemble(Problem(asm))
>>> out.node.groups(), [c.parts for c in out.node.children], out.stuck
([['A', 'B'], ['C']], [('A', 'B')], [])
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.planners.base import Problem
from assemblyplan.planners.disassembly import Disassembly, joined, rank
from assemblyplan.planners.groups import velocity_groups
from assemblyplan.planners.move_tree import disassemble_moves, in_one_frame
from assemblyplan.planners.moves import is_orthogonal, search_moves
from assemblyplan.planners.search_result import SearchResult
from assemblyplan.plans import PlanNode
from assemblyplan.tolerance import Tolerance

__all__ = ["ENGINES", "Disassembly", "disassemble", "simplify_path"]

FloatArray = NDArray[np.float64]
ENGINES = ("auto", "dnodes", "facets", "moves")


def _groups(system: TranslationalSystem, u: FloatArray) -> tuple[FloatArray, list[list[int]]]:
    """Velocities (top speed 1) snapped to exactly equal vectors per group, and the groups."""
    v = system.velocities(u)
    top = float(np.abs(v).max(initial=0.0))
    v = v / top if top > 0 else v
    v[np.abs(v) <= system.tol.roundoff] = 0.0
    members = velocity_groups(v, system.base, system.tol)
    snapped = v.copy()
    for idxs in members:
        rep = np.zeros(system.dimension) if system.base in idxs else v[idxs[0]]
        for idx in idxs:
            snapped[idx] = rep
    return snapped, members


def simplify_path(points: list[FloatArray], tol: Tolerance) -> list[FloatArray]:
    """Drop repeated waypoints and merge consecutive segments of the same direction.

    The motion is unchanged (a waypoint between two collinear segments of one direction lies on
    the straight segment that replaces them), so the plan stays collision-free. Waypoints
    closer than ``tol.roundoff`` are one; unit directions closer than ``tol.length`` are one.

    Examples
    --------
    >>> import numpy as np
    >>> from assemblyplan.tolerance import DEFAULT_TOLERANCE
    >>> pts = [np.array(p, dtype=float) for p in ([0, 0], [0, 0], [1, 0], [3, 0], [3, 2])]
    >>> [p.tolist() for p in simplify_path(pts, DEFAULT_TOLERANCE)]
    [[0.0, 0.0], [3.0, 0.0], [3.0, 2.0]]
    """
    out: list[FloatArray] = []
    for p in points:
        if out and float(np.abs(p - out[-1]).max()) <= tol.roundoff:
            continue
        if len(out) >= 2:
            a, b = out[-1] - out[-2], p - out[-1]
            na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
            if na > 0 and nb > 0 and float(np.abs(a / na - b / nb).max()) <= tol.length:
                out[-1] = p
                continue
        out.append(p)
    return out


def _vec(x: FloatArray) -> tuple[float, ...]:
    return tuple(float(t) for t in x)


def disassemble(
    problem: Problem,
    *,
    budget: Budget | None = None,
    engine: str = "auto",
    reduction: bool = True,
    unbounded_test: str = "new",
    order: str = "breadth",
    cells: str = "auto",
    max_separations: int = 8,
) -> Disassembly:
    """Take an assembly apart completely, as far as translations allow.

    Parameters
    ----------
    problem : Problem
        The assembly, where its parts are now (``problem.offsets``) and the tolerance.
    budget : Budget or None
        Bounds every search of the recursion (``None``: no limit). When it gives out, what is
        left is undecided: listed in ``stuck`` and ``undecided``, with the ``reason``.
    engine : {"auto", "dnodes", "facets", "moves"}
        ``"dnodes"``: the D-node search (§4.3): over per-pair floorgraph cells when every
        obstacle is a box (:mod:`assemblyplan.planners.floorgraph`), over one facet per
        obstacle otherwise (:mod:`assemblyplan.planners.translational`); ``"facets"``: one
        facet per obstacle always (to compare, benchmarks only); ``"moves"``: group moves
        along the axes (:mod:`assemblyplan.planners.moves`, orthogonal assemblies only);
        ``"auto"``: moves when the subassembly is orthogonal, D-nodes otherwise.
    reduction, unbounded_test, order, cells
        Passed to the D-node search (``cells`` other than ``"auto"``: benchmarks only).
    max_separations : int
        How many separations of one subassembly to try while its groups are left undecided
        by a solver.

    Returns
    -------
    Disassembly
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}; got {engine!r}")
    budget = Budget() if budget is None else budget
    t0 = time.perf_counter()
    assembly = problem.assembly
    names = assembly.names
    zero = (0.0,) * assembly.dimension
    start = {n: tuple(float(t) for t in (problem.offsets or {}).get(n, zero)) for n in names}
    system = problem.translational(budget)
    totals: dict[str, Any] = {
        "nodes": 0,
        "utests": 0,
        "lp_calls": 0,
        "graph_calls": 0,
        "utest_seconds": 0.0,
        "searches": 0,
    }
    tried: list[tuple[frozenset[frozenset[str]], PlanNode, Disassembly]] = []

    def add(stats: Mapping[str, Any]) -> None:
        for key in ("nodes", "utests", "lp_calls", "graph_calls", "searches"):
            totals[key] += int(stats.get(key, 0))
        totals["utest_seconds"] += float(stats.get("utest_seconds", 0.0))

    def accept(u: FloatArray) -> bool:
        _, members = _groups(system, u)
        key = frozenset(frozenset(names[i] for i in g) for g in members)
        return all(key != t[0] for t in tried)

    use_moves = engine == "moves" or (engine == "auto" and is_orthogonal(system))
    if use_moves and in_one_frame(system):  # every subassembly searched in this one frame
        out = disassemble_moves(system, assembly.groups, budget)
        out.stats["seconds"] = time.perf_counter() - t0
        return out
    use_pairs = not use_moves and engine != "facets" and system.boxes is not None
    if not use_moves:  # the D-node searches and their LPs, imported when they are needed
        from assemblyplan.planners.floorgraph import search_pairs
        from assemblyplan.planners.shortcut import shortcut_path
        from assemblyplan.planners.translational import search
    totals["engine"] = "moves" if use_moves else "floorgraph" if use_pairs else "dnodes"
    first: SearchResult | None = None
    while len(tried) < max_separations:
        if use_moves:
            r = search_moves(system, budget=budget, accept=accept if tried else None)
        else:
            r = (search_pairs if use_pairs else search)(
                system,
                budget=budget,
                reduction=reduction,
                accept=accept if tried else None,
                unbounded_test=unbounded_test,
                cells=cells,
                order=order,
            )
        totals["searches"] += 1
        add(r.stats)
        if first is None:
            first = r
        if r.verdict != "disassemblable":
            break
        assert r.direction is not None
        vel, members = _groups(system, r.direction)
        points = simplify_path(r.path, system.tol)
        if not use_moves:  # cell paths turn at every door: straighten them
            points = simplify_path(shortcut_path(system, points), system.tol)
        path = tuple(
            {n: _vec(o) for n, o in zip(names, system.offsets(p), strict=True)} for p in points
        )
        escape = {n: _vec(vel[i]) for i, n in enumerate(names)}
        last = path[-1]
        subs: list[Disassembly] = []
        left: list[tuple[str, ...]] = []  # groups not searched once something proved stuck
        for g in members:
            group = [names[i] for i in g]
            if len(g) < 2 or any(set(group) <= set(allowed) for allowed in assembly.groups):
                continue  # apart, or the file allows these parts to stay together
            if any(s.proved for s in subs) or budget.expired() is not None:
                left.append(tuple(group))
                continue
            try:
                sub = disassemble(
                    problem.sub(group, offsets={n: last[n] for n in group}),
                    budget=budget,
                    engine=engine,
                    reduction=reduction,
                    unbounded_test=unbounded_test,
                    order=order,
                    cells=cells,
                    max_separations=max_separations,
                )
            except Exhausted:  # while compiling the group: it stays undecided
                left.append(tuple(group))
                continue
            add(sub.stats)
            subs.append(sub)
        node = PlanNode(tuple(names), path, escape, tuple(s.node for s in subs))
        key = frozenset(frozenset(names[i] for i in g) for g in members)
        found = joined(node, subs, r)
        found.stuck.extend(left)
        found.undecided.extend(left)
        expired = budget.expired()
        if left and found.reason is None and expired is not None:
            found.reason = expired.value
        tried.append((key, node, found))
        outcome = tried[-1][2]
        if not outcome.stuck or outcome.proved or budget.expired() is not None:
            break
    assert first is not None
    totals["seconds"] = time.perf_counter() - t0
    if not tried:  # the search itself found nothing: this subassembly is stuck (or unknown)
        node = PlanNode(tuple(names), (dict(start),))
        out = Disassembly(node, [tuple(names)], first, totals)
        if first.verdict == "unknown":
            out.undecided = [tuple(names)]
            out.reason = first.reason
        elif first.certificate is not None:
            out.certificates = [dict(first.certificate)]  # it names where the group starts
        else:
            out.uncertified = [tuple(names)]
        return out
    best = tried[-1][2] if tried[-1][2].proved else min((t[2] for t in tried), key=rank)
    best.root, best.stats = first, totals
    return best
