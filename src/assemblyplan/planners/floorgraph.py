"""D-nodes over per-pair floorgraph cells for orthogonal assemblies (paper §4.3.2-4.3.5).

The paper's floorgraph of a pair of parts covers the free space of their relative offset
``y = p_i - p_j`` (the complement of the interiors of all the pair's obstacles) with few, large,
*overlapping* convex cells bounded by patches of obstacle faces (its Fig. 5b), and a D-node picks
one floorgraph cell per pair. :mod:`assemblyplan.planners.translational` picks one facet per
*obstacle* instead (one obstacle per pair of convex pieces), which is the same for single
convex pieces but explodes on contact-rich assemblies: a pair of polycubes has dozens of box
obstacles, a pinned configuration lies on many of their facets at once, and leaving it means
switching them one at a time through every combination (``docs/design.md``, "Orthogonal
assemblies").

Here, for orthogonal parts, a pair's floorgraph cells are the **maximal free boxes** of its
relative offset: the axis-parallel boxes (unbounded ones included) that meet no obstacle
interior and cannot grow in any direction. They cover the free space (every free point grows
into one), each is a box of difference constraints, and two cells are floorgraph neighbours when
they intersect. For one box obstacle they are the ``2 D`` half-spaces outside its facets, so
the search is the per-obstacle one there.

The search is the paper's, with reduction: a D-node holds one cell for each *active* pair, and
its cell (the intersection) meets the interior of no obstacle of an inactive pair. The start
node is built by constraint generation around the start (each met pair gets a cell holding the
start), then reduced; a successor switches one active pair to another of its cells whose door
(the current cell with the new pair cell) is nonempty, adds back the pairs the switched cell
meets (branching over their cells that meet the door) and is reduced. Complete for the same
reason as the per-obstacle search: along any free path each pair's offset passes from cell to
cell through points in both, so one switch at a time follows the path.

Cells are decided on per-axis longest-path closures (:mod:`assemblyplan.planners.closure`: a
pair cell added in ``O(s^2)``, reduction trials closed all at once) or by LPs (``cells="lp"``),
and every cell gets the unboundedness test when it is first reached; the order (breadth, depth
or best first) is :func:`assemblyplan.planners.translational.walk`'s.

Examples
--------
>>> import numpy as np
>>> lo, hi = np.array([[0.0, 0.0]]), np.array([[1.0, 1.0]])  # one unit square obstacle
>>> [(c[0].tolist(), c[1].tolist()) for c in free_boxes(lo, hi)]  # its four half-planes
[([-inf, -inf], [0.0, inf]), ([-inf, -inf], [inf, 0.0]), ([-inf, 1.0], [inf, inf]), \
([1.0, -inf], [inf, inf])]
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Collection, Iterator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.constraints.cells import UndecidedLP, make_oracle
from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.lp.highs import HighsBackend
from assemblyplan.planners.closure import AxisClosures, PairCells
from assemblyplan.planners.translational import SearchResult, SearchRun, search, walk
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["free_boxes", "pair_cover", "search_pairs"]

FloatArray = NDArray[np.float64]
Node = frozenset[tuple[int, int]]
CLOSURE_CACHE_BYTES = 256 * 2**20
"""Memory for the closures a search keeps before it forgets them (7 kB each for 17 parts)."""
MAX_CELLS = 20_000
"""Free boxes a pair may have before its cells fall back to the obstacles' facets."""


