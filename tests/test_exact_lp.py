"""The exact rational feasibility solve (issue 13: degenerate contacts are decided, not left
``unknown``): against the enumeration oracle, on gaps below every tolerance, and under its
pivot and time limits."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from assemblyplan.lp.exact import (
    check_exact_farkas,
    check_exact_point,
    exact_cone,
    exact_feasibility,
)
from assemblyplan.lp.status import LPStatus
from exact_oracle import cone_nontrivial, polyhedron_nonempty


def _decided(A, b, E=None, e=None):
    r = exact_feasibility(A, b, E, e)
    if r.status is LPStatus.FEASIBLE:
        assert r.point is not None and check_exact_point(A, b, E, e, r.point)
    elif r.status is LPStatus.INFEASIBLE:
        assert r.farkas is not None and check_exact_farkas(A, b, E, e, *r.farkas)
    return r


@settings(max_examples=150, derandomize=True)
@given(
    st.integers(1, 4),
    st.lists(st.lists(st.integers(-3, 3), min_size=5, max_size=5), min_size=1, max_size=7),
    st.lists(st.lists(st.integers(-2, 2), min_size=5, max_size=5), max_size=2),
)
def test_agrees_with_the_enumeration_oracle(d, rows, eq_rows):
    M = np.array(rows, dtype=float)
    A, b = M[:, :d], M[:, 4]
    E = np.array(eq_rows, dtype=float).reshape(-1, 5)
    Ae, be = E[:, :d], E[:, 4]
    r = _decided(A, b, Ae, be)
    expected, _ = polyhedron_nonempty(A, b, Ae, be, d=d)
    assert r.status is (LPStatus.FEASIBLE if expected else LPStatus.INFEASIBLE)


@pytest.mark.parametrize("gap", [1e-300, 1e-30, 1e-12, 1e-7])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_gaps_below_every_tolerance_are_decided(gap, sign):
    """A slanted wedge ``y >= 0.7 x``, ``y <= 0.7 x - s*gap``, ``x >= 0``: empty by ``gap`` for
    ``s = 1``, a sliver for ``s = -1`` (then nonempty)."""
    A = np.array([[-0.7, 1.0], [0.7, -1.0], [1.0, 0.0]])
    b = np.array([0.0, sign * gap, 0.0])
    r = _decided(A, b)
    assert r.status is (LPStatus.INFEASIBLE if sign > 0 else LPStatus.FEASIBLE)


def test_degenerate_contact_cell_of_a_v_notch():
    """Unit rows of a V-notch at its apex (both flanks through the origin, a margin row that
    asks for depth 1e-6 into the obstacle): empty exactly, although a float solver with
    tolerance 1e-7 finds "points"."""
    s = np.sqrt(0.5)
    A = np.array([[s, s], [-s, s], [0.0, -1.0]])
    b = np.array([0.0, 0.0, 1e-6])  # above both flanks and 1e-6 below the apex
    assert _decided(A, b).status is LPStatus.INFEASIBLE
    b = np.array([0.0, 0.0, -1e-6])
    assert _decided(A, b).status is LPStatus.FEASIBLE


def test_equalities_and_zero_rows():
    A = np.array([[1.0, 0.0], [0.0, 0.0]])
    r = _decided(A, np.array([1.0, 0.0]), np.array([[0.0, 1.0]]), np.array([5.0]))
    assert r.status is LPStatus.FEASIBLE and r.point is not None and r.point[1] == 5
    r = _decided(A, np.array([1.0, 2.0]))  # 0 >= 2
    assert r.status is LPStatus.INFEASIBLE
    r = _decided(np.zeros((1, 2)), np.zeros(1), np.array([[0.0, 0.0]]), np.array([1.0]))
    assert r.status is LPStatus.INFEASIBLE  # 0 = 1


def test_limits_give_unknown_not_an_answer():
    A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]])
    b = np.array([0.0, 0.0, -1.0])
    r = exact_feasibility(A, b, None, None, max_pivots=0)
    assert r.status is LPStatus.UNKNOWN and not r.time_limited and r.point is None
    r = exact_feasibility(A, b, None, None, deadline=0.0, clock=lambda: 1.0)
    assert r.status is LPStatus.UNKNOWN and r.time_limited and r.farkas is None


def test_the_exact_checks_can_fail():
    from fractions import Fraction as F

    A, b = [[1.0], [-1.0]], [0.0, 0.0]
    assert not check_exact_farkas(A, b, None, None, (F(1), F(1)), ())  # gap 0 proves nothing
    assert not check_exact_farkas(A, [0.0, 1.0], None, None, (F(1), F(-1)), ())  # y < 0
    assert not check_exact_point(A, [0.0, 1e-300], None, None, (F(0),))


def _cone_checked(A, E=None):
    from fractions import Fraction as F

    r = exact_cone(A, E)
    A = np.asarray(A, float)
    if r.status is LPStatus.FEASIBLE:
        u = r.direction
        assert u is not None and any(u)
        assert all(sum(F(a) * v for a, v in zip(row, u, strict=True)) >= 0 for row in A.tolist())
    elif r.status is LPStatus.INFEASIBLE:
        assert r.z is not None and all(v > 0 for v in r.z)
        cols = [sum((F(row[k]) * z for row, z in zip(A.tolist(), r.z, strict=True)), F(0))
                for k in range(A.shape[1])]  # fmt: skip
        if E is not None:
            for row, w in zip(np.asarray(E, float).tolist(), r.w, strict=True):
                cols = [c + F(a) * w for c, a in zip(cols, row, strict=True)]
        assert not any(cols)
    return r


@settings(max_examples=150, derandomize=True)
@given(
    st.integers(1, 4),
    st.lists(st.lists(st.integers(-3, 3), min_size=4, max_size=4), min_size=1, max_size=7),
    st.lists(st.lists(st.integers(-2, 2), min_size=4, max_size=4), max_size=1),
)
def test_the_exact_cone_agrees_with_the_enumeration_oracle(d, rows, eq_rows):
    A = np.array(rows, dtype=float)[:, :d]
    E = np.array(eq_rows, dtype=float).reshape(-1, 4)[:, :d]
    r = _cone_checked(A, E if len(E) else None)
    expected, _ = cone_nontrivial(A, E, d=d)
    assert r.status is (LPStatus.FEASIBLE if expected else LPStatus.INFEASIBLE)


def test_a_cone_open_by_one_part_in_10_to_the_300_is_unbounded():
    assert _cone_checked([[1.0, 0.0], [-1.0, 1e-300]]).status is LPStatus.FEASIBLE
    assert _cone_checked([[1.0, 0.0], [-1.0, 1e-300], [0.0, -1.0]]).status is LPStatus.INFEASIBLE


def test_the_cell_oracle_decides_cones_the_lp_leaves_undecided():
    """With a solver that answers nothing, the D-node search's unboundedness question is still
    decided (exactly), not raised as undecided."""
    from assemblyplan.constraints.cells import LPCells
    from assemblyplan.constraints.translational import compile_translational
    from assemblyplan.problem import make_assembly, planar_part
    from test_lp import UnknownBackend

    asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [2, 0], [2, 1], [0, 1]]),
                                   planar_part("B", [[0, 1], [2, 1], [1, 2]])])  # fmt: skip
    cells = LPCells(compile_translational(asm), UnknownBackend())
    up = np.array([[0.0, 1.0]])  # B above A: the cone p_B . y >= 0
    u = cells.unbounded(up)
    assert u is not None and abs(np.linalg.norm(u) - 1) < 1e-12 and u[1] >= 0
    assert cells.unbounded(np.array([[0.0, 1.0], [1.0, -1.0], [-1.0, -1.0]])) is None
