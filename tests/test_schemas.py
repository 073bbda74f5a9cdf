"""The JSON Schemas of assembly files and plan files (``assemblyplan.schemas``).

Every assembly file of ``examples/`` conforms to ``assembly.schema.json``, and so does every
JSON assembly of the docs; plans of every planner, of every verdict and with either kind of
certificate conform to ``plan.schema.json`` (``conftest.py`` checks every plan the whole suite
makes, too). Documents the loaders refuse for a fault JSON Schema can express are refused by the
schema as well, with a one-line message naming the field.
"""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("jsonschema")

import conftest
from assemblyplan.api import plan
from assemblyplan.errors import InputError
from assemblyplan.io.assembly_json import loads_json
from assemblyplan.io.plan_file import loads_plan
from assemblyplan.io.xmpuzzle import read_xmpuzzle
from assemblyplan.plans import Plan
from assemblyplan.problem import make_assembly, planar_part, spatial_part
from assemblyplan.puzzles import plan_puzzle
from assemblyplan.schemas import NAMES, schema, validate, validator

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _assembly_files() -> list[Path]:
    """The JSON assembly files under ``examples/`` (not expected answers, not plans)."""
    out = []
    for path in sorted(EXAMPLES.rglob("*.json")):
        if path.name.endswith(".expected.json"):
            continue
        doc = json.loads(path.read_text(encoding="utf-8"))
        if isinstance(doc, dict) and "format" in doc and "verdict" not in doc:
            out.append(path)
    return out


ASSEMBLY_FILES = _assembly_files()


def _doc_assemblies() -> list[tuple[str, dict[str, Any]]]:
    """The format-1 JSON blocks of README.md and docs/formats.md."""
    found = []
    for name in ("README.md", "docs/formats.md"):
        text = (ROOT / name).read_text(encoding="utf-8")
        for k, block in enumerate(re.findall(r"```json\n(.*?)```", text, re.S)):
            doc = json.loads(block)
            if isinstance(doc, dict) and doc.get("format") == 1:
                found.append((f"{name}#{k}", doc))
    return found


def _reason(document: Any, name: str) -> str:
    with pytest.raises(InputError) as info:
        validate(document, name, source="f.json")
    message = str(info.value)
    assert "\n" not in message and message.startswith("f.json: $")
    return message


def test_schemas_are_valid_draft_2020_12() -> None:
    from jsonschema import Draft202012Validator

    for name in NAMES:
        document = schema(name)
        assert document["$schema"] == "https://json-schema.org/draft/2020-12/schema"
        Draft202012Validator.check_schema(document)
        assert validator(name) is validator(name)  # compiled once


def test_the_schemas_ship_with_the_package() -> None:
    from importlib import resources

    here = resources.files("assemblyplan.schemas")
    for name in NAMES:
        assert here.joinpath(f"{name}.schema.json").is_file()
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert '"assemblyplan.schemas" = ["*.schema.json"]' in text


def test_there_are_examples_of_every_kind() -> None:
    docs = [json.loads(p.read_text(encoding="utf-8")) for p in ASSEMBLY_FILES]
    assert len(docs) >= 50
    keys = {key for d in docs for part in d["parts"] for key in part}
    assert {"polygon", "boxes", "convex_pieces", "mesh"} <= keys
    assert {d["dimension"] for d in docs} == {2, 3}


@pytest.mark.parametrize("path", ASSEMBLY_FILES, ids=lambda p: str(p.relative_to(EXAMPLES)))
def test_every_example_assembly_conforms(path: Path) -> None:
    validate(json.loads(path.read_text(encoding="utf-8")), "assembly", source=str(path))


def test_the_documented_assemblies_conform_and_load() -> None:
    found = _doc_assemblies()
    assert len(found) >= 4
    for where, doc in found:
        validate(doc, "assembly", source=where)
        if not any("mesh" in part for part in doc["parts"]):
            loads_json(json.dumps(doc), where)  # the loader agrees


