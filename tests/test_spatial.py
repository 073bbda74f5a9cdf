"""Spatial parts: convex polytopes, their intersection volume, 3D assemblies and 3D JSON files.

Parts are unions of convex pieces; assembly files as in ``docs/formats.md``; paper §4.1, §4.3.1.
Polytopes are checked against qhull's own hull (scipy) and intersection volumes against an
independent half-space intersection (scipy's ``HalfspaceIntersection`` from an LP interior point).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, HalfspaceIntersection, QhullError

from assemblyplan.errors import InputError
from assemblyplan.geometry.polytope import (
    ConvexPolytope,
    box_polytope,
    intersection_volume,
    make_polytope,
)
from assemblyplan.io import dump_json, load, load_json, loads_json, save_json
from assemblyplan.problem import Part, make_assembly, planar_part, spatial_part

CUBE = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
TET = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
PRISM = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 2], [1, 0, 2], [0, 1, 2]]


def check_basic(P: ConvexPolytope, points) -> None:
    """Invariants that hold for any input, however close to degenerate: read-only arrays, unit
    normals, every point inside, vertices among the points, faces on their planes, qhull's volume.
    """
    pts = np.unique(np.asarray(points, dtype=float), axis=0)
    for a in (P.vertices, P.normals, P.offsets, *P.faces):
        assert not a.flags.writeable
    np.testing.assert_allclose(np.linalg.norm(P.normals, axis=1), 1.0, rtol=1e-12)
    tol = 1e-8 * P.size
    assert np.all(P.normals @ pts.T <= P.offsets[:, None] + tol)
    assert all(any(np.array_equal(v, p) for p in pts) for v in P.vertices)
    assert len(P.faces) == len(P.normals) == len(P.offsets)
    for k, face in enumerate(P.faces):
        assert len(face) >= P.dimension
        assert np.all(np.abs(P.vertices[face] @ P.normals[k] - P.offsets[k]) <= tol)
    # points within tol of a face are merged into it: the volume may differ by surface x tol
    slack = 10 * tol * P.size ** (P.dimension - 1)
    assert P.volume == pytest.approx(ConvexHull(pts).volume, rel=1e-6, abs=slack)


def check_polytope(P: ConvexPolytope, points) -> None:
    """Invariants for well-conditioned input (points on planes exactly or clearly off them):
    :func:`check_basic`, corners only, facets distinct, faces complete and ccw from outside."""
    check_basic(P, points)
    d = P.dimension
    size = P.size
    for i in range(len(P.normals)):
        for j in range(i + 1, len(P.normals)):
            assert np.linalg.norm(P.normals[i] - P.normals[j]) > 1e-9
    on = np.abs(P.normals @ P.vertices.T - P.offsets[:, None]) <= 1e-9 * size
    assert np.all(on.sum(axis=0) >= d)  # corners
    for k, face in enumerate(P.faces):
        assert set(face.tolist()) == set(np.flatnonzero(on[k]).tolist())
        if d == 3:  # counter-clockwise seen from outside: Newell's normal points outwards
            poly = P.vertices[face]
            newell = np.cross(poly, np.roll(poly, -1, axis=0)).sum(axis=0)
            assert newell @ P.normals[k] > 0
    assert P.volume == pytest.approx(ConvexHull(points).volume, rel=1e-9)


def reference_volume(P: ConvexPolytope, Q: ConvexPolytope) -> float:
    """Intersection volume by scipy's half-space intersection from a Chebyshev centre."""
    d = P.dimension
    N = np.vstack([P.normals, Q.normals])
    c = np.concatenate([P.offsets, Q.offsets])
    res = linprog(
        np.r_[np.zeros(d), -1.0],
        A_ub=np.c_[N, np.ones(len(N))],
        b_ub=c,
        bounds=[(None, None)] * d + [(0, None)],
    )
    if res.status == 2 or res.x[-1] <= 1e-12 * max(P.size, Q.size):
        return 0.0  # empty, or too thin for qhull (and then of negligible volume)
    try:
        hs = HalfspaceIntersection(np.c_[N, -c], res.x[:d])
    except QhullError:  # too thin for qhull's own tolerance: the oracle cannot say
        assume(False)
    return float(ConvexHull(hs.intersections).volume)


