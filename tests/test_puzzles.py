"""BurrTools puzzles end to end: plan, move counts, export, convert, bench, the CLI."""

from __future__ import annotations

import gzip
import json
import os
from pathlib import Path

import pytest

from assemblyplan.cli import main
from assemblyplan.io import load, load_xmpuzzle
from assemblyplan.io.xmpuzzle import (
    level_string,
    parse_xmpuzzle,
    read_xmpuzzle,
    separation_faults,
)
from assemblyplan.puzzles import plan_puzzle, plan_solution

SAMPLES = Path(os.environ.get("ASSEMBLYPLAN_BURR_SAMPLES", "/nonexistent"))
"""A folder with BurrTools' sample files AlPackino, CubeInCage and PelikanBurr (not shipped)."""

# A 3 x 1 x 2 base with a notch on top, a peg in the notch, and a lid on the peg that must go
# first (it holds the peg down). Solution 0: as described; solution 1: the lid beside the base.
# Problem 1: the base and the peg alone.
PUZZLE = """<?xml version="1.0"?>
<puzzle version="2"><gridType type="0"/><colors/><shapes>
  <voxel x="3" y="1" z="2" name="Base" type="0">####_#</voxel>
  <voxel x="3" y="1" z="1" name="Lid" type="0">###</voxel>
  <voxel x="1" y="1" z="1" name="Peg" type="0">#</voxel>
</shapes><problems>
<problem name="stack"><shapes>
  <shape id="0" count="1"/><shape id="2" count="1"/><shape id="1" count="1"/>
</shapes><solutions>
  <solution><assembly>0 0 0 0 1 0 1 0 0 0 2 0</assembly>
    <separation><pieces count="3">0 1 2</pieces>
      <state><dx>0 1 0</dx><dy>0 0 0</dy><dz>0 1 2</dz></state>
      <state><dx>0 1 0</dx><dy>0 0 0</dy><dz>0 1 30002</dz></state>
      <separation type="left"><pieces count="2">0 1</pieces>
        <state><dx>0 1</dx><dy>0 0</dy><dz>0 1</dz></state>
        <state><dx>0 1</dx><dy>0 0</dy><dz>0 30001</dz></state>
      </separation>
    </separation>
  </solution>
  <solution><assembly>0 0 0 0 1 0 1 0 5 0 0 0</assembly></solution>
</solutions></problem>
<problem name="slot"><shapes><shape id="0" count="1"/><shape id="2" count="1"/></shapes>
<solutions><solution><assembly>0 0 0 0 1 0 1 0</assembly></solution></solutions></problem>
</problems></puzzle>
"""


@pytest.fixture
def puzzle_file(tmp_path: Path) -> Path:
    path = tmp_path / "stack.xmpuzzle"
    path.write_bytes(gzip.compress(PUZZLE.encode()))
    return path


def test_every_stored_solution_is_planned_and_counted():
    puzzle = parse_xmpuzzle(PUZZLE, "stack.xmpuzzle")
    results = plan_puzzle(puzzle)
    assert [r.solution for r in results] == [0, 1]
    first, second = results
    assert first.plan.verdict == "disassemblable" and first.plan.verified
    # the lid lifts off (1 move), then the peg (1 move; a two-state node is not in the level)
    assert (first.moves, first.level) == (1, "1")
    assert (first.stored_moves, first.stored_level, first.within_stored) == (1, "1", True)
    assert first.plan.to_dict()["burrtools"]["level"] == "1"
    assert second.stored_moves is None and second.within_stored is None
    assert second.plan.verdict == "disassemblable"


def test_the_separation_replays_and_lists_every_piece():
    puzzle = parse_xmpuzzle(PUZZLE, "stack.xmpuzzle")
    r = plan_solution(puzzle, 0, 0)
    assert r.separation is not None
    assert sorted(r.separation.pieces) == [0, 1, 2]
    assert separation_faults(r.separation) == ()
    assert level_string(r.separation) == r.level


def test_fewest_reports_the_breadth_first_count():
    puzzle = parse_xmpuzzle(PUZZLE, "stack.xmpuzzle")
    r = plan_solution(puzzle, 0, 0, fewest=True)
    assert r.fewest_moves == r.moves == 1


def test_load_reads_the_first_solution(puzzle_file):
    asm = load(puzzle_file)
    assert asm.names == ("Base", "Peg", "Lid") and asm.dimension == 3
    other = load_xmpuzzle(puzzle_file, 1, 0)
    assert other.names == ("Base", "Peg")