GOOD_2D = {
    "format": 1,
    "name": "demo",
    "dimension": 2,
    "base": "frame",
    "groups": [["a", "b"]],
    "parts": [
        {
            "name": "frame",
            "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]],
            "holes": [[[1, 1], [3, 1], [3, 3], [1, 3]]],
        },
        {"name": "a", "polygon": [[1, 1], [3, 1], [3, 2], [1, 2]]},
        {"name": "b", "polygon": [[1, 2], [3, 2], [3, 3], [1, 3]]},
    ],
}
GOOD_3D = {
    "format": 1,
    "dimension": 3,
    "overlap": {"default": 0, "pairs": [["A", "B", 0.5]]},
    "parts": [
        {"name": "A", "boxes": [[0, 0, 0, 1, 1, 1]]},
        {"name": "B", "convex_pieces": [[[1, 0, 0], [2, 0, 0], [1, 1, 0], [1, 0, 1]]]},
    ],
}


def _changed(doc: dict[str, Any], path: list[Any], value: Any) -> dict[str, Any]:
    """A copy of ``doc`` with the value at ``path`` replaced (``...``: deleted)."""
    out = copy.deepcopy(doc)
    here: Any = out
    for key in path[:-1]:
        here = here[key]
    if value is ...:
        del here[path[-1]]
    else:
        here[path[-1]] = value
    return out


def test_good_documents_conform_and_load() -> None:
    for doc in (GOOD_2D, GOOD_3D):
        validate(doc, "assembly")
        loads_json(json.dumps(doc))
    mesh = {
        "name": "M",
        "mesh": "m.stl",
        "transform": [[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]],
    }
    validate(_changed(GOOD_3D, ["parts", 1], mesh), "assembly")
    validate(_changed(GOOD_3D, ["overlap"], 0.25), "assembly")
    validate(_changed(GOOD_2D, ["base"], None), "assembly")  # the loader takes null too
    loads_json(json.dumps(_changed(GOOD_2D, ["base"], None)))


BAD_ASSEMBLIES = [
    ("no parts", GOOD_2D, ["parts"], ..., "$: 'parts' is a required property"),
    ("no format", GOOD_2D, ["format"], ..., "'format' is a required property"),
    ("format 2", GOOD_2D, ["format"], 2, "$.format"),
    ("dimension 4", GOOD_2D, ["dimension"], 4, "$.dimension: 4 is not one of [2, 3]"),
    ("dimension text", GOOD_2D, ["dimension"], "2", "$.dimension"),
    ("empty parts", GOOD_2D, ["parts"], [], "$.parts"),
    ("unknown key", GOOD_2D, ["colour"], "red", "'colour' was unexpected"),
    ("part typo", GOOD_2D, ["parts", 1, "polgon"], [], "$.parts[1]"),
    ("no polygon", GOOD_2D, ["parts", 1, "polygon"], ..., "$.parts[1]"),
    ("3 coordinates", GOOD_2D, ["parts", 1, "polygon", 0], [1, 1, 0], "$.parts[1].polygon[0]"),
    ("two points", GOOD_2D, ["parts", 1, "polygon"], [[0, 0], [1, 0]], "$.parts[1].polygon"),
    ("text coordinate", GOOD_2D, ["parts", 1, "polygon", 0, 0], "1", "$.parts[1].polygon[0][0]"),
    ("bool coordinate", GOOD_2D, ["parts", 1, "polygon", 0, 0], True, "$.parts[1].polygon[0]"),
    ("empty name", GOOD_2D, ["parts", 1, "name"], "", "$.parts[1].name"),
    ("boxes in 2D", GOOD_2D, ["parts", 1, "boxes"], [[0, 0, 0, 1, 1, 1]], "$.parts[1]"),
    ("empty group", GOOD_2D, ["groups"], [[]], "$.groups[0]"),
    ("twice in a group", GOOD_2D, ["groups"], [["a", "a"]], "$.groups[0]"),
    ("polygon in 3D", GOOD_3D, ["parts", 0, "polygon"], [[0, 0], [1, 0], [0, 1]], "$.parts[0]"),
    ("box of 5", GOOD_3D, ["parts", 0, "boxes", 0], [0, 0, 0, 1, 1], "$.parts[0].boxes[0]"),
    ("no geometry", GOOD_3D, ["parts", 0, "boxes"], ..., "$.parts[0]"),
    ("two geometries", GOOD_3D, ["parts", 0, "mesh"], "a.stl", "$.parts[0]"),
    ("transform without mesh", GOOD_3D, ["parts", 0, "transform"], [], "$.parts[0]"),
    ("piece of 3 points", GOOD_3D, ["parts", 1, "convex_pieces", 0, 3], ..., "$.parts[1]"),
    ("negative overlap", GOOD_3D, ["overlap"], -1, "$.overlap"),
    ("overlap pair of 2", GOOD_3D, ["overlap", "pairs", 0], ["A", "B"], "$.overlap"),
    ("voxels", GOOD_3D, ["parts", 0, "voxels"], [], "$.parts[0]"),
]


