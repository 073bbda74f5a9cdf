"""General translational disassembly: search over reduced D-nodes (paper §4.3, DESIGN.md §2).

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
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.constraints.translational import Obstacle, TranslationalSystem
from assemblyplan.lp.difference import (
    DifferenceSystem,
    as_difference,
    difference_bounds,
    difference_point,
    recession_direction,
)
from assemblyplan.lp.feasibility import feasible_point
from assemblyplan.lp.highs import HighsBackend, default_backend
from assemblyplan.lp.outcome import UStatus
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.unboundedness import unboundedness_test
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "SearchResult",
    "SearchRun",
    "is_difference_system",
    "make_oracle",
    "reduced_start_pairs",
    "search",
    "trace_path",
]

FloatArray = NDArray[np.float64]
Node = frozenset[tuple[int, int]]
INTERIOR_MARGIN = 1e-6
"""Depth (normalised units) by which a cell must reach into an obstacle to "meet its interior"."""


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
    budget: Callable[[], None],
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
    "interlocked" does not depend on the order.
    """
    if order == "depth":
        done = visit(first, 0)
        if done is not None:
            return done
        stack = [(first, successors(first))]
        while stack:
            budget()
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
        budget()
        node, depth = queue.pop()
        for succ, door in successors(node):
            if succ not in parent:
                parent[succ] = (node, door)
                done = visit(succ, len(queue))
                if done is not None:
                    return done
                queue.push(succ, depth + 1)
    return None


class _Undecided(Exception):
    """An LP could not be decided: the search cannot claim exhaustiveness."""


@dataclass
class SearchResult:
    """Outcome of :func:`search`.

    Attributes
    ----------
    verdict : str
        ``"disassemblable"``, ``"interlocked"`` (exhaustive) or ``"unknown"``.
    path : list of (d,) float arrays
        Waypoints (normalised configurations) from the start to a point of the unbounded cell.
    direction : (d,) float array or None
        The unbounded direction of the last cell.
    stats : dict
        ``nodes`` (D-nodes visited), ``utests``, ``lp_calls``, ``frontier``, ``seconds``,
        ``start_active`` (obstacles active in the reduced start node) and ``obstacles``.
    """

    verdict: str
    path: list[FloatArray] = field(default_factory=list)
    direction: FloatArray | None = None
    stats: dict[str, Any] = field(default_factory=dict)


class _Cells:
    """LP questions about cells, with counters."""

    def __init__(
        self,
        system: TranslationalSystem,
        tol: Tolerance,
        backend: HighsBackend,
        method: str = "new",
    ) -> None:
        self.system, self.tol, self.backend, self.method = system, tol, backend, method
        self.lp_calls = 0
        self.utests = 0
        self.utest_seconds = 0.0

    def rows(self, node: Node) -> tuple[FloatArray, FloatArray]:
        obs = self.system.obstacles
        if not node:
            return np.zeros((0, self.system.d)), np.zeros(0)
        items = sorted(node)
        A = np.array([obs[o].rows[f] for o, f in items])
        b = np.array([obs[o].rhs[f] for o, f in items])
        return A, b

    def point(self, A: FloatArray, b: FloatArray) -> FloatArray | None:
        """A point of ``{A x >= b}``, ``None`` if empty; raises when undecided."""
        if len(A) == 0:
            return self.system.start.copy()
        self.lp_calls += 1
        r = feasible_point(A, b, tol=self.tol, backend=self.backend)
        if r.status is LPStatus.FEASIBLE:
            assert r.point is not None
            return r.point
        if r.status is LPStatus.INFEASIBLE:
            return None
        raise _Undecided()

    def meets_interior(self, A: FloatArray, b: FloatArray, ob: Obstacle) -> bool:
        """Whether ``{A x >= b}`` reaches into the interior of ``ob`` by the margin."""
        A2 = np.vstack([A, -ob.rows]) if len(A) else -ob.rows
        b2 = np.concatenate([b, -ob.rhs + INTERIOR_MARGIN])
        return self.point(A2, b2) is not None

    def first_met(
        self,
        A: FloatArray,
        b: FloatArray,
        obstacles: Sequence[Obstacle],
        budget: Callable[[], None],
        dsys: Any = None,
    ) -> Obstacle | None:
        """The first of ``obstacles`` whose interior ``{A x >= b}`` meets, or ``None``
        (``dsys``: the rows as a difference system, used by the graph answers)."""
        for ob in obstacles:
            budget()
            if self.meets_interior(A, b, ob):
                return ob
        return None

    def unbounded(self, A: FloatArray) -> FloatArray | None:
        self.utests += 1
        if len(A) == 0:
            u = np.zeros(self.system.d)
            u[0] = 1.0
            return u
        t0 = time.perf_counter()
        r = unboundedness_test(A, method=self.method, tol=self.tol, backend=self.backend)
        self.utest_seconds += time.perf_counter() - t0
        if r.status is UStatus.UNBOUNDED:
            return r.direction
        if r.status is UStatus.BOUNDED:
            return None
        raise _Undecided()