# ---------------------------------------------------------------------------------------------
# make_polytope and box_polytope


def test_cube_from_points_and_box_agree():
    P = make_polytope(CUBE)
    check_polytope(P, CUBE)
    assert len(P.vertices) == 8 and len(P.normals) == 6 and P.volume == pytest.approx(1.0)
    B = box_polytope([0, 0, 0], [1, 1, 1])
    np.testing.assert_array_equal(P.vertices, B.vertices)
    np.testing.assert_allclose(P.normals, B.normals, atol=1e-15)
    np.testing.assert_allclose(P.offsets, B.offsets, atol=1e-15)
    assert [f.tolist() for f in P.faces] == [f.tolist() for f in B.faces]
    assert B.volume == 1.0 and B.dimension == 3
    check_polytope(B, CUBE)


def test_box_is_exact():
    B = box_polytope([0.1, -2, 3], [0.3, 5, 3.5])
    assert B.normals.tolist() == [
        [-1, 0, 0],
        [0, -1, 0],
        [0, 0, -1],
        [0, 0, 1],
        [0, 1, 0],
        [1, 0, 0],
    ]
    assert B.offsets.tolist() == [-0.1, 2.0, -3.0, 3.5, 5.0, 0.3]
    assert B.volume == pytest.approx(0.2 * 7 * 0.5)
    assert B.bounds.tolist() == [[0.1, -2, 3], [0.3, 5, 3.5]]
    square = box_polytope([0, 0], [2, 1])
    assert square.vertices.tolist() == [[0, 0], [2, 0], [2, 1], [0, 1]]
    assert square.volume == 2.0 and len(square.faces) == 4


@pytest.mark.parametrize(
    ("lo", "hi", "fragment"),
    [
        ([0, 0, 0], [1, 0, 1], "ymin 0 is not less than ymax 0"),
        ([0, 0, 2], [1, 1, 1], "zmin 2 is not less than zmax 1"),
        ([0, 0, 0], [1, 1], "2 or 3 coordinates"),
        ([0, 0, 0], [1, 1, math.nan], "NaN or infinite"),
        ([0, 0, 0], [1, 1, math.inf], "NaN or infinite"),
        ([0, "a", 0], [1, 1, 1], "must be numbers"),
    ],
)
def test_bad_boxes(lo, hi, fragment):
    with pytest.raises(ValueError, match=f"^box 3: .*{fragment}"):
        box_polytope(lo, hi, "box 3")


def test_tetrahedron():
    P = make_polytope(TET)
    check_polytope(P, TET)
    assert len(P.vertices) == 4 and len(P.normals) == 4
    assert P.volume == pytest.approx(1 / 6)
    assert sorted(len(f) for f in P.faces) == [3, 3, 3, 3]
    slanted = P.normals[np.argmax(P.offsets)]
    np.testing.assert_allclose(slanted, np.ones(3) / math.sqrt(3))


def test_triangular_prism():
    P = make_polytope(PRISM)
    check_polytope(P, PRISM)
    assert len(P.vertices) == 6 and len(P.normals) == 5
    assert sorted(len(f) for f in P.faces) == [3, 3, 4, 4, 4]
    assert P.volume == pytest.approx(1.0)


def test_coplanar_and_collinear_points_are_not_vertices():
    grid = [[x, y, z] for x in (0, 0.5, 1) for y in (0, 0.5, 1) for z in (0, 0.5, 1)]
    P = make_polytope(grid + grid[:5])  # face centres, edge midpoints, the centre, duplicates
    check_polytope(P, grid)
    np.testing.assert_array_equal(P.vertices, np.array(CUBE, dtype=float))
    assert len(P.normals) == 6 and all(len(f) == 4 for f in P.faces)
    # a point off a face by much less than the merge tolerance is merged into it
    P = make_polytope([*CUBE, [0.5, 0.5, 1 + 1e-13]])
    assert len(P.normals) == 6 and len(P.vertices) == 8
    # a point much closer to a corner than the merge tolerance is a duplicate of it
    P = make_polytope([*CUBE, [1e-12, 1, 1 - 1e-12]])
    np.testing.assert_array_equal(P.vertices, np.array(CUBE, dtype=float))
    # a point off the face by a visible amount is a corner (a flat pyramid on top)
    P = make_polytope([*CUBE, [0.5, 0.5, 1.01]])
    assert len(P.vertices) == 9 and len(P.normals) == 9
    check_polytope(P, [*CUBE, [0.5, 0.5, 1.01]])


