"""Mesh parts in pictures: drawn from their own surfaces, shaded, within a triangle budget.

The meshes are made here with numpy (closed, ccw seen from outside): a box whose sides are
split into a grid of triangles, a square frame and a round ring (extruded annuli of 4 and 1250
sections), and a latitude-longitude sphere of 80,000 triangles. Each part's pieces are what
the loader would give for the convex ones (the hull of the vertices) or the ring's sections.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from assemblyplan.cli import main
from assemblyplan.problem import Part, Surface, make_assembly
from assemblyplan.viz.draw3d import LIGHT, Scene3D
from assemblyplan.viz.mesh_faces import (
    MIN_RESOLUTION,
    cluster_vertices,
    drawn_triangles,
    merge_coplanar,
    mesh_faces,
    water_level,
)
from assemblyplan.viz.solids import MAX_CORNERS, MAX_TRIANGLES, solid, solids

SHIFT = np.array([4.0, 0.0, 0.0])
EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "meshes"


# -- meshes ----------------------------------------------------------------------------------


def box_surface(lo, hi, n):
    """The box ``lo``-``hi``, each side a grid of ``n`` x ``n`` squares of two triangles."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    vertices: list[tuple[float, ...]] = []
    index: dict[tuple[float, ...], int] = {}
    faces = []

    def at(p):
        key = tuple(float(x) for x in p)
        if key not in index:
            index[key] = len(vertices)
            vertices.append(key)
        return index[key]

    t = np.linspace(0.0, 1.0, n + 1)
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3  # (u, v, axis) right-handed
        for side, sign in ((lo[axis], -1), (hi[axis], 1)):
            for i in range(n):
                for j in range(n):
                    quad = []
                    for a, b in ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)):
                        p = np.empty(3)
                        p[axis], p[u] = side, lo[u] + t[a] * (hi[u] - lo[u])
                        p[v] = lo[v] + t[b] * (hi[v] - lo[v])
                        quad.append(at(p))
                    if sign < 0:
                        quad.reverse()
                    faces += [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]]
    return np.array(vertices), np.array(faces)


def annulus_surface(n, inner=1.0, outer=2.0, height=1.0, turn=0.0):
    """An extruded annulus of ``n`` sections (4: a square frame when ``turn`` is pi/4)."""
    a = np.linspace(0.0, 2 * math.pi, n, endpoint=False) + turn
    c, s = np.cos(a), np.sin(a)
    rings = [
        np.column_stack([r * c, r * s, np.full(n, z)]) for r in (inner, outer) for z in (0, height)
    ]
    ib, it, ob, ot = (k * n for k in range(4))
    faces = []
    for j in range(n):
        k = (j + 1) % n
        faces += [[ob + j, ob + k, ot + k], [ob + j, ot + k, ot + j]]  # outer wall
        faces += [[ib + j, it + k, ib + k], [ib + j, it + j, it + k]]  # inner wall
        faces += [[it + j, ot + j, ot + k], [it + j, ot + k, it + k]]  # top
        faces += [[ib + j, ob + k, ob + j], [ib + j, ib + k, ob + k]]  # bottom
    return np.vstack(rings), np.array(faces)


def annulus_pieces(n, inner=1.0, outer=2.0, height=1.0, turn=0.0):
    a = np.linspace(0.0, 2 * math.pi, n + 1) + turn
    return tuple(
        np.array(
            [
                [r * math.cos(t), r * math.sin(t), z]
                for r in (inner, outer)
                for t in (a[j], a[j + 1])
                for z in (0.0, height)
            ]
        )
        for j in range(n)
    )


