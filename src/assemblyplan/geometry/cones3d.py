"""Spatial sets of separating directions as unions of convex cones (paper §4.2.2).

For two parts ``i`` and ``j`` in space (unions of convex pieces) and a relative velocity
``v = v_i - v_j``, part ``i`` translating along the ray ``{t v : t >= 0}`` relative to ``j``
never overlaps ``j`` iff the ray avoids every open obstacle ``int K`` of their pieces
(``K = B (+) (-A)``, :func:`~assemblyplan.geometry.obstacles.obstacle_polytope`). The ray meets
``int K`` exactly when ``v`` lies in the open cone over ``int K`` seen from the origin
(:func:`forbidden_cone`):

* when the origin is on the boundary of ``K`` (the pieces touch), the cone
  ``{v : n_f . v < 0}`` over the facets ``f`` of ``K`` through the origin (one open half-space
  for a face contact, a wedge for an edge contact, a narrower cone for a vertex contact);
* when ``K`` is away from the origin, the interior of the cone over ``K``'s vertices, bounded
  by the facets through the origin of ``hull({0} u K)``.

The allowed set is the complement of the union of these open cones. All their bounding planes
pass through the origin, so it is a union of faces of the arrangement of these planes (the
paper projects them centrally onto ``z = 1`` and ``z = -1``; here the arrangement is built on
the unit sphere, where a plane is a great circle): every face (a ray, a sector of a plane, a
solid cell) has a sign vector against the planes and is allowed or forbidden as a whole. The
allowed faces that lie in no larger allowed face are then merged greedily, two cones at a time,
into the smallest cone cut out by arrangement planes that holds both, whenever that cone holds
no forbidden face; the result is a union of closed convex polyhedral cones, each
``{v : A v >= 0, E v = 0}``, whose union is exactly the allowed set. Whether the allowed set is
one convex cone is decided exactly: it is convex iff the smallest such cone holding all of it
holds no forbidden face (a convex union of faces is cut out by the planes of its facets).
Unlike the planar case, a pair that touches (the paper's nonseparated pairs) can allow several
convex cones: a part with two cavities holding two pegs.

Thresholds (:class:`~assemblyplan.tolerance.Tolerance`, coordinates normalised so that the
largest part has size 1): the origin is on ``K``'s boundary when it is within ``tol.length``
of it; unit normals closer than ``tol.angle`` (radians) are one plane, and a ray is on a plane
when its unit vector is within ``tol.angle`` of it.

Examples
--------
A cube resting on a floor may move in the closed upper half-space:

>>> import numpy as np
>>> from assemblyplan.geometry.cones3d import spatial_directions
>>> box = lambda lo, hi: np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
...                                for z in (lo[2], hi[2])], dtype=float)
>>> floor, cube = [box((-2, -2, -1), (3, 3, 0))], [box((0, 0, 0), (1, 1, 1))]
>>> d = spatial_directions(cube, floor)
>>> d.convex, len(d.cones), (d.cones[0][0] + 0.0).tolist(), d.cones[0][1].shape
(True, 1, [[0.0, 0.0, 1.0]], (0, 3))
>>> d.contains([1.0, 0.0, 0.0]), d.contains([0.0, 0.0, -1.0])
(True, False)

Between a floor and a ceiling only the horizontal plane is left (an equality row):

>>> ceiling = [box((-2, -2, 1), (3, 3, 2))]
>>> d = spatial_directions(cube, floor + ceiling)
>>> len(d.cones), d.cones[0][0].shape, (d.cones[0][1] + 0.0).tolist()
(1, (0, 3), [[0.0, 0.0, 1.0]])

Two parts that do not touch may move apart in many ways, but not every way:

>>> d = spatial_directions(cube, [box((2, 0, 0), (3, 1, 1))])
>>> d.blocked, d.convex, d.contains([1.0, 0.0, 0.0]), d.contains([-1.0, 0.0, 0.0])
(False, False, False, True)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.cones import OverlapError
from assemblyplan.geometry.cones_within import directions_within
from assemblyplan.geometry.obstacles import obstacle_polytope
from assemblyplan.geometry.polytope import make_polytope
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "Cone",
    "OverlapError",
    "SpatialDirections",
    "allowed_cones",
    "forbidden_cone",
    "obstacle_gap",
    "spatial_directions",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
Cone = tuple[FloatArray, FloatArray]
"""A closed convex cone ``{v : A v >= 0, E v = 0}`` as ``(A, E)``: ``(r, 3)`` and ``(e, 3)``."""
FREE = 2
"""Sign-constraint value of a plane that does not constrain a cone."""


@dataclass(frozen=True, eq=False)
class SpatialDirections:
    """Allowed relative velocities ``v = v_i - v_j`` of one pair of spatial parts.

    Attributes
    ----------
    cones : tuple of (A, E)
        The allowed set (together with ``v = 0``) as a union of closed convex cones
        ``{v : A v >= 0, E v = 0}`` with unit rows; empty when ``free`` or when only ``v = 0``
        is allowed.
    free : bool
        No direction is forbidden (no obstacle at all).
    separated : bool
        The parts' convex hulls are disjoint (recorded from the caller).
    forbidden : tuple of (k, 3) float arrays
        One per pair of pieces: rows ``M`` with ``v`` forbidden by that pair iff ``M v < 0``.
    within : (q, 3) float array or None
        When given, only the directions ``v`` with ``within @ v = 0`` were asked for: ``cones``
        (and ``free``, ``blocked``) describe the allowed set in that subspace
        (:func:`~assemblyplan.geometry.cones_within.directions_within`).
    """

    cones: tuple[Cone, ...]
    free: bool
    separated: bool
    forbidden: tuple[FloatArray, ...]
    within: FloatArray | None = None

    @property
    def blocked(self) -> bool:
        """Only ``v = 0`` is allowed."""
        return not self.free and not self.cones

    @property
    def convex(self) -> bool:
        """The allowed set is one convex cone (or everything, or ``{0}``)."""
        return self.free or len(self.cones) <= 1

    def inequality_rows(self) -> tuple[FloatArray, ...]:
        """Each cone as inequality rows only, ``[A; E; -E] v >= 0``."""
        return tuple(np.vstack([A, E, -E]) for A, E in self.cones)

    def contains(self, v: Sequence[float] | FloatArray, slack: float = 0.0) -> bool:
        """Whether the unit vector of ``v`` lies in one of the cones, up to ``slack``."""
        w = np.asarray(v, dtype=np.float64)
        n = float(np.linalg.norm(w))
        if self.free or n == 0.0:
            return True
        w = w / n
        return any(
            bool(np.all(A @ w >= -slack)) and bool(np.all(np.abs(E @ w) <= slack))
            for A, E in self.cones
        )


def _hull(points: FloatArray) -> tuple[FloatArray, FloatArray, IntArray] | None:
    """Outward unit normals ``n``, offsets ``e`` (``n.x + e <= 0`` inside) and triangles of the
    convex hull of ``points``; ``None`` when qhull cannot build it (flat input)."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):
        return None
    eq = hull.equations
    return eq[:, :3], eq[:, 3], hull.simplices


