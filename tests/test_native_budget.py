"""Long native calls under the budget (issue 12, item 3): the decomposition of large polygons,
HiGHS solves bounded by a time limit, and the one-shot planner and cell oracle answering
``time_limit`` (not ``undecided_lp``) when an LP is stopped by the clock."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
import shapely

from assemblyplan.budget import Budget, Exhausted, Reason
from assemblyplan.constraints.cells import LPCells
from assemblyplan.constraints.mhanded import compile_mhanded
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.geometry.decompose import convex_pieces, is_convex, triangulate
from assemblyplan.geometry.native import interruptible
from assemblyplan.geometry.polygon import PolygonWithHoles, make_polygon
from assemblyplan.lp.feasibility import feasible_point
from assemblyplan.lp.highs import HighsBackend
from assemblyplan.lp.outcome import UStatus
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.unboundedness import unboundedness_test
from assemblyplan.planners.mhanded import plan_mhanded
from assemblyplan.problem import make_assembly, planar_part

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def comb(teeth: int) -> np.ndarray:
    """A comb of slanted teeth on a bar (not rectilinear, cheap for GEOS to validate), ccw:
    4 vertices a tooth and 2 for the bar."""
    pts = [(0.0, -1.0), (float(teeth), -1.0)]
    for i in range(teeth - 1, -1, -1):
        pts += [(i + 0.9, 0.0), (i + 0.7, 5.0), (i + 0.4, 5.0), (i + 0.1, 0.0)]
    return np.array(pts)


def star(n: int) -> np.ndarray:
    """A star of ``n`` spikes (2n vertices): GEOS' validity check is quadratic on it."""
    t = np.linspace(0.0, 2 * np.pi, 2 * n, endpoint=False)
    r = np.where(np.arange(2 * n) % 2 == 0, 1.0, 0.5)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def stepping_clock(step: float):
    """A clock that advances by ``step`` on every reading."""
    ticks = iter(np.arange(0.0, 10**6, step).tolist())
    return lambda: next(ticks)


def assert_tiles(pieces, poly: PolygonWithHoles) -> None:
    union = shapely.union_all([shapely.Polygon(p) for p in pieces])
    assert union.symmetric_difference(poly.to_shapely()).area <= 1e-9 * poly.area
    assert sum(shapely.Polygon(p).area for p in pieces) == pytest.approx(poly.area, rel=1e-12)
    assert all(is_convex(p) for p in pieces)


# --- decomposition --------------------------------------------------------------------------


# The sweep runs in the main thread: the tests below time it with the main thread's CPU clock,
# so that a loaded machine (CI shares its cores) does not stretch the slices they measure.


def test_a_large_polygon_stops_within_the_time_limit():
    poly = make_polygon(comb(10_000))  # 40,002 vertices: 2.5 s of work
    budget = Budget(time_limit=0.3, clock=time.thread_time)
    t0 = time.thread_time()
    with pytest.raises(Exhausted) as exc:
        convex_pieces(poly, budget=budget)
    assert exc.value.reason is Reason.TIME_LIMIT
    assert time.thread_time() - t0 < 1.5  # 0.35-0.4 s measured (the longest slice: 0.13 s)


class _CtrlC(Budget):
    """A budget whose check raises KeyboardInterrupt once ``after`` seconds have passed: Ctrl-C
    as the decomposition sees it (python raises it at the next bytecode of the main thread;
    the decomposition must reach one, between its slices of native work, within a second). A
    real signal (``_thread.interrupt_main``) is not used: a run started in the background
    ignores SIGINT, and the test would depend on how it was started."""

    __slots__ = ("after",)

    def __init__(self, after: float) -> None:
        super().__init__(clock=time.thread_time)
        self.after = after

    def check(self) -> None:
        if self.elapsed() > self.after:
            raise KeyboardInterrupt
        super().check()


def test_ctrl_c_stops_the_decomposition_of_a_large_polygon():
    poly = make_polygon(comb(10_000))  # 40,002 vertices: 2.5 s of work
    t0 = time.thread_time()
    with pytest.raises(KeyboardInterrupt):
        convex_pieces(poly, budget=_CtrlC(0.3))
    assert time.thread_time() - t0 < 1.5  # 0.35-0.4 s measured (the longest slice: 0.13 s)


