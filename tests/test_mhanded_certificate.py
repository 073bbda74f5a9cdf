"""Certificates of the m-handed planner (kind ``bounded_cells``) and their independent check.

An ``interlocked`` or ``partial`` answer of the one-shot planner carries its search tree; the
verifier rebuilds the pairs' cones from the geometry and re-checks every branch (all
alternatives of a disjunctive pair) and every leaf (Stiemke multipliers and full rank).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from assemblyplan.api import load, plan
from assemblyplan.budget import Budget
from assemblyplan.checker import verify
from assemblyplan.checker.mhanded_certificate import check_bounded_cells
from assemblyplan.constraints.mhanded import compile_mhanded
from assemblyplan.lp.highs import default_backend
from assemblyplan.planners import mhanded as mh
from assemblyplan.planners.mhanded import plan_mhanded, stiemke_multipliers
from assemblyplan.plans import Plan
from assemblyplan.problem import Assembly, make_assembly, planar_part, spatial_part
from assemblyplan.tolerance import Tolerance

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
INTERLOCKED = ["ring-interlocked", "fig9b-blocked", "l-pocket-two-moves", "maze-three-turns"]


def branchy() -> Assembly:
    """Interlocked, but only the search over a disjunction shows it (the convex cell is not).

    The base F holds a diamond X in a diagonal slot (X may only slide up-left) and a block Y in
    a horizontal slot (Y may only slide right). X sliding up-left runs into Y, Y sliding right
    runs into X's top corner; X and Y are separated, so their pair is the disjunction of two
    half-planes, and both cells of it are bounded.
    """
    F = [
        (-1, 0), (0, -1), (1, 0), (0.6, 0.4), (0.8, 0.6), (1.2, 0.2), (1.2, -1.6), (-3.5, -1.6),
        (-3.5, 1.9), (-3.0, 1.9), (-3.0, 1.8), (-3.2, 1.8), (-3.2, 0.8), (-2.8, 0.8),
        (-2.8, 0.5), (-1.2, -0.2),
    ]  # fmt: skip
    X = [(0, 1), (-1, 0), (0, -1), (1, 0)]
    Y = [(-3.2, 0.8), (-2.2, 0.8), (-2.2, 1.8), (-3.2, 1.8)]
    return make_assembly(
        "branchy", 2, [planar_part("F", F), planar_part("X", X), planar_part("Y", Y)]
    )


def group_of(p: Plan, parts: tuple[str, ...] | None = None) -> dict[str, Any]:
    assert p.certificate is not None and p.certificate["kind"] == "bounded_cells"
    groups = p.certificate["groups"]
    if parts is None:
        assert len(groups) == 1
        return dict(groups[0])
    return dict(next(g for g in groups if set(g["parts"]) == set(parts)))


def with_group(p: Plan, group: dict[str, Any]) -> Plan:
    return Plan(
        p.verdict,
        p.tree,
        p.verified,
        p.stuck,
        p.stats,
        p.extra,
        p.reason,
        {"kind": "bounded_cells", "groups": [group]},
        p.assembly,
    )


def leaves(node: dict[str, Any]) -> list[dict[str, Any]]:
    if "leaf" in node:
        return [node]
    return [leaf for child in node["children"] for leaf in leaves(child)]


# --------------------------------------------------------------------------- the planner's


@pytest.mark.parametrize("name", INTERLOCKED)
def test_interlocked_examples_are_certified(name: str):
    asm = load(str(EXAMPLES / f"{name}.json"))
    p = plan(asm, "mhanded")
    assert p.verdict == "interlocked"
    group = group_of(p)
    assert group["parts"] == list(asm.names) and group["base"] == asm.base
    assert "leaf" in group["tree"]  # the convex cell decides these
    report = verify(asm, p)
    assert report.ok, report.failures
    assert report.certified is True
    assert report.claims == (
        f"interlocked claim for ({', '.join(asm.names)}) re-checked by its certificate",
    )
    # the plan file's round trip keeps the proof
    again = Plan.from_dict(json.loads(json.dumps(p.to_dict())))
    assert verify(asm, again).certified is True


def test_partial_frame_l_bar_certifies_its_stuck_group():
    asm = load(str(EXAMPLES / "frame-l-bar.json"))
    p = plan(asm, "mhanded")
    assert p.verdict == "partial"
    assert [set(s) for s in p.stuck] == [{"frame", "bar"}]
    group_of(p, ("frame", "bar"))
    report = verify(asm, p)
    assert report.ok, report.failures
    assert report.certified is True
    assert report.claims == ("interlocked claim for (frame, bar) re-checked by its certificate",)


@pytest.mark.parametrize(
    "options",
    [{}, {"search": "dnf"}, {"heuristic": False}, {"search": "dnf", "heuristic": False}],
)
def test_a_search_tree_with_a_branching_is_certified(options: dict[str, Any]):
    asm = branchy()
    p = plan(asm, "mhanded", **options)
    assert p.verdict == "interlocked"
    assert p.extra["decided_by"].endswith("search exhausted")
    tree = group_of(p)["tree"]
    assert tree["branch"] == ["X", "Y"] and len(tree["children"]) == 2
    assert all("leaf" in child for child in tree["children"])
    report = verify(asm, p)
    assert report.ok, report.failures
    assert report.certified is True


def test_the_paper_normal_form_gives_a_full_tree():
    """Without the convex cell first, the DNF walk is written as a branching on every pair."""
    system = compile_mhanded(branchy())
    r = plan_mhanded(system, heuristic=False, search="dnf", convex_first=False)
    assert r.verdict == "interlocked" and r.certificate is not None
    assert check_bounded_cells(branchy(), r.certificate) == []
    # two blocked pegs in one hole: the convex cell is bounded, the DNF still branches
    ring = planar_part("ring", [[0, 0], [5, 0], [5, 3], [0, 3]], [[[1, 1], [4, 1], [4, 2], [1, 2]]])
    pegs = [planar_part("p", [[1, 1], [2, 1], [2, 2], [1, 2]])]
    pegs.append(planar_part("q", [[3, 1], [4, 1], [4, 2], [3, 2]]))
    asm = make_assembly("pegs", 2, [ring, *pegs])
    r = plan_mhanded(compile_mhanded(asm), heuristic=False, search="dnf", convex_first=False)
    assert r.verdict == "interlocked" and r.certificate is not None
    assert r.certificate["tree"]["branch"] == ["p", "q"]
    assert check_bounded_cells(asm, r.certificate) == []


def test_no_certificate_for_motions_or_unknown_answers():
    system = compile_mhanded(load(str(EXAMPLES / "stack-3.json")))
    assert plan_mhanded(system).certificate is None
    r = plan_mhanded(compile_mhanded(branchy()), budget=Budget(cells=2))
    assert r.verdict == "unknown" and r.certificate is None
    r = plan_mhanded(compile_mhanded(branchy()), certify=False)
    assert r.verdict == "interlocked" and r.certificate is None


def test_a_tree_too_large_gives_no_certificate(monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setattr(mh, "MAX_CERTIFICATE_NODES", 2)
    asm = branchy()
    r = plan_mhanded(compile_mhanded(asm))
    assert r.verdict == "interlocked" and r.certificate is None
    assert r.stats["certificate"].startswith("too large")
    p = plan(asm, "mhanded")
    assert p.verdict == "interlocked" and p.certificate is None
    report = verify(asm, p)
    assert report.ok and report.certified is False
    # the DNF walk knows its size in advance
    r = plan_mhanded(compile_mhanded(asm), search="dnf", heuristic=False)
    assert r.verdict == "interlocked" and r.certificate is None


def test_multipliers_from_the_extra_lp_when_the_test_gives_none(monkeypatch: pytest.MonkeyPatch):
    """Without the unboundedness test's own multipliers, one LP finds checked ones."""
    test = mh._Tester.test

    def forgetful(self: Any, A: Any, E: Any) -> Any:
        out = test(self, A, E)
        self.bounded = None
        return out

    monkeypatch.setattr(mh._Tester, "test", forgetful)
    for asm in (branchy(), load(str(EXAMPLES / "fig9b-blocked.json"))):
        r = plan_mhanded(compile_mhanded(asm))
        assert r.verdict == "interlocked" and r.certificate is not None
        assert check_bounded_cells(asm, r.certificate) == []


