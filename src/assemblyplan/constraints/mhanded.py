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
from assemblyplan.geometry.cones3d import spatial_directions
from assemblyplan.geometry.minkowski import convex_hull_2d
from assemblyplan.geometry.obstacles import obstacle_polytope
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
    """

    i: int
    j: int
    kind: str
    separated: bool
    rel_cones: tuple[FloatArray, ...]
    alternatives: tuple[Alternative, ...]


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

    def relative_map(self, i: int, j: int) -> FloatArray:
        """The ``(D, d)`` matrix ``L`` with ``L x = v_i - v_j``."""
        D = self.dimension
        L = np.zeros((D, self.d))
        if i in self.columns:
            L[:, self.columns[i] : self.columns[i] + D] += np.eye(D)
        if j in self.columns:
            L[:, self.columns[j] : self.columns[j] + D] -= np.eye(D)
        return L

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
    return PairConstraint(i, j, kind, separated, rel, alts)


def _compile_spatial(assembly: Assembly, tol: Tolerance, budget: Budget | None) -> MHandedSystem:
    """:func:`compile_mhanded` for spatial parts (paper §4.2.2)."""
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
    pairs = []
    for i in range(k):
        for j in range(i + 1, k):
            if budget is not None:
                budget.check()
            separated = bool(
                float((-obstacle_polytope(hulls[i], hulls[j], tol=tol).offsets).max()) > tol.length
            )
            try:
                sd = spatial_directions(
                    pieces[i], pieces[j], separated=separated, tol=tol, budget=budget
                )
            except OverlapError:
                raise _overlap_error(assembly, i, j) from None
            rel = sd.inequality_rows()
            for r in rel:
                r.setflags(write=False)
            pairs.append(_pair(sys0, i, j, separated, sd.free, sd.blocked, sd.cones, rel))
    return MHandedSystem(assembly.names, base, columns, d, tuple(pairs), reference, size, tol, 3)
