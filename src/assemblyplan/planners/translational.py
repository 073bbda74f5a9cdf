"""General translational disassembly: search over reduced D-nodes (paper §4.3).

A **D-node** chooses one facet for each *active* obstacle; its cell is the intersection of the
chosen half-spaces and lies in free space by the **reduction invariant** (§4.3.5): the cell meets
the interior of no inactive obstacle. The start node is built by constraint generation around
the start configuration (the paper's "D-node containing a given configuration"): begin with no
constraint, add every obstacle whose interior the cell meets, with a facet the start satisfies,
until none is met; then drop every constraint whose removal keeps the cell clear of *every*
inactive obstacle (checked against all of them, not just the dropped one: a larger cell can meet
obstacles dropped earlier).

A **successor** (§4.3.4) switches one active obstacle to another of its facets when the *door
cell* (the current cell with the new facet) is nonempty; the obstacles whose interiors the
switched cell then meets are added back with each facet the door admits (one successor per
combination), and the result is reduced. Any two intersecting cells are connected by single
switches, so breadth-first search over these nodes (keyed by their constraint sets) is complete:
when it ends without an unbounded cell, no cell reachable from the start is unbounded and the
parts are interlocked. Every visited cell gets the unboundedness test (§3); an unbounded one
gives a direction along which the parts of distinct velocities separate.

The path is a sequence of points, one in each door (the intersection of consecutive cells), so
every straight segment lies in one convex free cell.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> from assemblyplan.planners.translational import search
>>> frame = [[0, 0], [4, 0], [4, 4], [3, 4], [3, 1], [1, 1], [1, 2], [2, 2], [2, 4], [0, 4]]
>>> asm = make_assembly("l", 2, [planar_part("F", frame),
...                              planar_part("B", [[1, 1], [2, 1], [2, 2], [1, 2]])])
>>> r = search(compile_translational(asm))
>>> r.verdict, len(r.path) - 1  # slide right, then out upwards
('disassemblable', 1)
"""

from __future__ import annotations

import heapq
import time
from collections import deque
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted, Reason
from assemblyplan.constraints.cells import (
    CellOracle,
    UndecidedLP,
    is_difference_system,
    make_oracle,
)
from assemblyplan.constraints.local import LocalObstacles
from assemblyplan.constraints.translational import Obstacle, TranslationalSystem
from assemblyplan.lp.highs import HighsBackend
from assemblyplan.planners.search_result import SearchResult

__all__ = [
    "SearchResult",
    "SearchRun",
    "is_difference_system",
    "reduced_start_pairs",
    "search",
    "trace_path",
    "walk",
]

FloatArray = NDArray[np.float64]
Node = frozenset[tuple[int, int]]

LOCAL_WINDOWS = (1e-3, 1e-2, 1e-1)
"""Half-widths (normalised units) of the boxes around a known point of a cell in which a local
system looks for obstacles, nearest first (:func:`_first_met`)."""


class _Frontier:
    """The open D-nodes: a FIFO queue (breadth first), a stack (depth first) or a priority
    queue (best first)."""

    def __init__(self, order: str) -> None:
        if order not in ("breadth", "depth", "best"):
            raise ValueError(f"order must be 'breadth', 'depth' or 'best'; got {order!r}")
        self.best = order == "best"
        self.depth_first = order == "depth"
        self.fifo: deque[tuple[Node, int]] = deque()
        self.heap: list[tuple[int, int, int, Node]] = []
        self.count = 0

    def push(self, node: Node, depth: int) -> None:
        if self.best:
            heapq.heappush(self.heap, (len(node), depth, self.count, node))
            self.count += 1
        else:
            self.fifo.append((node, depth))

    def pop(self) -> tuple[Node, int]:
        if self.best:
            _, depth, _, node = heapq.heappop(self.heap)
            return node, depth
        return self.fifo.pop() if self.depth_first else self.fifo.popleft()

    def __len__(self) -> int:
        return len(self.heap) if self.best else len(self.fifo)