class _GraphCells(_Cells):
    """The same questions answered by graph algorithms (:mod:`assemblyplan.lp.difference`).

    For orthogonal assemblies every cell is a difference system; a question the graph cannot
    settle (a point or cycle failing its check, a row of another shape) goes to the LP.
    """

    def __init__(self, *args: Any, lp_utests: bool = False, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.graph_calls = 0
        self.lp_utests = lp_utests  # "mixed": graph feasibility, the LP unboundedness test
        self.blocks = np.arange(self.system.d) % self.system.dimension  # one block per axis
        self._table: (
            tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray, FloatArray] | None
        ) = None

    def point(self, A: FloatArray, b: FloatArray) -> FloatArray | None:
        if len(A) == 0:
            return self.system.start.copy()
        dsys = as_difference(A, b, self.blocks)
        if dsys is not None:
            self.graph_calls += 1
            r = difference_point(dsys, tol=self.tol)
            if r.status is LPStatus.FEASIBLE:
                assert r.point is not None
                return r.point
            if r.status is LPStatus.INFEASIBLE:
                return None
        return super().point(A, b)

    def first_met(
        self,
        A: FloatArray,
        b: FloatArray,
        obstacles: Sequence[Obstacle],
        budget: Callable[[], None],
        dsys: DifferenceSystem | None = None,
    ) -> Obstacle | None:
        """All at once for box obstacles: a difference cell's projection on ``p_i - p_j`` is
        the box of its per-axis bounds (longest paths), and it meets an obstacle's interior
        exactly when that box reaches into the obstacle's by the margin on every axis.
        ``dsys``: the rows already read as a difference system."""
        table = self._box_table()
        if table is None or not obstacles:
            return super().first_met(A, b, obstacles, budget)
        budget()
        if len(A) == 0:
            return obstacles[0]  # the whole space meets every obstacle
        if dsys is None:
            dsys = as_difference(A, b, self.blocks)
        if dsys is None:
            return super().first_met(A, b, obstacles, budget)
        self.graph_calls += 1
        ids = np.array([ob.id for ob in obstacles], dtype=np.intp)
        pv, qv = table[0][ids], table[1][ids]
        shift, lo, hi = table[2][ids], table[3][ids], table[4][ids]
        bounds = difference_bounds(dsys, pv.ravel(), qv.ravel(), tol=self.tol)
        if bounds is None:  # an empty cell: let the LP say what it says
            return super().first_met(A, b, obstacles, budget)
        ylo = bounds[0].reshape(pv.shape) + shift
        yhi = bounds[1].reshape(pv.shape) + shift
        m = INTERIOR_MARGIN
        meets = ((ylo <= hi - m + 1e-12) & (yhi >= lo + m - 1e-12) & (lo + m <= hi - m)).all(axis=1)
        hit = np.nonzero(meets)[0]
        return obstacles[int(hit[0])] if len(hit) else None

    def _box_table(
        self,
    ) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray, FloatArray] | None:
        """Per obstacle and axis: the variables of ``p_i`` and ``p_j`` (``d`` for the base),
        the base's offset folded in, and the box."""
        sysm = self.system
        if self._table is not None or sysm.boxes is None:
            return self._table
        D, n = sysm.dimension, len(sysm.obstacles)
        pv = np.full((n, D), sysm.d, dtype=np.intp)
        qv = np.full((n, D), sysm.d, dtype=np.intp)
        shift = np.zeros((n, D))
        for o, ob in enumerate(sysm.obstacles):
            if ob.i in sysm.columns:
                pv[o] = sysm.columns[ob.i] + np.arange(D)
            else:
                shift[o] += sysm.fixed
            if ob.j in sysm.columns:
                qv[o] = sysm.columns[ob.j] + np.arange(D)
            else:
                shift[o] -= sysm.fixed
        box_lo, box_hi = sysm.boxes
        self._table = (pv, qv, shift, box_lo, box_hi)
        return self._table

    def unbounded(self, A: FloatArray) -> FloatArray | None:
        dsys = as_difference(A, np.zeros(len(A))) if len(A) and not self.lp_utests else None
        if dsys is None:
            return super().unbounded(A)
        self.utests += 1
        self.graph_calls += 1
        t0 = time.perf_counter()
        u = recession_direction(dsys)
        self.utest_seconds += time.perf_counter() - t0
        return u