def obstacle_gap(A: FloatArray, B: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE) -> float:
    """How far the origin lies outside ``K = B (+) (-A)`` along the facet it is farthest
    outside of (negative: inside every facet); above ``tol.length`` the pieces are apart.

    Examples
    --------
    >>> import numpy as np
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> round(obstacle_gap(cube, cube + [3.0, 0.0, 0.0]), 9)
    2.0
    """
    diffs = (B[None, :, :] - A[:, None, :]).reshape(-1, 3)
    got = _hull(diffs)
    if got is None:
        return float((-obstacle_polytope(A, B, tol=tol).offsets).max())
    return float(got[1].max())


def forbidden_cone(A: FloatArray, B: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE) -> FloatArray:
    """Rows ``M`` (unit) such that the ray of ``v`` enters ``int K`` iff ``M v < 0``.

    The hulls are qhull's (triangulated: a facet of several triangles gives its row once per
    triangle, which the arrangement merges); flat input goes through
    :func:`~assemblyplan.geometry.obstacles.obstacle_polytope`.

    Parameters
    ----------
    A, B : (m, 3) float arrays
        Convex pieces of part ``i`` and of part ``j`` (normalised coordinates).
    tol : Tolerance
        ``tol.length``: the origin is on ``K``'s boundary when within it of every facet
        it is outside of, and inside ``K`` (an overlap) when deeper than it behind every
        facet.

    Returns
    -------
    (k, 3) float array

    Raises
    ------
    OverlapError
        When the origin is inside ``K`` (the pieces overlap).

    Examples
    --------
    >>> import numpy as np
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> (np.unique(forbidden_cone(cube, cube + [1.0, 0.0, 0.0]), axis=0) + 0.0).tolist()
    [[-1.0, 0.0, 0.0]]
    >>> len(np.unique(forbidden_cone(cube, cube + [3.0, 0.0, 0.0]).round(9), axis=0))
    4
    """
    diffs = (B[None, :, :] - A[:, None, :]).reshape(-1, 3)
    got = _hull(diffs)
    if got is None:
        return _forbidden_flat(A, B, tol)
    normals, e, _ = got
    outside = float(e.max())
    eps = tol.length
    if outside <= eps:
        active = e >= -eps
        if not active.any():
            raise OverlapError("the origin is inside the obstacle")
        return np.array(normals[active])
    cone = _hull(np.vstack([np.zeros((1, 3)), diffs]))
    if cone is None:  # pragma: no cover - a full-dimensional K has a full-dimensional cone hull
        return _forbidden_flat(A, B, tol)
    n, _, tri = cone
    through = (tri == 0).any(axis=1)
    if not through.any():  # the origin merged into K's surface: a contact
        return np.array(normals[e >= -(outside + eps)])
    return np.array(n[through])


