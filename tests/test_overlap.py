"""The overlap parameter of paper §6: a pair may interpenetrate by its ``eps`` (depth), in the
load-time check, the planners' obstacles and the verifier alike."""

from __future__ import annotations

import pytest

from assemblyplan.api import plan
from assemblyplan.checker import verify
from assemblyplan.errors import InputError
from assemblyplan.overlap import Overlap
from assemblyplan.plans import Plan, PlanNode, Verdict
from assemblyplan.problem import make_assembly, planar_part, spatial_part


def box2(name, x0, y0, x1, y1):
    return planar_part(name, [[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def box3(name, x0, y0, z0, x1, y1, z1):
    return spatial_part(name, boxes=[[x0, y0, z0, x1, y1, z1]])


def press_fit(dim: int, depth: float):
    """A block resting ``depth`` deep in a base (as a CAD export might place it)."""
    if dim == 2:
        return [box2("base", 0, 0, 4, 1), box2("block", 1, 1 - depth, 3, 2)]
    return [box3("base", 0, 0, 0, 4, 4, 1), box3("block", 1, 1, 1 - depth, 3, 3, 2)]


def test_values_are_checked():
    with pytest.raises(ValueError, match="finite number >= 0"):
        Overlap(float("nan"))
    with pytest.raises(ValueError, match="twice"):
        Overlap(0.0, (("a", "a", 0.1),))
    assert Overlap(0.0, (("a", "b", 0.2),)).eps("b", "a") == 0.2


@pytest.mark.parametrize("dim", [2, 3])
def test_the_load_check_measures_depth_against_the_allowance(dim):
    with pytest.raises(InputError, match=r"block \((area|volume) [0-9.]+\) 0\.01 deep; allow"):
        make_assembly("fit", dim, press_fit(dim, 0.01))
    with pytest.raises(InputError, match=r"0\.01 deep \(allowed 0\.005\)"):
        make_assembly("fit", dim, press_fit(dim, 0.01), overlap=Overlap(0.005))
    asm = make_assembly("fit", dim, press_fit(dim, 0.01), overlap=Overlap(0.02))
    assert asm.overlap.eps("base", "block") == 0.02
    other = Overlap(0.0, (("base", "block", 0.02),))
    assert make_assembly("fit", dim, press_fit(dim, 0.01), overlap=other).overlap is other
    with pytest.raises(InputError, match="unknown parts"):
        make_assembly("fit", dim, press_fit(dim, 0.01), overlap=Overlap(0.0, (("x", "y", 1),)))


@pytest.mark.parametrize("dim", [2, 3])
def test_a_press_fit_block_lifts_off(dim):
    asm = make_assembly("fit", dim, press_fit(dim, 0.01), overlap=Overlap(0.02))
    p = plan(asm, "translational")
    assert p.verdict is Verdict.DISASSEMBLABLE and p.verified, (p.verdict, p.reason)
    assert any(p.tree.escape["block"])


def lipped(dim: int, lip: float):
    """A block in a pocket under a lip ``lip`` thick: it leaves through the lip only when the
    overlap lets it pass through."""
    if dim == 2:
        return [
            planar_part(
                "frame",
                [[0, 0], [6, 0], [6, 2 + lip], [0, 2 + lip], [0, 2], [5, 2], [5, 1], [0, 1]],
            ),
            box2("block", 1, 1, 3, 2),
        ]
    return [
        box3("floor", 0, 0, 0, 6, 6, 1),
        box3("lid", 0, 0, 2, 6, 6, 2 + lip),
        box3("wall", 5, 0, 1, 6, 6, 2),
        box3("back", 0, 5, 1, 5, 6, 2),
        box3("front", 0, -1, 1, 5, 0, 2),
        box3("block", 1, 1, 1, 3, 3, 2),
    ]


@pytest.mark.parametrize("dim", [2, 3])
def test_an_allowance_smaller_than_the_lip_keeps_the_block_in(dim):
    """The planner shrinks every obstacle by the same eps the verifier allows: with eps below
    half the lip's thickness the block cannot leave upwards but still slides out to the left;
    a plan through the lip is refused by the verifier."""
    parts = lipped(dim, 0.1)
    groups = [["floor", "lid", "wall", "back", "front"]] if dim == 3 else []
    asm = make_assembly("lip", dim, parts, groups=groups, overlap=Overlap(0.02))
    p = plan(asm, "translational")
    assert p.verdict is Verdict.DISASSEMBLABLE and p.verified, (p.verdict, p.reason)
    names = [n for n in asm.names if n != "block"]
    up = tuple([0.0] * (dim - 1) + [1.0])
    zero = tuple([0.0] * dim)
    through = Plan(
        "disassemblable",
        PlanNode(
            tuple(asm.names),
            (dict.fromkeys(asm.names, zero),),
            {**dict.fromkeys(names, zero), "block": up},
        ),
    )
    report = verify(asm, through)
    assert not report.ok and any("block" in f for f in report.failures), report.failures
    # passing through the lip, the block is at most 0.55 deep in it (half its height and the lip)
    wide = make_assembly("lip", dim, parts, groups=groups, overlap=Overlap(0.56))
    assert verify(wide, through).ok, verify(wide, through).failures


def test_m_handed_planning_refuses_an_overlap():
    asm = make_assembly("fit", 2, press_fit(2, 0.01), overlap=Overlap(0.02))
    with pytest.raises(InputError, match="m-handed planning takes no overlap"):
        plan(asm, "mhanded")


def test_parts_held_as_one_keep_their_own_allowances():
    parts = [box3("a", 0, 0, 0, 1, 1, 1), box3("b", 2, 0, 0, 3, 1, 1), box3("c", 1, 0, 0, 2, 1, 1)]
    asm = make_assembly("row", 3, parts, overlap=Overlap(0.0, (("a", "c", 0.3),)))
    held = asm.held_still(["a", "b"], ["c"], "a+b")
    assert held.part("a+b").owners == ("a", "b")
    ia, ic = held.index("a+b"), held.index("c")
    assert held.eps(ia, 0, ic, 0) == 0.3 and held.eps(ia, 1, ic, 0) == 0.0
    assert held.subassembly(["c"]).overlap is asm.overlap


def test_an_interlocked_box_puzzle_stays_interlocked_with_an_overlap():
    """Eps moves the obstacles off the parts' lattice: the D-node search decides, not the
    group-move search (whose lattice certificate would not hold)."""
    ring = [[0, 0, 0, 3, 1, 1], [0, 2, 0, 3, 3, 1], [0, 1, 0, 1, 2, 1], [2, 1, 0, 3, 2, 1],
            [0, 0, -1, 3, 3, 0], [0, 0, 1, 3, 3, 2]]  # fmt: skip
    parts = [spatial_part("box", boxes=ring), box3("peg", 1, 1, 0, 2, 2, 1.005)]
    asm = make_assembly("closed", 3, parts, overlap=Overlap(0.01))
    p = plan(asm, "translational")
    assert p.verdict is Verdict.INTERLOCKED, (p.verdict, p.reason)
    with pytest.raises(InputError, match="without an overlap allowance"):
        plan(asm, "moves")


def test_the_file_and_the_command_line_give_the_overlap(tmp_path):
    import json

    from assemblyplan.api import load
    from assemblyplan.cli import main

    doc = {
        "format": 1,
        "dimension": 3,
        "parts": [
            {"name": "base", "boxes": [[0, 0, 0, 4, 4, 1]]},
            {"name": "block", "boxes": [[1, 1, 0.99, 3, 3, 2]]},
        ],
    }
    path = tmp_path / "fit.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(InputError, match=r"0\.01 deep"):
        load(path)
    assert load(path, overlap=0.02).overlap.eps("base", "block") == 0.02
    assert main(["plan", str(path), "--overlap", "0.02", "--quiet"]) == 0
    assert main(["plan", str(path), "--quiet"]) == 2
    for value, ok in ((0.02, True), ({"default": 0, "pairs": [["base", "block", 0.02]]}, True),
                      ({"pairs": [["base", "block", 0.001]]}, False)):  # fmt: skip
        path.write_text(json.dumps({**doc, "overlap": value}))
        if ok:
            assert load(path).overlap.eps("block", "base") == 0.02
        else:
            with pytest.raises(InputError, match=r"0\.01 deep \(allowed 0\.001\)"):
                load(path)
    for bad, message in ((-1, "finite number >= 0"), ("x", "must be a number"),
                         ({"pairs": [["base", 1]]}, "pair 0 must be"),
                         ({"pairs": [["base", "nut", 1]]}, "unknown parts"),
                         ({"typo": 1}, "unknown keys")):  # fmt: skip
        path.write_text(json.dumps({**doc, "overlap": bad}))
        with pytest.raises(InputError, match=message):
            load(path)


def test_the_overlap_survives_a_round_trip():
    from assemblyplan.io import dump_json, loads_json

    asm = make_assembly(
        "fit", 3, press_fit(3, 0.01), overlap=Overlap(0.0, (("base", "block", 0.02),))
    )
    back = loads_json(__import__("json").dumps(dump_json(asm)))
    assert back.overlap == asm.overlap