def is_difference_system(system: TranslationalSystem) -> bool:
    """Whether every obstacle facet bounds one difference of two coordinates (orthogonal parts).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> from assemblyplan.constraints.translational import compile_translational
    >>> asm = make_assembly("pair", 3, [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]),
    ...                                spatial_part("B", boxes=[[1, 0, 0, 2, 1, 1]])])
    >>> is_difference_system(compile_translational(asm))
    True
    """
    if system.boxes is not None:
        return True
    return all(as_difference(ob.rows, ob.rhs) is not None for ob in system.obstacles)


def _satisfied_facets(ob: Obstacle, x: FloatArray, slack: float = 1e-12) -> list[int]:
    vals = ob.rows @ x - ob.rhs
    order = np.argsort(-vals)
    return [int(f) for f in order if vals[f] >= -slack]


def _generate(
    cells: _Cells,
    node: Node,
    anchor_rows: tuple[FloatArray, FloatArray],
    budget: Callable[[], None],
) -> Iterator[Node]:
    """Complete ``node`` by constraint generation: add met inactive obstacles, branching over
    the facets that keep the anchor (a door or the start point) nonempty."""
    system = cells.system
    A, b = cells.rows(node)
    active = {o for o, _ in node}
    met = cells.first_met(A, b, [ob for ob in system.obstacles if ob.id not in active], budget)
    if met is None:
        yield node
        return
    aA, ab = anchor_rows
    point = _anchor_point(anchor_rows)
    for f in range(len(met.rhs)):
        if point is not None:
            # the anchor is one point (the start): the door is nonempty iff it keeps the point
            row = met.rows[f]
            norm = float(np.linalg.norm(row))
            ok = norm == 0 or (row @ point - met.rhs[f]) / norm >= -cells.tol.feasibility
        else:
            door_A = np.vstack([aA, A, met.rows[f : f + 1]])
            door_b = np.concatenate([ab, b, met.rhs[f : f + 1]])
            ok = cells.point(door_A, door_b) is not None
        if ok:
            yield from _generate(cells, node | {(met.id, f)}, anchor_rows, budget)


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


def _reduce(cells: _Cells, node: Node, budget: Callable[[], None]) -> Node:
    """Drop every active constraint whose removal keeps the cell clear of all inactive obstacles."""
    system = cells.system
    current = set(node)
    for item in sorted(node, key=lambda t: (-t[0], t[1])):
        trial = frozenset(current - {item})
        A, b = cells.rows(trial)
        active = {o for o, _ in trial}
        inactive = [ob for ob in system.obstacles if ob.id not in active]
        if cells.first_met(A, b, inactive, budget) is None:
            current.discard(item)
    return frozenset(current)


def make_oracle(
    system: TranslationalSystem,
    cells: str,
    unbounded_test: str,
    tol: Tolerance,
    backend: HighsBackend | None,
) -> _Cells:
    """The cell questions of a search, answered as ``cells`` says (see :func:`search`)."""
    be = backend if backend is not None else default_backend()
    if cells not in ("auto", "lp", "graph", "mixed"):
        raise ValueError(f"cells must be 'auto', 'lp', 'graph' or 'mixed'; got {cells!r}")
    if cells in ("graph", "mixed") or (cells == "auto" and is_difference_system(system)):
        return _GraphCells(system, tol, be, unbounded_test, lp_utests=cells == "mixed")
    return _Cells(system, tol, be, unbounded_test)


