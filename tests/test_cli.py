"""The command line: exit codes, JSON output, no tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from assemblyplan.cli import main


def test_bench_unbounded_writes_json(tmp_path, capsys):
    out = tmp_path / "out.json"
    code = main(["bench", "unbounded", "--quick", "--scale", "0.05", "--json", str(out)])
    assert code == 0
    printed = capsys.readouterr().out
    for case in "abcdefgh":
        assert f"\n{case} " in printed
    data = json.loads(out.read_text())
    assert [row["case"] for row in data["table2"]] == list("abcdefgh")
    assert all(row["new_ok"] for row in data["table2"])
    assert data["quick"] is True and data["scale"] == 0.05


def test_usage_errors_exit_2(capsys):
    assert main([]) == 2
    assert main(["bench"]) == 2
    assert main(["bench", "unbounded", "--scale", "7"]) == 2
    assert "must be in (0, 1]" in capsys.readouterr().err


def test_unwritable_json_is_a_clear_error(tmp_path, capsys):
    target = tmp_path / "missing" / "out.json"
    code = main(["bench", "unbounded", "--quick", "--scale", "0.05", "--json", str(target)])
    assert code == 2
    err = capsys.readouterr().err
    assert "cannot write" in err and "Traceback" not in err


def test_console_script_runs_as_module():
    done = subprocess.run(
        [sys.executable, "-m", "assemblyplan.cli", "--version"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0 and done.stdout.startswith("assemblyplan ")


RING = {
    "format": 1,
    "name": "ring",
    "dimension": 2,
    "base": "R",
    "parts": [
        {
            "name": "R",
            "polygon": [[0, 0], [3, 0], [3, 3], [0, 3]],
            "holes": [[[1, 1], [2, 1], [2, 2], [1, 2]]],
        },
        {"name": "B", "polygon": [[1, 1], [2, 1], [2, 2], [1, 2]]},
    ],
}
STACK = {
    "format": 1,
    "name": "stack",
    "dimension": 2,
    "parts": [
        {"name": n, "polygon": [[0, i], [3, i], [3, i + 1], [0, i + 1]]}
        for i, n in enumerate("ABC")
    ],
}


def _write(tmp_path, name, data):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


def test_plan_exit_codes_and_json(tmp_path, capsys):
    ring = _write(tmp_path, "ring.json", RING)
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", ring, "--method", "mhanded"]) == 1
    assert "interlocked" in capsys.readouterr().out
    out = tmp_path / "plan.json"
    assert (
        main(["plan", stack, "--method", "mhanded", "--json", "--min-hands", "-o", str(out)]) == 0
    )
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads(out.read_text())
    assert printed["verdict"] == "disassemblable" and printed["verified"] is True
    assert printed["hands"] == 1 and printed["min_hands"] == 1 and printed["min_hands_proved"]
    assert set(printed["velocities"]) == {"A", "B", "C"}
    assert printed["tree"]["parts"] == ["A", "B", "C"] and len(printed["tree"]["path"]) == 1
    assert {
        "cells",
        "heuristic_settled",
        "unboundedness_tests",
        "lp_calls",
        "seconds",
    } <= set(printed["stats"])
    assert printed["method"] == "mhanded"


def test_plan_budget_gives_unknown_exit_3(tmp_path):
    parts = [{"name": "F", "polygon": [[0, -1], [20, -1], [20, 0], [0, 0]]}] + [
        {"name": f"B{i}", "polygon": [[2 * i, 0], [2 * i + 1, 0], [2 * i + 1, 1], [2 * i, 1]]}
        for i in range(6)
    ]
    row = _write(tmp_path, "row.json", {"format": 1, "dimension": 2, "parts": parts})
    code = main(
        [
            "plan",
            row,
            "--method",
            "mhanded",
            "--no-heuristic",
            "--search",
            "dnf",
            "--budget-cells",
            "1",
        ]
    )
    assert code in (0, 3)


def test_verify_and_animate_commands(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", stack, "--method", "mhanded", "-o", str(plan_file)]) == 0
    assert main(["verify", stack, str(plan_file)]) == 0
    assert "the plan holds" in capsys.readouterr().out
    bad = json.loads(plan_file.read_text())
    bad["tree"]["escape"]["B"] = [0.0, 1.0]  # B moving up runs into C
    bad_file = _write(tmp_path, "bad.json", bad)
    assert main(["verify", stack, bad_file]) == 1
    assert "FAILS" in capsys.readouterr().out
    png = tmp_path / "story.png"
    assert main(["animate", stack, str(plan_file), "-o", str(png)]) == 0
    assert png.exists() and png.stat().st_size > 1000


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("{", "invalid JSON at line 1"),
        (
            json.dumps(
                {
                    "format": 1,
                    "dimension": 2,
                    "parts": [{"name": "A", "polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}],
                }
            ),
            "self-intersecting",
        ),
        (
            json.dumps(
                {
                    "format": 1,
                    "dimension": 2,
                    "parts": [
                        {"name": "A", "polygon": [[0, 0], [2, 0], [2, 2], [0, 2]]},
                        {"name": "B", "polygon": [[1, 1], [3, 1], [3, 3], [1, 3]]},
                    ],
                }
            ),
            "A and B (area 1)",
        ),
    ],
)
def test_bad_input_is_a_clear_error_without_traceback(tmp_path, capsys, content, message):
    path = tmp_path / "bad.json"
    path.write_text(content)
    assert main(["plan", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and str(path) in err and "Traceback" not in err


# -- the planner flags and their misuse ------------------------------------------------------


def _one_line_error(capsys, *needles):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("assemblyplan: error: ")
    for needle in needles:
        assert needle in lines[0], err
    return lines[0]


@pytest.mark.parametrize(
    ("args", "flag", "method"),
    [
        (["--min-hands"], "--min-hands", "translational"),
        (["--no-heuristic"], "--no-heuristic", "translational"),
        (["--method", "dnodes", "--search", "dnf"], "--search", "dnodes"),
        (["--method", "moves", "--order", "best"], "--order", "moves"),
        (["--method", "moves", "--unbounded-test", "simple"], "--unbounded-test", "moves"),
        (["--method", "mhanded", "--no-reduction"], "--no-reduction", "mhanded"),
        (["--method", "mhanded", "--no-peeling"], "--no-peeling", "mhanded"),
    ],
)
def test_flag_of_another_planner_is_a_usage_error(tmp_path, capsys, args, flag, method):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, *args]) == 2
    line = _one_line_error(capsys, flag, f"--method {method}", "its flags: ")
    assert line.startswith(f"assemblyplan: error: {flag} does not apply to --method {method}")


def test_usage_error_lists_the_planners_flags(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, "--min-hands"]) == 2
    assert _one_line_error(capsys) == (
        "assemblyplan: error: --min-hands does not apply to --method translational (its "
        "flags: --order, --no-reduction, --unbounded-test, --no-decoupling, --no-peeling)"
    )


def test_help_lists_each_planners_flags(capsys):
    from assemblyplan import planners
    from assemblyplan.cli.common import applicable_flags

    assert main(["plan", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split()).replace("- ", "-")  # wrapped at hyphens
    for method in planners.names():
        listed = ", ".join(applicable_flags(method))
        assert listed in text, (method, listed)


@pytest.mark.parametrize(
    ("args", "option", "value"),
    [
        (["--order", "depth"], "order", "depth"),
        (["--no-reduction"], "reduction", False),
        (["--unbounded-test", "simple"], "unbounded_test", "simple"),
        (["--no-decoupling"], "decoupling", False),
        (["--no-peeling"], "peeling", False),
        (["--min-hands"], "min_hands", True),
        (["--no-heuristic"], "heuristic", False),
        (["--search", "dnf"], "search", "dnf"),
    ],
)
def test_each_flag_sets_one_option(args, option, value):
    from assemblyplan.cli import _parser
    from assemblyplan.cli.common import given_options

    parsed = _parser().parse_args(["plan", "x.json", *args])
    assert given_options(parsed) == {option: value}
    assert given_options(_parser().parse_args(["plan", "x.json"])) == {}


def test_only_the_given_flags_reach_the_planner(tmp_path, monkeypatch):
    import assemblyplan.api

    seen = {}
    real = assemblyplan.api.plan

    def spy(asm, method, **kwargs):
        seen.update(kwargs, method=method)
        return real(asm, method, **kwargs)

    monkeypatch.setattr(assemblyplan.api, "plan", spy)
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, "--method", "dnodes", "--order", "depth", "--quiet"]) == 0
    budget = seen.pop("budget")
    assert seen == {"method": "dnodes", "order": "depth"}
    assert budget.deadline is None and budget.cells is None  # one budget, made before loading


@pytest.mark.parametrize(
    ("flag", "args"),
    [
        ("--engine", ["--engine", "moves"]),
        ("--best-first", ["--best-first"]),
        ("--cells", ["--cells", "lp"]),
    ],
)
def test_removed_flags_are_rejected(tmp_path, capsys, flag, args):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, *args]) == 2
    _one_line_error(capsys, flag, "removed")


def test_methods_come_from_the_registry(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, "--method", "moves"]) == 0
    assert main(["plan", stack, "--method", "dnodes"]) == 0
    assert main(["plan", stack, "--method", "facets"]) == 2  # benchmarks only
    assert "invalid choice" in capsys.readouterr().err


@pytest.mark.parametrize("flag", ["--problem", "--solution", "--all", "--fewest", "--export"])
def test_puzzle_flags_need_a_puzzle(tmp_path, capsys, flag):
    stack = _write(tmp_path, "stack.json", STACK)
    value = {"--problem": ["1"], "--solution": ["0"], "--export": ["out.xmpuzzle"]}
    assert main(["plan", stack, flag, *value.get(flag, [])]) == 2
    line = _one_line_error(capsys, flag)
    assert line.endswith(f"{flag} applies to BurrTools .xmpuzzle files only")


@pytest.mark.parametrize("command", ["verify", "animate"])
def test_verify_and_animate_puzzle_flags_need_a_puzzle(tmp_path, capsys, command):
    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", stack, "-o", str(plan_file)]) == 0
    capsys.readouterr()
    extra = ["-o", str(tmp_path / "out.png")] if command == "animate" else []
    assert main([command, stack, str(plan_file), "--problem", "0", *extra]) == 2
    _one_line_error(capsys, "--problem applies to BurrTools .xmpuzzle files only")
    assert main([command, stack, str(plan_file), "--solution", "1", *extra]) == 2
    _one_line_error(capsys, "--solution")


@pytest.mark.parametrize(
    ("args", "flag"),
    [
        (["--time-limit", "nan"], "--time-limit"),
        (["--time-limit", "0"], "--time-limit"),
        (["--time-limit", "-1"], "--time-limit"),
        (["--time-limit", "-0.0"], "--time-limit"),
        (["--time-limit", "inf"], "--time-limit"),
        (["--time-limit=-inf"], "--time-limit"),
        (["--time-limit", "1e400"], "--time-limit"),  # inf once parsed
        (["--time-limit", "soon"], "--time-limit"),
        (["--time-limit", ""], "--time-limit"),
        (["--budget-cells", "-1"], "--budget-cells"),
    ],
)
def test_bad_budgets_are_usage_errors(tmp_path, capsys, args, flag):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, *args]) == 2
    _one_line_error(capsys, flag)


def test_infinite_time_limit_is_refused_no_flag_is_no_limit(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, "--time-limit", "inf"]) == 2
    line = _one_line_error(capsys, "--time-limit must be a positive finite number", "got inf")
    assert "leave it out for no limit" in line
    assert main(["plan", stack, "--budget-cells", "0", "--json"]) in (0, 3)
    assert main(["plan", stack]) == 0
    assert main(["plan", stack, "--time-limit", "1e-300"]) == 3  # expired at once: unknown
    assert main(["plan", stack, "--time-limit", "60"]) == 0


def test_the_time_limit_covers_loading(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", stack, "--time-limit", "1e-9", "-o", str(plan_file)]) == 3
    out = capsys.readouterr().out
    assert "unknown (undecided): reason time_limit while reading the file" in out
    data = json.loads(plan_file.read_text())
    assert data["verdict"] == "unknown" and data["reason"] == "time_limit"
    assert data["undecided_while"] == "loading" and "tree" not in data
    assert main(["verify", stack, str(plan_file)]) == 0


@pytest.mark.parametrize("value", ["inf", "nan", "0", "-5", "x"])
def test_bench_time_limits_are_positive_finite(capsys, value):
    assert main(["bench", "translational", "nothing-here", "--time-limit", value]) == 2
    _one_line_error(capsys, "--time-limit must be a positive finite number")


def test_output_onto_the_input_is_refused(tmp_path, capsys, monkeypatch):
    stack = _write(tmp_path, "stack.json", STACK)
    before = (tmp_path / "stack.json").read_bytes()
    assert main(["plan", stack, "-o", stack]) == 2
    _one_line_error(capsys, f"refusing to overwrite the input file {stack}")
    monkeypatch.chdir(tmp_path)
    assert main(["plan", stack, "-o", "./sub/../stack.json"]) == 2
    _one_line_error(capsys, "refusing to overwrite the input file")
    assert (tmp_path / "stack.json").read_bytes() == before


def test_animate_never_overwrites_its_inputs(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", stack, "-o", str(plan_file)]) == 0
    before = plan_file.read_bytes()
    assert main(["animate", stack, str(plan_file), "-o", str(plan_file)]) == 2
    assert "refusing to overwrite the input file" in capsys.readouterr().err
    assert plan_file.read_bytes() == before


# -- output files: never over an input, never over a file unasked, atomic --------------------


def _listing(folder):
    return sorted(p.name for p in folder.iterdir())


def test_existing_output_needs_force(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    plan_file.write_text("old")
    assert main(["plan", stack, "-o", str(plan_file)]) == 2
    _one_line_error(capsys, f"{plan_file} exists (use --force to overwrite)")
    assert plan_file.read_text() == "old"
    assert main(["plan", stack, "-o", str(plan_file), "--force"]) == 0
    assert json.loads(plan_file.read_text())["verdict"] == "disassemblable"
    assert _listing(tmp_path) == ["plan.json", "stack.json"]  # no temporary file left


def test_new_output_gets_the_usual_permissions(tmp_path):
    import os

    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", stack, "-o", str(plan_file)]) == 0
    mask = os.umask(0)
    os.umask(mask)
    assert plan_file.stat().st_mode & 0o777 == 0o666 & ~mask


@pytest.mark.parametrize("link", ["symlink", "hardlink"])
def test_output_onto_a_link_of_the_input_is_refused_even_with_force(tmp_path, capsys, link):
    import os

    stack = _write(tmp_path, "stack.json", STACK)
    alias = tmp_path / "alias.json"
    (os.symlink if link == "symlink" else os.link)(stack, alias)
    before = (tmp_path / "stack.json").read_bytes()
    assert main(["plan", stack, "-o", str(alias), "--force"]) == 2
    _one_line_error(capsys, "refusing to overwrite the input file")
    assert main(["plan", str(alias), "-o", stack, "--force"]) == 2
    _one_line_error(capsys, "refusing to overwrite the input file")
    assert (tmp_path / "stack.json").read_bytes() == before


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, capsys, monkeypatch):
    import os

    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    plan_file.write_text("old")

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", broken)
    assert main(["plan", stack, "-o", str(plan_file), "--force"]) == 2
    _one_line_error(capsys, f"cannot write {plan_file}: No space left on device")
    assert plan_file.read_text() == "old"
    assert _listing(tmp_path) == ["plan.json", "stack.json"]


def test_output_into_a_missing_folder_is_one_line_before_planning(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, "-o", str(tmp_path / "no" / "plan.json")]) == 2
    _one_line_error(capsys, "cannot write", "no such folder")


def test_animate_needs_force_to_replace_a_picture(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", stack, "-o", str(plan_file)]) == 0
    png = tmp_path / "story.png"
    png.write_bytes(b"old")
    assert main(["animate", stack, str(plan_file), "-o", str(png)]) == 2
    _one_line_error(capsys, "exists (use --force to overwrite)")
    assert png.read_bytes() == b"old"
    assert main(["animate", stack, str(plan_file), "-o", str(png), "--force"]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert main(["animate", stack, str(plan_file), "-o", str(tmp_path / "story.txt")]) == 2
    line = _one_line_error(capsys, "'story.txt'", "unsupported suffix '.txt'")
    assert ".tmp" not in line
    assert _listing(tmp_path) == ["plan.json", "stack.json", "story.png"]


def test_bench_json_needs_force_and_fails_before_measuring(tmp_path, capsys):
    out = tmp_path / "table.json"
    out.write_text("old")
    args = ["bench", "unbounded", "--quick", "--scale", "0.05", "--json", str(out)]
    assert main(args) == 2
    _one_line_error(capsys, "exists (use --force to overwrite)")
    assert out.read_text() == "old"


# Two unit cubes side by side (problem 0, solution 0), and a solution that leaves a piece
# unplaced (solution 1); problem 1: one cube alone.
PAIR = (
    '<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes><problems>'
    '<problem><shapes><shape id="0" count="2"/></shapes><solutions>'
    "<solution><assembly>0 0 0 0 1 0 0 0</assembly></solution>"
    "<solution><assembly>0 0 0 0 x</assembly></solution></solutions></problem>"
    '<problem><shapes><shape id="0" count="1"/></shapes><solutions>'
    "<solution><assembly>0 0 0 0</assembly></solution></solutions></problem>"
    "</problems></puzzle>"
)


def _puzzle(tmp_path, text=PAIR, name="pair.xmpuzzle"):
    import gzip

    path = tmp_path / name
    path.write_bytes(gzip.compress(text.encode()))
    return str(path)


def test_convert_writes_a_solution_with_the_pieces_it_places(tmp_path, capsys):
    """A stored assembly that leaves a piece out (optional pieces, issue 16) is converted with
    the pieces it places, and the ones left out are named."""
    puzzle = _puzzle(tmp_path)
    out = tmp_path / "json"
    assert main(["convert", puzzle, "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "not placed: S1-2" in text, text
    assert "pair-p0-s1.json" in _listing(out)


def test_convert_needs_force_for_any_existing_file(tmp_path, capsys):
    good = PAIR.replace("<solution><assembly>0 0 0 0 x</assembly></solution>", "")
    puzzle = _puzzle(tmp_path, good)
    out = tmp_path / "json"
    out.mkdir()
    (out / "pair-p1-s0.json").write_text("old")
    assert main(["convert", puzzle, "-o", str(out)]) == 2
    _one_line_error(capsys, "pair-p1-s0.json exists (use --force to overwrite)")
    assert _listing(out) == ["pair-p1-s0.json"]  # the other file was not written either
    assert (out / "pair-p1-s0.json").read_text() == "old"
    assert main(["convert", puzzle, "-o", str(out), "--force"]) == 0
    assert _listing(out) == ["pair-p0-s0.json", "pair-p1-s0.json"]
    one = json.loads((out / "pair-p1-s0.json").read_text())
    assert [p["name"] for p in one["parts"]] == ["S1"]
    assert main(["plan", str(out / "pair-p1-s0.json")]) == 0  # a single part


def test_convert_removes_what_it_wrote_when_a_rename_fails(tmp_path, capsys, monkeypatch):
    import os

    good = PAIR.replace("<solution><assembly>0 0 0 0 x</assembly></solution>", "")
    puzzle = _puzzle(tmp_path, good)
    out = tmp_path / "json"
    real = os.replace
    calls = []

    def no_links(src, dst, *args, **kwargs):  # a file system without hard links
        raise OSError(1, "Operation not permitted")

    def second_fails(src, dst, *args, **kwargs):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(5, "Input/output error")
        return real(src, dst, *args, **kwargs)

    monkeypatch.setattr(os, "link", no_links)
    monkeypatch.setattr(os, "replace", second_fails)
    assert main(["convert", puzzle, "-o", str(out)]) == 2
    _one_line_error(capsys, "cannot write", "Input/output error")
    assert not out.exists()  # the folder it made is gone too


def test_export_is_safe(tmp_path, capsys):
    good = PAIR.replace("<solution><assembly>0 0 0 0 x</assembly></solution>", "")
    puzzle = _puzzle(tmp_path, good)
    ours = tmp_path / "ours.xmpuzzle"
    ours.write_bytes(b"old")
    assert main(["plan", puzzle, "--problem", "0", "--export", str(ours)]) == 2
    _one_line_error(capsys, "ours.xmpuzzle exists (use --force to overwrite)")
    assert ours.read_bytes() == b"old"
    assert main(["plan", puzzle, "--problem", "0", "--export", str(ours), "--force"]) == 0
    assert f"wrote {ours}" in capsys.readouterr().out
    assert main(["plan", str(ours), "--problem", "0", "--solution", "0"]) == 0  # readable
    capsys.readouterr()
    assert main(["plan", puzzle, "--export", puzzle, "--force"]) == 2
    _one_line_error(capsys, "refusing to overwrite the input file")
    same = str(tmp_path / "same.xmpuzzle")
    assert main(["plan", puzzle, "-o", same, "--export", same]) == 2
    _one_line_error(capsys, "-o and --export name the same file")
    assert _listing(tmp_path) == ["ours.xmpuzzle", "pair.xmpuzzle"]


def test_a_single_piece_puzzle_is_disassemblable(tmp_path, capsys):
    puzzle = _puzzle(tmp_path)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", puzzle, "--problem", "1", "-o", str(plan_file)]) == 0
    assert "a single part: nothing to take apart" in capsys.readouterr().out
    assert main(["verify", puzzle, str(plan_file), "--problem", "1"]) == 0


# -- a single part -----------------------------------------------------------------------------

ONE = {
    "format": 1,
    "name": "one",
    "dimension": 2,
    "parts": [{"name": "A", "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]}],
}
ONE_3D = {
    "format": 1,
    "name": "cube",
    "dimension": 3,
    "parts": [{"name": "C", "boxes": [[0, 0, 0, 1, 1, 1]]}],
}


@pytest.mark.parametrize("method", ["translational", "dnodes", "moves", "mhanded"])
@pytest.mark.parametrize("data", [ONE, ONE_3D], ids=["2d", "3d"])
def test_a_single_part_is_disassemblable_with_nothing_to_do(tmp_path, capsys, method, data):
    path = _write(tmp_path, "one.json", data)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", path, "--method", method, "-o", str(plan_file)]) == 0
    text = capsys.readouterr().out
    name = data["parts"][0]["name"]
    assert text.splitlines()[0] == f"{data['name']}: 1 part, base {name!r}: disassemblable"
    assert "  a single part: nothing to take apart" in text and "verified: yes" in text
    plan = json.loads(plan_file.read_text())
    zero = [0.0] * data["dimension"]
    assert plan["verdict"] == "disassemblable" and plan["verified"] is True
    assert plan["decided_by"] == "a single part: nothing to take apart"
    assert plan["tree"] == {"parts": [name], "path": [{name: zero}], "escape": {name: zero}}
    assert plan["stuck"] == [] and plan["method"] == method
    assert main(["verify", path, str(plan_file)]) == 0
    assert "the plan holds" in capsys.readouterr().out


def test_a_single_part_plan_fails_for_another_single_part(tmp_path, capsys):
    one = _write(tmp_path, "one.json", ONE)
    other = dict(ONE, parts=[{"name": "A", "polygon": [[0, 0], [2, 0], [2, 1], [0, 1]]}])
    other_path = _write(tmp_path, "other.json", other)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", one, "-o", str(plan_file)]) == 0
    capsys.readouterr()
    assert main(["verify", other_path, str(plan_file)]) == 1
    assert "another assembly" in capsys.readouterr().out


def test_a_single_part_from_the_python_front_door():
    from assemblyplan.api import plan
    from assemblyplan.io import loads_json

    p = plan(loads_json(json.dumps(ONE)), "dnodes", time_limit=5)
    assert p.verdict.value == "disassemblable" and p.verified
    assert p.tree is not None and p.tree.groups() == [["A"]]


# -- verdicts ----------------------------------------------------------------------------------


def _box_frame():
    """A closed box with a slot on top, around an L-shaped bar whose foot is wider than the
    slot (the bar cannot leave), and a loose lid resting on top (it comes off)."""
    frame = [
        [0, 0, 0, 6, 3, 1],  # floor
        [0, 0, 3, 2, 3, 4],  # roof left of the slot
        [3, 0, 3, 6, 3, 4],  # roof right of the slot
        [2, 0, 3, 3, 1, 4],  # the slot's front
        [2, 2, 3, 3, 3, 4],  # the slot's back
        [0, 0, 1, 1, 3, 3],  # walls
        [5, 0, 1, 6, 3, 3],
        [1, 0, 1, 5, 1, 3],
        [1, 2, 1, 5, 3, 3],
    ]
    return {
        "format": 1,
        "name": "caught",
        "dimension": 3,
        "base": "frame",
        "parts": [
            {"name": "frame", "boxes": frame},
            {"name": "bar", "boxes": [[1, 1, 1, 4, 2, 2], [2, 1, 2, 3, 2, 4]]},
            {"name": "lid", "boxes": [[4, 0, 4, 6, 3, 5]]},
        ],
    }


def test_partial_verdict_exits_5_and_names_the_stuck_group(tmp_path, capsys):
    path = _write(tmp_path, "caught.json", _box_frame())
    plan_file = tmp_path / "plan.json"
    code = main(["plan", path, "-o", str(plan_file)])
    text = capsys.readouterr().out
    assert code == 5, text
    head = text.splitlines()[0]
    assert head.startswith("caught: 3 parts, base 'frame': partial")
    assert "proved interlocked (cannot be separated): frame, bar" in text
    data = json.loads(plan_file.read_text())
    assert data["verdict"] == "partial" and data["stuck"] == [["frame", "bar"]]
    assert main(["verify", path, str(plan_file)]) == 0
    out = capsys.readouterr().out
    assert "the plan holds" in out and "(frame, bar)" in out and "re-checked" in out


def test_interlocked_summary_and_verify_name_the_certificate(tmp_path, capsys):
    ring = _write(tmp_path, "ring.json", RING)
    for method, checked in (("translational", True), ("dnodes", False), ("mhanded", True)):
        plan_file = tmp_path / f"{method}.json"
        assert main(["plan", ring, "--method", method, "-o", str(plan_file)]) == 1
        text = capsys.readouterr().out
        assert text.splitlines()[0].startswith("ring: 2 parts, base 'R': interlocked (proved")
        assert "proved interlocked: no " in text
        assert ("certificate attached" in text) == checked, text
        assert ("no certificate" in text) == (not checked), text
        assert main(["verify", ring, str(plan_file)]) == 0
        out = capsys.readouterr().out
        assert "the plan holds" in out
        claim = "interlocked claim for (R, B) "
        assert claim + ("re-checked" if checked else "not re-checked") in out, out


def test_unknown_summary_gives_reason_and_counts(tmp_path, capsys):
    parts = [{"name": "F", "polygon": [[0, -1], [20, -1], [20, 0], [0, 0]]}] + [
        {"name": f"B{i}", "polygon": [[2 * i, 0], [2 * i + 1, 0], [2 * i + 1, 1], [2 * i, 1]]}
        for i in range(6)
    ]
    row = _write(tmp_path, "row.json", {"format": 1, "dimension": 2, "parts": parts})
    args = ["--method", "mhanded", "--no-heuristic", "--search", "dnf", "--budget-cells", "0"]
    assert main(["plan", row, *args]) == 3
    text = capsys.readouterr().out
    assert ": unknown" in text.splitlines()[0]
    assert "  unknown: reason cell_budget; explored " in text
    assert "unboundedness test" in text and "U-tests" not in text


def test_summary_words(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0] == "stack: 3 parts, base 'A': disassemblable"
    assert "U-tests" not in text and "1 configurations" not in text and " 1 cells" not in text
    assert "first searches of the problems split off" not in text
    assert "verified: yes" in text
    # the work in words: the search by what it does, no engine jargon, no zero counts
    assert "  work (group moves along the axes): " in text
    assert "engine" not in text and " 0 LPs" not in text and " 0 unboundedness" not in text


def test_verify_rejects_a_plan_of_another_assembly(tmp_path, capsys):
    stack = _write(tmp_path, "stack.json", STACK)
    ring = _write(tmp_path, "ring.json", RING)
    plan_file = tmp_path / "plan.json"
    assert main(["plan", stack, "-o", str(plan_file)]) == 0
    capsys.readouterr()
    assert main(["verify", ring, str(plan_file)]) == 1
    out = capsys.readouterr().out
    assert "FAILS" in out and "another assembly" in out


def test_combined_exit_code_of_several_plans():
    from assemblyplan.cli.plan import combined_exit

    assert combined_exit(["disassemblable", "disassemblable"]) == 0
    assert combined_exit(["partial", "disassemblable"]) == 5
    assert combined_exit(["partial", "interlocked"]) == 1
    assert combined_exit(["interlocked", "unknown", "partial"]) == 3


def test_limit_flags_raise_or_lower_the_load_time_limits(tmp_path, capsys):
    """--max-parts (and the other limit flags) set the load-time limits of docs/formats.md: a
    file beyond them is refused with one line naming the limit; a raised limit lets it in."""
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, "--quiet", "--max-parts", "2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "the limit is 2 (max_parts)" in err[0]
    assert main(["plan", stack, "--quiet", "--max-parts", "3"]) == 0
    assert main(["plan", stack, "--quiet", "--max-vertices", "0"]) == 2
    assert "--max-vertices must be a positive whole number" in capsys.readouterr().err
