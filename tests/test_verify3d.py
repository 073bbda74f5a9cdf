"""The independent plan verifier on hand-built spatial assemblies and plans.

The 3D path shares the plan semantics, structural checks and report with the planar one
(``tests/test_verify.py``); here: the swept-volume separating-axis test on boxes, pegs, shells and
random convex pieces, cross-checked against two brute forces (sampled points of the swept hull,
and the convex hull of the Minkowski difference).
"""

from __future__ import annotations

import itertools
import math
import re
import time
from collections.abc import Mapping, Sequence

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from assemblyplan.checker import VerifyReport, VerifyTolerance, swept_depth, verify
from assemblyplan.checker import spatial as spatial_kernel
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part

Vec = tuple[float, float, float]
ZERO: Vec = (0.0, 0.0, 0.0)


def box(x0: float, y0: float, z0: float, x1: float, y1: float, z1: float) -> NDArray[np.float64]:
    """The 8 corners of an axis-aligned box."""
    return np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)], float)


def part(name: str, *pieces: NDArray[np.float64]) -> Part:
    return Part(name, 3, tuple(np.asarray(p, dtype=np.float64) for p in pieces))


def asm(*parts: Part) -> Assembly:
    return make_assembly("test3d", 3, list(parts))


def at(**offsets: Vec) -> dict[str, Vec]:
    return dict(offsets)


def still(*names: str) -> dict[str, Vec]:
    return dict.fromkeys(names, ZERO)


def node(
    parts: Sequence[str],
    path: Sequence[Mapping[str, Vec]],
    escape: Mapping[str, Vec] | None = None,
    children: Sequence[PlanNode] = (),
) -> PlanNode:
    return PlanNode(tuple(parts), tuple(path), escape, tuple(children))


def plan(tree: PlanNode | None, verdict: str = "disassemblable", stuck=()) -> Plan:
    reason = "time_limit" if verdict == "unknown" else None  # an unknown verdict has a reason
    return Plan(verdict, tree, stuck=tuple(tuple(s) for s in stuck), reason=reason)


PAIR = re.compile(r"(\S+) and (\S+) penetrate by depth ([0-9.e+-]+)")


def pairs(report: VerifyReport) -> set[frozenset[str]]:
    """The pairs of parts named as colliding."""
    return {frozenset(m.group(1, 2)) for f in report.failures if (m := PAIR.search(f))}


def depth_of(report: VerifyReport) -> float:
    (m,) = [m for f in report.failures if (m := PAIR.search(f))]
    return float(m.group(3))


def one_escape(a: Assembly, velocity: Mapping[str, Vec]) -> Plan:
    names = a.names
    return plan(node(names, [still(*names)], {n: velocity.get(n, ZERO) for n in names}))


DIRECTIONS_14 = [
    *(tuple(float(s) * np.eye(3)[k]) for k in range(3) for s in (1, -1)),
    *itertools.product((1.0, -1.0), repeat=3),
]


# --------------------------------------------------------------------------- basic cases


def cubes() -> Assembly:
    return asm(part("A", box(0, 0, 0, 1, 1, 1)), part("B", box(1, 0, 0, 2, 1, 1)))


def test_unit_cubes_side_by_side():
    a = cubes()
    good = verify(a, one_escape(a, {"B": (1.0, 0.0, 0.0)}))
    assert good.ok and good.failures == ()
    assert good.steps_checked == 2  # the static check and the escape
    assert good.clear_time == 0.0
    bad = verify(a, one_escape(a, {"B": (-1.0, 0.0, 0.0)}))
    assert not bad.ok
    assert pairs(bad) == {frozenset({"A", "B"})}
    assert bad.failures == ("node (A, B), escape (t <= 2): A and B penetrate by depth 1",)
    assert bad.clear_time == pytest.approx(2.0)
    # sliding along the shared face, in any direction within it, is contact only
    for v in [(0.0, 1.0, 0.0), (0.0, -1.0, 1.0), (1.0, 1.0, 0.0)]:
        assert verify(a, one_escape(a, {"B": v})).ok, v
    for v in [(-1.0, 1.0, 0.0), (-1.0, 0.0, -1.0), (-0.01, 1.0, 1.0)]:
        assert pairs(verify(a, one_escape(a, {"B": v}))) == {frozenset({"A", "B"})}, v


