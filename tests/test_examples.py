"""The planar examples in ``examples/``: every assembly against its expected-answer file.

Each ``examples/NAME.json`` with an ``examples/NAME.expected.json`` beside it is planned with the
method the expected file names (with the min-hands search when the file states ``min_hands``)
and every key the file states is checked. The examples model the paper's figures (§4.2, §5.2);
``examples/README.md`` describes them and ``examples/make_planar.py`` generates them.

Also checked: the paper's projection of Fig. 9 (the convex cell of the nonseparated pairs settles
all 14 separated pairs), the size of the normal form without it, and that the verdicts do not
depend on part names, part order, translation or a quarter turn.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from assemblyplan.api import load, plan, verify
from assemblyplan.budget import Budget
from assemblyplan.constraints.mhanded import compile_mhanded
from assemblyplan.errors import InputError
from assemblyplan.io.assembly_json import loads_json
from assemblyplan.lp.implied import implied_inequality
from assemblyplan.lp.outcome import UStatus
from assemblyplan.lp.unboundedness import unboundedness_test
from assemblyplan.planners.mhanded import plan_mhanded

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

KEYS = {
    "method",
    "parts",
    "verdict",
    "hands",
    "min_hands",
    "min_hands_proved",
    "separated_pairs",
    "nonseparated_pairs",
    "disjunctive_pairs",
    "heuristic_settled",
    "projection_settles",
    "max_cells_tested",
    "decided_by",
    "moves",
    "max_cells_visited",
    "max_unboundedness_tests",
    "start_active_pairs",
    "engine",
    "decoupling",
    "decoupled_into",
    "stuck",
    "translational",
    "notes",
}
"""Keys an expected-answer file may state (anything else is a typo)."""

STAT_KEYS = (
    "separated_pairs",
    "nonseparated_pairs",
    "disjunctive_pairs",
    "heuristic_settled",
)
"""Keys of the first one-shot motion's statistics (``plan.extra["first_separation"]``)."""


def _expected(path: Path) -> Path:
    return path.with_name(path.name.removesuffix(".json") + ".expected.json")


CASES = sorted(
    p
    for p in EXAMPLES.glob("*.json")
    if not p.name.endswith(".expected.json") and _expected(p).exists()
)


def _read(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text(encoding="utf-8"))


def _ids(paths: list[Path]) -> list[str]:
    return [p.name.removesuffix(".json") for p in paths]


def test_examples_are_there() -> None:
    names = set(_ids(CASES))
    for wanted in (
        "fig3-no-separated",
        "fig8-four-hands",
        "fig8-16-parts",
        "fig9a-separable",
        "fig9b-blocked",
        "scatter-20",
        "ring-interlocked",
        "l-pocket-two-moves",
    ):
        assert wanted in names


