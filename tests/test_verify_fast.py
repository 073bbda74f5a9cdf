"""The verifier's shortcuts give its general answers: motions swept in batches find the faults,
in order, of sweeping each motion on its own; the geometry of box parts built at once is the
geometry built piece by piece."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import plan
from assemblyplan.checker import walk
from assemblyplan.checker.spatial import SpatialGeometry
from assemblyplan.checker.thresholds import VerifyTolerance
from assemblyplan.checker.walk import verify
from assemblyplan.io import load
from assemblyplan.plans import PlanNode
from assemblyplan.problem import Part, spatial_part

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


def _same(a: SpatialGeometry, b: SpatialGeometry) -> None:
    for name in ("verts", "normals", "edges", "nv", "nf", "ne", "lo", "hi"):
        assert np.array_equal(getattr(a.pieces, name), getattr(b.pieces, name)), name
    for name in ("start", "centre", "size", "llo", "lhi"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert len(a.solids) == len(b.solids)
    for x, y in zip(a.solids, b.solids, strict=True):
        assert len(x) == len(y) and all(np.array_equal(p, q) for p, q in zip(x, y, strict=True))


@pytest.mark.parametrize("seed", range(8))
def test_box_parts_build_the_geometry_of_their_pieces(seed: int) -> None:
    rng = np.random.default_rng(seed)
    parts = []
    for n in range(int(rng.integers(1, 6))):
        lo = rng.integers(-5, 5, size=(int(rng.integers(1, 5)), 3)).astype(float)
        hi = lo + rng.integers(1, 4, size=lo.shape)
        if seed % 2:
            lo, hi = lo * 0.37 + 0.1, hi * 0.37 + 0.1  # off the integers
        parts.append(spatial_part(f"P{n}", boxes=np.hstack([lo, hi]).tolist()))
    vt = VerifyTolerance.of()
    fast = SpatialGeometry.of_boxes(parts, vt)
    assert fast is not None
    general, problems = SpatialGeometry.of_pieces(parts, vt)
    assert problems == []
    _same(fast, general)


def test_pieces_that_are_not_boxes_take_the_general_way() -> None:
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    vt = VerifyTolerance.of()
    tilted = cube.copy()
    tilted[7] += [0.5, 0.0, 0.0]  # one corner pulled out: no longer a box
    twice = cube.copy()
    twice[7] = twice[6]  # a corner twice: not the 8 corners
    flat = cube * [1, 1, 0]  # no volume
    for piece in (tilted, twice, flat, cube[:6]):
        parts = [Part("A", 3, (cube,)), Part("B", 3, (piece + np.array([2.0, 0.0, 0.0]),))]
        assert SpatialGeometry.of_boxes(parts, vt) is None
    assert SpatialGeometry.of_boxes([Part("A", 3, (cube,)), Part("B", 3, (cube + 2,))], vt)
