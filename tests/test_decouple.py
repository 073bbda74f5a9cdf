"""Decoupling (paper §5.3): split at an articulation part, plan the groups, merge, verify."""

from __future__ import annotations

import pytest

from assemblyplan.api import plan, verify
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners.decouple import decoupling_split, interaction_graph, merge_plans
from assemblyplan.problem import make_assembly, spatial_part


def _slots(closed: tuple[bool, bool], n_blocks: int = 1):
    """A frame with two chambers (left, right), blocks stacked in each; ``closed`` puts a lid
    over a chamber, which then holds its blocks for good."""
    h = n_blocks + 1
    frame = [
        [0, 0, 0, 7, 3, 1],  # floor
        [0, 0, 1, 7, 1, h + 1],  # back
        [0, 2, 1, 7, 3, h + 1],  # front
        [0, 1, 1, 1, 2, h + 1],  # left wall
        [3, 1, 1, 4, 2, h + 1],  # middle wall
        [6, 1, 1, 7, 2, h + 1],  # right wall
    ]
    if closed[0]:
        frame.append([1, 1, h, 3, 2, h + 1])
    if closed[1]:
        frame.append([4, 1, h, 6, 2, h + 1])
    parts = [spatial_part("frame", boxes=frame)]
    for side, x in (("L", 1), ("R", 4)):
        for k in range(n_blocks):
            parts.append(spatial_part(f"{side}{k + 1}", boxes=[[x, 1, 1 + k, x + 2, 2, 2 + k]]))
    return make_assembly("slots", 3, parts)


@pytest.mark.parametrize("engine", ["moves", "dnodes"])
def test_two_chambers_decouple_into_two_problems(engine):
    asm = _slots((False, False), n_blocks=2)
    split = decoupling_split(asm, compile_translational(asm), engine)
    assert split == ("frame", (("frame", "L1", "L2"), ("frame", "R1", "R2")))
    graph = interaction_graph(compile_translational(asm), engine)
    assert not graph["L1"] & {"R1", "R2"}  # no edge between the chambers
    p = plan(asm, engine)
    assert p.verdict == "disassemblable" and p.verified and not p.stuck
    assert p.extra["decoupled"]["groups"] == [["frame", "L1", "L2"], ["frame", "R1", "R2"]]
    coupled = plan(asm, engine, decoupling=False)
    assert coupled.verdict == "disassemblable" and "decoupled" not in coupled.extra
    assert verify(asm, p).ok


def test_interlocked_groups_prove_the_whole_interlocked():
    asm = _slots((True, True))
    p = plan(asm)
    assert p.verdict == "interlocked" and p.extra["decoupled"]["shared"] == "frame"
    assert plan(asm, decoupling=False).verdict == "interlocked"


def test_one_closed_chamber_leaves_its_block_stuck():
    """Partial: the right blocks come out, the left one is proved locked in (a proof that no
    complete disassembly exists), with the group-move search's closed set as certificate."""
    asm = _slots((True, False))
    p = plan(asm)
    assert p.verdict == "partial" and p.verified
    assert p.stuck == (("frame", "L1"),)
    report = verify(asm, p)
    assert report.ok and report.certified
    q = plan(asm, decoupling=False)
    assert q.verdict == "partial" and set(map(frozenset, q.stuck)) == {frozenset({"frame", "L1"})}
    assert verify(asm, q).certified


def test_merged_plans_keep_later_parts_still():
    from assemblyplan.plans import PlanNode

    one = PlanNode(
        ("C", "L"),
        ({"C": (0.0,), "L": (0.0,)}, {"C": (0.0,), "L": (2.0,)}),
        {"C": (0.0,), "L": (1.0,)},
    )
    two = PlanNode(("C", "R"), ({"C": (0.0,), "R": (0.0,)},), {"C": (0.0,), "R": (-1.0,)})
    both = merge_plans([one, two], "C", ("C", "L", "R"))
    assert both.parts == ("C", "L", "R")
    assert [w["R"] for w in both.path] == [(0.0,), (0.0,)]  # R waits
    assert both.escape["R"] == (0.0,)  # and stays with C
    (child,) = both.children
    assert child.parts == ("C", "R") and child.escape["R"] == (-1.0,)


def test_bench_paper_formats_ours_beside_the_papers(tmp_path):
    from assemblyplan.bench.paper import PAPER, format_paper, run_paper

    assert run_paper(str(tmp_path)) == []  # no models there
    row = {
        "table": "4",
        "model": "fig11-desk1",
        "decoupled": True,
        "parts": 9,
        "problems": 2,
        "verdict": "disassemblable",
        "utests": 40,
        "simple_s": 0.5,
        "new_s": 0.05,
        "search_s": 0.2,
        "total_new_s": 0.25,
        "paper": PAPER["fig11-desk1"]["table4 decoupled"],
        "default_s": 0.01,
        "default_verdict": "disassemblable",
    }
    text = format_paper([row])
    assert "Table 4: complete disassembly" in text
    assert (
        "| fig11-desk1 (decoupled) | 2 problems of 9 | disassemblable | 40 | 0.50 | 0.050" in text
    )
    assert "| 118 | 1.24 | 0.10 | 0.54 |" in text


