"""Coplanar planes grouped by spatial hashing (``geometry.coplanar``), against all pairs."""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from assemblyplan.geometry.coplanar import group_planes
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance


def _reference_groups(n, off, size, tol):
    """The plane grouping by all pairs within ``2 tol.length`` (either orientation), chained."""
    k = len(n)
    key = np.column_stack([n, off / size])
    pairs = cKDTree(np.vstack([key, -key])).query_pairs(2 * tol.length, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0] % k, pairs[:, 1] % k)), shape=(k, k))
    return connected_components(graph, directed=False)[1]


def _planes(rng, tol, clusters=40):
    """Clusters of planes a fraction of the tolerance apart, chains of them, planes just beyond
    it, some reversed."""
    base = rng.normal(size=(clusters, 3))
    base /= np.linalg.norm(base, axis=1)[:, None]
    n, off = [], []
    for b in base:
        c = rng.uniform(-1, 1)
        steps = rng.choice([0.3, 0.9, 1.5, 2.5], size=rng.integers(1, 6)) * tol.length
        for s in np.concatenate([[0.0], np.cumsum(steps)]):
            sign = rng.choice([-1.0, 1.0])
            n.append(sign * b)
            off.append(sign * (c + s))
    return np.array(n), np.array(off)


def test_plane_groups_match_all_pairs():
    for seed, tol in [(2, DEFAULT_TOLERANCE), (3, Tolerance(length=1e-6))]:
        n, off = _planes(np.random.default_rng(seed), tol)
        label, rep = group_planes(n, off, np.ones(len(n)), 1.0, tol=tol)
        ref = _reference_groups(n, off, 1.0, tol)
        _, first = np.unique(ref, return_index=True)
        rank = np.empty(len(first), dtype=int)
        rank[np.argsort(first)] = np.arange(len(first))
        np.testing.assert_array_equal(label, rank[ref])  # the same groups, numbered alike
        assert np.all(label[rep] == np.arange(len(rep)))
        assert len(rep) > 40  # some planes beyond the tolerance stay apart


def test_the_heaviest_plane_represents_its_group():
    n = np.tile([[0.0, 1.0, 0.0]], (4, 1))
    label, rep = group_planes(n, np.zeros(4), np.array([1.0, 5.0, 5.0, 2.0]))
    assert label.tolist() == [0, 0, 0, 0] and rep.tolist() == [1]


def test_thousands_of_coplanar_planes_are_one_group():
    """A flat cap of 20,000 triangles: one group (the pairwise way had 2 * 10^8 pairs)."""
    rng = np.random.default_rng(0)
    n = np.tile([[0.0, 0.0, 1.0]], (20_000, 1)) + rng.normal(scale=1e-12, size=(20_000, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    label, rep = group_planes(n, rng.normal(scale=1e-12, size=20_000), np.ones(20_000))
    assert set(label.tolist()) == {0} and len(rep) == 1
