"""m-handed planning of polyhedra (paper §4.2.2): the spatial direction sets against a
per-direction brute force, extruded planar examples, separated convex polyhedra, certificates."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from assemblyplan.api import load, plan
from assemblyplan.checker import verify
from assemblyplan.constraints.mhanded import compile_mhanded
from assemblyplan.errors import InputError
from assemblyplan.geometry.cones3d import allowed_cones, spatial_directions
from assemblyplan.geometry.obstacles import obstacle_halfspaces
from assemblyplan.planners.mhanded import plan_mhanded
from assemblyplan.problem import make_assembly, planar_part, spatial_part

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def box(x0, y0, z0, x1, y1, z1):
    return np.array(
        [[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)], dtype=np.float64
    )


# ---------------------------------------------------------------------------------------------
# brute force: does the ray of v enter the interior of an obstacle? (exact, per direction)


def ray_enters(N: np.ndarray, c: np.ndarray, v: np.ndarray, margin: float = 1e-9) -> bool:
    """Whether ``{t v : t > 0}`` meets ``{y : N y < c}`` on an interval longer than ``margin``."""
    lo, hi = 0.0, np.inf
    for n, off in zip(N, c, strict=True):
        a = float(n @ v)
        if abs(a) <= 1e-15:
            if off <= margin:
                return False
        elif a > 0:
            hi = min(hi, off / a)
        else:
            lo = max(lo, off / a)
    return hi - lo > margin


def allowed_by_brute_force(pieces_i, pieces_j, v) -> bool:
    return not any(ray_enters(*obstacle_halfspaces(A, B), v) for A in pieces_i for B in pieces_j)


def sample_directions(rng, cones, n=300):
    """Random unit directions, directions inside each cone (on its subspace) and directions
    just off each lower-dimensional cone."""
    dirs = list(rng.normal(size=(n, 3)))
    for A, E in cones:
        basis = np.eye(3)
        if len(E):
            _, s, vt = np.linalg.svd(E)
            basis = vt[int((s > 1e-9).sum()) :]
        found = 0
        for _ in range(2000):
            v = rng.normal(size=len(basis)) @ basis
            if np.all(A @ v >= 0):
                dirs.append(v)
                if len(E):
                    dirs.append(v + 1e-3 * np.linalg.norm(v) * E[0])
                found += 1
                if found == 20:
                    break
    return [d / np.linalg.norm(d) for d in dirs]


def check_against_brute_force(pieces_i, pieces_j, seed=0):
    sd = spatial_directions(pieces_i, pieces_j)
    rng = np.random.default_rng(seed)
    for v in sample_directions(rng, sd.cones):
        assert sd.contains(v, 1e-9) == allowed_by_brute_force(pieces_i, pieces_j, v), v
    return sd


FLOOR = [box(-2, -2, -1, 3, 3, 0)]
CUBE = [box(0, 0, 0, 1, 1, 1)]


def test_cube_on_a_floor_may_move_in_the_upper_half_space():
    sd = check_against_brute_force(CUBE, FLOOR)
    assert sd.convex and len(sd.cones) == 1
    A, E = sd.cones[0]
    assert np.allclose(A, [[0, 0, 1]]) and len(E) == 0


def test_cube_between_plates_keeps_the_plane():
    sd = check_against_brute_force(CUBE, [*FLOOR, box(-2, -2, 1, 3, 3, 2)])
    assert sd.convex and len(sd.cones[0][1]) == 1


def test_peg_in_a_hole_moves_along_its_axis_only():
    plate = [box(-2, -2, 0, 0, 3, 1), box(1, -2, 0, 3, 3, 1), box(0, -2, 0, 1, 0, 1),
             box(0, 1, 0, 1, 3, 1)]  # fmt: skip
    peg = [box(0, 0, -1, 1, 1, 2)]
    sd = check_against_brute_force(peg, plate)
    assert sd.convex and len(sd.cones) == 1
    A, E = sd.cones[0]
    assert len(A) == 0 and np.linalg.matrix_rank(E) == 2


def test_cube_in_a_closed_box_is_blocked():
    shell = [box(0, 0, 0, 4, 4, 1), box(0, 0, 3, 4, 4, 4), box(0, 0, 1, 1, 4, 3),
             box(3, 0, 1, 4, 4, 3), box(1, 0, 1, 3, 1, 3), box(1, 3, 1, 3, 4, 3)]  # fmt: skip
    sd = spatial_directions([box(1, 1, 1, 3, 3, 3)], shell)
    assert sd.blocked and not sd.free


def test_two_pegs_in_two_pockets_allow_two_rays():
    asm = load(str(EXAMPLES / "mhanded3d-two-pegs.json"))
    holder, staple = asm.part("holder").pieces, asm.part("staple").pieces
    sd = check_against_brute_force(staple, holder)
    assert not sd.convex and len(sd.cones) == 2
    assert sd.contains([1, 0, 0]) and sd.contains([0, 0, 1]) and not sd.contains([1, 0, 1])


def test_opposite_pyramids_touching_at_the_apex():
    asm = load(str(EXAMPLES / "mhanded3d-six-pyramids.json"))
    sd = check_against_brute_force(asm.part("+x").pieces, asm.part("-x").pieces)
    assert not sd.convex


@settings(max_examples=15)
@given(st.integers(0, 10**6), st.sampled_from(["boxes", "tetrahedra"]))
def test_random_pairs_agree_with_brute_force(seed, kind):
    rng = np.random.default_rng(seed)
    pieces = []
    for _ in range(4):
        if kind == "boxes":  # integer boxes, often touching along faces, edges, corners
            lo = rng.integers(0, 4, size=3)
            hi = lo + rng.integers(1, 3, size=3)
            pieces.append(box(*lo, *hi))
        else:
            pieces.append(rng.integers(0, 6, size=(4, 3)).astype(np.float64))
    from assemblyplan.geometry.polytope import intersection_volume, make_polytope

    try:
        polys = [make_polytope(p) for p in pieces]
    except ValueError:
        return  # a flat tetrahedron
    pieces = [p.vertices for p in polys]
    pi, pj = pieces[:2], pieces[2:]
    if any(intersection_volume(a, b) > 1e-9 for a in polys[:2] for b in polys[2:]):
        return  # the two parts overlap
    check_against_brute_force(pi, pj, seed)


def within_plane_or_line(rng, pieces_i, pieces_j, q: int):
    """A random subspace (a plane for ``q = 1``, a line for ``q = 2``, often an axis one) and the
    pair's directions in it, checked against brute force on directions of the subspace."""
    Q = np.eye(3)[rng.permutation(3)[:q]] if rng.random() < 0.5 else rng.normal(size=(q, 3))
    Q = np.linalg.qr(Q.T)[0].T
    sd = spatial_directions(pieces_i, pieces_j, within=Q)
    basis = np.linalg.svd(Q)[2][q:]
    dirs = [rng.normal(size=3 - q) @ basis for _ in range(200)]
    for A, E in sd.cones:
        assert np.allclose(E, Q)
        for _ in range(400):
            v = rng.normal(size=3 - q) @ basis
            if np.all(A @ v >= 0):
                dirs.append(v)
    for v in dirs:
        v = v / np.linalg.norm(v)
        assert sd.contains(v, 1e-9) == allowed_by_brute_force(pieces_i, pieces_j, v), (Q, v)
    return sd


