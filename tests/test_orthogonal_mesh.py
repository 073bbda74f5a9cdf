"""Exact box decompositions of orthogonal meshes (``geometry.orthogonal_mesh``): the grid, the
exact occupancy and the greedy boxes, on the voxel solids of ``test_mesh_solid``."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from assemblyplan.geometry.orthogonal_mesh import grid_shape, is_orthogonal, orthogonal_boxes
from test_mesh_solid import SHAPES, voxel_mesh


def _volume(boxes):
    return sum(float(np.prod(hi - lo)) for lo, hi in boxes)


def test_orthogonal_boxes():
    V, F = voxel_mesh([(0, 0, 0), (1, 0, 0), (0, 1, 0)])
    assert is_orthogonal(V, F)
    boxes = orthogonal_boxes(V, F)
    assert sorted((lo.tolist(), hi.tolist()) for lo, hi in boxes) in (
        [([0, 0, 0], [1, 2, 1]), ([1, 0, 0], [2, 1, 1])],
        [([0, 0, 0], [2, 1, 1]), ([0, 1, 0], [1, 2, 1])],
    )
    V2, F2 = SHAPES["sheared L"][0]
    assert not is_orthogonal(V2, F2)
    with pytest.raises(ValueError, match="not orthogonal: face"):
        orthogonal_boxes(V2, F2)


def test_boxes_cover_random_voxel_solids_exactly():
    rng = np.random.default_rng(11)
    for _ in range(5):
        cells = {c for c in itertools.product(range(4), repeat=3) if rng.random() < 0.5}
        V, F = voxel_mesh(cells)
        boxes = orthogonal_boxes(V, F)
        assert _volume(boxes) == pytest.approx(len(cells))
        covered = set()
        for lo, hi in boxes:
            ranges = [range(int(a), int(b)) for a, b in zip(lo, hi, strict=True)]
            inside = set(itertools.product(*ranges))
            assert not inside & covered  # disjoint
            covered |= inside
        assert covered == cells


def test_the_grid_and_its_limits():
    V, F = voxel_mesh([(0, 0, 0), (2, 0, 0)])
    assert grid_shape(V) == (3, 1, 1)  # x: 0, 1, 2, 3
    assert len(orthogonal_boxes(V, F)) == 2
    with pytest.raises(ValueError, match=r"grid has 3 cells, more than 2 \(max_cells\)"):
        orthogonal_boxes(V, F, max_cells=2)
    with pytest.raises(ValueError, match=r"needs more than 1 pieces \(max_pieces=1\)"):
        orthogonal_boxes(V, F, max_pieces=1)


def test_doubly_enclosed_and_inward_cells_are_refused():
    V, F = voxel_mesh([(0, 0, 0)])
    W, G = np.vstack([V, V + 0.5]), np.vstack([F, F + len(V)])
    with pytest.raises(ValueError, match=r"the point \(0\.75, 0\.75, 0\.75\) is enclosed 2 times"):
        orthogonal_boxes(W, G)
    with pytest.raises(ValueError, match="is enclosed -1 times"):
        orthogonal_boxes(V, F[:, ::-1])
