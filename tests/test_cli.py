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
        (["--time-limit", "soon"], "--time-limit"),
        (["--budget-cells", "-1"], "--budget-cells"),
    ],
)
def test_bad_budgets_are_usage_errors(tmp_path, capsys, args, flag):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, *args]) == 2
    _one_line_error(capsys, flag)


def test_infinite_time_limit_is_no_limit(tmp_path):
    stack = _write(tmp_path, "stack.json", STACK)
    assert main(["plan", stack, "--time-limit", "inf", "--budget-cells", "0", "--json"]) in (0, 3)
    assert main(["plan", stack, "--time-limit", "inf"]) == 0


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
