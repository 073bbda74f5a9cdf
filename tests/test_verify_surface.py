"""The verifier's surface cross-check (``assemblyplan.checker.surface``).

Mesh parts keep their closed triangle surface beside their convex pieces; the verifier sweeps
the surfaces as well, so a plan that the pieces accept but that moves a part through a region
the pieces leave out fails. Here: the swept-triangle depth against a brute force (the convex
hull of the Minkowski difference), sliding contact, a pin through a plate, deliberately wrong
pieces (hand-built and from a mesh example), the overlap allowance (per pair, per held part,
at the deepest instant), bad surfaces, and a pair of 5000 + 10000 triangles.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from assemblyplan.checker import VerifyTolerance, surface_depth, swept_triangle_depths, verify
from assemblyplan.checker.spatial import SpatialGeometry
from assemblyplan.checker.surface import SurfaceGeometry
from assemblyplan.overlap import Overlap
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, Surface, make_assembly, spatial_part

FloatArray = NDArray[np.float64]
Vec = tuple[float, float, float]
ZERO: Vec = (0.0, 0.0, 0.0)
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

CORNERS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
FACES = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]  # fmt: skip
"""A unit cube's corners (index ``4x + 2y + z``) and its 12 outward triangles."""


def box_surface(lo: Sequence[float], hi: Sequence[float]) -> Surface:
    """The closed, outward surface of the box ``lo``-``hi``."""
    a, b = np.asarray(lo, float), np.asarray(hi, float)
    return Surface.of(a + CORNERS * (b - a), FACES)


def mesh_box(
    name: str,
    lo: Sequence[float],
    hi: Sequence[float],
    pieces: Sequence[Sequence[float]] | None = None,
) -> Part:
    """A mesh part that is the box ``lo``-``hi``; its convex pieces are the boxes ``pieces``
    (``[x0, y0, z0, x1, y1, z1]`` each; the whole box when ``None``), right or wrong."""
    part = spatial_part(name, boxes=pieces if pieces is not None else [[*lo, *hi]])
    return replace(part, surface=box_surface(lo, hi))


def plan(
    parts: Sequence[str], path: Sequence[dict[str, Vec]], escape: dict[str, Vec] | None
) -> Plan:
    return Plan("disassemblable", PlanNode(tuple(parts), tuple(path), escape))


def still(*names: str) -> dict[str, Vec]:
    return dict.fromkeys(names, ZERO)


def surface_failures(report_failures: Sequence[str]) -> list[str]:
    return [f for f in report_failures if "their surfaces cross by depth" in f]


# --- the kernel ---------------------------------------------------------------------------------


def test_swept_triangle_depth_matches_the_minkowski_hull() -> None:
    """The depth of the segment ``[r0, r1]`` in ``P = b (+) (-a)``, measured as the distance
    of the origin to the boundary of the hull of ``{r - p}`` (``r`` the ends, ``p`` the
    corners of ``P``), on random triangles and motions (standing, short, long)."""
    rng = np.random.default_rng(7)
    crossing = 0
    for _ in range(400):
        a, b = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        r0 = rng.normal(size=3) * 0.5
        r1 = r0 + rng.normal(size=3) * rng.choice([0.0, 0.3, 2.0])
        p = (b[:, None, :] - a[None, :, :]).reshape(-1, 3)
        hull = ConvexHull(np.vstack([r0 - p, r1 - p]))
        exact = float(np.min(-hull.equations[:, 3]))  # > 0: the origin is inside, that deep
        got = float(swept_triangle_depths([a], [b], r0, r1)[0])
        if exact > 0:
            crossing += 1
            assert got == pytest.approx(exact, abs=1e-9)
        else:
            assert got <= 1e-12
    assert crossing > 50


def test_touching_and_sliding_triangles_have_depth_zero() -> None:
    flat = [[0, 0, 0], [2, 0, 0], [0, 2, 0]]
    edge_on = [[0.5, 0.5, 0], [1.0, 0.5, 0], [0.5, 0.5, 1]]  # an edge lying on ``flat``
    d = swept_triangle_depths(
        [flat, flat, edge_on, edge_on],
        [flat, flat, flat, flat],
        [0, 0, 0],
        [[0, 0, 0], [1, 1, 0], [0, 0, 0], [0.3, 0.2, 0]],
    )
    assert np.all(np.abs(d) <= 1e-15)
    assert swept_triangle_depths([edge_on], [flat], [0, 0, 0], [0, 0, -0.25])[0] == 0.25


# --- what the check accepts and what it finds ---------------------------------------------------


