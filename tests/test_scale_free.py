"""Verification and planning do not depend on scale, placement or far-away parts (issue 12).

The verifier decides every overlap, sweep and escape per pair of parts, with thresholds relative
to the two parts (``checker/thresholds.py``); the planners normalise by the largest part's size,
not by the assembly's extent (``constraints/translational.py``, ``normalisation``). So:

- the failing cases of the issue fail: two identical squares (or unit cubes) with a part 10^6
  away, a plan that drives one straight through the other, a shallow penetration, a waypoint at
  -1e308; all as failure messages, without exceptions or numpy warnings;
- numbers float geometry cannot carry are failures (waypoints beyond ``1 / tol.roundoff``
  times the part's size, velocities all zero or equal up to round-off, relative positions too
  large to decide contact);
- properties (hypothesis, fixed seeds): on examples and their plans, translating by up to
  10^6, scaling by 10^-3 .. 10^3 and adding a small part 10^6 away change neither the
  verifier's result (of the plan, and of the plan with its escapes reversed) nor, re-planned,
  the verdict.
"""

from __future__ import annotations

import functools
import json
import re
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from assemblyplan.api import plan as make_plan
from assemblyplan.checker import VerifyReport, fingerprint, verify
from assemblyplan.io import loads_json
from assemblyplan.plans import Plan, PlanNode, Verdict
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part, spatial_part

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FAR = 1e6

Vec = tuple[float, ...]


def unchecked(name: str, dimension: int, parts: Sequence[Part]) -> Assembly:
    """An assembly built without the load-time overlap check (the verifier must catch it)."""
    index = {p.name: i for i, p in enumerate(parts)}
    return Assembly(name, dimension, tuple(parts), parts[0].name, (), "", index)


def square(name: str, x: float, y: float, s: float = 10.0) -> Part:
    return planar_part(name, [[x, y], [x + s, y], [x + s, y + s], [x, y + s]])


def cube(name: str, x: float, y: float, z: float, s: float = 1.0) -> Part:
    return spatial_part(name, boxes=[[x, y, z, x + s, y + s, z + s]])


def one_node(
    names: Sequence[str], path: Sequence[Mapping[str, Vec]], escape: Mapping[str, Vec]
) -> Plan:
    return Plan("disassemblable", PlanNode(tuple(names), tuple(path), dict(escape)))


