"""Tests of the exact rational oracle in ``tests/exact_oracle.py`` on cases with known answers."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest

try:  # tests/ on sys.path (rootdir-less "prepend" import mode)
    from exact_oracle import (
        cone_nontrivial,
        is_unbounded,
        nullspace,
        polyhedron_nonempty,
        rank,
        satisfies,
    )
except ImportError:  # pragma: no cover - tests/ is a package
    from tests.exact_oracle import (
        cone_nontrivial,
        is_unbounded,
        nullspace,
        polyhedron_nonempty,
        rank,
        satisfies,
    )


# ------------------------------------------------------------------ independent checkers
def _fr(v) -> Fraction:
    if isinstance(v, Fraction):
        return v
    if isinstance(v, (int, np.integer)):
        return Fraction(int(v))
    return Fraction(float(v))


def _rows(M) -> list[list[Fraction]]:
    if M is None:
        return []
    return [[_fr(v) for v in row] for row in (M.tolist() if isinstance(M, np.ndarray) else M)]


def _vec(b) -> list[Fraction]:
    return [_fr(v) for v in (b.tolist() if isinstance(b, np.ndarray) else b)]


def _dot(a, x) -> Fraction:
    return sum((ai * xi for ai, xi in zip(a, x, strict=True)), Fraction(0))


def check_cone_witness(A, w, A_eq=None, d=None) -> None:
    """Assert exactly: w is Fractions, w != 0, A w >= 0, A_eq w = 0."""
    assert w is not None
    assert all(isinstance(v, Fraction) for v in w)
    if d is not None:
        assert len(w) == d
    assert any(v != 0 for v in w), "witness is the zero vector"
    for a in _rows(A):
        assert _dot(a, w) >= 0
    for e in _rows(A_eq):
        assert _dot(e, w) == 0


def check_point(A, b, x, A_eq=None, b_eq=None) -> None:
    """Assert exactly: A x >= b and A_eq x = b_eq."""
    assert x is not None
    assert all(isinstance(v, Fraction) for v in x)
    rows = _rows(A)
    bv = _vec(b) if b is not None else [Fraction(0)] * len(rows)
    for a, bi in zip(rows, bv, strict=True):
        assert _dot(a, x) >= bi
    E = _rows(A_eq)
    be = _vec(b_eq) if b_eq is not None else [Fraction(0)] * len(E)
    for e, bi in zip(E, be, strict=True):
        assert _dot(e, x) == bi


def assert_cone(A, expected: bool, A_eq=None, d=None) -> list[Fraction] | None:
    ok, w = cone_nontrivial(A, A_eq, d=d)
    assert ok is expected
    if ok:
        check_cone_witness(A, w, A_eq, d)
    else:
        assert w is None
    return w


# ------------------------------------------------------------------------ rank / nullspace
def test_rank_basic():
    assert rank([]) == 0
    assert rank([[0, 0, 0]]) == 0
    assert rank([[0, 0], [0, 0]]) == 0
    assert rank([[1, 2], [2, 4]]) == 1
    assert rank([[1, 0], [0, 1], [1, 1]]) == 2
    assert rank([[Fraction(1, 3), Fraction(1, 7)], [Fraction(2, 3), Fraction(2, 7)]]) == 1
    assert rank(np.eye(4).tolist()) == 4
    # exactness: 0.1 + 0.2 != 0.3 in binary floating point, so these rows are independent
    assert rank([[1.0, 0.1 + 0.2], [1.0, 0.3]]) == 2
    assert rank([[1.0, 0.3], [1.0, 0.3]]) == 1


def test_nullspace_no_rows_is_identity():
    for d in range(1, 5):
        basis = nullspace([], d)
        assert basis == [[Fraction(int(i == j)) for j in range(d)] for i in range(d)]


def test_nullspace_zero_rows_and_dimension():
    assert len(nullspace([[0, 0, 0]], 3)) == 3
    R = [[1, 2, 3], [2, 4, 6], [0, 1, 1]]
    basis = nullspace(R, 3)
    assert len(basis) == 3 - rank(R) == 1
    for v in basis:
        assert any(x != 0 for x in v)
        for r in _rows(R):
            assert _dot(r, v) == 0
    assert nullspace(np.eye(3).tolist(), 3) == []


# ---------------------------------------------------------------------- cone, hand cases
def test_line_along_y():
    A = [[1, 0], [-1, 0]]
    w = assert_cone(A, True)
    assert w[0] == 0 and w[1] != 0
    assert is_unbounded(A) == "unbounded"


def test_rank_one_half_plane_pair():
    A = [[-1, 0], [2, 0]]
    assert rank(A) == 1
    w = assert_cone(A, True)
    assert w[0] == 0
    assert is_unbounded(np.array(A, dtype=float)) == "unbounded"


def test_bounded_triangle_cone():
    A = [[1, 0], [0, 1], [-1, -1]]
    assert_cone(A, False)
    assert_cone(np.array(A, dtype=float), False)
    assert is_unbounded(A) == "bounded"


def test_orthant_2d():
    A = [[1, 0], [0, 1]]
    w = assert_cone(A, True)
    assert w[0] >= 0 and w[1] >= 0
    assert is_unbounded(A) == "unbounded"


def test_single_ray_3d():
    # x, y, z >= 0 and -x - y >= 0  =>  x = y = 0, z >= 0: exactly the ray (0, 0, 1).
    A = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, -1, 0]]
    assert rank(A) == 3  # pointed, so the extreme-ray enumeration is exercised
    w = assert_cone(A, True)
    assert w[0] == 0 and w[1] == 0 and w[2] > 0
    # cutting the ray off makes it trivial
    assert_cone([*A, [0, 0, -1]], False)


def test_narrow_pointed_cone_3d():
    # x >= 0, y >= 0, z >= x + y and z <= x + y: the 2-D pointed cone {z = x + y, x, y >= 0}
    A = [[1, 0, 0], [0, 1, 0], [-1, -1, 1], [1, 1, -1]]
    w = assert_cone(A, True)
    assert w[2] == w[0] + w[1]


def test_d5_ten_rows():
    d = 5
    eye = np.eye(d)
    # orthant plus -(sum of coordinates) >= 0 and some redundant rows: only the origin
    A = np.vstack([eye, -np.ones((1, d)), eye[:4] + eye[1:]])
    assert A.shape == (10, 5)
    assert_cone(A, False)
    # drop the cutting row: the orthant (plus redundant rows) is nontrivial
    w = assert_cone(np.delete(A, d, axis=0), True)
    assert all(v >= 0 for v in w)
    # replace the cut by -x0 >= 0: the face x0 = 0 of the orthant survives
    A2 = A.copy()
    A2[d] = -eye[0]
    w = assert_cone(A2, True)
    assert w[0] == 0


def test_equalities_line_then_ray():
    A_eq = [[1, 0, 0], [0, 1, 0]]  # the z-axis
    empty = np.zeros((0, 3))
    w = assert_cone(empty, True, A_eq=A_eq)
    assert w[0] == 0 and w[1] == 0 and w[2] != 0
    # z >= 0 cuts the line to a ray
    w = assert_cone([[0, 0, 1]], True, A_eq=A_eq)
    assert w[2] > 0
    # z >= 0 and z <= 0: only the origin
    assert_cone([[0, 0, 1], [0, 0, -1]], False, A_eq=A_eq)
    # ray direction forced negative by a tilted inequality
    w = assert_cone([[1, 0, -1]], True, A_eq=A_eq)
    assert w[2] < 0
    assert is_unbounded([[0, 0, 1], [0, 0, -1]], A_eq=A_eq) == "bounded"
    assert is_unbounded([[0, 0, 1]], A_eq=A_eq) == "unbounded"


def test_full_rank_equalities_only_origin():
    assert_cone(np.zeros((0, 2)), False, A_eq=[[1, 0], [0, 1]])
    assert_cone([[1, 1]], False, A_eq=[[1, 0], [0, 1], [1, 1]])


def test_d1_cases():
    w = assert_cone([[1]], True)
    assert w[0] > 0
    w = assert_cone([[-2.5]], True)
    assert w[0] < 0
    assert_cone([[1], [-1]], False)
    assert_cone([[3], [-0.5], [1]], False)
    w = assert_cone([[0]], True)  # rank 0: the whole line
    assert w[0] != 0
    assert_cone(np.zeros((0, 1)), True)
    assert_cone([], True, d=1)
    assert_cone(np.zeros((0, 1)), False, A_eq=[[1]])
    assert is_unbounded([[1], [-1]]) == "bounded"
    assert is_unbounded([[1]]) == "unbounded"
    assert is_unbounded([[0]]) == "unbounded"


@pytest.mark.parametrize("d", [1, 2, 3, 4, 5])
def test_no_rows_unbounded(d):
    w = assert_cone(np.zeros((0, d)), True, d=d)
    assert len(w) == d
    assert_cone([], True, d=d)
    assert_cone(None, True, A_eq=np.zeros((0, d)))
    assert is_unbounded(np.zeros((0, d))) == "unbounded"
    assert is_unbounded([], d=d) == "unbounded"


def test_dimension_required_or_consistent():
    with pytest.raises(ValueError):
        cone_nontrivial([])
    with pytest.raises(ValueError):
        cone_nontrivial([[1, 0]], A_eq=[[1, 0, 0]])
    with pytest.raises(ValueError):
        cone_nontrivial([[1, 0]], d=3)
    with pytest.raises(ValueError):
        cone_nontrivial([[1, 0], [1]])
    with pytest.raises(ValueError):
        cone_nontrivial([[1, float("nan")]])


def test_duplicate_rows():
    assert_cone([[1, 0], [1, 0], [0, 1], [0, 1], [-1, -1], [-1, -1]], False)
    w = assert_cone([[1, 1], [1, 1], [-1, 0], [-1, 0]], True)
    assert w[0] <= 0
    # duplicates of a single row in 3-D
    assert_cone([[1, 2, 3]] * 5, True)


def test_zero_rows():
    assert_cone([[0, 0]], True)
    assert_cone([[0, 0], [0, 0], [0, 0]], True)
    assert_cone([[0, 0], [1, 0], [0, 1], [-1, -1], [0, 0]], False)
    w = assert_cone([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], True)
    assert all(v >= 0 for v in w)
    assert_cone([[1, 0]], True, A_eq=[[0, 0]])


def test_exact_on_float_values():
    # a = fl(0.1 + 0.2) is slightly larger than c = fl(0.3).
    a, c = 0.1 + 0.2, 0.3
    assert a != c
    # x + a y >= 0, -x - c y >= 0, -y >= 0  ==>  (a - c) y >= 0 and y <= 0  ==>  y = 0 = x.
    assert_cone([[1, a], [-1, -c], [0, -1]], False)
    # with a == c exactly the first two rows define a line x = -c y and -y >= 0 keeps a ray
    w = assert_cone([[1, c], [-1, -c], [0, -1]], True)
    assert w[1] < 0
    # the thin wedge y >= 0 between the two nearly-identical lines is nontrivial
    w = assert_cone(np.array([[1, a], [-1, -c], [0, 1]]), True)
    assert w[1] > 0


def test_fraction_and_integer_array_inputs():
    A = np.array([[1, 0], [0, 1], [-1, -1]], dtype=np.int64)
    assert_cone(A, False)
    A = [[Fraction(1, 3), 0], [0, Fraction(1, 7)], [Fraction(-1, 3), Fraction(-1, 3)]]
    assert_cone(A, False)
    A_obj = np.array([[Fraction(1, 3), Fraction(2, 3)]], dtype=object)
    assert_cone(A_obj, True)


# ------------------------------------------------------------------------ polyhedra
def test_empty_polyhedron_interval():
    A, b = [[1], [-1]], [1, 0]  # x >= 1 and x <= 0
    ok, x = polyhedron_nonempty(A, b)
    assert ok is False and x is None
    assert is_unbounded(A, b) == "empty"


def test_single_point_polyhedron():
    A = [[1, 0], [-1, 0], [0, 1], [0, -1]]
    b = [1, -1, 2, -2]
    ok, x = polyhedron_nonempty(A, b)
    assert ok
    check_point(A, b, x)
    assert x == [Fraction(1), Fraction(2)]
    assert is_unbounded(A, b) == "bounded"
    assert is_unbounded(np.array(A, dtype=float), np.array(b, dtype=float)) == "bounded"


def test_triangle_polyhedron_bounded():
    A = [[1, 0], [0, 1], [-1, -1]]
    b = [0, 0, -1]
    ok, x = polyhedron_nonempty(A, b)
    assert ok
    check_point(A, b, x)
    assert is_unbounded(A, b) == "bounded"
    assert is_unbounded(A, [0, 0, 1]) == "empty"  # x, y >= 0 and x + y <= -1


def test_unbounded_polyhedron():
    A, b = [[1, 0]], [1]
    ok, x = polyhedron_nonempty(A, b)
    assert ok
    check_point(A, b, x)
    assert is_unbounded(A, b) == "unbounded"


def test_inconsistent_equalities():
    A = np.zeros((0, 2))
    ok, x = polyhedron_nonempty(A, np.zeros(0), A_eq=[[1, 1], [2, 2]], b_eq=[1, 3])
    assert ok is False and x is None
    assert is_unbounded(A, np.zeros(0), A_eq=[[1, 1], [2, 2]], b_eq=[1, 3]) == "empty"
    # a zero equality row with nonzero rhs
    ok, _ = polyhedron_nonempty([[1, 0]], [0], A_eq=[[0, 0]], b_eq=[1])
    assert ok is False
    # b omitted but b_eq given: emptiness still detected
    assert is_unbounded([[1, 0]], A_eq=[[0, 0]], b_eq=[1]) == "empty"


def test_consistent_equalities_with_inequalities():
    A_eq, b_eq = [[1, 1, 0], [2, 2, 0]], [1, 2]  # redundant but consistent: x + y = 1
    A, b = [[1, 0, 0], [0, 1, 0]], [0, 0]
    ok, x = polyhedron_nonempty(A, b, A_eq, b_eq)
    assert ok
    check_point(A, b, x, A_eq, b_eq)
    assert is_unbounded(A, b, A_eq, b_eq) == "unbounded"  # z is free
    A2 = [*A, [0, 0, 1], [0, 0, -1]]
    b2 = [*b, Fraction(1, 2), Fraction(-1, 2)]
    ok, x = polyhedron_nonempty(A2, b2, A_eq, b_eq)
    assert ok
    check_point(A2, b2, x, A_eq, b_eq)
    assert x[2] == Fraction(1, 2)
    assert is_unbounded(A2, b2, A_eq, b_eq) == "bounded"


def test_zero_inequality_rows_in_polyhedron():
    ok, _ = polyhedron_nonempty([[0, 0]], [1])
    assert ok is False
    ok, x = polyhedron_nonempty([[0, 0]], [-1])
    assert ok
    check_point([[0, 0]], [-1], x)
    ok, x = polyhedron_nonempty([[0, 0]], [0])
    assert ok
    assert is_unbounded([[0, 0]], [1]) == "empty"
    assert is_unbounded([[0, 0]], [-1]) == "unbounded"


def test_polyhedron_no_rows():
    ok, x = polyhedron_nonempty(np.zeros((0, 3)), np.zeros(0))
    assert ok and x == [0, 0, 0]
    ok, x = polyhedron_nonempty([], [], d=2)
    assert ok and len(x) == 2
    with pytest.raises(ValueError):
        polyhedron_nonempty([], [])
    with pytest.raises(ValueError):
        polyhedron_nonempty([[1, 0]], [1, 2])


def test_polyhedron_vertex_needs_rational_solution():
    # 3x + y >= 1, x + 3y >= 1, -x - y >= -1/2 : feasible only at x = y = 1/4.
    A = [[3, 1], [1, 3], [-1, -1]]
    b = [1, 1, Fraction(-1, 2)]
    ok, x = polyhedron_nonempty(A, b)
    assert ok
    check_point(A, b, x)
    assert x == [Fraction(1, 4), Fraction(1, 4)]
    ok, _ = polyhedron_nonempty(A, [1, 1, Fraction(-1, 2) + Fraction(1, 10**12)])
    assert ok is False


def test_satisfies_helper():
    assert satisfies([[1, 0]], [1, 5])
    assert not satisfies([[1, 0]], [-1, 5])
    assert satisfies([[1, 0]], [2, 0], b=[2], A_eq=[[0, 1]], b_eq=[0])
    assert not satisfies([[1, 0]], [2, 1], b=[2], A_eq=[[0, 1]], b_eq=[0])


# -------------------------------------------------------------------- brute-force sanity
def _lattice_points(d: int, lo: int = -3, hi: int = 3):
    for p in itertools.product(range(lo, hi + 1), repeat=d):
        yield [Fraction(v) for v in p]


def test_random_against_lattice_bruteforce():
    rng = np.random.RandomState(12345)
    n_true = n_false = 0
    for _ in range(200):
        d = int(rng.randint(1, 4))
        n = int(rng.randint(0, 6))
        n_eq = int(rng.randint(0, 3)) if rng.rand() < 0.3 else 0
        A = rng.randint(-2, 3, size=(n, d))
        A_eq = rng.randint(-2, 3, size=(n_eq, d))
        ok, w = cone_nontrivial(A, A_eq, d=d)
        A_r, E_r = _rows(A), _rows(A_eq)
        if ok:
            n_true += 1
            check_cone_witness(A, w, A_eq, d)
        else:
            n_false += 1
            assert w is None
            for p in _lattice_points(d):
                if all(v == 0 for v in p):
                    continue
                in_cone = all(_dot(a, p) >= 0 for a in A_r) and all(_dot(e, p) == 0 for e in E_r)
                assert not in_cone, (A.tolist(), A_eq.tolist(), p)
        # polyhedron with a random integer rhs: lattice feasibility implies nonemptiness
        b = rng.randint(-2, 3, size=n)
        b_eq = rng.randint(-2, 3, size=n_eq)
        ne, x = polyhedron_nonempty(A, b, A_eq, b_eq, d=d)
        if ne:
            check_point(A, b, x, A_eq, b_eq)
        else:
            assert x is None
            for p in _lattice_points(d):
                feasible = all(
                    _dot(a, p) >= bi for a, bi in zip(A_r, _vec(b), strict=True)
                ) and all(_dot(e, p) == bi for e, bi in zip(E_r, _vec(b_eq), strict=True))
                assert not feasible, (A.tolist(), b.tolist(), p)
        expected = "empty" if not ne else ("unbounded" if ok else "bounded")
        assert is_unbounded(A, b, A_eq, b_eq, d=d) == expected
    assert n_true > 0 and n_false > 0