def test_a_cube_sliding_along_a_face_of_another():
    a = asm(part("W", box(-2, -2, -1, 4, 4, 0)), part("B", box(0, 0, 0, 1, 1, 1)))
    path = [still("W", "B"), at(W=ZERO, B=(3, 0, 0)), at(W=ZERO, B=(-2, 3, 0))]
    r = verify(a, plan(node(["W", "B"], path, at(W=ZERO, B=(0, 0, 1)))))
    assert r.ok, r.failures
    # pressing into the plate is not
    r = verify(a, plan(node(["W", "B"], [still("W", "B"), at(W=ZERO, B=(2, 0, -0.01))])))
    assert pairs(r) == {frozenset({"W", "B"})}
    assert depth_of(r) == pytest.approx(0.01)


def rotated_cube(axis: int, centre: Sequence[float]) -> NDArray[np.float64]:
    """A unit cube turned 45 degrees about a coordinate axis, so that an edge points up."""
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    i, j = [k for k in range(3) if k != axis]  # the plane of the turn
    rot = np.eye(3)
    rot[i, i], rot[i, j], rot[j, i], rot[j, j] = c, -s, s, c
    return box(-0.5, -0.5, -0.5, 0.5, 0.5, 0.5) @ rot.T + np.asarray(centre)


def test_crossed_edges_in_contact_need_the_edge_edge_axes():
    # A's top edge runs along y, B's bottom edge along x, touching at one point: only the
    # cross product of the two edges (the z axis) separates them, no face normal does
    h = math.sqrt(0.5)
    a = asm(part("A", rotated_cube(1, (0, 0, 0))), part("B", rotated_cube(0, (0, 0, 2 * h))))
    assert a.part("A").pieces[0][:, 2].max() == pytest.approx(h)
    assert a.part("B").pieces[0][:, 2].min() == pytest.approx(h)
    for v in [(0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, -1.0, 0.0)]:
        r = verify(a, one_escape(a, {"B": v}))  # up, or sliding over the edge
        assert r.ok, (v, r.failures)
    r = verify(a, plan(node(["A", "B"], [still("A", "B"), at(A=ZERO, B=(0, 0, -0.01))])))
    assert depth_of(r) == pytest.approx(0.01)  # pushed 0.01 down: back up is the way out
    # the face normals alone would have seen an overlap (the kernel's first phase)
    pieces = [a.part(n).pieces[0] for n in ("A", "B")]
    vt = VerifyTolerance.of()
    hulls = [spatial_kernel._hull(p, vt) for p in pieces]
    kernel = spatial_kernel._Pieces.build(pieces, [h for h in hulls if h is not None], vt)
    one, still3 = np.array([0]), np.zeros((1, 3))
    assert kernel.depths(one, one + 1, still3, still3, math.inf)[0] > 0.1
    assert swept_depth(*pieces, ZERO, ZERO) == pytest.approx(0.0, abs=1e-12)


def holed_block(blind: bool = True) -> Part:
    """A 3 x 3 x 2 block with a 1 x 1 square hole from its top face: 4 walls (+ a floor)."""
    walls = [
        box(0, 0, 0, 1, 3, 2),
        box(2, 0, 0, 3, 3, 2),
        box(1, 0, 0, 2, 1, 2),
        box(1, 2, 0, 2, 3, 2),
    ]
    return part("H", *walls, *([box(0, 0, -1, 3, 3, 0)] if blind else []))


def peg_in_hole(blind: bool = True) -> Assembly:
    """A square peg filling the hole (touching all its walls and the floor), sticking out."""
    return asm(holed_block(blind), part("P", box(1, 1, 0, 2, 2, 3)))