@settings(max_examples=20)
@given(st.integers(0, 10**6), st.sampled_from([1, 2]))
def test_directions_within_a_subspace_agree_with_brute_force(seed, q):
    rng = np.random.default_rng(seed)
    pieces = []
    for _ in range(4):
        lo = rng.integers(0, 4, size=3)
        pieces.append(box(*lo, *(lo + rng.integers(1, 3, size=3))))
    from assemblyplan.geometry.polytope import intersection_volume, make_polytope

    polys = [make_polytope(p) for p in pieces]
    if any(intersection_volume(a, b) > 1e-9 for a in polys[:2] for b in polys[2:]):
        return  # the two parts overlap
    within_plane_or_line(rng, pieces[:2], pieces[2:], q)


def test_a_pair_disjunctive_in_space_is_convex_in_the_horizontal_plane():
    """A prism against a wall, with a piece of the wall's part farther along the wall: in
    space the directions over and under that piece stay allowed (two cones), in the plane
    z = 0 the allowed set is one cone."""
    A = [box(0, 0, 0, 1, 1, 2)]
    B = [box(1, 0, 0, 2, 1, 2), box(0, 3, 0, 1, 4, 2)]
    full = check_against_brute_force(A, B)
    assert not full.convex
    assert full.contains([0.0, 1.0, 2.0]) and full.contains([0.0, 1.0, -2.0])
    flat = spatial_directions(A, B, within=np.array([[0.0, 0.0, 1.0]]))
    assert flat.convex and flat.contains([-1.0, 0.0, 0.0]) and not flat.contains([0.0, 1.0, 0.0])