def walk(
    first: Node,
    parent: dict[Node, tuple[Node | None, FloatArray]],
    successors: Callable[[Node], Iterator[tuple[Node, FloatArray]]],
    visit: Callable[[Node, int], SearchResult | None],
    order: str,
    budget: Budget,
) -> SearchResult | None:
    """Visit the D-nodes reachable from ``first`` in ``order``; ``None`` when all are done.

    ``successors(node)`` yields the successors not yet in ``parent`` with a door point each
    (``parent`` is filled here); ``visit(node, pending)`` tests a node and returns a result to
    stop with (``pending``: nodes waiting, or for depth first the depth). Every node is
    visited when it is first reached, before it waits: breadth first then finds the unbounded
    cell of the shallowest level while expanding the level above, not after expanding the
    whole level (the nodes tested are the same, in the same order; the bookcase's first cell:
    490 expansions instead of 3,993). Breadth and best first keep a frontier; depth first
    keeps a stack of successor generators, so a node's successors are built only as far as
    they are taken. All three visit every reachable node before giving up: the answer
    "interlocked" does not depend on the order. ``budget.check()`` before every expansion.
    """
    if order == "depth":
        done = visit(first, 0)
        if done is not None:
            return done
        stack = [(first, successors(first))]
        while stack:
            budget.check()
            node, gen = stack[-1]
            nxt = next(gen, None)
            if nxt is None:
                stack.pop()
                continue
            succ, door = nxt
            if succ in parent:
                continue
            parent[succ] = (node, door)
            done = visit(succ, len(stack))
            if done is not None:
                return done
            stack.append((succ, successors(succ)))
        return None
    queue = _Frontier(order)
    queue.push(first, 0)
    done = visit(first, 0)
    if done is not None:
        return done
    while queue:
        budget.check()
        node, depth = queue.pop()
        for succ, door in successors(node):
            if succ not in parent:
                parent[succ] = (node, door)
                done = visit(succ, len(queue))
                if done is not None:
                    return done
                queue.push(succ, depth + 1)
    return None


def _satisfied_facets(ob: Obstacle, x: FloatArray, slack: float) -> list[int]:
    """The facets of ``ob`` that ``x`` satisfies within ``slack``, most satisfied first."""
    vals = ob.rows @ x - ob.rhs
    order = np.argsort(-vals)
    return [int(f) for f in order if vals[f] >= -slack]


def _generate(
    cells: CellOracle,
    node: Node,
    anchor_rows: tuple[FloatArray, FloatArray],
    budget: Budget,
    seed: FloatArray | None = None,
) -> Iterator[Node]:
    """Complete ``node`` by constraint generation: add met inactive obstacles, branching over
    the facets that keep the anchor (a door or the start point) nonempty. ``seed``: a point of
    the anchor, around which a local system looks first (:func:`_first_met`).

    Depth first with an explicit stack (a cell may need thousands of constraints); each branch
    keeps the obstacles a cell of it was shown to miss: its later cells are smaller."""
    aA, ab = anchor_rows
    point = _anchor_point(anchor_rows)
    if seed is None:
        seed = point
    stack: list[tuple[Node, set[Any]]] = [(node, set())]
    windows: dict[int, list[tuple[int, int, int, int]]] = {}
    while stack:
        node, cleared = stack.pop()
        A, b = cells.rows(node)
        met = _first_met(cells, node, A, b, cleared, budget, seed, windows)
        if met is None:
            yield node
            continue
        branches = []
        for f in range(len(met.rhs)):
            if point is not None:
                # the anchor is one point (the start): the door is nonempty iff it keeps it
                row = met.rows[f]
                norm = float(np.linalg.norm(row))
                ok = norm == 0 or (row @ point - met.rhs[f]) / norm >= -cells.tol.feasibility
            else:
                door_A = np.vstack([aA, A, met.rows[f : f + 1]])
                door_b = np.concatenate([ab, b, met.rhs[f : f + 1]])
                ok = cells.point(door_A, door_b) is not None
            if ok:
                branches.append(node | {(met.id, f)})
        for i, branch in enumerate(reversed(branches)):  # the first facet first
            stack.append((branch, cleared if i == len(branches) - 1 else set(cleared)))


