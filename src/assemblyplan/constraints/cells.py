"""Cell oracles: the LP and graph questions a D-node search asks about its cells (paper §4.3).

A cell of the configuration space is the intersection of chosen half-spaces ``A x >= b``, each
one facet of one obstacle (:class:`~assemblyplan.constraints.translational.Obstacle`). The
D-node searches (:mod:`assemblyplan.planners.translational`,
:mod:`assemblyplan.planners.floorgraph`) ask of a cell only what :class:`CellOracle` declares:
its rows, a point of it (or that it is empty), whether it reaches into an obstacle's interior
(by ``tol.interior_margin``), the first of several obstacles it does, and an unbounded
direction (§3). Two implementations answer them:

* :class:`LPCells`: certified LPs (:func:`assemblyplan.lp.feasibility.feasible_point` and the
  unboundedness test ``method``, §3.2 or §3.3);
* :class:`GraphCells`: shortest paths and reachability on difference constraints
  (:mod:`assemblyplan.lp.difference`), for orthogonal assemblies whose cells are difference
  systems; whatever the graph cannot settle goes to the LP.

:func:`make_oracle` picks one by name. An LP the solver leaves undecided raises
:class:`UndecidedLP`: the search then cannot claim exhaustiveness. Every LP is bounded by the
time the oracle's budget has left (given to :func:`make_oracle`, or the one passed to
:meth:`CellOracle.first_met`); an LP stopped by that time raises
:class:`~assemblyplan.budget.Exhausted` with reason ``time_limit`` instead.

Examples
--------
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("AB")]
>>> system = compile_translational(make_assembly("row", 3, row))
>>> oracle = make_oracle(system)
>>> oracle.kind, is_difference_system(system)
('graph', True)
>>> A, b = oracle.rows(frozenset())  # the empty cell: the whole space
>>> oracle.first_met(A, b, system.obstacles).id  # meets every obstacle
0
>>> oracle.unbounded(A).tolist()
[1.0, 0.0, 0.0]
>>> make_oracle(system, cells="lp").kind
'lp'
>>> make_oracle(system, cells="exact")
Traceback (most recent call last):
...
ValueError: cells must be 'auto', 'lp', 'graph' or 'mixed'; got 'exact'
"""

from __future__ import annotations

import time
from collections.abc import Collection, Iterable
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted, Reason
from assemblyplan.constraints.interior_memo import InteriorMemo, row_keys
from assemblyplan.constraints.translational import Obstacle, TranslationalSystem
from assemblyplan.lp.difference import (
    DifferenceSystem,
    as_difference,
    difference_bounds,
    difference_point,
    recession_direction,
)
from assemblyplan.lp.exact import exact_cone
from assemblyplan.lp.feasibility import feasible_point
from assemblyplan.lp.highs import HighsBackend, default_backend
from assemblyplan.lp.outcome import UStatus
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.unboundedness import unboundedness_test
from assemblyplan.tolerance import Tolerance

__all__ = [
    "CELL_MODES",
    "CellOracle",
    "GraphCells",
    "LPCells",
    "UndecidedLP",
    "is_difference_system",
    "make_oracle",
]

FloatArray = NDArray[np.float64]
_BoxTable = tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray, FloatArray]

CELL_MODES = ("auto", "lp", "graph", "mixed")
"""The names :func:`make_oracle` takes."""


class UndecidedLP(Exception):
    """An LP could not be decided: a search that meets one cannot claim exhaustiveness."""