def test_a_peg_leaves_its_hole_upwards_only():
    a = peg_in_hole()
    up = verify(a, one_escape(a, {"P": (0.0, 0.0, 1.0)}))
    assert up.ok, up.failures  # slides along all four walls
    assert up.clear_time == pytest.approx(2.0)
    for v in [*DIRECTIONS_14, (1.0, 0.0, 1.0), (0.0, 0.01, 1.0)]:
        if v == (0.0, 0.0, 1.0):
            continue
        r = verify(a, one_escape(a, {"P": v}))
        assert not r.ok, v
        assert pairs(r) == {frozenset({"H", "P"})}, v
    # a through hole lets it out at the bottom too
    a = peg_in_hole(blind=False)
    assert verify(a, one_escape(a, {"P": (0.0, 0.0, -1.0)})).ok
    assert not verify(a, one_escape(a, {"P": (1.0, 0.0, 0.0)})).ok


def shell(window: bool = False) -> Part:
    """A closed box shell of 6 slabs around the cavity [1, 4]^3 (the top one with a window)."""
    slabs = [
        box(0, 0, 0, 5, 5, 1),
        box(0, 0, 1, 1, 5, 4),
        box(4, 0, 1, 5, 5, 4),
        box(1, 0, 1, 4, 1, 4),
        box(1, 4, 1, 4, 5, 4),
    ]
    if window:  # a frame around the window [1.5, 3.5]^2
        top = [
            box(0, 0, 4, 5, 1.5, 5),
            box(0, 3.5, 4, 5, 5, 5),
            box(0, 1.5, 4, 1.5, 3.5, 5),
            box(3.5, 1.5, 4, 5, 3.5, 5),
        ]
    else:
        top = [box(0, 0, 4, 5, 5, 5)]
    return part("S", *slabs, *top)


def test_a_cube_in_a_closed_shell_is_caught_in_all_14_directions():
    a = asm(shell(), part("C", box(2, 2, 2, 3, 3, 3)))
    assert verify(a, plan(node(a.names, [still(*a.names)]), "interlocked", [a.names])).ok
    for v in DIRECTIONS_14:
        r = verify(a, one_escape(a, {"C": v}))
        assert not r.ok, v
        assert pairs(r) == {frozenset({"S", "C"})}, v
        # and the shell leaving the cube
        r = verify(a, one_escape(a, {"S": v}))
        assert pairs(r) == {frozenset({"S", "C"})}, v


def test_a_cube_leaves_a_shell_through_its_window():
    a = asm(shell(window=True), part("C", box(2, 2, 2, 3, 3, 3)))
    for v in [(0.0, 0.0, 1.0), (0.1, -0.1, 1.0)]:
        r = verify(a, one_escape(a, {"C": v}))
        assert r.ok, (v, r.failures)
    for v in [(0.0, 0.0, -1.0), (1.0, 0.0, 1.0), (1.0, 1.0, 1.0), (0.5, 0.0, 1.0)]:
        assert pairs(verify(a, one_escape(a, {"C": v}))) == {frozenset({"S", "C"})}, v
    # out through the window, then down beside the shell and away under it
    path = [
        still("S", "C"),
        at(S=ZERO, C=(0, 0, 3)),
        at(S=ZERO, C=(3, 0, 3)),
        at(S=ZERO, C=(3, 0, -3)),
    ]
    r = verify(a, plan(node(["S", "C"], path, at(S=ZERO, C=(-1, 0, 0)))))
    assert r.ok, r.failures


def test_a_two_step_path_whose_second_step_collides():
    a = peg_in_hole()
    path = [still("H", "P"), at(H=ZERO, P=(0, 0, 1)), at(H=ZERO, P=(5, 0, 1))]
    r = verify(a, plan(node(["H", "P"], path, at(H=ZERO, P=(1, 0, 0)))))
    assert not r.ok
    assert pairs(r) == {frozenset({"H", "P"})}
    assert all("step 1->2" in f for f in r.failures)
    assert r.steps_checked == 3
    # pulled out all the way first: fine
    path = [still("H", "P"), at(H=ZERO, P=(0, 0, 2)), at(H=ZERO, P=(5, 0, 2))]
    assert verify(a, plan(node(["H", "P"], path, at(H=ZERO, P=(1, 0, 0))))).ok


