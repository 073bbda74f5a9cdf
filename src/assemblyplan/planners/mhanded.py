"""m-handed one-shot disassembly of planar and spatial parts (paper §4.2, §4.2.2, §5.2).

Every part but the base gets a constant velocity; the motion separates the assembly when every
pair's relative velocity lies in the pair's allowed cone (a ray that never enters the open
configuration-space obstacle). The velocity constraints are system (1) of §4.2.1: a conjunction
over the pairs of (disjunctions of) convex cones, compiled by
:mod:`assemblyplan.constraints.mhanded`. The planner:

1. **All pairs separated**: Dawson's construction, no LP. The convex hulls of pairwise separated
   parts have disjoint interiors and are star-shaped about their centroids, so moving every part
   with velocity ``c_i - c_base`` (``c`` the hull centroids) never makes two parts overlap: at
   time ``t`` the assembly is the initial one scaled by ``1 + t`` with every hull shrunk about
   its centre.
2. **The convex cell** of all non-disjunctive pairs: one unboundedness test (§3.3). Bounded means
   interlocked (every cell of the normal form lies inside it); with no disjunctive pair it
   decides (the paper's polynomial case of no separated pair).
3. **The paper's heuristic**: the convex cell is projected into each disjunctive pair's
   relative-velocity plane; a disjunction whose cone contains the projection is implied and
   dropped (one implied-inequality LP per cone row, :mod:`assemblyplan.lp.implied`).
4. **Lazy search of the disjunctive normal form** with early stop. ``search="dnf"`` walks the
   normal form cell by cell, as the paper does. ``search="backtrack"`` (default) tests partial
   conjunctions: a bounded partial cell prunes every cell below it, and an unbounded direction
   that already satisfies the remaining disjunctions ends the search. Both are exhaustive when
   they answer "interlocked"; a budget that runs out answers "unknown".

**Time.** Every LP (the unboundedness tests, the heuristic's, the certificate's) is bounded by
the time the budget has left (a HiGHS time limit per solve, :meth:`HighsBackend.limit`); one
stopped by it ends the search with "unknown" for reason ``time_limit``, never
``undecided_lp``, which is kept for LPs the solver could not decide.

The answer is a velocity per part; parts of equal velocity form groups, and the number of hands
is the number of groups that move relative to the base (groups minus one). ``min_hands``
searches for the fewest hands of any one-shot separating motion (:func:`min_hands_search`);
when it finds fewer than the first answer's, its motion becomes the answer.

**Certificate.** An ``interlocked`` answer comes with the search tree as its proof (kind
``"bounded_cells"``, :attr:`MHandedResult.certificate`), which
:func:`assemblyplan.checker.mhanded_certificate.check_bounded_cells` re-checks from the geometry
alone::

    {"kind": "bounded_cells", "parts": [names], "base": name, "tree": NODE,
     "within": [{"pair": [name_i, name_j], "rows": Q}, ...]}   (in space; optional)
    NODE = {"leaf": {"multipliers": [z per inequality row], "eq_multipliers": [w per equality]}}
         | {"branch": [name_i, name_j], "children": [NODE per alternative of the pair]}

The root's cell is the conjunction of the pairs with one alternative (``convex`` and
``blocked``, in pair order); a node's cell adds the alternatives chosen on the way to it (child
``k`` of a branch on a disjunctive pair takes that pair's alternative ``k``). A leaf's rows are
its cell's inequality rows and equality rows in that order, each scaled to unit length; its
multipliers ``z > 0`` (largest 1) and ``w`` cancel, ``A^T z + E^T w = 0``, and ``[A; E]`` has full
column rank, so its cell holds no direction but 0 (Stiemke). ``within`` lists, in the order
they were compiled, the spatial pairs whose alternatives are their allowed directions in the
subspace ``Q (v_i - v_j) = 0`` (:func:`~assemblyplan.geometry.cones_within.directions_within`):
each subspace is implied by the equality rows of the pairs with one alternative that are not
listed or listed before it, so every motion lies in it. Every one-shot motion lies in the
root's cell and, at each branch, in one child's cell, so it ends in a leaf: it is 0. The
multipliers are the unboundedness test's own certificate (one extra LP when it would not
check); a tree of more than :data:`MAX_CERTIFICATE_NODES` nodes, or deeper than
:data:`MAX_CERTIFICATE_DEPTH`, is not written (``stats["certificate"]`` says why).

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.constraints.mhanded import compile_mhanded
>>> from assemblyplan.planners.mhanded import plan_mhanded
>>> sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]
>>> asm = make_assembly("row", 2, [planar_part("A", sq(0, 0)), planar_part("B", sq(1, 0))])
>>> r = plan_mhanded(compile_mhanded(asm))
>>> r.verdict, r.hands, r.groups
('disassemblable', 1, [['A'], ['B']])
"""

