"""The verifier sweeps the motions of a plan in batches: the faults it finds, and their order,
are those of sweeping every motion on its own."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from assemblyplan.api import plan
from assemblyplan.checker import walk
from assemblyplan.checker.walk import verify
from assemblyplan.io import load
from assemblyplan.plans import PlanNode

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "voxel" / "cage-8p-6m.json"


def _reversed(node: PlanNode) -> PlanNode:
    """Every escape turned round (through the parts), and every last waypoint of a longer path
    moved (its children no longer start where it ends): faults of motions and of structure,
    interleaved in the walk."""
    assert node.escape is not None
    escape = {n: tuple(-x for x in v) for n, v in node.escape.items()}
    children = tuple(_reversed(c) for c in node.children)
    path = node.path
    if len(path) > 1:
        far = {n: tuple(x + 0.5 for x in v) for n, v in path[-1].items()}
        path = (*path[:-1], far)
    return replace(node, path=path, escape=escape, children=children)


def test_batches_find_the_faults_of_one_motion_at_a_time(monkeypatch: pytest.MonkeyPatch) -> None:
    asm = load(str(EXAMPLE))
    good = plan(asm)
    assert good.verified and good.tree is not None
    bad = replace(good, tree=_reversed(good.tree))
    batched = verify(asm, bad)
    monkeypatch.setattr(walk, "SWEEP_BATCH", 1)  # every motion swept when it is queued
    alone = verify(asm, bad)
    assert len(batched.failures) >= 5
    assert batched.failures == alone.failures
    assert batched.steps_checked == alone.steps_checked
    assert verify(asm, good).ok