def _bench_row(table, model, decoupled=False, **kw):
    row = {
        "table": table,
        "model": model,
        "decoupled": decoupled,
        "order": "breadth",
        "verdict": "disassemblable",
        "utests": 100,
        "simple_s": 1.0,
        "new_s": 0.1,
        "total_new_s": 1.0,
        "default_s": 0.5,
    }
    row.update(kw)
    return row


def test_bench_paper_targets_read_the_rows():
    from assemblyplan.bench.paper import paper_targets

    rows = [
        _bench_row("4", "fig4-cube", simple_s=2.0, new_s=0.1, default_s=0.4),
        _bench_row("5", "fig4-cube", verdict="unknown", utests=400, total_new_s=120.0),
        _bench_row("4", "fig1b-bookcase", default_s=3.0, total_new_s=30.0),
        _bench_row("5", "fig1b-bookcase", verdict="unknown", utests=150, total_new_s=120.0),
        _bench_row("3", "fig11-desk2", verdict="interlocked", total_new_s=0.5, default_s=0.06),
        _bench_row("5", "fig11-desk2", verdict="unknown", total_new_s=120.0),
        _bench_row("4", "fig11-desk1", total_new_s=1.0, default_s=0.1),
        _bench_row("4", "fig11-desk1", True, total_new_s=0.2, default_s=0.1),
    ]
    met = {t["target"]: t["met"] for t in paper_targets(rows)}
    assert met["fig4-cube: complete disassembly in at most 1.3 s (paper 12.99 s / 10)"] is True
    bookcase = "fig1b-bookcase: complete disassembly in at most 2.67 s (paper 26.65 s / 10)"
    assert met[bookcase] is False  # 3.0 s by default, 30 s by D-nodes
    assert met["simple test at least 5 x the new one over a whole search (cube, Table 4)"]
    cells = "reduction cuts cells at least 3 x (Table 5 / Table 4 U-tests)"
    assert met[f"fig4-cube: {cells}"] is True  # at least 4 x, though cut by the limit
    assert met[f"fig1b-bookcase: {cells}"] is None  # cut by the limit below 3 x: undecided
    assert met["fig11-desk2: reduction at least 100 x faster (Table 5 / Table 3, new test)"]
    assert met["fig11-desk1: decoupling at least 10 x faster (Table 4, new test)"] is False


def test_an_unsearched_allowed_group_never_makes_an_interlocked_claim():
    """Left chamber open but allowed to stay together, right chamber closed: the decoupled
    groups alone would say nothing moves; the answer must still find the left block's way out,
    and then the right block is proved locked in: partial, not interlocked."""
    asm = _slots((False, True))
    asm = make_assembly("slots", 3, list(asm.parts), groups=[["frame", "L1"]])
    p = plan(asm)
    assert p.verdict == "partial" and p.verified
    assert p.tree is not None and p.tree.escape is not None


@pytest.mark.parametrize(
    "name", ["shell-window", "peg-in-hole", "paper/fig11-desk1", "voxel/burr-6p-7m"]
)
def test_touching_pairs_of_boxes_match_obstacle_by_obstacle(name):
    """The box path of touching_pairs (all obstacles at once) against the facet test of each
    obstacle."""
    from pathlib import Path

    from assemblyplan.io import load
    from assemblyplan.planners.decouple import touching_pairs

    path = Path(__file__).resolve().parents[1] / "examples" / f"{name}.json"
    system = compile_translational(load(str(path)))
    assert system.boxes is not None
    feas = system.tol.feasibility
    slow = {
        (ob.i, ob.j)
        for ob in system.obstacles
        if len(ob.rhs) and float((ob.rows @ system.start - ob.rhs).max()) <= feas
    }
    assert touching_pairs(system) == sorted(slow) and slow


def test_components_against_networkx():
    """The split strategies' components and articulation parts, against networkx on random
    graphs (networkx is the reference here; the planners do not import it)."""
    import random

    import networkx as nx

    from assemblyplan.planners.components import components

    rng = random.Random(7)
    for _ in range(200):
        names = [f"p{i}" for i in range(rng.randint(1, 12))]
        graph: dict[str, set[str]] = {n: set() for n in names}
        for a in names:
            for b in names:
                if a < b and rng.random() < 0.25:
                    graph[a].add(b)
                    graph[b].add(a)
        G = nx.Graph()
        G.add_nodes_from(names)
        G.add_edges_from((a, b) for a in graph for b in graph[a])
        ours = sorted(map(sorted, components(names, graph)))
        assert ours == sorted(sorted(c) for c in nx.connected_components(G))
        cut = {a for a in names if len(components(names, graph, {a})) > len(ours)}
        assert cut == set(nx.articulation_points(G))
