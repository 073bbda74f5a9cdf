"""Re-check a ``bounded_cells`` certificate: no one-shot motion separates the parts (§4.2).

The m-handed planner (``assemblyplan.planners.mhanded``) answers ``interlocked`` when its search
over the pairs' allowed relative velocities ends, on every branch, in a cell that holds no
direction but 0. It hands the search tree over as a certificate; this module rebuilds every
pair's allowed velocities from the parts' pieces in the assembly file with the geometry layer
alone (in the plane :func:`assemblyplan.geometry.cones.pair_directions`, in space
:func:`assemblyplan.geometry.cones3d.spatial_directions`; no planner, no compiled constraints)
and walks the tree:

* the variables are the velocities of the certificate's parts but its ``base`` (``D`` = 2 or 3
  per part, in the order of ``parts``); a pair ``(i, j)`` (``i`` listed before ``j``) allows the
  relative velocities ``v_i - v_j`` of a union of convex cones ``{w : R w >= 0}`` (in space
  ``{w : R w >= 0, Q w = 0}``; its *alternatives*); a pair allowing only ``v_i = v_j`` has the
  one alternative of the ``D`` equalities, a pair allowing everything has none;
* in space, the certificate's optional ``within`` list names pairs, in order, with orthonormal
  rows ``Q``: such a pair's alternatives are its allowed directions in the subspace
  ``Q (v_i - v_j) = 0`` only (:func:`assemblyplan.geometry.cones_within.directions_within`),
  and the rows ``Q (v_i - v_j)`` must lie in the span of the equality rows of the pairs with one
  alternative that are not listed or listed before it: those equalities hold for every allowed
  velocity, so the pair loses nothing outside the subspace;
* the root's cell is the conjunction of every pair with exactly one alternative, in pair order
  (``(0, 1), (0, 2), ..., (1, 2), ...``); child ``k`` of a branch on a pair with several
  alternatives adds that pair's alternative ``k`` to its parent's cell, and a branch must have
  one child per alternative: every velocity allowed by all pairs lies in the root's cell and,
  at each branch, in some child's cell, so it reaches a leaf;
* a leaf's cell ``{u : A u >= 0, E u = 0}``, rows scaled to unit length, inequalities then
  equalities, each in the order above (root, then the chosen alternatives from the top down),
  holds only 0: its ``multipliers`` ``z`` and ``eq_multipliers`` ``w``, scaled to ``max(z) = 1``,
  have every ``z >= tol.positive`` and ``|A^T z + E^T w|_inf <= tol.dual * max(1, |z|_1 +
  |w|_1)``, and ``[A; E]`` has full column rank (smallest singular value above ``tol.rank`` times
  the largest). Then ``A u >= 0, E u = 0`` gives ``z.(A u) = 0``, so ``A u = 0``, so ``u = 0``
  (Stiemke).

So the only velocities that respect every pair are 0: no one-shot motion moves any part
relative to the others. The coordinates are normalised as the planner's compilation does
(centred on the parts' bounding box and divided by its diagonal), so the cones' tolerances
(``tol.roundoff``, ``tol.contact``, ``tol.angle``) are relative to the pieces involved and the
rows come out the same; the multiplier tests are on unit rows.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> ring = planar_part("ring", [[0, 0], [3, 0], [3, 3], [0, 3]], [[[1, 1], [2, 1], [2, 2], [1, 2]]])
>>> peg = planar_part("peg", [[1, 1], [2, 1], [2, 2], [1, 2]])
>>> asm = make_assembly("ring", 2, [ring, peg])
>>> leaf = {"leaf": {"multipliers": [], "eq_multipliers": [0.0, 0.0]}}  # v_peg = v_ring
>>> group = {"kind": "bounded_cells", "parts": ["ring", "peg"], "base": "ring", "tree": leaf}
>>> check_bounded_cells(asm, group)
[]
>>> check_bounded_cells(asm, {**group, "tree": {"branch": ["ring", "peg"], "children": []}})
['branch on (ring, peg): the pair is not disjunctive (1 alternative)']
>>> check_bounded_cells(asm, {**group, "tree": {"leaf": {"multipliers": [1.0]}}})
['leaf 0: 1 multipliers and 0 eq_multipliers for 0 inequality and 2 equality rows']
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.checker.clock import check_time
from assemblyplan.geometry.cones import OverlapError, pair_directions
from assemblyplan.geometry.cones3d import spatial_directions
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["KIND", "MAX_NODES", "check_bounded_cells"]

KIND = "bounded_cells"
MAX_NODES = 20_000
"""Most tree nodes checked in one certificate."""
MAX_FAILURES = 10
"""The check stops after this many failures."""

FloatArray = NDArray[np.float64]
Block = tuple[FloatArray, FloatArray]
"""One alternative: unit inequality rows and unit equality rows over the variables."""


@dataclass(frozen=True)
class _Pair:
    """A pair of certificate parts ``i < j`` and its alternatives."""

    i: int
    j: int
    alternatives: tuple[Block, ...]


def _fail(message: str) -> list[str]:
    return [message]


def _unit(rows: FloatArray) -> FloatArray:
    norms = np.linalg.norm(rows, axis=1)
    return rows / norms[:, None]


def _pairs(
    assembly: Assembly,
    names: Sequence[str],
    base: int,
    tol: Tolerance,
    within: Sequence[tuple[int, int, FloatArray]] = (),
    deadline: float | None = None,
) -> list[_Pair] | str:
    """Every pair's alternatives, rebuilt from the pieces (or what is wrong); the pairs of
    ``within`` (in that order) only in their subspace, once it is shown to follow from the
    equalities of the pairs with one alternative rebuilt before them."""
    parts = [assembly.part(n) for n in names]
    bounds = np.array([p.bounds for p in parts])
    lo, hi = bounds[:, 0].min(axis=0), bounds[:, 1].max(axis=0)
    centre, size = (lo + hi) / 2, float(np.linalg.norm(hi - lo)) or 1.0
    pieces = [[(pc - centre) / size for pc in p.pieces] for p in parts]
    D = assembly.dimension
    columns: dict[int, int] = {}
    for idx in range(len(names)):
        if idx != base:
            columns[idx] = D * len(columns)
    d = D * len(columns)

    def embed(i: int, j: int, rel: FloatArray) -> FloatArray:
        """Rows ``r.(v_i - v_j)`` over the variables, for the rows ``r`` of ``rel``."""
        out = np.zeros((len(rel), d))
        if i in columns:
            out[:, columns[i] : columns[i] + D] += rel
        if j in columns:
            out[:, columns[j] : columns[j] + D] -= rel
        return _unit(out) if len(out) else out

    none = np.zeros((0, d))
    restricted = {(i, j): Q for i, j, Q in within}
    found: dict[tuple[int, int], _Pair] = {}

    def build(i: int, j: int, Q: FloatArray | None) -> str | None:
        alts: tuple[Block, ...]
        check_time(deadline)
        try:
            if D == 2:
                pd = pair_directions(pieces[i], pieces[j], tol=tol)
                free, blocked = pd.free, pd.blocked
                cones = [(np.asarray(c, dtype=np.float64), np.zeros((0, 2))) for c in pd.cones]
            else:
                sd = spatial_directions(pieces[i], pieces[j], within=Q, tol=tol)
                free, blocked, cones = sd.free, sd.blocked, list(sd.cones)
        except OverlapError:
            return f"parts {names[i]} and {names[j]} overlap"
        if free:
            alts = ()
        elif blocked:
            alts = ((none, embed(i, j, np.eye(D))),)
        else:
            alts = tuple((embed(i, j, A), embed(i, j, E)) for A, E in cones)
        found[(i, j)] = _Pair(i, j, alts)
        return None

    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            if (i, j) not in restricted:
                fault = build(i, j, None)
                if fault is not None:
                    return fault
    for i, j, Q in within:
        known = [p.alternatives[0][1] for p in found.values() if len(p.alternatives) == 1]
        if not _implied(embed(i, j, Q), np.vstack([none, *known]), tol):
            return (
                f"within: the subspace of ({names[i]}, {names[j]}) does not follow from the "
                "equalities of the pairs before it"
            )
        fault = build(i, j, Q)
        if fault is not None:
            return fault
    return [found[(i, j)] for i in range(len(names)) for j in range(i + 1, len(names))]


def _implied(rows: FloatArray, E: FloatArray, tol: Tolerance) -> bool:
    """Whether every (unit) row of ``rows`` lies in the row space of ``E`` (within
    ``tol.rank``)."""
    if len(E) == 0:
        return len(rows) == 0
    _, s, vt = np.linalg.svd(E, full_matrices=False)
    basis = vt[s > tol.rank * float(s[0])]
    resid = rows - (rows @ basis.T) @ basis
    return bool(np.all(np.linalg.norm(resid, axis=1) <= tol.rank))


def _within(
    value: Any, index: Mapping[str, int], dimension: int, tol: Tolerance
) -> list[tuple[int, int, FloatArray]] | str:
    """The certificate's ``within`` list as ``(i, j, Q)`` with ``i < j`` (or what is wrong)."""
    if value is None:
        return []
    if dimension != 3:
        return "certificate: within is for spatial assemblies only"
    if not isinstance(value, Sequence) or isinstance(value, str):
        return "certificate: within must be a list"
    if len(value) > MAX_NODES:
        return f"certificate: within lists more than {MAX_NODES} pairs"
    out: list[tuple[int, int, FloatArray]] = []
    seen: set[tuple[int, int]] = set()
    for k, entry in enumerate(value):
        where = f"certificate: within[{k}]"
        pair = entry.get("pair") if isinstance(entry, Mapping) else None
        if (
            not isinstance(pair, Sequence)
            or isinstance(pair, str)
            or len(pair) != 2
            or not all(isinstance(n, str) and n in index for n in pair)
            or pair[0] == pair[1]
        ):
            return f"{where}: pair must name two different parts of the certificate"
        i, j = sorted(index[n] for n in pair)
        if (i, j) in seen:
            return f"{where}: the pair is listed twice"
        seen.add((i, j))
        rows = entry.get("rows")
        if not isinstance(rows, Sequence) or isinstance(rows, str) or not 1 <= len(rows) <= 3:
            return f"{where}: rows must be a list of 1 to 3 rows"
        got = [_numbers(r) for r in rows]
        if any(r is None or len(r) != 3 for r in got):
            return f"{where}: every row must be 3 finite numbers"
        Q = np.array(got, dtype=np.float64)
        if not np.allclose(Q @ Q.T, np.eye(len(Q)), rtol=0.0, atol=tol.rank):
            return f"{where}: the rows must be orthonormal"
        out.append((i, j, Q))
    return out