def _first_met(
    cells: CellOracle,
    node: Node,
    A: FloatArray,
    b: FloatArray,
    cleared: set[Any],
    budget: Budget,
    seed: FloatArray | None,
    windows: dict[int, list[tuple[int, int, int, int]]],
) -> Obstacle | None:
    """The first inactive obstacle the cell ``{A x >= b}`` of ``node`` meets, or ``None``; the
    obstacles tested and missed are added to ``cleared`` (and not tested again), and so are
    the pairs of pieces of a local system found apart from the cell without building them.

    A system with every obstacle built tests them all in order. A local one (paper §5.4,
    :mod:`~assemblyplan.constraints.local`) tests them nearest first: those in boxes of the
    half-widths :data:`LOCAL_WINDOWS` around ``seed`` (a point of the cell; the obstacles
    found there are kept in ``windows`` for the next call), so that the obstacles it touches
    confine the cell before farther ones are built, and last those the cell's bounding box
    reaches: no obstacle beyond that box can meet the cell."""
    system = cells.system
    local = system.local
    active = {o for o, _ in node}
    if local is None:
        todo = [ob for ob in system.obstacles if ob.id not in active and ob.id not in cleared]
        met = cells.first_met(A, b, todo, budget=budget)
        _clear(cleared, todo, met)
        return met
    margin = cells.tol.interior_margin / 2  # what "meets the interior" asks, and some
    box = cells.bounds(A, b)
    pair_boxes = local.pair_boxes(*box)
    for tier in range(len(LOCAL_WINDOWS) + 1):
        budget.check()
        if tier < len(LOCAL_WINDOWS):
            if seed is None:
                continue
            keys = windows.get(tier)
            if keys is None:
                r = LOCAL_WINDOWS[tier]
                keys = windows[tier] = local.candidates(seed - r, seed + r, margin)
        else:
            keys = local.candidates(*box, margin)
        tested: list[Obstacle] = []  # built one by one, as first_met takes them
        taken = _local_todo(system, local, node, keys, cleared, margin, pair_boxes, tested)
        met = cells.first_met(A, b, taken, budget=budget)
        _clear(cleared, tested, met)
        if met is not None:
            return met
    return None


def _local_todo(
    system: TranslationalSystem,
    local: LocalObstacles,
    node: Node,
    keys: list[tuple[int, int, int, int]],
    skip: set[Any],
    margin: float,
    pair_boxes: dict[tuple[int, int], tuple[FloatArray, FloatArray]],
    taken: list[Obstacle] | None = None,
) -> Iterator[Obstacle]:
    """The obstacles of the pairs of pieces ``keys`` that the cell of ``node`` may meet, each
    built when it is taken (and appended to ``taken``): not active, not in ``skip``, and not
    behind a *wall* of the cell (a chosen facet ``n . (p_i - p_j) >= c`` of the same pair of
    parts) by their support along its
    normal, at most ``c + margin``: the cell, on the other side, cannot reach ``2 margin``
    into them; and not separated from the cell's box (``pair_boxes``, per pair of parts) by a
    facet normal of one of the pieces (:meth:`~assemblyplan.constraints.local.LocalObstacles.
    separated`). Decided from the pieces, unbuilt: under a bolt's head hundreds of plate
    pieces touch, and one chosen facet says "above the plate" for all; around its shaft the
    plate's pieces are apart from the box the shaft's offsets keep to."""
    active = {o for o, _ in node}
    walls: dict[tuple[int, int], list[tuple[FloatArray, float]]] = {}
    for o, f in node:
        ob = system.obstacles[o]
        walls.setdefault((ob.i, ob.j), []).append((ob.normals[f], float(ob.offsets[f])))
    for key in keys:
        if key in skip:
            continue
        made = local.built(key)
        if made is not None:
            if made in active or made in skip:
                continue
        else:
            behind = any(local.height(key, n) <= c + margin for n, c in walls.get(key[:2], ()))
            if behind or local.separated(key, *pair_boxes[key[0], key[1]], margin):
                skip.add(key)  # the cells after this one are smaller: apart from them too
                continue
        ob = system.obstacles[local.obstacle(key) if made is None else made]
        if taken is not None:
            taken.append(ob)
        yield ob