def test_planar_polytopes():
    P = make_polytope([[2, 2], [0, 0], [2, 0], [1, 0], [0, 2], [1, 1], [0, 2]])
    assert P.vertices.tolist() == [[0, 0], [2, 0], [2, 2], [0, 2]]
    assert P.normals.tolist() == [[0, -1], [1, 0], [0, 1], [-1, 0]]
    assert P.offsets.tolist() == [0, 2, 2, 0]
    assert [f.tolist() for f in P.faces] == [[0, 1], [1, 2], [2, 3], [3, 0]]
    assert P.volume == 4.0 and P.dimension == 2
    check_polytope(P, P.vertices)
    # nearly collinear vertices are merged
    P = make_polytope([[0, 0], [1, 1e-14], [2, 0], [1, 1]])
    assert len(P.vertices) == 3


@pytest.mark.parametrize(
    ("points", "fragment"),
    [
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0.5, 0.2, 0]], "lie on one plane"),
        ([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]], "lie on one line"),
        ([[0, 0, 0], [1, 1, 1]], "only 2 distinct points; a 3D piece needs 4"),
        ([[0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]], "only 1 distinct point;"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, math.nan]], "NaN or infinite"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, -math.inf]], "NaN or infinite"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.5, 0.5, 1e-12]], "lie on one plane"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1e-12, 1e-12]], "only 3 distinct points"),
        (np.array(CUBE) * [1, 1, 1e-12], "lie on one plane"),  # a flat box
        ([[0, 0], [1, 1], [2, 2]], "lie on one line (zero area)"),
        ([[0, 0], [1, 1]], "a 2D piece needs 3"),
        ([[0, 0, 0, 0]] * 5, "got shape (5, 4)"),
        ([0, 1, 2], "got shape (3,)"),
        ([[0, 0, 0], [1, 0]], "expected a list of points"),
        ("cube", "expected a list of points"),
    ],
)
def test_degenerate_pieces_are_rejected(points, fragment):
    with pytest.raises(ValueError) as info:
        make_polytope(points, "piece 7")
    assert str(info.value).startswith("piece 7: ")
    assert fragment in str(info.value)


@st.composite
def point_sets(draw, dimension=3, grid=None):
    """Points with coordinates in [-2, 2]: multiples of ``grid``, or any floats."""
    n = draw(st.integers(dimension + 1, 12))
    if grid:
        coord = st.integers(-round(2 / grid), round(2 / grid)).map(lambda k: k * grid)
    else:
        coord = st.floats(-2, 2, allow_nan=False, allow_infinity=False)
    pts = draw(st.lists(st.lists(coord, min_size=dimension, max_size=dimension), min_size=n))
    return np.array(pts, dtype=float)


def polytope_or_none(pts):
    try:
        return make_polytope(pts)
    except ValueError:
        return None


@given(
    st.sampled_from([2, 3]).flatmap(
        lambda d: st.sampled_from([1.0, 0.5, 1 / 16]).flatmap(lambda g: point_sets(d, g))
    )
)
def test_random_grid_polytopes(pts):
    """Grid points: many coplanar facets to merge, points inside faces and on edges."""
    P = polytope_or_none(pts)
    assume(P is not None)
    check_polytope(P, pts)


@given(st.sampled_from([2, 3]).flatmap(point_sets))
def test_random_float_polytopes(pts):
    """Any floats, including nearly degenerate sets: refused or a consistent polytope."""
    P = polytope_or_none(pts)
    assume(P is not None)
    check_basic(P, pts)


def test_translated_and_contains():
    P = make_polytope(TET).translated([1, 2, 3])
    assert P.bounds.tolist() == [[1, 2, 3], [2, 3, 4]]
    assert P.contains([1.1, 2.1, 3.1]) and not P.contains([0, 0, 0])
    assert P.contains([1.5, 2.5, 3.0])  # on the boundary (closed)


# ---------------------------------------------------------------------------------------------
# intersection volume


