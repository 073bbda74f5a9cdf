"""Surface cross-check of the verifier (coincident faces are where a check of the convex pieces
alone is weakest): triangles swept against triangles.

Mesh parts are cut into exact convex pieces when they are loaded, and both the planners and
the spatial kernel (:mod:`~assemblyplan.checker.spatial`) work on those pieces, so a fault of
the decomposition (a piece missing, a piece too small) would fool both. A mesh part keeps the
closed triangle surface it was read from (``Part.surface``); this module checks a step against
the two parts' surfaces, without using their pieces.

**What is checked.** For a straight-line step part ``i`` moves relative to part ``j`` from
offset ``r0`` to ``r1``. Triangle ``a`` of ``i`` placed at offset ``y`` meets triangle ``b``
of ``j`` exactly when ``y`` lies in the convex polytope ``P = b (+) (-a)``; the step makes the
two triangles cross when the segment ``[r0, r1]`` reaches into ``P``. How deep it reaches is
the penetration depth of the swept triangle (the prism ``a (+) [r0, r1]``) into ``b``, computed
by a separating-axis test (:func:`swept_triangle_depths`): the prism's faces and edges and
those of ``b`` give the candidate axes ``n_a``, ``n_b`` (the triangles' normals), ``e_a x
e_b`` (9), ``e_a x d`` (3) and ``d x e_b`` (3) (``e`` the triangles' edges, ``d = r1 - r0``),
which contain every facet normal of the Minkowski difference of the two; the least overlap of
the projections over them is the depth (positive exactly when the segment meets the interior,
0 for touching and sliding contact: coplanar faces, an edge on a face). Candidate pairs come
from a box tree of each surface (:class:`_Tree`, below): only triangle pairs whose boxes, ``a``
swept along the step, overlap by more than the threshold on every axis are tested, all of them
at once in numpy. The tree is the verifier's own, not the one the planner's local constraints
walk (:mod:`assemblyplan.geometry.bvh`): a pair one of them missed would not be missed by both.

**Why it is a cross-check, not a replacement.** Surfaces alone miss solids that overlap with
coincident features : a cube put down exactly into another of the same footprint
crosses no triangle by a positive depth. So the piece kernel stays, and a step must pass both;
what the surfaces add is independence from the decomposition: a region of a part that its
pieces leave out is still on its surface, and a part moved through it is caught.

**Thresholds.** The same :class:`~assemblyplan.checker.thresholds.VerifyTolerance` as the piece
kernel, per pair of parts and in the pair's frame (each part's triangles relative to the centre
of its pieces' bounding box, as the kernel keeps them): a step collides when some pair of
triangles crosses by more than ``vt.depth(size_i, size_j)`` (``tol.contact`` times the larger
of the two parts' sizes) plus the pair's overlap allowance ``eps`` (paper §6). Nothing depends
on the assembly's extent, its number of parts or the number of triangles. With ``eps > 0`` the
triangles may cross, and as in the kernel (:mod:`~assemblyplan.checker.depth`) the deepest
instant of the motion counts, not the swept region: a triangle pair whose swept depth exceeds
its allowance is measured again at its deepest instant, the largest depth of a point of the
segment inside ``P`` (the lower envelope of the overlaps on ``P``'s facet normals, each
linear along the segment). For parts held
as one (:meth:`~assemblyplan.problem.Assembly.held_still`) every triangle keeps the part it came
from, and a pair's allowance is that of the two triangles' parts. Directions shorter than
``vt.axis_min`` (parallel edges, a standing step) are no axes; triangles without a normal (zero
area) bound nothing and are dropped.

**The broad phase, measured.** A pin of 5000 triangles (``trimesh.creation.cylinder``, 1250
sections) in a bore of 10000 (``annulus``, the same corners: a fit without clearance), on the
project's machine (2 cores, shared; best of 7 per run, the range over runs, milliseconds): the
candidate pairs of one step, the same from every method, and the whole check of the step
(candidates and separating axes):

==================  ======  =========  =========  ==============  ==========
step                pairs   rtree 1.4  our tree   sort-and-sweep  the check
==================  ======  =========  =========  ==============  ==========
standing            10000   41-57      13-22      850-1840        20-58
out along the axis  15000   60-93      19-31      850-1930        31-100
0.5 sideways        438968  92-156     53-67      860-1560        900-1600
==================  ======  =========  =========  ==============  ==========

rtree was bulk-loaded from arrays and queried with ``Index.intersection_v`` (its build, 5-7 ms,
included); python-fcl's AABB-tree managers took 0.5-12 s (a Python object per box and per
contact); sort-and-sweep on the best axis enumerates millions of pairs (the caps' long
triangles overlap everything on every single axis). Our tree (:class:`_Tree`) sorts the
triangles along a Morton curve of their boxes' centres and merges them two by two into levels;
both trees are descended together in numpy. A step only shifts the moving part's boxes, so each
tree is built once per verification (both surfaces here: 19-35 ms). It is pure numpy: no
dependency is added.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import Surface, spatial_part
>>> from dataclasses import replace
>>> from assemblyplan.checker.spatial import SpatialGeometry
>>> from assemblyplan.checker.thresholds import VerifyTolerance
>>> corners = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
>>> faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
...          [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
>>> def cube(name, x, y, z):  # a mesh part: one box, and its surface
...     part = spatial_part(name, boxes=[[x, y, z, x + 1, y + 1, z + 1]])
...     return replace(part, surface=Surface.of(np.add(corners, [x, y, z]), faces))
>>> parts, vt = [cube("A", 0, 0, 0), cube("B", 1, 0.5, 0.25)], VerifyTolerance.of()
>>> geo, _ = SpatialGeometry.build(parts, vt)
>>> surfaces, problems = SurfaceGeometry.build(parts, geo, vt)
>>> one, zero = np.array([1]), np.zeros((1, 3))
>>> problems, surfaces.collisions(one, one - 1, zero, np.array([[-0.25, 0.0, 0.0]]), vt)
([], [(0, 0.25)])
>>> surfaces.collisions(one, one - 1, zero, np.array([[0.0, 0.0, 3.0]]), vt)  # sliding
[]
"""

