"""Facets of the Minkowski sum of two convex polyhedra from their Gauss maps (paper §4.1, §5.4).

A facet of ``P (+) Q`` has a normal ``n`` at which the faces of ``P`` and ``Q`` add up to a 2D
face: a facet of ``P`` plus whatever ``Q`` offers in direction ``n``, a facet of ``Q`` plus
whatever ``P`` offers, or an edge of ``P`` plus a non-parallel edge of ``Q``. On the unit sphere
an edge is the arc between the normals of its two faces (its Gauss map); two edges add up to a
facet exactly when their arcs cross, and the facet's normal is then ``+-(e_P x e_Q)``
(Ghosh 1993, "A unified computational framework for Minkowski operations"; the arc test of
Gregorius, "The separating axis test between convex polyhedra", GDC 2013). The offset of every
facet is the support ``h_P(n) + h_Q(n)``, the largest ``n . v`` over the vertices of each.

So a configuration-space obstacle ``B (+) (-A)`` with ``m_A`` and ``m_B`` edges needs
``m_A m_B`` arc tests and one support per candidate normal instead of the convex hull of
``|A| |B|`` vertex differences (qhull on 2,048 points for a 128-sided prism against a wedge:
about 15 ms; these tests: well under one). Normals closer than ``tol.length`` (and offsets
within ``tol.length`` times the diameter) are one facet, as in
:func:`~assemblyplan.geometry.polytope.polytope_halfspaces`, whose facets this reproduces
(``tests/test_gauss_map.py`` compares them on random polytopes).

Examples
--------
Two unit cubes: their difference is the 2 x 2 x 2 cube about the origin.

>>> import numpy as np
>>> from assemblyplan.geometry.gauss_map import gauss_map, minkowski_halfspaces
>>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> N, c = minkowski_halfspaces(gauss_map(cube), gauss_map(cube).negated())
>>> N.astype(int).tolist()
[[-1, 0, 0], [0, -1, 0], [0, 0, -1], [0, 0, 1], [0, 1, 0], [1, 0, 0]]
>>> c.tolist()
[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.geometry.polytope import polytope_edges
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["GaussMap", "gauss_map", "minkowski_halfspaces"]

FloatArray = NDArray[np.float64]

ARC_BLOCK = 1 << 18
"""Pairs of arcs tested at once (bounds the memory of two polyhedra with thousands of edges)."""


@dataclass(frozen=True, eq=False)
class GaussMap:
    """A convex polyhedron as what Minkowski sums need of it.

    Attributes
    ----------
    vertices : (v, 3) float array
    normals : (f, 3) float array
        Unit outer facet normals.
    offsets : (f,) float array
        The support along each normal (the facets are ``normals @ x <= offsets``).
    edges : (e, 3) float array
        Edge vectors.
    tails : (e, 3) float array
        A vertex of each edge.
    arcs : (e, 2, 3) float array
        The normals of the two facets of each edge (its arc on the sphere).
    diameter : float
        Of the vertices' bounding box.
    """

    vertices: FloatArray
    normals: FloatArray
    offsets: FloatArray
    edges: FloatArray
    tails: FloatArray
    arcs: FloatArray
    diameter: float

    def negated(self) -> GaussMap:
        """The map of ``-P`` (vertices, normals and arcs negated; edges as they are: an edge
        vector's sign does not matter)."""
        return GaussMap(
            -self.vertices,
            -self.normals,
            self.offsets,
            self.edges,
            -self.tails,
            -self.arcs,
            self.diameter,
        )


def gauss_map(points: Any, *, tol: Tolerance = DEFAULT_TOLERANCE) -> GaussMap:
    """The Gauss map of the convex hull of ``points`` (``(m, 3)``; facets merged as in
    :func:`~assemblyplan.geometry.polytope.polytope_halfspaces`, errors as there)."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"a Gauss map needs a 3D polyhedron; got points of shape {pts.shape}")
    V, normals, offsets, edges, sides = polytope_edges(pts, tol=tol)
    return GaussMap(
        V,
        normals,
        offsets,
        V[edges[:, 1]] - V[edges[:, 0]],
        V[edges[:, 0]],
        np.stack([normals[sides[:, 0]], normals[sides[:, 1]]], axis=1),
        float(np.linalg.norm(np.ptp(V, axis=0))),
    )


def minkowski_halfspaces(
    P: GaussMap, Q: GaussMap, *, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[FloatArray, FloatArray]:
    """The facets ``{x : N x <= c}`` of ``P (+) Q``: unit normals (sorted lexicographically)
    and offsets, coplanar facets merged (module docstring). For the obstacle ``B (+) (-A)``
    pass ``gauss_map(B), gauss_map(A).negated()``."""
    a, b = P.arcs[:, 0], P.arcs[:, 1]
    c, d = Q.arcs[:, 0], Q.arcs[:, 1]
    bxa = np.cross(b, a)  # (eP, 3)
    dxc = np.cross(d, c)  # (eQ, 3)
    # products within roundoff of zero are not crossings: the arcs meet at an end, where the
    # facet is a facet of one of the polyhedra, found as such
    e2 = tol.roundoff * tol.roundoff
    found_p, found_q = [], []
    step = max(1, ARC_BLOCK // max(1, len(c)))  # memory: about ARC_BLOCK pairs at a time
    for k in range(0, len(a), step):
        sl = slice(k, k + step)
        cba, dba = (c @ bxa[sl].T).T, (d @ bxa[sl].T).T  # (block, eQ)
        adc, bdc = a[sl] @ dxc.T, b[sl] @ dxc.T
        ip, iq = np.nonzero((cba * dba < -e2) & (adc * bdc < -e2) & (cba * bdc > e2))
        found_p.append(ip + k)
        found_q.append(iq)
    ip = np.concatenate(found_p) if found_p else np.zeros(0, dtype=np.intp)
    iq = np.concatenate(found_q) if found_q else np.zeros(0, dtype=np.intp)
    n = np.cross(P.edges[ip], Q.edges[iq])
    length = np.linalg.norm(n, axis=1)
    ok = length > 0
    n = n[ok] / length[ok, None]
    ip, iq = ip[ok], iq[ok]
    n *= np.sign(np.einsum("ij,ij->i", n, a[ip] + b[ip]))[:, None]
    # supports: a facet's own offset, the other's largest vertex, or the edges' own points
    normals = np.vstack([P.normals, Q.normals, n])
    offsets = np.concatenate(
        [
            P.offsets + (P.normals @ Q.vertices.T).max(axis=1),
            Q.offsets + (Q.normals @ P.vertices.T).max(axis=1),
            np.einsum("ij,ij->i", n, P.tails[ip] + Q.tails[iq]),
        ]
    )
    return _merged(normals, offsets, tol.length, tol.length * (P.diameter + Q.diameter))


def _merged(
    normals: FloatArray, offsets: FloatArray, ntol: float, ctol: float
) -> tuple[FloatArray, FloatArray]:
    """One facet per cluster of planes within ``ntol`` (normals) and ``ctol`` (offsets): of
    two planes that agree the first in lexicographic order of normals is kept (read-only)."""
    from scipy.spatial import cKDTree

    order = np.lexsort(normals.T[::-1])
    normals, offsets = normals[order], offsets[order]
    pairs = cKDTree(normals).query_pairs(ntol, output_type="ndarray")
    pairs = pairs[np.abs(offsets[pairs[:, 0]] - offsets[pairs[:, 1]]) <= ctol]
    keep = np.ones(len(normals), dtype=bool)
    keep[np.maximum(pairs[:, 0], pairs[:, 1])] = False  # the later of two planes that agree
    out_n, out_c = normals[keep] + 0.0, offsets[keep] + 0.0
    out_n.setflags(write=False)
    out_c.setflags(write=False)
    return out_n, out_c
