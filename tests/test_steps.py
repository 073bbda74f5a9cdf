"""Steps for people (``Plan.steps``), the one move count, and grid plans written as integers.

Every step is checked against the plan it came from: a path move's motions must be exactly the
waypoints' change relative to the held parts, the move out must follow the escape velocities,
and in grid notation the text itself, read back, must give the same displacement. The move
count of a separation is its number of steps, and the plan's ``moves``, the text summary and
the BurrTools numbers all give it.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import load, plan
from assemblyplan.cli import main
from assemblyplan.cli.plan import LISTED_MOVES, summary
from assemblyplan.io.plan_file import on_grid, plan_json
from assemblyplan.io.xmpuzzle import first_separation_moves, read_xmpuzzle
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import make_assembly, planar_part
from assemblyplan.puzzles import plan_solution
from assemblyplan.steps import node_moves, plan_steps, separations

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
QUICK = ["maze-three-turns", "stack-3", "peg-in-hole", "frame-l-bar", "shell-window"]
GRID_TEXT = re.compile(r"^(\S+) (?:out ([+-])([xyz])|([+-])([xyz]) (\d+))$")


def _plan(name: str, method: str = "translational") -> tuple:
    asm = load(str(EXAMPLES / f"{name}.json"))
    return asm, plan(asm, method, time_limit=60)


def _node(tree: PlanNode, where: tuple[int, ...]) -> PlanNode:
    for i in where:
        tree = tree.children[i]
    return tree


def _check_steps(asm, p) -> None:
    """Every step reproduces its node's motion, relative to the parts it holds."""
    steps = p.steps(asm.base)
    numbers = [s.separation for s in steps]
    assert numbers == sorted(numbers)
    for number, where, node in separations(p.tree):
        mine = [s for s in steps if s.separation == number] if number else []
        if number:
            assert len(mine) == node_moves(node) == node.moves()
            assert [s.index for s in mine] == list(range(1, len(mine) + 1))
            assert mine[-1].out and not any(s.out for s in mine[:-1])
        for s in mine:
            assert s.node == where and _node(p.tree, where) is node
            held = s.held[0]
            assert set(s.parts).isdisjoint(s.held)
            if asm.base in node.parts:
                assert asm.base in s.held
            if s.out:
                v0 = np.asarray(node.escape[held])
                for m in s.motions:
                    for name in m.parts:
                        rel = np.asarray(node.escape[name]) - v0
                        assert np.allclose(rel, m.vector)
                continue
            a, b = node.path[s.segment - 1], node.path[s.segment]
            ref = np.subtract(b[held], a[held])
            for m in s.motions:
                for name in m.parts:
                    change = np.subtract(b[name], a[name]) - ref
                    assert np.allclose(change, m.vector, atol=1e-9)
                    assert s.distance is None or np.isclose(s.distance, np.linalg.norm(change))


@pytest.mark.parametrize("name", QUICK)
def test_steps_reproduce_the_plan_and_count_its_moves(name):
    asm, p = _plan(name)
    assert p.verified
    _check_steps(asm, p)
    first = [s for s in p.steps(asm.base) if s.separation == 1]
    assert p.extra["moves"] == p.tree.moves() == len(first)


@pytest.mark.parametrize("name", ["maze-three-turns", "peg-in-hole", "frame-l-bar"])
def test_grid_text_reads_back_as_the_motion(name):
    asm, p = _plan(name)
    for s in p.steps(asm.base):
        texts = s.text.split("; ")
        assert len(texts) == len(s.motions)
        for text, m in zip(texts, s.motions, strict=True):
            got = GRID_TEXT.match(text)
            assert got, text
            assert got.group(1).split(",") == list(m.parts)
            sign, axis = (got.group(2), got.group(3)) if m.out else (got.group(4), got.group(5))
            k = "xyz".index(axis)
            unit = np.zeros(asm.dimension)
            unit[k] = 1.0 if sign == "+" else -1.0
            if m.out:
                assert np.allclose(m.direction, unit, atol=1e-9)
            else:
                assert np.allclose(m.vector, int(got.group(6)) * unit, atol=1e-9)


