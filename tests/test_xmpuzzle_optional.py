"""BurrTools puzzles with optional pieces, solutions without placements, and batches that go on.

A problem may list a piece range (``min`` < ``max``) or optional pieces, so a stored solution
places only some of its pieces; a solution may store only ``<separationInfo>`` (no placements).
Each stored assembly is planned with the pieces it places (the others are named), and ``plan``
(every solution), ``bench burr`` and ``convert`` report a stored assembly or a file that fails
and go on with the rest (docs/formats.md, "BurrTools puzzles").
"""

from __future__ import annotations

import json

import pytest

from assemblyplan.bench.burr import burr_exit, format_burr, run_burr
from assemblyplan.cli import main
from assemblyplan.errors import InputError
from assemblyplan.io.xmpuzzle import (
    Placement,
    parse_xmpuzzle,
    read_xmpuzzle,
    solution_assembly,
    unplaced_pieces,
)
from assemblyplan.puzzles import PuzzleFault, PuzzleResult, plan_solution, try_plan_solution
from test_xmpuzzle import L_SHAPES, PEG_SHAPES, puzzle_text, write

# Base (shape 0) once, the unnamed unit cube (shape 1) as a range of 1 to 3 copies: the pieces
# are Base, S2-1, S2-2, S2-3. Solution 0 places Base and S2-2 (at +x) and stores its
# disassembly; solution 1 places Base, S2-1 (at +x) and S2-3 (at +y).
RANGE_PROBLEM = (
    '<problem name="range"><shapes><shape id="0" count="1"/><shape id="1" min="1" max="3"/>'
    "</shapes><solutions>"
    "<solution><assembly>0 0 0 0 x 1 0 0 0 x</assembly>"
    '<separation><pieces count="2">0 2</pieces>'
    "<state><dx>0 1</dx><dy>0 0</dy><dz>0 0</dz></state>"
    "<state><dx>0 20001</dx><dy>0 0</dy><dz>0 0</dz></state></separation></solution>"
    "<solution><assembly>0 0 0 0 1 0 0 0 x 0 1 0 0</assembly></solution>"
    "</solutions></problem>"
)
RANGE = puzzle_text(L_SHAPES, RANGE_PROBLEM)

# Two unit cubes: solution 0 places both, solution 1 stores only its <separationInfo>.
INFO_PROBLEM = (
    '<problem name="info"><shapes><shape id="1" count="2"/></shapes><solutions>'
    "<solution><assembly>0 0 0 0 1 0 0 0</assembly></solution>"
    "<solution><separationInfo>2 0 0</separationInfo></solution>"
    "</solutions></problem>"
)
INFO = puzzle_text(L_SHAPES, INFO_PROBLEM)

# Two unit cubes: solution 1 puts both in the same cell, which no assembly can be.
OVERLAP = INFO.replace(
    "<solution><separationInfo>2 0 0</separationInfo></solution>",
    "<solution><assembly>0 0 0 0 0 0 0 0</assembly></solution>",
)


def test_a_piece_range_reads_as_max_pieces_some_unplaced():
    puzzle = parse_xmpuzzle(RANGE, "range.xmpuzzle")
    prob = puzzle.problems[0]
    assert [(p.shape, p.copy) for p in prob.pieces] == [(0, 0), (1, 0), (1, 1), (1, 2)]
    sol = prob.solutions[0]
    assert sol.placements == (Placement(0, 0, 0, 0), None, Placement(1, 0, 0, 0), None)
    assert sol.has_assembly and sol.separation is not None
    assert sol.separation.pieces == (0, 2)
    assert unplaced_pieces(puzzle, 0, 0) == ("S2-1", "S2-3")
    assert unplaced_pieces(puzzle, 0, 1) == ("S2-2",)
    # the library call stays strict unless asked to leave the unplaced pieces out
    with pytest.raises(InputError, match="piece 1 \\('S2-1'\\) is not placed"):
        solution_assembly(puzzle)
    assert solution_assembly(puzzle, skip_unplaced=True).names == ("Base", "S2-2")


def test_each_stored_assembly_is_planned_with_the_pieces_it_places():
    puzzle = parse_xmpuzzle(RANGE, "range.xmpuzzle")
    r = plan_solution(puzzle, 0, 0)
    assert r.assembly.names == ("Base", "S2-2")
    assert r.unplaced == ("S2-1", "S2-3")
    assert r.plan.verdict == "disassemblable" and r.plan.verified
    assert r.plan.extra["unplaced"] == ["S2-1", "S2-3"]
    assert (r.moves, r.stored_moves, r.within_stored) == (1, 1, True)
    assert r.separation is not None and r.separation.pieces == (0, 2)  # piece numbers of the file
    other = plan_solution(puzzle, 0, 1)
    assert other.assembly.names == ("Base", "S2-1", "S2-3") and other.unplaced == ("S2-2",)
    assert other.plan.verdict == "disassemblable"