def _forbidden_flat(A: FloatArray, B: FloatArray, tol: Tolerance) -> FloatArray:
    """:func:`forbidden_cone` through the polytope layer (input qhull cannot take)."""
    K = obstacle_polytope(A, B, tol=tol)
    c = np.asarray(K.offsets)
    outside = float((-c).max())
    eps = tol.length
    if outside <= eps:
        active = c <= eps
        if not active.any():
            raise OverlapError("the origin is inside the obstacle")
        return np.array(K.normals[active])
    H = make_polytope(np.vstack([np.zeros((1, 3)), K.vertices]), "cone", tol=tol)
    origin = np.flatnonzero(np.linalg.norm(H.vertices, axis=1) <= eps)
    if len(origin) == 0:  # the origin merged into a vertex of K: a contact
        return np.array(K.normals[c <= outside + eps])
    through = [k for k, f in enumerate(H.faces) if int(origin[0]) in set(f.tolist())]
    return np.array(H.normals[through])


# ---------------------------------------------------------------------------------------------
# the arrangement of the bounding planes on the unit sphere


def _planes(cones: Sequence[FloatArray], tol: Tolerance) -> tuple[FloatArray, list[IntArray]]:
    """Distinct planes (canonical unit normals) and each cone's rows as signed plane indices.

    A row ``s * u_p`` is stored as ``s * (p + 1)``.
    """
    rows = np.vstack(cones)
    rows = rows / np.linalg.norm(rows, axis=1)[:, None]
    # equal rows (a facet of several hull triangles) are looked up once
    distinct, first, back = np.unique(rows, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)  # in the order the rows come
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    distinct, back = distinct[order], rank[np.asarray(back).reshape(-1)]
    U = np.zeros((len(distinct), 3))
    P = 0
    ref_d = np.zeros(len(distinct), dtype=np.int64)
    for r, n in enumerate(distinct):
        near = np.flatnonzero(np.linalg.norm(np.cross(U[:P], n), axis=1) <= tol.angle)
        if len(near):
            k = int(near[0])
        else:
            U[P], k = n, P
            P += 1
        ref_d[r] = (k + 1) * (1 if float(U[k] @ n) > 0 else -1)
    ref = ref_d[back]
    out: list[IntArray] = []
    start = 0
    for M in cones:
        out.append(np.unique(ref[start : start + len(M)]))
        start += len(M)
    return U[:P].copy(), out


def _signs(values: FloatArray, eps: float) -> NDArray[np.int8]:
    s = np.sign(values).astype(np.int8)
    s[np.abs(values) <= eps] = 0
    return s