@pytest.mark.parametrize("path", CASES, ids=_ids(CASES))
def test_example_matches_expected(path: Path) -> None:
    exp = _read(_expected(path))
    unknown = set(exp) - KEYS
    assert not unknown, f"{_expected(path).name}: unknown keys {sorted(unknown)}"
    asm = load(str(path))
    method = exp.get("engine", exp.get("method", "mhanded"))  # an engine is a planner now
    kwargs: dict[str, Any] = {"min_hands": True} if "min_hands" in exp else {}
    if "decoupling" in exp:
        kwargs["decoupling"] = exp["decoupling"]
    p = plan(asm, method, **kwargs)
    if "parts" in exp:
        assert len(asm.parts) == exp["parts"]
    assert p.verdict == exp["verdict"]
    if p.verdict == "disassemblable":
        assert p.verified is True
    for key in ("hands", "min_hands", "min_hands_proved"):
        if key in exp:
            assert p.extra[key] == exp[key], key
    first = p.extra["first_separation"]
    for key in STAT_KEYS:
        if key in exp:
            assert first[key] == exp[key], key
    if "decided_by" in exp:
        assert p.extra["decided_by"] == exp["decided_by"]
    if "max_cells_tested" in exp:  # the first one-shot motion's cells
        assert first["cells_tested"] <= exp["max_cells_tested"]
    if "projection_settles" in exp:
        assert _projection_settles(asm) == exp["projection_settles"]
    if "moves" in exp:
        assert p.extra["moves"] == exp["moves"]
    if "stuck" in exp:  # the groups proved interlocked
        assert sorted(map(list, p.stuck)) == sorted(exp["stuck"])
        assert verify(asm, p).certified is (p.certificate is not None)
    if "max_cells_visited" in exp:  # by the first search
        assert first["cells"] <= exp["max_cells_visited"]
    if "max_unboundedness_tests" in exp:  # over the whole complete disassembly
        assert p.stats.unboundedness_tests <= exp["max_unboundedness_tests"]
    if "start_active_pairs" in exp:
        assert first["start_active_pairs"] == exp["start_active_pairs"]
    if "decoupled_into" in exp:  # group sizes of the decoupling split (paper §5.3)
        sizes = sorted(len(g) for g in p.extra["decoupled"]["groups"])
        assert sizes == sorted(exp["decoupled_into"])
    if "translational" in exp:  # the same assembly under the general planner (§4.3)
        other = exp["translational"]
        q = plan(asm, "translational")
        assert q.verdict == other["verdict"]
        if q.verdict == "disassemblable":
            assert q.verified is True
        if "moves" in other:
            assert q.extra["moves"] == other["moves"]


# ---------------------------------------------------------------------------------------------
# Fig. 9: the projection heuristic and the normal form without it


def _convex_cell(system: Any) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the convex cell: every convex or blocked pair's (only) cone."""
    blocks = [p.alternatives[0] for p in system.pairs if p.kind in ("convex", "blocked")]
    rows = [b[0] for b in blocks if len(b[0])]
    eqs = [b[1] for b in blocks if len(b[1])]
    A = np.vstack(rows) if rows else np.zeros((0, system.d))
    E = np.vstack(eqs) if eqs else np.zeros((0, system.d))
    return A, E


def _projection_settles(asm: Any) -> int:
    """Separated pairs whose disjunction the convex cell implies (paper §4.2.1, §5.2).

    A pair is settled when one of its cones has every row implied by the convex cell of the
    non-disjunctive pairs, i.e. the projection of that cell into the pair's relative-velocity
    plane lies in the cone.
    """
    system = compile_mhanded(asm)
    A, E = _convex_cell(system)
    settled = 0
    for pair in system.pairs:
        if pair.kind != "disjunctive" or not pair.separated:
            continue
        L = system.relative_map(pair.i, pair.j)
        for cone in pair.rel_cones:
            if all(implied_inequality(A, E, row @ L).value == "feasible" for row in cone):
                settled += 1
                break
    return settled


@pytest.mark.parametrize("name", ["fig9a-separable", "fig9b-blocked"])
def test_fig9_projection_settles_all_separated_pairs(name: str) -> None:
    asm = load(str(EXAMPLES / f"{name}.json"))
    p = plan(asm, "mhanded")
    first = p.extra["first_separation"]
    assert first["separated_pairs"] == 14 and first["nonseparated_pairs"] == 14
    assert _projection_settles(asm) == 14
    # so a single cell, the convex one, decides
    assert first["cells_tested"] == 1