def test_intersection_volume_of_boxes_and_touching():
    A = box_polytope([0, 0, 0], [2, 2, 2])
    assert intersection_volume(A, box_polytope([1, 1, 1], [3, 3, 3])) == 1.0
    assert intersection_volume(A, A) == 8.0
    for touching in ([2, 0, 0], [2, 2, 0], [2, 2, 2], [0, 0, -2]):
        B = box_polytope(np.add([0, 0, 0], touching), np.add([2, 2, 2], touching))
        assert intersection_volume(A, B) == 0.0
    assert intersection_volume(A, box_polytope([5, 5, 5], [6, 6, 6])) == 0.0
    # the same boxes through make_polytope (the clipping code, not the box shortcut)
    P = make_polytope([*CUBE, [0.5, 0.5, 0.5]])
    Q = make_polytope(np.add(CUBE, [0.5, 0.25, 0.0]))
    assert intersection_volume(P, Q) == pytest.approx(0.5 * 0.75)
    assert intersection_volume(P, make_polytope(np.add(CUBE, [1, 0.3, 0]))) == 0.0


def test_intersection_volume_of_a_rotated_cube_is_an_octagonal_prism():
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    centred = np.array(CUBE, dtype=float) - 0.5
    A, B = make_polytope(centred), make_polytope(centred @ rot.T)
    octagon = 2 * (math.sqrt(2) - 1)  # regular octagon inside the unit square
    assert intersection_volume(A, B) == pytest.approx(octagon, rel=1e-12)
    assert intersection_volume(B, A) == pytest.approx(octagon, rel=1e-12)


def test_touching_slanted_faces_give_zero():
    tet = make_polytope(TET)
    other = make_polytope([[1, 1, 1], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    assert intersection_volume(tet, other) == 0.0
    assert intersection_volume(other, tet) == 0.0
    # and away from the origin, with awkward floats
    o = np.array([1e3 / 3, -7.1, math.pi])
    assert intersection_volume(tet.translated(o), other.translated(o)) == 0.0
    assert intersection_volume(tet, tet.translated([0.1, 0.1, 0.1])) > 0


def test_intersection_volume_in_the_plane():
    sq = box_polytope([0, 0], [2, 2])
    tri = make_polytope([[1, 1], [3, 1], [1, 3]])
    assert intersection_volume(sq, tri) == pytest.approx(1.0)
    assert intersection_volume(sq, make_polytope([[2, 0], [3, 0], [2, 1]])) == 0.0
    with pytest.raises(ValueError, match="different dimension"):
        intersection_volume(sq, make_polytope(TET))


@given(
    st.sampled_from([2, 3]).flatmap(
        lambda d: st.tuples(point_sets(d), point_sets(d), st.lists(st.floats(-1, 1), min_size=d))
    )
)
def test_intersection_volume_matches_halfspace_intersection(args):
    a, b, shift = args
    P, Q = polytope_or_none(a), polytope_or_none(b)
    assume(P is not None and Q is not None)
    Q = Q.translated(shift[: P.dimension])
    want = reference_volume(P, Q)
    tol = 1e-9 * max(P.size, Q.size) ** P.dimension
    assert intersection_volume(P, Q) == pytest.approx(want, abs=tol)
    assert intersection_volume(Q, P) == pytest.approx(want, abs=tol)
    assert intersection_volume(P, Q) <= min(P.volume, Q.volume) + tol


# ---------------------------------------------------------------------------------------------
# spatial parts and assemblies


def test_spatial_part_from_pieces_and_boxes():
    p = spatial_part("P", convex_pieces=[PRISM, [*CUBE, [0.5, 0.5, 0.5]]])
    assert p.dimension == 3 and p.polygons == () and len(p.pieces) == 2
    assert [len(x) for x in p.pieces] == [6, 8]
    assert all(not x.flags.writeable for x in p.pieces)
    b = spatial_part("B", boxes=[[0, 0, 0, 1, 2, 3], (5, 5, 5, 6, 6, 6)])
    np.testing.assert_array_equal(b.pieces[0], box_polytope([0, 0, 0], [1, 2, 3]).vertices)
    assert b.bounds.tolist() == [[0, 0, 0], [6, 6, 6]]
    arr = spatial_part("C", boxes=np.array([[0, 0, 0, 1, 1, 1]]))
    assert len(arr.pieces) == 1


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({}, "part 'X': give exactly one of convex_pieces and boxes"),
        ({"convex_pieces": [TET], "boxes": []}, "part 'X': give exactly one of"),
        ({"convex_pieces": []}, "part 'X': no pieces (a part needs at least one)"),
        ({"boxes": 3}, "part 'X': boxes must be a list; got 3"),
        ({"convex_pieces": "tet"}, "part 'X': convex_pieces must be a list"),
        (
            {"convex_pieces": [TET, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]]},
            "part 'X': piece 1: its points lie on one plane (zero volume)",
        ),
        ({"convex_pieces": [TET, TET[:3]]}, "part 'X': piece 1: only 3 distinct points"),
        (
            {"convex_pieces": [[[0, 0], [1, 0], [0, 1]]]},
            "part 'X': piece 0: expected [x, y, z] points",
        ),
        ({"convex_pieces": [[*TET[:3], [0, 0, math.nan]]]}, "part 'X': piece 0: a coordinate is"),
        ({"boxes": [[0, 0, 0, 1, 1]]}, "part 'X': box 0: expected [xmin, ymin, zmin, xmax"),
        (
            {"boxes": [[0, 0, 0, 1, 1, 1], [0, 0, 0, 1, 1, 0]]},
            "part 'X': box 1: zmin 0 is not less than zmax 0",
        ),
        ({"boxes": [[0, 0, 0, 1, 1, "z"]]}, "part 'X': box 0: not numbers"),
    ],
)
def test_spatial_part_faults(kwargs, message):
    with pytest.raises(InputError) as info:
        spatial_part("X", **kwargs)
    assert str(info.value).startswith(message), str(info.value)