def sphere_surface(bands, around):
    """A unit sphere of ``bands`` latitude bands and ``around`` meridians (poles as fans)."""
    theta = np.linspace(0.0, math.pi, bands + 1)[1:-1]
    phi = np.linspace(0.0, 2 * math.pi, around, endpoint=False)
    ring = np.array(
        [
            [math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)]
            for t in theta
            for p in phi
        ]
    )
    vertices = np.vstack([[0.0, 0.0, 1.0], ring, [0.0, 0.0, -1.0]])
    south = len(vertices) - 1

    def at(i, j):
        return 1 + i * around + j % around

    faces = [[0, at(0, j), at(0, j + 1)] for j in range(around)]
    for i in range(bands - 2):
        for j in range(around):
            a, b, c, d = at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)
            faces += [[a, b, c], [a, c, d]]
    faces += [[south, at(bands - 2, j + 1), at(bands - 2, j)] for j in range(around)]
    return vertices, np.array(faces)


def volume(vertices, faces):
    t = vertices[faces]
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6)


def mesh_part(name, vertices, faces, pieces=None):
    return Part(name, 3, pieces or (vertices,), surface=Surface.of(vertices, faces))


def face_points(s):
    return np.vstack([np.vstack(f) for f in s.faces])


@pytest.fixture(scope="module")
def ball():
    v, f = sphere_surface(201, 200)
    assert len(f) == 80_000 and volume(v, f) == pytest.approx(4 * math.pi / 3, rel=1e-3)
    return mesh_part("ball", v, f)


@pytest.fixture(scope="module")
def ring():
    v, f = annulus_surface(1250)
    assert volume(v, f) == pytest.approx(3 * math.pi, rel=1e-5)
    return mesh_part("ring", v + SHIFT, f, tuple(p + SHIFT for p in annulus_pieces(1250)))


# -- drawn from the surface ------------------------------------------------------------------


def test_the_meshes_here_are_closed_and_outward():
    for v, f in (box_surface((0, 0, 0), (1, 2, 3), 3), annulus_surface(4), sphere_surface(6, 8)):
        edges = {(int(a), int(b)) for t in f for a, b in zip(t, np.roll(t, -1), strict=True)}
        assert len(edges) == 3 * len(f) and all((b, a) in edges for a, b in edges)
        assert volume(v, f) > 0


def test_a_box_mesh_draws_as_its_six_sides():
    v, f = box_surface((0, 0, 0), (1, 2, 3), 3)  # 108 triangles, 54 in each side's grid
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 2) for z in (0, 3)], dtype=float)
    box = mesh_part("box", v, f, (corners,))
    s = solid(box)
    assert len(f) == 108 and len(s.faces) == 6
    assert all(len(face) == 1 and len(face[0]) == 4 for face in s.faces)  # no holes, no diagonals
    assert drawn_triangles(s.faces) == 12
    centre = np.array([0.5, 1.0, 1.5])
    for face, normal in zip(s.faces, s.normals, strict=True):
        assert np.isclose(np.abs(normal).max(), 1.0)  # axis-aligned, unit
        assert normal @ (face[0].mean(axis=0) - centre) > 0  # outward
        ring = face[0]
        turning = np.cross(ring - np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0) - ring)
        assert np.all(turning @ normal > 0)  # ccw seen from outside
    assert s.volume == pytest.approx(6.0) and s.label_point.tolist() == pytest.approx(
        centre.tolist()
    )
    assert s.bounds.tolist() == [[0, 0, 0], [1, 2, 3]]


def test_the_surface_is_drawn_not_the_pieces():
    """A surface split into two pieces still draws as one box; the pieces are not looked at."""
    v, f = box_surface((0, 0, 0), (2, 1, 1), 2)
    halves = tuple(
        np.array([[x, y, z] for x in xs for y in (0, 1) for z in (0, 1)], dtype=float)
        for xs in ((0, 1), (1, 2))
    )
    drawn = solid(mesh_part("bar", v, f, halves))
    pieces = solid(Part("bar", 3, halves))
    assert len(drawn.faces) == len(pieces.faces) == 6
    assert drawn.volume == pytest.approx(pieces.volume)
    assert drawn.centroid.tolist() == pytest.approx(pieces.centroid.tolist())