from __future__ import annotations

import math
from collections.abc import Collection, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.checker.spatial import SpatialGeometry
from assemblyplan.checker.thresholds import VerifyTolerance
from assemblyplan.overlap import NO_OVERLAP, Overlap
from assemblyplan.problem import Part, Surface
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["SurfaceGeometry", "surface_depth", "swept_triangle_depths"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

_FANOUT = 2  # children per node of a box tree (2-3 measured fastest on 10^4 triangles)
_MORTON_BITS = 10  # per coordinate of the box centres' Morton code
_DIRECT = 1 << 14  # triangle pairs near both boxes tested at once without the trees
_START = 1 << 12  # node pairs a descent starts with (all pairs of two shallow levels)
_FRONTIER = 1 << 16  # node pairs tested at once while descending two trees (bounds memory)
_CHUNK = 1 << 13  # triangle pairs per block of the separating-axis test
_ENVELOPE = 1 << 8  # triangle pairs per block of the deepest-instant measurement


# ---------------------------------------------------------------------------------------------
# the separating-axis test of swept triangles


def _unit(v: FloatArray, axis_min: float) -> tuple[FloatArray, BoolArray]:
    """Rows of ``v`` (``(..., 3)``) normalised, and which are longer than ``axis_min``."""
    n = np.sqrt(np.einsum("...k,...k->...", v, v))
    ok = n > axis_min
    return v / np.where(ok, n, 1.0)[..., None], ok


def _cross9(ea: FloatArray, eb: FloatArray) -> FloatArray:
    """``(H, 9, 3)``: every edge of ``ea`` ``(H, 3, 3)`` crossed with every edge of ``eb``."""
    return np.cross(ea[:, :, None, :], eb[:, None, :, :]).reshape(len(ea), 9, 3)


def _overlaps(
    a: FloatArray,
    b: FloatArray,
    r0: FloatArray,
    r1: FloatArray,
    axes: FloatArray,
    ok: BoolArray,
) -> FloatArray:
    """Least overlap, over the ``ok`` axes, of the projections of ``a`` swept from ``r0`` to
    ``r1`` and of ``b`` (``(H, 3, 3)`` triangles, ``(H, 3)`` or ``(3,)`` offsets, ``(H, N, 3)``
    unit axes); ``(H,)``, ``inf`` without an axis."""
    t = np.swapaxes(axes, 1, 2)
    pa, pb = np.matmul(a, t), np.matmul(b, t)  # (H, 3, N)
    s0, s1 = _project(r0, axes), _project(r1, axes)
    top = pa.max(axis=1) + np.maximum(s0, s1)
    bottom = pa.min(axis=1) + np.minimum(s0, s1)
    over = np.minimum(top - pb.min(axis=1), pb.max(axis=1) - bottom)
    return np.where(ok, over, np.inf).min(axis=1, initial=np.inf)


def _project(r: FloatArray, axes: FloatArray) -> FloatArray:
    """``(H, N)``: offsets ``r`` (one ``(3,)`` or ``(H, 3)``) projected on axes ``(H, N, 3)``."""
    return np.einsum("k,hnk->hn" if r.ndim == 1 else "hk,hnk->hn", r, axes)


def _frames(t: FloatArray, axis_min: float) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Unit edge directions ``(m, 3, 3)`` and unit normals ``(m, 3)`` of triangles ``(m, 3, 3)``,
    and which triangles have a normal (zero-area triangles have none)."""
    e, _ = _unit(np.roll(t, -1, axis=1) - t, axis_min)
    n, ok = _unit(np.cross(e[:, 0], e[:, 1]), axis_min)
    return e, n, ok


def _swept(
    a: FloatArray,
    ea: FloatArray,
    na: FloatArray,
    b: FloatArray,
    eb: FloatArray,
    nb: FloatArray,
    r0: FloatArray,
    r1: FloatArray,
    limit: float | FloatArray,
    axis_min: float,
) -> FloatArray:
    """:func:`swept_triangle_depths` with the triangles' unit edges and normals given; exact
    where above ``limit`` (one number or one per pair), otherwise an upper bound ``<= limit``.

    The axes are tried in three rounds, each only for the pairs the earlier ones leave deeper
    than ``limit``: the two normals (which decide most pairs: apart, or touching on a face),
    the 6 products with the motion, the 9 edge-edge products.
    """
    normals, ok = _unit(np.stack([na, nb], axis=1), axis_min)  # zero-area: no normal
    depth = _overlaps(a, b, r0, r1, normals, ok)
    d = np.asarray(r1 - r0, dtype=np.float64)
    du, _ = _unit(d, axis_min)  # zero when standing still
    rounds = ("motion", "edges") if np.any(d != 0.0) else ("edges",)
    m = np.arange(len(a))
    for kind in rounds:
        m = m[depth[m] > (limit if np.ndim(limit) == 0 else np.asarray(limit)[m])]
        if len(m) == 0:
            break
        if kind == "motion":
            dm = du[m, None] if du.ndim == 2 else du
            v = np.concatenate([np.cross(dm, ea[m]), np.cross(dm, eb[m])], axis=1)
        else:
            v = _cross9(ea[m], eb[m])
        axes, ok = _unit(v, axis_min)
        r0m, r1m = (r[m] if r.ndim == 2 else r for r in (r0, r1))
        depth[m] = np.minimum(depth[m], _overlaps(a[m], b[m], r0m, r1m, axes, ok))
    return depth


def _deepest_instant(
    a: FloatArray,
    ea: FloatArray,
    na: FloatArray,
    b: FloatArray,
    eb: FloatArray,
    nb: FloatArray,
    r0: FloatArray,
    r1: FloatArray,
    axis_min: float,
) -> FloatArray:
    """``(H,)``: the largest depth, over the instants of the motion, by which triangle ``a`` at
    offset ``r0 + t (r1 - r0)`` (``0 <= t <= 1``) crosses ``b``.

    At one offset the depth is the least overlap on the facet normals of ``P = b (+) (-a)``
    (``n_a``, ``n_b``, ``e_a x e_b``); each overlap is the smaller of two lines in ``t``, so the
    depth is their lower envelope, concave: its maximum is at ``t = 0``, ``t = 1`` or where two
    of the lines meet, and all of those are evaluated.
    """
    out = np.empty(len(a))
    for s in range(0, len(a), _ENVELOPE):
        c = slice(s, s + _ENVELOPE)
        axes, ok = _unit(
            np.concatenate([na[c, None], nb[c, None], _cross9(ea[c], eb[c])], 1), axis_min
        )
        t = np.swapaxes(axes, 1, 2)
        pa, pb = np.matmul(a[c], t), np.matmul(b[c], t)
        s0, ds = _project(r0, axes), _project(r1 - r0, axes)
        alpha = np.concatenate([pa.max(axis=1) + s0 - pb.min(axis=1), pb.max(axis=1)
                                - pa.min(axis=1) - s0], 1)  # fmt: skip
        beta = np.concatenate([ds, -ds], 1)
        ok2 = np.concatenate([ok, ok], 1)
        alpha, beta = np.where(ok2, alpha, np.inf), np.where(ok2, beta, 0.0)
        with np.errstate(all="ignore"):
            meet = (alpha[:, None, :] - alpha[:, :, None]) / (beta[:, :, None] - beta[:, None, :])
        meet = np.where(np.isfinite(meet) & (meet > 0.0) & (meet < 1.0), meet, 0.0)
        h = len(alpha)
        times = np.concatenate([np.zeros((h, 1)), np.ones((h, 1)), meet.reshape(h, -1)], 1)
        with np.errstate(invalid="ignore"):  # inf + 0 * t for the lines of no axis
            env = alpha[:, None, :] + beta[:, None, :] * times[:, :, None]
        out[c] = env.min(axis=2).max(axis=1)
    return out


def swept_triangle_depths(
    a: Any, b: Any, r0: Any, r1: Any, tol: Tolerance = DEFAULT_TOLERANCE
) -> FloatArray:
    """Penetration depths of triangles swept along a segment into other triangles, pair by pair.

    Triangle ``a[h]`` translated from ``r0`` to ``r1`` sweeps the prism ``a[h] (+) [r0, r1]``;
    its depth into ``b[h]`` is the least distance one of them must move so that the segment no
    longer reaches into the interior of ``P = b[h] (+) (-a[h])``, by the separating-axis test
    described in the module docstring.

    Parameters
    ----------
    a, b : array_like of shape (H, 3, 3)
        Corners of ``H`` triangles each (``a[h]`` moves, ``b[h]`` stands); triangles of zero
        area are allowed (they have no normal axis).
    r0, r1 : array_like of shape (3,) or (H, 3)
        Offsets of the moving triangles at both ends of their straight-line motion.
    tol : Tolerance
        Its ``roundoff`` is the length below which a cross product of unit vectors is no axis.

    Returns
    -------
    (H,) float array
        Positive: the depth of the crossing; ``<= 0``: no crossing (touching and sliding
        contact give 0, ``-g`` a gap of at least ``g`` along a candidate axis).

    Raises
    ------
    ValueError
        When ``a`` and ``b`` are not ``(H, 3, 3)`` arrays of one shape, the offsets neither
        ``(3,)`` nor ``(H, 3)``, or a number is not finite.

    Examples
    --------
    A triangle standing up through a horizontal one, pulled out along its plane, and a
    triangle sliding over a coplanar one:

    >>> import numpy as np
    >>> flat = [[0, 0, 0], [2, 0, 0], [0, 2, 0]]
    >>> up = [[0.5, 0.5, -1], [0.5, 0.5, 1], [0.5, 1.5, 1]]
    >>> swept_triangle_depths([up, up], [flat, flat], [0, 0, 0], [[0, 0, 0], [0, 0, 3]]).tolist()
    [0.5, 0.5]
    >>> swept_triangle_depths([flat], [flat], [0, 0, 0], [1, 1, 0]).tolist()
    [0.0]
    >>> swept_triangle_depths([flat], [flat], [0, 0, 0], [0, 0, 0.25]).tolist()  # lifted off
    [0.0]
    >>> swept_triangle_depths([up], [flat], [0, 0, 2.5], [0, 0, 3]).tolist()  # apart by 1.5
    [-1.5]
    >>> swept_triangle_depths([], [], [0, 0, 0], [1, 0, 0]).shape
    Traceback (most recent call last):
    ...
    ValueError: a and b must be (H, 3, 3) arrays of as many triangles; got shapes (0,) and (0,)
    >>> swept_triangle_depths(np.zeros((0, 3, 3)), np.zeros((0, 3, 3)), [0, 0, 0], [1, 0, 0])
    array([], dtype=float64)
    """
    vt = VerifyTolerance.of(tol)
    ta, tb = (np.asarray(t, dtype=np.float64) for t in (a, b))
    if ta.ndim != 3 or tb.ndim != 3 or ta.shape[1:] != (3, 3) or ta.shape != tb.shape:
        raise ValueError(
            f"a and b must be (H, 3, 3) arrays of as many triangles; got shapes {ta.shape} "
            f"and {tb.shape}"
        )
    s0, s1 = (np.asarray(r, dtype=np.float64) for r in (r0, r1))
    if any(s.shape not in ((3,), (len(ta), 3)) for s in (s0, s1)):
        raise ValueError(f"r0 and r1 must have shape (3,) or ({len(ta)}, 3)")
    s0, s1 = np.broadcast_to(s0, (len(ta), 3)), np.broadcast_to(s1, (len(ta), 3))
    if not (np.all(np.isfinite(ta)) and np.all(np.isfinite(tb)) and np.all(np.isfinite(s0))
            and np.all(np.isfinite(s1))):  # fmt: skip
        raise ValueError("the triangles and offsets must be finite numbers")
    ea, na, _ = _frames(ta, vt.axis_min)
    eb, nb, _ = _frames(tb, vt.axis_min)
    return _swept(ta, ea, na, tb, eb, nb, s0, s1, -math.inf, vt.axis_min)


# ---------------------------------------------------------------------------------------------
# the broad phase: a box tree per surface, two trees descended together


def _morton(c: FloatArray) -> NDArray[np.uint64]:
    """Morton codes of points ``(m, 3)``, ``_MORTON_BITS`` bits per coordinate of their box."""
    lo, hi = c.min(axis=0), c.max(axis=0)
    top = (1 << _MORTON_BITS) - 1
    q = ((c - lo) / np.where(hi > lo, hi - lo, 1.0) * top).astype(np.uint64)
    code = np.zeros(len(c), dtype=np.uint64)
    one = np.uint64(1)
    for bit in range(_MORTON_BITS):
        for k in range(3):
            code |= ((q[:, k] >> np.uint64(bit)) & one) << np.uint64(3 * bit + k)
    return code


@dataclass(frozen=True, eq=False)
class _Tree:
    """A bounding-box tree of triangles: ``lo[0]``, ``hi[0]`` the root's box (``(1, 3)``),
    each further level ``_FANOUT`` times as many nodes, node ``n`` the parent of nodes
    ``n * _FANOUT + c``; the last level the triangles' boxes, in ``order`` (along a Morton curve
    of their centres)."""

    order: IntArray
    lo: tuple[FloatArray, ...]
    hi: tuple[FloatArray, ...]

    @staticmethod
    def build(lo: FloatArray, hi: FloatArray) -> _Tree:
        """The tree of boxes ``lo``, ``hi`` (``(m, 3)``, ``m >= 1``)."""
        order = np.argsort(_morton((lo + hi) / 2), kind="stable").astype(np.intp)
        los, his = [lo[order]], [hi[order]]
        while len(los[-1]) > 1:
            start = np.arange(0, len(los[-1]), _FANOUT)
            los.append(np.minimum.reduceat(los[-1], start, axis=0))
            his.append(np.maximum.reduceat(his[-1], start, axis=0))
        return _Tree(order, tuple(los[::-1]), tuple(his[::-1]))


def _candidates(
    ta: _Tree, tb: _Tree, rlo: FloatArray, rhi: FloatArray, lim: float
) -> Iterator[tuple[IntArray, IntArray]]:
    """Blocks of triangle pairs ``(of a, of b)`` whose boxes overlap by more than ``lim`` on
    every axis, ``a``'s swept by ``[rlo, rhi]`` (the least and largest offset per coordinate).

    When the triangles of each that lie near the other's box (``a``'s swept) make at most
    ``_DIRECT`` pairs, those pairs are tested at once. Otherwise both trees are descended
    together, the one with more levels left first, from all pairs of nodes of the deepest two
    levels that have at most ``_START`` pairs; node pairs are tested in blocks of at most
    ``_FRONTIER`` (times the fan-out squared after a descent), depth first, so memory stays
    bounded.
    """
    lo_shift, hi_shift = rlo + lim, rhi - lim
    last_a, last_b = len(ta.lo) - 1, len(tb.lo) - 1
    # the triangles of each near the other's box; few of them: every pair of those at once
    ka = np.flatnonzero(
        np.all(ta.lo[last_a] + lo_shift < tb.hi[0], axis=1)
        & np.all(ta.hi[last_a] + hi_shift > tb.lo[0], axis=1)
    )
    kb = np.flatnonzero(
        np.all(ta.lo[0] + lo_shift < tb.hi[last_b], axis=1)
        & np.all(ta.hi[0] + hi_shift > tb.lo[last_b], axis=1)
    )
    if len(ka) * len(kb) <= _DIRECT:
        i, j = np.repeat(ka, len(kb)), np.tile(kb, len(ka))
        keep = np.all(ta.lo[last_a][i] + lo_shift < tb.hi[last_b][j], axis=1) & np.all(
            ta.hi[last_a][i] + hi_shift > tb.lo[last_b][j], axis=1
        )
        if keep.any():
            yield ta.order[i[keep]], tb.order[j[keep]]
        return
    la = lb = 0  # start with all node pairs of the deepest levels that have few of them
    while True:
        na, nb = len(ta.lo[la]), len(tb.lo[lb])
        if la < last_a and last_a - la >= last_b - lb and len(ta.lo[la + 1]) * nb <= _START:
            la += 1
        elif lb < last_b and na * len(tb.lo[lb + 1]) <= _START:
            lb += 1
        elif la < last_a and len(ta.lo[la + 1]) * nb <= _START:
            la += 1
        else:
            break
    i0 = np.repeat(np.arange(na, dtype=np.intp), nb)
    j0 = np.tile(np.arange(nb, dtype=np.intp), na)
    stack = [(la, lb, i0, j0)]
    while stack:
        la, lb, i, j = stack.pop()
        keep = np.all(ta.lo[la][i] + lo_shift < tb.hi[lb][j], axis=1) & np.all(
            ta.hi[la][i] + hi_shift > tb.lo[lb][j], axis=1
        )
        i, j = i[keep], j[keep]
        if len(i) == 0:
            continue
        left_a, left_b = last_a - la, last_b - lb
        if left_a == 0 and left_b == 0:
            yield ta.order[i], tb.order[j]
            continue
        if left_a >= left_b:
            la += 1
            i = (i[:, None] * _FANOUT + np.arange(_FANOUT)).ravel()
            j = np.repeat(j, _FANOUT)
            inside = i < len(ta.lo[la])
            i, j = i[inside], j[inside]
        if left_b >= left_a:
            lb += 1
            j = (j[:, None] * _FANOUT + np.arange(_FANOUT)).ravel()
            i = np.repeat(i, _FANOUT)
            inside = j < len(tb.lo[lb])
            i, j = i[inside], j[inside]
        for s in range(0, len(i), _FRONTIER):
            stack.append((la, lb, i[s : s + _FRONTIER], j[s : s + _FRONTIER]))


# ---------------------------------------------------------------------------------------------
# surfaces prepared for the check


@dataclass(frozen=True, eq=False)
class _Mesh:
    """One part's triangles, in its frame (relative to its centre), ready for the check."""

    tris: FloatArray  # (m, 3, 3)
    edges: FloatArray  # (m, 3, 3) unit edge directions
    normals: FloatArray  # (m, 3) unit normals
    owner: IntArray  # (m,) index into names: the part each triangle came from
    names: tuple[str, ...]
    tree: _Tree

    @staticmethod
    def build(tris: FloatArray, owners: Sequence[str], vt: VerifyTolerance) -> _Mesh | None:
        """The triangles with a normal (``None`` when none has one), ``owners`` one name per
        triangle."""
        edges, normals, ok = _frames(tris, vt.axis_min)
        if not ok.any():
            return None
        names, owner = np.unique(np.asarray(owners, dtype=object)[ok], return_inverse=True)
        tris = tris[ok]
        tree = _Tree.build(tris.min(axis=1), tris.max(axis=1))
        return _Mesh(
            tris, edges[ok], normals[ok], owner.astype(np.intp).ravel(),
            tuple(str(n) for n in names), tree,
        )  # fmt: skip


