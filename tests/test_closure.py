"""Per-axis closures (planners/closure.py) against the difference-system algorithms and LPs.

Random cells made of floorgraph pair cells of real models: emptiness, projections, points,
one cell added, all-but-one closed at once, and the obstacle questions of reduction must agree
with :mod:`assemblyplan.lp.difference` and with the HiGHS feasibility test.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import load
from assemblyplan.constraints.cells import make_oracle
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.lp.difference import as_difference, difference_bounds, difference_point
from assemblyplan.lp.feasibility import feasible_point
from assemblyplan.lp.status import LPStatus
from assemblyplan.planners.closure import AxisClosures
from assemblyplan.planners.floorgraph import pair_cover

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
MODELS = [EXAMPLES / "burr" / "cage-4p-8m.xmpuzzle", EXAMPLES / "paper" / "fig11-desk1.json"]


def _setup(path):
    system = compile_translational(load(str(path)))
    cover = pair_cover(system)
    return system, cover, AxisClosures(system, cover)


def _rows(cover, items, d):
    if not items:
        return np.zeros((0, d)), np.zeros(0)
    return (
        np.vstack([cover[p].rows[c] for p, c in items]),
        np.concatenate([cover[p].rhs[c] for p, c in items]),
    )


def _random_items(rng, cover, n):
    pairs = rng.choice(len(cover), size=min(n, len(cover)), replace=False)
    return [(int(p), int(rng.integers(len(cover[p].rows)))) for p in pairs]


def _start_items(rng, system, cover, k, oracle):
    """A cell around the start clear of the other pairs' obstacles (unlike a random cell):
    a holding cell for every pair, then, in random order, each dropped while the oracle says
    the rest stays clear."""
    items = []
    for p in cover:
        holding = [c for c in range(len(p.rows)) if k.holds(p.index, c, system.start)]
        items.append((p.index, holding[int(rng.integers(len(holding)))]))
    for item in [items[t] for t in rng.permutation(len(items))]:
        rest = [it for it in items if it != item]
        A, b = _rows(cover, rest, system.d)
        active = {p for p, _ in rest}
        obs = [ob for q in cover if q.index not in active for ob in q.obstacles]
        if oracle.first_met(A, b, obs) is None:
            items = rest
    return items


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.stem)
def test_closures_agree_with_difference_systems_and_lps(path):
    system, cover, k = _setup(path)
    blocks = np.arange(system.d) % system.dimension
    rng = np.random.default_rng(7)
    nonempty = 0
    for _ in range(60):
        items = _random_items(rng, cover, int(rng.integers(1, 6)))
        A, b = _rows(cover, items, system.d)
        L = k.closure(items)
        lp = feasible_point(A, b)
        assert lp.status in (LPStatus.FEASIBLE, LPStatus.INFEASIBLE)
        assert (L is not None) == (lp.status is LPStatus.FEASIBLE)
        if L is None:
            continue
        nonempty += 1
        x = k.point(L)
        assert np.all(A @ x >= b - 1e-9)
        dsys = as_difference(A, b, blocks)
        assert difference_point(dsys).status is LPStatus.FEASIBLE
        lo, hi = k.projections(L)
        for p in cover:
            want = difference_bounds(dsys, p.pv, p.qv)
            assert want is not None
            np.testing.assert_allclose(lo[p.index], want[0] + p.shift, atol=1e-12)
            np.testing.assert_allclose(hi[p.index], want[1] + p.shift, atol=1e-12)
    assert nonempty >= 10  # the comparison is not vacuous


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.stem)
def test_adding_one_cell_and_closing_all_but_one_agree_with_closing_anew(path):
    _, cover, k = _setup(path)
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(40):
        items = _random_items(rng, cover, int(rng.integers(2, 6)))
        L = k.closure(items[:-1])
        if L is None:
            continue
        grown, fresh = k.add(L, *items[-1]), k.closure(items)
        assert (grown is None) == (fresh is None)
        if fresh is not None:
            np.testing.assert_allclose(grown, fresh, atol=1e-12)
        Ls, ok = k.closures_without(items, list(range(len(items))))
        for t in range(len(items)):
            alone = k.closure(items[:t] + items[t + 1 :])
            assert bool(ok[t]) == (alone is not None)
            if alone is not None:
                np.testing.assert_allclose(Ls[t], alone, atol=1e-12)
        checked += 1
    assert checked >= 10


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.stem)
def test_obstacle_questions_agree_with_the_graph_oracle(path):
    """first_met, own_clear and still_clear against the search's oracle, obstacle by obstacle."""
    system, cover, k = _setup(path)
    oracle = make_oracle(system, "graph")
    rng = np.random.default_rng(3)
    met_seen = clear_seen = 0
    for n in range(40):
        if n % 2:
            items = _start_items(rng, system, cover, k, oracle)
        else:
            items = _random_items(rng, cover, int(rng.integers(1, 5)))
        L = k.closure(items)
        if L is None:
            continue
        inactive = np.ones(len(cover), dtype=bool)
        inactive[[p for p, _ in items]] = False
        A, b = _rows(cover, items, system.d)
        obs = [ob for p in cover if inactive[p.index] for ob in p.obstacles]
        hit = oracle.first_met(A, b, obs)
        got = k.first_met(L, inactive)
        pair_of = {ob.id: p.index for p in cover for ob in p.obstacles}
        assert got == (None if hit is None else pair_of[hit.id])
        met_seen += got is not None
        clear_seen += got is None
        # dropping each item: own obstacles alone, then everything
        Ls, _ = k.closures_without(items, list(range(len(items))))
        own = k.own_clear(Ls, [p for p, _ in items])
        for t, (p, _) in enumerate(items):
            At, bt = _rows(cover, items[:t] + items[t + 1 :], system.d)
            hit_own = oracle.first_met(At, bt, list(cover[p].obstacles))
            assert bool(own[t]) == (hit_own is None)
    assert met_seen and clear_seen


def test_still_clear_looks_only_where_projections_grew_and_is_exact():
    system, cover, k = _setup(MODELS[0])
    oracle = make_oracle(system, "graph")
    rng = np.random.default_rng(5)
    decided = 0
    for _ in range(60):
        items = _start_items(rng, system, cover, k, oracle)
        L = k.closure(items)
        if L is None:
            continue
        inactive = np.ones(len(cover), dtype=bool)
        inactive[[p for p, _ in items]] = False
        if k.first_met(L, inactive) is not None:
            continue  # still_clear is asked only of clear cells
        before = k.projections(L)
        for t, (p, _) in enumerate(items):
            rest = items[:t] + items[t + 1 :]
            Lt = k.closure(rest)
            inactive_t = inactive.copy()
            inactive_t[p] = True
            At, bt = _rows(cover, rest, system.d)
            obs = [ob for q in cover if inactive_t[q.index] for ob in q.obstacles]
            want = oracle.first_met(At, bt, obs) is None
            assert k.still_clear(Lt, before, inactive_t, p) == want
            decided += 1
    assert decided >= 5
