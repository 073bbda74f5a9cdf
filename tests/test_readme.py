"""The Python examples of README.md run and their assertions hold."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_starts_with_the_two_commands():
    text = README.read_text(encoding="utf-8")
    head = text[: text.index("\n## ")]
    assert "make run" in head and "make test" in head


def test_readme_python_blocks_run(capsys, monkeypatch):
    monkeypatch.chdir(README.parent)  # the examples name files of the repository
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    assert blocks, "README.md shows no Python example"
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})
    assert capsys.readouterr().out  # the examples print their answers


def test_readme_assembly_files_load():
    from assemblyplan.io import loads_json

    blocks = re.findall(r"```json\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    assert blocks
    for block in blocks:
        assert len(loads_json(block, source="README.md").parts) >= 2
