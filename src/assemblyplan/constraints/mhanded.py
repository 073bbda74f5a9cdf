"""The constraint system (1) of m-handed planning (paper §4.2.1, §4.2.2), compiled from an assembly.

Variables are the velocities ``v_i`` of every part but the base (fixed at 0), in the plane or
in space, so ``d = D (k - 1)`` for dimension ``D``. Each pair ``(i, j)`` contributes its allowed
relative velocities ``v_i - v_j`` (in the plane
:func:`assemblyplan.geometry.cones.pair_directions`, in space
:func:`assemblyplan.geometry.cones3d.spatial_directions`) as a disjunction of convex cones, each
embedded as rows ``a.(v_i - v_j) >= 0`` (and, for a spatial cone of lower dimension, equality
rows ``e.(v_i - v_j) = 0``) with ``2 D`` nonzeros (``D`` at the base). A pair is

* ``free``: nothing forbidden (no rows),
* ``convex``: one convex cone (a conjunction; the paper's nonseparated pairs in the plane),
* ``disjunctive``: several cones (the paper's separated pairs, ``C1 OR C2``, pairs whose
  allowed directions fall apart into several arcs, and in space touching pairs whose allowed
  set is not convex),
* ``blocked``: only ``v_i = v_j`` (equality rows).

Also compiled: one reference point per part inside the convex hull of the part (in the plane
the hull's centroid, in space the mean of the hull's vertices), used for Dawson's direct
construction when all pairs are separated.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.constraints.mhanded import compile_mhanded
>>> sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]
>>> asm = make_assembly("row", 2, [planar_part("A", sq(0, 0)), planar_part("B", sq(1, 0))])
>>> sys = compile_mhanded(asm)
>>> sys.d, [p.kind for p in sys.pairs], (sys.pairs[0].alternatives[0][0].round(6) + 0).tolist()
(2, ['convex'], [[1.0, 0.0]])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import normalisation
from assemblyplan.errors import InputError
from assemblyplan.geometry.cones import OverlapError, pair_directions
from assemblyplan.geometry.cones3d import obstacle_gap, spatial_directions
from assemblyplan.geometry.minkowski import convex_hull_2d
from assemblyplan.geometry.polytope import make_polytope
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["MHandedSystem", "PairConstraint", "compile_mhanded"]

FloatArray = NDArray[np.float64]
Alternative = tuple[FloatArray, FloatArray]


@dataclass(frozen=True, eq=False)
class PairConstraint:
    """The constraint one pair of parts puts on the velocities.

    Attributes
    ----------
    i, j : int
        Part indices (``i < j``) in the assembly.
    kind : str
        ``"free"``, ``"convex"``, ``"disjunctive"`` or ``"blocked"``.
    separated : bool
        The parts' convex hulls are disjoint (the paper's separated pair).
    rel_cones : tuple of (r, D) float arrays
        Allowed relative velocities ``v_i - v_j`` as convex cones ``{w : R w >= 0}`` (a spatial
        cone's equality rows ``e`` appear as the two rows ``e`` and ``-e``).
    alternatives : tuple of (rows, eq_rows)
        The same cones embedded in the full space: ``rows x >= 0`` and ``eq_rows x = 0``, one
        entry per cone (for ``blocked``: one entry with the equality rows of ``v_i = v_j``).
    within : (q, 3) float array or None
        In space, when the equalities of other pairs leave ``v_i - v_j`` only the directions
        ``w`` with ``within @ w = 0``: the cones are the allowed set in that subspace
        (:func:`~assemblyplan.geometry.cones_within.directions_within`).
    """

    i: int
    j: int
    kind: str
    separated: bool
    rel_cones: tuple[FloatArray, ...]
    alternatives: tuple[Alternative, ...]
    within: FloatArray | None = None


@dataclass(frozen=True, eq=False)
class MHandedSystem:
    """Compiled m-handed constraints of an assembly.

    Attributes
    ----------
    names : tuple of str
        Part names, in assembly order.
    base : int
        Index of the fixed part.
    columns : dict of int to int
        First column of each non-base part's velocity (``x[c], ..., x[c + D - 1]``).
    d : int
        Number of variables, ``D (k - 1)``.
    pairs : tuple of PairConstraint
    reference : (k, D) float array
        A point inside each part's convex hull (its centroid).
    scale : float
        User units per normalised unit: the size of the largest part (the diagonal of its own
        bounding box; :func:`~assemblyplan.constraints.translational.normalisation`).
    tol : Tolerance
        The thresholds the planner decides with.
    dimension : int
        ``D``: 2 for planar parts, 3 for spatial ones.
    restricted : tuple of int
        Indices into ``pairs`` of the pairs compiled within a subspace, in the order they were
        compiled: each subspace follows from the equality rows of pairs with one alternative
        that are unrestricted or earlier in this order.
    """

    names: tuple[str, ...]
    base: int
    columns: dict[int, int]
    d: int
    pairs: tuple[PairConstraint, ...]
    reference: FloatArray
    scale: float
    tol: Tolerance = DEFAULT_TOLERANCE
    dimension: int = 2
    restricted: tuple[int, ...] = ()

    def relative_map(self, i: int, j: int) -> FloatArray:
        """The ``(D, d)`` matrix ``L`` with ``L x = v_i - v_j``."""
        D = self.dimension
        L = np.zeros((D, self.d))
        if i in self.columns:
            L[:, self.columns[i] : self.columns[i] + D] += np.eye(D)
        if j in self.columns:
            L[:, self.columns[j] : self.columns[j] + D] -= np.eye(D)
        return L

    def relative(self, i: int, j: int, x: FloatArray) -> FloatArray:
        """``v_i - v_j`` at the point ``x`` (``relative_map(i, j) @ x`` without the matrix)."""
        D = self.dimension
        out = np.zeros(D)
        if i in self.columns:
            out += x[self.columns[i] : self.columns[i] + D]
        if j in self.columns:
            out -= x[self.columns[j] : self.columns[j] + D]
        return out

    def velocities(self, x: FloatArray) -> FloatArray:
        """``(k, D)`` velocities of all parts (the base's is 0) from a point ``x``."""
        D = self.dimension
        v = np.zeros((len(self.names), D))
        for part, c in self.columns.items():
            v[part] = x[c : c + D]
        return v


def compile_mhanded(
    assembly: Assembly, tol: Tolerance = DEFAULT_TOLERANCE, budget: Budget | None = None
) -> MHandedSystem:
    """Compile the pairwise direction constraints of a planar or spatial assembly.

    Parameters
    ----------
    assembly : Assembly
        A planar or spatial assembly (validated: no overlaps).
    tol : Tolerance
        Kept on the system.
    budget : Budget or None
        Checked once per pair of parts: compiling a large assembly is part of the command's
        time (raises :class:`~assemblyplan.budget.Exhausted` when it is gone).

    Returns
    -------
    MHandedSystem

    Raises
    ------
    InputError
        For an assembly with an overlap allowance, or when two parts overlap (which validation
        should have caught).
    """
    if assembly.overlap.nonzero:
        raise InputError(
            f"{assembly.source or assembly.name}: m-handed planning takes no overlap "
            "allowance (paper §6); use the translational planner"
        )
    if assembly.dimension == 3:
        return _compile_spatial(assembly, tol, budget)
    import shapely

    k = len(assembly.parts)
    base = assembly.index(assembly.base)
    columns: dict[int, int] = {}
    for idx in range(k):
        if idx != base:
            columns[idx] = 2 * len(columns)
    d = 2 * (k - 1)
    # normalise coordinates: the assembly's centre, the largest part of unit size (directions
    # do not change; a far-away part does not shrink the others)
    centre, size = normalisation(assembly)
    pieces = [[(p - centre) / size for p in part.pieces] for part in assembly.parts]
    hulls = [convex_hull_2d(np.vstack(ps)) for ps in pieces]
    hull_shapes = [shapely.Polygon(h) for h in hulls]
    reference = np.array(
        [np.asarray(s.centroid.coords[0]) * size + centre for s in hull_shapes], dtype=np.float64
    )
    sys0 = MHandedSystem(assembly.names, base, columns, d, (), reference, size, tol)
    pairs = []
    for i in range(k):
        for j in range(i + 1, k):
            if budget is not None:
                budget.check()
            separated = bool(hull_shapes[i].distance(hull_shapes[j]) > tol.roundoff)
            try:
                pd = pair_directions(pieces[i], pieces[j], separated=separated, tol=tol)
            except OverlapError:
                raise _overlap_error(assembly, i, j) from None
            cones = tuple((c, np.zeros((0, 2))) for c in pd.cones)
            pairs.append(_pair(sys0, i, j, separated, pd.free, pd.blocked, cones, pd.cones))
    return MHandedSystem(assembly.names, base, columns, d, tuple(pairs), reference, size, tol)


def _overlap_error(assembly: Assembly, i: int, j: int) -> InputError:
    where = assembly.source or assembly.name
    return InputError(f"{where}: parts {assembly.names[i]!r} and {assembly.names[j]!r} overlap")


def _pair(
    sys0: MHandedSystem,
    i: int,
    j: int,
    separated: bool,
    free: bool,
    blocked: bool,
    cones: tuple[Alternative, ...],
    rel: tuple[FloatArray, ...],
    within: FloatArray | None = None,
) -> PairConstraint:
    """The pair's constraint from its allowed relative velocities: ``cones`` as ``(A, E)`` on
    ``v_i - v_j``, embedded in the compound space (read-only rows)."""
    L = sys0.relative_map(i, j)
    alts: tuple[Alternative, ...]
    if free:
        kind, alts = "free", ()
    elif blocked:
        kind, alts = "blocked", ((np.zeros((0, sys0.d)), L.copy()),)
    else:
        kind = "convex" if len(cones) == 1 else "disjunctive"
        alts = tuple((A @ L, E @ L) for A, E in cones)
    for rows, eq in alts:
        rows.setflags(write=False)
        eq.setflags(write=False)
    return PairConstraint(i, j, kind, separated, rel, alts, within)


def _compile_spatial(assembly: Assembly, tol: Tolerance, budget: Budget | None) -> MHandedSystem:
    """:func:`compile_mhanded` for spatial parts (paper §4.2.2).

    The pairs with the base come first. Equalities they (or any pair) impose on the
    velocities, such as two plates of the base fixing every part's height, hold for every
    motion; each later pair is asked only for its allowed directions in the subspace those
    equalities leave its relative velocity (:func:`_within`), which is exact and where the
    set is often one convex cone. Such pairs record the subspace (``PairConstraint.within``)
    in the order they were compiled (``MHandedSystem.restricted``)."""
    k = len(assembly.parts)
    base = assembly.index(assembly.base)
    columns: dict[int, int] = {}
    for idx in range(k):
        if idx != base:
            columns[idx] = 3 * len(columns)
    d = 3 * (k - 1)
    centre, size = normalisation(assembly)
    pieces = [[(p - centre) / size for p in part.pieces] for part in assembly.parts]
    hulls = [make_polytope(np.vstack(ps), "hull", tol=tol).vertices for ps in pieces]
    reference = np.array([h.mean(axis=0) * size + centre for h in hulls], dtype=np.float64)
    sys0 = MHandedSystem(assembly.names, base, columns, d, (), reference, size, tol, 3)
    order = sorted(
        ((i, j) for i in range(k) for j in range(i + 1, k)), key=lambda ij: base not in ij
    )
    found: dict[tuple[int, int], PairConstraint] = {}
    restricted: list[tuple[int, int]] = []
    equalities: list[FloatArray] = []
    free_space: FloatArray | None = None  # orthonormal basis of the velocities they leave
    for i, j in order:
        if budget is not None:
            budget.check()
        separated = obstacle_gap(hulls[i], hulls[j], tol) > tol.length
        L = sys0.relative_map(i, j)
        within = None if free_space is None else _within(L, free_space, tol)
        try:
            sd = spatial_directions(
                pieces[i], pieces[j], separated=separated, within=within, tol=tol, budget=budget
            )
        except OverlapError:
            raise _overlap_error(assembly, i, j) from None
        rel = sd.inequality_rows()
        for r in rel:
            r.setflags(write=False)
        pair = _pair(sys0, i, j, separated, sd.free, sd.blocked, sd.cones, rel, within)
        found[(i, j)] = pair
        if within is not None:
            restricted.append((i, j))
        if pair.kind in ("convex", "blocked") and len(pair.alternatives[0][1]):
            equalities.append(pair.alternatives[0][1])
            free_space = _null_space(np.vstack(equalities), tol)
    pairs = tuple(found[(i, j)] for i in range(k) for j in range(i + 1, k))
    index = {(p.i, p.j): n for n, p in enumerate(pairs)}
    return MHandedSystem(
        assembly.names,
        base,
        columns,
        d,
        pairs,
        reference,
        size,
        tol,
        3,
        tuple(index[ij] for ij in restricted),
    )


def _null_space(E: FloatArray, tol: Tolerance) -> FloatArray:
    """Orthonormal basis (columns) of ``{x : E x = 0}``."""
    _, s, vt = np.linalg.svd(E, full_matrices=True)
    rank = int((s > tol.rank * max(float(s[0]), 1.0)).sum()) if len(s) else 0
    return np.array(vt[rank:].T)


def _within(L: FloatArray, free_space: FloatArray, tol: Tolerance) -> FloatArray | None:
    """Orthonormal rows ``Q`` of the directions a relative velocity ``L x`` cannot take when
    ``x`` stays in the span of ``free_space``; ``None`` when it can take every direction."""
    u, s, _ = np.linalg.svd(L @ free_space, full_matrices=True)
    rank = int((s > tol.rank * max(float(s[0]), 1.0)).sum()) if len(s) and s[0] > 0 else 0
    if rank == L.shape[0]:
        return None
    return np.array(u[:, rank:].T)