def _faces(
    U: FloatArray, tol: Tolerance
) -> tuple[NDArray[np.int8], IntArray, FloatArray, dict[bytes, NDArray[np.int8]]]:
    """Every face of the arrangement of the planes ``U`` on the sphere.

    Returns sign vectors ``(F, P)``, dimensions (1 a ray, 2 a sector of a plane, 3 a cell), a
    unit direction per face (exact for rays, near the ray for the others) and, per ray (by
    its sign vector's bytes), the sign vectors of the plane sectors that end at it.
    """
    P = len(U)
    eps = tol.angle
    if P == 1:
        u = U[0]
        t = np.cross(u, np.eye(3)[int(np.argmin(np.abs(u)))])
        sig = np.array([[1], [-1], [0]], dtype=np.int8)
        return sig, np.array([3, 3, 2]), np.array([u, -u, t / np.linalg.norm(t)]), {}
    a, b = np.triu_indices(P, 1)
    r = np.cross(U[a], U[b])
    norms = np.linalg.norm(r, axis=1)
    keep = norms > eps
    r = r[keep] / norms[keep, None]
    r = np.vstack([r, -r])
    sv = _signs(r @ U.T, eps)
    sv, first = np.unique(sv, axis=0, return_index=True)
    rays = r[first]
    sigs: list[NDArray[np.int8]] = [sv]
    dims: list[IntArray] = [np.ones(len(sv), dtype=np.int64)]
    dirs: list[FloatArray] = [rays]
    around: dict[bytes, NDArray[np.int8]] = {}
    zero = sv == 0
    simple = zero.sum(axis=1) == 2
    if simple.any():  # two planes through the ray: four sectors, every sign pair once
        s2 = sv[simple]
        ab = np.nonzero(zero[simple])[1].reshape(-1, 2)
        rows = np.arange(len(s2))
        quads = []
        for a_sign, b_sign in (
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ):
            q = s2.copy()
            q[rows, ab[:, 0]] = a_sign
            q[rows, ab[:, 1]] = b_sign
            quads.append(q)
        edges4 = np.stack(quads[:4], axis=1)  # (n, 4, P)
        for k, row in enumerate(s2):
            around[row.tobytes()] = edges4[k]
        sigs += [np.vstack(quads[:4]), np.vstack(quads[4:])]
        dims += [np.full(4 * len(s2), 2), np.full(4 * len(s2), 3)]
        dirs += [np.tile(rays[simple], (8, 1))]
    for s, ray in zip(sv[~simple], rays[~simple], strict=True):
        Z = np.flatnonzero(s == 0)
        d = np.cross(ray, U[Z])
        d /= np.linalg.norm(d, axis=1)[:, None]
        e1 = d[0]
        e2 = np.cross(ray, e1)
        t = np.vstack([d, -d])
        owner = np.concatenate([Z, Z])
        order = np.argsort(np.arctan2(t @ e2, t @ e1))
        t, owner = t[order], owner[order]
        mid = t + np.roll(t, -1, axis=0)
        mid /= np.linalg.norm(mid, axis=1)[:, None]
        edge = np.repeat(s[None, :], len(t), axis=0)
        edge[:, Z] = np.sign(t @ U[Z].T).astype(np.int8)
        edge[np.arange(len(t)), owner] = 0
        cell = np.repeat(s[None, :], len(t), axis=0)
        cell[:, Z] = np.sign(mid @ U[Z].T).astype(np.int8)
        around[s.tobytes()] = edge
        sigs += [edge, cell]
        dims += [np.full(len(t), 2), np.full(len(t), 3)]
        # a direction inside the face near the vertex (only for reference; never decides)
        dirs += [ray + math.sqrt(eps) * t, ray + math.sqrt(eps) * mid]
    sig = np.vstack(sigs)
    dim = np.concatenate(dims)
    vec = np.vstack(dirs)
    idx = _distinct_rows(sig)
    sig = sig[idx]
    return sig, dim[idx], vec[idx] / np.linalg.norm(vec[idx], axis=1)[:, None], around


def _distinct_rows(sig: NDArray[np.int8]) -> IntArray:
    """Index of the first occurrence of every distinct row (by the rows' bytes)."""
    seen: dict[bytes, int] = {}
    view = np.ascontiguousarray(sig)
    for k in range(len(view)):
        seen.setdefault(view[k].tobytes(), k)
    return np.array(sorted(seen.values()), dtype=np.int64)


