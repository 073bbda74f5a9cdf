"""Mesh files as parts (STL, OBJ, PLY, OFF): reading, validation, transforms, assembly files,
folders and lists of meshes, and ``plan`` / ``convert`` on them (docs/formats.md, "Mesh parts").

The convex decomposition (:func:`assemblyplan.geometry.mesh_solid.mesh_pieces`) is replaced by
a stand-in in most tests: the hull's corners as the one piece, exact for the convex meshes used
here. The tests decorated with ``real_decomposition`` run the real one.
"""

from __future__ import annotations

import json
import sys
import types
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

trimesh = pytest.importorskip("trimesh")

from assemblyplan.api import load, plan  # noqa: E402
from assemblyplan.checker import fingerprint  # noqa: E402
from assemblyplan.cli import main  # noqa: E402
from assemblyplan.errors import InputError  # noqa: E402
from assemblyplan.io import load_json, loads_json  # noqa: E402
from assemblyplan.io.mesh import (  # noqa: E402
    check_transform,
    load_mesh_files,
    load_mesh_folder,
    mesh_part,
    validate_mesh,
)
from assemblyplan.limits import DEFAULT_LIMITS  # noqa: E402

CUBE_V = np.array(
    [[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float
)  # index = x + 2 y + 4 z
CUBE_F = np.array(
    [
        [0, 2, 3], [0, 3, 1],  # z = 0, facing -z
        [4, 5, 7], [4, 7, 6],  # z = 1
        [0, 1, 5], [0, 5, 4],  # y = 0
        [2, 6, 7], [2, 7, 3],  # y = 1
        [0, 4, 6], [0, 6, 2],  # x = 0
        [1, 3, 7], [1, 7, 5],  # x = 1
    ]
)  # fmt: skip
TET_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TET_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


def _hull_pieces(vertices, faces, *, tol=None, budget=None):
    """Stand-in for mesh_pieces: the hull's corners, one piece (exact for convex meshes)."""
    from scipy.spatial import ConvexHull

    pts = np.asarray(vertices, dtype=float)[np.unique(np.asarray(faces).reshape(-1))]
    return (pts[ConvexHull(pts).vertices],)


@pytest.fixture(autouse=True)
def stand_in(request, monkeypatch):
    """mesh_pieces replaced by the hull stand-in, unless the test is marked
    ``real_decomposition``."""
    if getattr(request.function, "real_decomposition", False):
        return
    import assemblyplan.geometry

    fake = types.ModuleType("assemblyplan.geometry.mesh_solid")
    fake.mesh_pieces = _hull_pieces  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "assemblyplan.geometry.mesh_solid", fake)
    monkeypatch.setattr(assemblyplan.geometry, "mesh_solid", fake, raising=False)


def real_decomposition(test):
    """Run ``test`` with the real convex decomposition instead of the stand-in."""
    test.real_decomposition = True
    return test


def _real_module():
    try:
        from assemblyplan.geometry import mesh_solid
    except ImportError as exc:  # pragma: no cover - the module is part of the package
        pytest.skip(f"no convex decomposition of meshes: {exc}")
    return mesh_solid


def write_mesh(path: Path, vertices, faces, file_type: str | None = None) -> str:
    """A mesh file written by trimesh (no processing: the triangles as given)."""
    mesh = trimesh.Trimesh(np.asarray(vertices, float), np.asarray(faces), process=False)
    data = mesh.export(file_type=file_type or path.suffix.lstrip("."))
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return str(path)


def box(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return lo + CUBE_V * (hi - lo), CUBE_F.copy()


def one_line(exc: pytest.ExceptionInfo, *fragments: str) -> str:
    message = str(exc.value)
    assert "\n" not in message, message
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    return message


def refused(path: str, part: str, *fragments: str, **kwargs) -> str:
    with pytest.raises(InputError) as info:
        mesh_part(path, part, **kwargs)
    return one_line(info, path, f"part {part!r}", *fragments)


# ---------------------------------------------------------------------------------------------
# reading every format


@pytest.mark.parametrize("file_type", ["stl", "stl_ascii", "obj", "ply", "off"])
def test_a_cube_in_every_format_is_one_box(tmp_path, file_type):
    suffix = "stl" if file_type.startswith("stl") else file_type
    path = write_mesh(tmp_path / f"cube.{suffix}", CUBE_V, CUBE_F, file_type)
    part = mesh_part(path, "cube")
    assert part.dimension == 3 and len(part.pieces) == 1
    assert sorted(map(tuple, part.pieces[0].tolist())) == sorted(map(tuple, CUBE_V.tolist()))


def test_stl_vertices_are_merged_and_unused_ones_dropped(tmp_path):
    path = write_mesh(tmp_path / "tet.stl", TET_V, TET_F)
    raw_v, raw_f = trimesh.load_mesh(path, process=False).vertices, TET_F
    assert len(raw_v) == 12  # three per triangle in the file
    v, f = validate_mesh(np.vstack([TET_V, [[9, 9, 9]]]), raw_f)
    assert len(v) == 4 and f.max() == 3
    assert len(mesh_part(path, "T").pieces[0]) == 4


def test_a_tetrahedron(tmp_path):
    path = write_mesh(tmp_path / "tet.obj", TET_V, TET_F)
    part = mesh_part(path, "T")
    assert sorted(map(tuple, part.pieces[0].tolist())) == sorted(map(tuple, TET_V.tolist()))


QUAD_CUBE = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
]


def test_quads_in_obj_and_off_are_split_into_triangles(tmp_path):
    points = "\n".join(" ".join(str(int(c)) for c in p) for p in CUBE_V)
    obj = "\n".join(f"v {' '.join(str(int(c)) for c in p)}" for p in CUBE_V) + "\n"
    obj += "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in QUAD_CUBE)
    (tmp_path / "quads.obj").write_text(obj)
    off = f"OFF\n8 6 0\n{points}\n" + "".join(
        "4 " + " ".join(map(str, q)) + "\n" for q in QUAD_CUBE
    )
    (tmp_path / "quads.off").write_text(off)
    for name in ("quads.obj", "quads.off"):
        from assemblyplan.io.mesh import read_mesh

        _, f = read_mesh(tmp_path / name)
        assert f.shape == (12, 3)
        part = mesh_part(tmp_path / name, "Q")
        assert len(part.pieces[0]) == 8


def test_two_cubes_of_one_part_meeting_along_an_edge_load(tmp_path):
    """A voxel-style solid: the edge where the cubes meet has four triangles (non-manifold,
    trimesh's is_watertight is False), each direction used twice: valid."""
    a_v, a_f = box([0, 0, 0], [1, 1, 1])
    b_v, b_f = box([1, 1, 0], [2, 2, 1])
    vertices, faces = np.vstack([a_v, b_v]), np.vstack([a_f, b_f + 8])
    merged = trimesh.Trimesh(vertices, faces, process=True)
    assert not merged.is_watertight
    path = write_mesh(tmp_path / "edge.stl", vertices, faces)
    v, f = validate_mesh(vertices, faces)
    assert len(v) == 14 and len(f) == 24  # the two shared corners merged
    assert mesh_part(path, "edge").dimension == 3


@real_decomposition
def test_two_cubes_meeting_along_an_edge_are_two_boxes(tmp_path):
    _real_module()
    a_v, a_f = box([0, 0, 0], [1, 1, 1])
    b_v, b_f = box([1, 1, 0], [2, 2, 1])
    path = write_mesh(tmp_path / "edge.stl", np.vstack([a_v, b_v]), np.vstack([a_f, b_f + 8]))
    part = mesh_part(path, "edge")
    volume = sum(float(np.prod(p.max(axis=0) - p.min(axis=0))) for p in part.pieces)
    assert len(part.pieces) == 2 and volume == pytest.approx(2.0)


# ---------------------------------------------------------------------------------------------
# faults: one line naming the file, the part and the fault


def test_a_missing_triangle_is_not_closed_and_names_the_edge(tmp_path):
    path = write_mesh(tmp_path / "open.stl", CUBE_V, CUBE_F[1:])
    message = refused(path, "open", "not closed: the edge from", "has no reverse")
    assert "(0, 0, 0)" in message or "(0, 1, 0)" in message or "(1, 1, 0)" in message


def test_a_flipped_mesh_faces_inward(tmp_path):
    path = write_mesh(tmp_path / "flipped.obj", CUBE_V, CUBE_F[:, ::-1])
    refused(path, "flipped", "faces inward (volume -1)")


def test_one_flipped_triangle_is_inconsistent_winding(tmp_path):
    faces = CUBE_F.copy()
    faces[3] = faces[3, ::-1]
    path = write_mesh(tmp_path / "one.off", CUBE_V, faces)
    refused(path, "one", "inconsistent winding: triangle", "(one of them is flipped)")


def test_a_cavity_faces_inward_inside_an_outward_surface(tmp_path):
    outer_v, outer_f = box([0, 0, 0], [3, 3, 3])
    inner_v, inner_f = box([1, 1, 1], [2, 2, 2])
    faces = np.vstack([outer_f, inner_f[:, ::-1] + 8])
    hollow = write_mesh(tmp_path / "hollow.obj", np.vstack([outer_v, inner_v]), faces)
    assert validate_mesh(np.vstack([outer_v, inner_v]), faces)[1].shape == (24, 3)
    assert mesh_part(hollow, "hollow").dimension == 3
    apart_v, _ = box([5, 5, 5], [6, 6, 6])
    stray = write_mesh(tmp_path / "stray.obj", np.vstack([outer_v, apart_v]), faces)
    refused(stray, "stray", "the surface of triangle 12 faces inward (volume -1)", "is no cavity")


def test_a_nan_vertex_is_refused(tmp_path):
    vertices = CUBE_V.copy()
    vertices[7] = [np.nan, 1, 1]
    path = write_mesh(tmp_path / "nan.ply", vertices, CUBE_F)
    refused(path, "nan", "has a vertex that is not finite: (nan, 1, 1)")
    stl = write_mesh(tmp_path / "nan.stl", vertices, CUBE_F)
    refused(stl, "nan", "not finite")


def test_a_zero_area_triangle_is_refused(tmp_path):
    vertices = np.vstack([CUBE_V, [[3, 0, 0], [4, 0, 0], [5, 0, 0]]])
    faces = np.vstack([CUBE_F, [[8, 9, 10]]])
    path = write_mesh(tmp_path / "flat.obj", vertices, faces)
    refused(path, "flat", "triangle 12 has zero area", "lie on one line")


@pytest.mark.parametrize(
    ("extra", "how"), [([0, 2, 3], "the same way round"), ([3, 2, 0], "facing opposite ways")]
)
def test_duplicate_triangles_are_refused(tmp_path, extra, how):
    path = write_mesh(tmp_path / "dup.obj", CUBE_V, np.vstack([CUBE_F, [extra]]))
    refused(path, "dup", "triangles 0 and 12 are the same triangle", how)


def test_missing_folder_and_unreadable_files(tmp_path):
    refused(str(tmp_path / "none.stl"), "A", "no such file")
    (tmp_path / "dir.stl").mkdir()
    refused(str(tmp_path / "dir.stl"), "A", "a folder, not a mesh file")
    (tmp_path / "junk.ply").write_text("not a ply file\n")
    refused(str(tmp_path / "junk.ply"), "A", "cannot read it as PLY")
    (tmp_path / "empty.obj").write_text("")
    refused(str(tmp_path / "empty.obj"), "A", "no triangles")


def test_limits_on_triangles_coordinates_and_bytes(tmp_path):
    path = write_mesh(tmp_path / "cube.stl", CUBE_V, CUBE_F)  # binary: counted before parsing
    small = replace(DEFAULT_LIMITS, max_triangles=11)
    refused(path, "c", "12 triangles; the limit is 11 (max_triangles)", limits=small)
    text = write_mesh(tmp_path / "cube.obj", CUBE_V, CUBE_F)
    refused(text, "c", "12 triangles; the limit is 11 (max_triangles)", limits=small)
    assert mesh_part(path, "c", limits=replace(DEFAULT_LIMITS, max_triangles=12))
    far = write_mesh(tmp_path / "far.obj", CUBE_V + np.array([2e12, 0, 0]), CUBE_F)
    refused(far, "far", "has the coordinate 2e+12, too large", "(max_coordinate)")
    moved = np.eye(4)
    moved[0, 3] = 5e12
    refused(text, "c", "after its transform", "(max_coordinate)", transform=moved)
    refused(text, "c", "(max_bytes)", limits=replace(DEFAULT_LIMITS, max_bytes=10))
    refused(text, "c", "(max_vertices)", limits=replace(DEFAULT_LIMITS, max_vertices=7))


def test_without_trimesh_the_error_says_what_to_install(tmp_path, monkeypatch):
    path = write_mesh(tmp_path / "cube.stl", CUBE_V, CUBE_F)
    monkeypatch.setitem(sys.modules, "trimesh", None)
    with pytest.raises(ImportError, match=r"pip install 'assemblyplan\[mesh\]'"):
        mesh_part(path, "c")


def test_a_failed_decomposition_names_the_file_and_part(tmp_path, monkeypatch):
    import assemblyplan.geometry

    def fails(vertices, faces, *, tol=None, budget=None):
        raise ValueError("the convex decomposition needs more than 2 pieces")

    monkeypatch.setattr(assemblyplan.geometry.mesh_solid, "mesh_pieces", fails)
    path = write_mesh(tmp_path / "cube.stl", CUBE_V, CUBE_F)
    refused(path, "c", "cannot cut the solid into convex pieces", "more than 2 pieces")


# ---------------------------------------------------------------------------------------------
# transforms


def test_a_mirror_transform_keeps_the_solid_outward(tmp_path):
    path = write_mesh(tmp_path / "tet.stl", TET_V, TET_F)
    mirror = [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    part = mesh_part(path, "T", transform=mirror)
    assert part.pieces[0][:, 0].min() == -1.0 and part.pieces[0][:, 0].max() == 0.0
    v, f = validate_mesh(TET_V, TET_F, mirror)  # positive volume after the reflection
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 == pytest.approx(1 / 6)


@pytest.mark.parametrize(
    ("matrix", "fragment"),
    [
        (np.eye(3), "must be 4 rows of 4 numbers"),
        ([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 1, 0, 1]], "must end with the row"),
        (np.diag([1.0, 1.0, 0.0, 1.0]), "singular"),
        (np.diag([1.0, np.inf, 1.0, 1.0]), "row 1 column 1 is not finite"),
    ],
)
def test_bad_transforms(matrix, fragment):
    with pytest.raises(ValueError, match=fragment):
        check_transform(matrix)


def test_a_scaled_transform_is_not_singular():
    assert check_transform(np.diag([1e-6, 1e-6, 1e-6, 1.0]))[0, 0] == 1e-6


# ---------------------------------------------------------------------------------------------
# assembly files with mesh parts


def write_doc(path: Path, parts, **top) -> str:
    path.write_text(json.dumps({"format": 1, "dimension": 3, **top, "parts": parts}))
    return str(path)


def test_json_mesh_paths_are_relative_to_the_file(tmp_path, monkeypatch):
    (tmp_path / "meshes").mkdir()
    write_mesh(tmp_path / "meshes" / "a.stl", *box([0, 0, 0], [1, 1, 1]))
    b = write_mesh(tmp_path / "meshes" / "b.obj", *box([0, 0, 0], [1, 1, 1]))
    lift = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]
    doc = write_doc(
        tmp_path / "asm.json",
        [
            {"name": "A", "mesh": "meshes/a.stl"},
            {"name": "B", "mesh": str(Path(b).resolve()), "transform": lift},  # absolute
            {"name": "C", "boxes": [[1, 0, 0, 2, 1, 1]]},
        ],
    )
    monkeypatch.chdir(tmp_path / "meshes")  # not where the file is
    asm = load_json(doc)
    assert asm.names == ("A", "B", "C")
    assert asm.part("B").bounds.tolist() == [[0, 0, 1], [1, 1, 2]]
    assert plan(asm).verdict == "disassemblable"