def test_cli_plans_every_solution_and_exports(puzzle_file, tmp_path, capsys):
    out = tmp_path / "ours.xmpuzzle"
    assert main(["plan", str(puzzle_file), "--export", str(out)]) == 0
    text = capsys.readouterr().out
    assert "level 1 (first separation 1 move)" in text and "stored level 1 (1 move)" in text
    assert "no more moves" in text
    assert f"wrote {out}" in text
    again = read_xmpuzzle(out)
    sols = again.problems[0].solutions
    assert sols[0].separation is not None and level_string(sols[0].separation) == "1"
    assert sols[1].separation is not None  # ours, where the file stored none
    assert separation_faults(sols[1].separation) == ()
    assert again.problems[1].solutions[0].separation is None  # not planned: untouched


def test_cli_json_is_one_plan_or_a_list(puzzle_file, capsys):
    assert main(["plan", str(puzzle_file), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert isinstance(data, list) and len(data) == 2
    assert all(d["verified"] and d["verdict"] == "disassemblable" for d in data)
    assert main(["plan", str(puzzle_file), "--json", "--solution", "0"]) == 0
    one = json.loads(capsys.readouterr().out)
    assert one["burrtools"]["solution"] == 0 and "tree" in one


def test_cli_problem_and_solution_must_exist(puzzle_file, capsys):
    assert main(["plan", str(puzzle_file), "--problem", "7"]) == 2
    assert "no problem 7" in capsys.readouterr().err
    assert main(["plan", str(puzzle_file), "--problem", "1", "--solution", "3"]) == 2
    assert "has no solution 3" in capsys.readouterr().err


def test_cli_plan_then_verify_a_later_solution(puzzle_file, tmp_path, capsys):
    plan_path = tmp_path / "plan.json"
    args = ["--problem", "0", "--solution", "1"]
    assert main(["plan", str(puzzle_file), *args, "-o", str(plan_path)]) == 0
    assert main(["verify", str(puzzle_file), str(plan_path), *args]) == 0
    assert "the plan holds" in capsys.readouterr().out
    # the plan names the lid, which problem 1 does not have
    assert main(["verify", str(puzzle_file), str(plan_path), "--problem", "1"]) != 0


def test_convert_writes_every_stored_assembly(puzzle_file, tmp_path, capsys):
    out = tmp_path / "json"
    assert main(["convert", str(puzzle_file), "-o", str(out)]) == 0
    files = sorted(p.name for p in out.iterdir())
    assert files == ["stack-p0-s0.json", "stack-p0-s1.json", "stack-p1-s0.json"]
    asm = load(out / "stack-p0-s0.json")
    assert asm.names == ("Base", "Peg", "Lid")
    assert main(["convert", str(out / "stack-p0-s0.json"), "-o", str(out)]) == 2


def test_bench_burr_prints_a_row_per_problem(puzzle_file, capsys):
    assert main(["bench", "burr", str(puzzle_file.parent)]) == 0
    table = capsys.readouterr().out
    assert "| stack.xmpuzzle | 0 | 3 | 2 | disassemblable 2 | 1 / 1 |" in table
    assert "| stack.xmpuzzle | 1 | 2 | 1 | disassemblable 1 | 0 / 0 |" in table


def test_broken_puzzle_is_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "bad.xmpuzzle"
    bad.write_bytes(b"\x1f\x8b not really gzip")
    assert main(["plan", str(bad)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "Traceback" not in err


@pytest.mark.skipif(
    not SAMPLES.is_dir(), reason="BurrTools' sample files absent ($ASSEMBLYPLAN_BURR_SAMPLES)"
)
@pytest.mark.parametrize(
    ("name", "level"),
    [
        ("AlPackino", "1.1.1.1.1.2.1.3.1.2.1.2"),
        ("CubeInCage", "4.9.3"),
        ("PelikanBurr", "98.2.4.2"),
    ],
)
def test_samples_come_apart_as_burrtools_says(name, level):
    puzzle = read_xmpuzzle(SAMPLES / f"{name}.xmpuzzle")
    for r in plan_puzzle(puzzle):
        assert r.plan.verdict == "disassemblable" and r.plan.verified
        assert r.within_stored is True
        assert r.moves == r.stored_moves
        assert r.level == r.stored_level == level
