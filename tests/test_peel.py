"""Peeling (planners/peel.py): groups taken off a frame held still, one by one, then the frame.

The bookcase is peeled into one-shelf problems and its plan verifies; a rack whose cubes are
locked in while its lid is held falls back to planning everything together (a held frame
proves nothing); the chained plan keeps every part listed in every node.
"""

from __future__ import annotations

from pathlib import Path

from assemblyplan.api import _peeled, load, plan
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners.decouple import interaction_graph
from assemblyplan.planners.peel import separator_split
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
    assert _peeled(asm, {}) is None  # every cube is stuck while the lid is held
    p = plan(asm)
    assert p.verdict == "disassemblable" and p.verified and not p.stuck
    assert "peeled" not in p.stats


def _nodes(node):
    yield node
    for c in node.children:
        yield from _nodes(c)


def test_the_bookcase_is_peeled_shelf_by_shelf():
    asm = load(str(PAPER / "fig1b-bookcase.json"))
    p = plan(asm)
    assert p.verdict == "disassemblable" and p.verified and not p.stuck
    peeled = p.stats["peeled"]
    assert {"bottom", "back"} <= set(peeled["frame"])
    assert all(len(g) == 1 for g in peeled["groups"]) and len(peeled["groups"]) >= 6
    whole = plan(asm, decoupling=False)
    assert p.stats["total"]["nodes"] < whole.stats["total"]["nodes"]
    for node in _nodes(p.tree):  # every node lists its parts, and every waypoint all of them
        assert all(set(w) == set(node.parts) for w in node.path)
    assert set(p.tree.parts) == set(asm.names)


def test_split_problems_share_one_time_budget():
    import time

    from assemblyplan.api import _time_left

    left = _time_left({"engine": "moves", "time_limit": 1.0})
    time.sleep(0.2)
    cut = left()
    assert cut["engine"] == "moves" and 0.0 < cut["time_limit"] <= 0.8 + 1e-6
    time.sleep(0.9)
    assert left()["time_limit"] == 0.0  # spent: the searches answer "unknown" at once
    assert _time_left({"engine": "moves"})() == {"engine": "moves"}