def test_stiemke_multipliers_refuse_an_unbounded_cell():
    be, tol = default_backend(), Tolerance()
    A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]])
    z, w = stiemke_multipliers(A, np.zeros((0, 2)), tol, be)
    assert float(z.max()) == 1.0 and float(z.min()) >= tol.positive and len(w) == 0
    assert stiemke_multipliers(A[:2], np.zeros((0, 2)), tol, be) is None  # a quadrant
    E = np.array([[1.0, 0.0]])
    assert stiemke_multipliers(np.zeros((0, 2)), E, tol, be) is None  # a line
    z, w = stiemke_multipliers(np.zeros((0, 2)), np.eye(2), tol, be)
    assert len(z) == 0 and not w.any()


def test_a_single_part_has_nothing_to_prove():
    """The front door answers a single part "disassemblable" with nothing to do; the one-shot
    planner itself, asked directly, proves it has no motion with a trivial leaf."""
    from assemblyplan.constraints.mhanded import compile_mhanded
    from assemblyplan.planners.mhanded import plan_mhanded

    asm = make_assembly("one", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]])])
    p = plan(asm, "mhanded")
    assert p.verdict == "disassemblable" and p.certificate is None and verify(asm, p).ok
    r = plan_mhanded(compile_mhanded(asm))
    assert r.verdict == "interlocked"
    assert r.certificate is not None
    assert r.certificate["tree"] == {"leaf": {"multipliers": [], "eq_multipliers": []}}


