"""Closed meshes as solids (``geometry.winding``): input cleaning, closedness, enclosed volume
and generalised winding numbers, checked on the meshes of ``test_mesh_solid`` against what they
are known to be (a tetrahedron, tubes, voxel solids)."""

from __future__ import annotations

import numpy as np
import pytest

from assemblyplan.geometry.winding import (
    check_closed,
    clean_mesh,
    mesh_size,
    mesh_volume,
    signed_volumes,
    winding_numbers,
)
from test_mesh_solid import TET, tube, voxel_mesh


def test_winding_numbers():
    V, F = TET
    w = winding_numbers(V, F, [[0.1, 0.1, 0.1], [2, 2, 2], [0.2, 0.2, 0.0], [-1, 0.3, 0.2]])
    np.testing.assert_allclose(w, [1, 0, 0.5, 0], atol=1e-12)
    # many points and faces: the blocks add up the same
    Vt, Ft = tube(64)
    X = np.random.default_rng(3).uniform(-2.5, 2.5, size=(5000, 3))
    w = winding_numbers(Vt, Ft, X)
    r = np.linalg.norm(X[:, :2], axis=1)
    clear = (r < 0.9) | ((r > 1.05) & (r < 1.9)) | (r > 2.05)
    inside = (r > 1.05) & (r < 1.9) & (X[:, 2] > 0) & (X[:, 2] < 1)
    np.testing.assert_allclose(w[clear], inside[clear].astype(float), atol=1e-9)


def test_winding_numbers_count_nested_and_inward_shells():
    V, F = voxel_mesh([(0, 0, 0)])
    twice = np.vstack([V, V]), np.vstack([F, F + len(V)])
    inward = V, F[:, ::-1]
    centre = [[0.5, 0.5, 0.5]]
    np.testing.assert_allclose(winding_numbers(*twice, centre), [2.0], atol=1e-12)
    np.testing.assert_allclose(winding_numbers(*inward, centre), [-1.0], atol=1e-12)


def test_a_flipped_face_is_refused():
    bad = TET[1].copy()
    bad[3] = bad[3][::-1]
    with pytest.raises(ValueError, match="edge 2-1 of face 0 is used twice from 2 to 1 but 0"):
        check_closed(bad)


def test_closed_includes_non_manifold_edges():
    check_closed(voxel_mesh([(0, 0, 0), (1, 1, 0)])[1])  # two cubes along an edge
    with pytest.raises(ValueError, match=r"is used once from .* but 0 times"):
        check_closed(np.delete(voxel_mesh([(0, 0, 0), (1, 1, 0)])[1], 0, axis=0))


def test_volume_signs_and_far_away_meshes():
    V, F = voxel_mesh([(0, 0, 0), (1, 0, 0), (0, 1, 0)])
    assert mesh_volume(V, F) == pytest.approx(3.0)
    assert mesh_volume(V, F[:, ::-1]) == pytest.approx(-3.0)
    far = V * 1e-3 + 1e6
    assert mesh_volume(far, F) == pytest.approx(3e-9, rel=1e-6)
    assert signed_volumes(V, F).sum() == pytest.approx(18.0)
    assert mesh_size(V) == pytest.approx(np.sqrt(9.0))


def test_clean_mesh_copies_and_names_the_fault():
    V, F = TET
    W, G = clean_mesh(V, F)
    W[0, 0] = 7.0
    assert V[0, 0] == 0.0 and G.dtype == np.intp
    with pytest.raises(ValueError, match="vertex index -1 is negative"):
        clean_mesh(V, [[0, 1, -1]])
    with pytest.raises(ValueError, match=r"faces: expected an \(m, 3\) array"):
        clean_mesh(V, np.zeros((0, 3), dtype=int))
    with pytest.raises(ValueError, match="NaN or infinite"):
        clean_mesh([[0, 0, np.inf], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