def test_validating_a_spiky_polygon_stops_within_the_time_limit():
    ring = star(10_000)  # 20,000 vertices: GEOS validates it in about a second, in one call
    t0 = time.perf_counter()
    with pytest.raises(Exhausted):
        make_polygon(ring, budget=Budget(time_limit=0.1))
    assert time.perf_counter() - t0 < 0.6


def test_interruptible_hands_back_results_and_errors():
    assert interruptible(sum, [1, 2], size=10**6) == 3
    with pytest.raises(ZeroDivisionError):
        interruptible(lambda: 1 / 0, size=10**6)
    with pytest.raises(Exhausted):
        interruptible(time.sleep, 2.0, budget=Budget(time_limit=0.1), size=10**6)


def test_the_sweep_decomposes_a_large_comb_and_tiles_it():
    poly = make_polygon(comb(2_000))  # 8,002 vertices: the sweep, not GEOS
    t0 = time.perf_counter()
    pieces = convex_pieces(poly)
    assert time.perf_counter() - t0 < 5
    assert len(pieces) <= 4 * 2_001  # Hertel-Mehlhorn: at most 4 times the fewest
    assert_tiles(pieces, poly)


def random_polygon(rng: np.random.Generator, k: int) -> PolygonWithHoles | None:
    n = int(rng.integers(5, 60))
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = rng.uniform(0.6, 1.0, n)
    ring = np.c_[r * np.cos(t), r * np.sin(t)] * 10
    if k % 3 == 0:
        ring = np.round(ring)  # repeated y coordinates, collinear vertices
    holes = []
    for _ in range(int(rng.integers(0, 4))):
        c = rng.uniform(-3, 3, 2)
        m = int(rng.integers(3, 7))
        a = np.sort(rng.uniform(0, 2 * np.pi, m))
        rr = rng.uniform(0.3, 1.0, m)
        hole = c + np.c_[rr * np.cos(a), rr * np.sin(a)]
        holes.append(np.round(hole * 4) / 4 if k % 2 else hole)
    try:
        return make_polygon(ring, holes)
    except ValueError:
        return None


@pytest.mark.parametrize("method", ["sweep", "geos"])
def test_both_triangulations_tile_random_polygons_with_holes(method):
    rng = np.random.default_rng(12)
    tried = 0
    for k in range(150):
        poly = random_polygon(rng, k)
        if poly is None:
            continue
        tried += 1
        tris = triangulate(poly, method=method)
        assert_tiles(list(tris), poly)
        assert_tiles(convex_pieces(poly, method=method), poly)
    assert tried > 80


def test_holes_of_different_sizes_validate_and_tile():
    outer = [[0, 0], [10, 0], [10, 10], [0, 10]]
    holes = [[[1, 1], [3, 1], [2, 3]], [[5, 5], [8, 5], [8, 8], [6, 9], [5, 8]]]
    poly = make_polygon(outer, holes)
    assert [len(h) for h in poly.holes] == [3, 5]
    for method in ("sweep", "geos"):
        assert_tiles(convex_pieces(poly, method=method), poly)
    with pytest.raises(ValueError, match="hole 1 is not inside the polygon"):
        make_polygon(outer, [holes[0], [[20, 20], [21, 20], [21, 21]]])


def test_the_sweep_handles_horizontal_edges_and_collinear_vertices():
    stairs = [(0.0, 0.0)]
    for i in range(6):
        stairs += [(i + 1.0, float(i)), (i + 1.0, i + 1.0)]
    stairs += [(3.0, 6.5), (0.0, 6.5), (0.0, 3.0)]  # (0, 3): collinear on the left side
    poly = make_polygon(stairs)
    assert_tiles(list(triangulate(poly, method="sweep")), poly)
    assert_tiles(convex_pieces(poly, method="sweep"), poly)


def test_unknown_method_is_refused():
    with pytest.raises(ValueError, match="method must be one of"):
        convex_pieces(make_polygon(comb(2)), method="ear")


# --- HiGHS time limits ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def big_cell() -> np.ndarray:
    """A bounded cell whose unboundedness LP takes about 5 s (d = 400, n = 4000)."""
    return np.random.default_rng(3).normal(size=(4000, 400))