def test_groups_that_converge_collide_later_on_their_way():
    a = asm(
        part("A", box(0, 5, 0, 1, 6, 1)),
        part("B", box(3, 0, 0, 4, 1, 1)),
        part("C", box(-3, 0, 0, -2, 1, 1)),
    )
    r = verify(a, one_escape(a, {"B": (-1.0, 0.0, 0.0), "C": (1.0, 0.0, 0.0)}))
    assert not r.ok
    assert pairs(r) == {frozenset({"B", "C"})}
    assert r.clear_time == pytest.approx(3.5)
    # the same motion with C passing above B is fine
    r = verify(a, one_escape(a, {"B": (-1.0, 0.0, 0.0), "C": (1.0, 0.0, 0.5)}))
    assert r.ok, r.failures


def stack() -> Assembly:
    """A base A with B and C stacked on its right: B, C leave together, then come apart."""
    return asm(
        part("A", box(0, 0, 0, 1, 1, 1)),
        part("B", box(1, 0, 0, 2, 1, 1)),
        part("C", box(1, 0, 1, 2, 1, 2)),
    )


ROOT_ESC = {"A": ZERO, "B": (1.0, 0.0, 0.0), "C": (1.0, 0.0, 0.0)}


def test_a_tree_in_space():
    child = node(["B", "C"], [still("B", "C")], at(B=ZERO, C=(0, 0, 1)))
    r = verify(stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child])))
    assert r.ok, r.failures
    assert [p for p, _ in r.clear_times] == [("A", "B", "C"), ("B", "C")]
    assert r.steps_checked == 4
    # C going down through B in the child
    child = node(["B", "C"], [still("B", "C")], at(B=ZERO, C=(-1, 0, -1)))
    r = verify(stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child])))
    assert pairs(r) == {frozenset({"B", "C"})}
    assert all("node (B, C)" in f for f in r.failures)
    # a JSON round trip changes nothing
    p = plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child]))
    assert verify(stack(), Plan.from_dict(p.to_dict())) == verify(stack(), p)


# --------------------------------------------------------------------------- input faults


def test_plan_vectors_must_have_three_coordinates():
    tree = node(["A", "B", "C"], [still("A", "B", "C")], {**ROOT_ESC, "B": (1.0, 0.0)})
    r = verify(stack(), plan(tree, stuck=[["B", "C"]]))
    assert any("the vector of B has shape (2,), expected a vector of 3" in f for f in r.failures)


def test_other_and_mixed_dimensions_are_failures():
    tree = node(["A"], [{"A": (0.0,) * 4}], {"A": (0.0,) * 4})
    four = Assembly("four", 4, (Part("A", 4, (np.eye(5, 4),)),), "A", _index={"A": 0})
    r = verify(four, plan(tree))
    assert not r.ok and "cannot verify a 4D assembly" in r.failures[0]
    flat = planar_part("B", [[0, 0], [1, 0], [1, 1], [0, 1]])
    mixed = Assembly(
        "mixed", 3, (part("A", box(0, 0, 0, 1, 1, 1)), flat), "A", _index={"A": 0, "B": 1}
    )
    r = verify(mixed, one_escape(cubes(), {"B": (1.0, 0.0, 0.0)}))
    assert r.failures == ("part B is 2D in a 3D assembly",)


def raw(*parts: Part) -> Assembly:
    """An assembly built without :func:`make_assembly`'s validation (the verifier must cope)."""
    return Assembly("raw", 3, parts, parts[0].name, _index={p.name: i for i, p in enumerate(parts)})


def test_malformed_and_flat_pieces():
    cube = box(0, 0, 0, 1, 1, 1)
    square = np.array([[1, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0]], float)
    esc = {"B": (1.0, 0.0, 0.0)}
    # a flat piece has no interior: it is dropped, and the part's other pieces count
    a = raw(part("A", cube), part("B", box(1, 0, 0, 2, 1, 1), square - [0, 0, 0.5]))
    assert verify(a, one_escape(a, esc)).ok
    assert pairs(verify(a, one_escape(a, {"B": (-1.0, 0.0, 0.0)}))) == {frozenset({"A", "B"})}
    # a part made of flat pieces (or too few points) only cannot be verified
    for pieces in [(square,), (square[:3],), (square, square + np.array([0.0, 0.0, 1.0]))]:
        a = raw(part("A", cube), part("B", *pieces))
        r = verify(a, one_escape(a, esc))
        assert r.failures == (
            "part B has no solid piece (a convex piece spanning a volume) to verify against",
        )
    bad = [
        (np.zeros((4, 2)), "part B, piece 0: has shape (4, 2), expected (m, 3)"),
        (np.full((8, 3), np.nan), "part B, piece 0: has a NaN or infinite vertex"),
        (np.array([["a", "b", "c"]]), "part B, piece 0: is not an array of numbers"),
    ]
    for piece, message in bad:
        a = raw(part("A", cube), Part("B", 3, (piece,)))
        r = verify(a, one_escape(a, esc))
        assert r.failures == (message,)
    assert verify(a, plan(None, verdict="interlocked")).ok  # no tree: nothing to verify


