"""Exact convex pieces of closed triangle meshes (``docs/design.md``, "The house as it stands",
"Meshes"): ``mesh_pieces``.

Every decomposition is checked independently of how it was made: the pieces' volumes add up to
the mesh's volume, no two pieces overlap (their intersection volume, by clipping, is 0), and
random points (fixed seed) lie in a piece exactly when the mesh's winding number says they are
inside. The meshes are built here with numpy: voxel solids (non-manifold edges included),
prisms over triangulated regions (tubes with and without a slot, a sheared L), a tetrahedron.
The builders and the check are shared with the tests of the decompositions' modules
(``test_winding``, ``test_orthogonal_mesh``, ``test_bsp``).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.geometry.bsp import bsp_pieces
from assemblyplan.geometry.mesh_solid import mesh_pieces
from assemblyplan.geometry.polytope import intersection_volume, make_polytope
from assemblyplan.geometry.winding import check_closed, mesh_volume, winding_numbers
from assemblyplan.problem import spatial_part

# ---------------------------------------------------------------------------------------------
# meshes


def voxel_mesh(cells):
    """Boundary of a union of unit voxels: every voxel square not shared with another voxel, as
    two outward triangles; vertices shared by coordinates (so cubes meeting along an edge give
    a non-manifold edge)."""
    cells = {tuple(c) for c in cells}
    index: dict[tuple[int, int, int], int] = {}
    faces = []
    for cell in sorted(cells):
        for axis, sign in itertools.product(range(3), (-1, 1)):
            nb = list(cell)
            nb[axis] += sign
            if tuple(nb) in cells:
                continue
            u, v = (axis + 1) % 3, (axis + 2) % 3  # (u, v, axis) is right-handed
            corners = []
            for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                p = list(cell)
                p[axis] += sign > 0
                p[u] += du
                p[v] += dv
                corners.append(index.setdefault(tuple(p), len(index)))
            if sign < 0:
                corners.reverse()
            a, b, c, d = corners
            faces += [[a, b, c], [a, c, d]]
    return np.array(sorted(index, key=index.__getitem__), dtype=float), np.array(faces)


def extrude(points, triangles, height=1.0, shear=(0.0, 0.0)):
    """Prism over a region of the plane given by ccw triangles; the top moved by
    ``shear * height``. Side walls along the region's boundary edges (used by one triangle)."""
    P = np.asarray(points, dtype=float)
    T = np.asarray(triangles)
    n = len(P)
    V = np.vstack(
        [
            np.column_stack([P, np.zeros(n)]),
            np.column_stack([P + np.asarray(shear) * height, np.full(n, height)]),
        ]
    )
    faces = [t[::-1] for t in T] + [t + n for t in T]
    edges = {(int(t[k]), int(t[(k + 1) % 3])) for t in T for k in range(3)}
    for a, b in sorted(edges):
        if (b, a) not in edges:
            faces += [[a, b, b + n], [a, b + n, a + n]]
    return V, np.array(faces)


def ngon(k, r):
    t = 2 * np.pi * np.arange(k) / k
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def tube(k, r_out=2.0, r_in=1.0, slot=False):
    """Regular ``k``-sided prism with a regular ``k``-sided prismatic hole; with ``slot`` the
    middle fifth of the wall between the first two sides is cut away (a C-shaped prism)."""
    outer, inner = ngon(k, r_out), ngon(k, r_in)
    if slot:

        def ring(R):
            return np.vstack([R[0] + 0.6 * (R[1] - R[0]), R[1:], R[0], R[0] + 0.4 * (R[1] - R[0])])

        outer, inner = ring(outer), ring(inner)
    m = len(outer)
    steps = m - 1 if slot else m
    T = []
    for i in range(steps):
        j = (i + 1) % m
        T += [[i, j, m + j], [i, m + j, m + i]]
    return extrude(np.vstack([outer, inner]), T)


def cylinder(k):
    """A ``k``-sided prism whose caps are fans around their centres: ``4 k`` triangles."""
    P = np.vstack([ngon(k, 1.0), [[0.0, 0.0]]])
    return extrude(P, [[i, (i + 1) % k, k] for i in range(k)])


L_RING = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
L_TRIANGLES = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]
TET = (
    np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float),
    np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]),
)

SHAPES = {
    "cube": (voxel_mesh([(0, 0, 0)]), 1),
    "cubes sharing an edge": (voxel_mesh([(0, 0, 0), (1, 1, 0)]), 2),
    "L of voxels": (voxel_mesh([(0, 0, 0), (1, 0, 0), (0, 1, 0)]), 2),
    "tetrahedron": (TET, 1),
    "triangular prism": (extrude([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], 2.0), 1),
    "octagonal tube": (tube(8), 8),
    "octagonal tube with a slot": (tube(8, slot=True), 9),
    "sheared L": (extrude(L_RING, L_TRIANGLES, 1.0, shear=(0.3, 0.2)), 2),
}


# ---------------------------------------------------------------------------------------------
# the independent check