def test_allowed_cones_of_simple_cone_sets():
    x, y, z = np.eye(3)[:, None, :]
    assert allowed_cones([]) is None
    assert len(allowed_cones([x, y])) == 1  # a quarter space
    assert len(allowed_cones([np.vstack([x, y, z])])) > 1  # all but an open octant
    assert allowed_cones([x, -x, y, -y, z, -z]) == ()


# ---------------------------------------------------------------------------------------------
# planning


def extrude(name: str, height: float = 2.0):
    """A planar example's convex pieces as prisms between two plates of the base."""
    asm = load(str(EXAMPLES / f"{name}.json"))
    return asm, extruded(asm, height)


def extruded(asm, height: float = 2.0):
    """The planar assembly's convex pieces as prisms between two plates of its base."""
    (x0, y0), (x1, y1) = asm.bounds
    parts = []
    for part in asm.parts:
        solid = [np.vstack([np.c_[p, np.zeros(len(p))], np.c_[p, np.full(len(p), height)]])
                 for p in part.pieces]  # fmt: skip
        if part.name == asm.base:
            solid += [box(x0, y0, -1, x1, y1, 0), box(x0, y0, height, x1, y1, height + 1)]
        parts.append(spatial_part(part.name, convex_pieces=solid))
    return make_assembly(f"{asm.name}-extruded", 3, parts, base=asm.base)


EXTRUDED = [
    "stack-3",
    "fig3-no-separated",
    "fig8-four-hands",
    "fig9a-separable",
    "fig9b-blocked",
    "l-pocket-two-moves",
    "ring-interlocked",
    "vpin-2",
    "vpin-2-two-moves",
    "vpin-3",
]
"""The planar m-handed examples but scatter-20 (12 s extruded) and fig8-16-parts (an example of
its own, ``mhanded3d-fig8-16-extruded``)."""


@pytest.mark.parametrize("name", EXTRUDED)
def test_extruded_planar_examples_keep_their_answers(name):
    flat, solid = extrude(name)
    p2 = plan(flat, "mhanded", min_hands=True)
    p3 = plan(solid, "mhanded", min_hands=True)
    assert p3.verdict == p2.verdict
    if p3.verdict == "disassemblable":
        assert p3.verified is True
        assert p3.extra["min_hands"] == p2.extra["min_hands"]
        assert p3.extra["min_hands_proved"] == p2.extra["min_hands_proved"]


