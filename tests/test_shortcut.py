"""Shortcuts of cell paths (planners/shortcut.py): the box and facet tests agree, sampled
points inside obstacles are never passed as free, and shortcut plans verify."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import load, plan
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners.shortcut import segment_free, shortcut_path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _deep_inside(system, x, eps):
    """Whether configuration ``x`` lies inside some obstacle by more than ``eps``."""
    return any(float((ob.rows @ x - ob.rhs).max()) < -eps for ob in system.obstacles)


@pytest.mark.parametrize("name", ["cage-4p-8m", "cage-3p-5m"])
def test_box_and_facet_tests_agree_and_never_pass_a_sampled_collision(name):
    system = compile_translational(load(str(EXAMPLES / "burr" / f"{name}.xmpuzzle")))
    facets = replace(system, boxes=None)  # the same obstacles, tested facet by facet
    rng = np.random.default_rng(1)
    seen = {True: 0, False: 0}
    D = system.dimension
    for n in range(80):
        a = system.start.copy()  # from the start, one part (or two) moves
        b = a.copy()
        for _ in range(1 + n % 2):
            part = int(rng.integers(system.d // D))
            step = rng.normal(0, 0.3, D) * (rng.random(D) < 0.5)
            b[part * D : part * D + D] += step
        free = segment_free(system, a, b, eps=0.0)
        assert free == segment_free(facets, a, b, eps=0.0)
        seen[free] += 1
        if free:
            for t in np.linspace(0, 1, 41):
                assert not _deep_inside(system, a + t * (b - a), 1e-9)
    assert seen[True] and seen[False]


def test_depth_first_plans_are_shortcut_and_verified():
    asm = load(str(EXAMPLES / "burr" / "cage-4p-8m.xmpuzzle"))
    system = compile_translational(asm)
    p = plan(asm, "dnodes", order="depth")
    assert p.verdict == "disassemblable" and p.verified
    waypoints = len(p.tree.path)
    from assemblyplan.planners.floorgraph import search_pairs

    raw = search_pairs(system, order="depth").path
    assert waypoints <= len(shortcut_path(system, raw)) <= len(raw)