def _numbers(value: Any) -> FloatArray | None:
    """``value`` as a 1-D float array of finite numbers, or ``None``."""
    if not isinstance(value, Sequence) or isinstance(value, str):
        return None
    if not all(isinstance(x, int | float) and not isinstance(x, bool) for x in value):
        return None
    arr = np.asarray(value, dtype=np.float64).reshape(len(value))
    return arr if bool(np.isfinite(arr).all()) else None


def _leaf_fault(A: FloatArray, E: FloatArray, evidence: Any, d: int, tol: Tolerance) -> str | None:
    """What is wrong with a leaf's Stiemke multipliers for the cell ``A u >= 0, E u = 0``."""
    if not isinstance(evidence, Mapping):
        return "must be an object with multipliers"
    z = _numbers(evidence.get("multipliers", []))
    w = _numbers(evidence.get("eq_multipliers", []))
    if z is None or w is None:
        return "multipliers must be lists of finite numbers"
    if len(z) != len(A) or len(w) != len(E):
        return (
            f"{len(z)} multipliers and {len(w)} eq_multipliers for {len(A)} inequality and "
            f"{len(E)} equality rows"
        )
    if d == 0:
        return None  # no velocity to move: nothing to prove
    M = np.vstack([A, E])
    if len(M) < d:
        return f"{len(M)} rows cannot fix {d} velocity components: the cell is not bounded"
    s = np.linalg.svd(M, compute_uv=False)
    if not s[-1] > tol.rank * s[0]:
        return f"the rows do not have full rank {d}: the cell holds a line"
    top = float(z.max()) if len(z) else float(np.abs(w).max(initial=0.0))
    if len(z) and top <= 0:
        return "the multipliers are not positive"
    if top > 0:
        z, w = z / top, w / top
    if len(z) and float(z.min()) < tol.positive:
        k = int(np.argmin(z))
        return (
            f"multiplier {k} is not positive ({float(z[k]):.3g} of the largest, below "
            f"{tol.positive:g})"
        )
    resid = z @ A + w @ E
    size = max(1.0, float(np.abs(z).sum() + np.abs(w).sum()))
    worst = float(np.abs(resid).max(initial=0.0))
    if not worst <= tol.dual * size:
        return f"multipliers do not cancel (residual {worst / size:.3g})"
    return None


