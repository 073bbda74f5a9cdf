"""The binary space partition of a closed mesh (``geometry.bsp``, ``geometry.bsp_tree``), on its
own: every shape of ``test_mesh_solid`` tiled exactly, the winding numbers of the leaves found
along the tree (few computed directly, the same as all computed directly), coincident faces of
opposite orientation, and overlapping copies refused."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import assemblyplan.geometry.bsp_tree as bsp_tree
from assemblyplan.geometry.bsp import bsp_pieces, mesh_hull
from assemblyplan.geometry.winding import winding_numbers
from test_mesh_solid import SHAPES, check_tiling, tube, voxel_mesh


@pytest.mark.parametrize("name", list(SHAPES))
def test_the_partition_alone_tiles_every_shape(name):
    """The binary space partition without the shortcuts (grid, hull) is exact too."""
    (V, F), expected = SHAPES[name]
    pieces = bsp_pieces(V, F)
    assert len(pieces) <= expected + 1
    check_tiling(V, F, pieces, samples=1000, seed=1)


def test_random_voxel_solids():
    rng = np.random.default_rng(17)
    for _ in range(3):
        cells = [c for c in itertools.product(range(3), repeat=3) if rng.random() < 0.5]
        V, F = voxel_mesh(cells)
        check_tiling(V, F, bsp_pieces(V, F), samples=1000)


def test_a_hull_handed_over_gives_the_same_pieces():
    V, F = tube(12, slot=True)
    alone = bsp_pieces(V, F)
    given = bsp_pieces(V, F, hull=mesh_hull(V, F))
    assert len(alone) == len(given)
    for a, b in zip(alone, given, strict=True):
        np.testing.assert_array_equal(a, b)


def test_few_winding_numbers_are_computed_directly(monkeypatch):
    """The leaves' winding numbers follow from their neighbours': one direct evaluation for the
    tube's 64 wedges and its hole, and the pieces are the same."""
    evaluated = []

    def counted(vertices, faces, points, *, budget=None):
        evaluated.append(len(np.asarray(points).reshape(-1, 3)))
        return winding_numbers(vertices, faces, points, budget=budget)

    V, F = tube(64)
    expected = bsp_pieces(V, F)
    monkeypatch.setattr(bsp_tree, "winding_numbers", counted)
    pieces = bsp_pieces(V, F)
    assert sum(evaluated) == 1
    assert len(pieces) == len(expected) == 64
    check_tiling(V, F, pieces, samples=1000)


def test_the_links_agree_with_every_leaf_computed_directly():
    """On rotated voxel solids (many coplanar faces, coincident planes, empty halves) the leaves'
    winding numbers along the tree are those computed one by one."""
    from assemblyplan.geometry import bsp

    seen = {}

    def both(mesh, tree, leaf_node, centres, eps, **kw):
        kw.pop("along_tree", None)
        along = bsp_tree.leaf_windings(mesh, tree, leaf_node, centres, eps, **kw)
        alone = bsp_tree.leaf_windings(mesh, tree, leaf_node, centres, eps, along_tree=False, **kw)
        np.testing.assert_array_equal(along, alone)
        seen["leaves"] = seen.get("leaves", 0) + len(along)
        return along

    rng = np.random.default_rng(23)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(bsp, "leaf_windings", both)
        for _ in range(4):
            cells = [c for c in itertools.product(range(3), repeat=3) if rng.random() < 0.5]
            V, F = voxel_mesh(cells or [(0, 0, 0)])
            R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
            check_tiling(V @ R.T, F, bsp_pieces(V @ R.T, F), samples=500)
    assert seen["leaves"] > 40


def test_coincident_faces_of_opposite_orientation_are_inside_on_both_sides():
    """Two cubes side by side whose shared square is in the mesh twice, once each way (as voxel
    exporters write it): the faces cancel, both cubes are solid, and they merge into one box."""
    V = np.array([[x, y, z] for x in (0, 1, 2) for y in (0, 1) for z in (0, 1)], float)
    quads = []
    for x0 in (0, 1):
        i = 4 * x0
        quads += [[i, i + 1, i + 3, i + 2], [i + 4, i + 6, i + 7, i + 5]]
        quads += [[i, i + 4, i + 5, i + 1], [i + 2, i + 3, i + 7, i + 6]]
        quads += [[i, i + 2, i + 6, i + 4], [i + 1, i + 5, i + 7, i + 3]]
    F = np.array([[a, b, c] for a, b, c, d in quads] + [[a, c, d] for a, b, c, d in quads])
    R = np.linalg.qr(np.random.default_rng(4).normal(size=(3, 3)))[0]  # not along the axes
    W = V @ R.T
    assert len(bsp_pieces(W, F, merge=False)) == 2
    (piece,) = bsp_pieces(W, F)
    assert len(piece) == 8
    check_tiling(W, F, (piece,), samples=1000)


def test_overlapping_copies_are_refused():
    V, F = SHAPES["sheared L"][0]
    W, G = np.vstack([V, V + 0.5]), np.vstack([F, F + len(V)])
    with pytest.raises(ValueError, match=r"does not bound a solid: its winding number at .* is 2"):
        bsp_pieces(W, G)


def test_a_wrong_labelling_along_the_tree_is_caught_by_the_volume(monkeypatch):
    """If the links gave a solid wedge the winding number 0, the pieces' volumes would fall
    short of the mesh's: every leaf is then computed directly, and the pieces are right."""
    from assemblyplan.geometry import bsp

    real = bsp_tree.leaf_windings
    passes = []

    def wrong_along_the_tree(mesh, tree, leaf_node, centres, eps, *, along_tree=True, **kw):
        passes.append(along_tree)
        w = real(mesh, tree, leaf_node, centres, eps, along_tree=along_tree, **kw)
        if along_tree:
            w = w.copy()
            w[int(np.argmax(w == 1))] = 0
        return w

    V, F = tube(12)
    expected = bsp_pieces(V, F)
    monkeypatch.setattr(bsp, "leaf_windings", wrong_along_the_tree)
    pieces = bsp_pieces(V, F)
    assert passes == [True, False]
    assert len(pieces) == len(expected) == 12
    check_tiling(V, F, pieces, samples=500)
