"""The paper's spatial assemblies (examples/paper, §5.3): verdicts, verified plans, decoupling."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest

from assemblyplan.api import load, plan
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners.decouple import decoupling_split, interaction_graph

PAPER = Path(__file__).resolve().parents[1] / "examples" / "paper"
MODELS = ["fig4-cube", "fig1b-bookcase", "fig11-desk1", "fig11-desk2"]


@pytest.mark.parametrize("name", MODELS)
def test_model_has_its_expected_verdict(name):
    asm = load(str(PAPER / f"{name}.json"))
    expected = json.loads((PAPER / f"{name}.expected.json").read_text())
    assert len(asm.parts) == expected["parts"]
    p = plan(asm, time_limit=120)
    assert p.verdict == expected["verdict"]  # "interlocked" only from an exhaustive search
    if p.verdict == "disassemblable":
        assert p.verified and not p.stuck


def _two_cabinets(shared, groups):
    assert shared == "desk"
    assert sorted(len(g) for g in groups) == [5, 5]
    left, right = ({n[0] for n in g if n != "desk"} for g in groups)
    assert {left.pop(), right.pop()} == {"L", "R"} and not left and not right


@pytest.mark.parametrize("name", ["fig11-desk1", "fig11-desk2"])
def test_the_desk_decouples_into_two_cabinets(name):
    p = plan(load(str(PAPER / f"{name}.json")))
    _two_cabinets(p.extra["decoupled"]["shared"], p.extra["decoupled"]["groups"])


@pytest.mark.parametrize("name", ["fig11-desk1", "fig11-desk2"])
def test_the_reduced_start_dnode_graph_splits_the_desk_into_two_cabinets(name):
    """The paper's Fig. 11b: the container between the cabinets, the drawers of one cabinet
    joined (they touch), none of the left joined to one of the right."""
    asm = load(str(PAPER / f"{name}.json"))
    system = compile_translational(asm)
    graph = interaction_graph(system, "dnodes")
    assert graph["desk"] == {n for n in asm.names if n != "desk"}
    assert {"L1", "L3"} <= graph["L2"] and not any(n[0] == "R" for n in graph["L2"])
    _two_cabinets(*decoupling_split(asm, system, "dnodes"))


def _load_generator():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_paper", PAPER / "make_paper.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_cube_needs_a_non_monotone_sequence(capsys):
    """A restricted search (no part moves against an earlier move of its own along an axis)
    separates nothing, whichever part is held; the unrestricted one takes it apart."""
    assert _load_generator().check_monotone() is True
    assert "no monotone complete disassembly exists" in capsys.readouterr().out


def test_our_plan_for_the_cube_moves_a_part_back_and_forth():
    p = plan(load(str(PAPER / "fig4-cube.json")))
    path = p.tree.path
    back_and_forth = set()
    for name in p.tree.parts:
        for axis in range(3):
            steps = [b[name][axis] - a[name][axis] for a, b in itertools.pairwise(path)]
            signs = {1 if s > 0 else -1 for s in steps if abs(s) > 1e-9}
            if signs == {1, -1}:
                back_and_forth.add(name)
    assert back_and_forth  # the paper's non-monotone sequence (here: K out and back)