def test_a_frame_has_sides_with_holes_and_its_label_on_the_material():
    v, f = annulus_surface(4, turn=math.pi / 4)  # a square frame: sides 2 sqrt 2, hole sqrt 2
    frame = mesh_part("frame", v, f, annulus_pieces(4, turn=math.pi / 4))
    s = solid(frame)
    assert len(s.faces) == 10  # top and bottom with a hole each, 4 outer and 4 inner walls
    holed = [face for face in s.faces if len(face) == 2]
    assert len(holed) == 2 and all(len(r) == 4 for face in holed for r in face)
    for face, normal in zip(holed, s.normals[[len(face) == 2 for face in s.faces]], strict=True):
        outer, hole = (np.cross(r, np.roll(r, -1, axis=0)).sum(axis=0) @ normal / 2 for r in face)
        assert outer == pytest.approx(8.0) and hole == pytest.approx(-2.0)  # ccw, then cw
    assert 1.0 < float(np.hypot(*s.label_point[:2])) < 2.0  # not in the hole


def test_coplanar_triangles_around_a_pinched_vertex_make_one_face():
    """A flat 4 x 4 grid without two diagonal cells: the holes touch at a corner."""
    g = np.array([[x, y, 0.0] for y in range(5) for x in range(5)])
    faces = []
    for x in range(4):
        for y in range(4):
            if (x, y) in ((1, 1), (2, 2)):
                continue
            a, b, c, d = 5 * y + x, 5 * y + x + 1, 5 * (y + 1) + x + 1, 5 * (y + 1) + x
            faces += [[a, b, c], [a, c, d]]
    merged, normals = merge_coplanar(g, faces)
    assert len(merged) == 1 and normals.tolist() == [[0.0, 0.0, 1.0]]
    areas = [float(np.cross(r, np.roll(r, -1, axis=0)).sum(axis=0)[2] / 2) for r in merged[0]]
    assert areas[0] == pytest.approx(16.0) and sum(areas) == pytest.approx(14.0)
    assert len(merged[0][0]) == 4


def test_mesh_faces_are_shaded_by_their_outward_normals():
    v, f = box_surface((0, 0, 0), (1, 1, 1), 2)
    pytest.importorskip("matplotlib")
    from assemblyplan.viz.frame import new_figure

    asm = make_assembly("box", 3, [mesh_part("box", v, f)])
    ax = new_figure(3, 3, 50).add_subplot(projection="3d")
    scene = Scene3D(ax, asm)
    s = scene.solids["box"]
    shade = 0.7 + 0.3 * (s.normals @ LIGHT)
    rgb = scene.faces.get_facecolor()[:, :3]
    assert np.allclose(np.sort(rgb[:, 0] / rgb[:, 0].max()), np.sort(shade / shade.max()))
    assert len(set(np.round(shade, 9))) == 6  # every side its own shade


# -- the budget ------------------------------------------------------------------------------


def test_a_big_mesh_is_drawn_under_the_budget_with_its_bounds(ball):
    full = mesh_faces(ball.surface)
    assert full.triangles == 80_000 and full.resolution is None  # its bands' quads merged
    lo, hi = ball.surface.vertices.min(axis=0), ball.surface.vertices.max(axis=0)
    for budget in (MAX_TRIANGLES, 2_000, 200):
        s = solids([ball], max_triangles=budget)["ball"]
        assert drawn_triangles(s.faces) <= budget
        points = face_points(s)
        assert np.allclose(points.min(axis=0), lo, atol=1e-9)
        assert np.allclose(points.max(axis=0), hi, atol=1e-9)
        radius = np.linalg.norm(points, axis=1)
        assert radius.max() < 1.05 and radius.min() > 0.8  # still a ball
        assert np.array_equal(s.bounds, [lo, hi])  # the part's own
        assert s.volume == pytest.approx(4 * math.pi / 3, rel=1e-3)  # the part's, unchanged


