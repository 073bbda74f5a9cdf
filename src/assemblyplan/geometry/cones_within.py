"""Allowed relative velocities of a spatial pair within a subspace (paper §4.2.2, §4.2.1).

The m-handed constraints of a pair are a union of closed convex cones of relative velocities
``v = v_i - v_j`` (:mod:`assemblyplan.geometry.cones3d`). When the constraints of other pairs
already force ``v`` into a subspace ``S`` (``Q v = 0`` for orthonormal rows ``Q``: two plates of
the base that hold every part at its height make every vertical velocity 0), only the allowed
directions in ``S`` matter, and they are cheaper and often simpler there: a pair whose allowed
set in space falls apart into several cones can be one convex cone in ``S``.

Each pair of pieces forbids the open cone ``{v : M v < 0}`` (its rows ``M``,
:func:`~assemblyplan.geometry.cones3d.forbidden_cone`); within ``S`` it forbids exactly
``{v in S : M v < 0}``:

* ``S`` a plane with orthonormal basis ``B`` (3 x 2): ``{u : (M B) u < 0}``, an open wedge of
  the plane (an intersection of open half-planes), and the allowed set in ``S`` is the
  complement of the union of these wedges, computed as in the plane
  (:func:`~assemblyplan.geometry.cones.allowed_arcs`,
  :func:`~assemblyplan.geometry.cones.arc_cones`);
  each planar cone ``{u : R u >= 0}`` is the spatial cone ``{v : R B^T v >= 0, Q v = 0}``;
* ``S`` a line through ``b``: each of the rays ``b`` and ``-b`` is allowed or not;
* ``S = {0}``: nothing to constrain.

Thresholds (:class:`~assemblyplan.tolerance.Tolerance`, as in space): a ray within
``tol.angle`` of a plane is on it, so a forbidding row within ``tol.angle`` of ``Q``'s normal
(the plane of the row holds ``S``) forbids nothing in ``S``, and a wedge narrower than
``tol.angle`` holds no direction off its bounding rays.

Examples
--------
A cube between a floor and a ceiling, beside a wall at ``x = 1``, with ``v`` kept horizontal:

>>> import numpy as np
>>> from assemblyplan.geometry.cones_within import directions_within
>>> wall = [np.array([[-1.0, 0.0, 0.0]])]  # the pair forbids v_x > 0
>>> Q = np.array([[0.0, 0.0, 1.0]])  # v_z = 0
>>> ((A, E),) = directions_within(wall, Q)
>>> (np.round(A, 9) + 0.0).tolist(), E.tolist()
([[-1.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]])

A forbidding row that holds the subspace (a floor, seen by a horizontal velocity) forbids
nothing in it:

>>> directions_within([np.array([[0.0, 0.0, 1.0]])], Q) is None
True
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from assemblyplan.geometry.cones import allowed_arcs, arc_cones
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["directions_within", "open_wedge", "subspace_basis"]

FloatArray = NDArray[np.float64]
Cone = tuple[FloatArray, FloatArray]
TWO_PI = 2.0 * math.pi


def subspace_basis(Q: FloatArray) -> FloatArray:
    """An orthonormal basis (3 x s, columns) of ``{v : Q v = 0}`` for orthonormal rows ``Q``.

    Examples
    --------
    >>> subspace_basis(np.array([[0.0, 0.0, 1.0]])).shape
    (3, 2)
    """
    q = np.asarray(Q, dtype=np.float64).reshape(-1, 3)
    if len(q) == 0:
        return np.eye(3)
    _, _, vt = np.linalg.svd(q, full_matrices=True)
    return np.array(vt[len(q) :].T)


def open_wedge(R: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE) -> tuple[float, float] | None:
    """The open wedge ``{u : R u < 0}`` of the plane as ``(start, width)``, or ``None`` if empty.

    Parameters
    ----------
    R : (k, 2) float array
        Rows of the wedge (any lengths; a row shorter than ``tol.angle`` makes it empty).
    tol : Tolerance

    Returns
    -------
    (start, width) or None
        ``start`` in ``[0, 2 pi)``, ``width`` in ``(tol.angle, pi]``.

    Examples
    --------
    >>> s, w = open_wedge(np.array([[0.0, 1.0], [-1.0, 0.0]]))  # y < 0 and x > 0
    >>> round(s / math.pi, 9), round(w / math.pi, 9)
    (1.5, 0.5)
    >>> open_wedge(np.array([[1.0, 0.0], [-1.0, 0.0]])) is None
    True
    """
    rows = np.asarray(R, dtype=np.float64).reshape(-1, 2)
    norms = np.linalg.norm(rows, axis=1)
    if len(rows) == 0 or float(norms.min()) <= tol.angle:
        return None
    # {u : r.u < 0} is the open half-circle of width pi around the direction of -r
    centre = np.arctan2(-rows[:, 1], -rows[:, 0])
    ref = float(centre[0])
    delta = (centre - ref + math.pi) % TWO_PI - math.pi
    lo = float((delta - math.pi / 2).max())
    hi = float((delta + math.pi / 2).min())
    if hi - lo <= tol.angle:
        return None
    return (ref + lo) % TWO_PI, min(hi - lo, math.pi)


def _on_line(
    forbidden: Sequence[FloatArray], b: FloatArray, Q: FloatArray, tol: Tolerance
) -> tuple[Cone, ...] | None:
    """The allowed rays of the line through ``b``."""
    rays = []
    hit = False
    for sign in (1.0, -1.0):
        ray = sign * b
        blocked = any(bool(np.all(M @ ray < -tol.angle)) for M in forbidden if len(M))
        hit = hit or blocked
        if not blocked:
            rays.append(ray)
    if not hit:
        return None
    if len(rays) == 2:
        return ((np.zeros((0, 3)), Q.copy()),)
    return tuple((ray[None, :].copy(), Q.copy()) for ray in rays)


def directions_within(
    forbidden: Sequence[FloatArray], Q: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[Cone, ...] | None:
    """The allowed directions in ``{v : Q v = 0}``: the complement there of the open cones
    ``{v : M v < 0}`` of ``forbidden``.

    Parameters
    ----------
    forbidden : sequence of (k, 3) float arrays
        The open forbidden cones (one per pair of pieces), by their unit rows.
    Q : (q, 3) float array
        Orthonormal rows, ``1 <= q <= 3``.
    tol : Tolerance

    Returns
    -------
    tuple of (A, E), or None
        As :func:`~assemblyplan.geometry.cones3d.allowed_cones`: ``None`` when nothing in the
        subspace is forbidden, an empty tuple when only ``v = 0`` is left there, otherwise
        closed convex cones ``{v : A v >= 0, E v = 0}`` with ``E = Q`` (unit rows) whose union
        is the allowed part of the subspace.
    """
    q = np.asarray(Q, dtype=np.float64).reshape(-1, 3)
    basis = subspace_basis(q)
    if basis.shape[1] == 0:
        return None
    if basis.shape[1] == 1:
        return _on_line(forbidden, basis[:, 0], q, tol)
    wedges = []
    for M in forbidden:
        if len(M):
            w = open_wedge(np.asarray(M) @ basis, tol)
            if w is not None:
                wedges.append(w)
    if not wedges:
        return None
    cones = []
    for start, end in allowed_arcs(wedges, tol):
        for R in arc_cones(start, end, tol):
            A = R @ basis.T
            cones.append((A / np.linalg.norm(A, axis=1)[:, None], q.copy()))
    return tuple(cones)
