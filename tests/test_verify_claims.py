"""The verifier's membership checks and negative claims (``docs/formats.md``, "Plan files").

A plan belongs to one assembly (its fingerprint, its part names); the verdicts ``interlocked``
and ``partial`` claim that some parts cannot be separated, which only a certificate re-checks.
"""

from __future__ import annotations

import json
import sys
import types
from collections.abc import Mapping
from typing import Any

import numpy as np
import pytest

from assemblyplan.checker import VerifyReport, fingerprint, verify
from assemblyplan.io.assembly_json import dump_json, loads_json
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part, spatial_part
from assemblyplan.tolerance import Tolerance

Vec = tuple[float, ...]


def square(name: str, x0: float, y0: float, size: float = 1.0) -> Part:
    x1, y1 = x0 + size, y0 + size
    return planar_part(name, [[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def row(name: str = "row", names: str = "ABC", width: float = 1.0) -> Assembly:
    """Squares side by side along x."""
    return make_assembly(name, 2, [square(n, i * width, 0.0, width) for i, n in enumerate(names)])


def still(names: tuple[str, ...], dim: int = 2) -> dict[str, Vec]:
    return dict.fromkeys(names, (0.0,) * dim)


def record(a: Assembly) -> dict[str, Any]:
    return {"name": a.name, "parts": list(a.names), "fingerprint": fingerprint(a)}


def peel(a: Assembly) -> Plan:
    """Every part but the first leaves upwards, one group each (a complete disassembly)."""
    first, *rest = a.names
    escape = {first: (0.0, 0.0), **{n: (0.0, float(i + 1)) for i, n in enumerate(rest)}}
    tree = PlanNode(a.names, (still(a.names),), escape)
    return Plan("disassemblable", tree, assembly=record(a))


# the root (A, B, C) lets A leave to the left; (B, C) stays together and is claimed stuck
ROOT_ESC = {"A": (-1.0, 0.0), "B": (0.0, 0.0), "C": (0.0, 0.0)}


def partial_plan(**kw: Any) -> Plan:
    names = ("A", "B", "C")
    tree = PlanNode(names, (still(names),), ROOT_ESC)
    return Plan("partial", tree, stuck=(("B", "C"),), **kw)


def interlocked_plan(a: Assembly, **kw: Any) -> Plan:
    tree = PlanNode(a.names, (still(a.names, a.dimension),))
    return Plan("interlocked", tree, stuck=(a.names,), **kw)


# --------------------------------------------------------------------------- membership


def test_a_plan_checks_out_against_its_own_assembly():
    a = row()
    r = verify(a, peel(a))
    assert r.ok, r.failures
    assert r.certified is None and r.claims == ()
    assert r.summary() == f"the plan holds ({r.steps_checked} steps checked)"
    assert str(r) == r.summary()


def test_a_plan_of_another_assembly_fails_by_fingerprint():
    mine, other = row("mine"), row("other", width=2.0)  # same names, other geometry
    r = verify(other, peel(mine))
    assert not r.ok
    message = r.failures[0]
    assert message.startswith("the plan was made for another assembly (fingerprint ")
    assert "differs" in message and "'mine'" in message and "'other'" in message
    # the same geometry under another name is the same assembly
    assert verify(row("copy"), peel(mine)).ok


def test_a_plan_record_without_fingerprint_fails():
    a = row()
    plan = Plan("disassemblable", peel(a).tree, assembly={"name": "row", "parts": ["A", "B", "C"]})
    r = verify(a, plan)
    assert not r.ok and "has no fingerprint" in r.failures[0]


def test_a_renamed_part_fails():
    a = row()
    renamed = make_assembly("row", 2, [square("A", 0, 0), square("X", 1, 0), square("C", 2, 0)])
    r = verify(renamed, peel(a))
    assert not r.ok
    assert any("fingerprint" in f for f in r.failures)
    assert any("unknown parts B (not parts of assembly 'row')" in f for f in r.failures)
    assert any("missing ['X']" in f for f in r.failures)
    # without the record, the tree's part names alone give it away
    bare = Plan("disassemblable", peel(a).tree)
    r = verify(renamed, bare)
    assert not r.ok and any("unknown parts B" in f for f in r.failures)


def test_stuck_entries_of_another_assembly_fail_even_without_a_tree():
    r = verify(row(), Plan("interlocked", None, stuck=(("A", "Q"),)))
    assert not r.ok
    assert any("names unknown parts ['Q'] (not parts of assembly 'row')" in f for f in r.failures)


# --------------------------------------------------------------------------- fingerprint


def test_fingerprint_survives_a_json_round_trip():
    a = make_assembly(
        "ring",
        2,
        [
            planar_part(
                "R",
                [[0, 0], [3.1, 0], [3.1, 3.3], [0, 3.3]],
                holes=[[[1, 1], [2.1, 1], [2.1, 2.2], [1, 2.2]]],
            ),
            square("P", 1.1, 1.1, 0.7),
        ],
    )
    text = json.dumps(dump_json(a))
    back = loads_json(text)
    fp = fingerprint(a)
    assert fp.startswith("sha256:") and len(fp) == len("sha256:") + 64
    assert fingerprint(back) == fp
    assert fingerprint(loads_json(json.dumps(json.loads(text)))) == fp


def test_fingerprint_ignores_float_noise_and_names_but_sees_a_moved_vertex():
    def two(x: float, name: str = "two") -> Assembly:
        return make_assembly(
            name, 2, [square("A", 0, 0), planar_part("B", [[1, 0], [x, 0], [x, 1], [1, 1]])]
        )

    fp = fingerprint(two(2.0))
    assert fingerprint(two(2.0, "renamed")) == fp
    assert fingerprint(two(np.nextafter(2.0, 3.0))) == fp  # one ulp is noise
    assert fingerprint(two(2.0 + 2.0**-20)) != fp  # a moved vertex is not
    # the part order and the base are part of it
    a = make_assembly("ab", 2, [square("A", 0, 0), square("B", 1, 0)])
    assert fingerprint(make_assembly("ab", 2, [square("B", 1, 0), square("A", 0, 0)])) != (
        fingerprint(a)
    )
    assert fingerprint(make_assembly("ab", 2, list(a.parts), base="B")) != fingerprint(a)


def test_fingerprint_of_spatial_assemblies():
    def cubes(z: float) -> Assembly:
        return make_assembly(
            "cubes",
            3,
            [
                spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]),
                spatial_part("B", boxes=[[1, 0, 0, 2, 1, z]]),
            ],
        )

    a = cubes(1.0)
    assert fingerprint(loads_json(json.dumps(dump_json(a)))) == fingerprint(a)
    assert fingerprint(cubes(1.5)) != fingerprint(a)


# --------------------------------------------------------------------------- claims


def test_interlocked_without_certificate_is_ok_but_not_certified():
    a = row()
    r = verify(a, interlocked_plan(a))
    assert r.ok, r.failures
    assert r.certified is False
    assert r.claims == (
        "interlocked claim for (A, B, C) not re-checked: the planner gives no certificate",
    )
    assert "not re-checked" in r.summary() and r.summary().startswith("the plan holds")
    # without a tree the whole assembly is still claimed
    r = verify(a, Plan("interlocked", None))
    assert r.ok and r.certified is False and len(r.claims) == 1


def test_an_unknown_certificate_kind_fails():
    a = row()
    r = verify(a, interlocked_plan(a, certificate={"kind": "magic", "groups": []}))
    assert not r.ok
    known = "closed_moves, bounded_cells"
    assert f"certificate kind 'magic' is not known (known: {known})" in r.failures
    assert r.certified is False
    assert r.claims == (
        "interlocked claim for (A, B, C) not re-checked: certificate kind 'magic' is not known",
    )


def test_partial_needs_a_root_escape_and_a_proved_stuck_group():
    names = ("A", "B", "C")
    stuck_root = PlanNode(names, (still(names),))
    r = verify(row(), Plan("partial", stuck_root, stuck=(names,)))
    assert not r.ok
    assert any("the verdict is partial but the root has no escape" in f for f in r.failures)
    r = verify(row(), Plan("partial", None, stuck=(("B", "C"),)))
    assert not r.ok and any("partial but the plan has no tree" in f for f in r.failures)
    # a root escape, but the stuck group is only undecided: no proof of anything
    r = verify(row(), partial_plan(extra={"undecided": [["C", "B"]]}))
    assert not r.ok and any("no stuck group is proved" in f for f in r.failures)
    assert r.claims == () and r.certified is False
    # both: a sound partial plan, its claim not re-checked
    r = verify(row(), partial_plan())
    assert r.ok, r.failures
    assert r.claims == (
        "interlocked claim for (B, C) not re-checked: the planner gives no certificate",
    )
    assert r.certified is False


def test_interlocked_needs_no_root_escape():
    r = verify(row(), Plan("interlocked", partial_plan().tree, stuck=(("B", "C"),)))
    assert not r.ok and any("interlocked but the root has an escape" in f for f in r.failures)


def test_unknown_and_disassemblable_plans_make_no_claim():
    unknown = Plan("unknown", partial_plan().tree, stuck=(("B", "C"),), reason="time_limit")
    r = verify(row(), unknown)
    assert r.ok and r.claims == () and r.certified is None
    # a disassemblable plan's stuck groups are not claims either (only not taken apart)
    tree = partial_plan().tree
    r = verify(row(), Plan("disassemblable", tree, stuck=(("B", "C"),)))
    assert r.ok and r.claims == () and r.certified is None


@pytest.fixture
def fake_checker(monkeypatch: pytest.MonkeyPatch) -> list[Mapping[str, Any]]:
    """A stand-in ``closed_moves`` checker: a group holds unless it carries ``"bad"``."""
    seen: list[Mapping[str, Any]] = []

    def check_closed_moves(
        assembly: Assembly, group: Mapping[str, Any], tol: Tolerance, deadline: Any = None
    ) -> list[str]:
        seen.append(group)
        return ["configuration 0: parts (C) escape along +y"] if group.get("bad") else []

    module = types.ModuleType("assemblyplan.checker.moves_certificate")
    module.check_closed_moves = check_closed_moves  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "assemblyplan.checker.moves_certificate", module)
    return seen


