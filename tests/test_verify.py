"""The independent plan verifier on hand-built planar assemblies and plans."""

from __future__ import annotations

import math
import re
import time
from collections.abc import Mapping, Sequence

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from assemblyplan.checker import VerifyReport, clear_time, part_triangles, verify
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part

Vec = tuple[float, float]


def box(name: str, x0: float, y0: float, x1: float, y1: float) -> Part:
    return planar_part(name, [[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def asm(*parts: Part) -> Assembly:
    return make_assembly("test", 2, list(parts))


def at(**offsets: Vec) -> dict[str, Vec]:
    return dict(offsets)


def still(*names: str) -> dict[str, Vec]:
    return dict.fromkeys(names, (0.0, 0.0))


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


PAIR = re.compile(r"(\S+) and (\S+) overlap by area ([0-9.e+-]+)")


def pairs(report: VerifyReport) -> set[frozenset[str]]:
    """The pairs of parts named as colliding."""
    found = set()
    for f in report.failures:
        m = PAIR.search(f)
        if m:
            found.add(frozenset(m.group(1, 2)))
    return found


def one_escape(a: Assembly, velocity: Mapping[str, Vec]) -> Plan:
    names = a.names
    return plan(node(names, [still(*names)], {n: velocity.get(n, (0.0, 0.0)) for n in names}))


# --------------------------------------------------------------------------- basic cases


def test_two_squares_right_ok_left_fails():
    a = asm(box("A", 0, 0, 1, 1), box("B", 1, 0, 2, 1))
    good = verify(a, one_escape(a, {"B": (1.0, 0.0)}))
    assert good.ok and good.failures == ()
    assert good.steps_checked == 2  # the static check and the escape
    assert good.clear_time == 0.0
    bad = verify(a, one_escape(a, {"B": (-1.0, 0.0)}))
    assert not bad.ok
    assert pairs(bad) == {frozenset({"A", "B"})}
    assert "escape" in bad.failures[0] and "node (A, B)" in bad.failures[0]
    assert math.isclose(bad.clear_time, 2.0)
    # the overlap is measured once: B sweeps over all of A
    assert float(PAIR.search(bad.failures[0]).group(3)) == pytest.approx(1.0)


def test_the_triangles_tile_the_part():
    ring = planar_part("R", [[0, 0], [4, 0], [4, 4], [0, 4]], [[[1, 1], [3, 1], [3, 3], [1, 3]]])
    tris = part_triangles(ring)
    e1, e2 = tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    assert np.all(area > 0)
    assert area.sum() == pytest.approx(12.0)


def test_clear_time_takes_the_earliest_axis_and_the_latest_pair():
    lo = np.array([[0.0, 0.0], [0.0, 0.0], [5.0, 0.0]])
    hi = np.array([[1.0, 1.0], [1.0, 1.0], [6.0, 1.0]])
    # group 0's box is [0, 6] x [0, 1]; group 1 moving up and right clears it on y after 1 and
    # on x after 6 / 20: the earlier axis counts
    t, never = clear_time(lo, hi, np.array([[0, 0], [20.0, 1.0], [0, 0]]), [0, 1, 0])
    assert never is None and t == pytest.approx(0.3)
    t, _ = clear_time(lo, hi, np.array([[0, 0], [2.0, 1.0], [0, 0]]), [0, 1, 0])
    assert t == pytest.approx(1.0)
    # moving right only, it must pass the far box of its group-mate: clear after 3
    t, _ = clear_time(lo, hi, np.array([[0, 0], [2.0, 0.0], [0, 0]]), [0, 1, 0])
    assert t == pytest.approx(3.0)
    # three groups: the latest pair counts; an axis apart already and not moving counts at once
    lo3 = np.array([[0.0, 0.0], [0.0, 2.0], [3.0, 0.0]])
    hi3 = np.array([[1.0, 1.0], [1.0, 3.0], [4.0, 1.0]])
    t, _ = clear_time(lo3, hi3, np.array([[0, 0], [0, 1.0], [-1.0, 0]]), [0, 1, 2])
    assert t == pytest.approx(4.0)  # group 2 passes under group 1 (apart on y) but over group 0
    # equal velocities given different labels never separate
    t, never = clear_time(lo3[:2], hi3[:2], np.zeros((2, 2)), [0, 1])
    assert never is None and t == 0.0  # apart on y, never moving: clear already
    t, never = clear_time(lo, hi, np.zeros((3, 2)), [0, 1, 0])
    assert never == (0, 1) and t == math.inf


def test_block_sliding_through_a_wall_fails():
    a = asm(box("W", 2, -2, 3, 3), box("B", 0, 0, 1, 1))
    p = plan(node(["W", "B"], [still("W", "B"), at(W=(0, 0), B=(4, 0))], at(W=(0, 0), B=(1, 0))))
    r = verify(a, p)
    assert not r.ok
    assert pairs(r) == {frozenset({"W", "B"})}
    assert all("step 0->1" in f for f in r.failures)
    # going around the wall is fine
    around = [
        still("W", "B"),
        at(W=(0, 0), B=(0, 3)),
        at(W=(0, 0), B=(4, 3)),
        at(W=(0, 0), B=(4, 0)),
    ]
    assert verify(a, plan(node(["W", "B"], around, at(W=(0, 0), B=(1, 0))))).ok


U = [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]


def pocket() -> Assembly:
    """A U-shaped part with a block filling the bottom of its pocket (touching three sides)."""
    return asm(planar_part("U", U), box("B", 1, 1, 2, 2))


def test_block_leaves_the_pocket_upwards_only():
    a = pocket()
    up = verify(a, one_escape(a, {"B": (0.0, 1.0)}))
    assert up.ok, up.failures  # slides along both walls of the pocket
    for v in [(0.0, -1.0), (1.0, 0.0), (-1.0, 0.0), (1.0, 1.0), (-1.0, -1.0)]:
        r = verify(a, one_escape(a, {"B": v}))
        assert not r.ok, v
        assert pairs(r) == {frozenset({"U", "B"})}, v


def test_a_two_step_path_whose_second_step_collides():
    a = pocket()
    path = [still("U", "B"), at(U=(0, 0), B=(0, 2)), at(U=(0, 0), B=(3, 0))]
    r = verify(a, plan(node(["U", "B"], path, at(U=(0, 0), B=(1, 0)))))
    assert not r.ok
    assert pairs(r) == {frozenset({"U", "B"})}
    assert all("step 1->2" in f for f in r.failures)
    assert r.steps_checked == 3
    # out of the pocket, then over the right arm and down beside it: fine
    path = [still("U", "B"), at(U=(0, 0), B=(0, 2)), at(U=(0, 0), B=(2, 2)), at(U=(0, 0), B=(2, 0))]
    assert verify(a, plan(node(["U", "B"], path, at(U=(0, 0), B=(1, 0))))).ok


def test_sliding_contact_is_legal():
    a = asm(box("W", -2, 0, 4, 1), box("B", 0, 1, 1, 2))
    path = [still("W", "B"), at(W=(0, 0), B=(2, 0)), at(W=(0, 0), B=(-2, 0))]
    r = verify(a, plan(node(["W", "B"], path, at(W=(0, 0), B=(0, 1)))))
    assert r.ok, r.failures
    # pressing into the wall is not
    r = verify(a, plan(node(["W", "B"], [still("W", "B"), at(W=(0, 0), B=(2, -0.01))])))
    assert pairs(r) == {frozenset({"W", "B"})}


def test_a_part_in_a_hole_cannot_escape_in_any_direction():
    ring = planar_part("R", [[0, 0], [3, 0], [3, 3], [0, 3]], [[[1, 1], [2, 1], [2, 2], [1, 2]]])
    a = asm(ring, box("S", 1.25, 1.25, 1.75, 1.75))
    for k in range(8):
        v = (math.cos(k * math.pi / 4), math.sin(k * math.pi / 4))
        r = verify(a, one_escape(a, {"S": v}))
        assert not r.ok, v
        assert pairs(r) == {frozenset({"R", "S"})}, v
        # and the other way round: the ring leaving the square
        r = verify(a, one_escape(a, {"R": v}))
        assert pairs(r) == {frozenset({"R", "S"})}, v


def test_groups_that_converge_collide_later_on_their_way():
    # B and C fly towards each other; A is far away and stays
    a = asm(box("A", 0, 5, 1, 6), box("B", 3, 0, 4, 1), box("C", -3, 0, -2, 1))
    vel = {"A": (0.0, 0.0), "B": (-1.0, 0.0), "C": (1.0, 0.0)}
    names = a.names
    # the first bit of the motion is fine ...
    early = plan(
        node(
            names,
            [still(*names), at(A=(0, 0), B=(-0.5, 0), C=(0.5, 0))],
            dict.fromkeys(names, (0, 0)),
        )
    )
    early_report = verify(a, early)
    assert pairs(early_report) == set()  # only "nothing separates" is wrong with it
    # ... but the escape goes on until the boxes are apart
    r = verify(a, one_escape(a, vel))
    assert not r.ok
    assert pairs(r) == {frozenset({"B", "C"})}
    assert r.clear_time == pytest.approx(3.5)


def test_a_converging_escape_against_the_base():
    a = asm(box("A", 0, 0, 1, 1), box("B", 3, 0, 4, 1), box("C", 0, 4, 1, 5))
    r = verify(a, one_escape(a, {"B": (-1.0, 0.1), "C": (0.0, 1.0)}))
    assert pairs(r) == {frozenset({"A", "B"})}
    # the same direction started from above A is fine
    path = [still(*a.names), at(A=(0, 0), B=(0, 2), C=(0, 2))]
    p = plan(node(a.names, path, {"A": (0, 0), "B": (-1.0, 0.1), "C": (0.0, 1.0)}))
    assert verify(a, p).ok


def test_parts_that_move_together_are_still_checked_against_each_other():
    a = asm(box("A", 0, 0, 1, 1), box("B", 1, 0, 2, 1), box("C", 3, 0, 4, 1))
    path = [still("A", "B", "C"), at(A=(0, 0), B=(0, 0), C=(-1.5, 0))]
    esc = {"A": (0.0, 0.0), "B": (1.0, 0.0), "C": (1.0, 0.0)}
    child = node(["B", "C"], [at(B=(0, 0), C=(-1.5, 0))], at(B=(0, 0), C=(1, 0)))
    r = verify(a, plan(node(["A", "B", "C"], path, esc, [child])))
    assert pairs(r) == {frozenset({"B", "C"})}
    assert any("step 0->1" in f for f in r.failures)


# --------------------------------------------------------------------------- the tree


def stack() -> Assembly:
    """A base A with B and C stacked on its right: B, C leave together, then come apart."""
    return asm(box("A", 0, 0, 1, 1), box("B", 1, 0, 2, 1), box("C", 1, 1, 2, 2))


ROOT_ESC = {"A": (0.0, 0.0), "B": (1.0, 0.0), "C": (1.0, 0.0)}


def test_a_correct_tree_passes():
    child = node(["B", "C"], [still("B", "C")], at(B=(0, 0), C=(0, 1)))
    r = verify(stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child])))
    assert r.ok, r.failures
    assert [parts for parts, _ in r.clear_times] == [("A", "B", "C"), ("B", "C")]
    assert r.steps_checked == 4