@pytest.mark.parametrize(
    ("case", "doc", "path", "value", "says"), BAD_ASSEMBLIES, ids=[c[0] for c in BAD_ASSEMBLIES]
)
def test_what_the_loader_refuses_the_schema_refuses(
    case: str, doc: dict[str, Any], path: list[Any], value: Any, says: str
) -> None:
    bad = _changed(doc, path, value)
    assert says in _reason(bad, "assembly")
    with pytest.raises(InputError):
        loads_json(json.dumps(bad), "f.json")


def test_a_last_transform_row_other_than_0001_is_refused() -> None:
    mesh = {
        "name": "M",
        "mesh": "m.stl",
        "transform": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]],
    }
    assert "$.parts[1].transform" in _reason(_changed(GOOD_3D, ["parts", 1], mesh), "assembly")


def _sq(name: str, x: float, y: float = 0) -> Any:
    return planar_part(name, [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]])


def _box(name: str, *b: float) -> Any:
    return spatial_part(name, boxes=[list(b)])


def _ring_and_peg() -> Any:
    """A box ring around a peg, closed above and below: interlocked."""
    ring = [
        [0, 0, 0, 3, 3, 1],
        [0, 0, 1, 1, 3, 2],
        [2, 0, 1, 3, 3, 2],
        [1, 0, 1, 2, 1, 2],
        [1, 2, 1, 2, 3, 2],
        [0, 0, 2, 3, 3, 3],
    ]
    return make_assembly(
        "caged", 3, [spatial_part("ring", boxes=ring), _box("peg", 1, 1, 1, 2, 2, 2)]
    )


def _plans() -> list[tuple[str, Plan]]:
    row = make_assembly("row", 2, [_sq("A", 0), _sq("B", 1), _sq("C", 2)])
    caged = _ring_and_peg()
    out = [
        ("row translational", plan(row)),
        ("row moves", plan(row, "moves")),
        ("row dnodes", plan(row, "dnodes")),
        ("row mhanded", plan(row, "mhanded")),
        ("row mhanded min_hands", plan(row, "mhanded", min_hands=True)),
        ("caged moves", plan(caged, "moves")),
        ("caged mhanded", plan(caged, "mhanded")),
        ("caged dnodes", plan(caged, "dnodes")),
        ("row no cells", plan(row, "dnodes", budget_cells=0)),
        ("one part", plan(make_assembly("one", 2, [_sq("A", 0)]))),
    ]
    puzzle = read_xmpuzzle(EXAMPLES / "burr" / "cage-3p-5m.xmpuzzle")
    out.extend((f"burr {k}", r.plan) for k, r in enumerate(plan_puzzle(puzzle)))
    return out


PLANS = _plans()


def test_the_plans_cover_every_verdict_and_certificate() -> None:
    verdicts = {p.verdict.value for _, p in PLANS}
    assert {"disassemblable", "interlocked", "unknown"} <= verdicts
    kinds = {p.certificate["kind"] for _, p in PLANS if p.certificate is not None}
    assert kinds == {"closed_moves", "bounded_cells"}
    assert any("burrtools" in p.extra for _, p in PLANS)
    assert any("min_hands" in p.extra for _, p in PLANS)