def test_3d_assembly_overlaps_name_pairs_and_volumes():
    parts = [
        spatial_part("A", boxes=[[0, 0, 0, 2, 2, 2]]),
        spatial_part("B", boxes=[[1, 1, 1, 3, 3, 3]]),
        spatial_part("C", convex_pieces=[np.array(CUBE) * 0.5 + 1.5]),  # [1.5, 2]^3
        spatial_part("D", boxes=[[10, 10, 10, 11, 11, 11]]),
    ]
    with pytest.raises(InputError) as info:
        make_assembly("three", 3, parts, source="f.json")
    assert str(info.value) == (
        "f.json: parts overlap in the given placement: A and B (volume 1) 1 deep, "
        "A and C (volume 0.125) 0.5 deep, B and C (volume 0.125) 1 deep; allow a depth "
        'with --overlap EPS or the file\'s "overlap"'
    )


def test_3d_assembly_touching_parts_are_legal():
    parts = [
        spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1], [1, 0, 0, 2, 1, 1]]),
        spatial_part("B", boxes=[[0, 1, 0, 2, 2, 1]]),  # face contact with both of A's boxes
        spatial_part("C", boxes=[[2, 2, 1, 3, 3, 2]]),  # corner contact with B
        spatial_part("T", convex_pieces=[[[0, 0, 1], [1, 0, 1], [0, 1, 1], [0, 0, 2]]]),
    ]
    asm = make_assembly("touch", 3, parts)
    assert asm.names == ("A", "B", "C", "T") and asm.dimension == 3
    assert asm.bounds.tolist() == [[0, 0, 0], [3, 3, 2]]
    # pieces of the same part may touch each other too; a tiny overlap below the tolerance
    tiny = spatial_part("U", boxes=[[0.5, 0.5, 1 - 1e-12, 0.6, 0.6, 1.5]])
    make_assembly("tiny", 3, [parts[0], tiny])


def test_3d_assembly_checks_pieces_of_parts_built_directly():
    flat = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    cube = np.array(CUBE, dtype=float)
    with pytest.raises(InputError, match=r"^t: part 'B': piece 1: its points lie on one plane"):
        make_assembly("t", 3, [Part("A", 3, (cube,)), Part("B", 3, (cube + 2, flat + 5))])
    # vertex arrays in any order (not hull-sorted) are fine
    make_assembly("ok", 3, [Part("A", 3, (cube[::-1],)), Part("B", 3, (np.add(cube, [1, 0, 0]),))])