from __future__ import annotations

import itertools
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted, Reason
from assemblyplan.constraints.mhanded import MHandedSystem, PairConstraint
from assemblyplan.lp.certificates import check_bounded_unit
from assemblyplan.lp.highs import HighsBackend, default_backend
from assemblyplan.lp.implied import implied_inequality
from assemblyplan.lp.outcome import BoundedCertificate, UStatus
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.unboundedness import unboundedness_test
from assemblyplan.planners.groups import velocity_groups
from assemblyplan.plans import PlanNode
from assemblyplan.tolerance import Tolerance

__all__ = [
    "CERTIFICATE_KIND",
    "MAX_CERTIFICATE_DEPTH",
    "MAX_CERTIFICATE_NODES",
    "SEARCHES",
    "MHandedResult",
    "min_hands_search",
    "plan_mhanded",
    "stiemke_multipliers",
    "to_node",
]

FloatArray = NDArray[np.float64]
_Node = dict[str, Any] | None
"""A node of a certificate's search tree while it is recorded (``None``: not recorded)."""
SEARCHES = ("backtrack", "dnf")
CERTIFICATE_KIND = "bounded_cells"
MAX_CERTIFICATE_NODES = 20_000
"""Largest search tree written into an ``interlocked`` certificate (nodes)."""
MAX_CERTIFICATE_DEPTH = 100
"""Deepest search tree written into a certificate (branchings on one path): the tree is nested
JSON, and readers recurse."""


@dataclass
class MHandedResult:
    """Outcome of :func:`plan_mhanded`.

    Attributes
    ----------
    verdict : str
        ``"disassemblable"``, ``"interlocked"`` (proved: the search was exhaustive) or
        ``"unknown"`` (a budget ran out, or an LP could not be decided).
    velocities : (k, D) float array or None
        One velocity per part (the base's is 0), fastest part at unit speed.
    groups : list of list of str
        Parts of equal velocity; the base's group first.
    hands : int or None
        Moving groups (groups minus one).
    min_hands : int or None
        Fewest hands of any one-shot motion, when asked for.
    min_hands_proved : bool
        Whether ``min_hands`` is proved optimal (otherwise it is an upper bound).
    stats : dict
        ``cells_tested``, ``heuristic_settled``, ``disjunctive_pairs``, ``separated_pairs``,
        ``nonseparated_pairs``, ``unboundedness_tests``, ``lp_calls``, ``seconds`` per phase,
        ``decided_by`` and, for "unknown", what was explored; for "interlocked" without a
        certificate, ``certificate`` says why there is none.
    reason : str or None
        Why the verdict is "unknown" (a :class:`assemblyplan.budget.Reason` value).
    certificate : dict or None
        For "interlocked": the search tree with a Stiemke certificate per leaf (kind
        ``"bounded_cells"``, see the module docstring); ``None`` otherwise, when not asked for,
        or when too large.
    """

    verdict: str
    velocities: FloatArray | None = None
    groups: list[list[str]] = field(default_factory=list)
    hands: int | None = None
    min_hands: int | None = None
    min_hands_proved: bool = False
    stats: dict[str, Any] = field(default_factory=dict)
    reason: str | None = None
    certificate: dict[str, Any] | None = None


def _stack(
    blocks: Sequence[tuple[FloatArray, FloatArray]], d: int
) -> tuple[FloatArray, FloatArray]:
    rows = [b[0] for b in blocks if len(b[0])]
    eqs = [b[1] for b in blocks if len(b[1])]
    A = np.vstack(rows) if rows else np.zeros((0, d))
    E = np.vstack(eqs) if eqs else np.zeros((0, d))
    return A, E