@pytest.mark.parametrize("name", ["fig9b-blocked", "vpin-2-two-moves"])
def test_extruded_interlocked_examples_are_certified_within_the_plane(name):
    """Between the base's plates every velocity is horizontal: the pairs after the base's are
    compiled in the plane z = 0, and the certificate says so (its ``within`` list), which the
    checker re-derives from the plates' equalities."""
    flat, solid = extrude(name)
    assert plan(flat, "mhanded").verdict == "interlocked"
    p = plan(solid, "mhanded")
    assert p.verdict == "interlocked"
    group = p.certificate["groups"][0]
    assert group["within"] and all(len(w["rows"]) >= 1 for w in group["within"])
    assert verify(solid, p).certified is True
    from assemblyplan.checker.mhanded_certificate import check_bounded_cells

    forged = {**group, "within": [{**group["within"][0], "rows": [[1.0, 0.0, 0.0]]}]}
    assert any("does not follow" in f for f in check_bounded_cells(solid, forged))


def polyominoes(seed: int, width: int, height: int, n: int):
    """A ``width`` x ``height`` grid of unit squares grown into ``n`` connected parts from
    random seeds (nonconvex parts, often hooked into one another), in a tray open at the
    top (the base)."""
    rng = np.random.default_rng(seed)
    cells = [(x, y) for x in range(width) for y in range(height)]
    label = dict.fromkeys(cells, -1)
    for k, c in enumerate(rng.permutation(len(cells))[:n]):
        label[cells[c]] = k
    while -1 in label.values():
        free = [c for c in cells if label[c] == -1]
        x, y = free[rng.integers(len(free))]
        near = [label[(x + dx, y + dy)] for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if label.get((x + dx, y + dy), -1) != -1]  # fmt: skip
        if near:
            label[(x, y)] = near[rng.integers(len(near))]
    parts = []
    for k in range(n):
        union = shapely.union_all(
            [shapely.box(x, y, x + 1, y + 1) for (x, y), v in label.items() if v == k]
        )
        shell = np.asarray(union.exterior.coords)[:-1]
        holes = [np.asarray(r.coords)[:-1] for r in union.interiors]
        parts.append(planar_part(f"P{k}", shell, holes))
    w, h = width, height  # the base: a tray around the grid, open at the top
    tray = [[-1, -1], [w + 1, -1], [w + 1, h], [w, h], [w, 0], [0, 0], [0, h], [-1, h]]
    parts.append(planar_part("tray", tray))
    return make_assembly(f"polyominoes-{seed}", 2, parts, base="tray")


def shifted(asm, dx: float, dy: float):
    """The planar assembly translated by ``(dx, dy)`` (its pieces rebuilt as parts)."""
    parts = []
    for part in asm.parts:
        pieces = [np.add(p, (dx, dy)) for p in part.pieces]
        union = shapely.union_all([shapely.Polygon(p) for p in pieces])
        shell = np.asarray(union.exterior.coords)[:-1]
        holes = [np.asarray(r.coords)[:-1] for r in union.interiors]
        parts.append(planar_part(part.name, shell, holes))
    return make_assembly(asm.name, 2, parts, base=asm.base)


PLANAR = st.one_of(
    st.builds(polyominoes, st.integers(0, 10**6), st.just(4), st.just(3), st.integers(2, 5)),
    st.builds(
        shifted,
        st.sampled_from(EXTRUDED).map(lambda name: load(str(EXAMPLES / f"{name}.json"))),
        st.integers(-20, 20).map(lambda k: k / 4),
        st.integers(-20, 20).map(lambda k: k / 4),
    ),
)
"""Random planar assemblies: polyominoes in a tray, and the planar examples moved about."""


@settings(max_examples=10, derandomize=True, deadline=None)
@given(PLANAR, st.sampled_from([0.5, 1.0, 3.0]))
def test_extruding_random_planar_assemblies_keeps_the_verdict_and_the_hands(flat, height):
    """Hypothesis, fixed seeds: a random planar assembly and its extrusion between plates of
    the base get the same verdict and the same fewest hands."""
    p2 = plan(flat, "mhanded", min_hands=True)
    p3 = plan(extruded(flat, height), "mhanded", min_hands=True)
    assert p3.verdict == p2.verdict
    if p3.verdict == "disassemblable":
        assert p3.verified is True
        assert p3.extra["min_hands"] == p2.extra["min_hands"]
        assert p3.extra["min_hands_proved"] == p2.extra["min_hands_proved"]