def _clear(cleared: set[Any], tested: list[Obstacle], met: Obstacle | None) -> None:
    """Mark the obstacles of ``tested`` before ``met`` (all when ``None``) as missed."""
    for ob in tested:
        if ob is met:
            return
        cleared.add(ob.id)


def _anchor_point(anchor_rows: tuple[FloatArray, FloatArray]) -> FloatArray | None:
    """The point when the anchor is ``x = start`` written as ``x >= s, -x >= -s``."""
    aA, ab = anchor_rows
    d = aA.shape[1]
    if aA.shape[0] != 2 * d:
        return None
    eye = np.eye(d)
    if not (np.array_equal(aA[:d], eye) and np.array_equal(aA[d:], -eye)):
        return None
    return np.asarray(ab[:d])


def _reduce(cells: CellOracle, node: Node, budget: Budget) -> Node:
    """Drop every active constraint whose removal keeps the cell clear of all inactive obstacles
    (of a local system: all those its bounding box reaches)."""
    obstacles = cells.system.obstacles
    local = cells.system.local
    current = set(node)
    active = {o for o, _ in current}
    inactive = [] if local is not None else [ob for ob in obstacles if ob.id not in active]
    for item in sorted(node, key=lambda t: (-t[0], t[1])):
        trial = frozenset(current - {item})
        A, b = cells.rows(trial)
        freed = [] if any(o == item[0] for o, _ in trial) else [obstacles[item[0]]]
        if local is not None:
            if freed and cells.first_met(A, b, freed, budget=budget) is not None:
                continue  # the likeliest: the dropped obstacle itself
            margin = cells.tol.interior_margin / 2
            box = cells.bounds(A, b)
            keys = local.candidates(*box, margin)
            near = _local_todo(
                cells.system, local, trial, keys, set(), margin, local.pair_boxes(*box)
            )
            if cells.first_met(A, b, near, budget=budget) is None:
                current.discard(item)
            continue
        if cells.first_met(A, b, freed + inactive, budget=budget) is None:  # freed: likeliest
            current.discard(item)
            inactive += freed
    return frozenset(current)


class SearchRun:
    """The budget, clock and statistics of one D-node search.

    Parameters
    ----------
    oracle : CellOracle
        Answers the search's cell questions; its counters go into the statistics.
    budget : Budget
        Spent once per D-node visited, checked in the inner loops.
    stats : dict
        The statistics, filled in as the search goes.
    """

    def __init__(self, oracle: CellOracle, budget: Budget, stats: dict[str, Any]):
        self.oracle, self.budget, self.stats = oracle, budget, stats
        self.t0 = time.perf_counter()
        self.calls0 = oracle.backend.calls

    def finish(self, verdict: str, **kw: Any) -> SearchResult:
        """The result, with the oracle's counters and the time in the statistics."""
        o = self.oracle
        local = o.system.local
        if local is not None:  # paper §5.4: what the local computation built and tested
            self.stats.update(obstacles=len(o.system.obstacles), local=dict(local.counts))
        self.stats.update(
            utests=o.utests,
            utest_seconds=o.utest_seconds,
            lp_calls=o.backend.calls - self.calls0,
            graph_calls=o.graph_calls,
            cells=o.kind,
            seconds=time.perf_counter() - self.t0,
        )
        return SearchResult(verdict, stats=self.stats, **kw)

    def stop(self, exc: Exception) -> SearchResult:
        """The ``"unknown"`` result for a budget run out (:class:`Exhausted`) or an LP left
        undecided (:class:`UndecidedLP`); the reason is a :class:`Reason` value."""
        if isinstance(exc, Exhausted):
            self.stats.setdefault("frontier", -1)
            return self.finish("unknown", reason=exc.reason.value)
        self.stats["undecided"] = True
        return self.finish("unknown", reason=Reason.UNDECIDED_LP.value)

    def visitor(
        self,
        rows: Callable[[Node], tuple[FloatArray, FloatArray]],
        parent: dict[Node, tuple[Node | None, FloatArray]],
        accept: Callable[[FloatArray], bool] | None,
    ) -> Callable[[Node, int], SearchResult | None]:
        """The ``visit`` of :func:`walk`: count the node (``budget.spend()``, which raises
        :class:`Exhausted` once the budget is gone), report progress (``budget.report``), and
        give the node's cell (``rows``) the unboundedness test; the result when the cell is
        unbounded in a direction ``accept`` takes, else ``None``."""
        stats, oracle, budget = self.stats, self.oracle, self.budget

        def visit(node: Node, pending: int) -> SearchResult | None:
            stats["nodes"] += 1
            try:
                budget.spend()
            except Exhausted:
                stats["frontier"] = pending
                raise
            if stats["nodes"] % 25 == 0:
                budget.report({**stats, "frontier": pending, "utests": oracle.utests})
            A, _ = rows(node)
            u = oracle.unbounded(A)
            if u is not None and (accept is None or accept(u)):
                stats["frontier"] = pending
                return self.finish("disassemblable", path=trace_path(parent, node), direction=u)
            return None

        return visit