def test_a_child_continues_where_its_parent_ended():
    root_path = [still("A", "B", "C"), at(A=(0, 0), B=(1, 0), C=(1, 0))]
    good = node(["B", "C"], [at(B=(1, 0), C=(1, 0))], at(B=(0, 0), C=(0, 1)))
    assert verify(stack(), plan(node(["A", "B", "C"], root_path, ROOT_ESC, [good]))).ok
    bad = node(["B", "C"], [at(B=(0.5, 0), C=(1, 0))], at(B=(0, 0), C=(0, 1)))
    r = verify(stack(), plan(node(["A", "B", "C"], root_path, ROOT_ESC, [bad])))
    assert not r.ok
    assert len(r.failures) == 1
    assert "does not start where its parent ended" in r.failures[0]
    assert "node (B, C), waypoint 0" in r.failures[0] and "B at" in r.failures[0]


def test_a_child_is_verified_as_if_the_other_groups_were_gone():
    # C goes down through where A was: fine once A is gone, a collision in the root
    child = node(["B", "C"], [still("B", "C")], at(B=(0, 0), C=(-1, -1)))
    r = verify(stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child])))
    assert not r.ok
    assert pairs(r) == {frozenset({"B", "C"})}
    assert all("node (B, C)" in f for f in r.failures)