# --------------------------------------------------------------------------- invariance


def moved_asm(a: Assembly, c: Vec) -> Assembly:
    return make_assembly(a.name, 3, [part(p.name, *(q + c for q in p.pieces)) for p in a.parts])


def moved_node(n: PlanNode, d: Vec) -> PlanNode:
    path = tuple({k: tuple(np.add(v, d).tolist()) for k, v in w.items()} for w in n.path)
    return PlanNode(n.parts, path, n.escape, tuple(moved_node(c, d) for c in n.children))


def test_a_plan_translated_as_a_whole_keeps_its_verdict():
    cases = []
    a = peg_in_hole()
    for v in [(0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 0.01, 1.0)]:
        cases.append((a, one_escape(a, {"P": v})))
    path = [still("H", "P"), at(H=ZERO, P=(0, 0, 1)), at(H=ZERO, P=(5, 0, 1))]
    cases.append((a, plan(node(["H", "P"], path, at(H=ZERO, P=(1, 0, 0))))))
    s = asm(shell(window=True), part("C", box(2, 2, 2, 3, 3, 3)))
    for v in [(0.1, -0.1, 1.0), (1.0, 1.0, 1.0)]:
        cases.append((s, one_escape(s, {"C": v})))
    for esc in [(0, 0, 1), (-1, 0, -1)]:
        child = node(["B", "C"], [still("B", "C")], at(B=ZERO, C=esc))
        cases.append(
            (stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child])))
        )
    verdicts = set()
    for a, p in cases:
        base = verify(a, p)
        verdicts.add(base.ok)
        for c in [(123.25, -47.5, 1e3 / 3), (-1e3, 1e3 / 7, 0.1)]:
            r = verify(moved_asm(a, c), p)
            assert (r.ok, pairs(r)) == (base.ok, pairs(base))
            assert r.clear_time == pytest.approx(base.clear_time)
            assert r.steps_checked == base.steps_checked
            q = Plan(p.verdict, moved_node(p.tree, c), stuck=p.stuck)
            r = verify(a, q)
            assert (r.ok, pairs(r)) == (base.ok, pairs(base))
    assert verdicts == {True, False}


# --------------------------------------------------------------------------- properties


@st.composite
def disjoint_boxes(draw: st.DrawFn) -> list[tuple[list[float], list[float], int, int]]:
    """2-8 disjoint (possibly touching) grid boxes, each cut into 1-3 pieces along one axis."""
    n = draw(st.integers(2, 8))
    unit = draw(st.sampled_from([1.0, 0.1, 7.3]))
    out: list[tuple[list[int], list[int], int, int]] = []
    for _ in range(n):
        lo = [draw(st.integers(0, 12)) for _ in range(3)]
        hi = [x + draw(st.integers(1, 5)) for x in lo]
        apart = (any(hi[k] <= o[0][k] or o[1][k] <= lo[k] for k in range(3)) for o in out)
        if all(apart):
            out.append((lo, hi, draw(st.integers(1, 3)), draw(st.integers(0, 2))))
    assume(len(out) >= 2)
    return [([x * unit for x in lo], [x * unit for x in hi], c, k) for lo, hi, c, k in out]


def box_part(name: str, lo: list[float], hi: list[float], cuts: int, axis: int) -> Part:
    edges = np.linspace(lo[axis], hi[axis], cuts + 1)
    pieces = []
    for s, e in itertools.pairwise(edges):
        a, b = list(lo), list(hi)
        a[axis], b[axis] = s, e
        pieces.append(box(*a, *b))
    return part(name, *pieces)