def _deepest(
    A: _Mesh,
    B: _Mesh,
    r0: FloatArray,
    r1: FloatArray,
    limit: float,
    allow: FloatArray,
    axis_min: float,
) -> float:
    """The deepest crossing of a triangle of ``A`` moving from ``r0`` to ``r1`` (in ``B``'s
    frame) with a triangle of ``B`` among the pairs that cross by more than ``limit`` plus
    their allowance ``allow[A.owner, B.owner]`` (``-inf`` when none does). ``limit`` (at least
    0) also shrinks the boxes of the broad phase: along a coordinate axis the depth is at most
    the boxes' overlap."""
    worst = -math.inf
    rlo, rhi = np.minimum(r0, r1), np.maximum(r0, r1)
    lim = max(limit, 0.0)
    by_instant = bool(np.any(allow > 0))
    for ia, ib in _candidates(A.tree, B.tree, rlo, rhi, lim):
        for s in range(0, len(ia), _CHUNK):
            a, b = ia[s : s + _CHUNK], ib[s : s + _CHUNK]
            bound = limit + allow[A.owner[a], B.owner[b]]
            ta, ea, na = A.tris[a], A.edges[a], A.normals[a]
            tb, eb, nb = B.tris[b], B.edges[b], B.normals[b]
            depth = _swept(ta, ea, na, tb, eb, nb, r0, r1, bound, axis_min)
            over = depth > bound
            if by_instant:  # with an allowance the deepest instant counts (module docstring)
                m = np.flatnonzero(over & (bound > limit))
                if len(m):
                    depth[m] = _deepest_instant(
                        ta[m], ea[m], na[m], tb[m], eb[m], nb[m], r0, r1, axis_min
                    )
                    over = depth > bound
            if over.any():
                worst = max(worst, float(depth[over].max()))
    return worst


