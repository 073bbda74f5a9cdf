"""The exact rational feasibility solve (issue 13: degenerate contacts are decided, not left
``unknown``): against the enumeration oracle, on gaps below every tolerance, and under its
pivot and time limits."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from assemblyplan.lp.exact import check_exact_farkas, check_exact_point, exact_feasibility
from assemblyplan.lp.status import LPStatus
from exact_oracle import polyhedron_nonempty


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