def test_2d_assemblies_are_unchanged():
    with pytest.raises(InputError, match=r"A and B \(area 1\)"):
        make_assembly(
            "bad",
            2,
            [
                planar_part("A", [[0, 0], [2, 0], [2, 2], [0, 2]]),
                planar_part("B", [[1, 1], [3, 1], [3, 3], [1, 3]]),
            ],
        )
    with pytest.raises(InputError, match="part 'A' is 3D in a 2D file"):
        make_assembly("mixed", 2, [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]])])


# ---------------------------------------------------------------------------------------------
# 3D assembly files


def doc3(parts, **top):
    d = {"format": 1, "name": "s", "dimension": 3, "parts": parts}
    d.update(top)
    return d


def write(tmp_path: Path, content, name="s.json") -> Path:
    path = tmp_path / name
    path.write_text(content if isinstance(content, str) else json.dumps(content), "utf-8")
    return path


def error(path: Path, *fragments: str) -> str:
    with pytest.raises(InputError) as info:
        load(path)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return message


BOX_A = {"name": "A", "boxes": [[0, 0, 0, 1, 1, 1]]}
TET_B = {"name": "B", "convex_pieces": [[[1, 0, 0], [2, 0, 0], [1, 1, 0], [1, 0, 1]]]}


def test_3d_json_loads_boxes_and_convex_pieces(tmp_path):
    path = write(tmp_path, doc3([BOX_A, TET_B], base="B", groups=[["A", "B"]]))
    asm = load(path)
    assert asm.dimension == 3 and asm.names == ("A", "B") and asm.base == "B"
    assert asm.groups == (("A", "B"),) and asm.source == str(path)
    np.testing.assert_array_equal(asm.part("A").pieces[0], np.array(CUBE, dtype=float))
    assert make_polytope(asm.part("B").pieces[0]).volume == pytest.approx(1 / 6)
    assert asm.part("A").polygons == ()


def test_3d_json_round_trip(tmp_path):
    third = 1 + 1 / 3  # a sliver beside box A (inside it, its 1e-7 height is an overlap)
    pieces = [[[third, 0, 0], [2, 0, 0], [third, math.pi, 0], [third, 0, 1e-7], [1.5, 0.1, 0]]]
    asm = loads_json(json.dumps(doc3([BOX_A, {"name": "C", "convex_pieces": pieces}])))
    target = tmp_path / "saved.json"
    save_json(asm, target)
    again = load_json(target)
    assert again.dimension == 3 and again.names == asm.names
    for a, b in zip(asm.parts, again.parts, strict=True):
        for pa, pb in zip(a.pieces, b.pieces, strict=True):
            np.testing.assert_array_equal(pa, pb)
    dumped = dump_json(asm)
    assert dumped["dimension"] == 3
    assert set(dumped["parts"][0]) == {"name", "convex_pieces"}
    assert len(dumped["parts"][1]["convex_pieces"][0]) == 4  # the inner point is not a vertex