def free_boxes(
    lo: FloatArray, hi: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE
) -> list[tuple[FloatArray, FloatArray]] | None:
    """The maximal closed axis-parallel boxes meeting no interior of the boxes ``[lo, hi]``.

    Lower-dimensional ones count: between two obstacles that touch, the free space is a face
    (a peg fitting its hole moves along a line). Unbounded sides are ``-inf`` / ``inf``.
    ``None`` when there would be more than :data:`MAX_CELLS` of them at some step.

    Obstacle by obstacle, starting from the whole space: a closed box that meets the new
    obstacle's interior is replaced by its parts on the far sides of the obstacle's facets
    (``y_a <= lo_a`` or ``y_a >= hi_a``; a part is a face where the box starts on the facet),
    and parts inside another box are dropped. A box that avoids an open box lies beyond one of
    its facets, so every maximal free box of the obstacles so far is found this way. The
    obstacles' coordinates are first merged within ``tol.length``, so that two copies of one
    coordinate (sums of rounded box corners) leave a face between them, not a sliver. The
    cells come sorted by their bounds, axis by axis.
    """
    m, D = lo.shape
    snap = tol.length
    snapped = []
    for a in range(D):
        coords = merged_coordinates(np.concatenate([lo[:, a], hi[:, a]]), snap)
        snapped.append((merged_near(lo[:, a], coords, snap), merged_near(hi[:, a], coords, snap)))
    olo = np.stack([c[0] for c in snapped], axis=1)
    ohi = np.stack([c[1] for c in snapped], axis=1)
    cl = np.full((1, D), -np.inf)  # the cells so far, as lower and upper corners
    ch = np.full((1, D), np.inf)
    for k in range(m):
        ol, oh = olo[k], ohi[k]
        hit = np.all((cl < oh) & (ch > ol), axis=1)
        if not hit.any():
            continue
        hl, hh = cl[hit], ch[hit]
        keep_l, keep_h = cl[~hit], ch[~hit]
        pieces_l, pieces_h = [], []
        for a in range(D):
            below = hl[:, a] <= ol[a]  # the part with y_a <= lo_a
            if below.any():
                pl, ph = hl[below].copy(), hh[below].copy()
                ph[:, a] = ol[a]
                pieces_l.append(pl)
                pieces_h.append(ph)
            above = hh[:, a] >= oh[a]  # the part with y_a >= hi_a
            if above.any():
                pl, ph = hl[above].copy(), hh[above].copy()
                pl[:, a] = oh[a]
                pieces_l.append(pl)
                pieces_h.append(ph)
        if pieces_l:
            nl, nh = np.concatenate(pieces_l), np.concatenate(pieces_h)
            # drop the pieces inside a kept cell or inside another piece (of equal ones, the
            # first stays)
            inside_kept = np.zeros(len(nl), dtype=bool)
            if len(keep_l):
                inside_kept = np.any(
                    np.all(keep_l[None] <= nl[:, None], axis=2)
                    & np.all(keep_h[None] >= nh[:, None], axis=2),
                    axis=1,
                )
            within = np.all(nl[None] <= nl[:, None], axis=2) & np.all(
                nh[None] >= nh[:, None], axis=2
            )  # within[r, q]: piece r inside piece q
            equal = within & within.T
            earlier = np.tri(len(nl), k=-1, dtype=bool)  # q < r
            covered = np.any(within & ~equal, axis=1) | np.any(equal & earlier, axis=1)
            good = ~(inside_kept | covered)
            cl = np.concatenate([keep_l, nl[good]])
            ch = np.concatenate([keep_h, nh[good]])
        else:
            cl, ch = keep_l, keep_h
        if len(cl) > MAX_CELLS:
            return None
    order = np.lexsort([v for a in reversed(range(D)) for v in (ch[:, a], cl[:, a])])
    return [(cl[t].copy(), ch[t].copy()) for t in order]