def test_every_group_needs_a_child_or_a_stuck_entry():
    tree = node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC)
    r = verify(stack(), plan(tree))
    assert not r.ok and "group (B, C) has no child" in r.failures[0]
    assert verify(stack(), plan(tree, stuck=[["C", "B"]])).ok


def test_a_child_must_be_a_group():
    wrong = node(["A", "B"], [still("A", "B")], at(A=(0, 0), B=(1, 0)))
    r = verify(stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [wrong])))
    assert any("is not one of its groups" in f for f in r.failures)
    assert any("group (B, C) has no child" in f for f in r.failures)
    twice = node(["B", "C"], [still("B", "C")], at(B=(0, 0), C=(0, 1)))
    r = verify(
        stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [twice, twice]))
    )
    assert any("two children" in f for f in r.failures)
    outside = node(["B", "X"], [at(B=(0, 0), X=(0, 0))], at(B=(0, 0), X=(0, 1)))
    r = verify(stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [outside])))
    assert any("unknown parts X" in f for f in r.failures)


def test_a_child_outside_its_parent_is_reported():
    a = asm(box("A", 0, 0, 1, 1), box("B", 1, 0, 2, 1), box("C", 1, 1, 2, 2), box("D", 5, 5, 6, 6))
    esc = {"A": (0.0, 0.0), "B": (1.0, 0.0), "C": (1.0, 0.0), "D": (0.0, 5.0)}
    inner = node(["B", "D"], [at(B=(0, 0), D=(0, 0))], at(B=(0, 0), D=(0, 1)))
    child = node(["B", "C"], [still("B", "C")], at(B=(0, 0), C=(0, 1)), [inner])
    r = verify(a, plan(node(["A", "B", "C", "D"], [still("A", "B", "C", "D")], esc, [child])))
    assert any("D are not parts of its parent node (B, C)" in f for f in r.failures)