def test_sliding_contact_of_flush_meshes_passes() -> None:
    """Flush faces (same footprint), sliding along them and leaving: no crossing."""
    lower = mesh_box("lower", [0, 0, 0], [2, 1, 1])
    upper = mesh_box("upper", [0, 0, 1], [2, 1, 2])
    side = mesh_box("side", [2, 0, 0], [3, 1, 2])
    asm = make_assembly("flush", 3, [lower, upper, side])
    path = [still(*asm.names), {"lower": ZERO, "upper": (-1.0, 0.0, 0.0), "side": ZERO}]
    escape = {"lower": ZERO, "upper": (0.0, 0.0, 1.0), "side": (0.0, 1.0, 0.0)}
    report = verify(asm, plan(asm.names, path, escape))
    assert report.ok, report.failures
    for r1 in ([0, 0, 3], [0, 0.5, 0], [1.5, 0, 0], [0, 0, 0]):
        assert surface_depth(upper.surface, lower.surface, [0, 0, 0], r1) <= 1e-15


def test_a_pin_through_a_plate_collides() -> None:
    plate = mesh_box("plate", [0, 0, 0], [4, 4, 1])
    pin = mesh_box("pin", [1.5, 1.5, 1], [2.5, 2.5, 3])
    down = np.array([0.0, 0.0, -3.0])
    assert plate.surface is not None and pin.surface is not None
    depth = surface_depth(pin.surface, plate.surface, ZERO, down)
    assert depth > 0.5
    assert surface_depth(pin.surface, plate.surface, ZERO, [0, 0, 2]) == 0.0  # lifted off
    asm = make_assembly("plate", 3, [plate, pin])
    report = verify(asm, plan(asm.names, [still(*asm.names)], {"plate": ZERO, "pin": (0, 0, -1)}))
    assert not report.ok
    assert "plate and pin penetrate by depth" in report.failures[0]  # the pieces see it first


def test_a_plan_through_missing_pieces_fails_because_of_the_surfaces() -> None:
    """The plate's pieces leave out its right half; a pin pushed down through that half is
    accepted by the pieces alone and caught by the surfaces."""
    plate = mesh_box("plate", [0, 0, 0], [4, 4, 1], pieces=[[0, 0, 0, 2, 4, 1]])
    pin = mesh_box("pin", [2.5, 1.5, 1], [3.5, 2.5, 3])
    asm = make_assembly("holey", 3, [plate, pin])
    path = [still("plate", "pin"), {"plate": ZERO, "pin": (0.0, 0.0, -3.0)}]
    escape = {"plate": ZERO, "pin": (1.0, 0.0, 0.0)}
    report = verify(asm, plan(asm.names, path, escape))
    assert not report.ok
    assert report.failures == tuple(surface_failures(report.failures))
    assert report.failures[0].startswith("node (plate, pin), step 0->1: plate and pin collide")
    assert report.failures[0].endswith("(their convex pieces do not)")
    blind = replace(asm, parts=tuple(replace(p, surface=None) for p in asm.parts))
    assert verify(blind, plan(asm.names, path, escape)).ok  # the pieces alone are fooled


def test_an_escape_is_swept_until_the_surfaces_are_clear() -> None:
    """A bar's pieces cover only its end beside the block; its surface reaches under the
    block. Moving up, the pieces' boxes are clear at once (apart along x), the surfaces'
    boxes only after 4: the escape is swept that far, through the block."""
    block = mesh_box("block", [0, 0, 0], [1, 1, 1])
    bar = mesh_box("bar", [0.25, 0.25, -3], [3, 0.75, -1], pieces=[[2, 0.25, -3, 3, 0.75, -1]])
    asm = make_assembly("bar", 3, [block, bar])
    report = verify(asm, plan(asm.names, [still(*asm.names)], {"block": ZERO, "bar": (0, 0, 1)}))
    assert not report.ok
    assert surface_failures(report.failures) == list(report.failures)
    assert "escape (t <= 4)" in report.failures[0]


def test_a_mesh_example_with_pieces_left_out_is_caught() -> None:
    """The coaxial cylinders (examples/meshes), the sleeve's pieces on the +x side dropped:
    the pin leaving sideways through that side passes the pieces, not the surfaces."""
    pytest.importorskip("trimesh")
    from assemblyplan.api import load

    asm = load(str(EXAMPLES / "meshes" / "coaxial-cylinders.json"))
    sleeve = asm.part("sleeve")
    kept = tuple(pc for pc in sleeve.pieces if np.asarray(pc).mean(axis=0)[0] < -0.5)
    assert 0 < len(kept) < len(sleeve.pieces)
    wrong = replace(
        asm, parts=tuple(replace(p, pieces=kept) if p.name == "sleeve" else p for p in asm.parts)
    )
    sideways = plan(asm.names, [still(*asm.names)], {"sleeve": ZERO, "pin": (1, 0, 0)})
    assert "penetrate by depth" in verify(asm, sideways).failures[0]  # right pieces
    failures = verify(wrong, sideways).failures
    assert len(failures) == 1 and surface_failures(failures) == list(failures)
    along = plan(asm.names, [still(*asm.names)], {"sleeve": ZERO, "pin": (0, 0, 1)})
    assert verify(wrong, along).ok and verify(asm, along).ok