def _triangles(surface: Any, what: str) -> FloatArray:
    """``(m, 3, 3)``: the corners of the triangles of a :class:`Surface` or triangle array."""
    if isinstance(surface, Surface):
        fault = _fault(surface)
        if fault is not None and fault != "has no triangles":
            raise ValueError(f"surface {what} {fault}")
        return np.asarray(surface.vertices, dtype=np.float64)[np.asarray(surface.faces)]
    t = np.asarray(surface, dtype=np.float64)
    if t.ndim != 3 or t.shape[1:] != (3, 3) or not np.all(np.isfinite(t)):
        raise ValueError(
            f"surface {what} must be a Surface or an (m, 3, 3) array of finite numbers"
        )
    return t


def surface_depth(a: Any, b: Any, r0: Any, r1: Any, tol: Tolerance = DEFAULT_TOLERANCE) -> float:
    """The deepest crossing of two triangle surfaces when the first moves along a segment.

    Every triangle of ``a``, translated from ``r0`` to ``r1``, is swept against every
    triangle of ``b`` whose box its swept box overlaps (:func:`swept_triangle_depths`); the
    answer is the largest depth. It does not see which side of a surface is solid, so solids
    that overlap only where their features coincide give 0 (the flush example).

    Parameters
    ----------
    a, b : Surface or array_like of shape (m, 3, 3)
        Two triangle surfaces (triangles as corners), in one frame; ``a`` moves.
    r0, r1 : array_like of shape (3,)
        Offsets of ``a`` at both ends of its straight-line motion.
    tol : Tolerance
        Its ``roundoff`` is the length below which a cross product of unit vectors is no axis.

    Returns
    -------
    float
        The depth of the deepest crossing; 0.0 when no triangles cross (touching, sliding,
        apart).

    Raises
    ------
    ValueError
        When a surface is not a :class:`Surface` or an ``(m, 3, 3)`` array of finite numbers,
        or an offset is not three finite numbers.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.spatial import ConvexHull
    >>> corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> cube = corners[ConvexHull(corners).simplices]  # 12 triangles
    >>> other = cube + [1, 0.5, 0.25]  # beside it, touching a part of its face x = 1
    >>> surface_depth(cube, other, [0, 0, 0], [0, 0, 5])  # sliding along that face
    0.0
    >>> surface_depth(cube, other, [0, 0, 0], [0.5, 0, 0])  # pushed half-way in
    0.5
    >>> surface_depth(cube, other + [2, 0, 0], [0, 0, 0], [0, 0, 0])  # apart
    0.0
    >>> surface_depth(cube, cube + [1, 0, 0], [0, 0, 0], [0.5, 0, 0])  # flush: unseen
    0.0
    >>> surface_depth(cube[:0], cube, [0, 0, 0], [1, 0, 0])  # no triangles
    0.0
    >>> surface_depth(cube[0], cube, [0, 0, 0], [1, 0, 0])
    Traceback (most recent call last):
    ...
    ValueError: surface a must be a Surface or an (m, 3, 3) array of finite numbers
    """
    vt = VerifyTolerance.of(tol)
    offsets = [np.asarray(r, dtype=np.float64) for r in (r0, r1)]
    if any(r.shape != (3,) or not np.all(np.isfinite(r)) for r in offsets):
        raise ValueError("r0 and r1 must be vectors of three finite numbers")
    ta, tb = _triangles(a, "a"), _triangles(b, "b")
    meshes = [_Mesh.build(t, ("",) * len(t), vt) if len(t) else None for t in (ta, tb)]
    if meshes[0] is None or meshes[1] is None:
        return 0.0
    deepest = _deepest(
        meshes[0], meshes[1], offsets[0], offsets[1], 0.0, np.zeros((1, 1)), vt.axis_min
    )
    return max(deepest, 0.0)