def test_json_mesh_faults_name_the_file_the_part_and_the_mesh(tmp_path):
    write_mesh(tmp_path / "open.stl", CUBE_V, CUBE_F[1:])
    (tmp_path / "sub.stl").mkdir()
    cases = [
        ({"name": "A", "mesh": "open.stl"}, ["part 'A'", "open.stl: not closed"]),
        ({"name": "A", "mesh": "none.stl"}, ["part 'A'", "none.stl: no such file"]),
        ({"name": "A", "mesh": "sub.stl"}, ["part 'A'", "a folder, not a mesh file"]),
        ({"name": "A", "mesh": ""}, ["part 'A': 'mesh' must be the path of a mesh file"]),
        ({"name": "A", "mesh": 3}, ["part 'A': 'mesh' must be the path"]),
        (
            {"name": "A", "mesh": "a.stl", "boxes": [[0, 0, 0, 1, 1, 1]]},
            ["part 'A': give either 'boxes' or 'mesh', not both"],
        ),
        (
            {"name": "A", "boxes": [[0, 0, 0, 1, 1, 1]], "transform": np.eye(4).tolist()},
            ["part 'A': 'transform' applies to 'mesh' parts only"],
        ),
        (
            {"name": "A", "mesh": "open.stl", "transform": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
            ["part 'A': 'transform' must be 4 rows of 4 numbers"],
        ),
        (
            {"name": "A", "mesh": "open.stl", "transform": np.diag([1, 1, 0, 1]).tolist()},
            ["part 'A'", "open.stl: 'transform' is singular"],
        ),
    ]
    for part, fragments in cases:
        doc = write_doc(tmp_path / "asm.json", [part])
        with pytest.raises(InputError) as info:
            load_json(doc)
        one_line(info, doc, *fragments)
    text = json.dumps({"format": 1, "dimension": 3, "parts": [{"name": "A", "mesh": "a.stl"}]})
    with pytest.raises(InputError) as info:
        loads_json(text.replace("[1, 0, 0]", "[1, 0, NaN]"))
    one_line(info, "<string>: part 'A': the mesh path 'a.stl' cannot be resolved")
    nan = text.replace(
        '"a.stl"}',
        '"a.stl", "transform": [[1, 0, 0, 0], [0, 1, 0, NaN], [0, 0, 1, 0], [0, 0, 0, 1]]}',
    )
    with pytest.raises(InputError) as info:
        loads_json(nan, "t.json", folder=tmp_path)
    one_line(info, "t.json: part 'A': 'transform' row 1 column 3 is NaN")


def test_mesh_parts_belong_to_3d_files(tmp_path):
    square = {"name": "A", "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]}
    d = {"format": 1, "dimension": 2, "parts": [square, {"name": "B", "mesh": "b.stl"}]}
    with pytest.raises(InputError) as info:
        loads_json(json.dumps(d), "d.json")
    one_line(info, "d.json: part 'B': 'mesh' is not supported yet in 2D files")


def test_an_interpenetrating_export_loads_with_an_overlap(tmp_path):
    """Meshes exported slightly into each other (paper §6): refused with the depth, loaded
    with ``--overlap`` (or the file's ``"overlap"``), planned and verified."""
    d = tmp_path / "fit"
    d.mkdir()
    write_mesh(d / "lower.stl", *box([0, 0, 0], [1, 1, 1]))
    write_mesh(d / "upper.stl", *box([0, 0, 0.99], [1, 1, 2]))
    with pytest.raises(InputError) as info:
        load(d)
    one_line(info, "lower and upper", "0.00999", "deep", "--overlap")  # float32 STL
    asm = load(d, overlap=0.02)
    p = plan(asm, "translational")
    assert p.verdict == "disassemblable" and p.verified
    doc = {"format": 1, "dimension": 3, "overlap": 0.02,
           "parts": [{"name": "lower", "mesh": "fit/lower.stl"},
                     {"name": "upper", "mesh": "fit/upper.stl"}]}  # fmt: skip
    (tmp_path / "fit.json").write_text(json.dumps(doc))
    assert load(tmp_path / "fit.json").overlap.eps("lower", "upper") == 0.02


# ---------------------------------------------------------------------------------------------
# folders and lists of meshes


def stacked(tmp_path: Path, folder: str = "stack") -> Path:
    d = tmp_path / folder
    d.mkdir()
    write_mesh(d / "lower.stl", *box([0, 0, 0], [1, 1, 1]))
    write_mesh(d / "upper.obj", *box([0, 0, 1], [1, 1, 2]))
    (d / "notes.txt").write_text("not a mesh: skipped")
    return d


def test_a_folder_is_an_assembly_of_its_meshes(tmp_path):
    d = stacked(tmp_path)
    asm = load(str(d))
    assert (asm.name, asm.names, asm.base, asm.source) == (
        "stack",
        ("lower", "upper"),
        "lower",
        str(d),
    )
    result = plan(asm)
    assert result.verdict == "disassemblable" and result.verified
    assert load(str(d), base="upper").base == "upper"
    assert load_mesh_folder(d).names == asm.names


def test_a_list_of_meshes_is_an_assembly_in_the_given_order(tmp_path):
    d = stacked(tmp_path)
    asm = load([str(d / "upper.obj"), str(d / "lower.stl")])
    assert asm.names == ("upper", "lower") and asm.base == "upper"
    assert plan(asm).verdict == "disassemblable"
    one = load(str(d / "lower.stl"))
    assert (one.name, one.names) == ("lower", ("lower",))


@real_decomposition
def test_stacked_cubes_plan_with_the_real_decomposition(tmp_path):
    _real_module()
    d = stacked(tmp_path)
    assert plan(load(str(d))).verdict == "disassemblable"
    assert plan(load([str(d / "upper.obj"), str(d / "lower.stl")])).verdict == "disassemblable"


def test_folder_and_list_faults_name_the_file(tmp_path):
    d = stacked(tmp_path)
    write_mesh(d / "zbad.stl", CUBE_V + np.array([5, 0, 0]), CUBE_F[1:])
    with pytest.raises(InputError) as info:
        load(str(d))
    one_line(info, str(d / "zbad.stl"), "part 'zbad'", "not closed")
    (d / "zbad.stl").unlink()
    write_mesh(d / "lower.ply", *box([3, 0, 0], [4, 1, 1]))
    with pytest.raises(InputError) as info:
        load(str(d))
    one_line(info, "the part name 'lower' is taken by")
    (d / "lower.ply").unlink()
    with pytest.raises(InputError) as info:
        load(str(d), base="nope")
    one_line(info, "the base 'nope' is not a part (parts: lower, upper)")
    with pytest.raises(InputError) as info:
        load([str(d / "lower.stl"), str(d / "notes.txt")])
    one_line(info, "notes.txt: not a mesh file")
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError) as info:
        load(str(tmp_path / "empty"))
    one_line(info, "no mesh files in the folder")
    write_mesh(d / "inside.stl", *box([0.25, 0.25, 0.25], [0.75, 0.75, 0.75]))
    with pytest.raises(InputError) as info:
        load_mesh_files(sorted(d.glob("*.stl")))
    one_line(info, "parts overlap in the given placement: inside and lower")


# ---------------------------------------------------------------------------------------------
# the command line


def test_plan_a_folder_and_a_list_of_files(tmp_path, capsys):
    d = stacked(tmp_path)
    assert main(["plan", str(d), "--quiet"]) == 0
    assert "stack: 2 parts, base 'lower': disassemblable" in capsys.readouterr().out
    files = [str(d / "upper.obj"), str(d / "lower.stl")]
    assert main(["plan", *files, "--quiet", "--base", "lower"]) == 0
    assert "base 'lower': disassemblable" in capsys.readouterr().out
    assert main(["plan", str(d), "--base", "nope"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "the base 'nope' is not a part" in err[0]
    assert main(["plan", files[0], str(tmp_path / "x.json")]) == 2
    assert "is not one" in capsys.readouterr().err
    assert main(["plan", str(d), "--max-triangles", "11"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "lower.stl: part 'lower': 12 triangles" in err[0]


def test_base_on_plan_verify_and_a_json_file(tmp_path, capsys):
    d = stacked(tmp_path)
    plan_file = str(tmp_path / "plan.json")
    assert main(["plan", str(d), "--base", "upper", "--quiet", "-o", plan_file]) == 0
    assert "base 'upper'" in capsys.readouterr().out
    assert main(["verify", str(d), plan_file, "--base", "upper"]) == 0
    assert main(["verify", str(d), plan_file]) == 1  # another base: another assembly
    capsys.readouterr()
    out = str(tmp_path / "asm.json")
    assert main(["convert", str(d), "-o", out]) == 0
    assert main(["plan", out, "--base", "upper", "--quiet"]) == 0
    assert "base 'upper'" in capsys.readouterr().out
    assert main(["plan", out, "--base", "nope"]) == 2
    assert "the base 'nope' is not a part (parts: lower, upper)" in capsys.readouterr().err


def test_plan_never_writes_over_a_mesh_of_the_folder(tmp_path, capsys):
    d = stacked(tmp_path)
    before = (d / "lower.stl").read_bytes()
    assert main(["plan", str(d), "-o", str(d / "lower.stl"), "--force"]) == 2
    assert "refusing to overwrite the input file" in capsys.readouterr().err
    assert (d / "lower.stl").read_bytes() == before


def test_a_bad_file_in_a_folder_is_one_line(tmp_path, capsys):
    d = stacked(tmp_path)
    write_mesh(d / "bad.off", CUBE_V + np.array([3, 0, 0]), CUBE_F[:, ::-1])
    assert main(["plan", str(d)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(d / "bad.off") in err[0] and "faces inward" in err[0]


@pytest.mark.parametrize("inline", [False, True])
def test_convert_round_trips(tmp_path, capsys, inline):
    d = stacked(tmp_path)
    out = tmp_path / "out" / "asm.json"
    out.parent.mkdir()
    flags = ["--inline"] if inline else []
    assert main(["convert", str(d), "-o", str(out), "--base", "upper", *flags]) == 0
    assert f"wrote {out} (2 parts" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert doc["format"] == 1 and doc["base"] == "upper"
    if inline:
        assert all("convex_pieces" in p for p in doc["parts"])
    else:
        assert doc["parts"] == [
            {"name": "lower", "mesh": "../stack/lower.stl"},
            {"name": "upper", "mesh": "../stack/upper.obj"},
        ]
    original, converted = load(str(d), base="upper"), load(str(out))
    assert fingerprint(original) == fingerprint(converted)
    assert plan(converted).verdict == plan(original).verdict == "disassemblable"
    assert main(["plan", str(out), "--quiet"]) == 0
    assert main(["convert", str(d), "-o", str(out)]) == 2  # exists: needs --force
    assert "use --force" in capsys.readouterr().err
    assert main(["convert", str(d), "-o", str(out), "--force"]) == 0


def test_convert_refuses_bad_meshes_and_outputs_onto_them(tmp_path, capsys):
    d = stacked(tmp_path)
    assert (
        main(
            [
                "convert",
                str(d / "lower.stl"),
                str(d / "upper.obj"),
                "-o",
                str(d / "upper.obj"),
                "--force",
            ]
        )
        == 2
    )
    assert "refusing to overwrite the input file" in capsys.readouterr().err
    write_mesh(d / "bad.stl", CUBE_V + np.array([3, 0, 0]), CUBE_F[2:])
    out = tmp_path / "asm.json"
    assert main(["convert", str(d), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.stl: part 'bad': not closed" in err[0]
    assert not out.exists()
    assert main(["convert", str(tmp_path / "x.json"), "-o", str(out)]) == 2
    assert (
        "convert reads BurrTools .xmpuzzle files, folders of mesh files" in capsys.readouterr().err
    )
