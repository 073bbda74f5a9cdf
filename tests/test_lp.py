"""The LP layer: status translation, certified feasibility, and no collapsed statuses."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from assemblyplan import LPStatus, Tolerance, UStatus, unboundedness_test
from assemblyplan.lp.certificates import check_farkas, check_point
from assemblyplan.lp.exact import check_exact_farkas, check_exact_point
from assemblyplan.lp.feasibility import feasible_point
from assemblyplan.lp.highs import HighsBackend, RawSolution
from assemblyplan.lp.status import HIGHS_MODEL_STATUS, status_from_highs
from exact_oracle import polyhedron_nonempty


def test_every_highs_status_is_in_the_table():
    import highspy

    names = {m for m in dir(highspy.HighsModelStatus) if m.startswith("k")}
    assert names <= set(HIGHS_MODEL_STATUS), names - set(HIGHS_MODEL_STATUS)


def test_only_proofs_map_to_infeasible():
    infeasible = [k for k, v in HIGHS_MODEL_STATUS.items() if v is LPStatus.INFEASIBLE]
    assert infeasible == ["kInfeasible"]
    assert status_from_highs("kUnboundedOrInfeasible") is LPStatus.UNKNOWN
    assert status_from_highs("not-a-status") is LPStatus.UNKNOWN


@given(
    st.integers(1, 3),
    st.lists(st.lists(st.integers(-3, 3), min_size=4, max_size=4), min_size=1, max_size=6),
)
def test_feasibility_matches_exact_oracle(d, rows):
    M = np.array(rows, dtype=float)
    A, b = M[:, :d], M[:, 3]
    res = feasible_point(A, b)
    expected, _ = polyhedron_nonempty(A, b)
    assert res.status is (LPStatus.FEASIBLE if expected else LPStatus.INFEASIBLE)
    if expected:
        assert check_point(A, b, None, None, res.point)
    else:
        y, w = res.farkas
        assert check_farkas(A, b, None, None, y, w)


def test_feasibility_with_equalities_and_zero_rows():
    A = np.array([[1.0, 0.0], [0.0, 0.0]])
    res = feasible_point(A, [1.0, 0.0], A_eq=[[0.0, 1.0]], b_eq=[5.0])
    assert res.status is LPStatus.FEASIBLE and abs(res.point[1] - 5.0) < 1e-9
    res = feasible_point(A, [1.0, 2.0])  # 0 >= 2 is violated
    assert res.status is LPStatus.INFEASIBLE
    assert check_farkas(A, np.array([1.0, 2.0]), None, None, *res.farkas)


@pytest.mark.parametrize("far", [0.0, 1e4, 1e6])
def test_a_thin_gap_is_empty_whatever_rows_lie_far_away(far):
    """``x >= 0`` and ``x <= -1e-6`` (an obstacle reached by less than the interior margin) is
    proved empty; a row of a part far away (``y >= far``) neither hides the gap nor admits a
    point in it (issue 12: the slacks are per row, not relative to the largest right-hand
    side)."""
    A = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]])
    b = np.array([0.0, 1e-6, far])
    res = feasible_point(A, b)
    assert res.status is LPStatus.INFEASIBLE
    assert check_farkas(A, b, None, None, *res.farkas)
    assert not check_point(A, b, None, None, np.array([-5e-7, far]))
    assert check_point(A[[0, 2]], b[[0, 2]], None, None, np.array([-5e-8, far]))  # in the slack
    assert not check_farkas(A, b, None, None, np.array([1.0, 1.0, 0.0]) * 1e-3, None,
                            Tolerance(feasibility=1e-5))  # fmt: skip


class UnknownBackend(HighsBackend):
    """A back end whose every LP ends in HiGHS' "Unknown"."""

    def solve(self, c, A, row_lower, *args, **kwargs):  # type: ignore[override]
        self.calls += 1
        return RawSolution(LPStatus.UNKNOWN, "kUnknown", None, None, None, float("nan"))


class LyingBackend(HighsBackend):
    """A back end that claims infeasibility with a ray that proves nothing (alternating signs)."""

    def solve(self, c, A, row_lower, *args, **kwargs):  # type: ignore[override]
        self.calls += 1
        return RawSolution(
            LPStatus.INFEASIBLE,
            "kInfeasible",
            None,
            None,
            (-1.0) ** np.arange(A.shape[0]),
            float("nan"),
        )


@pytest.mark.parametrize("backend_cls", [UnknownBackend, LyingBackend])
def test_unknown_is_never_reported_as_infeasible(backend_cls):
    """A solver that answers nothing, or lies, is not trusted: the float chain ends undecided
    and the exact solve decides (here: nonempty, with an exact point)."""
    be = backend_cls()
    res = feasible_point([[1.0, 0.0], [0.0, 1.0]], [1.0, 1.0], backend=be)
    assert res.status is LPStatus.FEASIBLE and res.farkas is None
    assert res.exact is not None and res.attempts[-1] == "exact:feasible"
    assert check_exact_point([[1.0, 0.0], [0.0, 1.0]], [1.0, 1.0], None, None, res.exact.point)
    assert be.calls >= 2  # the better-conditioned formulations were tried first
    res = feasible_point([[1.0], [-1.0]], [1.0, 0.0], backend=be)  # x >= 1 and x <= 0
    assert res.status is LPStatus.INFEASIBLE and res.exact is not None
    assert check_exact_farkas([[1.0], [-1.0]], [1.0, 0.0], None, None, *res.exact.farkas)


def test_an_undecided_system_stays_unknown_when_the_exact_solve_cannot_run(monkeypatch):
    import assemblyplan.lp.feasibility as feasibility

    monkeypatch.setattr(feasibility, "MAX_EXACT_ENTRIES", 1)
    res = feasible_point([[1.0, 0.0], [0.0, 1.0]], [1.0, 1.0], backend=UnknownBackend())
    assert res.status is LPStatus.UNKNOWN and res.point is None and res.farkas is None
    assert res.attempts[-1] == "exact:too-large"


@pytest.mark.parametrize("backend_cls", [UnknownBackend, LyingBackend])
@pytest.mark.parametrize("method", ["new", "simple"])
def test_unknown_is_never_reported_as_bounded(backend_cls, method):
    A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 2.0]])  # unbounded, full rank: needs the LP
    res = unboundedness_test(A, method=method, backend=backend_cls())
    assert res.status is UStatus.NUMERICAL
    assert res.certificate is None and res.direction is None
    assert len(res.stats.attempts) >= 2


def test_retry_after_unknown_still_decides():
    """The first formulation fails; a later one answers and its certificate checks."""

    class FlakyBackend(HighsBackend):
        def solve(self, c, A, row_lower, *args, **kwargs):  # type: ignore[override]
            if self.calls == 0:
                self.calls += 1
                return RawSolution(LPStatus.UNKNOWN, "kUnknown", None, None, None, float("nan"))
            return super().solve(c, A, row_lower, *args, **kwargs)

    A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]])
    res = unboundedness_test(A, backend=FlakyBackend())
    assert res.status is UStatus.BOUNDED
    assert res.stats.attempts[0].endswith("kUnknown(rejected)")


def test_tolerance_is_validated():
    with pytest.raises(ValueError, match=r"Tolerance\.dual"):
        Tolerance(dual=0.0)
    with pytest.raises(ValueError, match=r"Tolerance\.feasibility"):
        Tolerance(feasibility=float("nan"))