def test_the_pieces_still_catch_what_the_surfaces_cannot() -> None:
    """A cube put exactly into another (same footprint): no triangles cross ,
    the pieces overlap."""
    under = mesh_box("under", [0, 0, 0], [1, 1, 1])
    over = mesh_box("over", [0, 0, 1], [1, 1, 2])
    assert under.surface is not None and over.surface is not None
    assert surface_depth(over.surface, under.surface, ZERO, [0, 0, -1]) == 0.0
    asm = make_assembly("stack", 3, [under, over])
    path = [still(*asm.names), {"under": ZERO, "over": (0.0, 0.0, -1.0)}]
    failures = verify(asm, plan(asm.names, path, {"under": ZERO, "over": (1, 0, 0)})).failures
    assert failures and "under and over penetrate by depth 1" in failures[0]


# --- the overlap allowance ----------------------------------------------------------------------


def poking(pieces: Sequence[Sequence[float]] | None = None) -> list[Part]:
    """A unit cube and a block entering its face ``x = 1`` by 0.01 (not flush)."""
    return [
        mesh_box("A", [0, 0, 0], [1, 1, 1]),
        mesh_box("B", [0.99, 0.2, 0.2], [2, 0.8, 0.8], pieces=pieces),
    ]


def test_the_overlap_allowance_is_honoured() -> None:
    """Correct pieces: with ``eps = 0.02`` the pair passes, without it fails. The block's
    pieces leaving out the part inside the cube, the surfaces decide alone: the same."""
    leave = plan(("A", "B"), [still("A", "B")], {"A": ZERO, "B": (1, 0, 0)})
    for pieces in (None, [[1.5, 0.2, 0.2, 2, 0.8, 0.8]]):
        asm = make_assembly("poke", 3, poking(pieces), overlap=Overlap(0.02))
        report = verify(asm, leave)
        assert report.ok, report.failures
        exact = verify(replace(asm, overlap=Overlap()), leave)
        assert not exact.ok
        if pieces is not None:
            assert surface_failures(exact.failures) == list(exact.failures)
            assert "cross by depth 0.01" in exact.failures[0]
        assert verify(replace(asm, overlap=Overlap(0.005)), leave).ok is False


def test_an_allowance_counts_the_deepest_instant() -> None:
    """A block cutting across the cube's vertical edge: at no instant deeper than 0.025,
    though its swept surfaces reach 0.035 into the cube's; an allowance of 0.03 passes."""
    a = mesh_box("A", [0, 0, 0], [1, 1, 1])
    b = mesh_box("B", [1.05, 0.9, 0.25], [2.05, 1.9, 0.75])
    assert a.surface is not None and b.surface is not None
    swept = surface_depth(b.surface, a.surface, ZERO, [-0.1, 0.1, 0])
    assert swept == pytest.approx(0.05 / np.sqrt(2), abs=1e-12)
    path = [still("A", "B"), {"A": ZERO, "B": (-0.1, 0.1, 0.0)}]
    cut = plan(("A", "B"), path, {"A": ZERO, "B": (0, 1, 0)})
    assert verify(make_assembly("cut", 3, [a, b], overlap=Overlap(0.03)), cut).ok
    vt = VerifyTolerance.of()
    parts = [a, b]
    geo, _ = SpatialGeometry.build(parts, vt)
    surfaces, _ = SurfaceGeometry.build(parts, geo, vt)
    assert surfaces is not None
    one, zero = np.array([1]), np.array([0])
    step = (np.zeros((1, 3)), np.array([[-0.1, 0.1, 0.0]]))
    assert surfaces.collisions(one, zero, *step, vt, Overlap(0.03)) == []
    [(row, depth)] = surfaces.collisions(one, zero, *step, vt, Overlap(0.02))
    assert row == 0 and depth == pytest.approx(0.025, abs=1e-12)


def test_held_parts_keep_the_allowance_of_each_triangles_part() -> None:
    """``A`` and ``C`` held as one: the block may enter ``A`` by 0.02 (their pair's
    allowance), ``C`` not at all (the default)."""
    parts = [*poking(), mesh_box("C", [3, 0, 0], [4, 1, 1])]
    overlap = Overlap(0.0, (("A", "B", 0.02),))
    held = make_assembly("held", 3, parts, overlap=overlap).held_still(["A", "C"], ["B"], "A+C")
    frame = held.part("A+C")
    assert frame.surface is not None and set(frame.surface.owners) == {"A", "C"}
    vt = VerifyTolerance.of()
    geo, _ = SpatialGeometry.build(held.parts, vt)
    surfaces, problems = SurfaceGeometry.build(held.parts, geo, vt)
    assert surfaces is not None and problems == []
    b, ac = np.array([held.index("B")]), np.array([held.index("A+C")])
    start = np.zeros((1, 3))
    assert surfaces.collisions(b, ac, start, start, vt, held.overlap) == []
    assert surfaces.collisions(b, ac, start, start, vt, Overlap()) != []  # without it: A
    [(_, depth)] = surfaces.collisions(b, ac, start, np.array([[1.5, 0, 0]]), vt, held.overlap)
    assert depth > 0.4  # into C, which allows nothing (a pair of triangles: at most 0.5 deep)


