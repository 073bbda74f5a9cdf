"""Floorgraph D-nodes (paper §4.3.2): the cover of a pair's free space, and the search.

The cover is checked against brute force on random box unions; the search against the lattice
oracle (2D polyomino puzzles) and the group-move search (3D caged polycubes, the voxel puzzles).
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings

from assemblyplan.api import load, plan
from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners.floorgraph import free_boxes, search_pairs
from assemblyplan.planners.moves import search_moves
from grid_free_boxes import grid_free_boxes
from lattice_oracle import lattice_separable
from test_translational import _assembly, framed_assembly, framed_polycubes, polyomino_assembly

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PAPER = EXAMPLES / "paper"


def _inside_any(y, lo, hi):
    return bool(np.any(np.all((y > lo) & (y < hi), axis=1)))


@pytest.mark.parametrize("seed", range(25))
def test_free_boxes_cover_exactly_the_free_space(seed):
    rng = np.random.default_rng(seed)
    D = int(rng.integers(2, 4))
    m = int(rng.integers(1, 6))
    lo = rng.integers(-3, 3, size=(m, D)).astype(float)
    hi = lo + rng.integers(1, 4, size=(m, D))
    boxes = free_boxes(lo, hi)
    assert boxes
    grid = np.arange(-5.0, 7.0, 0.5)  # integer and half-integer points
    for y in itertools.product(grid, repeat=D):
        y = np.array(y)
        free = not _inside_any(y, lo, hi)
        covered = any(np.all(y >= c_lo) and np.all(y <= c_hi) for c_lo, c_hi in boxes)
        assert free == covered, y
    for c_lo, c_hi in boxes:
        # free: the closed box meets no open interior
        assert not _meets(c_lo, c_hi, lo, hi)
        # maximal: growing any finite side by a quarter meets an interior
        for a in range(D):
            for side in (-1, 1):
                bound = c_lo[a] if side < 0 else c_hi[a]
                if not np.isfinite(bound):
                    continue
                s_lo, s_hi = c_lo.copy(), c_hi.copy()
                s_lo[a], s_hi[a] = sorted((bound, bound + 0.25 * side))
                assert _meets(s_lo, s_hi, lo, hi), (c_lo, c_hi, a, side)


@pytest.mark.parametrize("seed", range(60))
def test_free_boxes_are_all_the_maximal_ones(seed):
    """The splitting construction gives exactly the boxes, in the same order, as the
    exhaustive candidate grid: touching obstacles, copies of one coordinate a float apart."""
    rng = np.random.default_rng(100 + seed)
    D = int(rng.integers(1, 4))
    m = int(rng.integers(1, 9))
    lo = rng.integers(-3, 3, size=(m, D)).astype(float)
    hi = lo + rng.integers(1, 4, size=(m, D))
    if seed % 3 == 0:  # the sum of rounded corners: one coordinate in two float spellings
        lo = lo + rng.choice([0.0, 1e-12, -1e-12], size=lo.shape)
        hi = hi + rng.choice([0.0, 1e-12, -1e-12], size=hi.shape)
    got = [(a.tolist(), b.tolist()) for a, b in free_boxes(lo, hi)]
    want = [(a.tolist(), b.tolist()) for a, b in grid_free_boxes(lo, hi)]
    assert got == want


@pytest.mark.parametrize("name", ["fig11-desk1", "fig4-cube"])
def test_free_boxes_of_the_paper_models_are_the_grids(name):
    system = compile_translational(load(str(PAPER / f"{name}.json")))
    lo_all, hi_all = system.boxes
    by_pair = {}
    for ob in system.obstacles:
        by_pair.setdefault((ob.i, ob.j), []).append(ob.id)
    for ids in list(by_pair.values())[:12]:
        got = [(a.tolist(), b.tolist()) for a, b in free_boxes(lo_all[ids], hi_all[ids])]
        want = [(a.tolist(), b.tolist()) for a, b in grid_free_boxes(lo_all[ids], hi_all[ids])]
        assert got == want


def _meets(b_lo, b_hi, lo, hi):
    """Whether the closed box ``[b_lo, b_hi]`` meets the interior of some ``[lo, hi]``."""
    return bool(np.any(np.all((b_lo < hi) & (b_hi > lo), axis=1)))


@settings(max_examples=40, deadline=None)
@given(framed_assembly() | polyomino_assembly())
def test_floorgraph_search_agrees_with_lattice_search(parts):
    asm = _assembly(parts)
    assume(asm is not None)
    try:
        expected = lattice_separable(parts, reach=7)
    except RuntimeError:
        assume(False)
    for order in ("breadth", "depth"):
        r = search_pairs(compile_translational(asm), budget=Budget(60), order=order)
        assert r.verdict != "unknown"
        assert (r.verdict == "disassemblable") == expected


@settings(max_examples=10, deadline=None)
@given(framed_assembly() | polyomino_assembly())
def test_floorgraph_reduced_and_unreduced_agree(parts):
    asm = _assembly(parts)
    assume(asm is not None)
    system = compile_translational(asm)
    a = search_pairs(system, reduction=True, budget=Budget(30))
    b = search_pairs(system, reduction=False, budget=Budget(30))
    if "unknown" not in (a.verdict, b.verdict):
        assert a.verdict == b.verdict


@settings(max_examples=10, deadline=None)
@given(framed_polycubes())
def test_floorgraph_agrees_with_the_move_search_in_3d(asm):
    system = compile_translational(asm)
    m = search_moves(system, budget=Budget(30))
    f = search_pairs(system, budget=Budget(30))
    assert m.verdict != "unknown"
    assert f.verdict == m.verdict


@pytest.mark.parametrize("name", ["cage-3p-5m", "cage-3p-10m", "cage-4p-8m", "cage-4p-14m"])
def test_floorgraph_dnodes_solve_small_voxel_puzzles(name):
    path = EXAMPLES / "voxel" / f"{name}.json"
    expected = json.loads(path.with_suffix(".expected.json").read_text())
    p = plan(load(str(path)), "dnodes", time_limit=60, decoupling=False)
    assert p.verdict == expected["verdict"] and p.verified
    assert p.extra["engine"] == "floorgraph"
    assert p.extra["first_separation"]["cells"] <= 40  # the per-obstacle search needs 75-600


def test_lp_and_graph_cells_give_the_same_floorgraph_search():
    system = compile_translational(load(str(EXAMPLES / "maze-three-turns.json")))
    a = search_pairs(system, cells="lp")
    b = search_pairs(system, cells="graph")
    assert a.verdict == b.verdict == "disassemblable"
    assert a.stats["nodes"] == b.stats["nodes"] and a.stats["utests"] == b.stats["utests"]
    assert a.stats["lp_calls"] > 0 and b.stats["lp_calls"] == 0


@pytest.mark.parametrize("method", ["new", "simple"])
def test_mixed_cells_take_the_lp_unboundedness_test(method):
    """Graph feasibility with LP U-tests visits the same D-nodes as all-graph cells."""
    system = compile_translational(load(str(EXAMPLES / "voxel" / "cage-3p-5m.json")))
    a = search_pairs(system, cells="graph")
    b = search_pairs(system, cells="mixed", unbounded_test=method)
    assert a.verdict == b.verdict == "disassemblable"
    assert a.stats["nodes"] == b.stats["nodes"] and a.stats["utests"] == b.stats["utests"]
    assert a.stats["lp_calls"] == 0 < b.stats["lp_calls"]


@pytest.mark.parametrize("order", ["best", "depth"])
def test_best_and_depth_first_floorgraph_search_agree_with_breadth_first(order):
    system = compile_translational(load(str(EXAMPLES / "voxel" / "cage-4p-8m.json")))
    a = search_pairs(system, order="breadth")
    b = search_pairs(system, order=order)
    assert a.verdict == b.verdict == "disassemblable"