def _cached_free_boxes(
    lo: FloatArray, hi: FloatArray, scale: float, tol: Tolerance
) -> list[tuple[FloatArray, FloatArray]] | None:
    """:func:`free_boxes`, remembered by the pair's geometry in user units up to translation
    (a subassembly in another normalisation, the same pair in the next search, or another pair
    of the same shapes, such as a desk's drawers in their container, reuses it). The corners
    are rounded to the decimals of ``tol.length`` first."""
    places = max(0, round(-math.log10(tol.length)))
    ulo, uhi = np.round(lo * scale, places), np.round(hi * scale, places)
    origin: FloatArray = ulo.min(axis=0) if len(ulo) else np.zeros(lo.shape[1])
    ulo, uhi = np.round(ulo - origin, places), np.round(uhi - origin, places)
    boxes = _free_boxes_of(ulo.tobytes(), uhi.tobytes(), ulo.shape, tol)
    if boxes is None:
        return None
    return [((c_lo + origin) / scale, (c_hi + origin) / scale) for c_lo, c_hi in boxes]


@functools.lru_cache(maxsize=4096)
def _free_boxes_of(
    lo: bytes, hi: bytes, shape: tuple[int, ...], tol: Tolerance
) -> list[tuple[FloatArray, FloatArray]] | None:
    return free_boxes(
        np.frombuffer(lo, dtype=np.float64).reshape(shape),
        np.frombuffer(hi, dtype=np.float64).reshape(shape),
        tol,
    )


def merged_near(values: FloatArray, coords: FloatArray, snap: float) -> FloatArray:
    """The entries of ``coords`` that some value is within ``snap`` of."""
    idx = np.clip(np.searchsorted(coords, values - snap), 0, len(coords) - 1)
    return coords[idx]


def merged_coordinates(values: FloatArray, snap: float) -> FloatArray:
    """Sorted distinct coordinates, those closer than ``snap`` taken as one."""
    v = np.sort(values)
    keep = np.concatenate([[True], np.diff(v) > snap])
    return v[keep]


def pair_cover(system: TranslationalSystem, budget: Budget | None = None) -> list[PairCells] | None:
    """Floorgraph cells of every pair of parts (``None`` unless every obstacle is a box);
    ``budget`` is checked once per pair (raises :class:`~assemblyplan.budget.Exhausted`)."""
    if system.boxes is None:
        return None
    lo_all, hi_all = system.boxes
    D = system.dimension
    by_pair: dict[tuple[int, int], list[int]] = {}
    for ob in system.obstacles:
        by_pair.setdefault((ob.i, ob.j), []).append(ob.id)
    out: list[PairCells] = []
    for (i, j), ids in sorted(by_pair.items()):
        if budget is not None:
            budget.check()
        obs = tuple(system.obstacles[o] for o in ids)
        shift = np.zeros(D)
        if i not in system.columns:
            shift += system.fixed
        if j not in system.columns:
            shift -= system.fixed
        base_rows = np.zeros((D, system.d))  # row a: y_a - shift_a as a row of x
        if i in system.columns:
            base_rows[:, system.columns[i] : system.columns[i] + D] += np.eye(D)
        if j in system.columns:
            base_rows[:, system.columns[j] : system.columns[j] + D] -= np.eye(D)
        boxes = _cached_free_boxes(lo_all[ids], hi_all[ids], system.scale, system.tol)
        rows: list[FloatArray] = []
        rhs: list[FloatArray] = []
        if boxes is None:  # too many candidates: the caller uses one facet per obstacle
            return None
        for clo, chi in boxes:
            r, c = [], []
            for a in range(D):
                if np.isfinite(clo[a]):
                    r.append(base_rows[a])
                    c.append(clo[a] - shift[a])
                if np.isfinite(chi[a]):
                    r.append(-base_rows[a])
                    c.append(-(chi[a] - shift[a]))
            rows.append(np.array(r).reshape(len(r), system.d))
            rhs.append(np.array(c))
        pv = np.full(D, system.d, dtype=np.intp)
        qv = np.full(D, system.d, dtype=np.intp)
        if i in system.columns:
            pv = system.columns[i] + np.arange(D)
        if j in system.columns:
            qv = system.columns[j] + np.arange(D)
        diff = []
        for clo, chi in boxes:
            dp, dq, dc = [], [], []
            for a in range(D):
                if np.isfinite(clo[a]):
                    dp.append(pv[a])
                    dq.append(qv[a])
                    dc.append(clo[a] - shift[a])
                if np.isfinite(chi[a]):
                    dp.append(qv[a])
                    dq.append(pv[a])
                    dc.append(-(chi[a] - shift[a]))
            diff.append((np.array(dp, dtype=np.intp), np.array(dq, dtype=np.intp), np.array(dc)))
        out.append(
            PairCells(
                len(out),
                i,
                j,
                obs,
                tuple(rows),
                tuple(rhs),
                np.array([c[0] for c in boxes]),
                np.array([c[1] for c in boxes]),
                pv,
                qv,
                shift,
                tuple(diff),
            )
        )
    return out


