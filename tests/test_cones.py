"""Direction cones of pairs (paper §4.2.1, Fig. 2) and the obstacles behind them."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from assemblyplan.geometry.cones import OverlapError, forbidden_wedge, pair_directions
from assemblyplan.geometry.decompose import convex_pieces
from assemblyplan.geometry.minkowski import convex_hull_2d, minkowski_difference
from assemblyplan.geometry.polygon import make_polygon


def sq(x, y, w=1.0, h=1.0):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)


def degrees(arcs):
    return [(round(math.degrees(a) % 360, 6), round(math.degrees(b - a), 6)) for a, b in arcs]


def allowed(d, v):
    """Whether direction v is allowed by the pair's cones (v = 0 always is)."""
    v = np.asarray(v, dtype=float)
    if d.free:
        return True
    return any(bool(np.all(c @ v >= -1e-12)) for c in d.cones)


def test_block_on_floor_may_move_in_the_upper_half_plane():
    d = pair_directions([sq(1, 0)], [sq(0, -1, 4, 1)])
    assert degrees(d.arcs) == [(0.0, 180.0)]
    assert allowed(d, [1, 0]) and allowed(d, [-1, 0]) and allowed(d, [0, 1])
    assert not allowed(d, [0, -1]) and not allowed(d, [1, -1e-3])


def test_exact_fit_pocket_leaves_a_single_ray():
    U = [sq(0, 0, 3, 1), sq(0, 1, 1, 2), sq(2, 1, 1, 2)]
    d = pair_directions([sq(1, 1)], U)
    assert degrees(d.arcs) == [(90.0, 0.0)]
    assert allowed(d, [0, 1]) and not allowed(d, [1e-6, 1]) and not allowed(d, [0, -1])


def test_ring_blocks_everything():
    ring = [sq(0, 0, 3, 1), sq(0, 2, 3, 1), sq(0, 1, 1, 1), sq(2, 1, 1, 1)]
    d = pair_directions([sq(1, 1)], ring)
    assert d.blocked and not d.cones


def test_slot_between_two_walls_allows_two_rays():
    d = pair_directions([sq(1, 0)], [sq(1, -1), sq(1, 1)])
    assert sorted(degrees(d.arcs)) == [(0.0, 0.0), (180.0, 0.0)]
    assert not d.convex


def test_separated_pair_is_a_disjunction_of_two_half_planes():
    d = pair_directions([sq(5, 0)], [sq(0, 0)])
    assert len(d.arcs) == 1 and len(d.cones) == 2
    _, width = forbidden_wedge(minkowski_difference(sq(5, 0), sq(0, 0)))
    assert math.isclose(width, 2 * math.atan(1 / 4), rel_tol=1e-12)
    assert not allowed(d, [-1, 0]) and allowed(d, [-1, 0.26]) and allowed(d, [1, 0])


def test_vertex_contact_forbids_a_quarter():
    d = pair_directions([sq(1, 1)], [sq(0, 0)])
    assert degrees(d.arcs) == [(270.0, 270.0)]
    assert not allowed(d, [-1, -1]) and allowed(d, [-1, 0]) and allowed(d, [0, -1])


def test_overlap_is_detected():
    with pytest.raises(OverlapError):
        pair_directions([sq(0.5, 0.5)], [sq(0, 0)])


def test_obstacles_are_antisymmetric():
    """CO_ji = -CO_ij for convex pieces."""
    a, b = sq(0, 0, 2, 1), np.array([[3.0, 0.0], [4.0, 2.0], [2.5, 1.5]])
    k1 = shapely.Polygon(minkowski_difference(a, b))
    k2 = shapely.Polygon(-minkowski_difference(b, a))
    assert k1.symmetric_difference(k2).area < 1e-12


@st.composite
def convex_polygon(draw):
    n = draw(st.integers(3, 7))
    angles = sorted(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n)))
    r = draw(st.floats(0.3, 1.0))
    pts = np.array([[r * math.cos(t), r * math.sin(t)] for t in angles])
    hull = convex_hull_2d(pts)
    if len(hull) < 3 or shapely.Polygon(hull).area < 1e-3:
        hull = sq(-0.5, -0.5)
    return hull


@given(convex_polygon(), convex_polygon(), st.floats(0, 2 * math.pi), st.floats(0.0, 3.0))
def test_cones_agree_with_sampled_rays(a, b, angle, gap):
    """A direction is allowed exactly when the swept piece never overlaps the other piece.

    Piece B is pushed away from A along ``angle`` (at least ``gap``) until they are disjoint;
    then for 72 sample directions the ray test with shapely (sweep far, measure overlap area)
    must agree with the cones, except within a small angle of an arc end.
    """
    shift = np.array([math.cos(angle), math.sin(angle)])
    pa = shapely.Polygon(a)
    t = gap
    while shapely.Polygon(b + t * shift).intersection(pa).area > 0:
        t += 0.05
    b = b + t * shift
    d = pair_directions([a], [b])
    for k in range(72):
        th = 2 * math.pi * k / 72 + 0.013
        v = np.array([math.cos(th), math.sin(th)])
        near_end = any(
            min(abs((th - e + math.pi) % (2 * math.pi) - math.pi) for e in arc) < 1e-6
            for arc in d.arcs
        )
        if near_end:
            continue
        swept = shapely.convex_hull(shapely.MultiPoint(np.vstack([a, a + 50 * v])))
        hits = swept.intersection(shapely.Polygon(b)).area > 1e-14  # slivers count
        assert allowed(d, v) == (not hits), (th, d.arcs)


def test_decomposition_tiles_the_polygon():
    poly = make_polygon(
        [[0, 0], [6, 0], [6, 4], [4, 4], [4, 2], [2, 2], [2, 4], [0, 4]],
        [[[0.5, 0.5], [1, 0.5], [1, 1]]],
    )
    pieces = convex_pieces(poly)
    union = shapely.union_all([shapely.Polygon(p) for p in pieces])
    assert union.symmetric_difference(poly.to_shapely()).area < 1e-9
    assert math.isclose(sum(shapely.Polygon(p).area for p in pieces), poly.area, rel_tol=1e-12)