# --- input faults and size ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("surface", "fault"),
    [
        (Surface.of(CORNERS, [[0, 1, 9]]), "has faces naming vertices outside 0..7"),
        (Surface.of(CORNERS * np.nan, FACES), "has a NaN or infinite vertex"),
        (Surface.of(CORNERS, np.zeros((0, 3))), "has no triangles"),
        (Surface.of([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]]),
         "has no triangle of positive area"),
        (Surface.of(CORNERS, FACES, ("B",) * 5), "has 5 triangle owners for 12 triangles"),
    ],
)  # fmt: skip
def test_a_bad_surface_is_reported_and_nothing_is_swept(surface: Surface, fault: str) -> None:
    a = mesh_box("A", [0, 0, 0], [1, 1, 1])
    bad = replace(mesh_box("B", [1, 0, 0], [2, 1, 1]), surface=surface)
    asm = make_assembly("bad", 3, [a, bad])
    report = verify(asm, plan(asm.names, [still(*asm.names)], {"A": ZERO, "B": (1, 0, 0)}))
    assert report.failures == (f"part B: its surface {fault}",)
    assert report.steps_checked == 0


def ring(n: int, r: float, z: float) -> FloatArray:
    t = 2 * np.pi * np.arange(n) / n
    return np.column_stack([r * np.cos(t), r * np.sin(t), np.full(n, z)])


def pin_part(n: int) -> Part:
    """A pin of radius 1 and height 6 with ``n`` sides: ``4 n`` triangles, ``n`` wedges."""
    v = np.vstack([ring(n, 1.0, -3.0), ring(n, 1.0, 3.0), [[0, 0, -3], [0, 0, 3]]])
    k = np.arange(n)
    k1 = (k + 1) % n
    bottom, top = np.full(n, 2 * n), np.full(n, 2 * n + 1)
    faces = [[k, k1, n + k1], [k, n + k1, n + k], [bottom, k1, k], [top, n + k, n + k1]]
    pieces = tuple(v[[2 * n, k[i], k1[i], 2 * n + 1, n + k[i], n + k1[i]]] for i in range(n))
    return Part("pin", 3, pieces, surface=Surface.of(v, np.hstack(faces).T))


def bore_part(n: int) -> Part:
    """A sleeve of radii 1 and 2 and height 4 with ``n`` sides: ``8 n`` triangles."""
    v = np.vstack([ring(n, 1.0, -2.0), ring(n, 1.0, 2.0), ring(n, 2.0, -2.0), ring(n, 2.0, 2.0)])
    k = np.arange(n)
    k1 = (k + 1) % n
    i0, i1, o0, o1 = k, n + k, 2 * n + k, 3 * n + k  # inner / outer, bottom / top
    j0, j1, p0, p1 = k1, n + k1, 2 * n + k1, 3 * n + k1
    faces = [[o0, p0, p1], [o0, p1, o1], [i0, j1, j0], [i0, i1, j1],
             [i1, o1, p1], [i1, p1, j1], [i0, p0, o0], [i0, j0, p0]]  # fmt: skip
    pieces = tuple(v[[i0[i], j0[i], i1[i], j1[i], o0[i], p0[i], o1[i], p1[i]]] for i in range(n))
    return Part("bore", 3, pieces, surface=Surface.of(v, np.hstack(faces).T))


def test_a_pair_of_ten_thousand_triangles_verifies() -> None:
    """A pin of 5000 triangles in a bore of 10000 with the very same corners (a fit without
    clearance) leaves along its axis. Built without make_assembly (its overlap check of the
    1250 x 1250 pieces is not what is tested here)."""
    n = 1250
    bore, pin = bore_part(n), pin_part(n)
    assert bore.surface is not None and pin.surface is not None
    assert (len(pin.surface.faces), len(bore.surface.faces)) == (5000, 10000)
    asm = Assembly("pin-in-bore", 3, (bore, pin), "bore", _index={"bore": 0, "pin": 1})
    out = plan(asm.names, [still(*asm.names)], {"bore": ZERO, "pin": (0, 0, 1)})
    report = verify(asm, out)
    assert report.ok, report.failures
    assert report.clear_time == pytest.approx(5.0)
