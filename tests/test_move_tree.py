"""The complete disassembly of orthogonal assemblies in one frame (planners/move_tree.py).

Every subassembly is searched in the frame of the whole assembly, by one call into the compiled
search. These tests take each node of such a tree and search its parts again, compiled on
their own from where the tree leaves them (the route of every non-orthogonal assembly), and
check that the tree stops where it must: at the first group proved stuck, with its
certificate, or when the budget is gone, with its reason.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import plan
from assemblyplan.budget import Budget
from assemblyplan.checker.moves_certificate import check_closed_moves
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.io import load
from assemblyplan.planners.complete import simplify_path
from assemblyplan.planners.move_tree import disassemble_moves, in_one_frame
from assemblyplan.planners.moves import search_moves
from assemblyplan.plans import PlanNode
from assemblyplan.problem import Assembly, make_assembly, spatial_part

VOXEL = Path(__file__).resolve().parents[1] / "examples" / "voxel"

SHELL = [
    [0, 0, 0, 4, 4, 1], [0, 0, 3, 4, 4, 4], [0, 0, 1, 1, 4, 3], [1, 0, 1, 3, 1, 3],
    [1, 3, 1, 3, 4, 3], [3, 0, 1, 4, 1, 3], [3, 3, 1, 4, 4, 3], [3, 1, 1, 4, 3, 3],
]  # fmt: skip
"""A closed shell with a cavity of side 2 (the window of ``moves.py`` shut)."""


def _shut_and_free(groups: tuple[tuple[str, ...], ...] = ()) -> Assembly:
    """A cube shut in a shell, and a free block beside them: the block comes off, the rest is
    stuck."""
    parts = [
        spatial_part("shell", boxes=SHELL),
        spatial_part("cube", boxes=[[1, 1, 1, 2, 2, 2]]),
        spatial_part("block", boxes=[[4, 0, 0, 5, 1, 1]]),
    ]
    asm = make_assembly("shut", 3, parts)
    if groups:
        from dataclasses import replace

        asm = replace(asm, groups=groups)
    return asm


def _random_stack(seed: int) -> Assembly:
    """Slabs of random boxes stacked in a tray with posts: groups that slide out in turn."""
    rng = np.random.default_rng(seed)
    parts = [spatial_part("tray", boxes=[[0, 0, 0, 6, 6, 1], [0, 0, 1, 1, 1, 5]])]
    for level in range(1, 5):
        x0 = int(rng.integers(1, 3))
        boxes = [[x0, 1, level, x0 + int(rng.integers(2, 4)), 5, level + 1]]
        if rng.random() < 0.5:
            boxes.append([x0, 5, level, x0 + 1, 6, level + 1])  # a hook round the next slab
        parts.append(spatial_part(f"slab{level}", boxes=boxes))
    return make_assembly(f"stack-{seed}", 3, parts)


def _nodes(node: PlanNode) -> list[PlanNode]:
    out = [node]
    for child in node.children:
        out.extend(_nodes(child))
    return out


def _searched_alone(asm: Assembly, node: PlanNode) -> list[dict[str, tuple[float, ...]]]:
    """The node's path found again: its parts compiled on their own where the node starts."""
    sub = asm.subassembly(list(node.parts))
    system = compile_translational(sub, offsets=dict(node.path[0]))
    r = search_moves(system)
    assert r.verdict == "disassemblable"
    points = simplify_path(r.path, system.tol)
    return [
        {n: tuple(o) for n, o in zip(sub.names, system.offsets(p).tolist(), strict=True)}
        for p in points
    ]


def _cases() -> list[Assembly]:
    names = ["cage-5p-12m", "cage-6p-22m", "cage-8p-16m", "burr-6p-7m"]
    return [load(str(VOXEL / f"{n}.json")) for n in names] + [_random_stack(s) for s in range(6)]