def test_cli_plan_names_the_unplaced_pieces_in_text_and_json(tmp_path, capsys):
    path = str(write(tmp_path / "range.xmpuzzle", RANGE))
    assert main(["plan", path]) == 0
    text = capsys.readouterr().out
    assert "range problem 0 solution 0: 2 parts" in text
    assert "  not placed: S2-1, S2-3" in text
    assert "  not placed: S2-2" in text
    assert main(["plan", path, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["unplaced"] for d in data] == [["S2-1", "S2-3"], ["S2-2"]]
    assert all(d["verdict"] == "disassemblable" and d["verified"] for d in data)


def test_export_of_a_partial_solution_round_trips(tmp_path, capsys):
    path = str(write(tmp_path / "range.xmpuzzle", RANGE))
    out = tmp_path / "ours.xmpuzzle"
    assert main(["plan", path, "--export", str(out)]) == 0
    again = read_xmpuzzle(out)
    seps = [s.separation for s in again.problems[0].solutions]
    assert seps[0] is not None and seps[0].pieces == (0, 2)
    assert seps[1] is not None and seps[1].pieces == (0, 1, 3)


def test_a_solution_with_only_separation_info_is_read_and_reported():
    puzzle = parse_xmpuzzle(INFO, "info.xmpuzzle")
    sol = puzzle.problems[0].solutions[1]
    assert not sol.has_assembly and sol.placements == (None, None)
    assert sol.separation_info == (2, 0, 0)
    with pytest.raises(InputError, match="solution 1: stores no <assembly>"):
        solution_assembly(puzzle, 0, 1, skip_unplaced=True)
    fault = try_plan_solution(puzzle, 0, 1)
    assert isinstance(fault, PuzzleFault)
    assert fault.error.startswith("info.xmpuzzle: problem 0 'info': solution 1: stores no")
    assert "<separationInfo>" in fault.error and "placements are unknown" in fault.error
    assert (fault.stored_moves, fault.stored_level) == (1, "1")
    assert isinstance(try_plan_solution(puzzle, 0, 0), PuzzleResult)


def test_a_separation_without_assembly_is_not_plannable_either():
    text = INFO.replace(
        "<separationInfo>2 0 0</separationInfo>",
        '<separation><pieces count="2">0 1</pieces>'
        "<state><dx>0 1</dx><dy>0 0</dy><dz>0 0</dz></state>"
        "<state><dx>0 20001</dx><dy>0 0</dy><dz>0 0</dz></state></separation>",
    )
    puzzle = parse_xmpuzzle(text, "sep.xmpuzzle")
    fault = try_plan_solution(puzzle, 0, 1)
    assert isinstance(fault, PuzzleFault)
    assert "positions but no orientations" in fault.error and fault.stored_level == "1"


def test_cli_plan_all_goes_on_after_a_failing_solution(tmp_path, capsys):
    path = str(write(tmp_path / "overlap.xmpuzzle", OVERLAP))
    assert main(["plan", path, "--all"]) == 2
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    assert lines[0].startswith("overlap problem 0 solution 0: 2 parts")
    [bad] = [line for line in lines if line.startswith("not planned: ")]
    assert bad.startswith(f"not planned: {path}: problem 0 'info': solution 1: ")
    assert "overlap" in bad
    assert "1 of 2 stored assemblies not planned (solution 1); exit code 2" in captured.err
    assert main(["plan", path, "--all", "--json"]) == 2
    data = json.loads(capsys.readouterr().out)
    assert data[0]["verdict"] == "disassemblable"
    assert data[1]["solution"] == 1 and "overlap" in data[1]["error"]
    # the one solution asked for is an error, as for any bad input
    assert main(["plan", path, "--solution", "1"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "overlap" in captured.err


def test_cli_plan_all_reports_a_solution_without_assembly(tmp_path, capsys):
    path = str(write(tmp_path / "info.xmpuzzle", INFO))
    out = tmp_path / "ours.xmpuzzle"
    assert main(["plan", path, "--export", str(out)]) == 2
    text = capsys.readouterr().out
    assert "info problem 0 solution 0: 2 parts" in text
    assert f"not planned: {path}: problem 0 'info': solution 1: stores no <assembly>" in text
    assert f"wrote {out}" in text  # the planned solution is still exported
    assert read_xmpuzzle(out).problems[0].solutions[0].separation is not None


def test_bench_burr_lists_every_file_a_broken_one_with_its_error(tmp_path, capsys):
    folder = tmp_path / "burr"
    folder.mkdir()
    write(folder / "a-range.xmpuzzle", RANGE)
    write(folder / "b-info.xmpuzzle", INFO)
    (folder / "c-broken.xmpuzzle").write_bytes(b"\x1f\x8b not really gzip")
    write(folder / "d-peg.xmpuzzle", puzzle_text(PEG_SHAPES, ""), compress=False)  # no problems
    write(folder / "e-overlap.xmpuzzle", OVERLAP)
    rows = run_burr([str(folder)], time_limit=30.0)
    assert [(r["file"], r["problem"], r.get("solution")) for r in rows] == [
        ("a-range.xmpuzzle", 0, None),
        ("b-info.xmpuzzle", 0, None),
        ("b-info.xmpuzzle", 0, 1),
        ("c-broken.xmpuzzle", None, None),
        ("e-overlap.xmpuzzle", 0, None),
        ("e-overlap.xmpuzzle", 0, 1),
    ]
    assert rows[0]["placed"] == [2, 3] and rows[0]["assemblies"] == 2 and rows[0]["failed"] == 0
    assert rows[1]["assemblies"] == 1 and rows[1]["failed"] == 1
    assert "stores no <assembly>" in rows[2]["error"]
    assert "not a valid gzip file" in rows[3]["error"]
    assert burr_exit(rows) == 2 and burr_exit(rows[:2]) == 0
    table = format_burr(rows).splitlines()
    assert "| a-range.xmpuzzle | 0 | 4 (2-3 placed) | 2 | disassemblable 2 | 1 / 1 |" in table[2]
    assert "| b-info.xmpuzzle | 0 | 2 | 1 | disassemblable 1, failed 1 |" in table[3]
    assert table[4].startswith("| b-info.xmpuzzle | 0 | - | solution 1 | FAILED: ")
    assert table[5].startswith("| c-broken.xmpuzzle | - | - | - | FAILED: ")
    assert all(line.count(" | ") == 10 for line in table[2:])  # every row has the 11 columns
    # the command prints the whole table too
    main(["bench", "burr", str(folder)])
    out = capsys.readouterr().out
    for name in ("a-range", "b-info", "c-broken", "e-overlap"):
        assert f"| {name}.xmpuzzle |" in out
    assert "FAILED: " in out and "not a valid gzip file" in out


def test_bench_burr_row_of_a_problem_whose_every_solution_fails(tmp_path):
    only_info = INFO.replace("<solution><assembly>0 0 0 0 1 0 0 0</assembly></solution>", "")
    path = write(tmp_path / "info.xmpuzzle", only_info)
    rows = run_burr([str(path)], time_limit=30.0)
    assert rows[0]["assemblies"] == 0 and rows[0]["failed"] == 1 and rows[0]["median_s"] is None
    assert rows[1]["solution"] == 0
    line = format_burr(rows).splitlines()[2]
    assert line.startswith("| info.xmpuzzle | 0 | 2 | 0 | failed 1 | 0 / 0 |  | -")


def test_convert_writes_the_partial_solutions_and_reports_a_failing_one(tmp_path, capsys):
    path = str(write(tmp_path / "range.xmpuzzle", RANGE))
    out = tmp_path / "json"
    assert main(["convert", path, "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"wrote {out / 'range-p0-s0.json'} (2 parts; not placed: S2-1, S2-3)" in text
    one = json.loads((out / "range-p0-s0.json").read_text())
    assert [p["name"] for p in one["parts"]] == ["Base", "S2-2"]

    bad = str(write(tmp_path / "info.xmpuzzle", INFO))
    out2 = tmp_path / "json2"
    assert main(["convert", bad, "-o", str(out2)]) == 2
    captured = capsys.readouterr()
    assert f"not converted: {bad}: problem 0 solution 1: stores no <assembly>" in captured.out
    assert f"wrote {out2 / 'info-p0-s0.json'} (2 parts)" in captured.out
    assert "1 of 2 stored assemblies not converted; exit code 2" in captured.err
    assert sorted(p.name for p in out2.iterdir()) == ["info-p0-s0.json"]


def test_convert_writes_nothing_when_no_solution_can_be_built(tmp_path, capsys):
    only_info = INFO.replace("<solution><assembly>0 0 0 0 1 0 0 0</assembly></solution>", "")
    path = str(write(tmp_path / "info.xmpuzzle", only_info))
    out = tmp_path / "json"
    assert main(["convert", path, "-o", str(out)]) == 2
    captured = capsys.readouterr()
    assert "not converted: " in captured.out
    assert "no stored solution could be converted (nothing written)" in captured.err
    assert not out.exists()