def check_tiling(V, F, pieces, samples=3000, seed=0):
    """Volumes add up, interiors are disjoint, and a random point is in a piece iff inside."""
    polys = [make_polytope(p) for p in pieces]
    volume = mesh_volume(V, F)
    assert sum(P.volume for P in polys) == pytest.approx(volume, rel=1e-9)
    for P, Q in itertools.combinations(polys, 2):
        assert intersection_volume(P, Q) <= 1e-9 * volume
    lo, hi = V.min(axis=0), V.max(axis=0)
    pad = 0.1 * (hi - lo)
    X = np.random.default_rng(seed).uniform(lo - pad, hi + pad, size=(samples, 3))
    w = winding_numbers(V, F, X)
    assert np.all((np.abs(w) < 1e-6) | (np.abs(w - 1) < 1e-6))  # no point on the surface
    slack = 1e-9 * float(np.linalg.norm(hi - lo))
    hits = np.zeros(samples, dtype=int)
    for P in polys:
        hits += np.all(P.offsets + slack >= X @ P.normals.T, axis=1)
    inside = w > 0.5
    assert np.all(hits[inside] == 1)
    assert np.all(hits[~inside] == 0)


@pytest.mark.parametrize("name", list(SHAPES))
def test_pieces_tile_the_solid(name):
    (V, F), expected = SHAPES[name]
    check_closed(F)
    pieces = mesh_pieces(V, F)
    assert len(pieces) == expected
    for p in pieces:
        assert p.shape[1] == 3 and not p.flags.writeable
    check_tiling(V, F, pieces)
    part = spatial_part("P", convex_pieces=pieces)  # a valid part as it stands
    assert len(part.pieces) == expected


def test_random_voxel_solids_both_ways():
    rng = np.random.default_rng(7)
    for _ in range(4):
        cells = [c for c in itertools.product(range(3), repeat=3) if rng.random() < 0.6]
        V, F = voxel_mesh(cells)
        boxes = mesh_pieces(V, F)
        check_tiling(V, F, boxes, samples=1000)
        check_tiling(V, F, bsp_pieces(V, F), samples=1000)
        assert len(boxes) <= len(cells)


def test_tubes_give_one_piece_per_side():
    for k in (3, 5, 12):
        V, F = tube(k)
        pieces = mesh_pieces(V, F)
        assert len(pieces) == k
        check_tiling(V, F, pieces, samples=1000)


def test_translated_far_away_and_scaled():
    (V, F), expected = SHAPES["octagonal tube"]
    W = V * 1e-3 + np.array([1e4, -2e4, 3e4])
    pieces = mesh_pieces(W, F)
    assert len(pieces) == expected
    check_tiling(W, F, pieces, samples=500)


# ---------------------------------------------------------------------------------------------
# boxes and orientation


def test_a_voxel_staircase_needs_few_boxes():
    cells = [(x, y, z) for x in range(4) for y in range(4) for z in range(4) if x + y + z <= 4]
    V, F = voxel_mesh(cells)
    boxes = mesh_pieces(V, F)
    check_tiling(V, F, boxes, samples=1000)
    assert len(cells) == 32 and len(boxes) <= 12


def test_volume_and_orientation():
    V, F = voxel_mesh([(0, 0, 0), (1, 0, 0), (0, 1, 0)])
    assert mesh_volume(V, F) == pytest.approx(3.0)
    assert mesh_volume(V, F[:, ::-1]) == pytest.approx(-3.0)
    with pytest.raises(ValueError, match=r"encloses no volume: its volume is -3 \(are its faces"):
        mesh_pieces(V, F[:, ::-1])


# ---------------------------------------------------------------------------------------------
# bad input


def test_a_hole_in_the_surface_is_refused():
    V, F = voxel_mesh([(0, 0, 0)])
    holed = np.delete(F, 5, axis=0)
    with pytest.raises(ValueError, match="the mesh is not closed: edge ") as info:
        check_closed(holed)
    assert str(info.value).count("\n") == 0
    assert "used once" in str(info.value) and "but 0 times" in str(info.value)
    with pytest.raises(ValueError, match="the mesh is not closed"):
        mesh_pieces(V, holed)
    check_closed(F)
    # non-manifold but closed: two cubes along an edge
    check_closed(voxel_mesh([(0, 0, 0), (1, 1, 0)])[1])


@pytest.mark.parametrize(
    ("vertices", "faces", "message"),
    [
        ([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], r"vertices: expected an \(n, 3\) array"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 5]], "vertex index 5 is out of range"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1]], r"faces: expected an \(m, 3\) array"),
        ([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], "NaN or infinite"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 1.5]], "whole numbers"),
    ],
)
def test_malformed_arrays(vertices, faces, message):
    with pytest.raises(ValueError, match=message):
        mesh_pieces(vertices, faces)