@pytest.mark.parametrize("asm", _cases(), ids=lambda a: a.name)
def test_every_node_is_the_search_of_its_parts_compiled_alone(asm: Assembly) -> None:
    system = compile_translational(asm)
    assert in_one_frame(system)
    out = disassemble_moves(system, asm.groups)
    assert out.stuck == [] and out.stats["searches"] == len(_nodes(out.node))
    for node in _nodes(out.node):
        alone = _searched_alone(asm, node)
        assert len(alone) == len(node.path), node
        for got, want in zip(node.path, alone, strict=True):
            for name in node.parts:
                assert np.allclose(got[name], want[name], rtol=0, atol=1e-9), (node, name)


def test_a_group_proved_stuck_ends_the_tree_with_its_certificate() -> None:
    asm = _shut_and_free()
    out = disassemble_moves(compile_translational(asm))
    assert out.node.groups() == [["shell", "cube"], ["block"]]
    assert out.stuck == [("shell", "cube")] and out.proved == [("shell", "cube")]
    assert out.undecided == [] and out.uncertified == []
    (cert,) = out.certificates
    assert cert["parts"] == ["shell", "cube"] and cert["base"] == "shell"
    assert len(cert["configurations"]) == 8
    assert check_closed_moves(asm, cert) == []
    assert plan(asm).verdict == "partial"


def test_parts_that_may_stay_together_are_not_searched() -> None:
    asm = _shut_and_free(groups=(("shell", "cube"),))
    out = disassemble_moves(compile_translational(asm), asm.groups)
    assert out.stuck == [] and out.node.children == () and out.stats["searches"] == 1


@pytest.mark.parametrize("cells", [1, 5, 10, 11, 14, 20, 30, 40, 47, 48, 100])
def test_a_cell_budget_leaves_the_rest_undecided(cells: int) -> None:
    """``cage-8p-6m``: the first separation expands 10 configurations, the whole tree 48 in 7
    searches; a budget between the two runs out in some subassembly."""
    asm = load(str(VOXEL / "cage-8p-6m.json"))
    system = compile_translational(asm)
    whole = disassemble_moves(system)
    assert (whole.root.stats["nodes"], whole.stats["nodes"]) == (10, 48)
    budget = Budget(cells=cells)
    out = disassemble_moves(system, budget=budget)
    assert budget.spent <= cells + 1  # the configuration one too many is the one not expanded
    assert budget.spent == min(out.stats["nodes"], cells + 1) or budget.spent == cells + 1
    if cells < 10:
        assert out.root.verdict == "unknown"
        assert out.reason == "cell_budget" and out.undecided == [asm.names]
    elif cells < 48:
        assert out.root.verdict == "disassemblable"
        assert out.stuck and out.stuck == out.undecided  # nothing proved: the budget stopped it
        assert out.reason == "cell_budget" and out.proved == []
        searched = [n.parts for n in _nodes(out.node)]
        assert searched == [n.parts for n in _nodes(whole.node)][: len(searched)]
    else:
        assert out.stuck == [] and out.reason is None
        assert [n.parts for n in _nodes(out.node)] == [n.parts for n in _nodes(whole.node)]
    result = plan(asm, budget_cells=cells, peeling=False, decoupling=False)
    assert result.verdict == ("disassemblable" if cells >= 48 else "unknown")
    assert result.verified == (cells >= 10)  # a plan tree from the first separation on


# -- sub-problems derived from the whole (constraints/translational.py, restrict) ------------