def test_the_budget_is_shared_and_small_parts_keep_their_faces(ball, ring):
    v, f = box_surface((-3, -1, 0), (-2, 0, 1), 4)
    cube = mesh_part("cube", v, f)
    peg = Part("peg", 3, (np.array([[x, y, z] for x in (5, 6) for y in (3, 4) for z in (0, 1)]),))
    parts = [ball, ring, cube, peg]
    full = solids(parts, max_triangles=None)
    drawn = solids(parts, max_triangles=8_000)
    cost = {n: drawn_triangles(s.faces) for n, s in drawn.items()}
    assert sum(cost.values()) <= 8_000
    assert cost["cube"] == cost["peg"] == 12 and len(drawn["cube"].faces) == 6
    assert cost["ball"] < drawn_triangles(full["ball"].faces)
    assert cost["ring"] < drawn_triangles(full["ring"].faces)
    for name, s in drawn.items():
        lo, hi = full[name].bounds
        points = face_points(s)
        size = float(np.linalg.norm(hi - lo))
        assert np.abs(points.min(axis=0) - lo).max() <= 0.01 * size
        assert np.abs(points.max(axis=0) - hi).max() <= 0.01 * size


def test_a_long_face_is_simplified_in_its_plane(ring):
    s = solids([ring], max_triangles=None)["ring"]
    assert max(sum(len(r) for r in f) for f in s.faces) <= MAX_CORNERS
    caps = [f for f in s.faces if len(f) == 2]  # top and bottom: 1250 + 1250 corners each
    assert len(caps) == 2
    for face in caps:
        radii = [np.hypot(r[:, 0] - 4.0, r[:, 1]) for r in face]
        assert radii[0] == pytest.approx(2.0, rel=0.01) and radii[1] == pytest.approx(1.0, rel=0.01)
    assert 1.0 < float(np.hypot(s.label_point[0] - 4.0, s.label_point[1])) < 2.0


def test_a_tiny_budget_keeps_a_coarse_grid(ball):
    s = mesh_faces(ball.surface, max_triangles=1)
    assert s.resolution == MIN_RESOLUTION and s.triangles > 0
    points = np.vstack([np.vstack(face) for face in s.faces])
    lo, hi = ball.surface.vertices.min(axis=0), ball.surface.vertices.max(axis=0)
    assert np.allclose(points.min(axis=0), lo) and np.allclose(points.max(axis=0), hi)


def test_simplifying_never_changes_the_part(ball):
    before = (ball.surface.vertices.copy(), ball.surface.faces.copy(), ball.pieces[0].copy())
    solids([ball], max_triangles=500)
    cluster_vertices(ball.surface.vertices, ball.surface.faces, 8)
    assert np.array_equal(ball.surface.vertices, before[0])
    assert np.array_equal(ball.surface.faces, before[1])
    assert np.array_equal(ball.pieces[0], before[2])


def test_water_level():
    assert water_level([100, 5_000, 30_000], 10_000) == 4_950
    assert water_level([10, 20], 100) == 20  # everything fits
    assert water_level([50, 50, 50], 90) == 30
    assert water_level([7], -3) == 0
    for costs, room in (([3, 8, 13, 400], 100), ([1000] * 5, 1234)):
        cap = water_level(costs, room)
        assert sum(min(c, cap) for c in costs) <= room < sum(min(c, cap + 1) for c in costs)


def test_animate_checks_its_budget(tmp_path):
    from assemblyplan.errors import InputError
    from assemblyplan.plans import Plan
    from assemblyplan.viz import animate

    v, f = box_surface((0, 0, 0), (1, 1, 1), 1)
    asm = make_assembly("one", 3, [mesh_part("a", v, f), mesh_part("b", v + np.eye(3)[0], f)])
    for bad in (0, -5, 2.5, True, "100"):
        with pytest.raises(InputError, match="max_triangles must be a positive whole number"):
            animate(asm, Plan("interlocked", None), tmp_path / "out.gif", max_triangles=bad)
    assert not (tmp_path / "out.gif").exists()


