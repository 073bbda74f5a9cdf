"""The BurrTools files of ``examples/burr`` against the voxel puzzles they encode.

``examples/burr/make_burr.py`` writes every ``examples/voxel/NAME.json`` as a ``.xmpuzzle``
without using the project, plus rotated copies, a file of two problems and one whose cage is
cut into two pieces of one group. Every problem is named by its voxel puzzle. Here each is read
with the project's reader, its stored solution must place exactly the voxel puzzle's cells, and
the planner must take it apart completely, verified, with the BurrTools move count of
``NAME.expected.json``; the plan written back into the file must read back with the same level.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import plan
from assemblyplan.io.xmpuzzle import (
    first_separation_moves,
    level_string,
    read_xmpuzzle,
    solution_assembly,
    write_xmpuzzle,
)
from assemblyplan.problem import Part
from assemblyplan.puzzles import plan_puzzle

ROOT = Path(__file__).resolve().parent.parent
BURR = ROOT / "examples" / "burr"
VOXEL = ROOT / "examples" / "voxel"
ORIENTATIONS_JSON = Path(os.environ.get("ASSEMBLYPLAN_BURR_ORIENTATIONS", "/nonexistent"))

FILES = sorted(BURR.glob("*.xmpuzzle"))
SPLIT_FILE = BURR / "cage-3p-5m-split.xmpuzzle"
# parts of the split file -> the voxel part they were cut from
SPLIT_PARTS = {"cage-lower": "cage", "cage-lid": "cage"}


def cases() -> list[tuple[Path, int, str]]:
    """``(file, problem index, voxel puzzle name)`` of every problem of every file."""
    out = []
    for path in FILES:
        for prob in read_xmpuzzle(path).problems:
            out.append((path, prob.index, prob.name))
    return out


CASES = cases()
IDS = [f"{path.stem}-{k}" for path, k, _ in CASES]


def box_cells(lo, hi) -> set[tuple[int, int, int]]:
    (x0, y0, z0), (x1, y1, z1) = (np.rint(lo).astype(int), np.rint(hi).astype(int))
    return {(x, y, z) for x in range(x0, x1) for y in range(y0, y1) for z in range(z0, z1)}


def part_cells(part: Part) -> set[tuple[int, int, int]]:
    """Unit cells of a part made of boxes (each piece is a box's 8 corners)."""
    cells: set[tuple[int, int, int]] = set()
    for corners in part.pieces:
        assert len(corners) == 8
        new = box_cells(corners.min(axis=0), corners.max(axis=0))
        assert not cells & new, f"{part.name}: boxes overlap"
        cells |= new
    return cells


def voxel_puzzle(name: str) -> dict[str, set[tuple[int, int, int]]]:
    data = json.loads((VOXEL / f"{name}.json").read_text())
    out = {}
    for p in data["parts"]:
        cells: set[tuple[int, int, int]] = set()
        for box in p["boxes"]:
            cells |= box_cells(box[:3], box[3:])
        out[p["name"]] = cells
    return out


def burr_moves(name: str) -> int:
    return json.loads((VOXEL / f"{name}.expected.json").read_text())["burr_moves"]


def test_the_files_cover_every_voxel_puzzle_and_each_feature():
    names = sorted(
        p.name.removesuffix(".json")
        for p in VOXEL.glob("*.json")
        if not p.name.endswith(".expected.json")
    )
    assert names, "no voxel puzzles"
    assert {(BURR / f"{n}.xmpuzzle") for n in names} <= set(FILES)
    assert sorted({name for _, _, name in CASES}) == names
    rotated = [p for p in FILES if p.stem.endswith("-rotated")]
    assert len(rotated) >= 2
    for path in rotated:
        puzzle = read_xmpuzzle(path)
        [sol] = puzzle.problems[0].solutions
        assert all(pl is not None and 0 < pl.t < 24 for pl in sol.placements)
        assert any(any(puzzle.shapes[p.shape].hotspot) for p in puzzle.problems[0].pieces)
    assert len(read_xmpuzzle(BURR / "two-problems.xmpuzzle").problems) == 2
    pieces = read_xmpuzzle(SPLIT_FILE).problems[0].pieces
    assert [p.group for p in pieces] == [1, 1] + [0] * (len(pieces) - 2)


@pytest.mark.parametrize(("path", "problem", "name"), CASES, ids=IDS)
def test_solution_places_the_voxel_puzzle(path, problem, name):
    puzzle = read_xmpuzzle(path)
    asm = solution_assembly(puzzle, problem, 0)
    expected = voxel_puzzle(name)
    got: dict[str, set[tuple[int, int, int]]] = {}
    for part in asm.parts:
        source = SPLIT_PARTS.get(part.name, part.name) if path == SPLIT_FILE else part.name
        cells = part_cells(part)
        assert not got.get(source, set()) & cells
        got[source] = got.get(source, set()) | cells
    assert got == expected
    assert asm.names[0] == asm.base
    if path == SPLIT_FILE:
        assert asm.groups == (("cage-lower", "cage-lid"),)
    else:
        assert asm.groups == ()


@pytest.mark.parametrize(("path", "problem", "name"), CASES, ids=IDS)
def test_plan_has_burrtools_moves_and_round_trips(path, problem, name, tmp_path):
    puzzle = read_xmpuzzle(path)
    [result] = plan_puzzle(puzzle, problem)
    assert result.plan.verdict == "disassemblable"
    assert result.plan.verified
    assert result.plan.stuck == ()
    assert result.moves == burr_moves(name)
    assert result.stored_moves is None  # the files store no disassembly
    assert result.separation is not None and result.level is not None

    out = tmp_path / path.name
    write_xmpuzzle(path, out, problem, 0, result.separation)
    again = read_xmpuzzle(out)
    stored = again.problems[problem].solutions[0].separation
    assert stored is not None
    assert level_string(stored) == result.level
    assert first_separation_moves(stored) == burr_moves(name)
    assert again.problems[problem].solutions[0].placements == (
        puzzle.problems[problem].solutions[0].placements
    )


def test_split_cage_halves_never_come_apart():
    """Without their group the two cage pieces are stuck together: the cut is a real lock."""
    asm = solution_assembly(read_xmpuzzle(SPLIT_FILE))
    result = plan(replace(asm, groups=()), "translational")
    assert result.verified
    assert result.stuck == (("cage-lower", "cage-lid"),)


@pytest.mark.skipif(
    not ORIENTATIONS_JSON.exists(),
    reason="BurrTools' orientation table absent ($ASSEMBLYPLAN_BURR_ORIENTATIONS)",
)
def test_make_burr_reproduces_the_files(tmp_path):
    subprocess.run(
        [sys.executable, str(BURR / "make_burr.py"), "--out", str(tmp_path)],
        check=True,
        capture_output=True,
    )
    made = sorted(p.name for p in tmp_path.glob("*.xmpuzzle"))
    assert made == [p.name for p in FILES]
    for name in made:
        assert (tmp_path / name).read_bytes() == (BURR / name).read_bytes(), name