def test_a_time_limit_stops_a_large_lp(big_cell):
    be = HighsBackend()
    A = big_cell[:3000, :300]
    d = A.shape[1]
    ones = np.ones(d)
    t0 = time.perf_counter()
    raw = be.solve(np.ones(d), A, -np.ones(len(A)), None, -ones, ones, time_limit=0.2)
    assert time.perf_counter() - t0 < 2.0  # 0.3 s measured; about 5 s without a limit
    assert raw.time_limited and raw.status is LPStatus.UNKNOWN and raw.x is None
    assert be.time_limited == 1
    # the limit does not outlive the solve: a small LP after it is solved, without a limit
    small = be.solve(np.zeros(1), np.array([[1.0], [-1.0]]), np.array([1.0, -3.0]))
    assert small.status is LPStatus.FEASIBLE and not small.time_limited


def test_the_unboundedness_test_reports_the_time_limit_not_a_verdict(big_cell):
    be = HighsBackend()
    t0 = time.perf_counter()
    r = unboundedness_test(big_cell, backend=be, time_limit=0.3)
    assert time.perf_counter() - t0 < 2.5  # 0.4 s measured; about 5 s without a limit
    assert r.status is UStatus.UNKNOWN
    assert r.stats.decided_by == "time_limit" and r.time_limited
    assert r.certificate is None and r.direction is None


def test_highs_time_limit_is_per_solve_not_per_object():
    """HiGHS compares its limit with a run clock that adds up over runs (HiGHS#1477)."""
    be = HighsBackend()
    rng = np.random.default_rng(0)
    statuses = set()
    for _ in range(1500):
        A = rng.normal(size=(12, 6))
        raw = be.solve(
            rng.normal(size=6), A, -np.ones(12), None, -np.ones(6), np.ones(6), time_limit=0.05
        )
        statuses.add(raw.highs_status)
    assert statuses == {"kOptimal"} and be.time_limited == 0


def test_limit_blocks_nest_and_restore():
    be = HighsBackend()
    with be.limit(100.0):
        outer = be.deadline
        with be.limit(1000.0):
            assert be.deadline == outer  # the tighter one stays
        with be.limit(0.0):
            assert be.out_of_time()
        assert be.deadline == outer
    assert be.deadline is None
    r = feasible_point(np.array([[1.0]]), np.array([1.0]), backend=be, time_limit=0.0)
    assert r.status is LPStatus.UNKNOWN and r.time_limited


# --- planners -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fig8_system():
    from assemblyplan.io import load

    return compile_mhanded(load(EXAMPLES / "fig8-16-parts.json"))


def test_a_one_shot_plan_out_of_time_in_its_lp_answers_time_limit(fig8_system):
    # the clock passes the budget's check, then leaves no time for the convex cell's LP
    budget = Budget(time_limit=1.0, clock=stepping_clock(0.6))
    r = plan_mhanded(fig8_system, budget=budget)
    assert r.verdict == "unknown"
    assert r.reason == "time_limit"


def test_a_one_shot_plan_with_time_enough_is_decided(fig8_system):
    r = plan_mhanded(fig8_system, budget=Budget(time_limit=60.0))
    assert r.verdict == "disassemblable" and r.reason is None


def sq(x, y):
    return [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]


def test_cell_oracle_raises_exhausted_when_its_lp_runs_out_of_time():
    parts = [planar_part(n, sq(i, 0)) for i, n in enumerate("ABC")]
    system = compile_translational(make_assembly("row", 2, parts))
    assert system.d == 4
    # a bounded cone of full rank whose rows do not cancel: the test needs its LP
    A = np.vstack([np.eye(4), -np.ones((1, 4))])
    cells = LPCells(system, HighsBackend(), budget=Budget(time_limit=60.0))
    assert cells.unbounded(A) is None
    late = Budget(time_limit=1.0, clock=stepping_clock(1.0))  # no time left at the first look
    cells = LPCells(system, HighsBackend(), budget=late)
    with pytest.raises(Exhausted) as exc:
        cells.unbounded(A)
    assert exc.value.reason is Reason.TIME_LIMIT
    with pytest.raises(Exhausted):
        cells.point(A, np.ones(len(A)))