@given(disjoint_boxes(), st.sampled_from([0.01, 1.0, 37.0]))
def test_boxes_escaping_radially_always_verify_and_never_when_reversed(boxes, speed):
    a = asm(*(box_part(f"P{i}", *b) for i, b in enumerate(boxes)))
    centre = a.bounds.mean(axis=0)
    out = {}
    for i, (lo, hi, _, _) in enumerate(boxes):
        out[f"P{i}"] = tuple(((np.add(lo, hi) / 2 - centre) * speed).tolist())
    r = verify(a, one_escape(a, out))
    assert r.ok, r.failures
    # reversed, every box passes through the centre at t = 1 / speed, all at once
    back = {n: tuple(-x for x in v) for n, v in out.items()}
    r = verify(a, one_escape(a, back))
    assert pairs(r) == {frozenset(p) for p in itertools.combinations(a.names, 2)}


# --------------------------------------------------------------------------- brute force


def minkowski_depth(a: NDArray, b: NDArray, r0: NDArray, r1: NDArray) -> float:
    """Penetration depth from the hull of ``swept - b`` (Qhull): the origin's distance to its
    boundary when inside, negative (minus the largest facet gap) when outside."""
    swept = np.vstack([a + r0, a + r1])
    diff = (swept[:, None, :] - b[None, :, :]).reshape(-1, 3)
    eq = ConvexHull(diff).equations  # n.x + c <= 0 inside, |n| = 1
    return float(np.min(-eq[:, 3]))


def sampled_depth(a: NDArray, b: NDArray, r0: NDArray, r1: NDArray, rng) -> float:
    """Deepest a sample of the swept hull lies inside ``b`` (negative: none inside)."""
    swept = np.vstack([a + r0, a + r1])
    eq = ConvexHull(b).equations
    w = np.vstack([rng.dirichlet(np.full(len(swept), s), 3000) for s in (1.0, 0.1)])
    pts = np.vstack([w @ swept, swept])
    inside = -(pts @ eq[:, :3].T + eq[:, 3]).max(axis=1)  # distance to b's boundary if inside
    return float(inside.max())


def test_the_axis_test_agrees_with_brute_force_on_random_convex_pairs():
    rng = np.random.default_rng(20240607)
    tol = 1e-9
    hits = misses = 0
    for trial in range(300):
        a = rng.normal(size=(int(rng.integers(4, 12)), 3)) * rng.uniform(0.2, 1.5, size=3)
        b = rng.normal(size=(int(rng.integers(4, 12)), 3)) * rng.uniform(0.2, 1.5, size=3)
        b = b + rng.normal(size=3) * 1.8
        r0 = rng.normal(size=3) * 0.5
        kind = trial % 3
        d = np.zeros(3) if kind == 0 else rng.normal(size=3) * (1.0 if kind == 1 else 4.0)
        r1 = r0 + d
        sat = swept_depth(a, b, r0, r1)
        exact = minkowski_depth(a, b, r0, r1)
        sampled = sampled_depth(a, b, r0, r1, rng)
        if sampled > 0:  # a point of the swept hull inside b, at distance s from its boundary,
            # stays inside under every shift shorter than s: the depth is at least s
            assert sat >= sampled - tol, trial
            assert sat > tol or sampled <= tol, trial
        # the candidate axes contain every facet normal of the Minkowski difference
        assert sat <= exact + tol, trial
        if exact > 0:
            assert sat == pytest.approx(exact, abs=tol), trial
            hits += 1
        else:
            misses += 1
    assert hits > 50 and misses > 50  # both outcomes exercised


def test_touching_and_sliding_on_a_random_facet_pass_and_pressing_fails():
    rng = np.random.default_rng(7)
    for trial in range(100):
        a = rng.normal(size=(int(rng.integers(4, 12)), 3))
        hull = ConvexHull(a)
        facet = hull.equations[trial % len(hull.equations)]
        n, c = facet[:3], facet[3]
        b = a - 2.0 * ((a @ n + c)[:, None]) * n  # a mirrored in the plane of one of its facets
        slide = rng.normal(size=3)
        slide -= (slide @ n) * n
        assert swept_depth(a, b, np.zeros(3), np.zeros(3)) <= 1e-9, trial
        assert swept_depth(a, b, np.zeros(3), slide) <= 1e-9, trial
        push = swept_depth(a, b, np.zeros(3), slide + 0.01 * n)
        assert 1e-9 < push <= 0.01 + 1e-12, trial