def _faces_on(
    U: FloatArray, q: int, tol: Tolerance
) -> tuple[NDArray[np.int8], IntArray, FloatArray, dict[bytes, NDArray[np.int8]]]:
    """The faces of the arrangement that lie on plane ``q`` (as :func:`_faces`): its rays and
    the arcs of its great circle between them."""
    eps = tol.angle
    u = U[q]
    r = np.cross(u, U)
    norms = np.linalg.norm(r, axis=1)
    keep = norms > eps
    if not keep.any():  # ``q`` is the only plane: its whole circle is one face
        t = np.cross(u, np.eye(3)[int(np.argmin(np.abs(u)))])
        sig = np.zeros((1, len(U)), dtype=np.int8)
        return sig, np.array([2]), (t / np.linalg.norm(t))[None, :], {}
    r = r[keep] / norms[keep, None]
    r = np.vstack([r, -r])
    sv = _signs(r @ U.T, eps)
    sv[:, q] = 0
    sv, first = np.unique(sv, axis=0, return_index=True)
    rays = r[first]
    e1 = rays[0]
    e2 = np.cross(u, e1)
    order = np.argsort(np.arctan2(rays @ e2, rays @ e1))
    sv, rays = sv[order], rays[order]
    nxt = np.roll(np.arange(len(rays)), -1)
    edge = np.sign(sv.astype(np.int16) + sv[nxt]).astype(np.int8)
    mid = rays + rays[nxt]
    lengths = np.linalg.norm(mid, axis=1)
    flat = lengths <= eps  # consecutive rays opposite: the arc is a half circle
    mid[flat] = np.cross(u, rays[flat])
    mid /= np.linalg.norm(mid, axis=1)[:, None]
    both = (sv == 0) & (sv[nxt] == 0)
    both[:, q] = False
    if both.any():
        at = _signs(mid @ U.T, eps)
        edge[both] = at[both]
    edge[:, q] = 0
    around = {sv[k].tobytes(): np.vstack([edge[k], edge[k - 1]]) for k in range(len(sv))}
    sig = np.vstack([sv, edge])
    dim = np.concatenate([np.ones(len(sv), dtype=np.int64), np.full(len(edge), 2)])
    return sig, dim, np.vstack([rays, mid]), around


class _Faces:
    """Sign vectors of faces, kept as bit masks per plane for :meth:`inside` (asked thousands
    of times of one set of faces while cones are merged): for every plane the faces not on its
    negative side, not on its positive side, and on it; a face is in a cone exactly when it is
    in the mask its sign constraint picks on every plane the cone constrains, so a test is an
    AND of those masks (a few hundred bytes each)."""

    def __init__(self, sig: NDArray[np.int8]) -> None:
        self.n = len(sig)
        cols = np.ascontiguousarray(sig.T)  # one row per plane
        self.masks = np.stack(
            [
                np.packbits(cols != -1, axis=1),
                np.packbits(cols != 1, axis=1),
                np.packbits(cols == 0, axis=1),
            ]
        )  # (3, planes, bytes): for +1, for -1, for 0

    def _anded(self, tau: NDArray[np.int8]) -> NDArray[np.uint8] | None:
        rows = [self.masks[0, tau == 1], self.masks[1, tau == -1], self.masks[2, tau == 0]]
        picked = np.concatenate(rows)
        if not len(picked):
            return None  # nothing constrained: every face
        return np.bitwise_and.reduce(picked, axis=0)

    def inside(self, tau: NDArray[np.int8]) -> NDArray[np.bool_]:
        """Which faces lie in the closed cone of the sign constraints ``tau`` (``+1``/``-1``:
        that side or on the plane, ``0``: on the plane, ``FREE``: anything)."""
        acc = self._anded(tau)
        if acc is None:
            return np.ones(self.n, dtype=bool)
        return np.unpackbits(acc, count=self.n).astype(bool)

    def any_inside(self, tau: NDArray[np.int8]) -> bool:
        """Whether some face lies in that cone (padding bits are 0 in every mask)."""
        acc = self._anded(tau)
        return self.n > 0 if acc is None else bool(acc.any())


def _inside(sig: NDArray[np.int8], tau: NDArray[np.int8]) -> NDArray[np.bool_]:
    """:meth:`_Faces.inside` for faces used once."""
    return _Faces(sig).inside(tau)


def _join(t1: NDArray[np.int8], t2: NDArray[np.int8]) -> NDArray[np.int8]:
    """The smallest sign constraints holding both cones (``t2`` may be a stack of rows: one
    join each)."""
    t1 = np.broadcast_to(t1, t2.shape)
    side = ((t1 == 0) & (np.abs(t2) == 1)) | ((t2 == 0) & (np.abs(t1) == 1))
    out = np.where(t1 == t2, t1, np.where(side, t1 + t2, FREE))
    return out.astype(np.int8)


