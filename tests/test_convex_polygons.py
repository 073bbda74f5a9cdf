"""Convex polygons end to end and their clipping (``geometry.convex_polygons``): areas add up,
neighbours get the same crossing points bitwise, corners on the plane go to both sides."""

from __future__ import annotations

import numpy as np
import pytest

from assemblyplan.geometry.convex_polygons import (
    area_vectors,
    clip_polygons,
    plane_basis,
    section,
    signed_distances,
    starts,
    subset,
)


def _polygons(rng, count):
    """Regular polygons of 3 to 9 corners in random planes, end to end."""
    pts, lengths = [], []
    for _ in range(count):
        k = int(rng.integers(3, 10))
        normal = rng.normal(size=3)
        normal /= np.linalg.norm(normal)
        u, v = plane_basis(normal[None, :])
        t = 2 * np.pi * (np.arange(k) + rng.uniform()) / k
        r = rng.uniform(0.1, 1.0)
        pts.append(rng.normal(size=3) + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v))
        lengths.append(k)
    return np.vstack(pts), starts(np.array(lengths))


def test_the_parts_areas_add_up():
    rng = np.random.default_rng(8)
    points, start = _polygons(rng, 300)
    n, c = np.array([0.6, 0.0, 0.8]), 0.1
    d = signed_distances(points, n, c)
    lengths = np.diff(start)
    lo, hi = np.minimum.reduceat(d, start[:-1]), np.maximum.reduceat(d, start[:-1])
    cut = (lo < -1e-9) & (hi > 1e-9)
    assert 20 < cut.sum() < 300
    pts, st = subset(points, start, lengths, cut)
    (b, bs), (a, as_), crossings = clip_polygons(pts, st, d[np.repeat(cut, lengths)], 1e-9)
    whole = np.linalg.norm(area_vectors(pts, st), axis=1)
    parts = np.linalg.norm(area_vectors(b, bs), axis=1) + np.linalg.norm(
        area_vectors(a, as_), axis=1
    )
    np.testing.assert_allclose(parts, whole, rtol=1e-9)
    assert np.all(signed_distances(b, n, c) <= 1e-9) and np.all(signed_distances(a, n, c) >= -1e-9)
    assert len(crossings) == 2 * cut.sum()  # a convex polygon is crossed twice


def test_two_polygons_sharing_an_edge_get_the_same_crossing():
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    wall = np.array([[1, 0, 0], [0, 0, 0], [0, 0, 1], [1, 0, 1]], dtype=float)  # the edge reversed
    points = np.vstack([square, wall]) * 0.7 + 0.123456789
    n = np.array([1.0, 2.0, 0.5]) / np.linalg.norm([1.0, 2.0, 0.5])
    c = float(signed_distances(points, n, 0.0)[[0, 1]].mean())
    d = signed_distances(points, n, c)
    _, _, crossings = clip_polygons(points, np.array([0, 4, 8]), d, 1e-12)
    shared = [x for x in crossings if np.all(np.isclose(x[1], 0.123456789))]
    assert len(shared) == 2 and np.array_equal(shared[0], shared[1])


def test_corners_on_the_plane_go_to_both_sides():
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    diagonal = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
    d = signed_distances(square, diagonal, 0.0)
    (b, _), (a, _), crossings = clip_polygons(square, np.array([0, 4]), d, 1e-12)
    assert len(crossings) == 0 and len(b) == 3 and len(a) == 3
    assert {tuple(p) for p in b} & {tuple(p) for p in a} == {(0.0, 0.0, 0.0), (1.0, 1.0, 0.0)}


def test_a_section_is_its_hull_in_order():
    rng = np.random.default_rng(1)
    t = np.sort(rng.uniform(0, 2 * np.pi, size=12))
    ring = np.column_stack([np.cos(t), np.sin(t), np.zeros(12)])
    shuffled = np.vstack([ring, ring[:3]])[rng.permutation(15)]  # duplicates too
    poly = section(shuffled, np.array([1.0, 0, 0]), np.array([0.0, 1, 0]))
    assert poly is not None and len(poly) == 12
    area = np.linalg.norm(area_vectors(poly, np.array([0, 12])))
    expected = np.linalg.norm(area_vectors(ring, np.array([0, 12])))
    assert area == pytest.approx(expected, rel=1e-12)