# --------------------------------------------------------------------------- forgeries


@pytest.fixture(scope="module")
def branchy_plan() -> tuple[Assembly, Plan]:
    asm = branchy()
    return asm, plan(asm, "mhanded")


def _forged(asm: Assembly, p: Plan, group: dict[str, Any]) -> tuple[str, ...]:
    report = verify(asm, with_group(p, group))
    assert not report.ok and report.certified is False
    assert report.claims == (
        f"interlocked claim for ({', '.join(asm.names)}) not re-checked: its certificate does "
        "not hold",
    )
    return report.failures


def test_a_changed_multiplier_fails(branchy_plan: tuple[Assembly, Plan]):
    asm, p = branchy_plan
    group = copy.deepcopy(group_of(p))
    z = group["tree"]["children"][1]["leaf"]["multipliers"]
    z[2] *= 1.5
    failures = _forged(asm, p, group)
    assert len(failures) == 1
    assert failures[0].startswith(
        "certificate for (F, X, Y): leaf 1: multipliers do not cancel (residual "
    )
    group = copy.deepcopy(group_of(p))
    group["tree"]["children"][0]["leaf"]["multipliers"][0] = -0.25
    (failure,) = _forged(asm, p, group)
    assert "leaf 0: multiplier 0 is not positive" in failure


def test_a_branch_missing_an_alternative_fails(branchy_plan: tuple[Assembly, Plan]):
    asm, p = branchy_plan
    group = copy.deepcopy(group_of(p))
    del group["tree"]["children"][1]
    assert _forged(asm, p, group) == (
        "certificate for (F, X, Y): branch on (X, Y) lists 1 of 2 alternatives",
    )


def test_a_dropped_leaf_fails(branchy_plan: tuple[Assembly, Plan]):
    asm, p = branchy_plan
    # a leaf emptied out
    group = copy.deepcopy(group_of(p))
    group["tree"]["children"][0] = {}
    assert _forged(asm, p, group) == (
        "certificate for (F, X, Y): (X, Y) alternative 0: a node must be an object with either "
        "'leaf' or 'branch'",
    )
    # the branching dropped, one leaf's multipliers claimed for the (unbounded) convex cell
    group = copy.deepcopy(group_of(p))
    leaf = group["tree"]["children"][0]
    group["tree"] = {"leaf": {"multipliers": leaf["leaf"]["multipliers"][:6]}}
    (failure,) = _forged(asm, p, group)
    assert failure.startswith("certificate for (F, X, Y): leaf 0: multipliers do not cancel")


def test_a_leaf_whose_rows_leave_a_line_fails():
    sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]  # noqa: E731
    asm = make_assembly("row", 2, [planar_part("A", sq(0)), planar_part("B", sq(1))])
    group = {"kind": "bounded_cells", "parts": ["A", "B"], "base": "A"}
    leaf = {"leaf": {"multipliers": [1.0], "eq_multipliers": []}}
    assert check_bounded_cells(asm, {**group, "tree": leaf}) == [
        "leaf 0: 1 rows cannot fix 2 velocity components: the cell is not bounded"
    ]
    # the ring with a square hole, its (blocked) pair's two equalities without the first
    ring = planar_part("ring", [[0, 0], [3, 0], [3, 3], [0, 3]], [[[1, 1], [2, 1], [2, 2], [1, 2]]])
    asm = make_assembly("ring", 2, [ring, planar_part("peg", [[1, 1], [2, 1], [2, 2], [1, 2]])])
    group = {"kind": "bounded_cells", "parts": ["peg", "ring"], "base": "peg"}
    leaf = {"leaf": {"multipliers": [], "eq_multipliers": [0.0, 0.0]}}
    assert check_bounded_cells(asm, {**group, "tree": leaf}) == []