def test_general_text_gives_the_direction_and_distance():
    asm, p = _plan("slant-key")
    steps = p.steps(asm.base)
    _check_steps(asm, p)
    assert any("along" in s.text for s in steps)
    for s in steps:
        for text, m in zip(s.text.split("; "), s.motions, strict=True):
            numbers = [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?", text.split("along")[1])]
            assert np.allclose(numbers, m.direction, atol=5e-4)
            if not m.out:
                distance = float(text.split(" by ")[1].split(" ")[0])
                assert distance == pytest.approx(m.distance, rel=1e-3)


def test_one_shot_plan_is_one_move_out_with_every_group():
    asm, p = _plan("fig8-four-hands", "mhanded")
    steps = p.steps(asm.base)
    groups = p.tree.groups()
    assert len(steps) == 1 and steps[0].out
    assert steps[0].held == tuple(next(g for g in groups if asm.base in g))
    assert sorted(steps[0].parts) == sorted(n for g in groups if asm.base not in g for n in g)
    _check_steps(asm, p)


def test_a_segment_moving_every_part_alike_is_no_move():
    o = (0.0, 0.0)
    path = (
        {"A": o, "B": o},
        {"A": (2.0, 1.0), "B": (2.0, 1.0)},
        {"A": (2.0, 1.0), "B": (2.0, 2.0)},
    )
    node = PlanNode(("A", "B"), path, {"A": o, "B": (1.0, 0.0)})
    steps = plan_steps(node, "A")
    assert node.moves() == len(steps) == 2  # the second segment, then the move out
    assert [s.segment for s in steps] == [2, None]


def test_puzzle_moves_agree_with_burrtools_and_the_steps():
    puzzle = read_xmpuzzle(EXAMPLES / "burr" / "cage-4p-8m.xmpuzzle")
    r = plan_solution(puzzle, 0, 0)
    assert r.separation is not None
    first = [s for s in r.plan.steps(r.assembly.base) if s.separation == 1]
    assert r.moves == first_separation_moves(r.separation) == len(first) == r.plan.tree.moves()
    _check_steps(r.assembly, r.plan)


def test_summary_lists_the_moves_numbered_per_separation(tmp_path, capsys):
    path = str(EXAMPLES / "stack-3.json")
    assert main(["plan", path, "-o", str(tmp_path / "p.json")]) == 0
    text = capsys.readouterr().out
    p = Plan.from_dict(json.loads((tmp_path / "p.json").read_text()))
    asm = load(path)
    for number, _, node in separations(p.tree):
        if not number:
            continue
        mine = [s for s in p.steps(asm.base) if s.separation == number]
        groups = " | ".join(", ".join(g) for g in node.groups())
        word = "move" if len(mine) == 1 else "moves"
        assert f"  separation {number}: {groups}; {len(mine)} {word}\n" in text
        for s in mine:
            assert f"    {s.index}. {s.text}\n" in text
    assert "then apart" not in text


def test_summary_of_a_long_separation_lists_its_first_and_last_moves():
    sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]  # noqa: E731
    asm = make_assembly("two", 2, [planar_part("A", sq(0)), planar_part("B", sq(3))])
    path = [{"A": (0.0, 0.0), "B": (0.0, float(k % 2))} for k in range(LISTED_MOVES + 8)]
    node = PlanNode(("A", "B"), tuple(path), {"A": (0.0, 0.0), "B": (1.0, 0.0)})
    steps = plan_steps(node, "A")
    text = summary(asm, Plan("disassemblable", node))
    lines = [line for line in text.splitlines() if line.startswith("    ")]
    shown = LISTED_MOVES - 2
    assert lines[:shown] == [f"    {s.index}. {s.text}" for s in steps[:shown]]
    assert lines[shown] == f"    ... {len(steps) - shown - 1} more"
    assert lines[shown + 1] == f"    {steps[-1].index}. {steps[-1].text}"
    assert f"; {len(steps)} moves" in text


def test_grid_plans_are_written_with_integers(tmp_path, capsys):
    path = EXAMPLES / "maze-three-turns.json"
    out = tmp_path / "maze.json"
    assert main(["plan", str(path), "-o", str(out)]) == 0
    capsys.readouterr()
    written = json.loads(out.read_text())
    values = [x for w in written["tree"]["path"] for v in w.values() for x in v]
    assert all(type(x) is int for x in values)
    asm = load(str(path))
    computed = plan(asm).tree.to_dict()["path"]
    for w, c in zip(written["tree"]["path"], computed, strict=True):
        for name in w:
            assert np.allclose(w[name], c[name], rtol=0, atol=1e-12)
    assert main(["verify", str(path), str(out)]) == 0


def test_off_the_grid_nothing_is_rounded():
    sq = lambda x, s: [[x, 0], [x + s, 0], [x + s, s], [x, s]]  # noqa: E731
    half = make_assembly("half", 2, [planar_part("A", sq(0, 1)), planar_part("B", sq(1, 0.5))])
    assert not on_grid(half)
    near = 3.9999999999999996
    node = PlanNode(("A", "B"), ({"A": (0.0, 0.0), "B": (near, 0.0)},), {"A": (0, 0), "B": (1, 0)})
    assert plan_json(Plan("disassemblable", node), half)["tree"]["path"][0]["B"] == [near, 0.0]
    grid = make_assembly("grid", 2, [planar_part("A", sq(0, 1)), planar_part("B", sq(1, 1))])
    assert on_grid(grid)
    assert plan_json(Plan("disassemblable", node), grid)["tree"]["path"][0]["B"] == [4, 0]


def test_the_readme_shows_the_summary_as_it_is(capsys):
    readme = (EXAMPLES.parent / "README.md").read_text(encoding="utf-8")
    block = readme.split("```text\nmaze: ")[1].split("```")[0]
    assert main(["plan", str(EXAMPLES / "maze-three-turns.json")]) == 0
    out = capsys.readouterr().out
    for line in ("maze: " + block).strip().splitlines():
        assert line + "\n" in out
