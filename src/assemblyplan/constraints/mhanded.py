"""The constraint system (1) of m-handed planning (paper §4.2.1), compiled from an assembly.

Variables are the planar velocities ``v_i`` of every part but the base (fixed at 0), so
``d = 2 (k - 1)``. Each pair ``(i, j)`` contributes its allowed relative velocities
``v_i - v_j`` (:func:`assemblyplan.geometry.cones.pair_directions`) as a disjunction of convex
cones, each embedded as rows ``a.(v_i - v_j) >= 0`` with four nonzeros (two at the base). A pair
is

* ``free``: nothing forbidden (no rows),
* ``convex``: one convex cone (a conjunction; the paper's nonseparated pairs),
* ``disjunctive``: several cones (the paper's separated pairs, ``C1 OR C2``, and pairs whose
  allowed directions fall apart into several arcs),
* ``blocked``: only ``v_i = v_j`` (equality rows).

Also compiled: one reference point per part inside the convex hull of the part (the hull's
centroid), used for Dawson's direct construction when all pairs are separated.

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
from assemblyplan.geometry.minkowski import convex_hull_2d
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
    rel_cones : tuple of (r, 2) float arrays
        Allowed relative velocities ``v_i - v_j`` as convex cones ``{w : R w >= 0}``.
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
        First column of each non-base part's velocity (``x[c], x[c + 1]``).
    d : int
        Number of variables, ``2 (k - 1)``.
    pairs : tuple of PairConstraint
    reference : (k, 2) float array
        A point inside each part's convex hull (its centroid).
    scale : float
        User units per normalised unit: the size of the largest part (the diagonal of its own
        bounding box; :func:`~assemblyplan.constraints.translational.normalisation`).
    tol : Tolerance
        The thresholds the planner decides with.
    """

    names: tuple[str, ...]
    base: int
    columns: dict[int, int]
    d: int
    pairs: tuple[PairConstraint, ...]
    reference: FloatArray
    scale: float
    tol: Tolerance = DEFAULT_TOLERANCE

    def relative_map(self, i: int, j: int) -> FloatArray:
        """The ``(2, d)`` matrix ``L`` with ``L x = v_i - v_j``."""
        L = np.zeros((2, self.d))
        if i in self.columns:
            L[:, self.columns[i] : self.columns[i] + 2] += np.eye(2)
        if j in self.columns:
            L[:, self.columns[j] : self.columns[j] + 2] -= np.eye(2)
        return L

    def velocities(self, x: FloatArray) -> FloatArray:
        """``(k, 2)`` velocities of all parts (the base's is 0) from a point ``x``."""
        v = np.zeros((len(self.names), 2))
        for part, c in self.columns.items():
            v[part] = x[c : c + 2]
        return v


def compile_mhanded(
    assembly: Assembly, tol: Tolerance = DEFAULT_TOLERANCE, budget: Budget | None = None
) -> MHandedSystem:
    """Compile the pairwise direction constraints of a planar assembly.

    Parameters
    ----------
    assembly : Assembly
        A planar assembly (validated: no overlaps).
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
        For a 3D assembly, an assembly with an overlap allowance, or when two parts overlap
        (which validation should have caught).
    """
    import shapely

    if assembly.dimension != 2:
        raise InputError(f"{assembly.source or assembly.name}: m-handed planning is planar only")
    if assembly.overlap.nonzero:
        raise InputError(
            f"{assembly.source or assembly.name}: m-handed planning takes no overlap "
            "allowance (paper §6); use the translational planner"
        )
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
                where = assembly.source or assembly.name
                raise InputError(
                    f"{where}: parts {assembly.names[i]!r} and {assembly.names[j]!r} overlap"
                ) from None
            L = sys0.relative_map(i, j)
            alts: tuple[Alternative, ...]
            if pd.free:
                kind, alts = "free", ()
            elif pd.blocked:
                kind, alts = "blocked", ((np.zeros((0, d)), L.copy()),)
            else:
                kind = "convex" if len(pd.cones) == 1 else "disjunctive"
                alts = tuple((c @ L, np.zeros((0, d))) for c in pd.cones)
            for rows, eq in alts:
                rows.setflags(write=False)
                eq.setflags(write=False)
            pairs.append(PairConstraint(i, j, kind, separated, pd.cones, alts))
    return MHandedSystem(assembly.names, base, columns, d, tuple(pairs), reference, size, tol)
