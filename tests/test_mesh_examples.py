"""The mesh examples in ``examples/meshes``: every assembly against its expected-answer file.

Each ``examples/meshes/NAME.json`` with a ``NAME.expected.json`` beside it (its parts are binary
STL files written by ``examples/meshes/make.py``) is loaded, planned with the method the
expected file names, and its verdict checked; a plan with a motion must be verified. Also
checked: the sizes the examples promise (512 triangles per cylinder), that the voxel puzzles
as meshes are the voxel files' solids, and that the bracket is refused without its overlap.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("trimesh")

from assemblyplan.api import load, plan
from assemblyplan.errors import InputError
from assemblyplan.io.mesh import read_mesh

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
MESHES = EXAMPLES / "meshes"

KEYS = {"method", "parts", "verdict", "moves", "notes"}
"""Keys an expected file of a mesh example may state."""

SLOW: dict[str, str] = {}
"""Examples measured over 20 s to plan, skipped here with the reason (none so far: the slowest,
the coaxial cylinders and the bracket, take about 3-4 s with loading and verification)."""


def _expected(path: Path) -> Path:
    return path.with_name(path.name.removesuffix(".json") + ".expected.json")


CASES = sorted(
    p
    for p in MESHES.glob("*.json")
    if not p.name.endswith(".expected.json") and _expected(p).exists()
)


def _read(path: Path) -> dict[str, Any]:
    result: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return result


def _ids(paths: list[Path]) -> list[str]:
    return [p.name.removesuffix(".json") for p in paths]


def test_the_examples_are_there() -> None:
    names = set(_ids(CASES))
    assert {"coaxial-cylinders", "keyed-peg", "rs232", "bracket-bolts"} <= names
    assert len([n for n in names if n.startswith("voxel-")]) >= 2


@pytest.mark.parametrize("path", CASES, ids=_ids(CASES))
def test_mesh_example_matches_expected(path: Path) -> None:
    name = path.name.removesuffix(".json")
    if name in SLOW:
        pytest.skip(SLOW[name])
    exp = _read(_expected(path))
    unknown = set(exp) - KEYS
    assert not unknown, f"{_expected(path).name}: unknown keys {sorted(unknown)}"
    for part in _read(path)["parts"]:  # every part is a mesh file
        assert (path.parent / part["mesh"]).suffix == ".stl"
    asm = load(str(path))
    if "parts" in exp:
        assert len(asm.parts) == exp["parts"]
    p = plan(asm, exp.get("method", "translational"), time_limit=60)
    assert p.verdict == exp["verdict"], p.reason
    if p.verdict in ("disassemblable", "partial"):
        assert p.verified is True
    if "moves" in exp:
        assert p.extra["moves"] == exp["moves"]


def test_the_cylinders_have_512_triangles_each() -> None:
    doc = _read(MESHES / "coaxial-cylinders.json")
    for part in doc["parts"]:
        raw = (MESHES / part["mesh"]).read_bytes()
        assert int.from_bytes(raw[80:84], "little") == 512  # binary STL
        assert len(raw) == 84 + 50 * 512
        assert len(read_mesh(MESHES / part["mesh"])[1]) == 512


def _cells(part: Any) -> set[tuple[int, int, int]]:
    """The unit cubes of a part made of boxes (each piece 8 corners on the integer grid)."""
    cells = set()
    for piece in part.pieces:
        q = np.asarray(piece)
        lo, hi = q.min(axis=0), q.max(axis=0)
        assert len(q) == 8 and np.array_equal(lo, np.round(lo)) and np.array_equal(hi, np.round(hi))
        for x in range(int(lo[0]), int(hi[0])):
            for y in range(int(lo[1]), int(hi[1])):
                for z in range(int(lo[2]), int(hi[2])):
                    assert (x, y, z) not in cells  # pieces do not overlap
                    cells.add((x, y, z))
    return cells


@pytest.mark.parametrize(
    "path", [p for p in CASES if p.name.startswith("voxel-")], ids=lambda p: p.stem
)
def test_voxel_meshes_are_the_voxel_files(path: Path) -> None:
    voxel = EXAMPLES / "voxel" / (path.name.removeprefix("voxel-"))
    boxes = load(str(voxel))
    meshes = load(str(path))  # orthogonal meshes: cut back into boxes
    assert sorted(meshes.names) == sorted(boxes.names) and meshes.base == boxes.base
    assert _read(_expected(path))["verdict"] == _read(_expected(voxel))["verdict"]
    for part in boxes.parts:
        assert _cells(meshes.parts[meshes.names.index(part.name)]) == _cells(part)


def test_the_bracket_needs_its_overlap() -> None:
    path = MESHES / "bracket-bolts.json"
    assert _read(path)["overlap"] == 0.02  # with it, it loads and plans (above)
    with pytest.raises(InputError, match="parts overlap in the given placement: bracket and bolt1"):
        load(str(path), overlap=0.0)