def test_overlapping_shells_are_refused():
    V, F = voxel_mesh([(0, 0, 0)])
    W, G = np.vstack([V, V + 0.5]), np.vstack([F, F + len(V)])
    with pytest.raises(ValueError, match=r"does not bound a solid: the point .* is enclosed 2"):
        mesh_pieces(W, G)
    V, F = TET
    W, G = np.vstack([V, V + 0.1]), np.vstack([F, F + len(V)])
    with pytest.raises(ValueError, match=r"does not bound a solid: its volume 0\.333333 exceeds"):
        mesh_pieces(W, G)
    with pytest.raises(ValueError, match="does not bound a solid: its winding number at"):
        bsp_pieces(W, G)
    V, F = tube(8)  # not convex: the partition finds the doubly covered cells
    W, G = np.vstack([V, V + np.array([0, 0, 0.7])]), np.vstack([F, F + len(V)])
    with pytest.raises(ValueError, match="does not bound a solid: its winding number at"):
        mesh_pieces(W, G)


def test_too_many_pieces():
    V, F = tube(8)
    with pytest.raises(ValueError, match=r"^the convex decomposition needs more than 5 pieces"):
        mesh_pieces(V, F, max_pieces=5)
    V, F = voxel_mesh([(0, 0, 0), (1, 1, 0)])
    with pytest.raises(ValueError, match=r"needs more than 1 pieces \(max_pieces=1\)"):
        mesh_pieces(V, F, max_pieces=1)
    with pytest.raises(ValueError, match="max_pieces must be a positive whole number"):
        mesh_pieces(V, F, max_pieces=0)


@pytest.mark.parametrize("name", ["L of voxels", "octagonal tube"])
def test_the_budget_is_checked(name):
    (V, F), _ = SHAPES[name]
    late = Budget(time_limit=1.0, clock=itertools.chain([0.0], itertools.repeat(5.0)).__next__)
    with pytest.raises(Exhausted):
        mesh_pieces(V, F, budget=late)


def test_the_volume_self_check_refuses_a_wrong_decomposition(monkeypatch):
    from assemblyplan.geometry import mesh_solid

    V, F = tube(8)
    pieces = mesh_pieces(V, F)
    monkeypatch.setattr(mesh_solid, "bsp_pieces", lambda *a, **k: pieces[1:])  # one missing
    with pytest.raises(ValueError, match=r"have volume .*, the solid .*: the decomposition failed"):
        mesh_pieces(V, F)
    monkeypatch.setattr(mesh_solid, "bsp_pieces", lambda *a, **k: (*pieces, pieces[0]))  # twice
    with pytest.raises(ValueError, match="the decomposition failed"):
        mesh_pieces(V, F)


def test_inputs_are_not_modified():
    V, F = tube(8, slot=True)
    V0, F0 = V.copy(), F.copy()
    mesh_pieces(V, F)
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(F, F0)


# ---------------------------------------------------------------------------------------------
# size


def test_large_meshes_give_one_piece_per_convex_part():
    V, F = cylinder(128)
    assert len(F) == 512
    (piece,) = mesh_pieces(V, F)
    assert len(piece) == 2 * 128  # the fan centres are no corners
    V, F = tube(256)
    pieces = mesh_pieces(V, F)
    assert len(pieces) == 256
    total = sum(make_polytope(p).volume for p in pieces)
    assert total == pytest.approx(mesh_volume(V, F), rel=1e-9)


def test_a_1250_sided_tube_is_cut_into_its_1250_wedges():
    """10,000 triangles (the size of the benchmark's largest annulus): one wedge per side, and the
    wedges tile the tube: their volumes add up, and random points (fixed seed) lie in exactly
    one wedge inside the tube and in none outside it."""
    from scipy.spatial import ConvexHull

    V, F = tube(1250)
    assert len(F) == 10_000
    pieces = mesh_pieces(V, F)
    assert len(pieces) == 1250
    hulls = [ConvexHull(p) for p in pieces]
    assert sum(h.volume for h in hulls) == pytest.approx(mesh_volume(V, F), rel=1e-9)
    X = np.random.default_rng(5).uniform([-2.2, -2.2, -0.1], [2.2, 2.2, 1.1], size=(4000, 3))
    r = np.linalg.norm(X[:, :2], axis=1)
    # clear of the walls (the polygons are within 1 - cos(pi / 1250) of their circles) and caps
    clear = (np.abs(r - 1) > 1e-3) & (np.abs(r - 2) > 1e-3) & (np.abs(X[:, 2] - 0.5) < 0.49)
    clear |= (X[:, 2] < -0.01) | (X[:, 2] > 1.01)
    X, r = X[clear], r[clear]
    inside = (r > 1) & (r < 2) & (X[:, 2] > 0) & (X[:, 2] < 1)
    hits = np.zeros(len(X), dtype=int)
    slack = 1e-9 * 4
    for h in hulls:
        hits += np.all(X @ h.equations[:, :3].T + h.equations[:, 3] <= slack, axis=1)
    assert inside.sum() > 1000 and np.all(hits[inside] == 1) and np.all(hits[~inside] == 0)