def test_3d_json_overlaps_report_volumes(tmp_path):
    parts = [
        {"name": "A", "boxes": [[0, 0, 0, 2, 2, 2]]},
        {"name": "B", "boxes": [[1, 1, 1, 3, 3, 3]]},
        {"name": "C", "convex_pieces": [[[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]]},
    ]
    message = error(
        write(tmp_path, doc3(parts)),
        "parts overlap in the given placement",
        "A and B (volume 1)",
        "A and C (volume 0.166667)",
    )
    assert "B and C" not in message


def test_3d_json_touching_boxes_are_legal(tmp_path):
    parts = [
        {"name": "A", "boxes": [[0, 0, 0, 1, 1, 1], [1, 0, 0, 2, 1, 1]]},
        {"name": "B", "boxes": [[0, 0, 1, 2, 1, 2]]},
        {"name": "C", "convex_pieces": [[[2, 0, 0], [3, 0, 0], [2, 1, 0], [2, 0, 1]]]},
    ]
    assert load(write(tmp_path, doc3(parts))).names == ("A", "B", "C")


@pytest.mark.parametrize(
    ("part", "fragments"),
    [
        (
            {"name": "B", "convex_pieces": [[[0, 0, 5], [1, 0, 5], [0, 1, 5], [1, 1, 5]]]},
            ["part 'B': piece 0: its points lie on one plane (zero volume)"],
        ),
        (
            {"name": "B", "convex_pieces": [TET_B["convex_pieces"][0], [[5, 5, 5], [6, 6, 6]]]},
            ["part 'B': piece 1: only 2 distinct points; a 3D piece needs 4"],
        ),
        (
            {"name": "B", "boxes": [[2, 0, 0, 3, 1, 1], [3, 0, 0, 3, 1, 1]]},
            ["part 'B': box 1: xmin 3 is not less than xmax 3"],
        ),
        (
            {"name": "B", "boxes": [[2, 0, 0, 3, 1]]},
            ["part 'B': box 0 must be [xmin, ymin, zmin, xmax, ymax, zmax]; got [2, 0, 0, 3, 1]"],
        ),
        (
            {"name": "B", "boxes": [[2, 0, 0, 3, 1, "1"]]},
            ["part 'B': box 0 has a coordinate that is not a number", '"1"'],
        ),
        (
            {"name": "B", "convex_pieces": [[[0, 0, 5], [1, 0, 5], [0, 1]]]},
            ["part 'B': piece 0 point 2 must be [x, y, z]; got [0, 1]"],
        ),
        (
            {"name": "B", "convex_pieces": ["tet"]},
            ["part 'B': piece 0 must be a list of [x, y, z] points"],
        ),
        ({"name": "B", "convex_pieces": []}, ["part 'B': 'convex_pieces' must be a non-empty"]),
        ({"name": "B", "boxes": {}}, ["part 'B': 'boxes' must be a non-empty list"]),
        ({"name": "B"}, ["part 'B': 'convex_pieces' or 'boxes' is missing"]),
        (
            {"name": "B", "boxes": [[2, 0, 0, 3, 1, 1]], "convex_pieces": TET_B["convex_pieces"]},
            ["part 'B': give either 'convex_pieces' or 'boxes', not both"],
        ),
        (
            {"name": "B", "polygon": [[0, 0], [1, 0], [0, 1]]},
            ["part 'B': 'polygon' is for 2D parts", "'convex_pieces' or 'boxes'"],
        ),
        ({"name": "B", "voxels": []}, ["part 'B': 'voxels' is not supported yet"]),
        ({"name": "B", "boxs": []}, ["part 'B': unknown key 'boxs'", "'convex_pieces', 'boxes'"]),
        ({"boxes": [[2, 0, 0, 3, 1, 1]]}, ["part at index 1: 'name' is missing"]),
        ("B", ["part at index 1 must be an object with 'name' and 'convex_pieces' or 'boxes'"]),
    ],
)
def test_3d_json_part_faults(tmp_path, part, fragments):
    error(write(tmp_path, doc3([BOX_A, part])), *fragments)


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_3d_json_non_finite_literals_name_the_piece(tmp_path, literal):
    text = json.dumps(doc3([BOX_A, TET_B])).replace("[1, 0, 1]", f"[1, 0, {literal}]")
    error(write(tmp_path, text), "part 'B': piece 0 point 3 has the coordinate", literal)
    text = json.dumps(doc3([BOX_A, TET_B])).replace("1, 1, 1]", f"1, 1, {literal}]")
    error(write(tmp_path, text), "part 'A': box 0 has the coordinate", literal)


def test_pieces_and_boxes_are_refused_in_2d_files(tmp_path):
    square = {"name": "A", "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]}
    for key, value in (("boxes", [[1, 0, 2, 1]]), ("convex_pieces", [[[1, 0], [2, 0], [1, 1]]])):
        d = {"format": 1, "dimension": 2, "parts": [square, {"name": "B", key: value}]}
        error(
            write(tmp_path, d, f"{key}.json"),
            f"part 'B': {key!r} is not supported yet in 2D files",
            '"dimension": 3',
        )


def test_3d_dimension_values(tmp_path):
    assert load(write(tmp_path, doc3([BOX_A], dimension=3.0))).dimension == 3
    error(write(tmp_path, doc3([BOX_A], dimension=4)), "'dimension' must be 2", "or 3")
    error(write(tmp_path, doc3([BOX_A], dimension=True)), "'dimension' must be 2")