def test_a_branch_on_a_convex_pair_fails(branchy_plan: tuple[Assembly, Plan]):
    asm, p = branchy_plan
    group = copy.deepcopy(group_of(p))
    group["tree"] = {"branch": ["Y", "F"], "children": [group["tree"]]}
    assert _forged(asm, p, group) == (
        "certificate for (F, X, Y): branch on (F, Y): the pair is not disjunctive (1 alternative)",
    )


def test_a_forged_fig9b_certificate_fails():
    asm = load(str(EXAMPLES / "fig9b-blocked.json"))
    p = plan(asm, "mhanded")
    group = copy.deepcopy(group_of(p))
    z = group["tree"]["leaf"]["multipliers"]
    z[len(z) // 2] += 0.5
    (failure,) = _forged(asm, p, group)
    assert "leaf 0: multipliers do not cancel" in failure
    # the base moved to another part: the same multipliers are for other rows
    group = copy.deepcopy(group_of(p))
    group["base"] = "lid"
    assert _forged(asm, p, group)


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"kind": "closed"}, "certificate: kind must be 'bounded_cells'"),
        ({"parts": "F"}, "certificate: parts must be a non-empty list of part names"),
        ({"parts": ["F", "Z"]}, "certificate: parts ['Z'] are not in the assembly"),
        ({"parts": ["F", "F"]}, "certificate: parts are listed twice"),
        ({"base": "Z"}, "certificate: base 'Z' is not one of its parts"),
        ({"tree": None}, "the root: a node must be an object with either 'leaf' or 'branch'"),
        (
            {"tree": {"branch": ["X", "Q"], "children": []}},
            "the root: a branch must name two different parts of the certificate",
        ),
        (
            {"tree": {"branch": ["X", "Y"], "children": "no"}},
            "branch on (X, Y): children must be a list",
        ),
        (
            {"tree": {"leaf": {"multipliers": ["1"]}}},
            "leaf 0: multipliers must be lists of finite numbers",
        ),
        (
            {"tree": {"leaf": {"multipliers": [float("nan")] * 6}}},
            "leaf 0: multipliers must be lists of finite numbers",
        ),
    ],
)
def test_malformed_entries_fail_with_a_message(
    branchy_plan: tuple[Assembly, Plan], change: dict[str, Any], expected: str
):
    asm, p = branchy_plan
    group = {**group_of(p), **change}
    assert check_bounded_cells(asm, group) == [expected]


def test_a_spatial_leaf_without_multipliers_is_refused():
    """Spatial assemblies have bounded-cell certificates too (paper §4.2.2); an empty leaf
    proves nothing."""
    asm = make_assembly(
        "cubes",
        3,
        [
            spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]),
            spatial_part("B", boxes=[[1, 0, 0, 2, 1, 1]]),
        ],
    )
    group = {"kind": "bounded_cells", "parts": ["A", "B"], "base": "A", "tree": {"leaf": {}}}
    problems = check_bounded_cells(asm, group)
    assert len(problems) == 1 and problems[0].startswith("leaf 0: 0 multipliers"), problems


def test_the_check_does_not_depend_on_scale_or_placement():
    """The cones are rebuilt in normalised coordinates: a moved and scaled copy still checks."""
    asm = branchy()
    cert = plan_mhanded(compile_mhanded(asm)).certificate
    assert cert is not None
    parts = [
        planar_part(p.name, [[1000 * x + 7, 1000 * y - 3] for x, y in p.polygons[0].exterior])
        for p in asm.parts
    ]
    big = make_assembly("big", 2, parts)
    assert check_bounded_cells(big, cert) == []


def test_rows_of_deficient_rank_fail():
    from assemblyplan.checker.mhanded_certificate import _leaf_fault

    A = np.array([[1.0, 0.0], [-1.0, 0.0]])  # a strip: the line x = 0 is left
    evidence = {"multipliers": [1.0, 1.0]}
    assert _leaf_fault(A, np.zeros((0, 2)), evidence, 2, Tolerance()) == (
        "the rows do not have full rank 2: the cell holds a line"
    )
    A = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    assert _leaf_fault(A, np.zeros((0, 2)), {"multipliers": [1.0] * 4}, 2, Tolerance()) is None


@pytest.mark.parametrize("search", ["backtrack", "dnf"])
def test_a_tree_too_deep_gives_no_certificate(monkeypatch: pytest.MonkeyPatch, search: str):
    monkeypatch.setattr(mh, "MAX_CERTIFICATE_DEPTH", 0)
    r = plan_mhanded(compile_mhanded(branchy()), search=search, heuristic=False)
    assert r.verdict == "interlocked" and r.certificate is None
    assert r.stats["certificate"].startswith("too deep")