def test_nodes_without_escape_must_be_stuck():
    a = stack()
    tree = node(["A", "B", "C"], [still("A", "B", "C")])
    r = verify(a, plan(tree, verdict="interlocked"))
    assert not r.ok and "not listed in plan.stuck" in r.failures[0]
    assert verify(a, plan(tree, verdict="interlocked", stuck=[["A", "B", "C"]])).ok
    # a stuck child of a separating root
    child = node(["B", "C"], [still("B", "C")])
    tree = node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child])
    assert verify(a, plan(tree, stuck=[["B", "C"]])).ok
    assert not verify(a, plan(tree)).ok


def test_verdicts_without_a_tree():
    a = stack()
    assert verify(a, plan(None, verdict="interlocked")).ok
    assert verify(a, plan(None, verdict="unknown")).ok
    r = verify(a, plan(None))
    assert not r.ok and "no tree" in r.failures[0]
    # an unknown verdict with a partial tree: what is there is checked
    tree = node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC)
    assert verify(a, plan(tree, verdict="unknown", stuck=[["B", "C"]])).ok
    bad = node(["A", "B", "C"], [still("A", "B", "C")], {**ROOT_ESC, "B": (-1.0, 0.0)})
    assert not verify(a, plan(bad, verdict="unknown", stuck=[["B", "C"]])).ok


def test_an_escape_that_separates_nothing_fails():
    a = stack()
    tree = node(["A", "B", "C"], [still("A", "B", "C")], dict.fromkeys("ABC", (1.0, 0.0)))
    r = verify(a, plan(tree, stuck=[["A", "B", "C"]]))
    assert any("nothing separates" in f for f in r.failures)


# --------------------------------------------------------------------------- structure


@pytest.mark.parametrize(
    ("tree", "message"),
    [
        (node(["A", "B", "X"], [still("A", "B", "X")]), "unknown parts X"),
        (node(["A", "B"], [still("A", "B")], at(A=(0, 0), B=(1, 0))), "missing ['C']"),
        (node(["A", "B", "C", "A"], [still("A", "B", "C")]), "parts listed twice: A"),
        (node(["A", "B", "C"], [still("A", "B")], ROOT_ESC), "waypoint 0 has no vector for C"),
        (node(["A", "B", "C"], [still("A", "B", "C")], still("A", "B")), "escape has no vector"),
        (
            node(["A", "B", "C"], [{**still("A", "B"), "C": (0.0, 0.0, 0.0)}], ROOT_ESC),
            "the vector of C has shape (3,)",
        ),
        (
            node(["A", "B", "C"], [still("A", "B", "C")], {**ROOT_ESC, "B": (math.nan, 0.0)}),
            "the vector of B has a NaN",
        ),
        (
            node(["A", "B", "C"], [still("A", "B", "C")], {**ROOT_ESC, "B": (math.inf, 0.0)}),
            "the vector of B has a NaN or infinite",
        ),
        (
            node(["A", "B", "C"], [{**still("A", "B"), "C": ("x", 1)}], ROOT_ESC),
            "the vector of C is not a vector of numbers",
        ),
        (node(["A", "B", "C"], [], ROOT_ESC), "non-empty sequence of waypoints"),
        (node(["A", "B", "C"], ["nope"], ROOT_ESC), "is not a mapping"),
        (
            node(["A", "B", "C"], [at(A=(0, 0), B=(3, 0), C=(0, 0))], ROOT_ESC),
            "the root must start in the input placement",
        ),
    ],
)
def test_structural_faults_are_failures(tree: PlanNode, message: str):
    r = verify(stack(), plan(tree, stuck=[["B", "C"]]))
    assert not r.ok
    assert any(message in f for f in r.failures), r.failures