def test_fig9b_reduction_against_the_plain_normal_form() -> None:
    asm = load(str(EXAMPLES / "fig9b-blocked.json"))
    fast = plan(asm, "mhanded")
    assert fast.verdict == "interlocked"  # proved: the convex cell is bounded
    assert fast.extra["decided_by"] == "convex cell bounded"
    assert fast.stats.cells == 1
    # The planner tests the convex cell of the nonseparated pairs before any search, so even
    # without the heuristic and with the paper's cell-by-cell search it needs one cell here.
    slow = plan(asm, "mhanded", search="dnf", heuristic=False, budget_cells=200)
    assert slow.verdict == "interlocked" and slow.stats.cells == 1
    # In the paper's order (no convex cell first, a switch of the benchmarks, not of the
    # planner) the heuristic settles all 14 disjunctions and one cell decides; without the
    # heuristic the normal form outlasts a budget of 200 cells.
    system = compile_mhanded(asm)
    paper = plan_mhanded(system, search="dnf", convex_first=False)
    assert paper.verdict == "interlocked"
    assert paper.stats["heuristic_settled"] == 14 and paper.stats["cells_tested"] == 1
    baseline = plan_mhanded(
        system, budget=Budget(cells=200), search="dnf", heuristic=False, convex_first=False
    )
    assert baseline.verdict == "unknown" and baseline.reason == "cell_budget"
    with pytest.raises(InputError, match="convex_first"):  # not an option of the planner
        plan(asm, "mhanded", convex_first=False)
    # The paper's baseline without reductions walks the disjunctive normal form: 2^14 cells,
    # one per choice of a cone for each separated pair, every one bounded. The first 200:
    A, E = _convex_cell(system)
    disjunctive = [p for p in system.pairs if p.kind == "disjunctive"]
    assert len(disjunctive) == 14
    assert all(len(p.alternatives) == 2 for p in disjunctive)
    cells = itertools.product(*(p.alternatives for p in disjunctive))
    tested = 0
    for combo in itertools.islice(cells, 200):
        rows = np.vstack([A, *(c[0] for c in combo)])
        r = unboundedness_test(rows, A_eq=E if len(E) else None)
        assert r.status is UStatus.BOUNDED
        tested += 1
    assert tested == 200


# ---------------------------------------------------------------------------------------------
# invariance: names, order, translation, quarter turn


def _transformed(doc: dict[str, Any], f: Any) -> dict[str, Any]:
    """Apply a planar map ``f`` to (x, y); in 3D to (x, y) of every box corner, z unchanged."""
    out = json.loads(json.dumps(doc))
    for part in out["parts"]:
        if "polygon" in part:
            part["polygon"] = [list(f(x, y)) for x, y in part["polygon"]]
            if "holes" in part:
                part["holes"] = [[list(f(x, y)) for x, y in h] for h in part["holes"]]
        if "boxes" in part:
            boxes = []
            for x0, y0, z0, x1, y1, z1 in part["boxes"]:
                (ax, ay), (bx, by) = f(x0, y0), f(x1, y1)
                boxes.append([min(ax, bx), min(ay, by), z0, max(ax, bx), max(ay, by), z1])
            part["boxes"] = boxes
    return out


def _relabelled(doc: dict[str, Any]) -> dict[str, Any]:
    """Parts renamed and in another order (reversed, then rotated by one)."""
    out = json.loads(json.dumps(doc))
    parts = out["parts"][::-1]
    parts = parts[1:] + parts[:1]
    rename = {p["name"]: f"part-{k:02d}" for k, p in enumerate(parts)}
    for p in parts:
        p["name"] = rename[p["name"]]
    out["parts"] = parts
    out["base"] = rename[doc.get("base", doc["parts"][0]["name"])]
    return out


VARIANTS = {
    "relabelled": _relabelled,
    "translated": lambda doc: _transformed(doc, lambda x, y: (x + 37.5, y - 12.25)),
    "rotated": lambda doc: _transformed(doc, lambda x, y: (-y, x)),
}


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("path", CASES, ids=_ids(CASES))
def test_verdict_is_invariant(path: Path, variant: str) -> None:
    exp = _read(_expected(path))
    doc = _read(path)
    asm = loads_json(json.dumps(VARIANTS[variant](doc)), source=f"{path.name} ({variant})")
    p = plan(asm, exp.get("method", "mhanded"))
    assert p.verdict == exp["verdict"]
    if p.verdict == "disassemblable":
        assert p.verified is True