@pytest.mark.parametrize(("case", "p"), PLANS, ids=[c for c, _ in PLANS])
def test_every_plan_conforms_and_reads_back(case: str, p: Plan) -> None:
    d = json.loads(json.dumps(p.to_dict()))
    validate(d, "plan", source=case)
    validate(json.loads(json.dumps(loads_plan(json.dumps(d)).to_dict())), "plan", source=case)


def test_a_partial_plan_conforms() -> None:
    pair = [_box("x", 5, 0, 0, 6, 1, 1), _box("y", 6, 0, 0, 7, 1, 1)]
    caged = _ring_and_peg()
    asm = make_assembly("partly", 3, [*caged.parts, *pair])
    p = plan(asm, "moves")
    assert p.verdict.value == "partial"
    validate(p.to_dict(), "plan")


def test_a_plan_with_an_unknown_verdict_is_refused() -> None:
    d = PLANS[0][1].to_dict()
    assert "$.verdict: 'maybe' is not one of" in _reason({**d, "verdict": "maybe"}, "plan")
    with pytest.raises(InputError):
        loads_plan(json.dumps({**d, "verdict": "maybe"}))


BAD_PLANS = [
    ("no verdict", ["verdict"], ..., "$: 'verdict' is a required property"),
    ("reason without unknown", ["reason"], "time_limit", "$"),
    ("stuck of names", ["stuck"], ["A"], "$.stuck[0]"),
    ("negative count", ["stats", "cells"], -1, "$.stats.cells"),
    ("fractional count", ["stats", "lp_calls"], 1.5, "$.stats.lp_calls"),
    ("empty path", ["tree", "path"], [], "$.tree"),
    ("tree parts text", ["tree", "parts"], "A", "$.tree"),
    ("offset of text", ["tree", "path", 0, "A"], ["0", 0], "$.tree"),
    ("child of text", ["tree", "children"], ["x"], "$.tree"),
]


@pytest.mark.parametrize(
    ("case", "path", "value", "says"), BAD_PLANS, ids=[c[0] for c in BAD_PLANS]
)
def test_what_the_plan_reader_refuses_the_schema_refuses(
    case: str, path: list[Any], value: Any, says: str
) -> None:
    bad = _changed(PLANS[0][1].to_dict(), path, value)
    assert says in _reason(bad, "plan")
    with pytest.raises(InputError):
        loads_plan(json.dumps(bad))


def test_an_unknown_verdict_needs_its_reason() -> None:
    d = {"verdict": "unknown", "tree": None, "stuck": []}
    assert "'reason' is a required property" in _reason(d, "plan")
    validate({**d, "reason": "cell_budget"}, "plan")


def test_a_deep_tree_is_checked_without_recursion_errors() -> None:
    deep: dict[str, Any] = {"parts": ["A"], "path": [{"A": [0, 0]}]}
    for _ in range(1999):
        deep = {"parts": ["A"], "path": [{"A": [0, 0]}], "children": [deep]}
    validate({"verdict": "disassemblable", "tree": deep}, "plan")
    leaf = deep
    while "children" in leaf:
        leaf = leaf["children"][0]
    leaf["path"] = []
    assert "$.tree" in _reason({"verdict": "disassemblable", "tree": deep}, "plan")


def test_the_suite_checks_every_plan_it_makes() -> None:
    """The hook of conftest.py records a plan off the schema (and would fail this test)."""
    start = len(conftest._PLAN_FAULTS)
    Plan("disassemblable", None, extra={"hands": "two"}).to_dict()
    faults = conftest._PLAN_FAULTS[start:]
    del conftest._PLAN_FAULTS[start:]
    assert len(faults) == 1 and faults[0].startswith("$.hands")
    Plan("disassemblable", None, extra={"hands": 2}).to_dict()
    assert len(conftest._PLAN_FAULTS) == start


def test_unknown_schema_names_are_refused() -> None:
    with pytest.raises(InputError, match="no schema named 'plans'"):
        validate({}, "plans")
