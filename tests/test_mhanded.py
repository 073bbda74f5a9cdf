"""The m-handed planner (paper §4.2): completeness on assemblies that are always separable,
agreement with a brute-force direction scan, invariances, and verified plans."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from assemblyplan.api import plan
from assemblyplan.budget import Budget
from assemblyplan.checker import verify
from assemblyplan.constraints.mhanded import compile_mhanded
from assemblyplan.planners.mhanded import plan_mhanded
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import make_assembly, planar_part


def sq(x, y, w=1.0, h=1.0):
    return [[x, y], [x + w, y], [x + w, y + h], [x, y + h]]


def voronoi_assembly(seed: int, n: int, shrink: float = 0.0):
    """Convex cells of a Voronoi diagram clipped to a box: touching convex parts (or, with
    ``shrink`` > 0, disjoint ones). Dawson: always separable by one one-shot motion."""
    rng = np.random.default_rng(seed)
    pts = shapely.MultiPoint(rng.random((n, 2)) * 10)
    box = shapely.box(0, 0, 10, 10)
    cells = shapely.get_parts(shapely.voronoi_polygons(pts, extend_to=box))
    parts = []
    for i, c in enumerate(cells):
        c = c.intersection(box)
        if shrink:
            c = shapely.affinity.scale(c, 1 - shrink, 1 - shrink, origin="centroid")
        ring = np.round(np.asarray(c.exterior.coords)[:-1], 9)
        parts.append(planar_part(f"P{i}", ring))
    return make_assembly(f"voronoi-{seed}", 2, parts)


@settings(max_examples=25)
@given(st.integers(0, 10**6), st.integers(2, 9))
def test_touching_convex_parts_are_always_separable(seed, n):
    asm = voronoi_assembly(seed, n)
    p = plan(asm, "mhanded")
    assert p.verdict == "disassemblable" and p.verified


@settings(max_examples=15)
@given(st.integers(0, 10**6), st.integers(2, 12))
def test_disjoint_convex_parts_are_separated_by_dawson(seed, n):
    asm = voronoi_assembly(seed, n, shrink=0.05)
    system = compile_mhanded(asm)
    assert all(pair.separated for pair in system.pairs)
    r = plan_mhanded(system)
    assert r.verdict == "disassemblable" and r.stats["decided_by"] == "dawson"
    assert r.stats["lp_calls"] == 0
    assert plan(asm, "mhanded").verified


def _escapes(asm, name, v) -> bool:
    """Brute force: does moving the part ``name`` alone along ``v`` separate it (verifier)?"""
    esc = dict.fromkeys(asm.names, (0.0, 0.0))
    esc[name] = (float(v[0]), float(v[1]))
    tree = PlanNode(asm.names, (dict.fromkeys(asm.names, (0.0, 0.0)),), esc)
    rest = tuple(n for n in asm.names if n != name)
    stuck = (rest,) if len(rest) > 1 else ()
    return verify(asm, Plan("disassemblable", tree, stuck=stuck)).ok


@pytest.mark.parametrize(
    ("name", "frame", "holes", "block", "expected"),
    [
        ("ring", sq(0, 0, 3, 3), [sq(1, 1)], sq(1, 1), "interlocked"),
        (
            "u-pocket",
            [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]],
            [],
            sq(1, 1, 1, 2),
            "disassemblable",
        ),
        (
            "l-pocket-two-moves",
            [[0, 0], [4, 0], [4, 4], [3, 4], [3, 1], [1, 1], [1, 2], [2, 2], [2, 4], [0, 4]],
            [],
            sq(1, 1),
            "interlocked",
        ),
        (
            "closed-l-pocket",
            [[0, 0], [5, 0], [5, 5], [0, 5]],
            [[[1, 1], [4, 1], [4, 4], [3, 4], [3, 2], [1, 2]]],
            sq(1, 1, 2, 1),
            "interlocked",
        ),
    ],
)
def test_two_part_verdicts_agree_with_a_direction_scan(name, frame, holes, block, expected):
    """For two parts the m-handed question is one direction; scan 720 of them (and the exact
    directions the planner found) with the independent verifier."""
    asm = make_assembly(name, 2, [planar_part("F", frame, holes), planar_part("B", block)])
    p = plan(asm, "mhanded")
    assert p.verdict == expected
    scan = [
        _escapes(asm, "B", (math.cos(t), math.sin(t)))
        for t in np.linspace(0, 2 * math.pi, 720, endpoint=False)
    ]
    if expected == "interlocked":
        assert not any(scan)
    else:
        assert p.verified
        assert _escapes(asm, "B", p.extra["velocities"]["B"])


def test_stacked_bars_need_one_hand_and_the_minimum_is_proved():
    asm = make_assembly("stack", 2, [planar_part(n, sq(0, i, 3, 1)) for i, n in enumerate("ABC")])
    p = plan(asm, "mhanded", min_hands=True)
    assert p.verdict == "disassemblable" and p.verified
    assert p.extra["min_hands"] == 1 and p.extra["min_hands_proved"]


def _transform(asm, f, rename=lambda n: n, reverse=False):
    parts = [
        planar_part(
            rename(p.name), [f(x) for x in poly.exterior], [[f(x) for x in h] for h in poly.holes]
        )
        for p in asm.parts
        for poly in p.polygons
    ]
    if reverse:
        parts = parts[::-1]
    return make_assembly(asm.name, 2, parts, base=rename(asm.base))


@settings(max_examples=10)
@given(st.integers(0, 10**6), st.integers(2, 7), st.floats(-50, 50), st.floats(-50, 50))
def test_rotation_translation_relabelling_keep_the_verdict(seed, n, dx, dy):
    asm = voronoi_assembly(seed, n)
    base = plan(asm, "mhanded")
    moved = _transform(asm, lambda p: (p[0] + dx, p[1] + dy))
    turned = _transform(asm, lambda p: (-p[1], p[0]))
    renamed = _transform(asm, lambda p: tuple(p), rename=lambda s: "x" + s[::-1], reverse=True)
    for other in (moved, turned, renamed):
        q = plan(other, "mhanded")
        assert q.verdict == base.verdict and q.verified == base.verified


def test_budget_gives_unknown_never_interlocked():
    # a row of separated and touching squares with many disjunctive pairs, a budget of one cell
    parts = [planar_part("F", sq(0, -1, 20, 1))] + [
        planar_part(f"B{i}", sq(2 * i, 0)) for i in range(6)
    ]
    asm = make_assembly("row", 2, parts)
    budget = Budget(cells=1)
    r = plan_mhanded(compile_mhanded(asm), budget=budget, heuristic=False, search="dnf")
    assert r.verdict in ("disassemblable", "unknown")
    if r.verdict == "unknown":
        assert r.reason == "cell_budget" and budget.spent == 2  # the second cell is refused