def test_a_certificate_that_holds_certifies_the_claim(fake_checker: list[Mapping[str, Any]]):
    cert = {"kind": "closed_moves", "groups": [{"parts": ["C", "B"]}]}
    r = verify(row(), partial_plan(certificate=cert))
    assert r.ok, r.failures
    assert r.certified is True
    assert r.claims == ("interlocked claim for (B, C) re-checked by its certificate",)
    assert r.summary().endswith("; interlocked claim for (B, C) re-checked by its certificate")
    assert fake_checker == [{"parts": ["C", "B"], "kind": "closed_moves"}]


def test_a_certificate_that_fails_fails_the_plan(fake_checker: list[Mapping[str, Any]]):
    cert = {"kind": "closed_moves", "groups": [{"parts": ["B", "C"], "bad": True}]}
    r = verify(row(), partial_plan(certificate=cert))
    assert not r.ok and r.certified is False
    assert r.failures == ("certificate for (B, C): configuration 0: parts (C) escape along +y",)
    assert r.claims == (
        "interlocked claim for (B, C) not re-checked: its certificate does not hold",
    )
    assert r.summary().startswith("the plan fails (1 fault; the first: certificate for (B, C)")


def test_a_claim_without_its_certificate_group_is_not_certified(
    fake_checker: list[Mapping[str, Any]],
):
    a = row()
    cert = {"kind": "closed_moves", "groups": [{"parts": ["B", "C"]}]}
    r = verify(a, interlocked_plan(a, certificate=cert))
    assert r.ok and r.certified is False
    assert r.claims == (
        "interlocked claim for (A, B, C) not re-checked: the certificate has no group of these "
        "parts",
    )