def check_bounded_cells(
    assembly: Assembly,
    group: Mapping[str, Any],
    tol: Tolerance = DEFAULT_TOLERANCE,
    *,
    deadline: float | None = None,
) -> list[str]:
    """Check one ``bounded_cells`` certificate entry against the assembly.

    Parameters
    ----------
    assembly : Assembly
        The planar or spatial assembly the plan belongs to; the entry's parts are among its
        parts.
    group : mapping
        ``{"kind": "bounded_cells", "parts": [names], "base": name, "tree": NODE}`` with ``NODE``
        either ``{"leaf": {"multipliers": [...], "eq_multipliers": [...]}}`` or
        ``{"branch": [name, name], "children": [NODE per alternative of that pair]}`` (see the
        module docstring).
    tol : Tolerance
        ``roundoff``, ``contact`` and ``angle`` rebuild the pairs' cones (normalised
        coordinates); ``positive``, ``dual`` and ``rank`` check the multipliers (unit rows).
    deadline : float or None
        A ``time.perf_counter`` reading; past it the check stops with
        :class:`~assemblyplan.checker.clock.OutOfTime` (the claim is then not re-checked).

    Returns
    -------
    list of str
        One message per fault found (at most :data:`MAX_FAILURES`); empty when every branch
        lists all alternatives of a pair that has several and every leaf's cell is proved to
        hold no velocity but 0: then no one-shot motion separates the parts.
    """
    if not isinstance(group, Mapping) or group.get("kind") != KIND:
        return _fail(f"certificate: kind must be {KIND!r}")
    names = group.get("parts")
    if (
        not isinstance(names, Sequence)
        or isinstance(names, str)
        or not names
        or not all(isinstance(n, str) for n in names)
    ):
        return _fail("certificate: parts must be a non-empty list of part names")
    names = list(names)
    missing = [n for n in names if n not in assembly.names]
    if missing:
        return _fail(f"certificate: parts {missing} are not in the assembly")
    if len(set(names)) != len(names):
        return _fail("certificate: parts are listed twice")
    base_name = group.get("base")
    if base_name not in names:
        return _fail(f"certificate: base {base_name!r} is not one of its parts")
    base = names.index(base_name)
    d = assembly.dimension * (len(names) - 1)
    index = {n: k for k, n in enumerate(names)}
    within = _within(group.get("within"), index, assembly.dimension, tol)
    if isinstance(within, str):
        return _fail(within)
    pairs = _pairs(assembly, names, base, tol, within, deadline)
    if isinstance(pairs, str):
        return _fail(pairs)
    by_parts = {(p.i, p.j): p for p in pairs}
    root = [p.alternatives[0] for p in pairs if len(p.alternatives) == 1]

    failures: list[str] = []
    leaves = 0
    seen = 0
    # depth first, children in order: (node, alternatives chosen on the way, where)
    stack: list[tuple[Any, tuple[Block, ...], str]] = [(group.get("tree"), (), "the root")]
    while stack and len(failures) < MAX_FAILURES:
        node, path, where = stack.pop()
        seen += 1
        if seen % 64 == 0:
            check_time(deadline)
        if seen > MAX_NODES:
            failures.append(f"the tree has more than {MAX_NODES} nodes")
            break
        if not isinstance(node, Mapping) or ("leaf" in node) == ("branch" in node):
            failures.append(f"{where}: a node must be an object with either 'leaf' or 'branch'")
            continue
        if "leaf" in node:
            blocks = [*root, *path]
            A = np.vstack([np.zeros((0, d)), *(b[0] for b in blocks)])
            E = np.vstack([np.zeros((0, d)), *(b[1] for b in blocks)])
            fault = _leaf_fault(A, E, node["leaf"], d, tol)
            if fault is not None:
                failures.append(f"leaf {leaves}: {fault}")
            leaves += 1
            continue
        branch = node["branch"]
        if (
            not isinstance(branch, Sequence)
            or isinstance(branch, str)
            or len(branch) != 2
            or not all(isinstance(n, str) and n in index for n in branch)
            or branch[0] == branch[1]
        ):
            failures.append(f"{where}: a branch must name two different parts of the certificate")
            continue
        i, j = sorted(index[n] for n in branch)
        label = f"({names[i]}, {names[j]})"
        pair = by_parts[(i, j)]
        k = len(pair.alternatives)
        if k < 2:
            failures.append(
                f"branch on {label}: the pair is not disjunctive "
                f"({k} alternative{'s' if k != 1 else ''})"
            )
            continue
        children = node.get("children")
        if not isinstance(children, Sequence) or isinstance(children, str):
            failures.append(f"branch on {label}: children must be a list")
            continue
        if len(children) != k:
            failures.append(f"branch on {label} lists {len(children)} of {k} alternatives")
            continue
        for c in reversed(range(k)):
            stack.append((children[c], (*path, pair.alternatives[c]), f"{label} alternative {c}"))
    if not failures and leaves == 0:
        failures.append("the tree has no leaf")
    return failures[:MAX_FAILURES]