def _satisfies(system: MHandedSystem, pair: PairConstraint, x: FloatArray, tol: float) -> bool:
    """Whether the relative velocity of ``pair`` under ``x`` lies in one of its cones."""
    if pair.kind == "free":
        return True
    rel = system.relative(pair.i, pair.j, x)
    scale = max(float(np.abs(x).max(initial=0.0)), sys.float_info.min)  # x = 0: no division
    if pair.kind == "blocked":
        return float(np.abs(rel).max()) <= tol * scale
    return any(bool(np.all(c @ rel >= -tol * scale)) for c in pair.rel_cones)


class _Tester:
    """Unboundedness tests of cells, counted against the budget.

    Each test's LPs are bounded by the time the budget has left; a test left undecided
    because that time ran out raises :class:`~assemblyplan.budget.Exhausted` (reason
    ``time_limit``), so that the answer is "unknown" for the time, not for the solver.
    """

    def __init__(
        self,
        system: MHandedSystem,
        method: str,
        tol: Tolerance,
        backend: HighsBackend,
        budget: Budget | None = None,
    ) -> None:
        self.system, self.method, self.tol, self.backend = system, method, tol, backend
        self.budget = budget
        self.tests = 0
        self.numerical = 0
        self.bounded: BoundedCertificate | None = None
        """The Stiemke certificate of the last cell found bounded (``None`` for ``d = 0``)."""

    def test(self, A: FloatArray, E: FloatArray) -> tuple[str, FloatArray | None]:
        """``("unbounded", u)``, ``("bounded", None)`` or ``("unknown", None)``; raises
        :class:`~assemblyplan.budget.Exhausted` when the time ran out during the test."""
        self.tests += 1
        self.bounded = None
        if self.system.d == 0:
            return "bounded", None
        if len(A) == 0 and len(E) == 0:
            u = np.zeros(self.system.d)
            u[0] = 1.0
            return "unbounded", u
        r = unboundedness_test(
            A if len(A) else np.zeros((0, self.system.d)),
            A_eq=E if len(E) else None,
            method=self.method,
            tol=self.tol,
            backend=self.backend,
            time_limit=None if self.budget is None else self.budget.time_left(),
        )
        if r.status is UStatus.UNBOUNDED:
            return "unbounded", r.direction
        if r.status is UStatus.BOUNDED:
            if isinstance(r.certificate, BoundedCertificate):
                self.bounded = r.certificate
            return "bounded", None
        if r.time_limited:
            raise Exhausted(Reason.TIME_LIMIT)
        self.numerical += 1
        return "unknown", None