def test_swept_depth_rejects_bad_input():
    cube = box(0, 0, 0, 1, 1, 1)
    with pytest.raises(ValueError, match="piece b must be an"):
        swept_depth(cube, cube[:, :2], ZERO, ZERO)
    with pytest.raises(ValueError, match="piece a spans no volume"):
        swept_depth(cube[::2], cube, ZERO, ZERO)
    with pytest.raises(ValueError, match="r0 and r1"):
        swept_depth(cube, cube, ZERO, (1.0, math.nan, 0.0))


# --------------------------------------------------------------------------- speed


def zigzag_columns(k: int, levels: int) -> Assembly:
    """``k`` columns of ``levels`` unit cubes side by side along x, every other cube shifted by
    half a cube: neighbours touch face to face and interlock along z."""
    parts = []
    for i in range(k):
        x = [i + 0.5 * (level % 2) for level in range(levels)]
        parts.append(part(f"S{i}", *(box(x[z], 0, z, x[z] + 1, 1, z + 1) for z in range(levels))))
    return make_assembly("zigzag", 3, parts)


def random_columns(k: int, levels: int, seed: int) -> Assembly:
    """``k`` columns on a grid, each ``levels`` random convex pieces (12 points) in its cells."""
    rng = np.random.default_rng(seed)
    parts = []
    for i in range(k):
        corner = np.array([i % 5, i // 5, 0.0])
        cells = [corner + np.array([0, 0, z]) + rng.uniform(0, 1, (12, 3)) for z in range(levels)]
        parts.append(part(f"R{i}", *cells))
    return make_assembly("random", 3, parts)


def timed(a: Assembly, p: Plan) -> tuple[VerifyReport, float]:
    verify(a, p)  # warm up
    t0 = time.perf_counter()
    r = verify(a, p)
    return r, time.perf_counter() - t0


def test_twenty_parts_of_ten_pieces_verify_quickly():
    a = zigzag_columns(20, 10)
    # spreading along x: each column slides out of its neighbour's teeth
    r, elapsed = timed(a, one_escape(a, {f"S{i}": (float(i), 0.0, 0.0) for i in range(20)}))
    assert r.ok, r.failures
    assert elapsed < 2.0  # about 0.01 s measured; generous for slow CI machines
    # spreading along z is blocked by the teeth of every neighbour
    r, elapsed = timed(a, one_escape(a, {f"S{i}": (0.0, 0.0, float(i)) for i in range(20)}))
    assert pairs(r) == {frozenset({f"S{i}", f"S{i + 1}"}) for i in range(19)}
    assert elapsed < 2.0
    # distinct random pieces (no shared hulls), escaping radially: fine; converging: not
    a = random_columns(20, 10, seed=3)
    centre = a.bounds.mean(axis=0)
    vel = {p.name: tuple(((p.bounds.mean(axis=0) - centre) * [1, 1, 0]).tolist()) for p in a.parts}
    r, elapsed = timed(a, one_escape(a, vel))
    assert r.ok, r.failures
    assert elapsed < 2.0  # about 0.05 s measured
    back = {n: tuple(-x for x in v) for n, v in vel.items()}
    r, elapsed = timed(a, one_escape(a, back))
    assert not r.ok
    assert elapsed < 2.0


def test_chunking_does_not_change_the_answer(monkeypatch: pytest.MonkeyPatch):
    a = random_columns(8, 4, seed=5)
    centre = a.bounds.mean(axis=0)
    plans = []
    for sign in (1.0, -1.0):
        vel = {p.name: tuple((sign * (p.bounds.mean(axis=0) - centre)).tolist()) for p in a.parts}
        plans.append(one_escape(a, vel))
    base = [verify(a, p) for p in plans]
    assert base[0].ok and not base[1].ok
    monkeypatch.setattr(spatial_kernel, "_PIECE_PAIRS", 5)  # blocks of one or a few part pairs
    monkeypatch.setattr(spatial_kernel, "_BUDGET", 1)  # one piece pair per chunk
    assert [verify(a, p) for p in plans] == base