def quiet(assembly: Assembly, p: Plan) -> VerifyReport:
    """``verify`` with every warning an error: bad numbers must be reported, not computed."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return verify(assembly, p)


def zero(dim: int) -> Vec:
    return (0.0,) * dim


def axis(dim: int, k: int, length: float = 1.0) -> Vec:
    return tuple(length if i == k else 0.0 for i in range(dim))


# --------------------------------------------------------------------------- the cases


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("far", [False, True])
def test_identical_parts_overlap_whatever_lies_far_away(dim: int, far: bool):
    make = (lambda n, x: square(n, x, 0.0)) if dim == 2 else (lambda n, x: cube(n, x, 0, 0))
    parts = [make("A", 0.0), make("B", 0.0)] + ([make("F", FAR)] if far else [])
    asm = unchecked("twins", dim, parts)
    names = asm.names
    # B leaves along the second axis, F (if there) along the first: nothing wrong but the start
    esc = {"A": zero(dim), "B": axis(dim, 1), "F": axis(dim, 0)}
    r = quiet(asm, one_node(names, [dict.fromkeys(names, zero(dim))], esc))
    assert not r.ok
    measure = "overlap by area 100" if dim == 2 else "penetrate by depth 1"
    assert any("waypoint 0: A and B " + measure in f for f in r.failures), r.failures


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("far", [False, True])
def test_a_part_driven_through_another_fails_whatever_lies_far_away(dim: int, far: bool):
    s = 10.0 if dim == 2 else 1.0
    make = (lambda n, x: square(n, x, 0.0)) if dim == 2 else (lambda n, x: cube(n, x, 0, 0))
    parts = [make("A", 0.0), make("B", 2 * s)] + ([make("F", FAR)] if far else [])
    asm = make_assembly("apart", dim, parts)
    names = asm.names
    start = dict.fromkeys(names, zero(dim))
    esc = {"A": zero(dim), "B": axis(dim, 1), "F": axis(dim, 0)}
    through = {**start, "B": axis(dim, 0, -4 * s)}  # from right of A to left of it
    r = quiet(asm, one_node(names, [start, through], esc))
    assert not r.ok
    assert any("step 0->1: A and B" in f for f in r.failures), r.failures
    over = (-4 * s, 2 * s, 0.0)[:dim]
    around = [start, {**start, "B": axis(dim, 1, 2 * s)}, {**start, "B": over}]
    assert quiet(asm, one_node(names, around, esc)).ok  # over A instead: fine


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("far", [False, True])
def test_a_shallow_penetration_is_not_contact_whatever_lies_far_away(dim: int, far: bool):
    # B pressed 1e-5 of its size into A: with the part 10^6 away the old thresholds (relative to
    # the assembly's diagonal) took it for contact in both dimensions
    s = 10.0 if dim == 2 else 1.0
    make = (lambda n, x: square(n, x, 0.0)) if dim == 2 else (lambda n, x: cube(n, x, 0, 0))
    parts = [make("A", 0.0), make("B", s)] + ([make("F", FAR)] if far else [])
    asm = make_assembly("touch", dim, parts)
    names = asm.names
    start = dict.fromkeys(names, zero(dim))
    esc = {"A": zero(dim), "B": axis(dim, 1), "F": axis(dim, 0)}
    assert quiet(asm, one_node(names, [start], esc)).ok  # touching, sliding out: contact
    pressed = {**start, "B": axis(dim, 0, -1e-5 * s)}
    r = quiet(asm, one_node(names, [start, pressed], esc))
    assert not r.ok and any("A and B" in f for f in r.failures), r.failures


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("value", [-1e308, 1e200, 2e13])
def test_waypoints_beyond_float_geometry_fail_cleanly(dim: int, value: float):
    s = 10.0 if dim == 2 else 1.0
    make = (lambda n, x: square(n, x, 0.0)) if dim == 2 else (lambda n, x: cube(n, x, 0, 0))
    asm = make_assembly("far", dim, [make("A", 0.0), make("B", 2 * s), make("F", FAR)])
    names = asm.names
    start = dict.fromkeys(names, zero(dim))
    esc = {"A": zero(dim), "B": axis(dim, 1), "F": axis(dim, 0)}
    gone = {**start, "B": axis(dim, 0, value)}
    r = quiet(asm, one_node(names, [start, gone], esc))
    assert not r.ok
    assert any("waypoint 1: the offset of B" in f and "too far for float geometry" in f
               for f in r.failures), r.failures  # fmt: skip
    # 1e12 times the part's size is the limit: just below it, nothing is said about the number
    near = {**start, "B": axis(dim, 1, 1e11 * s)}
    r = quiet(asm, one_node(names, [start, near], esc))
    assert not any("too far" in f for f in r.failures), r.failures


# --------------------------------------------------------------------------- thresholds per pair


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("unit", [1e-3, 1.0, 1e3])
@pytest.mark.parametrize("shift", [0.0, 1e6])
def test_contact_and_penetration_are_relative_to_the_pair(dim: int, unit: float, shift: float):
    """A small part sliding on a big one: legal at every scale and placement, and pressed in by a
    millionth of its size a collision, with a part far away."""
    big, small = 100.0 * unit, unit
    o = shift * small  # the whole assembly translated by `shift` times the small part's size
    if dim == 2:
        parts = [
            planar_part("W", [[o, o], [o + big, o], [o + big, o + small], [o, o + small]]),
            square("S", o, o + small, small),
            square("F", o + FAR * big, o, small),
        ]
    else:
        parts = [
            spatial_part("W", boxes=[[o, o, o, o + big, o + big, o + small]]),
            cube("S", o, o, o + small, small),
            cube("F", o + FAR * big, o, o, small),
        ]
    asm = make_assembly("slide", dim, parts)
    names = asm.names
    normal = dim - 1  # W's top face is normal to the last axis
    start = dict.fromkeys(names, zero(dim))
    esc = {"W": zero(dim), "S": axis(dim, normal), "F": axis(dim, 0)}
    slide = {**start, "S": axis(dim, 0, 50 * small)}
    assert quiet(asm, one_node(names, [start, slide], esc)).ok
    press = np.array(slide["S"]) - np.array(axis(dim, normal, 1e-6 * small))
    pressed = {**slide, "S": tuple(press.tolist())}
    r = quiet(asm, one_node(names, [start, slide, pressed], esc))
    assert not r.ok and any("step 1->2: W and S" in f for f in r.failures), r.failures


def stack(far: bool) -> Assembly:
    parts = [square("A", 0, 0, 1), square("B", 1, 0, 1), square("C", 1, 1, 1)]
    return make_assembly("stack", 2, parts + ([square("F", FAR, 0, 1)] if far else []))


@pytest.mark.parametrize("far", [False, True])
def test_waypoints_agree_relative_to_the_parts(far: bool):
    a = stack(far)
    names = a.names
    esc = {"A": (0.0, 0.0), "B": (1.0, 0.0), "C": (1.0, 0.0), "F": (2.0, 0.0)}

    def tree(b_start: Vec) -> Plan:
        moved = {**dict.fromkeys(names, (0.0, 0.0)), "B": (1.0, 0.0), "C": (1.0, 0.0)}
        child = PlanNode(("B", "C"), ({"B": b_start, "C": (1.0, 0.0)},), {"B": (0, 0), "C": (0, 1)})
        root = PlanNode(names, (dict.fromkeys(names, (0.0, 0.0)), moved), esc, (child,))
        return Plan("disassemblable", root)

    assert quiet(a, tree((1.0, 0.0))).ok
    assert quiet(a, tree((float(np.nextafter(1.0, 2.0)), 0.0))).ok  # round-off: one
    # a billionth of the part's size is no round-off (the old tolerance, a trillionth of the
    # assembly's size, accepted it once a part lay 10^6 away)
    r = quiet(a, tree((1.0 + 1e-9, 0.0)))
    assert not r.ok and "does not start where its parent ended" in r.failures[0], r.failures


# --------------------------------------------------------------------------- escapes and numbers


def test_escape_velocities_that_separate_nothing_fail():
    a = stack(False)
    start = [dict.fromkeys(a.names, (0.0, 0.0))]
    r = quiet(a, one_node(a.names, start, dict.fromkeys(a.names, (0.0, 0.0))))
    assert any("every velocity is zero; nothing separates" in f for f in r.failures)
    # groups whose velocities differ by round-off only do not separate
    for c in [(1.0 + 1e-15, 0.0), (1.0, 1e-320)]:
        esc = {"A": (0.0, 0.0), "B": (1.0, 0.0), "C": c}
        r = quiet(a, one_node(a.names, start, esc))
        assert any("equal up to round-off" in f and "(B) and (C)" in f for f in r.failures)


@pytest.mark.parametrize("speed", [1e-300, 1e-3, 1.0, 1e300])
def test_escapes_are_directions_at_any_speed(speed: float):
    # a block in a U-shaped pocket leaves upwards: clear once it has risen 2 (at t = 2 / speed)
    u = [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]
    a = make_assembly("pocket", 2, [planar_part("U", u), square("B", 1, 1, 1)])
    start = ({"U": (0.0, 0.0), "B": (0.0, 0.0)},)
    r = quiet(a, Plan("disassemblable", PlanNode(a.names, start, {"U": (0, 0), "B": (0, speed)})))
    assert r.ok, r.failures
    assert r.clear_time == pytest.approx(2.0 / speed)
    down = PlanNode(a.names, start, {"U": (0.0, 0.0), "B": (0.0, -speed)})
    r = quiet(a, Plan("disassemblable", down))
    assert not r.ok and any("U and B overlap" in f for f in r.failures), r.failures


@pytest.mark.parametrize("size", [1.0, 1e3])
def test_relative_positions_too_large_for_contact_are_failures(size: float):
    """Unit squares coming back from 10^7 to touch cannot be told apart from contact; squares
    of size 1000 can."""
    a = make_assembly("far", 2, [square("A", 0, 0, size), square("B", size, 0, size)])
    start = dict.fromkeys(a.names, (0.0, 0.0))
    out = {"A": (0.0, 0.0), "B": (1e7, 0.0)}
    esc = {"A": (0.0, 0.0), "B": (0.0, 1.0)}
    r = quiet(a, one_node(a.names, [start, out, start], esc))
    if size == 1.0:
        assert not r.ok
        assert any("step 1->2: A and B cannot be checked to the contact tolerance" in f
                   for f in r.failures), r.failures  # fmt: skip
    else:
        assert r.ok, r.failures


# --------------------------------------------------------------------------- properties

CASES = [
    ("stack-3", "translational"),
    ("stack-3", "mhanded"),
    ("maze-three-turns", "translational"),
    ("maze-three-turns", "mhanded"),
    ("l-pocket-two-moves", "translational"),
    ("l-pocket-two-moves", "mhanded"),
    ("frame-l-bar", "translational"),
    ("frame-l-bar", "mhanded"),
    ("shell-window", "translational"),
    ("peg-in-hole", "translational"),
    ("fig7-container", "translational"),
]

Points = Callable[[np.ndarray], np.ndarray]


def _mapped(doc: Mapping[str, Any], f: Points) -> dict[str, Any]:
    """The assembly file with every point mapped by ``f`` (``(n, D)`` arrays; orientation kept)."""
    out = json.loads(json.dumps(doc))
    for part in out["parts"]:
        if "polygon" in part:
            part["polygon"] = f(np.array(part["polygon"], float)).tolist()
            part["holes"] = [f(np.array(h, float)).tolist() for h in part.get("holes", [])]
        if "boxes" in part:
            b = np.array(part["boxes"], float)
            part["boxes"] = np.hstack([f(b[:, :3]), f(b[:, 3:])]).tolist()
        if "convex_pieces" in part:
            part["convex_pieces"] = [f(np.array(c, float)).tolist() for c in part["convex_pieces"]]
    return out


def _points(doc: Mapping[str, Any]) -> np.ndarray:
    rows: list[list[float]] = []
    for part in doc["parts"]:
        rows += part.get("polygon", [])
        for b in part.get("boxes", []):
            rows += [b[:3], b[3:]]
    return np.array(rows, float)


def _with_far_part(doc: Mapping[str, Any]) -> dict[str, Any]:
    """A unit square (cube) 10^6 beyond the assembly along +x."""
    out = json.loads(json.dumps(doc))
    pts = _points(doc)
    x = float(pts[:, 0].max()) + FAR
    lo = pts.min(axis=0)
    if doc["dimension"] == 2:
        y = float(lo[1])
        out["parts"].append({"name": "far", "polygon": [[x, y], [x + 1, y], [x + 1, y + 1],
                                                         [x, y + 1]]})  # fmt: skip
    else:
        y, z = float(lo[1]), float(lo[2])
        out["parts"].append({"name": "far", "boxes": [[x, y, z, x + 1, y + 1, z + 1]]})
    return out


def _scaled_node(n: PlanNode, f: float) -> PlanNode:
    path = tuple({k: tuple(f * x for x in v) for k, v in w.items()} for w in n.path)
    return PlanNode(n.parts, path, n.escape, tuple(_scaled_node(c, f) for c in n.children))


def _scaled_certificate(cert: Mapping[str, Any] | None, f: float) -> Mapping[str, Any] | None:
    """Lattice steps (or float configurations) of ``closed_moves`` scaled; m-handed cells are
    directions and stay."""
    if cert is None or cert.get("kind") != "closed_moves":
        return cert
    groups = []
    for g in cert["groups"]:
        g = dict(g)
        if g.get("step") is not None:
            g["step"] = g["step"] * f
        else:
            for key in ("start", "configurations"):
                if key in g:
                    g[key] = (np.asarray(g[key], float) * f).tolist()
        groups.append(g)
    return {**cert, "groups": groups}


def _far_plan(p: Plan, dim: int) -> Plan:
    """The plan with the far part leaving along +x at once (faster than anything else)."""
    root = p.tree
    assert root is not None
    here = {"far": zero(dim)}
    path = tuple({**w, **here} for w in root.path)
    if root.escape is None:  # nothing left before: a new root lets the far part go first
        new_root = PlanNode((*root.parts, "far"), (dict.fromkeys((*root.parts, "far"),
                            zero(dim)),), {**dict.fromkeys(root.parts, zero(dim)),
                            "far": axis(dim, 0)}, (root,))  # fmt: skip
        verdict = Verdict.PARTIAL if p.verdict is Verdict.INTERLOCKED else p.verdict
    else:
        speed = max(max(abs(x) for x in v) for v in root.escape.values())
        esc = {**root.escape, "far": axis(dim, 0, 2 * speed + 1)}
        new_root = PlanNode((*root.parts, "far"), path, esc, root.children)
        verdict = p.verdict
    return Plan(verdict, new_root, stuck=p.stuck, extra=p.extra, certificate=p.certificate,
                reason=p.reason)  # fmt: skip


def _reversed(p: Plan) -> Plan:
    """The plan with every escape velocity reversed (mostly into the other parts)."""

    def flip(n: PlanNode) -> PlanNode:
        esc = None if n.escape is None else {k: tuple(-x for x in v) for k, v in n.escape.items()}
        return PlanNode(n.parts, n.path, esc, tuple(flip(c) for c in n.children))

    assert p.tree is not None
    return Plan(p.verdict, flip(p.tree), stuck=p.stuck, certificate=p.certificate,
                reason=p.reason)  # fmt: skip


def _owned(p: Plan, asm: Assembly) -> Plan:
    """The plan recorded as made for ``asm`` (the fingerprint follows the geometry)."""
    record = {"name": asm.name, "parts": list(asm.names), "fingerprint": fingerprint(asm)}
    return Plan(p.verdict, p.tree, stuck=p.stuck, certificate=p.certificate, reason=p.reason,
                assembly=record)  # fmt: skip


@functools.cache
def _planned(name: str, method: str) -> tuple[dict[str, Any], Plan]:
    doc = json.loads((EXAMPLES / f"{name}.json").read_text())
    p = make_plan(loads_json(json.dumps(doc), source=name), method)
    assert p.verified and p.tree is not None
    return doc, p


PAIR = re.compile(r"(\S+) and (\S+) (?:overlap by area|penetrate by depth)")


def _result(r: VerifyReport) -> tuple[bool, bool | None, frozenset[frozenset[str]]]:
    """What must not change: pass or fail, certified, and the colliding pairs."""
    pairs = frozenset(frozenset(m.group(1, 2)) for f in r.failures if (m := PAIR.search(f)))
    return r.ok, r.certified, pairs


@settings(max_examples=6)
@pytest.mark.parametrize(("name", "method"), CASES, ids=[f"{n}-{m}" for n, m in CASES])
@given(
    shift=st.lists(
        st.one_of(st.sampled_from([-FAR, FAR]), st.floats(-FAR, FAR)), min_size=3, max_size=3
    ),
    exponent=st.one_of(st.sampled_from([-3.0, 3.0]), st.floats(-3.0, 3.0)),
    far=st.booleans(),
)
@example(shift=[FAR, -FAR, FAR], exponent=-3.0, far=True)
@example(shift=[-FAR, FAR, -FAR], exponent=3.0, far=True)
def test_translation_scale_and_far_parts_change_no_result(
    name: str, method: str, shift: list[float], exponent: float, far: bool
):
    doc, p = _planned(name, method)
    dim = int(doc["dimension"])
    factor = 10.0**exponent
    t = np.array(shift[:dim])
    base = loads_json(json.dumps(doc))
    moved_doc = _mapped(_with_far_part(doc) if far else doc, lambda x: factor * (x + t))
    asm = loads_json(json.dumps(moved_doc), source=f"{name} (moved)")

    def moved(plan: Plan) -> Plan:
        q = _far_plan(plan, dim) if far else plan
        assert q.tree is not None
        cert = _scaled_certificate(q.certificate, factor)
        tree = _scaled_node(q.tree, factor)
        return _owned(Plan(q.verdict, tree, stuck=q.stuck, certificate=cert, reason=q.reason), asm)

    for original in (p, _reversed(p)):  # a plan that holds, and one that mostly does not
        before = _result(verify(base, original))
        after = _result(quiet(asm, moved(original)))
        assert after == before, (after, before)

    replanned = make_plan(asm, method)
    expected = moved(p).verdict
    assert replanned.verdict == expected, (replanned.verdict, expected, replanned.reason)
    assert replanned.verified


def test_a_far_part_leaves_the_translational_verdict_of_fig8():
    """The regression of issue 12: a part 10^6 away made the D-node search's "meets the
    interior" LPs undecidable (their emptiness was measured against the far part's right-hand
    sides), so fig8-four-hands turned ``unknown``."""
    doc = json.loads((EXAMPLES / "fig8-four-hands.json").read_text())
    asm = loads_json(json.dumps(_with_far_part(doc)), source="fig8-four-hands (far)")
    p = make_plan(asm, "translational")
    assert p.verdict is Verdict.DISASSEMBLABLE, (p.verdict, p.reason)
    assert p.verified
