"""Complete translational disassembly (paper §5.3): search, separate, recurse, backtrack.

The D-node search (:mod:`assemblyplan.planners.translational`) finds a path to an unbounded
cell; along its direction the parts of equal velocity form groups that come apart. Each group of
more than one part is then a new assembly in its current (displaced) placement and is solved the
same way, unless the assembly's ``groups`` allow its parts to stay together. When a group gets
stuck, the search of its parent goes on to the next unbounded cell
with a different separation (neither the paper nor BurrTools does this); when no separation lets
every group come apart, the first one found is kept and the stuck groups are reported.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.planners.complete import disassemble
>>> sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]
>>> asm = make_assembly("row", 2, [planar_part(n, sq(i, 0)) for i, n in enumerate("ABC")])
>>> out = disassemble(asm)
>>> out.node.groups(), [c.parts for c in out.node.children], out.stuck
([['A', 'B'], ['C']], [('A', 'B')], [])
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.constraints.translational import TranslationalSystem, compile_translational
from assemblyplan.plan import PlanNode
from assemblyplan.planners.floorgraph import search_pairs
from assemblyplan.planners.groups import velocity_groups
from assemblyplan.planners.moves import is_orthogonal, search_moves
from assemblyplan.planners.shortcut import shortcut_path
from assemblyplan.planners.translational import SearchResult, search
from assemblyplan.problem import Assembly

__all__ = ["Disassembly", "disassemble", "simplify_path"]

FloatArray = NDArray[np.float64]


@dataclass
class Disassembly:
    """A plan tree with what it cost."""

    node: PlanNode
    stuck: list[tuple[str, ...]]
    root: SearchResult
    stats: dict[str, Any] = field(default_factory=dict)
    undecided: list[tuple[str, ...]] = field(default_factory=list)
    """Stuck subassemblies whose search ran out of time or budget (not proved interlocked)."""


def _groups(system: TranslationalSystem, u: FloatArray) -> tuple[FloatArray, list[list[int]]]:
    """Velocities (top speed 1) snapped to exactly equal vectors per group, and the groups."""
    v = system.velocities(u)
    top = float(np.abs(v).max(initial=0.0))
    v = v / top if top > 0 else v
    v[np.abs(v) <= 1e-12] = 0.0
    members = velocity_groups(v, system.base)
    snapped = v.copy()
    for idxs in members:
        rep = np.zeros(system.dimension) if system.base in idxs else v[idxs[0]]
        for idx in idxs:
            snapped[idx] = rep
    return snapped, members


def simplify_path(points: list[FloatArray], atol: float = 1e-12) -> list[FloatArray]:
    """Drop repeated waypoints and merge consecutive segments of the same direction.

    The motion is unchanged (a waypoint between two collinear segments of one direction lies on
    the straight segment that replaces them), so the plan stays collision-free.

    Examples
    --------
    >>> import numpy as np
    >>> pts = [np.array(p, dtype=float) for p in ([0, 0], [0, 0], [1, 0], [3, 0], [3, 2])]
    >>> [p.tolist() for p in simplify_path(pts)]
    [[0.0, 0.0], [3.0, 0.0], [3.0, 2.0]]
    """
    out: list[FloatArray] = []
    for p in points:
        if out and float(np.abs(p - out[-1]).max()) <= atol:
            continue
        if len(out) >= 2:
            a, b = out[-1] - out[-2], p - out[-1]
            na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
            if na > 0 and nb > 0 and float(np.abs(a / na - b / nb).max()) <= 1e-9:
                out[-1] = p
                continue
        out.append(p)
    return out


def _vec(x: FloatArray) -> tuple[float, ...]:
    return tuple(float(t) for t in x)


def disassemble(
    assembly: Assembly,
    offsets: Mapping[str, Sequence[float]] | None = None,
    *,
    reduction: bool = True,
    time_limit: float | None = None,
    budget_cells: int | None = None,
    max_separations: int = 8,
    progress: Callable[[dict[str, Any]], None] | None = None,
    unbounded_test: str = "new",
    engine: str = "auto",
    order: str = "breadth",
    cells: str = "auto",
    _deadline: float | None = None,
) -> Disassembly:
    """Take an assembly apart completely, as far as translations allow.

    Parameters
    ----------
    assembly : Assembly
    offsets : mapping or None
        Current offsets of the parts from their input placement (user units).
    reduction : bool
        D-node reduction.
    time_limit : float or None
        Seconds for everything; when it runs out, what is left is "unknown" (listed as stuck,
        and the root's verdict says "unknown" if the root itself was not decided).
    budget_cells : int or None
        Most D-nodes per search.
    max_separations : int
        How many separations of one subassembly to try when a group gets stuck.
    progress : callable or None
        Passed to the search.
    unbounded_test : {"new", "simple"}
        Passed to the D-node search.
    engine : {"auto", "dnodes", "facets", "moves"}
        ``"dnodes"``: the D-node search (§4.3): over per-pair floorgraph cells when every
        obstacle is a box (:mod:`assemblyplan.planners.floorgraph`), over one
        facet per obstacle otherwise (:mod:`assemblyplan.planners.translational`);
        ``"facets"``: one facet per obstacle always (to compare); ``"moves"``: group moves
        along the axes (:mod:`assemblyplan.planners.moves`, orthogonal assemblies only);
        ``"auto"``: moves when the subassembly is orthogonal, D-nodes otherwise.
    order : {"breadth", "depth", "best"}
        Order of the D-node search.
    cells : {"auto", "lp", "graph"}
        How the D-node search decides cells (:func:`assemblyplan.planners.translational.search`).

    Returns
    -------
    Disassembly
    """
    t0 = time.perf_counter()
    deadline = _deadline
    if deadline is None and time_limit is not None:
        deadline = t0 + time_limit
    names = assembly.names
    start = {
        n: tuple(float(t) for t in (offsets or {}).get(n, (0.0,) * assembly.dimension))
        for n in names
    }
    system = compile_translational(assembly, start)
    totals: dict[str, Any] = {
        "nodes": 0,
        "utests": 0,
        "lp_calls": 0,
        "graph_calls": 0,
        "utest_seconds": 0.0,
        "searches": 0,
    }
    tried: list[
        tuple[frozenset[frozenset[str]], PlanNode, list[tuple[str, ...]], list[tuple[str, ...]]]
    ] = []

    def add(stats: Mapping[str, Any]) -> None:
        for key in ("nodes", "utests", "lp_calls", "graph_calls"):
            totals[key] += int(stats.get(key, 0))
        totals["utest_seconds"] += float(stats.get("utest_seconds", 0.0))

    def accept(u: FloatArray) -> bool:
        _, members = _groups(system, u)
        key = frozenset(frozenset(names[i] for i in g) for g in members)
        return all(key != t[0] for t in tried)

    if engine not in ("auto", "dnodes", "facets", "moves"):
        raise ValueError(f"engine must be 'auto', 'dnodes', 'facets' or 'moves'; got {engine!r}")
    use_moves = engine == "moves" or (engine == "auto" and is_orthogonal(system))
    use_pairs = not use_moves and engine != "facets" and system.boxes is not None
    totals["engine"] = "moves" if use_moves else "floorgraph" if use_pairs else "dnodes"
    first: SearchResult | None = None
    while len(tried) < max_separations:
        remaining = None if deadline is None else max(deadline - time.perf_counter(), 0.0)
        if use_moves:
            r = search_moves(
                system,
                time_limit=remaining,
                budget_states=budget_cells,
                progress=progress,
                accept=accept,
            )
        else:
            r = (search_pairs if use_pairs else search)(
                system,
                reduction=reduction,
                time_limit=remaining,
                budget_cells=budget_cells,
                progress=progress,
                accept=accept,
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
        points = simplify_path(r.path)
        if not use_moves:  # cell paths turn at every door: straighten them
            points = simplify_path(shortcut_path(system, points))
        path = tuple(
            {n: _vec(o) for n, o in zip(names, system.offsets(p), strict=True)} for p in points
        )
        escape = {n: _vec(vel[i]) for i, n in enumerate(names)}
        children = []
        stuck: list[tuple[str, ...]] = []
        undecided: list[tuple[str, ...]] = []
        last = path[-1]
        for g in members:
            if len(g) < 2:
                continue
            group = [names[i] for i in g]
            if any(set(group) <= set(allowed) for allowed in assembly.groups):
                continue  # the file allows these parts to stay together
            sub = disassemble(
                assembly.subassembly(group),
                {n: last[n] for n in group},
                reduction=reduction,
                budget_cells=budget_cells,
                max_separations=max_separations,
                progress=progress,
                unbounded_test=unbounded_test,
                engine=engine,
                order=order,
                cells=cells,
                _deadline=deadline,
            )
            add({**sub.stats, "utest_seconds": sub.stats.get("utest_seconds", 0.0)})
            totals["searches"] += sub.stats.get("searches", 0)
            children.append(sub.node)
            stuck.extend(sub.stuck)
            undecided.extend(sub.undecided)
        node = PlanNode(tuple(names), path, escape, tuple(children))
        key = frozenset(frozenset(names[i] for i in g) for g in members)
        tried.append((key, node, stuck, undecided))
        if not stuck:
            break
    assert first is not None
    totals["seconds"] = time.perf_counter() - t0
    if not tried:  # the search itself found nothing: this subassembly is stuck (or unknown)
        zero = {n: start[n] for n in names}
        node = PlanNode(tuple(names), (zero,))
        undecided = [tuple(names)] if first.verdict == "unknown" else []
        return Disassembly(node, [tuple(names)], first, totals, undecided)
    best = min(tried, key=lambda t: len(t[2]))
    return Disassembly(replace(best[1]), best[2], first, totals, best[3])