# -- the command line ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def rs232_plan(tmp_path_factory):
    pytest.importorskip("trimesh")
    plan = tmp_path_factory.mktemp("rs232") / "plan.json"
    assert main(["plan", str(EXAMPLES / "rs232.json"), "-o", str(plan)]) == 0
    return plan


@pytest.mark.parametrize("value", ["0", "-3", "abc", "2.5", ""])
def test_a_bad_draw_triangles_is_one_line(rs232_plan, tmp_path, capsys, value):
    out = tmp_path / "out.gif"
    code = main(
        [
            "animate",
            str(EXAMPLES / "rs232.json"),
            str(rs232_plan),
            "-o",
            str(out),
            "--draw-triangles",
            value,
        ]
    )
    assert code == 2 and not out.exists()
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"assemblyplan: error: --draw-triangles must be a positive whole number; got {value!r}"
    ]


@pytest.mark.parametrize("budget", [None, "300"])
def test_animate_draws_a_mesh_example(rs232_plan, tmp_path, capsys, budget):
    image = pytest.importorskip("PIL.Image")
    out = tmp_path / "rs232.gif"
    extra = [] if budget is None else ["--draw-triangles", budget]
    args = ["animate", str(EXAMPLES / "rs232.json"), str(rs232_plan), "-o", str(out)]
    assert main([*args, "--fps", "4", "--seconds", "1", *extra]) == 0
    assert "wrote" in capsys.readouterr().out
    with image.open(out) as gif:
        assert gif.n_frames >= 2 and gif.size[0] == 600


def test_the_help_names_the_default_budget(capsys):
    assert main(["animate", "--help"]) == 0
    assert f"{MAX_TRIANGLES:,})" in " ".join(capsys.readouterr().out.split())


def test_a_mesh_example_draws_as_its_pieces_did():
    """The surface's faces are the pieces' union's, up to corners on straight runs."""
    pytest.importorskip("trimesh")
    from assemblyplan.io import load

    asm = load(EXAMPLES / "rs232.json")
    for part in asm.parts:
        drawn, pieces = solid(part), solid(dataclasses.replace(part, surface=None))
        assert len(drawn.faces) == len(pieces.faces)
        assert drawn.volume == pytest.approx(pieces.volume)
        assert np.allclose(face_points(drawn).min(0), face_points(pieces).min(0))
        assert np.allclose(face_points(drawn).max(0), face_points(pieces).max(0))


def test_a_mesh_storyboard_keeps_the_base_and_shows_the_axes(rs232_plan, tmp_path, monkeypatch):
    import importlib

    from assemblyplan.io import load
    from assemblyplan.io.plan_file import load_plan
    from assemblyplan.viz.timeline import make_timeline

    module = importlib.import_module("assemblyplan.viz.animate")  # the package names a function
    made = []
    real = module.new_figure
    monkeypatch.setattr(module, "new_figure", lambda *a: made.append(real(*a)) or made[-1])
    out = tmp_path / "rs232.png"
    args = ["animate", str(EXAMPLES / "rs232.json"), str(rs232_plan), "-o", str(out)]
    assert main(args) == 0 and out.is_file()
    (fig,) = made
    assert fig.axes
    for ax in fig.axes:  # every panel has the triad
        assert {"x", "y", "z"} <= {t.get_text() for t in ax.texts}
    asm = load(EXAMPLES / "rs232.json")
    tl = make_timeline(asm, load_plan(rs232_plan), fps=10, seconds=2)
    for frame in [*tl.frames(), *tl.key_frames()]:
        np.testing.assert_array_equal(frame.offsets[asm.base], 0.0)
    assert any(np.any(f.offsets[n]) for f in tl.frames() for n in asm.names if n != asm.base)