class SearchRun:
    """The clock, budget and statistics of one D-node search."""

    def __init__(self, oracle: _Cells, time_limit: float | None, stats: dict[str, Any]):
        self.oracle, self.stats = oracle, stats
        self.t0 = time.perf_counter()
        self.deadline = None if time_limit is None else self.t0 + time_limit
        self.calls0 = oracle.backend.calls

    def budget(self) -> None:
        """Raise :class:`TimeoutError` when the time limit has passed."""
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise TimeoutError

    def finish(self, verdict: str, **kw: Any) -> SearchResult:
        """The result, with the oracle's counters and the time in the statistics."""
        o = self.oracle
        self.stats.update(
            utests=o.utests,
            utest_seconds=o.utest_seconds,
            lp_calls=o.backend.calls - self.calls0,
            graph_calls=getattr(o, "graph_calls", 0),
            cells="graph" if isinstance(o, _GraphCells) else "lp",
            seconds=time.perf_counter() - self.t0,
        )
        return SearchResult(verdict, stats=self.stats, **kw)

    def visitor(
        self,
        rows: Callable[[Node], tuple[FloatArray, FloatArray]],
        parent: dict[Node, tuple[Node | None, FloatArray]],
        budget_cells: int | None,
        progress: Callable[[dict[str, Any]], None] | None,
        accept: Callable[[FloatArray], bool] | None,
    ) -> Callable[[Node, int], SearchResult | None]:
        """The ``visit`` of :func:`walk`: count the node, stop at ``budget_cells``, report
        progress, and give the node's cell (``rows``) the unboundedness test; the result when
        the cell is unbounded in a direction ``accept`` takes, else ``None``."""
        stats, oracle = self.stats, self.oracle

        def visit(node: Node, pending: int) -> SearchResult | None:
            stats["nodes"] += 1
            if budget_cells is not None and stats["nodes"] > budget_cells:
                stats["frontier"] = pending
                return self.finish("unknown")
            if progress is not None and stats["nodes"] % 25 == 0:
                progress({**stats, "frontier": pending, "utests": oracle.utests})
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
    reduction: bool = True,
    time_limit: float | None = None,
    budget_cells: int | None = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
    backend: HighsBackend | None = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
    accept: Callable[[FloatArray], bool] | None = None,
    unbounded_test: str = "new",
    order: str = "breadth",
    cells: str = "auto",
) -> SearchResult:
    """Breadth-first search of reduced D-nodes from the start configuration.

    Parameters
    ----------
    system : TranslationalSystem
    reduction : bool
        D-node reduction (§4.3.5). Without it every obstacle stays active.
    time_limit : float or None
        Seconds; running out gives "unknown".
    budget_cells : int or None
        Most D-nodes visited; running out gives "unknown".
    tol : Tolerance
    backend : HighsBackend or None
    progress : callable or None
        Called now and then with the statistics so far.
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
        is a difference constraint.

    Returns
    -------
    SearchResult
    """
    oracle = make_oracle(system, cells, unbounded_test, tol, backend)
    stats: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles)}
    run = SearchRun(oracle, time_limit, stats)
    budget, finish = run.budget, run.finish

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
            for ob in system.obstacles:
                fs = _satisfied_facets(ob, start)
                items.append((ob.id, fs[0]))
            first = frozenset(items)
        stats["start_active"] = len(first)
        obs = system.obstacles
        pairs = sorted({(obs[o].i, obs[o].j) for o, _ in first})
        stats["start_pairs"] = [[system.names[i], system.names[j]] for i, j in pairs]
        parent: dict[Node, tuple[Node | None, FloatArray]] = {first: (None, start.copy())}

        visit = run.visitor(oracle.rows, parent, budget_cells, progress, accept)

        def successors(node: Node) -> Iterator[tuple[Node, FloatArray]]:
            for succ, door in _successors(oracle, node, reduction, budget):
                if succ not in parent:
                    yield succ, door

        done = walk(first, parent, successors, visit, order, budget)
        if done is not None:
            return done
        stats["frontier"] = 0
        return finish("interlocked")
    except TimeoutError:
        stats["frontier"] = -1
        return finish("unknown")
    except _Undecided:
        stats["undecided"] = True
        return finish("unknown")


def reduced_start_pairs(
    system: TranslationalSystem,
    *,
    cells: str = "auto",
    tol: Tolerance = DEFAULT_TOLERANCE,
    backend: HighsBackend | None = None,
) -> list[tuple[int, int]] | None:
    """The pairs of parts with a constraint in the reduced start D-node (paper §4.3.5, Fig. 7c).

    This is the paper's "reduced D-node graph" of the start configuration: parts as nodes, an
    edge for every pair whose constraint the start cell needs. ``None`` when an LP was undecided.

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> from assemblyplan.constraints.translational import compile_translational
    >>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABC")]
    >>> reduced_start_pairs(compile_translational(make_assembly("row", 3, row)))
    [(0, 1), (1, 2)]
    """
    oracle = make_oracle(system, cells, "new", tol, backend)
    eye = np.eye(system.d)
    anchor = (np.vstack([eye, -eye]), np.concatenate([system.start, -system.start]))

    def budget() -> None:
        return None

    try:
        first = _reduce(oracle, next(_generate(oracle, frozenset(), anchor, budget)), budget)
    except _Undecided:
        return None
    obs = system.obstacles
    return sorted({(obs[o].i, obs[o].j) for o, _ in first})


def _successors(
    cells: _Cells, node: Node, reduction: bool, budget: Callable[[], None]
) -> Iterator[tuple[Node, FloatArray]]:
    system = cells.system
    A, b = cells.rows(node)
    for o, f in sorted(node):
        ob = system.obstacles[o]
        for g in range(len(ob.rhs)):
            if g == f:
                continue
            budget()
            door_A = np.vstack([A, ob.rows[g : g + 1]])
            door_b = np.concatenate([b, ob.rhs[g : g + 1]])
            if cells.point(door_A, door_b) is None:
                continue
            switched = (node - {(o, f)}) | {(o, g)}
            if not reduction:
                succs = [switched]
            else:
                succs = [
                    _reduce(cells, s, budget)
                    for s in _generate(cells, switched, (door_A, door_b), budget)
                ]
            for s in succs:
                sA, sb = cells.rows(s)
                door = cells.point(np.vstack([door_A, sA]), np.concatenate([door_b, sb]))
                if door is not None:
                    yield s, door
