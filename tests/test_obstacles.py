"""Pairwise configuration-space obstacles ``K = B (+) (-A)`` as half-spaces (paper §4.1, §4.3.1).

The defining property is checked directly: ``x`` in the interior of ``K`` iff ``A + x`` and ``B``
overlap (measured with :func:`intersection_volume`), away from the boundary of ``K``. Also
``K(B, A) = -K(A, B)``, facets are merged, and in 2D the obstacle is ``minkowski_difference``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from assemblyplan.geometry.minkowski import minkowski_difference
from assemblyplan.geometry.obstacles import (
    obstacle_halfspaces,
    obstacle_polytope,
    obstacle_vertices,
)
from assemblyplan.geometry.polytope import (
    box_polytope,
    intersection_volume,
    make_polytope,
    polygon_halfspaces,
)

CUBE = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
TET = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)


def same_rows(X, Y, atol=1e-9):
    """``X`` and ``Y`` hold the same rows (in any order)."""
    X, Y = np.asarray(X, dtype=float), np.asarray(Y, dtype=float)
    if X.shape != Y.shape:
        return False
    order_x = np.lexsort(np.round(X, 6).T[::-1])
    order_y = np.lexsort(np.round(Y, 6).T[::-1])
    return bool(np.allclose(X[order_x], Y[order_y], atol=atol))


def test_two_unit_cubes_give_the_2x2x2_cube():
    N, c = obstacle_halfspaces(CUBE, CUBE)
    assert N.shape == (6, 3) and c.shape == (6,)
    assert same_rows(N, np.vstack([np.eye(3), -np.eye(3)]))
    np.testing.assert_allclose(c, 1.0)
    assert same_rows(obstacle_vertices(CUBE, CUBE), CUBE * 2 - 1)
    assert obstacle_polytope(CUBE, CUBE).volume == pytest.approx(8.0)
    assert not N.flags.writeable and not c.flags.writeable


def test_box_obstacles_are_boxes():
    A = box_polytope([0, 0, 0], [1, 2, 3])
    B = box_polytope([5, -1, 0], [6, 0, 0.5])
    K = obstacle_polytope(A, B)  # B.lo - A.hi <= x <= B.hi - A.lo
    want = box_polytope([4, -3, -3], [6, 0, 0.5])
    np.testing.assert_array_equal(K.vertices, want.vertices)
    np.testing.assert_allclose(K.normals, want.normals, atol=1e-15)
    np.testing.assert_allclose(K.offsets, want.offsets, atol=1e-12)


def test_tetrahedra_give_the_cuboctahedron():
    K = obstacle_polytope(TET, TET)
    assert len(K.vertices) == 12 and len(K.normals) == 14
    assert sorted(len(f) for f in K.faces) == [3] * 8 + [4] * 6
    assert K.volume == pytest.approx(20 / 6)  # |T - T| = 20 |T| for a tetrahedron


def test_touching_cubes_put_the_origin_on_a_facet():
    N, c = obstacle_halfspaces(CUBE, np.add(CUBE, [1, 0, 0]))  # A left of B, face contact
    d = N @ np.zeros(3) - c
    assert np.isclose(d.max(), 0.0)  # on the boundary: not in the interior
    assert np.all(N @ np.array([0.5, 0, 0]) < c)  # moving A right makes them overlap
    assert np.any(N @ np.array([-0.5, 0, 0]) >= c)


def test_polytopes_and_arrays_are_accepted():
    a = obstacle_halfspaces(make_polytope(TET), box_polytope([0, 0, 0], [1, 1, 1]))
    b = obstacle_halfspaces(TET, CUBE)
    np.testing.assert_allclose(a[0], b[0])
    np.testing.assert_allclose(a[1], b[1])
    with pytest.raises(ValueError, match="different dimension"):
        obstacle_halfspaces(TET, CUBE[:4, :2])
    with pytest.raises(ValueError, match="vertex array"):
        obstacle_halfspaces(TET, [1.0, 2.0])


@st.composite
def piece(draw, dimension, grid=None):
    n = draw(st.integers(dimension + 1, 8))
    if grid:
        coord = st.integers(-3, 3).map(lambda k: k * grid)
    else:
        coord = st.floats(-1, 1, allow_nan=False, allow_infinity=False)
    pts = np.array(
        draw(st.lists(st.lists(coord, min_size=dimension, max_size=dimension), min_size=n))
    )
    try:
        P = make_polytope(pts)
    except ValueError:
        assume(False)
    assume(P.volume > 1e-3)
    return P


def pairs(grid=None):
    return st.sampled_from([2, 3]).flatmap(
        lambda d: st.tuples(
            piece(d, grid),
            piece(d, grid),
            st.lists(st.floats(-3, 3, allow_nan=False), min_size=d, max_size=d),
        )
    )


@given(pairs())
def test_inside_the_obstacle_iff_the_pieces_overlap(args):
    A, B, x = args
    x = np.array(x)
    N, c = obstacle_halfspaces(A, B)
    margin = float((N @ x - c).max())
    assume(abs(margin) > 1e-4)  # away from the boundary of K
    overlap = intersection_volume(A.translated(x), B)
    if margin < 0:
        assert overlap > 0
    else:
        assert overlap == 0.0


@given(pairs(grid=0.5))
def test_inside_the_obstacle_iff_overlap_on_grid_pieces(args):
    """Grid pieces have parallel faces: obstacles with merged coplanar facets."""
    A, B, x = args
    x = np.round(np.array(x) * 4) / 4  # offsets on the grid: many touching placements
    N, c = obstacle_halfspaces(A, B)
    margin = float((N @ x - c).max())
    overlap = intersection_volume(A.translated(x), B)
    if margin < -1e-9:
        assert overlap > 1e-9
    elif margin > -1e-12:  # on the boundary (touching) or outside: no overlap
        assert overlap == pytest.approx(0.0, abs=1e-12)
    # facets are merged: no two facets of K on the same plane
    for i in range(len(N)):
        for j in range(i + 1, len(N)):
            assert np.linalg.norm(N[i] - N[j]) > 1e-9


@given(pairs(grid=0.5))
def test_obstacles_are_antisymmetric(args):
    """``K(B, A) = -K(A, B)``: the same facets negated, the same vertices negated."""
    A, B, _ = args
    N, c = obstacle_halfspaces(A, B)
    M, e = obstacle_halfspaces(B, A)
    assert same_rows(np.column_stack([N, c]), np.column_stack([-M, e]), atol=1e-9)
    assert same_rows(obstacle_vertices(A, B), -obstacle_vertices(B, A), atol=0.0)


@given(pairs())
def test_obstacles_are_antisymmetric_as_sets(args):
    """For any floats (facets nearly coplanar within the merge tolerance may be merged
    differently), ``-K(B, A)`` and ``K(A, B)`` are the same set up to the tolerance."""
    A, B, _ = args
    K, L = obstacle_polytope(A, B), obstacle_polytope(B, A)
    tol = 1e-8 * K.size
    assert np.all(K.normals @ (-L.vertices).T <= K.offsets[:, None] + tol)
    assert np.all(L.normals @ (-K.vertices).T <= L.offsets[:, None] + tol)
    assert K.volume == pytest.approx(L.volume, rel=1e-9)


@given(st.tuples(piece(2), piece(2)))
def test_2d_obstacles_are_the_minkowski_difference(args):
    A, B = args
    ring = minkowski_difference(A.vertices, B.vertices)
    K = obstacle_polytope(A.vertices, B.vertices)
    if len(K.vertices) == len(ring):  # unless nearly collinear vertices were merged
        np.testing.assert_array_equal(K.vertices, ring)
        N, c = polygon_halfspaces(ring)
        np.testing.assert_array_equal(K.normals, N)
        np.testing.assert_array_equal(K.offsets, c)
    else:
        assert len(K.vertices) < len(ring)
        assert all(any(np.array_equal(v, r) for r in ring) for v in K.vertices)


def test_2d_obstacle_of_squares():
    sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    N, c = obstacle_halfspaces(sq, np.add(sq, [1.0, 0.0]))
    assert N.tolist() == [[0, -1], [1, 0], [0, 1], [-1, 0]]
    assert c.tolist() == [1, 2, 1, 0]
    np.testing.assert_array_equal(
        obstacle_vertices(sq, np.add(sq, [1.0, 0.0])),
        minkowski_difference(sq, np.add(sq, [1.0, 0.0])),
    )