class CellOracle(Protocol):
    """What a D-node search asks of its cells (the shared interface of :class:`LPCells` and
    :class:`GraphCells`, as OMPL's ``StateValidityChecker``).

    Attributes
    ----------
    system : TranslationalSystem
        The obstacles the cells are made of.
    tol : Tolerance
        The thresholds the answers are decided with (``system.tol``).
    backend : HighsBackend
        The LP solver; its ``calls`` count the LPs solved.
    kind : str
        ``"lp"`` or ``"graph"`` (how feasibility is decided).
    utests : int
        Unboundedness tests run.
    utest_seconds : float
        Seconds spent in them.
    graph_calls : int
        Questions answered by graph algorithms instead of LPs.
    budget : Budget or None
        Its time left bounds every LP (``None``: no bound).
    """

    system: TranslationalSystem
    tol: Tolerance
    backend: HighsBackend
    kind: str
    utests: int
    utest_seconds: float
    graph_calls: int
    budget: Budget | None

    def rows(self, node: Collection[tuple[int, int]]) -> tuple[FloatArray, FloatArray]:
        """``(A, b)`` of the cell choosing facet ``f`` of obstacle ``o`` for each ``(o, f)``."""
        ...

    def point(self, A: FloatArray, b: FloatArray) -> FloatArray | None:
        """A point of ``{A x >= b}``, ``None`` if empty; raises :class:`UndecidedLP`."""
        ...

    def meets_interior(self, A: FloatArray, b: FloatArray, ob: Obstacle) -> bool:
        """Whether ``{A x >= b}`` reaches into the interior of ``ob`` by the margin."""
        ...

    def first_met(
        self,
        A: FloatArray,
        b: FloatArray,
        obstacles: Iterable[Obstacle],
        *,
        budget: Budget | None = None,
        dsys: DifferenceSystem | None = None,
    ) -> Obstacle | None:
        """The first of ``obstacles`` whose interior ``{A x >= b}`` meets, or ``None``."""
        ...

    def unbounded(self, A: FloatArray) -> FloatArray | None:
        """A direction ``u`` with ``A u >= 0`` (a ray of the cell), or ``None`` if bounded;
        raises :class:`UndecidedLP`."""
        ...

    def bounds(self, A: FloatArray, b: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(lo, hi)``: a box holding the cell ``{A x >= b}`` (sides may be infinite)."""
        ...


class LPCells:
    """The cell questions answered by certified LPs, with counters.

    Parameters
    ----------
    system : TranslationalSystem
        Its ``tol`` decides every answer.
    backend : HighsBackend or None
        The LP solver (the thread's shared one when ``None``).
    method : {"new", "simple"}
        The unboundedness test (§3.3 or §3.2).
    budget : Budget or None
        Its time left bounds every LP; an LP stopped by it raises
        :class:`~assemblyplan.budget.Exhausted` (``time_limit``). :meth:`first_met` adopts the
        budget it is given.
    """

    kind = "lp"

    def __init__(
        self,
        system: TranslationalSystem,
        backend: HighsBackend | None = None,
        method: str = "new",
        *,
        budget: Budget | None = None,
    ) -> None:
        self.system, self.tol, self.method = system, system.tol, method
        self.budget = budget
        self.backend = backend if backend is not None else default_backend()
        self.lp_calls = 0
        self.utests = 0
        self.utest_seconds = 0.0
        self.graph_calls = 0
        self.memo = InteriorMemo(self.tol)
        """Certificates of "meets the interior" answers, reused (an LP saved per hit)."""

    def rows(self, node: Collection[tuple[int, int]]) -> tuple[FloatArray, FloatArray]:
        obs = self.system.obstacles
        if not node:
            return np.zeros((0, self.system.d)), np.zeros(0)
        items = sorted(node)
        A = np.array([obs[o].rows[f] for o, f in items])
        b = np.array([obs[o].rhs[f] for o, f in items])
        return A, b

    def _time_left(self) -> float | None:
        return None if self.budget is None else self.budget.time_left()

    def point(self, A: FloatArray, b: FloatArray) -> FloatArray | None:
        """A point of ``{A x >= b}``, ``None`` if empty; raises when undecided
        (:class:`UndecidedLP`, or :class:`~assemblyplan.budget.Exhausted` for the time)."""
        return self._certified(A, b)[0]

    def _certified(
        self, A: FloatArray, b: FloatArray
    ) -> tuple[FloatArray | None, FloatArray | None]:
        """``(point, None)`` or, when empty, ``(None, y)`` with Farkas multipliers ``y`` of the
        rows (``None`` when the answer came without them)."""
        if len(A) == 0:
            return self.system.start.copy(), None
        self.lp_calls += 1
        r = feasible_point(A, b, tol=self.tol, backend=self.backend, time_limit=self._time_left())
        if r.status is LPStatus.FEASIBLE:
            assert r.point is not None
            return r.point, None
        if r.status is LPStatus.INFEASIBLE:
            return None, None if r.farkas is None else r.farkas[0]
        if r.time_limited:
            raise Exhausted(Reason.TIME_LIMIT)
        raise UndecidedLP()

    def meets_interior(
        self, A: FloatArray, b: FloatArray, ob: Obstacle, keys: frozenset[bytes] | None = None
    ) -> bool:
        """Whether ``{A x >= b}`` reaches into the interior of ``ob`` by the margin (answered
        from :attr:`memo` when an earlier certificate carries over; ``keys``: the cell's
        :func:`~assemblyplan.constraints.interior_memo.row_keys`, when already made)."""
        known = self.memo.lookup(ob.id, A, b, row_keys(A, b) if keys is None else keys)
        if known is not None:
            return known
        A2 = np.vstack([A, -ob.rows]) if len(A) else -ob.rows
        b2 = np.concatenate([b, -ob.rhs + self.tol.interior_margin])
        x, y = self._certified(A2, b2)
        if x is not None:
            self.memo.record_point(ob.id, x)
            return True
        if y is not None:
            y_ob = y[len(A) :]
            if not bool(np.any(y_ob > self.tol.positive * float(np.abs(y).max()))):
                # The multipliers prove the cell's own rows empty, not that it misses the
                # obstacle: a cell the search holds nonempty (within the feasibility tolerance)
                # but empty in exact arithmetic (nearly parallel rows of different obstacles,
                # apart by round-off). "Misses" would leave the obstacle out of every later
                # cell with those rows, however far into it they reach; "meets" only branches
                # the cell over the obstacle's facets, which loses none of its free part.
                return True
            self.memo.record_empty(ob.id, A, b, y[: len(A)])
        return False

    def first_met(
        self,
        A: FloatArray,
        b: FloatArray,
        obstacles: Iterable[Obstacle],
        *,
        budget: Budget | None = None,
        dsys: DifferenceSystem | None = None,
    ) -> Obstacle | None:
        """The first of ``obstacles`` whose interior ``{A x >= b}`` meets, or ``None``
        (``budget`` checked before each, and adopted for the LPs from now on; ``dsys``: the
        rows as a difference system, used by the graph answers)."""
        if budget is not None:
            self.budget = budget
        keys = row_keys(A, b)
        for ob in obstacles:
            if budget is not None:
                budget.check()
            if self.meets_interior(A, b, ob, keys):
                return ob
        return None

    def unbounded(self, A: FloatArray) -> FloatArray | None:
        self.utests += 1
        if len(A) == 0:
            u = np.zeros(self.system.d)
            u[0] = 1.0
            return u
        t0 = time.perf_counter()
        r = unboundedness_test(
            A, method=self.method, tol=self.tol, backend=self.backend, time_limit=self._time_left()
        )
        self.utest_seconds += time.perf_counter() - t0
        if r.status is UStatus.UNBOUNDED:
            return r.direction
        if r.status is UStatus.BOUNDED:
            return None
        if r.time_limited:
            raise Exhausted(Reason.TIME_LIMIT)
        return self._exact_direction(A)

    def bounds(self, A: FloatArray, b: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(lo, hi)``: a box holding the cell ``{A x >= b}``, from ``2 d`` LPs (minimum and
        maximum of every coordinate), padded by ``tol.feasibility`` relative to each value. A
        side whose LP is unbounded, or not solved to optimality, is infinite: the box is for
        finding what the cell may reach (:mod:`~assemblyplan.constraints.local`), so it
        errs on the large side and never claims the cell empty."""
        d = self.system.d
        lo, hi = np.full(d, -np.inf), np.full(d, np.inf)
        if len(A) == 0:
            return lo, hi
        pad = self.tol.feasibility
        for c in range(d):
            e = np.zeros(d)
            e[c] = 1.0
            for maximize, out in ((False, lo), (True, hi)):
                self.lp_calls += 1
                r = self.backend.solve(e, A, b, maximize=maximize, time_limit=self._time_left())
                if r.time_limited:
                    raise Exhausted(Reason.TIME_LIMIT)
                if r.status is LPStatus.FEASIBLE:
                    v = r.objective
                    out[c] = v + (pad if maximize else -pad) * (1.0 + abs(v))
        return lo, hi

    def _exact_direction(self, A: FloatArray) -> FloatArray | None:
        """The cone ``{A u >= 0}`` decided exactly (:func:`~assemblyplan.lp.exact.exact_cone`)
        when the LP test could not: a unit direction (rounded), ``None`` when bounded."""
        b = self.budget
        r = exact_cone(A) if b is None else exact_cone(A, deadline=b.deadline, clock=b.clock)
        if r.direction is not None:
            top = max(abs(v) for v in r.direction)
            u = np.array([float(v / top) for v in r.direction])
            return u / np.linalg.norm(u)
        if r.status is LPStatus.INFEASIBLE:
            return None
        if r.time_limited:
            raise Exhausted(Reason.TIME_LIMIT)
        raise UndecidedLP()


class GraphCells(LPCells):
    """The same questions answered by graph algorithms (:mod:`assemblyplan.lp.difference`).

    For orthogonal assemblies every cell is a difference system; a question the graph cannot
    settle (a point or cycle failing its check, a row of another shape) goes to the LP.

    Parameters
    ----------
    system, backend, method, budget
        As for :class:`LPCells`.
    lp_utests : bool
        Graph feasibility, but the LP unboundedness test ``method`` (``cells="mixed"``: to
        measure the tests of §3 on orthogonal assemblies).
    """

    kind = "graph"

    def __init__(
        self,
        system: TranslationalSystem,
        backend: HighsBackend | None = None,
        method: str = "new",
        *,
        lp_utests: bool = False,
        budget: Budget | None = None,
    ) -> None:
        super().__init__(system, backend, method, budget=budget)
        self.lp_utests = lp_utests
        self.blocks = np.arange(self.system.d) % self.system.dimension  # one block per axis
        self._table: _BoxTable | None = None

    def _certified(
        self, A: FloatArray, b: FloatArray
    ) -> tuple[FloatArray | None, FloatArray | None]:
        if len(A) == 0:
            return self.system.start.copy(), None
        dsys = as_difference(A, b, self.blocks)
        if dsys is not None:
            self.graph_calls += 1
            r = difference_point(dsys, tol=self.tol)
            if r.status is LPStatus.FEASIBLE:
                assert r.point is not None
                return r.point, None
            if r.status is LPStatus.INFEASIBLE:
                return None, None
        return super()._certified(A, b)

    def first_met(
        self,
        A: FloatArray,
        b: FloatArray,
        obstacles: Iterable[Obstacle],
        *,
        budget: Budget | None = None,
        dsys: DifferenceSystem | None = None,
    ) -> Obstacle | None:
        """All at once for box obstacles: a difference cell's projection on ``p_i - p_j`` is
        the box of its per-axis bounds (longest paths), and it meets an obstacle's interior
        exactly when that box reaches into the obstacle's by the margin on every axis.
        ``dsys``: the rows already read as a difference system."""
        if budget is not None:
            self.budget = budget
        obstacles = list(obstacles)
        table = self._box_table()
        if table is None or not obstacles:
            return super().first_met(A, b, obstacles, budget=budget)
        if budget is not None:
            budget.check()
        if len(A) == 0:
            return obstacles[0]  # the whole space meets every obstacle
        if dsys is None:
            dsys = as_difference(A, b, self.blocks)
        if dsys is None:
            return super().first_met(A, b, obstacles, budget=budget)
        self.graph_calls += 1
        ids = np.array([ob.id for ob in obstacles], dtype=np.intp)
        pv, qv = table[0][ids], table[1][ids]
        shift, lo, hi = table[2][ids], table[3][ids], table[4][ids]
        bounds = difference_bounds(dsys, pv.ravel(), qv.ravel(), tol=self.tol)
        if bounds is None:  # an empty cell: let the LP say what it says
            return super().first_met(A, b, obstacles, budget=budget)
        ylo = bounds[0].reshape(pv.shape) + shift
        yhi = bounds[1].reshape(pv.shape) + shift
        m, r = self.tol.interior_margin, self.tol.roundoff
        meets = ((ylo <= hi - m + r) & (yhi >= lo + m - r) & (lo + m <= hi - m)).all(axis=1)
        hit = np.nonzero(meets)[0]
        return obstacles[int(hit[0])] if len(hit) else None

    def _box_table(self) -> _BoxTable | None:
        """Per obstacle and axis: the variables of ``p_i`` and ``p_j`` (``d`` for the base),
        the base's offset folded in, and the box."""
        sysm = self.system
        if self._table is not None or sysm.boxes is None:
            return self._table
        D, n = sysm.dimension, len(sysm.obstacles)
        pv = np.full((n, D), sysm.d, dtype=np.intp)
        qv = np.full((n, D), sysm.d, dtype=np.intp)
        shift = np.zeros((n, D))
        for o, ob in enumerate(sysm.obstacles):
            if ob.i in sysm.columns:
                pv[o] = sysm.columns[ob.i] + np.arange(D)
            else:
                shift[o] += sysm.fixed
            if ob.j in sysm.columns:
                qv[o] = sysm.columns[ob.j] + np.arange(D)
            else:
                shift[o] -= sysm.fixed
        box_lo, box_hi = sysm.boxes
        self._table = (pv, qv, shift, box_lo, box_hi)
        return self._table

    def unbounded(self, A: FloatArray) -> FloatArray | None:
        dsys = as_difference(A, np.zeros(len(A))) if len(A) and not self.lp_utests else None
        if dsys is None:
            return super().unbounded(A)
        self.utests += 1
        self.graph_calls += 1
        t0 = time.perf_counter()
        u = recession_direction(dsys)
        self.utest_seconds += time.perf_counter() - t0
        return u


def is_difference_system(system: TranslationalSystem) -> bool:
    """Whether every obstacle facet bounds one difference of two coordinates (orthogonal parts).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> from assemblyplan.constraints.translational import compile_translational
    >>> asm = make_assembly("pair", 3, [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]),
    ...                                spatial_part("B", boxes=[[1, 0, 0, 2, 1, 1]])])
    >>> is_difference_system(compile_translational(asm))
    True
    """
    if system.boxes is not None:
        return True
    if system.local is not None:  # obstacles not built yet: decide cells by LPs
        return False
    return all(as_difference(ob.rows, ob.rhs) is not None for ob in system.obstacles)


def make_oracle(
    system: TranslationalSystem,
    cells: str = "auto",
    unbounded_test: str = "new",
    backend: HighsBackend | None = None,
    *,
    budget: Budget | None = None,
) -> CellOracle:
    """The cell questions of a search on ``system``, answered as ``cells`` says.

    Parameters
    ----------
    system : TranslationalSystem
        Its ``tol`` decides every answer.
    cells : {"auto", "lp", "graph", "mixed"}
        ``"lp"``: :class:`LPCells`; ``"graph"``: :class:`GraphCells`; ``"mixed"``: graph
        feasibility with the LP unboundedness test; ``"auto"``: graph when every facet is a
        difference constraint (:func:`is_difference_system`), else LP.
    unbounded_test : {"new", "simple"}
        The LP unboundedness test (§3.3 or §3.2).
    backend : HighsBackend or None
        The LP solver (the thread's shared one when ``None``).
    budget : Budget or None
        The search's budget: its time left bounds every LP (:class:`LPCells`).

    Returns
    -------
    CellOracle
    """
    if cells not in CELL_MODES:
        raise ValueError(f"cells must be 'auto', 'lp', 'graph' or 'mixed'; got {cells!r}")
    if cells in ("graph", "mixed") or (cells == "auto" and is_difference_system(system)):
        return GraphCells(
            system, backend, unbounded_test, lp_utests=cells == "mixed", budget=budget
        )
    return LPCells(system, backend, unbounded_test, budget=budget)
