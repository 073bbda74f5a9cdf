"""The benchmarks find the repository's examples from any folder, or say how to point them."""

from __future__ import annotations

from pathlib import Path

import pytest

import assemblyplan
from assemblyplan.cli import main
from assemblyplan.cli.bench import examples_folder
from assemblyplan.cli.common import UsageError

REPO_EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_default_is_the_repository_examples_outside_the_clone(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert Path(examples_folder("paper", "paper")) == REPO_EXAMPLES / "paper"
    assert Path(examples_folder("", "mhanded")) == REPO_EXAMPLES


def test_a_local_examples_folder_comes_first(tmp_path, monkeypatch):
    (tmp_path / "examples" / "meshes").mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    assert examples_folder("meshes", "meshes") == str(Path("examples") / "meshes")


@pytest.mark.parametrize(
    ("argv", "command"),
    [
        (["bench", "mhanded"], "mhanded"),
        (["bench", "translational"], "translational"),
        (["bench", "paper"], "paper"),
        (["bench", "meshes"], "meshes"),
        (["bench", "budget"], "budget"),
    ],
)
def test_without_examples_anywhere_one_line_says_how_to_point_it(
    tmp_path, monkeypatch, capsys, argv, command
):
    fake = tmp_path / "site" / "pkg" / "assemblyplan" / "__init__.py"  # no examples beside it
    monkeypatch.setattr(assemblyplan, "__file__", str(fake))
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"assemblyplan bench {command} PATH" in err and "Traceback" not in err


def test_bench_paper_runs_from_another_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code = main(["bench", "paper", "--tables", "3", "--orders", "depth", "--time-limit", "30"])
    out = capsys.readouterr().out
    assert code == 0
    assert "cube" in out.lower()


def test_usage_error_for_the_missing_folder_names_the_folder(tmp_path, monkeypatch):
    monkeypatch.setattr(assemblyplan, "__file__", str(tmp_path / "a" / "b" / "__init__.py"))
    with pytest.raises(UsageError, match=r"examples/paper/"):
        examples_folder("paper", "paper", cwd=tmp_path)
