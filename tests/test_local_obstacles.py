"""Local computation of constraints (paper §5.4): box trees, Gauss-map facets, lazy obstacles.

Every piece is checked against a plain reference: the tree's pairs against all pairs compared,
the Gauss-map facets against qhull's hull of the vertex differences, and a search that builds
obstacles as it reaches them against the one that builds them all first (same verdicts on every
general example, fewer obstacles built on the bolted plate, every plan verified).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from assemblyplan.bench.mesh_family import bolted_plate
from assemblyplan.constraints import translational as ct
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.geometry.bvh import BoxTree, overlapping_pairs
from assemblyplan.geometry.gauss_map import gauss_map, minkowski_halfspaces
from assemblyplan.geometry.obstacles import obstacle_halfspaces
from assemblyplan.io import load
from assemblyplan.planners.moves import is_orthogonal
from assemblyplan.planners.translational import search
from assemblyplan.problem import make_assembly, spatial_part

ROOT = Path(__file__).resolve().parents[1]
GENERAL = sorted((ROOT / "examples/general").glob("*.expected.json"))


def _brute(alo, ahi, blo, bhi, qlo, qhi):
    hit = np.all(alo[:, None] + qlo <= bhi[None], axis=2) & np.all(
        blo[None] <= ahi[:, None] + qhi, axis=2
    )
    return sorted(map(tuple, np.argwhere(hit).tolist()))


@pytest.mark.parametrize("n", [1, 2, 3, 7, 64, 500])
def test_tree_pairs_are_the_overlapping_pairs(n) -> None:
    rng = np.random.default_rng(n)
    alo = rng.random((n, 3)) * 10
    ahi = alo + rng.random((n, 3))
    blo = rng.random((n + 3, 3)) * 10
    bhi = blo + rng.random((n + 3, 3)) * 2
    ta, tb = BoxTree.of(alo, ahi), BoxTree.of(blo, bhi)
    assert len(ta) == n and sorted(ta.item[ta.item >= 0].tolist()) == list(range(n))
    for qlo, qhi in [
        (np.zeros(3), np.zeros(3)),
        (np.array([-0.5, -0.5, 0.0]), np.array([0.5, 0.5, 3.0])),
        (np.array([-np.inf, 0.0, 0.0]), np.array([np.inf, 0.0, 0.0])),
        (np.array([0.3, 0.3, 0.3]), np.array([0.2, 0.2, 0.2])),  # an empty (inverted) box
    ]:
        pairs, tests = overlapping_pairs(ta, tb, qlo, qhi)
        assert [tuple(p) for p in pairs.tolist()] == _brute(alo, ahi, blo, bhi, qlo, qhi)
        assert tests >= 1


def test_tree_refuses_no_boxes() -> None:
    with pytest.raises(ValueError, match="n >= 1"):
        BoxTree.of(np.zeros((0, 3)), np.zeros((0, 3)))


def _same_facets(N1, c1, N2, c2) -> None:
    assert N1.shape == N2.shape
    dist, k = cKDTree(N2).query(N1)
    assert dist.max() < 1e-9 and len(set(k.tolist())) == len(N1)
    assert np.abs(c1 - c2[k]).max() < 1e-9


def _rotation(rng) -> np.ndarray:
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return q


def _prism(n: int, r: float, z0: float, z1: float, phase: float = 0.0) -> np.ndarray:
    t = phase + 2 * np.pi * np.arange(n) / n
    ring = np.column_stack([r * np.cos(t), r * np.sin(t)])
    return np.vstack([np.column_stack([ring, np.full(n, z)]) for z in (z0, z1)])


@pytest.mark.parametrize("seed", range(40))
def test_gauss_map_facets_are_qhulls(seed) -> None:
    rng = np.random.default_rng(seed)
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 2) for z in (0, 1)], dtype=float)
    shapes = [
        rng.normal(size=(rng.integers(4, 25), 3)) * rng.random(3),  # random hulls
        cube,  # parallel edges and facets
        cube @ _rotation(rng),
        _prism(int(rng.integers(3, 40)), 1.0, 0.0, 1.0),
        _prism(int(rng.integers(3, 40)), 0.5, 0.2, 2.0, phase=0.1),
    ]
    A = shapes[seed % len(shapes)]
    B = shapes[(seed // len(shapes)) % len(shapes)] + rng.normal(size=3)
    N1, c1 = obstacle_halfspaces(A, B)
    N2, c2 = minkowski_halfspaces(gauss_map(B), gauss_map(A).negated())
    _same_facets(N1, c1, N2, c2)
    assert not N2.flags.writeable


def test_gauss_map_needs_3d() -> None:
    with pytest.raises(ValueError, match="3D"):
        gauss_map(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))


@pytest.mark.parametrize("expected", GENERAL, ids=lambda p: p.name.removesuffix(".expected.json"))
def test_local_search_agrees_with_the_eager_one(expected) -> None:
    asm = load(str(expected).replace(".expected.json", ".json"))
    eager = search(compile_translational(asm, local=False))
    lazy_system = compile_translational(asm, local=True)
    lazy = search(lazy_system)
    whole = json.loads(expected.read_text())["verdict"]  # partial: a first separation exists
    assert (
        lazy.verdict
        == eager.verdict
        == ("interlocked" if whole == "interlocked" else "disassemblable")
    )
    counts = lazy.stats["local"]
    assert counts["built"] == len(lazy_system.obstacles) <= eager.stats["obstacles"]
    assert counts["piece_pairs"] >= counts["built"] and counts["bv_tests"] > 0


def _bolted(n: int):
    parts = []
    for name, V, F in bolted_plate(n):
        from assemblyplan.geometry.mesh_solid import mesh_pieces

        parts.append(spatial_part(name, convex_pieces=mesh_pieces(V, F)))
    return make_assembly(f"bolted-{n}", 3, parts)


def test_bolted_plate_builds_only_what_the_cells_reach() -> None:
    asm = _bolted(24)
    system = compile_translational(asm, local=True)
    r = search(system)
    assert r.verdict == "disassemblable"
    u = r.direction.reshape(-1, 3)
    moving = [k for k in range(4) if np.linalg.norm(u[k]) > 0]
    assert moving and all(u[k][2] > 0 and abs(u[k][0]) + abs(u[k][1]) < 1e-9 for k in moving)
    pieces = [len(p.pieces) for p in asm.parts]
    every = sum(a * b for k, a in enumerate(pieces) for b in pieces[k + 1 :])
    assert r.stats["local"]["built"] == len(system.obstacles) < every / 2  # most are far


def test_local_systems_are_never_planned_as_orthogonal() -> None:
    """A local system's obstacles are not all known: the group-move search must not run on
    it (it would see no obstacles), even when every piece is a box."""
    row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABC")]
    asm = make_assembly("row", 3, row)
    assert is_orthogonal(compile_translational(asm, local=False))
    lazy = compile_translational(asm, local=True)
    assert not is_orthogonal(lazy)
    assert search(lazy).verdict == "disassemblable"


def test_front_door_plans_locally_and_verifies(monkeypatch) -> None:
    pytest.importorskip("trimesh")
    from assemblyplan.api import plan

    monkeypatch.setattr(ct, "LOCAL_PAIRS", 0)  # every non-box system builds locally
    p = plan(_bolted(12), "translational", time_limit=120)
    assert p.verdict.value == "disassemblable" and p.verified
    first = p.extra["first_separation"]
    assert first["local"]["built"] == first["obstacles"] > 0


def test_bench_scale_prints_its_table(capsys) -> None:
    pytest.importorskip("trimesh")
    from assemblyplan.cli import main

    assert main(["bench", "meshes", "--scale", "8", "--time-limit", "120"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "bv tests" in lines[0] and "all pairs" in lines[0]
    row = lines[2].split()
    assert row[:2] == ["bolted-plate-8", "5"] and "disassemblable" in row and "yes" in row


def test_bench_scale_refuses_bad_sides(capsys) -> None:
    from assemblyplan.cli import main

    assert main(["bench", "meshes", "--scale", "3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--scale" in err[0] and "'3'" in err[0]


def test_part_facets_are_the_obstacle_in_place() -> None:
    """The facets a part keeps (about the parts' centres) are the obstacle of the pieces where
    they stand, and the touching test of the load check reads them."""
    rng = np.random.default_rng(5)
    A = spatial_part("A", convex_pieces=[_prism(9, 1.0, 0.0, 1.0) + np.array([3.0, 1.0, 0.0])])
    B = spatial_part("B", convex_pieces=[rng.normal(size=(12, 3)) + np.array([5.0, 1.0, 0.5])])
    N, c = A.facets(0, B, 0)
    N0, c0 = obstacle_halfspaces(A.pieces[0], B.pieces[0])
    _same_facets(N, c + N @ (B.centre - A.centre), N0, c0)
    assert A.facets(0, B, 0)[0] is N  # made once
    assert len(A.normals(0)) == 11  # 9 sides, 2 ends