def test_malformed_certificate_groups_fail(fake_checker: list[Mapping[str, Any]]):
    groups = [
        "nope",
        {"parts": []},
        {"parts": ["B", "Q"]},
        {"parts": ["B", "B"]},
        {"parts": ["B", "C"], "kind": "other"},
    ]
    r = verify(row(), partial_plan(certificate={"kind": "closed_moves", "groups": groups}))
    assert not r.ok and r.certified is False
    assert len(r.failures) == len(groups)
    assert "names unknown parts ['Q'] (not in assembly 'row')" in r.failures[2]
    assert fake_checker == []
    r = verify(row(), partial_plan(certificate={"kind": "closed_moves", "groups": "x"}))
    assert r.failures == ("certificate.groups must be a list of groups",)


def test_a_closed_moves_certificate_is_rechecked():
    """The real checker on a peg shut inside a hollow cube: the start alone is closed."""
    shell = [
        [0, 0, 0, 3, 3, 1],
        [0, 0, 2, 3, 3, 3],
        [0, 0, 1, 3, 1, 2],
        [0, 2, 1, 3, 3, 2],
        [0, 1, 1, 1, 2, 2],
        [2, 1, 1, 3, 2, 2],
    ]
    a = make_assembly(
        "shut",
        3,
        [spatial_part("shell", boxes=shell), spatial_part("peg", boxes=[[1, 1, 1, 2, 2, 2]])],
    )
    group = {
        "kind": "closed_moves",
        "parts": ["shell", "peg"],
        "base": "shell",
        "step": 1,
        "configurations": [[[0, 0, 0], [0, 0, 0]]],
    }
    r = verify(a, interlocked_plan(a, certificate={"kind": "closed_moves", "groups": [group]}))
    assert r.ok, r.failures
    assert r.certified is True
    assert r.claims == ("interlocked claim for (shell, peg) re-checked by its certificate",)
    # the same set does not prove a peg in an open ring (it leaves upwards)
    ring = make_assembly(
        "ring",
        3,
        [
            spatial_part("shell", boxes=[b for b in shell if b[2] == 1]),
            spatial_part("peg", boxes=[[1, 1, 1, 2, 2, 2]]),
        ],
    )
    r = verify(
        ring, interlocked_plan(ring, certificate={"kind": "closed_moves", "groups": [group]})
    )
    assert not r.ok and r.certified is False
    assert all(f.startswith("certificate for (shell, peg): ") for f in r.failures)


def test_reports_compare_and_default():
    r = VerifyReport(True, ())
    assert r.claims == () and r.certified is None
    assert r.summary() == "the plan holds (0 steps checked)"


def test_a_certificate_not_rechecked_in_time_is_reported_so_not_as_failed():
    """The command's budget bounds the re-check of a certificate: out of time, the claim is
    "not re-checked" (its verdict rests on the exhaustive search), never a failure."""
    from assemblyplan.api import plan as make_plan

    ring = planar_part("ring", [[0, 0], [3, 0], [3, 3], [0, 3]], [[[1, 1], [2, 1], [2, 2], [1, 2]]])
    peg = planar_part("peg", [[1, 1], [2, 1], [2, 2], [1, 2]])
    asm = make_assembly("ring", 2, [ring, peg])
    p = make_plan(asm)
    assert p.verdict == "interlocked" and p.certificate is not None
    full = verify(asm, p)
    assert full.ok and full.certified is True
    late = verify(asm, p, time_left=0.0)
    assert late.ok and late.certified is False
    assert late.claims == (
        "interlocked claim for (ring, peg) not re-checked: the time limit ran out before its "
        "certificate was re-checked",
    )