@pytest.mark.parametrize("seed", range(6))
def test_a_derived_subsystem_is_the_compiled_one(seed: int) -> None:
    """The subassembly's system derived from the whole equals its own compilation, in user
    units (the derived one keeps the whole's frame), and the move search finds the same path."""
    from dataclasses import replace

    from assemblyplan.constraints.translational import restrict

    rng = np.random.default_rng(seed)
    asm = _random_stack(seed)
    whole = compile_translational(asm)
    names = list(asm.names)
    parts = sorted(rng.choice(len(names), size=int(rng.integers(2, len(names) + 1)), replace=False))
    base = int(rng.choice(parts))
    offsets = {names[i]: tuple(rng.integers(-1, 2, size=3).tolist()) for i in parts}
    derived = restrict(whole, parts, base, offsets)
    assert derived is not None
    sub = replace(asm.subassembly([names[i] for i in parts]), base=names[base])
    compiled = compile_translational(sub, offsets)
    assert (derived.names, derived.base, derived.columns, derived.d) == (
        compiled.names, compiled.base, compiled.columns, compiled.d,
    )  # fmt: skip
    s, c = derived.scale, compiled.scale
    assert np.allclose(derived.start * s, compiled.start * c, rtol=0, atol=1e-12)
    assert np.allclose(derived.fixed * s, compiled.fixed * c, rtol=0, atol=1e-12)
    assert len(derived.obstacles) == len(compiled.obstacles)
    for got, want in zip(derived.obstacles, compiled.obstacles, strict=True):
        assert (got.i, got.j, got.piece_i, got.piece_j) == (
            want.i,
            want.j,
            want.piece_i,
            want.piece_j,
        )
        assert np.array_equal(got.normals, want.normals) and np.array_equal(got.rows, want.rows)
        assert np.allclose(got.offsets * s, want.offsets * c, rtol=0, atol=1e-12)
        assert np.allclose(got.rhs * s, want.rhs * c, rtol=0, atol=1e-12)
    assert derived.boxes is not None and compiled.boxes is not None
    for x, y in zip(derived.boxes, compiled.boxes, strict=True):
        assert np.allclose(x * s, y * c, rtol=0, atol=1e-12)
    a, b = search_moves(derived), search_moves(compiled)
    assert a.verdict == b.verdict
    assert len(a.path) == len(b.path)
    for p, q in zip(a.path, b.path, strict=True):
        assert np.allclose(derived.offsets(p), compiled.offsets(q), rtol=0, atol=1e-9)


def test_only_systems_of_boxes_are_derived() -> None:
    from assemblyplan.constraints.translational import restrict
    from assemblyplan.overlap import Overlap

    asm = _random_stack(0)
    tilted = spatial_part("wedge", [[[0, 0, 9], [2, 0, 9], [0, 2, 9], [0, 0, 11]]])
    mixed = make_assembly("mixed", 3, [*asm.parts, tilted])
    assert restrict(compile_translational(mixed), [0, 1], 0) is None
    from dataclasses import replace

    allowed = replace(asm, overlap=Overlap(0.01))
    assert restrict(compile_translational(allowed), [0, 1], 0) is None
    assert restrict(compile_translational(asm), [0, 1], 0) is not None


class _Interrupt(Budget):
    """A budget whose check raises KeyboardInterrupt at its ``after``-th call: Ctrl-C as the
    compiled tree sees it (Python raises it in the tick between chunks of configurations)."""

    def __init__(self, after: int) -> None:
        super().__init__()
        self.after, self.calls = after, 0

    def check(self) -> None:
        self.calls += 1
        if self.calls >= self.after:
            raise KeyboardInterrupt
        super().check()


@pytest.mark.parametrize("after", [1, 3, 6])
def test_ctrl_c_in_the_tree_reaches_the_caller_and_the_frame_stays_sound(after: int) -> None:
    asm = load(str(VOXEL / "cage-8p-6m.json"))
    system = compile_translational(asm)
    with pytest.raises(KeyboardInterrupt):
        disassemble_moves(system, budget=_Interrupt(after))
    again = disassemble_moves(system)  # the same compiled frame, searched again
    assert again.stuck == [] and again.stats["nodes"] == 48


def test_a_time_limit_gone_at_the_start_answers_unknown_with_its_reason() -> None:
    import time

    asm = load(str(VOXEL / "cage-8p-16m.json"))
    budget = Budget(time_limit=0.001)
    system = compile_translational(asm)
    time.sleep(0.002)
    out = disassemble_moves(system, budget=budget)
    assert out.root.verdict == "unknown" and out.reason == "time_limit"
    assert out.undecided == [asm.names] and out.stats["nodes"] == 0


def test_a_stuck_group_too_large_for_a_certificate_is_proved_uncertified(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from assemblyplan.planners import moves

    monkeypatch.setattr(moves, "CERTIFICATE_LIMIT", 7)  # the shut cube has 8 places
    out = disassemble_moves(compile_translational(_shut_and_free()))
    assert out.proved == [("shell", "cube")]
    assert out.certificates == [] and out.uncertified == [("shell", "cube")]