def _cone_rows(
    tau: NDArray[np.int8], U: FloatArray, sig: NDArray[np.int8], dim: IntArray, vec: FloatArray
) -> Cone:
    """``(A, E)`` of the sign constraints ``tau``: its facet planes and its equality planes."""
    members = _inside(sig, tau)
    top = int(dim[members].max())
    eq_planes = np.flatnonzero(tau == 0)
    E = U[eq_planes]
    if len(E) > 3 - top:  # keep independent equality planes only
        keep: list[int] = []
        for k in range(len(E)):
            if np.linalg.matrix_rank(E[[*keep, k]]) > len(keep):
                keep.append(k)
        E = E[keep]
    if top == 1:  # a ray: the two planes through it and the ray itself
        ray = vec[np.flatnonzero(members & (dim == 1))[0]]
        return ray[None, :].copy(), np.array(E)
    rows = []
    for p in np.flatnonzero(np.abs(tau) == 1):
        on = members & (sig[:, p] == 0)
        if on.any() and int(dim[on].max()) == top - 1:
            rows.append(tau[p] * U[p])
    A = np.array(rows) if rows else np.zeros((0, 3))
    return A, np.array(E)


def allowed_cones(
    forbidden: Sequence[FloatArray],
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
) -> tuple[Cone, ...] | None:
    """The complement of a union of open cones ``{v : M v < 0}`` as a union of closed cones.

    Parameters
    ----------
    forbidden : sequence of (k, 3) float arrays
        The open cones, each by its rows (every row a plane through the origin).
    tol : Tolerance
        ``tol.angle``: normals closer than it are one plane; a ray within it of a plane is on
        the plane.
    budget : Budget or None
        Checked at every step of the merge (:class:`~assemblyplan.budget.Exhausted`).

    Returns
    -------
    tuple of (A, E), or None
        ``None`` when nothing is forbidden; an empty tuple when only ``v = 0`` is left.
        Otherwise closed convex cones ``{v : A v >= 0, E v = 0}`` (unit rows, no redundant
        rows) whose union is the complement; one cone exactly when the complement is convex.

    Examples
    --------
    >>> import numpy as np
    >>> x, y = np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]])
    >>> [(A + 0.0).tolist() for A, E in allowed_cones([x, y])]  # the quadrant x, y >= 0
    [[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]
    >>> len(allowed_cones([np.vstack([x, y])]))  # all but the open quadrant x, y < 0
    2
    >>> allowed_cones([x, -x])[0][1].tolist()  # only the plane x = 0
    [[1.0, 0.0, 0.0]]
    >>> allowed_cones([x, -x, y, -y, np.array([[0.0, 0.0, 1.0]]), np.array([[0.0, 0.0, -1.0]])])
    ()
    """
    cones = [np.asarray(M, dtype=np.float64).reshape(-1, 3) for M in forbidden]
    cones = [M for M in cones if len(M)]
    if not cones:
        return None
    U, refs = _planes(cones, tol)
    # a plane both of whose open sides are forbidden holds everything allowed: only the faces
    # on it are needed (parts between two plates)
    single = {int(ref[0]) for ref in refs if len(ref) == 1}
    both = sorted(abs(k) - 1 for k in single if -k in single)
    if both:
        sig, dim, vec, around = _faces_on(U, both[0], tol)
    else:
        sig, dim, vec, around = _faces(U, tol)
    P = len(U)
    Cm = np.zeros((P, len(refs)))
    for k, ref in enumerate(refs):
        Cm[np.abs(ref) - 1, k] = np.sign(ref)
    sizes = np.array([len(ref) for ref in refs], dtype=np.float64)
    bad = np.any(sig.astype(np.float64) @ Cm == -sizes[None, :], axis=1)
    good = np.flatnonzero(~bad)
    if len(good) == 0:
        return ()
    bad_sig = sig[bad]
    # maximal allowed faces: in the closure of no larger allowed face (a sector is in the
    # closure of the two cells beside it, a ray in that of the sectors ending at it)
    index = {sig[f].tobytes(): f for f in range(len(sig))}

    def allowed(row: NDArray[np.int8]) -> bool:
        f = index.get(row.tobytes())
        return f is not None and not bool(bad[f])

    maximal = []
    for f in good.tolist():
        if dim[f] == 2:
            p = int(np.flatnonzero(sig[f] == 0)[0])
            side = sig[f].copy()
            side[p] = 1
            up = allowed(side)
            side[p] = -1
            if up or allowed(side):
                continue
        elif dim[f] == 1 and len(around) and any(allowed(e) for e in around[sig[f].tobytes()]):
            continue
        maximal.append(f)
    maximal.sort(key=lambda f: -int(dim[f]))

    bad_faces = _Faces(bad_sig)

    def valid(tau: NDArray[np.int8]) -> bool:
        if budget is not None:
            budget.check()
        return not bad_faces.any_inside(tau) if len(bad_sig) else True

    whole = sig[maximal[0]].copy()
    for f in maximal[1:]:
        whole = _join(whole, sig[f])
    if valid(whole):
        return (_cone_rows(whole, U, sig, dim, vec),)
    good_sig = sig[good]
    covered = np.zeros(len(maximal), dtype=bool)
    msig = sig[maximal]
    m_faces = _Faces(msig)
    result: list[NDArray[np.int8]] = []
    while not covered.all():
        seed = int(np.flatnonzero(~covered)[0])
        tau = msig[seed].copy()
        sweep = np.array([*np.flatnonzero(~covered), *np.flatnonzero(covered)])
        sweep = sweep[sweep != seed]
        # every join with the current cone at once; after a merge, again for the rest
        start = 0
        while start < len(sweep):
            rest = sweep[start:]
            cands = _join(tau, msig[rest])
            grows = np.flatnonzero((cands != tau).any(axis=1))
            for g in grows.tolist():
                if valid(cands[g]):
                    tau = cands[g]
                    start += g + 1
                    break
            else:
                break
        covered |= m_faces.inside(tau)
        result.append(tau)
    # drop cones inside another one (largest first)
    g_faces = _Faces(good_sig)
    masks = [g_faces.inside(t) for t in result]
    order = sorted(range(len(result)), key=lambda k: -int(masks[k].sum()))
    kept_idx: list[int] = []
    for k in order:
        if not any(bool(np.all(masks[j] >= masks[k])) for j in kept_idx):
            kept_idx.append(k)
    kept = [result[k] for k in sorted(kept_idx)]
    return tuple(_cone_rows(t, U, sig, dim, vec) for t in kept)