def trace_path(parent: dict[Node, tuple[Node | None, FloatArray]], node: Node) -> list[FloatArray]:
    """The door points from the start node to ``node`` through the ``parent`` links."""
    path = []
    cur: Node | None = node
    while cur is not None:
        prev, point = parent[cur]
        path.append(point)
        cur = prev
    path.reverse()
    return path


def search(
    system: TranslationalSystem,
    *,
    budget: Budget | None = None,
    reduction: bool = True,
    backend: HighsBackend | None = None,
    accept: Callable[[FloatArray], bool] | None = None,
    unbounded_test: str = "new",
    order: str = "breadth",
    cells: str = "auto",
) -> SearchResult:
    """Breadth-first search of reduced D-nodes from the start configuration.

    Parameters
    ----------
    system : TranslationalSystem
        Its ``tol`` decides every cell question (``tol.interior_margin``: how deep a cell
        must reach into an obstacle to meet its interior).
    budget : Budget or None
        Spent once per D-node visited (the cell count), checked in the inner loops; its
        progress callback gets the statistics every 25 D-nodes. Running out gives "unknown"
        with the reason. ``None``: no limit.
    reduction : bool
        D-node reduction (§4.3.5). Without it every obstacle stays active.
    backend : HighsBackend or None
    accept : callable or None
        Called with the direction of each unbounded cell found; the search ends at the first
        one accepted (default: the first one) and goes on past the others.
    unbounded_test : {"new", "simple"}
        The unboundedness test run on every visited cell (§3.3 or §3.2).
    order : {"breadth", "depth", "best"}
        Breadth first (fewest cell changes, the default), depth first (successors built one
        at a time, as they are taken: few nodes when a long way leads out) or best first: the
        node with the fewest active constraints (the most open cell) first, ties by depth. All
        are exhaustive; only the order in which nodes are taken differs (:func:`walk`).
    cells : {"auto", "lp", "graph", "mixed"}
        How cells are decided: ``"lp"`` by certified LPs (feasibility and the unboundedness
        test ``unbounded_test``); ``"graph"`` by shortest paths and reachability on difference
        constraints (:mod:`assemblyplan.lp.difference`; orthogonal assemblies, anything else
        falls back to LPs); ``"mixed"``: graph feasibility, the LP unboundedness test (to
        measure the tests of §3 on orthogonal assemblies); ``"auto"``: graph when every facet
        is a difference constraint (:func:`assemblyplan.constraints.cells.make_oracle`).

    Returns
    -------
    SearchResult
        ``reason`` is ``"time_limit"`` or ``"cell_budget"`` when the budget ran out,
        ``"undecided_lp"`` (and ``stats["undecided"]``) when an LP was undecided; no
        certificate.
    """
    budget = Budget() if budget is None else budget
    oracle = make_oracle(system, cells, unbounded_test, backend)
    stats: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles)}
    run = SearchRun(oracle, budget, stats)
    finish = run.finish

    start = system.start
    # anchor of the start node: the start point itself, as the box x = start
    eye = np.eye(system.d)
    anchor = (np.vstack([eye, -eye]), np.concatenate([start, -start]))
    try:
        if reduction:
            first = next(_generate(oracle, frozenset(), anchor, budget))
            first = _reduce(oracle, first, budget)
        else:
            items = []
            if system.local is not None:  # every obstacle stays active: build them all
                system.local.near(np.full(system.d, -np.inf), np.full(system.d, np.inf))
            for ob in system.obstacles:
                fs = _satisfied_facets(ob, start, system.tol.roundoff)
                items.append((ob.id, fs[0]))
            first = frozenset(items)
        stats["start_active"] = len(first)
        obs = system.obstacles
        pairs = sorted({(obs[o].i, obs[o].j) for o, _ in first})
        stats["start_pairs"] = [[system.names[i], system.names[j]] for i, j in pairs]
        parent: dict[Node, tuple[Node | None, FloatArray]] = {first: (None, start.copy())}

        visit = run.visitor(oracle.rows, parent, accept)

        def successors(node: Node) -> Iterator[tuple[Node, FloatArray]]:
            for succ, door in _successors(oracle, node, reduction, budget):
                if succ not in parent:
                    yield succ, door

        done = walk(first, parent, successors, visit, order, budget)
        if done is not None:
            return done
        stats["frontier"] = 0
        return finish("interlocked")
    except (Exhausted, UndecidedLP) as exc:
        return run.stop(exc)