def test_unknown_names_in_stuck_are_failures():
    r = verify(stack(), plan(None, verdict="interlocked", stuck=[["A", "Q"]]))
    assert not r.ok  # no tree, but the stuck entry is not of this assembly
    assert any("unknown parts ['Q'] (not parts of assembly 'test')" in f for f in r.failures)
    tree = node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC)
    r = verify(stack(), plan(tree, stuck=[["B", "C"], ["Q"]]))
    assert any("unknown parts ['Q']" in f for f in r.failures)


def test_verdict_and_root_must_agree():
    a = stack()
    tree = node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC)
    r = verify(a, plan(tree, verdict="interlocked", stuck=[["B", "C"]]))
    assert any("interlocked but the root has an escape" in f for f in r.failures)
    stuck_root = node(["A", "B", "C"], [still("A", "B", "C")])
    r = verify(a, plan(stuck_root, stuck=[["A", "B", "C"]]))
    assert any("disassemblable but the root has no escape" in f for f in r.failures)


def test_a_plan_translated_as_a_whole_keeps_its_verdict():
    """Moving the assembly, or adding one offset to every part in the plan, changes nothing."""

    def moved_asm(a: Assembly, c: Vec) -> Assembly:
        out = []
        for p in a.parts:
            (poly,) = p.polygons
            out.append(planar_part(p.name, poly.exterior + c, [h + c for h in poly.holes]))
        return make_assembly(a.name, 2, out)

    def moved_node(n: PlanNode, d: Vec) -> PlanNode:
        path = tuple({k: (v[0] + d[0], v[1] + d[1]) for k, v in w.items()} for w in n.path)
        return PlanNode(n.parts, path, n.escape, tuple(moved_node(c, d) for c in n.children))

    cases = []
    a = pocket()
    for v in [(0.0, 1.0), (0.0, -1.0), (1.0, 0.3)]:
        cases.append((a, one_escape(a, {"B": v})))
    two_step = [still("U", "B"), at(U=(0, 0), B=(0, 2)), at(U=(0, 0), B=(3, 0))]
    cases.append((a, plan(node(["U", "B"], two_step, at(U=(0, 0), B=(1, 0))))))
    child = node(["B", "C"], [still("B", "C")], at(B=(0, 0), C=(-1, -1)))
    cases.append((stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child]))))
    child = node(["B", "C"], [still("B", "C")], at(B=(0, 0), C=(0, 1)))
    cases.append((stack(), plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child]))))
    verdicts = set()
    for a, p in cases:
        base = verify(a, p)
        verdicts.add(base.ok)
        for c in [(123.25, -47.5), (-1e3, 1e3 / 3)]:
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
def disjoint_boxes(draw: st.DrawFn) -> list[tuple[float, float, float, float]]:
    n = draw(st.integers(2, 8))
    unit = draw(st.sampled_from([1.0, 0.1, 7.3]))
    out: list[tuple[int, int, int, int]] = []
    for _ in range(n):
        x0, y0 = draw(st.integers(0, 20)), draw(st.integers(0, 20))
        b = (x0, y0, x0 + draw(st.integers(1, 6)), y0 + draw(st.integers(1, 6)))
        if all(b[2] <= o[0] or o[2] <= b[0] or b[3] <= o[1] or o[3] <= b[1] for o in out):
            out.append(b)
    assume(len(out) >= 2)
    return [(x0 * unit, y0 * unit, x1 * unit, y1 * unit) for x0, y0, x1, y1 in out]


@given(disjoint_boxes(), st.sampled_from([0.01, 1.0, 37.0]))
def test_boxes_escaping_radially_from_the_centre_always_verify(boxes, speed):
    a = asm(*(box(f"P{i}", *b) for i, b in enumerate(boxes)))
    centre = a.bounds.mean(axis=0)
    vel = {}
    for i, (x0, y0, x1, y1) in enumerate(boxes):
        c = (np.array([x0 + x1, y0 + y1]) / 2 - centre) * speed
        vel[f"P{i}"] = (float(c[0]), float(c[1]))
    p = one_escape(a, vel)
    r = verify(a, p)
    # every group of several parts (boxes with one centre: impossible here) would need a child
    assert r.ok, r.failures


