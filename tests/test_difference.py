"""The graph path for orthogonal cells against the LP path (the reference) and exact arithmetic."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.io import load
from assemblyplan.lp.difference import (
    as_difference,
    difference_bounds,
    difference_point,
    recession_direction,
)
from assemblyplan.lp.feasibility import feasible_point
from assemblyplan.lp.outcome import UStatus
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.unboundedness import unboundedness_test
from assemblyplan.planners.translational import is_difference_system, search
from assemblyplan.problem import make_assembly, spatial_part

EXAMPLES = "examples"


def _random_system(rng: np.random.Generator, n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows ``alpha (x_p - x_q) >= c`` (or bounds) with small integer data."""
    A = np.zeros((m, n))
    b = np.zeros(m)
    for r in range(m):
        p, q = rng.choice(n + 1, size=2, replace=False)
        alpha = float(rng.integers(1, 4))
        if p < n:
            A[r, p] = alpha
        if q < n:
            A[r, q] = -alpha
        b[r] = alpha * float(rng.integers(-3, 3))
    return A, b


def _exact_feasible(A: np.ndarray, b: np.ndarray) -> bool:
    """Bellman-Ford in rational arithmetic on the rows read by hand (independent of the module)."""
    n = A.shape[1]
    edges = []
    for row, rhs in zip(A, b, strict=True):
        nz = np.nonzero(row)[0]
        pos = [int(i) for i in nz if row[i] > 0]
        neg = [int(i) for i in nz if row[i] < 0]
        alpha = Fraction(float(np.abs(row).max()))
        p = pos[0] if pos else n
        q = neg[0] if neg else n
        edges.append((q, p, Fraction(float(rhs)) / alpha))
    dist = [Fraction(0)] * (n + 1)
    for _ in range(n + 2):
        changed = False
        for q, p, c in edges:
            if dist[q] + c > dist[p]:
                dist[p] = dist[q] + c
                changed = True
        if not changed:
            return True
    return False


@pytest.mark.parametrize("seed", range(40))
def test_feasibility_agrees_with_lp_and_exact(seed):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(2, 7)), int(rng.integers(1, 14))
    A, b = _random_system(rng, n, m)
    system = as_difference(A, b)
    assert system is not None
    graph = difference_point(system, certify=True)
    lp = feasible_point(A, b)
    assert graph.status is lp.status
    assert (graph.status is LPStatus.FEASIBLE) == _exact_feasible(A, b)
    if graph.status is LPStatus.FEASIBLE:
        assert np.all(A @ graph.point >= b - 1e-9)
    else:
        y = graph.farkas[0]
        assert np.all(y >= 0)
        assert np.allclose(A.T @ y, 0.0)
        assert float(b @ y) > 0


@pytest.mark.parametrize("seed", range(40))
def test_unboundedness_agrees_with_lp(seed):
    rng = np.random.default_rng(100 + seed)
    n, m = int(rng.integers(1, 6)), int(rng.integers(1, 16))
    A, _ = _random_system(rng, n, m)
    system = as_difference(A, np.zeros(m))
    assert system is not None
    d = recession_direction(system)
    lp = unboundedness_test(A)
    assert lp.status in (UStatus.BOUNDED, UStatus.UNBOUNDED)
    assert (d is not None) == (lp.status is UStatus.UNBOUNDED)
    if d is not None:
        assert np.linalg.norm(d) == pytest.approx(1.0)
        assert np.all(A @ d >= -1e-12)


def test_rows_that_are_not_differences_are_refused():
    assert as_difference(np.array([[1.0, 1.0]]), np.zeros(1)) is None
    assert as_difference(np.array([[1.0, -2.0]]), np.zeros(1)) is None
    assert as_difference(np.array([[1.0, -1.0, 1.0]]), np.zeros(1)) is None
    assert as_difference(np.array([[0.0, 0.0]]), np.zeros(1)) is None


def test_non_orthogonal_assemblies_stay_on_lps():
    wedge = [[0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 2]]
    asm = make_assembly(
        "tet",
        3,
        [spatial_part("A", convex_pieces=[wedge]), spatial_part("B", boxes=[[2, 0, 0, 3, 1, 1]])],
    )
    system = compile_translational(asm)
    assert not is_difference_system(system)
    r = search(system)
    assert r.stats["cells"] == "lp" and r.stats["graph_calls"] == 0


@pytest.mark.parametrize(
    "name",
    [
        "fig7-container",
        "l-pocket-two-moves",
        "maze-three-turns",
        "peg-in-hole",
        "ring-interlocked",
        "shell-closed",
        "shell-window",
        "stack-3",
    ],
)
@pytest.mark.parametrize("reduction", [True, False])
def test_dnode_search_is_the_same_on_graphs_and_lps(name, reduction):
    """Same decisions, so the same D-nodes in the same order: verdict and counts agree."""
    system = compile_translational(load(f"{EXAMPLES}/{name}.json"))
    assert is_difference_system(system)
    lp = search(system, cells="lp", reduction=reduction, budget=Budget(60))
    graph = search(system, cells="graph", reduction=reduction, budget=Budget(60))
    assert lp.verdict == graph.verdict != "unknown"
    assert lp.stats["nodes"] == graph.stats["nodes"]
    assert lp.stats["utests"] == graph.stats["utests"]
    assert graph.stats["lp_calls"] == 0 and graph.stats["graph_calls"] > 0
    assert search(system, reduction=reduction).stats["cells"] == "graph"  # chosen by default


@pytest.mark.parametrize("seed", range(30))
def test_blocks_give_the_same_answers(seed):
    """Longest paths block by block (one origin copy each) equal the whole computation."""
    rng = np.random.default_rng(500 + seed)
    n_blocks, size = int(rng.integers(2, 4)), int(rng.integers(3, 7))
    n = n_blocks * size
    rows, rhs = [], []
    for _ in range(int(rng.integers(n, 4 * n))):
        blk = int(rng.integers(n_blocks))
        p, q = rng.choice(size + 1, size=2, replace=False)
        row = np.zeros(n)
        if p < size:
            row[blk * size + p] = 1.0
        if q < size:
            row[blk * size + q] = -1.0
        rows.append(row)
        rhs.append(float(rng.integers(-4, 2)))
    A, b = np.array(rows), np.array(rhs)
    labels = np.arange(n) // size
    whole, split = as_difference(A, b), as_difference(A, b, labels)
    assert split.blocks is not None and whole.blocks is None
    r1, r2 = difference_point(whole), difference_point(split)
    assert r1.status is r2.status is feasible_point(A, b).status
    if r2.status is LPStatus.FEASIBLE:
        assert np.all(A @ r2.point >= b - 1e-9)
        p = np.arange(n)
        q = np.where(p % size == 0, n, p - 1)  # each variable against its predecessor
        assert np.allclose(difference_bounds(whole, p, q), difference_bounds(split, p, q))
