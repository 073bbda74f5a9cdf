"""The unboundedness test (paper §3) against an exact rational oracle, with certificates.

Every result is re-checked with :func:`assemblyplan.check_result` (numpy only) and its verdict is
compared with :mod:`exact_oracle` (fractions only) on small integer cells, including degenerate
ones. Both methods, both step orders, and both rank factorisations are exercised.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from assemblyplan import InputError, UStatus, check_result, unboundedness_test
from assemblyplan.lp.outcome import BoundedCertificate, EmptyCertificate
from exact_oracle import is_unbounded

VARIANTS = [
    {"method": "new"},
    {"method": "new", "feasibility_first": True},
    {"method": "new", "rank_method": "qr"},
    {"method": "new", "lp_form": "equality"},
    {"method": "new", "lp_form": "box"},
    {"method": "simple"},
]
IDS = ["new", "new-lp-first", "new-qr", "new-equality-form", "new-box-form", "simple"]


def run(A, b=None, A_eq=None, b_eq=None, **kw):
    """Run the test, check its certificate, and compare with the exact oracle."""
    A = np.asarray(A, dtype=float)
    res = unboundedness_test(A, b, A_eq=A_eq, b_eq=b_eq, **kw)
    assert res.status in (UStatus.UNBOUNDED, UStatus.BOUNDED, UStatus.EMPTY), res.stats
    assert check_result(A, b, A_eq, b_eq, res), res
    d = A.shape[1]
    expected = is_unbounded(A, b, A_eq, b_eq, d=d)
    assert res.status.value == expected, (res.status, expected, res.stats)
    if res.status is UStatus.UNBOUNDED:
        assert res.direction is not None and res.direction.shape == (d,)
        assert abs(np.linalg.norm(res.direction) - 1.0) < 1e-9
    if res.status is UStatus.BOUNDED:
        assert isinstance(res.certificate, BoundedCertificate)
        assert np.all(res.certificate.z > 0)
    if res.status is UStatus.EMPTY:
        assert isinstance(res.certificate, EmptyCertificate)
        assert res.point is None
    if (b is not None or b_eq is not None) and res.status is not UStatus.EMPTY:
        assert res.point is not None
    return res


CASES = {
    # name: (A, b, A_eq, b_eq, expected)
    "paper-example": ([[-1, 0], [2, 0]], [-2, 2], None, None, "unbounded"),
    "paper-example-homogeneous": ([[-1, 0], [2, 0]], None, None, None, "unbounded"),
    "triangle": ([[1, 0], [0, 1], [-1, -1]], [0, 0, -1], None, None, "bounded"),
    "quadrant": ([[1, 0], [0, 1]], [1, 1], None, None, "unbounded"),
    "single-ray": ([[1, 0], [0, 1], [0, -1]], [0, 0, 0], None, None, "unbounded"),
    "single-ray-3d": (
        [[1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]],
        None,
        None,
        None,
        "unbounded",
    ),
    "line": ([[0, 1], [0, -1]], [1, -1], None, None, "unbounded"),
    "point": ([[1, 0], [-1, 0], [0, 1], [0, -1]], [1, -1, 2, -2], None, None, "bounded"),
    "segment-lower-dimensional": (
        [[1, 0], [-1, 0], [0, 1], [0, -1]],
        [0, -3, 1, -1],
        None,
        None,
        "bounded",
    ),
    "empty": ([[1, 0], [-1, 0]], [1, 0], None, None, "empty"),
    "empty-equalities": ([[1, 0]], [0], [[0, 1], [0, 1]], [1, 2], "empty"),
    "equalities-line": (np.zeros((0, 2)), None, [[1, -1]], [0], "unbounded"),
    "equalities-point": (np.zeros((0, 2)), None, [[1, -1], [1, 1]], [0, 2], "bounded"),
    "equality-then-ray": ([[1, 0, 0]], None, [[0, 1, 0], [0, 0, 1]], None, "unbounded"),
    "equality-then-bounded": (
        [[1, 0, 0], [-1, 0, 0]],
        [0, -1],
        [[0, 1, 0], [0, 0, 1]],
        [0, 0],
        "bounded",
    ),
    "d1-ray": ([[1]], [3], None, None, "unbounded"),
    "d1-bounded": ([[1], [-1]], [0, -5], None, None, "bounded"),
    "d1-zero-row": ([[0]], None, None, None, "unbounded"),
    "d1-zero-row-empty": ([[0]], [1], None, None, "empty"),
    "n0": (np.zeros((0, 3)), None, None, None, "unbounded"),
    "duplicate-rows": (
        [[1, 0], [1, 0], [0, 1], [0, 1], [-1, -1], [-1, -1]],
        None,
        None,
        None,
        "bounded",
    ),
    "zero-rows": ([[0, 0], [1, 0], [0, 0], [0, 1], [-1, -1]], None, None, None, "bounded"),
    "badly-scaled": ([[1e8, 0], [0, 1e-6], [-3e-7, -3e-7]], [0, 0, -1e-7], None, None, "bounded"),
    "badly-scaled-unbounded": ([[1e8, 0], [0, 1e-6], [-3e-7, 3e-7]], None, None, None, "unbounded"),
    "cone-in-lower-dim": ([[1, 0, 0], [0, 1, 0], [-1, -1, 0]], None, [[0, 0, 1]], None, "bounded"),
}


@pytest.mark.parametrize("variant", VARIANTS, ids=IDS)
@pytest.mark.parametrize("name", sorted(CASES))
def test_degenerate_cases(name, variant):
    A, b, A_eq, b_eq, expected = CASES[name]
    res = run(A, b, A_eq, b_eq, **variant)
    assert res.status.value == expected


def test_paper_example_needs_step_one():
    """§3.3: a* = (1, 0) makes {A x >= 0, a*.x = 1} infeasible; the rank step finds (0, 1)."""
    res = run([[-1.0, 0.0], [2.0, 0.0]], [-2.0, 2.0])
    assert res.stats.decided_by == "rank"
    assert np.allclose(np.abs(res.direction), [0.0, 1.0])
    from assemblyplan.lp.highs import HighsBackend
    from assemblyplan.lp.new import combined_direction, step3
    from assemblyplan.lp.system import normalise

    sys = normalise(np.array([[-1.0, 0.0], [2.0, 0.0]]))
    verdict, *_ = step3(
        sys, combined_direction(sys.A), __import__("assemblyplan").Tolerance(), HighsBackend()
    )
    assert verdict == "bounded"  # step 3 alone would be wrong here


def test_combined_direction_zero_decides_bounded():
    res = run([[1.0, 0.0], [-1.0, 0.0], [0.0, 2.0], [0.0, -2.0]])
    assert res.stats.decided_by == "combined_direction"
    assert res.stats.lp_calls == 0


def test_equality_only_full_rank_is_bounded_without_lp():
    res = run(np.zeros((0, 3)), A_eq=np.eye(3))
    assert res.status is UStatus.BOUNDED and res.stats.lp_calls == 0


def test_simple_counts_feasibility_tests():
    bounded = run(
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -1.0, -1.0]], method="simple"
    )
    assert bounded.stats.feasibility_tests == 6
    unbounded = run([[1.0, 0.0], [0.0, 1.0]], method="simple")
    assert unbounded.stats.feasibility_tests == 1


def test_simple_budget_gives_unknown_not_bounded():
    A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -1.0, -1.0]])
    res = unboundedness_test(A, method="simple", max_feasibility_tests=2)
    assert res.status is UStatus.UNKNOWN
    assert res.stats.feasibility_tests == 2
    assert res.certificate is None


def test_stats_report_steps():
    res = run([[1.0, 0.0], [0.0, 1.0], [-1.0, 2.0]], [0.0, 0.0, 0.0])
    s = res.stats
    assert s.method == "new" and s.decided_by == "lp" and s.rank == 2
    assert s.feasibility_tests == 1
    assert {"point", "rank", "lp", "total"} <= set(s.seconds)
    assert s.lp_calls == 2  # the point LP and step 3


# --- property tests against the exact oracle -------------------------------------------------


@st.composite
def small_cells(draw, with_b=False):
    d = draw(st.integers(1, 4))
    n = draw(st.integers(0, 7))
    m = draw(st.integers(0, 2))
    ints = st.integers(-3, 3)
    A = np.array(
        draw(st.lists(st.lists(ints, min_size=d, max_size=d), min_size=n, max_size=n)), dtype=float
    ).reshape(n, d)
    if draw(st.booleans()) and n >= 2:  # duplicate a row, scaled: degenerate on purpose
        A = np.vstack([A, A[0] * draw(st.sampled_from([1.0, 2.0, 1e3]))])
    E = None
    if m:
        E = np.array(
            draw(st.lists(st.lists(ints, min_size=d, max_size=d), min_size=m, max_size=m)),
            dtype=float,
        )
    b = b_eq = None
    if with_b:
        b = np.array(draw(st.lists(ints, min_size=len(A), max_size=len(A))), dtype=float)
        if E is not None:
            b_eq = np.array(draw(st.lists(ints, min_size=m, max_size=m)), dtype=float)
    return A, b, E, b_eq


@given(small_cells())
def test_homogeneous_matches_exact_oracle_new(cell):
    A, b, E, b_eq = cell
    run(A, b, E, b_eq)


@given(small_cells())
def test_homogeneous_matches_exact_oracle_new_lp_first(cell):
    A, b, E, b_eq = cell
    run(A, b, E, b_eq, feasibility_first=True)


@given(small_cells())
def test_homogeneous_matches_exact_oracle_simple(cell):
    A, b, E, b_eq = cell
    run(A, b, E, b_eq, method="simple")


@given(small_cells(with_b=True))
def test_cells_with_b_match_exact_oracle(cell):
    A, b, E, b_eq = cell
    run(A, b, E, b_eq)


@given(small_cells(with_b=True), st.sampled_from([1e-4, 1.0, 1e5]))
def test_row_scaling_changes_nothing(cell, factor):
    A, b, E, b_eq = cell
    if len(A) == 0:
        return
    base = run(A, b, E, b_eq)
    scales = np.geomspace(1.0, factor, len(A))
    scaled = run(A * scales[:, None], b * scales, E, b_eq)
    assert scaled.status is base.status


@given(st.integers(2, 6), st.integers(0, 2**31 - 1))
def test_bounded_by_construction(d, seed):
    """Stiemke: rows G - y (y^T G)/|y|^2 with y > 0 satisfy y^T A = 0, so the cone is {0}."""
    rng = np.random.default_rng(seed)
    n = d + 3
    G = rng.standard_normal((n, d))
    y = rng.random(n) + 0.1
    A = G - np.outer(y, y @ G) / (y @ y)
    for kw in ({}, {"method": "simple"}, {"feasibility_first": True}):
        res = unboundedness_test(A, **kw)
        assert res.status is UStatus.BOUNDED
        assert check_result(A, None, None, None, res)


# --- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"A": [1.0, 2.0]}, "A must be a 2-D array"),
        ({"A": [[1.0, float("nan")]]}, "A must be finite"),
        ({"A": [[1.0, float("inf")]]}, "A must be finite"),
        ({"A": [[1.0, 2.0]], "b": [1.0, 2.0]}, "b must have shape (1,)"),
        ({"A": [[1.0, 2.0]], "b": [float("nan")]}, "b must be finite"),
        ({"A": [[1.0, 2.0]], "A_eq": [[1.0, 2.0, 3.0]]}, "A_eq must have 2 columns"),
        ({"A": [[1.0, 2.0]], "A_eq": [[1.0, 2.0]], "b_eq": [1.0, 1.0]}, "b_eq must have shape"),
        ({"A": [[1.0, 2.0]], "b_eq": [1.0]}, "b_eq was given without A_eq"),
        ({"A": np.zeros((2, 0))}, "at least one column"),
        ({"A": [["x", 1.0]]}, "A must be a numeric"),
        ({"A": [[1.0]], "method": "fast"}, "method must be one of 'new', 'simple'"),
        ({"A": [[1.0]], "rank_method": "lu"}, "rank_method must be one of"),
    ],
)
def test_bad_input_names_the_argument(kwargs, message):
    A = kwargs.pop("A")
    b = kwargs.pop("b", None)
    with pytest.raises(InputError) as err:
        unboundedness_test(A, b, **kwargs)
    assert message in str(err.value)


def test_inputs_are_not_mutated():
    A = np.array([[3.0, 4.0], [0.0, 1.0], [-1.0, -1.0]])
    b = np.array([0.0, 0.0, -1.0])
    A0, b0 = A.copy(), b.copy()
    unboundedness_test(A, b)
    unboundedness_test(A, b, method="simple")
    assert np.array_equal(A, A0) and np.array_equal(b, b0)