# --------------------------------------------------------------------------- speed


def sawtooth_strips(k: int, teeth: int) -> Assembly:
    """``k`` strips side by side whose shared edges are zigzags (``2 * teeth + 2`` triangles)."""
    ys = np.arange(teeth + 1) / teeth * 4.0
    dx = 0.2 * (np.arange(teeth + 1) % 2)
    parts = []
    for i in range(k):
        left = np.column_stack([i + dx, ys])
        right = np.column_stack([i + 1 + dx, ys])[::-1]
        parts.append(planar_part(f"S{i}", np.vstack([left, right])))
    return make_assembly("strips", 2, parts)


def test_twenty_parts_of_fifty_triangles_verify_quickly():
    a = sawtooth_strips(20, 25)
    assert all(len(part_triangles(p)) == 50 for p in a.parts)
    # spreading along x: each strip slides out of its neighbour's teeth
    p = one_escape(a, {f"S{i}": (float(i), 0.0) for i in range(20)})
    verify(a, p)  # warm up shapely
    t0 = time.perf_counter()
    r = verify(a, p)
    elapsed = time.perf_counter() - t0
    assert r.ok, r.failures
    assert elapsed < 2.0  # about 0.02 s measured; generous for slow CI machines
    # spreading along y is blocked by the teeth of every neighbour
    r = verify(a, one_escape(a, {f"S{i}": (0.0, float(i)) for i in range(20)}))
    assert pairs(r) == {frozenset({f"S{i}", f"S{i + 1}"}) for i in range(19)}


def test_a_plan_read_back_from_json_verifies_the_same():
    child = node(["B", "C"], [still("B", "C")], at(B=(0, 0), C=(0, 1)))
    p = plan(node(["A", "B", "C"], [still("A", "B", "C")], ROOT_ESC, [child]))
    again = Plan.from_dict(p.to_dict())
    assert verify(stack(), again) == verify(stack(), p)


def test_3d_plans_are_verified_too():
    cube = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
    a = make_assembly(
        "cubes", 3, [Part("A", 3, (cube,)), Part("B", 3, (cube + np.array([1.0, 0.0, 0.0]),))]
    )
    tree = PlanNode(
        ("A", "B"), ({"A": (0, 0, 0), "B": (0, 0, 0)},), {"A": (0, 0, 0), "B": (1, 0, 0)}
    )
    r = verify(a, Plan("disassemblable", tree))
    assert r.ok, r.failures  # 3D plans are verified now (tests/test_verify3d.py)
    assert verify(a, Plan("interlocked", None)).ok


def test_nearly_coincident_edges_do_not_fool_the_area_check():
    """A part sliding out along an edge it shares with another (a planner's plan, moved by
    -2.00001): GEOS intersected a swept hull whose edge lay two ulps from a triangle's and
    returned the whole triangle; the separating-axis depth caps every area it returns."""
    p0 = [(-2.00001, 6.285738125), (-0.686125672, 5.911443186), (7.99999, 8.175350497),
          (7.99999, 10.0), (-2.00001, 10.0)]  # fmt: skip
    p1 = [(-2.00001, 0.0), (5.582074991000001, 0.0), (-0.686125672, 5.911443186),
          (-2.00001, 6.285738125)]  # fmt: skip
    p2 = [(-0.686125672, 5.911443186), (5.582074991000001, 0.0), (7.99999, 0.0),
          (7.99999, 8.175350497)]  # fmt: skip
    a = asm(planar_part("P0", p0), planar_part("P1", p1), planar_part("P2", p2))
    v1, v2 = (
        np.array([1.0, -0.2848766295658263]),
        np.array([0.5468116070341106, 0.1425183409535629]),
    )
    r = verify(a, one_escape(a, {"P1": tuple(v1), "P2": tuple(v2)}))
    assert r.ok, r.failures
    # turned a hundredth of a radian into P2 (whose inner normal along the edge is n), it fails
    n = np.array([5.911443186, 5.582074991000001 + 0.686125672])
    into = v1 + 0.01 * n / np.linalg.norm(n)
    r = verify(a, one_escape(a, {"P1": tuple(into), "P2": tuple(v2)}))
    assert frozenset({"P1", "P2"}) in pairs(r), r.failures