def search_pairs(
    system: TranslationalSystem,
    *,
    budget: Budget | None = None,
    reduction: bool = True,
    backend: HighsBackend | None = None,
    accept: Callable[[FloatArray], bool] | None = None,
    unbounded_test: str = "new",
    cells: str = "auto",
    order: str = "breadth",
) -> SearchResult:
    """Search of reduced D-nodes over floorgraph cells (orthogonal assemblies), breadth,
    depth or best first (``order``, as in the facet search).

    Parameters and result as :func:`assemblyplan.planners.translational.search` (``budget``
    spent once per D-node visited; ``None``: no limit). When an obstacle is not a box, or a
    pair's cover would be too large (:data:`MAX_CELLS`), the search over one facet per
    obstacle answers instead.
    """
    budget = Budget() if budget is None else budget
    try:
        cover = pair_cover(system, budget)
    except Exhausted as exc:
        cut: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles), "frontier": -1}
        return SearchResult("unknown", stats=cut, reason=exc.reason.value)
    if cover is None:
        return search(
            system,
            budget=budget,
            reduction=reduction,
            backend=backend,
            accept=accept,
            unbounded_test=unbounded_test,
            cells=cells,
            order=order,
        )
    tol = system.tol
    oracle = make_oracle(system, cells, unbounded_test, backend)
    graph = oracle.kind == "graph"
    stats: dict[str, Any] = {
        "nodes": 0,
        "obstacles": len(system.obstacles),
        "pairs": len(cover),
        "pair_cells": sum(len(p.rows) for p in cover),
    }
    run = SearchRun(oracle, budget, stats)
    finish = run.finish
    of_obstacle = {ob.id: p.index for p in cover for ob in p.obstacles}

    def rows(node: Node) -> tuple[FloatArray, FloatArray]:
        if not node:
            return np.zeros((0, system.d)), np.zeros(0)
        items = sorted(node)
        A = np.vstack([cover[p].rows[c] for p, c in items])
        b = np.concatenate([cover[p].rhs[c] for p, c in items])
        return A, b

    met_memo: dict[Node, int | None] = {}
    reduce_memo: dict[Node, Node] = {}
    kernel = AxisClosures(system, cover) if graph else None
    closures: dict[Node, FloatArray | None] = {}

    def closure_of(node: Node) -> FloatArray | None:
        """The node's cell as per-axis closures (graph mode), remembered."""
        assert kernel is not None
        if node not in closures:
            if len(closures) * kernel.closure_bytes > CLOSURE_CACHE_BYTES:
                closures.clear()
            closures[node] = kernel.closure(node)
        return closures[node]

    def inactive(node: Node) -> NDArray[np.bool_]:
        mask = np.ones(len(cover), dtype=bool)
        for p, _ in node:
            mask[p] = False
        return mask

    def met_pair(node: Node) -> int | None:
        """The first inactive pair whose obstacles the node's cell reaches (remembered)."""
        if node not in met_memo:
            if kernel is not None:
                budget.check()
                L = closure_of(node)
                met_memo[node] = None if L is None else kernel.first_met(L, inactive(node))
            else:
                A, b = rows(node)
                active = {p for p, _ in node}
                obs = [ob for p in cover if p.index not in active for ob in p.obstacles]
                hit = oracle.first_met(A, b, obs, budget=budget)
                met_memo[node] = None if hit is None else of_obstacle[hit.id]
        return met_memo[node]

    def generate(
        node: Node, anchor: tuple[FloatArray, FloatArray], point: FloatArray | None
    ) -> Iterator[Node]:
        """Constraint generation (LP cells): add a cell for every pair the node's cell meets,
        branching over those that meet the anchor (the start point, or a door)."""
        A, b = rows(node)
        met = met_pair(node)
        if met is None:
            yield node
            return
        pair = cover[met]
        for c in range(len(pair.rows)):
            budget.check()
            if point is not None:
                ok = bool(np.all(pair.rows[c] @ point >= pair.rhs[c] - tol.feasibility))
            else:
                dA = np.vstack([anchor[0], A, pair.rows[c]])
                db = np.concatenate([anchor[1], b, pair.rhs[c]])
                ok = oracle.point(dA, db) is not None
            if ok:
                yield from generate(node | {(met, c)}, anchor, point)
                if point is not None:
                    return  # the start node: one cell holding the start is enough

    def generate_graph(node: Node, La: FloatArray, at_start: bool) -> Iterator[Node]:
        """:func:`generate` on closures: ``La`` is the anchor's cell with the node's."""
        assert kernel is not None
        met = met_pair(node)
        if met is None:
            yield node
            return
        fits = kernel.fits(La, met)
        for c in np.nonzero(fits)[0].tolist():
            budget.check()
            La2 = kernel.add(La, met, c)
            if La2 is None:
                continue
            yield from generate_graph(node | {(met, c)}, La2, at_start)
            if at_start:
                return  # the start node: one cell holding the start is enough

    def reduce(node: Node) -> Node:
        if node in reduce_memo:
            return reduce_memo[node]
        current = set(node)
        order = sorted(node, key=lambda t: (-t[0], t[1]))
        if kernel is not None:
            L = closure_of(node)
            assert L is not None
            before = kernel.projections(L)
            pos = 0
            while pos < len(order):  # the trials after the last drop, closed all at once
                budget.check()
                kept = [it for it in order if it in current]
                at = {it: n for n, it in enumerate(kept)}
                Ls, ok = kernel.closures_without(kept, [at[it] for it in order[pos:]])
                ok &= kernel.own_clear(Ls, [p for p, _ in order[pos:]])
                for t, item in enumerate(order[pos:]):
                    trial = frozenset(current - {item})
                    if ok[t] and kernel.still_clear(Ls[t], before, inactive(trial), item[0]):
                        current.discard(item)
                        before = kernel.projections(Ls[t])
                        pos += t + 1
                        break
                else:
                    break
        else:
            for item in order:
                trial = frozenset(current - {item})
                if met_pair(trial) is None:
                    current.discard(item)
        out = reduce_memo[node] = frozenset(current)
        return out

    def door_point(door: Node, Ld: FloatArray, s: Node) -> FloatArray | None:
        """A point of the door ``Ld`` (closure of the pair cells ``door``) in ``s``'s cell."""
        assert kernel is not None
        L: FloatArray | None = Ld
        for p, c in sorted(s - door):
            assert L is not None
            L = kernel.add(L, p, c)
            if L is None:
                return None
        assert L is not None
        x = kernel.point(L)
        A, b = rows(door | s)
        if np.any(A @ x < b - tol.feasibility * np.maximum(np.abs(b), 1.0)):
            return oracle.point(A, b)  # the potentials failed their check: ask again
        return x

    last: dict[Node, int] = {}  # the pair whose switch made the node

    def focused(node: Node) -> list[tuple[int, int]]:
        """The node's pair cells in the order their switches are tried: in pair order, but
        depth first the pair switched last, then the pairs sharing a part with it, first (go
        on with the parts that just moved: a shelf comes forward, up, out)."""
        items = sorted(node)
        if order != "depth" or node not in last:
            return items
        q = cover[last[node]]
        ends = {q.i, q.j}

        def rank(item: tuple[int, int]) -> int:
            r = cover[item[0]]
            return 0 if r.index == q.index else 1 if {r.i, r.j} & ends else 2

        return sorted(items, key=rank)

    def graph_successors(node: Node, known: Collection[Node]) -> Iterator[tuple[Node, FloatArray]]:
        """The new successors of ``node`` (not in ``known``) and a door point to each, on
        closures."""
        assert kernel is not None
        L = closure_of(node)
        assert L is not None
        for p, c in focused(node):
            for c2 in np.nonzero(kernel.fits(L, p))[0].tolist():
                if c2 == c:
                    continue
                budget.check()
                Ld = kernel.add(L, p, c2)
                if Ld is None:
                    continue
                door = node | {(p, c2)}
                switched = (node - {(p, c)}) | {(p, c2)}
                succs = (
                    [reduce(s) for s in generate_graph(switched, Ld, False)]
                    if reduction
                    else [switched]
                )
                for s in succs:
                    if s in known:
                        continue
                    x = door_point(door, Ld, s)
                    if x is not None:
                        last.setdefault(s, p)
                        yield s, x

    def lp_successors(
        node: Node, A: FloatArray, b: FloatArray, known: Collection[Node]
    ) -> Iterator[tuple[Node, FloatArray]]:
        """The new successors of ``node`` (not in ``known``) and a door point to each, by
        LPs."""
        for p, c in focused(node):
            pair = cover[p]
            for c2 in range(len(pair.rows)):
                if c2 == c:
                    continue
                budget.check()
                dA = np.vstack([A, pair.rows[c2]])
                db = np.concatenate([b, pair.rhs[c2]])
                if oracle.point(dA, db) is None:
                    continue
                switched = (node - {(p, c)}) | {(p, c2)}
                succs = (
                    [reduce(s) for s in generate(switched, (dA, db), None)]
                    if reduction
                    else [switched]
                )
                for s in succs:
                    if s in known:
                        continue
                    sA, sb = rows(s)
                    x = oracle.point(np.vstack([dA, sA]), np.concatenate([db, sb]))
                    if x is not None:
                        last.setdefault(s, p)
                        yield s, x

    start = system.start
    eye = np.eye(system.d)
    anchor = (np.vstack([eye, -eye]), np.concatenate([start, -start]))
    try:
        if reduction:
            if kernel is not None:
                L0 = kernel.closure((), point=start)
                assert L0 is not None
                first = reduce(next(generate_graph(frozenset(), L0, True)))
            else:
                first = reduce(next(generate(frozenset(), anchor, start)))
        else:
            items = []
            for pr in cover:
                for c in range(len(pr.rows)):
                    if np.all(pr.rows[c] @ start >= pr.rhs[c] - tol.feasibility):
                        items.append((pr.index, c))
                        break
            first = frozenset(items)
        stats["start_active"] = len(first)
        stats["start_pairs"] = [
            [system.names[cover[k].i], system.names[cover[k].j]] for k, _ in sorted(first)
        ]
        parent: dict[Node, tuple[Node | None, FloatArray]] = {first: (None, start.copy())}

        visit = run.visitor(rows, parent, accept)

        def successors(node: Node) -> Iterator[tuple[Node, FloatArray]]:
            known = parent.keys()
            if kernel is not None:
                return graph_successors(node, known)
            A, b = rows(node)
            return lp_successors(node, A, b, known)

        done = walk(first, parent, successors, visit, order, budget)
        if done is not None:
            return done
        stats["frontier"] = 0
        return finish("interlocked")
    except (Exhausted, UndecidedLP) as exc:
        return run.stop(exc)