def _unit_rows(M: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``M`` with unit rows, and the row norms (no row of a cell is zero)."""
    norms = np.sqrt(np.einsum("ij,ij->i", M, M)) if len(M) else np.ones(0)
    return M / norms[:, None] if len(M) else M, norms


def _scaled(z: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The multipliers scaled to ``max(z) = 1`` (or ``max |w| = 1`` without inequalities)."""
    top = float(z.max()) if len(z) else float(np.abs(w).max(initial=0.0))
    if not math.isfinite(top) or top <= 0:
        return z, w
    return z / top, w / top


def stiemke_multipliers(
    A: FloatArray,
    E: FloatArray,
    tol: Tolerance,
    backend: HighsBackend,
    known: BoundedCertificate | None = None,
) -> tuple[FloatArray, FloatArray] | None:
    """Multipliers that prove ``{u : A u >= 0, E u = 0} = {0}``, for the rows scaled to unit.

    ``z > 0`` (largest 1) and ``w`` with ``A^T z + E^T w = 0``, checked together with the full
    column rank of ``[A; E]`` (:func:`assemblyplan.lp.certificates.check_bounded_unit`). The
    unboundedness test's own certificate ``known`` (in the caller's rows) is used when it
    checks; otherwise one LP, ``max t`` subject to ``A^T z + E^T w = 0, t <= z <= 1``, looks
    for them. ``None`` when neither checks (the cell is not proved bounded).

    Examples
    --------
    >>> from assemblyplan.lp.highs import default_backend
    >>> from assemblyplan.tolerance import Tolerance
    >>> A = np.array([[1.0, 0.0], [0.0, 2.0], [-1.0, -1.0]])
    >>> z, w = stiemke_multipliers(A, np.zeros((0, 2)), Tolerance(), default_backend())
    >>> z.round(6).tolist(), w.tolist()
    ([0.707107, 0.707107, 1.0], [])
    >>> stiemke_multipliers(A[:2], np.zeros((0, 2)), Tolerance(), default_backend()) is None
    True
    """
    d = A.shape[1] if len(A) else E.shape[1]
    Au, na = _unit_rows(A)
    Eu, ne = _unit_rows(E)
    if known is not None and len(known.z) == len(A) and len(known.w) == len(E):
        z, w = _scaled(np.asarray(known.z) * na, np.asarray(known.w) * ne)
        if check_bounded_unit(Au, Eu, z, w, tol):
            return z, w
    n, m = len(Au), len(Eu)
    if n == 0:  # only equalities: w = 0 cancels, the rank decides
        z, w = np.zeros(0), np.zeros(m)
        return (z, w) if check_bounded_unit(Au, Eu, z, w, tol) else None
    # variables (z, w, t): d rows A^T z + E^T w = 0, n rows z - t >= 0; z <= 1
    rows = np.zeros((d + n, n + m + 1))
    rows[:d, :n] = Au.T
    rows[:d, n : n + m] = Eu.T
    rows[d:, :n] = np.eye(n)
    rows[d:, -1] = -1.0
    lower = np.zeros(d + n)
    upper = np.concatenate([np.zeros(d), np.full(n, np.inf)])
    cols_hi = np.concatenate([np.ones(n), np.full(m + 1, np.inf)])
    c = np.zeros(n + m + 1)
    c[-1] = 1.0
    sol = backend.solve(c, rows, lower, upper, None, cols_hi, maximize=True)
    if sol.status is not LPStatus.FEASIBLE or sol.x is None:
        return None
    z, w = _scaled(sol.x[:n], sol.x[n : n + m])
    return (z, w) if check_bounded_unit(Au, Eu, z, w, tol) else None


Alternative = tuple[FloatArray, FloatArray]


class _Tree:
    """The search tree of a proof, recorded while the search runs (see the module docstring).

    Nodes are dicts filled in place: a branching gets ``"branch"`` and ``"children"``, a
    bounded cell ``"leaf"``, at first only the alternatives chosen on its path and the
    unboundedness test's multipliers (cheap: most searches find a motion and drop the tree);
    :meth:`certificate` turns them into checked unit-row multipliers. ``failed`` says why no
    certificate can be written (too many nodes, too deep, a leaf without checked multipliers);
    then nothing more is recorded.
    """

    def __init__(self, system: MHandedSystem, tester: _Tester) -> None:
        self.system, self.tester = system, tester
        self.root: dict[str, Any] = {}
        self.nodes = 1
        self.failed: str | None = None

    def leaf(self, node: _Node, chosen: tuple[Alternative, ...]) -> None:
        """Record that the cell of the root and ``chosen``, just tested, is bounded."""
        if node is not None and self.failed is None:
            node["leaf"] = (chosen, self.tester.bounded)

    def branch(self, node: _Node, pair: PairConstraint, depth: int) -> list[_Node]:
        """Record a branching on ``pair`` at ``node`` (at ``depth`` branchings from the root):
        one new node per alternative (``None`` once recording has stopped)."""
        k = len(pair.alternatives)
        if node is None or self.failed is not None:
            return [None] * k
        if depth >= MAX_CERTIFICATE_DEPTH:
            self.failed = f"too deep (more than {MAX_CERTIFICATE_DEPTH} branchings on a path)"
            return [None] * k
        self.nodes += k
        if self.nodes > MAX_CERTIFICATE_NODES:
            self.failed = f"too large (more than {MAX_CERTIFICATE_NODES} nodes)"
            return [None] * k
        children: list[dict[str, Any]] = [{} for _ in range(k)]
        names = self.system.names
        node["branch"] = [names[pair.i], names[pair.j]]
        node["children"] = children
        return list(children)

    def certificate(self, base: Sequence[Alternative]) -> dict[str, Any] | None:
        """The ``bounded_cells`` certificate of a search that proved every leaf bounded
        (``base``: the root cell's blocks), or ``None`` (then ``failed`` says why)."""
        if self.failed is not None:
            return None
        s, t = self.system, self.tester
        todo = [self.root]
        while todo:
            node = todo.pop()
            if "children" in node:
                todo.extend(node["children"])
                continue
            if "leaf" not in node:
                self.failed = "a cell of the search was not decided"
                return None
            chosen, known = node["leaf"]
            if s.d == 0:
                node["leaf"] = {"multipliers": [], "eq_multipliers": []}
                continue
            A, E = _stack([*base, *chosen], s.d)
            got = stiemke_multipliers(A, E, t.tol, t.backend, known)
            if got is None:
                self.failed = "a bounded cell without checked multipliers"
                return None
            node["leaf"] = {"multipliers": got[0].tolist(), "eq_multipliers": got[1].tolist()}
        cert: dict[str, Any] = {
            "kind": CERTIFICATE_KIND,
            "parts": list(s.names),
            "base": s.names[s.base],
            "tree": self.root,
        }
        if s.restricted:
            cert["within"] = [
                {"pair": [s.names[p.i], s.names[p.j]], "rows": np.asarray(p.within).tolist()}
                for p in (s.pairs[k] for k in s.restricted)
            ]
        return cert


def _heuristic(
    system: MHandedSystem,
    A: FloatArray,
    E: FloatArray,
    pairs: list[PairConstraint],
    tol: Tolerance,
    backend: HighsBackend,
    budget: Budget | None = None,
) -> tuple[list[PairConstraint], int]:
    """Drop the disjunctive pairs whose constraint the convex cell already implies (§4.2.1).

    ``budget`` is checked per pair and bounds every LP by the time it has left; an LP stopped
    by that time raises :class:`~assemblyplan.budget.Exhausted`."""
    left = []
    calls = 0
    for pair in pairs:
        if budget is not None:
            budget.check()
        L = system.relative_map(pair.i, pair.j)
        settled = False
        for cone in pair.rel_cones:
            ok = True
            for row in cone:
                calls += 1
                stopped = backend.time_limited
                with backend.limit(None if budget is None else budget.time_left()):
                    got = implied_inequality(A, E, row @ L, tol, backend)
                if backend.time_limited > stopped:
                    raise Exhausted(Reason.TIME_LIMIT)
                if got.value != "feasible":
                    ok = False
                    break
            if ok:
                settled = True
                break
        if not settled:
            left.append(pair)
    return left, calls


def _search_backtrack(
    system: MHandedSystem,
    base: list[tuple[FloatArray, FloatArray]],
    pairs: list[PairConstraint],
    tester: _Tester,
    budget: Budget,
    tree: _Tree | None = None,
) -> tuple[str, FloatArray | None]:
    d = system.d
    tol = system.tol.length
    explored_all = True
    stack: list[tuple[tuple[FloatArray, FloatArray], ...]] = [()]
    nodes: list[_Node] = [None if tree is None else tree.root]
    while stack:
        chosen = stack.pop()
        node = nodes.pop()
        A, E = _stack([*base, *chosen], d)
        budget.spend()
        verdict, u = tester.test(A, E)
        if verdict == "bounded":
            if tree is not None:
                tree.leaf(node, chosen)
            continue
        if verdict == "unknown":
            explored_all = False  # cannot prune on an undecided cell, nor conclude from it
            continue
        assert u is not None
        open_pairs = [p for p in pairs if not _satisfies(system, p, u, tol)]
        if not open_pairs:
            return "found", u
        # branch on the open pair with the fewest alternatives
        pick = min(open_pairs, key=lambda p: len(p.alternatives))
        children: list[_Node] = [None] * len(pick.alternatives)
        if tree is not None:
            children = tree.branch(node, pick, len(chosen))
        for alt, child in zip(reversed(pick.alternatives), reversed(children), strict=True):
            stack.append((*chosen, alt))
            nodes.append(child)
    return ("exhausted" if explored_all else "unknown"), None


def _search_dnf(
    system: MHandedSystem,
    base: list[tuple[FloatArray, FloatArray]],
    pairs: list[PairConstraint],
    tester: _Tester,
    budget: Budget,
    tree: _Tree | None = None,
) -> tuple[str, FloatArray | None]:
    explored_all = True
    # the normal form as a tree: a branching on every pair in turn, one leaf per cell
    size, level = 1, 1
    for p in pairs:
        level *= len(p.alternatives)
        size += level
        if size > MAX_CERTIFICATE_NODES:
            break
    if tree is not None and size > MAX_CERTIFICATE_NODES:
        tree.failed = f"too large (more than {MAX_CERTIFICATE_NODES} nodes)"
    choices = [range(len(p.alternatives)) for p in pairs]
    for combo in itertools.product(*choices):
        cell = [p.alternatives[k] for p, k in zip(pairs, combo, strict=True)]
        A, E = _stack([*base, *cell], system.d)
        budget.spend()
        verdict, u = tester.test(A, E)
        if verdict == "unbounded":
            return "found", u
        if verdict == "unknown":
            explored_all = False
        elif tree is not None and tree.failed is None:
            node: _Node = tree.root
            for depth, (p, k) in enumerate(zip(pairs, combo, strict=True)):
                if node is None:
                    break
                if "children" not in node:
                    tree.branch(node, p, depth)
                node = node["children"][k] if "children" in node else None
            tree.leaf(node, tuple(cell))
    return ("exhausted" if explored_all else "unknown"), None


def _finish(
    system: MHandedSystem, x: FloatArray | None, velocities: FloatArray | None
) -> tuple[FloatArray, list[list[int]]]:
    """Velocities (unit top speed, groups snapped to exactly equal vectors) and groups."""
    if velocities is None:
        assert x is not None
        v = system.velocities(x)
    else:
        v = velocities.copy()
    speed = float(np.abs(v).max(initial=0.0))
    if speed > 0:
        v = v / speed
    v[np.abs(v) <= system.tol.roundoff] = 0.0  # round-off of the LP, not motion
    members = velocity_groups(v, system.base, system.tol)
    snapped = v.copy()
    for g, idxs in enumerate(members):
        rep = np.zeros(system.dimension) if g == 0 else v[idxs[0]]
        for idx in idxs:
            snapped[idx] = rep
    flat = np.zeros(system.d)
    for part, c in system.columns.items():
        flat[c : c + system.dimension] = snapped[part]
    if all(_satisfies(system, p, flat, system.tol.length) for p in system.pairs):
        v = snapped
    else:  # snapping broke a constraint: keep the exact velocities, every part its own group
        members = [[system.base]] + [[i] for i in range(len(v)) if i != system.base]
    return v, [m for m in members if m]


def plan_mhanded(
    system: MHandedSystem,
    *,
    budget: Budget | None = None,
    heuristic: bool = True,
    search: str = "backtrack",
    min_hands: bool = False,
    unbounded_test: str = "new",
    extra_equalities: FloatArray | None = None,
    convex_first: bool = True,
    backend: HighsBackend | None = None,
    certify: bool = True,
) -> MHandedResult:
    """Find a one-shot separating motion, or prove that none exists.

    Parameters
    ----------
    system : MHandedSystem
        From :func:`assemblyplan.constraints.mhanded.compile_mhanded` (with the tolerance).
    budget : Budget or None
        Every cell tested is spent on it; running out answers "unknown" (``None``: no limit).
    heuristic : bool
        Use the paper's projection heuristic to drop implied disjunctions.
    search : {"backtrack", "dnf"}
        How the disjunctive normal form is explored.
    min_hands : bool
        Also search for the fewest hands (:func:`min_hands_search`); the answer's motion is
        then one with the fewest hands found.
    unbounded_test : {"new", "simple"}
        The unboundedness test (§3.3 or §3.2).
    extra_equalities : (e, d) float array or None
        Rows ``R x = 0`` added to every cell (used by the min-hands search to merge parts).
    convex_first : bool
        Test the convex cell of the single-cone pairs before anything else (step 2 of the
        module docstring). Off, the planner runs as the paper describes it: the heuristic, then
        the normal form (with ``heuristic=False, search="dnf"``: the paper's baseline).
    backend : HighsBackend or None
    certify : bool
        Record the search tree, and for "interlocked" write it as the result's
        ``certificate`` (never with ``extra_equalities``: those cells are not the assembly's).

    Returns
    -------
    MHandedResult
    """
    if search not in SEARCHES:
        raise ValueError(f"search must be one of {SEARCHES}; got {search!r}")
    be = backend if backend is not None else default_backend()
    budget = Budget() if budget is None else budget
    t0 = time.perf_counter()
    try:
        res = _decide(
            system,
            heuristic,
            search,
            budget,
            unbounded_test,
            extra_equalities,
            convex_first,
            be,
            certify and extra_equalities is None,
        )
    except Exhausted as exc:
        stats = {"decided_by": f"stopped ({exc.reason.value})", "seconds": {}}
        res = MHandedResult("unknown", stats=stats, reason=exc.reason.value)
    if min_hands and res.verdict == "disassemblable":
        t = time.perf_counter()
        best, proved, explored, fewer = min_hands_search(
            system,
            res,
            budget=budget,
            heuristic=heuristic,
            search=search,
            unbounded_test=unbounded_test,
            backend=be,
        )
        if fewer is not None:  # the answer's motion is the one with the fewest hands
            res.velocities, res.groups, res.hands = fewer.velocities, fewer.groups, fewer.hands
        res.min_hands, res.min_hands_proved = best, proved
        res.stats["min_hands_assignments"] = explored
        res.stats["seconds"]["min_hands"] = time.perf_counter() - t
    res.stats["seconds"]["total"] = time.perf_counter() - t0
    return res


def _decide(
    system: MHandedSystem,
    heuristic: bool,
    search: str,
    budget: Budget,
    unbounded_test: str,
    extra_equalities: FloatArray | None,
    convex_first: bool,
    be: HighsBackend,
    certify: bool,
) -> MHandedResult:
    t0 = time.perf_counter()
    tol = system.tol
    spent0 = budget.spent
    calls0 = be.calls
    d = system.d
    seconds: dict[str, float] = {}
    constrained = [p for p in system.pairs if p.kind != "free"]
    stats: dict[str, Any] = {
        "pairs": len(system.pairs),
        "separated_pairs": sum(p.separated for p in system.pairs),
        "nonseparated_pairs": sum(not p.separated for p in system.pairs),
        "disjunctive_pairs": sum(p.kind == "disjunctive" for p in system.pairs),
        "cells_tested": 0,
        "heuristic_settled": 0,
        "unboundedness_tests": 0,
        "lp_calls": 0,
        "seconds": seconds,
    }

    def done(
        verdict: str,
        x: FloatArray | None = None,
        v: FloatArray | None = None,
        reason: str | None = None,
        **kw: Any,
    ) -> MHandedResult:
        stats["cells_tested"] = budget.spent - spent0
        stats["unboundedness_tests"] = tester.tests
        stats["lp_calls"] = be.calls - calls0
        stats.update(kw)
        res = MHandedResult(verdict, stats=stats, reason=reason)
        if verdict == "interlocked" and tree is not None:
            t = time.perf_counter()
            stopped = be.time_limited
            with be.limit(budget.time_left()):  # the certificate's LPs too
                res.certificate = tree.certificate(base_blocks)
            seconds["certificate"] = time.perf_counter() - t
            if res.certificate is None and be.time_limited > stopped:
                tree.failed = "the time limit ran out while it was written"
            if res.certificate is None:
                stats["certificate"] = tree.failed
        if verdict == "disassemblable":
            vel, members = _finish(system, x, v)
            res.velocities = vel
            res.groups = [[system.names[i] for i in g] for g in members]
            res.hands = len(members) - 1
        seconds["total"] = time.perf_counter() - t0
        return res

    convex = [p for p in system.pairs if p.kind in ("convex", "blocked")]
    disjunctive = [p for p in system.pairs if p.kind == "disjunctive"]
    base_blocks = [p.alternatives[0] for p in convex]
    if extra_equalities is not None and len(extra_equalities):
        base_blocks.append((np.zeros((0, d)), extra_equalities))
    tester = _Tester(system, unbounded_test, tol, be, budget)
    tree = _Tree(system, tester) if certify else None
    if len(system.names) < 2:
        if tree is not None:  # no velocity at all (d = 0): nothing to prove
            tree.leaf(tree.root, ())
        return done("interlocked", decided_by="single part")
    if extra_equalities is None and all(p.separated for p in constrained):
        # Dawson: radial motion about the hull centroids separates pairwise separated parts.
        v = system.reference - system.reference[system.base]
        if len(constrained) == 0 or float(np.abs(v).max()) > 0:
            return done("disassemblable", v=v, decided_by="dawson")
    A, E = _stack(base_blocks, d)
    if convex_first:
        t = time.perf_counter()
        budget.spend()
        verdict, u = tester.test(A, E)
        seconds["convex_cell"] = time.perf_counter() - t
        if verdict == "bounded":
            if tree is not None:
                tree.leaf(tree.root, ())
            return done("interlocked", decided_by="convex cell bounded")
        if verdict == "unknown":
            return done(
                "unknown",
                reason=Reason.UNDECIDED_LP.value,
                decided_by="convex cell undecided (numerical)",
            )
        assert u is not None
        if all(_satisfies(system, p, u, system.tol.length) for p in disjunctive):
            return done("disassemblable", x=u, decided_by="convex cell")
    if heuristic:
        t = time.perf_counter()
        before = len(disjunctive)
        disjunctive, _ = _heuristic(system, A, E, disjunctive, tol, be, budget)
        stats["heuristic_settled"] = before - len(disjunctive)
        seconds["heuristic"] = time.perf_counter() - t
    t = time.perf_counter()
    run = _search_backtrack if search == "backtrack" else _search_dnf
    outcome, u = run(system, base_blocks, disjunctive, tester, budget, tree)
    seconds["search"] = time.perf_counter() - t
    stats["remaining_disjunctive_pairs"] = len(disjunctive)
    if outcome == "found":
        res = done("disassemblable", x=u, decided_by=f"{search} search")
    elif outcome == "exhausted":
        res = done("interlocked", decided_by=f"{search} search exhausted")
    else:
        res = done(
            "unknown",
            reason=Reason.UNDECIDED_LP.value,
            decided_by=f"{search} search stopped (numerical trouble in some cells)",
        )
    return res


def _merge_rows(system: MHandedSystem, labels: Sequence[int], parts: Sequence[int]) -> FloatArray:
    """Equalities ``v_p = v_q`` for parts of equal label; label 0 means "with the base"."""
    rows = []
    first: dict[int, int] = {}
    for part, lab in zip(parts, labels, strict=False):
        if lab == 0:
            rows.append(system.relative_map(part, system.base))
        elif lab in first:
            rows.append(system.relative_map(part, first[lab]))
        else:
            first[lab] = part
    return np.vstack(rows) if rows else np.zeros((0, system.d))


def min_hands_search(
    system: MHandedSystem,
    found: MHandedResult,
    *,
    budget: Budget | None = None,
    heuristic: bool = True,
    search: str = "backtrack",
    unbounded_test: str = "new",
    backend: HighsBackend | None = None,
) -> tuple[int, bool, int, MHandedResult | None]:
    """Fewest hands of a one-shot separating motion: ``(hands, proved, assignments tried,
    motion)``, the last the answer with that many hands when it is fewer than ``found``'s
    (``None`` otherwise).

    For ``h = 1, 2, ...`` below the hands of the motion already found, the non-base parts are
    assigned labels ``0..h`` (0: moves with the base) part by part, in canonical order; a partial
    assignment adds the equalities ``v_p = v_q`` of equal labels, and when the m-handed search
    proves that no motion satisfies them, no completion can either, so the branch is pruned. A
    complete assignment with a motion proves ``h`` hands suffice. The answer is proved optimal
    when every smaller ``h`` was refuted exhaustively; otherwise (the ``budget`` gave out) it is
    an upper bound.
    """
    assert found.hands is not None
    budget = Budget() if budget is None else budget
    best = found.hands
    movable = [i for i in range(len(system.names)) if i != system.base]
    explored = 0
    proved = True
    for h in range(1, best):
        stack: list[tuple[int, ...]] = [()]
        complete = True
        while stack:
            if budget.expired() is not None:
                return best, False, explored, None
            labels = stack.pop()
            explored += 1
            E = _merge_rows(system, labels, movable)
            r = plan_mhanded(
                system,
                budget=budget,
                heuristic=heuristic,
                search=search,
                extra_equalities=E,
                unbounded_test=unbounded_test,
                backend=backend,
            )
            if r.verdict == "interlocked":
                continue  # no motion with these merges: prune
            if r.verdict == "unknown":
                complete = False
                continue
            if len(labels) == len(movable):  # r.hands <= h: labels may meet in one velocity
                return min(h, r.hands or h), proved, explored, r
            top = max(labels, default=0)
            for lab in range(min(top + 1, h), -1, -1):
                stack.append((*labels, lab))
        if not complete:
            proved = False
    return best, proved, explored, None


def to_node(system: MHandedSystem, result: MHandedResult) -> PlanNode:
    """The plan node of an m-handed answer: one waypoint (the input placement), one escape.

    Without a motion the node has no escape (its parts are stuck).
    """
    names = system.names
    zero = dict.fromkeys(names, (0.0,) * system.dimension)
    if result.verdict != "disassemblable" or result.velocities is None:
        return PlanNode(tuple(names), (zero,))
    vel = {n: tuple(float(x) for x in v) for n, v in zip(names, result.velocities, strict=True)}
    return PlanNode(tuple(names), (zero,), vel)