def spatial_directions(
    pieces_i: Sequence[FloatArray],
    pieces_j: Sequence[FloatArray],
    *,
    separated: bool = False,
    within: FloatArray | None = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
) -> SpatialDirections:
    """Allowed relative velocities of part ``i`` (pieces ``pieces_i``) against part ``j``.

    Parameters
    ----------
    pieces_i, pieces_j : sequences of (m, 3) float arrays
        Convex pieces (their vertices) of the two parts in their current placement, in
        normalised coordinates (the largest part of size 1).
    separated : bool
        Recorded in the result (computed by the caller from the convex hulls).
    within : (q, 3) float array or None
        Orthonormal rows ``Q``: only the directions with ``Q v = 0`` are wanted (the other
        pairs force the relative velocity into that subspace); the allowed set there is
        computed by :func:`~assemblyplan.geometry.cones_within.directions_within` instead of
        the arrangement on the sphere.
    tol : Tolerance
        See :func:`forbidden_cone` and :func:`allowed_cones`.
    budget : Budget or None
        Checked for every pair of pieces and every step of the merge.

    Returns
    -------
    SpatialDirections

    Raises
    ------
    OverlapError
        When two pieces overlap.
    """
    forbidden_list = []
    for A in pieces_i:
        for B in pieces_j:
            if budget is not None:
                budget.check()
            forbidden_list.append(forbidden_cone(A, B, tol))
    forbidden = tuple(forbidden_list)
    for M in forbidden:
        M.setflags(write=False)
    if within is not None:
        within = np.array(within, dtype=np.float64).reshape(-1, 3)
        within.setflags(write=False)
        cones = directions_within(forbidden, within, tol)
    else:
        cones = allowed_cones(forbidden, tol, budget)
    if cones is None:
        return SpatialDirections((), True, separated, forbidden, within)
    for A, E in cones:
        A.setflags(write=False)
        E.setflags(write=False)
    return SpatialDirections(cones, False, separated, forbidden, within)
