"""Peeling (planners/peel.py): groups taken off a frame held still, one by one, then the frame.

The bookcase is peeled into one-shelf problems and its plan verifies; a rack whose cubes are
locked in while its lid is held falls back to planning everything together (a held frame
proves nothing); the chained plan keeps every part listed in every node.
"""

from __future__ import annotations

from pathlib import Path

from assemblyplan.api import load, plan
from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners.base import Problem
from assemblyplan.planners.decouple import interaction_graph
from assemblyplan.planners.peel import separator_split
from assemblyplan.planners.split import SplitOptions, plan_split
from assemblyplan.problem import make_assembly, spatial_part

PAPER = Path(__file__).resolve().parents[1] / "examples" / "paper"


def _rack():
    """A floor, six cubes on it, and a lid whose teeth and walls enclose every cube: the lid
    lifts off first, then the cubes leave; with the lid held, no cube moves."""
    floor = spatial_part("floor", boxes=[[0, 0, -1, 13, 1, 2]])
    lid = [[0, 2, -1, 13, 3, 2]]
    lid += [[2 * i, 1, -1, 2 * i + 1, 2, 2] for i in range(7)]  # teeth between the cubes
    lid += [[2 * i + 1, 1, -1, 2 * i + 2, 2, 0] for i in range(6)]  # front walls
    lid += [[2 * i + 1, 1, 1, 2 * i + 2, 2, 2] for i in range(6)]  # back walls
    cubes = [spatial_part(f"c{i}", boxes=[[2 * i + 1, 1, 0, 2 * i + 2, 2, 1]]) for i in range(6)]
    return make_assembly("rack", 3, [floor, spatial_part("lid", boxes=lid), *cubes])


def test_a_held_frame_proves_nothing_the_rack_is_planned_together():
    asm = _rack()
    graph = interaction_graph(compile_translational(asm), "moves")
    frame, groups = separator_split(asm.names, asm.base, graph)
    assert frame == ("floor", "lid") and len(groups) == 6  # the peeling is tried
    # every cube is stuck while the lid is held: the peeling gives up, the parts are planned
    # together (with a check that accepts anything, a peeled plan would show)
    out = plan_split(Problem(asm, check=lambda a, p: True), SplitOptions(engine="moves"))
    assert "peeled" not in out.details and out.verdict == "disassemblable"
    p = plan(asm)
    assert p.verdict == "disassemblable" and p.verified and not p.stuck
    assert "peeled" not in p.extra


def _nodes(node):
    yield node
    for c in node.children:
        yield from _nodes(c)


def test_the_bookcase_is_peeled_shelf_by_shelf():
    asm = load(str(PAPER / "fig1b-bookcase.json"))
    p = plan(asm)
    assert p.verdict == "disassemblable" and p.verified and not p.stuck
    peeled = p.extra["peeled"]
    assert {"bottom", "back"} <= set(peeled["frame"])
    assert all(len(g) == 1 for g in peeled["groups"]) and len(peeled["groups"]) >= 6
    whole = plan(asm, decoupling=False)
    assert p.stats.cells < whole.stats.cells
    for node in _nodes(p.tree):  # every node lists its parts, and every waypoint all of them
        assert all(set(w) == set(node.parts) for w in node.path)
    assert set(p.tree.parts) == set(asm.names)


def test_split_problems_share_one_budget():
    """The searches of a peeling, its groups and the fallback all draw on one budget: a budget
    spent before the split answers "unknown" at once, with its reason."""
    asm = load(str(PAPER / "fig1b-bookcase.json"))
    budget = Budget(cells=5)
    out = plan_split(Problem(asm, check=lambda a, p: True), SplitOptions(), budget)
    assert out.verdict == "unknown" and out.reason == "cell_budget"
    assert budget.spent <= 6  # one cell over the limit raises, nothing more is searched