@dataclass(frozen=True, eq=False)
class SurfaceGeometry:
    """The surfaces of the parts that have one, each in its part's frame, for the cross-check.

    Built by :meth:`build` beside the piece kernel's :class:`SpatialGeometry` (whose centres
    and sizes it shares: one frame and one threshold per pair); :meth:`collisions` answers for
    one straight-line step of many pairs of parts. ``llo``/``lhi`` are each part's bounding box
    relative to its centre, of its pieces and its surface together (they differ only when the
    pieces leave part of the solid out).
    """

    meshes: tuple[_Mesh | None, ...]  # (k,) per part, None without a surface
    centre: FloatArray  # (k, 3) the spatial kernel's part centres
    size: FloatArray  # (k,) and sizes
    llo: FloatArray  # (k, 3)
    lhi: FloatArray

    @staticmethod
    def build(
        parts: Sequence[Part], geo: SpatialGeometry, vt: VerifyTolerance
    ) -> tuple[SurfaceGeometry | None, list[str]]:
        """The surfaces of ``parts`` (``None`` when no part has one) and what is wrong with
        them; ``geo`` is the spatial kernel's geometry of the same parts."""
        problems: list[str] = []
        meshes: list[_Mesh | None] = []
        llo, lhi = np.array(geo.llo, dtype=np.float64), np.array(geo.lhi, dtype=np.float64)
        for p, part in enumerate(parts):
            surface = part.surface
            fault = None if surface is None else _fault(surface)
            if surface is None or fault is not None:
                if fault is not None:
                    problems.append(f"part {part.name}: its surface {fault}")
                meshes.append(None)
                continue
            tris = np.asarray(surface.triangles, dtype=np.float64) - geo.centre[p]
            owners = [surface.owner(t, part.name) for t in range(len(tris))]
            mesh = _Mesh.build(tris, owners, vt)
            meshes.append(mesh)
            if mesh is None:
                problems.append(f"part {part.name}: its surface has no triangle of positive area")
            else:
                llo[p] = np.minimum(llo[p], mesh.tris.min(axis=(0, 1)))
                lhi[p] = np.maximum(lhi[p], mesh.tris.max(axis=(0, 1)))
        if all(m is None for m in meshes):
            return None, problems
        return SurfaceGeometry(tuple(meshes), geo.centre, geo.size, llo, lhi), problems

    def collisions(
        self,
        pi: IntArray,
        pj: IntArray,
        r0: FloatArray,
        r1: FloatArray,
        vt: VerifyTolerance,
        overlap: Overlap = NO_OVERLAP,
        skip: Collection[int] = (),
    ) -> list[tuple[int, float]]:
        """The pairs ``p`` (with their depth) whose surfaces cross when part ``pi[p]`` moves
        from ``r0[p]`` to ``r1[p]`` relative to part ``pj[p]``: some triangle pair crosses by
        more than ``vt.depth(size_i, size_j)`` plus its allowance ``overlap.eps`` of the two
        triangles' parts. Pairs where either part has no surface, and the rows in ``skip``,
        are not checked."""
        rows = [
            p
            for p in range(len(pi))
            if p not in skip
            and self.meshes[int(pi[p])] is not None
            and self.meshes[int(pj[p])] is not None
        ]
        if not rows:
            return []
        q = np.array(rows, dtype=np.intp)
        i, j = pi[q], pj[q]
        limit = vt.depth(self.size[i], self.size[j])
        shift = self.centre[i] - self.centre[j]  # part i's centre in the frame of part j
        s0, s1 = r0[q] + shift, r1[q] + shift
        lim = limit[:, None]
        near = np.all(self.llo[i] + np.minimum(s0, s1) < self.lhi[j] - lim, axis=1) & np.all(
            self.lhi[i] + np.maximum(s0, s1) > self.llo[j] + lim, axis=1
        )
        out = []
        for n in np.flatnonzero(near).tolist():
            A, B = self.meshes[int(i[n])], self.meshes[int(j[n])]
            assert A is not None and B is not None  # rows have both surfaces
            if overlap.nonzero:
                allow = np.array([[overlap.eps(x, y) for y in B.names] for x in A.names])
            else:
                allow = np.zeros((len(A.names), len(B.names)))
            depth = _deepest(A, B, s0[n], s1[n], float(limit[n]), allow, vt.axis_min)
            if depth > -math.inf:
                out.append((int(q[n]), depth))
        return out


def _fault(surface: Surface) -> str | None:
    """What is wrong with a surface (``None``: nothing)."""
    try:
        v = np.asarray(surface.vertices, dtype=np.float64)
        f = np.asarray(surface.faces)
    except (TypeError, ValueError):
        return "is not made of arrays of numbers"
    if v.ndim != 2 or v.shape[1] != 3:
        return f"has vertices of shape {v.shape}, expected (n, 3)"
    if not np.all(np.isfinite(v)):
        return "has a NaN or infinite vertex"
    if f.ndim != 2 or f.shape[1] != 3 or not np.issubdtype(f.dtype, np.integer):
        return f"has faces of shape {f.shape} ({f.dtype}), expected (m, 3) integers"
    if len(f) == 0:
        return "has no triangles"
    if f.min() < 0 or f.max() >= len(v):
        return f"has faces naming vertices outside 0..{len(v) - 1}"
    if surface.owners and len(surface.owners) != len(f):
        return f"has {len(surface.owners)} triangle owners for {len(f)} triangles"
    return None
