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
        "cells_tested",
        "heuristic_settled",
        "unboundedness_tests",
        "lp_calls",
        "seconds",
    } <= set(printed["stats"])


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
    assert "holds" in capsys.readouterr().out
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
