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


def _preorder(node: PlanNode) -> list[PlanNode]:
    return [node, *(n for c in node.children for n in _preorder(c))]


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
    # in walk order: node by node (depth first), each node's start before its motions
    assert bad.tree is not None
    order = {f"node ({', '.join(n.parts)})": t for t, n in enumerate(_preorder(bad.tree))}
    keys = [(order[f.split(", waypoint")[0].split(", step")[0].split(", escape")[0]],
             0 if "waypoint 0: does not start" in f else 1) for f in batched.failures]  # fmt: skip
    assert keys == sorted(keys) and len({k[0] for k in keys}) >= 5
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


@pytest.mark.parametrize("seed", range(6))
def test_pieces_set_aside_by_the_parts_boxes_never_penetrate(seed: int) -> None:
    """The penetration of pairs of parts equals the deepest over every pair of their pieces
    (none set aside), on random unions of boxes moved at random."""
    rng = np.random.default_rng(seed)
    parts = []
    for n in range(4):
        lo = rng.integers(-3, 3, size=(int(rng.integers(1, 7)), 3)).astype(float)
        hi = lo + rng.integers(1, 3, size=lo.shape)
        parts.append(spatial_part(f"P{n}", boxes=np.hstack([lo, hi]).tolist()))
    vt = VerifyTolerance.of()
    geo = SpatialGeometry.of_boxes(parts, vt)
    assert geo is not None
    pi, pj = (x.astype(np.intp) for x in np.triu_indices(4, 1))
    pi, pj = np.tile(pi, 20), np.tile(pj, 20)
    r0 = rng.uniform(-4, 4, size=(len(pi), 3))
    r1 = r0 + rng.uniform(-3, 3, size=r0.shape) * rng.integers(0, 2, size=r0.shape)
    got = geo.penetration(pi, pj, r0, r1, 1e-9)
    want = np.full(len(pi), -np.inf)
    for p in range(len(pi)):
        shift = geo.centre[pi[p]] - geo.centre[pj[p]]
        a = np.arange(geo.start[pi[p]], geo.start[pi[p] + 1])
        b = np.arange(geo.start[pj[p]], geo.start[pj[p] + 1])
        aa, bb = np.repeat(a, len(b)), np.tile(b, len(a))
        d = geo.pieces.depths(aa, bb, np.tile(r0[p] + shift, (len(aa), 1)),
                              np.tile(r1[p] + shift, (len(aa), 1)), -np.inf)  # fmt: skip
        want[p] = d.max()
    hit = want > 1e-9
    assert hit.sum() >= 10 and (~hit).sum() >= 10
    assert np.allclose(got[hit], want[hit], rtol=0, atol=1e-12)
    assert np.all(got[~hit] <= 1e-9)