def separated_polyhedra(seed: int, n: int):
    """Random convex polyhedra, one inside each of ``n`` cells of a grid: pairwise separated."""
    rng = np.random.default_rng(seed)
    cells = rng.permutation(27)[:n]
    parts = []
    for k, c in enumerate(cells):
        corner = np.array([c % 3, (c // 3) % 3, c // 9], dtype=np.float64) * 2
        pts = corner + 0.1 + 1.8 * rng.random((8, 3))
        parts.append(spatial_part(f"P{k}", convex_pieces=[pts]))
    return make_assembly(f"separated-{seed}", 3, parts)


@settings(max_examples=10)
@given(st.integers(0, 10**6), st.integers(2, 8))
def test_separated_convex_polyhedra_always_come_apart(seed, n):
    asm = separated_polyhedra(seed, n)
    system = compile_mhanded(asm)
    assert system.d == 3 * (n - 1)
    assert all(pair.separated for pair in system.pairs)
    r = plan_mhanded(system)
    assert r.verdict == "disassemblable" and r.stats["decided_by"] == "dawson"
    p = plan(asm, "mhanded")
    assert p.verdict == "disassemblable" and p.verified is True


def test_touching_tetrahedra_of_a_cube_come_apart():
    # the cube [0, 2]^3 cut into six tetrahedra around its main diagonal (Kuhn)
    parts = []
    for k, perm in enumerate([(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]):
        pts = [np.zeros(3)]
        p = np.zeros(3)
        for axis in perm:
            p = p.copy()
            p[axis] = 2.0
            pts.append(p)
        parts.append(spatial_part(f"T{k}", convex_pieces=[np.array(pts)]))
    p = plan(make_assembly("kuhn", 3, parts), "mhanded")
    assert p.verdict == "disassemblable" and p.verified is True


def _facets(points: list[tuple[int, ...]]):
    """The facet planes ``(n, h)`` of the hull of integer ``points`` (``n . p <= h`` inside),
    exactly: every plane through three of them with all on one side."""
    out = set()
    for a, b, c in itertools.combinations(points, 3):
        u = [b[k] - a[k] for k in range(3)]
        v = [c[k] - a[k] for k in range(3)]
        n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        if n == (0, 0, 0):
            continue
        h = sum(n[k] * a[k] for k in range(3))
        side = {
            (sum(n[k] * p[k] for k in range(3)) > h) - (sum(n[k] * p[k] for k in range(3)) < h)
            for p in points
        }
        if side <= {0, -1}:
            g = math.gcd(*n, h)
            out.add((tuple(x // g for x in n), h // g))
        elif side <= {0, 1}:
            g = math.gcd(*n, h)
            out.add((tuple(-x // g for x in n), -h // g))
    return out


def _contact_area(a: list[tuple[int, ...]], b: list[tuple[int, ...]], n, h) -> float:
    """The area (projected along the largest component of ``n``) in which the faces of the
    hulls of ``a`` and ``b`` on the plane ``n . p = h`` overlap."""
    drop = max(range(3), key=lambda k: abs(n[k]))
    keep = [k for k in range(3) if k != drop]

    def face(points):
        on = [p for p in points if sum(n[k] * p[k] for k in range(3)) == h]
        return shapely.MultiPoint([(p[keep[0]], p[keep[1]]) for p in on]).convex_hull

    return float(face(a).intersection(face(b)).area)


def _blocked(rows: list[tuple[int, ...]]) -> bool:
    """Whether no direction ``d != 0`` has ``m . d <= 0`` for every row ``m``, exactly: the rows
    span space, and no edge ``+-(m_i x m_j)`` of the cone they bound satisfies them all (a
    pointed cone in space other than {0} has such an edge)."""
    M = np.array(rows, dtype=object)
    if np.linalg.matrix_rank(np.array(rows, dtype=np.float64)) < 3:
        return False
    for a, b in itertools.combinations(rows, 2):
        c = np.cross(np.array(a, dtype=object), np.array(b, dtype=object))
        if any(c):
            for s in (1, -1):
                if all(x <= 0 for x in M.dot(s * c)):
                    return False
    return True


def test_six_struts_no_proper_subset_comes_out_alone():
    """The Snoeyink-Stolfi-type example, checked on its integer vertices (the planes and the
    blocking exactly): every pair of struts is separated by a facet plane of one of them,
    twelve pairs touch along a face (overlapping in positive area), and every proper subset is
    blocked in every direction by its contacts with the rest (so one moving group is never
    enough; the example's expected file has the planner prove 2)."""
    doc = json.loads((EXAMPLES / "mhanded3d-six-struts.json").read_text())
    pts = {
        p["name"]: [tuple(int(c) for c in q) for q in p["convex_pieces"][0]] for p in doc["parts"]
    }
    assert all(
        float(c).is_integer() for p in doc["parts"] for q in p["convex_pieces"][0] for c in q
    )
    names = list(pts)
    contacts = {}  # (i, j) -> outward normal of i's face on j
    for i, j in itertools.combinations(names, 2):
        separated = False
        for mover, other, sign in ((i, j, 1), (j, i, -1)):
            for n, h in _facets(pts[mover]):
                dots = [sum(n[k] * q[k] for k in range(3)) for q in pts[other]]
                if min(dots) < h:
                    continue
                separated = True  # a facet plane of one with the other beyond: disjoint
                if _contact_area(pts[mover], pts[other], n, h) > 0:
                    contacts[(i, j)] = tuple(sign * x for x in n)
        assert separated, (i, j)
    assert len(contacts) == 12
    assert all(sum(n in pair for pair in contacts) == 4 for n in names)  # all but its twin
    base = doc["base"]
    movers = [n for n in names if n != base]
    for r in range(1, len(movers) + 1):
        for group in itertools.combinations(movers, r):
            rows = [
                m if i in group else tuple(-x for x in m)
                for (i, j), m in contacts.items()
                if (i in group) != (j in group)
            ]
            assert _blocked(rows), group


def test_a_cube_in_a_closed_box_is_interlocked_with_a_checked_certificate():
    shell = spatial_part("shell", boxes=[[0, 0, 0, 4, 4, 1], [0, 0, 3, 4, 4, 4],
                                          [0, 0, 1, 1, 4, 3], [3, 0, 1, 4, 4, 3],
                                          [1, 0, 1, 3, 1, 3], [1, 3, 1, 3, 4, 3]])  # fmt: skip
    asm = make_assembly("closed", 3, [shell, spatial_part("cube", boxes=[[1, 1, 1, 3, 3, 3]])])
    p = plan(asm, "mhanded")
    assert p.verdict == "interlocked" and p.certificate is not None
    assert verify(asm, p).certified is True


def test_overlap_allowance_is_still_refused():
    asm = separated_polyhedra(1, 2)
    from dataclasses import replace

    from assemblyplan.overlap import Overlap

    try:
        loose = replace(asm, overlap=Overlap(default=0.1))
    except TypeError:
        pytest.skip("no overlap allowance on this assembly type")
    if not loose.overlap.nonzero:
        pytest.skip("no overlap allowance")
    with pytest.raises(InputError, match="overlap allowance"):
        compile_mhanded(loose)


def test_the_budget_bounds_the_direction_sets():
    """A pair whose direction set takes long to merge stops on the command's deadline."""
    from assemblyplan.budget import Budget, Exhausted
    from assemblyplan.geometry.cones3d import spatial_directions

    ticks = iter(range(10**9))
    budget = Budget(5.0, clock=lambda: float(next(ticks)))  # one "second" per check
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    with pytest.raises(Exhausted):
        spatial_directions([cube] * 3, [cube + np.array([1.0, 0.0, 0.0])] * 3, budget=budget)
