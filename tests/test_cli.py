"""The command line: exit codes, JSON output, no tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys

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