def reduced_start_pairs(
    system: TranslationalSystem,
    *,
    budget: Budget | None = None,
    cells: str = "auto",
    backend: HighsBackend | None = None,
) -> list[tuple[int, int]] | None:
    """The pairs of parts with a constraint in the reduced start D-node (paper §4.3.5, Fig. 7c).

    This is the paper's "reduced D-node graph" of the start configuration: parts as nodes, an
    edge for every pair whose constraint the start cell needs. ``None`` when an LP was
    undecided. ``budget`` is checked as the start node is built (no D-node is visited, so
    none is spent); running out raises :class:`assemblyplan.budget.Exhausted`.

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> from assemblyplan.constraints.translational import compile_translational
    >>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABC")]
    >>> reduced_start_pairs(compile_translational(make_assembly("row", 3, row)))
    [(0, 1), (1, 2)]
    """
    budget = Budget() if budget is None else budget
    oracle = make_oracle(system, cells, "new", backend)
    eye = np.eye(system.d)
    anchor = (np.vstack([eye, -eye]), np.concatenate([system.start, -system.start]))
    try:
        first = _reduce(oracle, next(_generate(oracle, frozenset(), anchor, budget)), budget)
    except UndecidedLP:
        return None
    obs = system.obstacles
    return sorted({(obs[o].i, obs[o].j) for o, _ in first})


def _successors(
    cells: CellOracle, node: Node, reduction: bool, budget: Budget
) -> Iterator[tuple[Node, FloatArray]]:
    system = cells.system
    A, b = cells.rows(node)
    for o, f in sorted(node):
        ob = system.obstacles[o]
        for g in range(len(ob.rhs)):
            if g == f:
                continue
            budget.check()
            door_A = np.vstack([A, ob.rows[g : g + 1]])
            door_b = np.concatenate([b, ob.rhs[g : g + 1]])
            seed = cells.point(door_A, door_b)
            if seed is None:
                continue
            switched = (node - {(o, f)}) | {(o, g)}
            if not reduction:
                succs = [switched]
            else:
                succs = [
                    _reduce(cells, s, budget)
                    for s in _generate(cells, switched, (door_A, door_b), budget, seed)
                ]
            for s in succs:
                sA, sb = cells.rows(s)
                door = cells.point(np.vstack([door_A, sA]), np.concatenate([door_b, sb]))
                if door is not None:
                    yield s, door
