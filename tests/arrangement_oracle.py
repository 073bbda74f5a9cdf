"""Exact configuration-space oracle for tiny planar assemblies with slanted edges (test only).

Decides the verdict of complete translational disassembly (``disassemblable``, ``partial``,
``interlocked``) for a fixed base and one or two moving parts, each a union of convex polygons,
in :class:`fractions.Fraction` arithmetic only: no floating point, no LP solver. Inputs are
converted exactly (integers, fractions, and floats by ``Fraction(float)``).

Model
-----
All parts start at offset 0; the base stays at 0. Part ``Y`` at offset ``t`` relative to part
``X`` overlaps it (interiors meet) exactly when ``t`` lies in the open set
``O_XY = union of int(P - Q)`` over the convex pieces ``P`` of ``X`` and ``Q`` of ``Y`` (the
Minkowski differences). This is exact for unions: an open set covered by finitely many closed
pieces meets the interior of one of them. Contact is allowed: the free space of a pair is the
closed set ``R^2 \\ O_XY``. With base ``F`` and moving parts ``A`` (offset ``a``) and ``B``
(offset ``b``) the configuration space is ``R^4`` and its free space is
``{(a, b) : a not in O_FA, b not in O_FB, b - a not in O_AB}``. Motions are paths in the free
space (any dimension of contact, multi-step).

Cells of each plane
-------------------
The free region of each pair's plane is cut into relatively open convex cells by a slab
decomposition (:class:`FreeComplex`): the edges of all obstacle pieces are split at all their
mutual intersections; the pieces not inside ``O`` are the boundary; vertical lines through
every split point not inside ``O`` (isolated free points, such as a tight fit, among them)
cut the plane into slabs, and in each slab the boundary segments crossing it (which do not
cross each other there) bound trapezoids. The cells are the open trapezoids, the open segment
pieces, and on each vertical line the points and the open intervals between them. Each cell is
entirely free or entirely inside ``O`` (it meets no boundary point except as a whole), decided
at one rational sample point. Every cell is ``{x in X, y in Y(x)}`` with ``X`` an open interval
or a point and ``Y(x)`` an open interval or a point whose ends are affine in ``x``.

The configuration-space cells
-----------------------------
A cell of ``R^4`` is a triple ``(f1, f2, f3)`` of cells of the three planes (for ``a``, ``b``
and ``b - a``) whose set ``{a in f1, b in f2, b - a in f3}`` is nonempty: these triples
partition ``R^4`` into relatively open convex sets, free exactly when all three cells are free.
Since relatively open convex sets that meet have the closure of their intersection equal to
the intersection of their closures (Rockafellar, Thm 6.5, 6.7), ``(g1, g2, g3)`` lies in the
closure of ``(f1, f2, f3)`` exactly when every ``gi`` lies in the closure of ``fi``; so the
faces and cofaces of a triple are the nonempty triples of faces or of cofaces. A triple is
nonempty when a system of linear inequalities (some strict) is feasible: the ``y`` variables
are eliminated by interval arithmetic (``b_y - a_y`` ranges over ``Y2 - Y1``, which must meet
``Y3``), the two ``x`` variables by Fourier-Motzkin elimination, all exact. Breadth-first
search over free triples joined by the closure relation visits exactly the free cells of the
start's connected component (a union of a component's cells is closed, and so is the union of
the other free cells).

When a group comes apart
------------------------
The start component is unbounded exactly when it contains a configuration where the pairs
that still *interact* (relative offset inside the closed bounding box of that pair's ``O``)
leave the parts in two or more clusters: conversely, an unbounded component holds
configurations with ``|a|`` or ``|b|`` as large as one likes, where no connected interaction
graph fits. From such a configuration one cluster translates rigidly along a direction ``u``
that keeps each of its (at most two) non-interacting relative offsets outside its box (each
needs the sign of one coordinate of ``u``, and two such conditions always leave a nonzero
``u``), forever, without collision. So the search stops at the first free triple that is
unbounded (a nonzero recession direction, decided exactly) or has two of its three cells
outside their boxes; the same test on one plane decides a pair.

Complete disassembly
--------------------
For one moving part the verdict is ``disassemblable`` when its component is unbounded, else
``interlocked``. For two, let ``C`` be the start component in ``R^4`` and, for each pair, its
own start component in its plane (the pair alone). Along any motion of the three parts, the
relative offset of a pair moves within the pair's own component (the other part only adds
obstacles), so:

* ``C`` bounded: nothing separates: ``interlocked``. (``C`` is bounded for certain when two
  pairs have bounded components; then no search in ``R^4`` is needed.)
* ``C`` unbounded and every pair's component unbounded: any separation the planner finds
  leaves at most one pair together, at a relative offset in its own (unbounded) component,
  which then comes apart: ``disassemblable``.
* ``C`` unbounded, some pair's component bounded: that pair never separates, yet a group
  comes off: ``partial``.

This is the planner's recursion (search, separate, solve each group where it was left) with
the same meaning of "comes apart"; the answer does not depend on which separation is found.
The search in ``R^4`` is exhaustive, but it has a cell budget (``max_cells``): when it runs out
the verdict is ``None`` (undecided), never a guess.

Limits
------
Planar only, base plus at most two moving parts, no ``groups``. Cost grows fast with the
number of edges: meant for parts of a few convex pieces with small coordinates (a few hundred
cells per plane; building the planes costs most). On the drawn assemblies of
``tests/test_general_vs_oracle.py`` (coordinates up to 7, parts of up to 8 corners) it
decides about 40 assemblies a second, and no search in ``R^4`` visited more than about 250
cells. Float inputs are taken at their exact binary value.

Examples
--------
>>> sq = [(0, 0), (1, 0), (1, 1), (0, 1)]
>>> base = [[(0, -1), (3, -1), (3, 0), (0, 0)]]
>>> decide([base, [sq]]).verdict
'disassemblable'
>>> frame = [[(0, 0), (3, 0), (3, 1), (0, 1)], [(0, 2), (3, 2), (3, 3), (0, 3)],
...          [(0, 1), (1, 1), (1, 2), (0, 2)], [(2, 1), (3, 1), (3, 2), (2, 2)]]
>>> decide([frame, [[(1, 1), (2, 1), (2, 2), (1, 2)]]]).verdict
'interlocked'
"""

from __future__ import annotations

import itertools
import math
import numbers
from collections import deque
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

__all__ = [
    "Cell",
    "FreeComplex",
    "OracleResult",
    "assembly_pieces",
    "convex_hull",
    "decide",
    "decide_assembly",
    "merge_convex",
    "obstacle",
    "overlapping",
    "pair_escapes",
    "pair_plane",
    "triangulate",
    "triple_nonempty",
    "triple_unbounded",
]

Point = tuple[Fraction, Fraction]
Polygon = tuple[Point, ...]
Affine = tuple[Fraction, Fraction]
"""``(m, c)``: the function ``x -> m * x + c``."""
Lin = tuple[Fraction, Fraction, Fraction]
"""``(cu, cw, c0)``: the linear form ``cu * u + cw * w + c0`` of the two ``x`` variables."""
Constraint = tuple[Fraction, Fraction, Fraction, bool]
"""``(cu, cw, c0, strict)``: ``cu * u + cw * w + c0 < 0`` (strict) or ``<= 0``."""

ZERO = Fraction(0)
ONE = Fraction(1)
DEFAULT_MAX_CELLS = 200_000
"""Free configuration cells the search in ``R^4`` visits before it gives up."""


# --------------------------------------------------------------------------- plane geometry
def _q(v: Any) -> Fraction:
    """One coordinate, exactly."""
    if isinstance(v, Fraction):
        return v
    if isinstance(v, numbers.Integral):
        return Fraction(int(v))
    if isinstance(v, numbers.Rational):
        return Fraction(int(v.numerator), int(v.denominator))
    f = float(v)
    if not math.isfinite(f):
        raise ValueError(f"non-finite coordinate {v!r}")
    return Fraction(f)


def _pt(p: Sequence[Any]) -> Point:
    return (_q(p[0]), _q(p[1]))


def _cross(o: Point, a: Point, b: Point) -> Fraction:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def convex_hull(points: Sequence[Sequence[Any]]) -> Polygon:
    """The strictly convex counter-clockwise hull of points (collinear points dropped).

    >>> convex_hull([(0, 0), (2, 0), (1, 0), (2, 2), (0, 2), (1, 1)])
    ((Fraction(0, 1), Fraction(0, 1)), (Fraction(2, 1), Fraction(0, 1)), \
(Fraction(2, 1), Fraction(2, 1)), (Fraction(0, 1), Fraction(2, 1)))
    >>> convex_hull([(0, 0), (1, 1), (2, 2)])
    Traceback (most recent call last):
    ...
    ValueError: the points span no area
    """
    pts = sorted({_pt(p) for p in points})
    if len(pts) < 3:
        raise ValueError("the points span no area")

    def half(seq: list[Point]) -> list[Point]:
        out: list[Point] = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    hull = lower[:-1] + upper[:-1]
    if len(hull) < 3:
        raise ValueError("the points span no area")
    return tuple(hull)


def obstacle(p: Polygon, q: Polygon) -> Polygon:
    """``P - Q`` (Minkowski): its interior is the offsets ``t`` where ``Q + t`` overlaps ``P``."""
    return convex_hull([(x[0] - y[0], x[1] - y[1]) for x in p for y in q])


def _inside(pt: Point, poly: Polygon) -> bool:
    """``pt`` strictly inside the ccw convex polygon."""
    n = len(poly)
    return all(_cross(poly[i], poly[(i + 1) % n], pt) > 0 for i in range(n))


def triangulate(ring: Sequence[Sequence[Any]]) -> list[Polygon]:
    """Triangles (ccw) tiling a simple polygon, by ear clipping, exactly.

    >>> len(triangulate([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]))
    4
    """
    pts = [_pt(p) for p in ring]
    area2 = sum(
        (pts[i][0] * pts[(i + 1) % len(pts)][1] - pts[(i + 1) % len(pts)][0] * pts[i][1])
        for i in range(len(pts))
    )
    if area2 == 0:
        raise ValueError("the ring spans no area")
    if area2 < 0:
        pts.reverse()
    changed = True
    while changed:  # drop straight vertices (they change nothing)
        changed = False
        for i in range(len(pts)):
            if len(pts) > 3 and _cross(pts[i - 1], pts[i], pts[(i + 1) % len(pts)]) == 0:
                del pts[i]
                changed = True
                break
    out: list[Polygon] = []
    while len(pts) > 3:
        n = len(pts)
        for i in range(n):
            a, b, c = pts[i - 1], pts[i], pts[(i + 1) % n]
            if _cross(a, b, c) <= 0:
                continue
            tri = (a, b, c)
            if any(
                p not in tri and all(_cross(tri[k], tri[(k + 1) % 3], p) >= 0 for k in range(3))
                for p in pts
            ):
                continue
            out.append(tri)
            del pts[i]
            break
        else:
            raise ValueError("not a simple polygon")
    out.append(tuple(pts))
    return out


def _area2(poly: Polygon) -> Fraction:
    n = len(poly)
    return sum(
        (poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1] for i in range(n)),
        ZERO,
    )


def merge_convex(pieces: Sequence[Polygon]) -> list[Polygon]:
    """Fewer convex pieces with the same union: two pieces sharing an edge become one while
    their union is convex (its hull has their total area). Interiors stay disjoint when they
    were.

    >>> len(merge_convex(triangulate([(0, 0), (2, 0), (3, 1), (2, 2), (0, 2)])))
    1
    """
    out = [convex_hull(p) for p in pieces]
    merged = True
    while merged:
        merged = False
        for i in range(len(out)):
            edges = {(out[i][k], out[i][(k + 1) % len(out[i])]) for k in range(len(out[i]))}
            for j in range(i + 1, len(out)):
                q = out[j]
                if not any((q[(k + 1) % len(q)], q[k]) in edges for k in range(len(q))):
                    continue
                hull = convex_hull([*out[i], *q])
                if _area2(hull) == _area2(out[i]) + _area2(q):
                    out[i] = hull
                    del out[j]
                    merged = True
                    break
            if merged:
                break
    return out


def overlapping(parts: Sequence[Sequence[Sequence[Sequence[Any]]]]) -> list[tuple[int, int]]:
    """Pairs of parts (unions of convex polygons) whose interiors overlap where they are.

    >>> tri = lambda x: [[(x, 0), (x + 2, 0), (x, 2)]]
    >>> overlapping([tri(0), tri(1), tri(3)])  # the last touches the middle one at a corner
    [(0, 1)]
    """
    polys = [[convex_hull(p) for p in part] for part in parts]
    origin = (ZERO, ZERO)
    return [
        (i, j)
        for i in range(len(polys))
        for j in range(i + 1, len(polys))
        if any(_inside(origin, obstacle(p, q)) for p in polys[i] for q in polys[j])
    ]


def _meet(p: Point, q: Point, r: Point, s: Point) -> list[Point]:
    """Points of segment ``pq`` where it meets segment ``rs`` (a crossing, or where a collinear
    ``rs`` ends on ``pq``)."""
    d1 = (q[0] - p[0], q[1] - p[1])
    d2 = (s[0] - r[0], s[1] - r[1])
    rp = (r[0] - p[0], r[1] - p[1])
    den = d1[0] * d2[1] - d1[1] * d2[0]
    if den != 0:
        t = (rp[0] * d2[1] - rp[1] * d2[0]) / den
        v = (rp[0] * d1[1] - rp[1] * d1[0]) / den
        if 0 <= t <= 1 and 0 <= v <= 1:
            return [(p[0] + t * d1[0], p[1] + t * d1[1])]
        return []
    if d1[0] * rp[1] - d1[1] * rp[0] != 0:
        return []  # parallel, apart
    norm = d1[0] * d1[0] + d1[1] * d1[1]
    out = []
    for z in (r, s):
        t = ((z[0] - p[0]) * d1[0] + (z[1] - p[1]) * d1[1]) / norm
        if 0 <= t <= 1:
            out.append(z)
    return out


# --------------------------------------------------------------------------- cells of a plane
@dataclass(eq=False)
class Cell:
    """A relatively open convex cell ``{(x, y) : x in X, y in Y(x)}`` of a plane.

    ``X`` runs from ``xlo`` to ``xhi`` (``None``: infinite; a point when ``xlo == xhi``, both
    ends closed), ``Y(x)`` from ``ylo(x)`` to ``yhi(x)`` (affine ends ``(m, c)``, ``None``:
    infinite; a point when both are the same closed end). ``faces``: the other cells in its
    closure; ``cofaces``: the cells whose closure holds it; both only free ones once built.
    """

    dim: int
    xlo: Fraction | None
    xhi: Fraction | None
    x_closed: bool
    ylo: Affine | None
    yhi: Affine | None
    y_closed: bool
    sample: Point
    free: bool = False
    faces: list[int] = field(default_factory=list)
    cofaces: list[int] = field(default_factory=list)
    box: tuple[Fraction | None, Fraction | None, Fraction | None, Fraction | None] = (
        None,
        None,
        None,
        None,
    )
    """Bounding box of the closure: ``(xmin, xmax, ymin, ymax)``, ``None`` where infinite."""
    far: bool = False
    """No point of the cell lies in the closed bounding box of the obstacle."""

    @property
    def unbounded(self) -> bool:
        """The cell reaches infinity."""
        return None in (self.xlo, self.xhi, self.ylo, self.yhi)

    def contains(self, p: Point) -> bool:
        """Exact membership of a point."""
        x, y = p
        if self.x_closed:
            if x != self.xlo:
                return False
        elif (self.xlo is not None and x <= self.xlo) or (self.xhi is not None and x >= self.xhi):
            return False
        lo = None if self.ylo is None else self.ylo[0] * x + self.ylo[1]
        hi = None if self.yhi is None else self.yhi[0] * x + self.yhi[1]
        if self.y_closed:
            return y == lo
        return (lo is None or y > lo) and (hi is None or y < hi)

    def recession(self) -> Cell:
        """The recession cone of the closure, as a closed cell of directions."""
        if self.xlo is not None and self.xhi is not None:
            xlo, xhi = ZERO, ZERO
        else:
            xlo = ZERO if self.xlo is not None else None
            xhi = ZERO if self.xhi is not None else None
        lo = None if self.ylo is None else (self.ylo[0], ZERO)
        hi = None if self.yhi is None else (self.yhi[0], ZERO)
        return Cell(self.dim, xlo, xhi, True, lo, hi, True, (ZERO, ZERO))


class FreeComplex:
    """The slab decomposition of a plane cut by the boundary of ``O`` (the union of the open
    convex ``obstacles``), with the free cells and their closure relation.

    Parameters
    ----------
    obstacles : sequence of Polygon
        Convex ccw polygons; ``O`` is the union of their interiors.
    """

    def __init__(self, obstacles: Sequence[Polygon]):
        self.obstacles = list(obstacles)
        self._tests = []  # per obstacle: its box and its edges as a * x + b * y > c
        for ob in self.obstacles:
            rows = []
            for i in range(len(ob)):
                (x0, y0), (x1, y1) = ob[i], ob[(i + 1) % len(ob)]
                rows.append((y0 - y1, x1 - x0, (y0 - y1) * x0 + (x1 - x0) * y0))
            xs, ys = [v[0] for v in ob], [v[1] for v in ob]
            self._tests.append((min(xs), max(xs), min(ys), max(ys), rows))
        xs_all = [v[0] for p in self.obstacles for v in p]
        ys_all = [v[1] for p in self.obstacles for v in p]
        self.bbox = (min(xs_all), max(xs_all), min(ys_all), max(ys_all))
        kept, vertices = self._boundary()
        self.cells: list[Cell] = []
        self._build(kept, vertices)

    def blocked(self, p: Point) -> bool:
        """``p`` inside ``O`` (an overlap)."""
        x, y = p
        for x0, x1, y0, y1, rows in self._tests:
            if x0 < x < x1 and y0 < y < y1 and all(a * x + b * y > c for a, b, c in rows):
                return True
        return False

    def _boundary(self) -> tuple[set[tuple[Point, Point]], set[Point]]:
        """The boundary segments of ``O`` (split so that they meet only at their ends, each
        from its lexicographically smaller end) and the split points not inside ``O``."""
        edges: set[tuple[Point, Point]] = set()
        for p in self.obstacles:
            for i in range(len(p)):
                a, b = p[i], p[(i + 1) % len(p)]
                edges.add((a, b) if a < b else (b, a))
        edge_list = sorted(edges)
        boxes = [
            (min(a[0], b[0]), max(a[0], b[0]), min(a[1], b[1]), max(a[1], b[1]))
            for a, b in edge_list
        ]
        kept: set[tuple[Point, Point]] = set()
        vertices: set[Point] = set()
        for n, e in enumerate(edge_list):
            p, q = e
            pts = {p, q}
            ex0, ex1, ey0, ey1 = boxes[n]
            for m, f in enumerate(edge_list):
                fx0, fx1, fy0, fy1 = boxes[m]
                if m != n and fx0 <= ex1 and ex0 <= fx1 and fy0 <= ey1 and ey0 <= fy1:
                    pts.update(_meet(p, q, f[0], f[1]))
            d = (q[0] - p[0], q[1] - p[1])
            order = sorted(pts, key=lambda z: (z[0] - p[0]) * d[0] + (z[1] - p[1]) * d[1])
            for z in order:
                if not self.blocked(z):
                    vertices.add(z)
            for z0, z1 in itertools.pairwise(order):
                mid = ((z0[0] + z1[0]) / 2, (z0[1] + z1[1]) / 2)
                if not self.blocked(mid):
                    kept.add((z0, z1) if z0 < z1 else (z1, z0))
        return kept, vertices

    def _add(self, cell: Cell) -> int:
        self.cells.append(cell)
        return len(self.cells) - 1

    def _build(self, kept: set[tuple[Point, Point]], vertices: set[Point]) -> None:
        xs = sorted({v[0] for v in vertices} | {z[0] for s in kept for z in s})
        slanted = []  # (x1, x2, m, c)
        for a, b in sorted(kept):
            if a[0] != b[0]:
                m = (b[1] - a[1]) / (b[0] - a[0])
                slanted.append((a[0], b[0], m, a[1] - m * a[0]))
        on_line: dict[Fraction, set[Fraction]] = {x: set() for x in xs}
        for v in vertices:
            on_line[v[0]].add(v[1])
        for a, b in kept:
            for z in (a, b):
                on_line[z[0]].add(z[1])
        for x1, x2, m, c in slanted:
            for x in xs:
                if x1 <= x <= x2:
                    on_line[x].add(m * x + c)
        # vertical lines: points and open intervals, indexed by (line, y) and (line, k)
        line_points: list[dict[Fraction, int]] = []
        line_gaps: list[list[int]] = []  # gap k lies below point k (k = len: above all)
        line_ys: list[list[Fraction]] = []
        for x in xs:
            ys = sorted(on_line[x])
            line_ys.append(ys)
            pts = {}
            gaps = []
            for k in range(len(ys) + 1):
                lo = ys[k - 1] if k > 0 else None
                hi = ys[k] if k < len(ys) else None
                ylo = None if lo is None else (ZERO, lo)
                yhi = None if hi is None else (ZERO, hi)
                if lo is not None and hi is not None:
                    sy = (lo + hi) / 2
                elif lo is not None:
                    sy = lo + 1
                elif hi is not None:
                    sy = hi - 1
                else:
                    sy = ZERO
                gaps.append(self._add(Cell(1, x, x, True, ylo, yhi, False, (x, sy))))
            for k, y in enumerate(ys):
                idx = self._add(Cell(0, x, x, True, (ZERO, y), (ZERO, y), True, (x, y)))
                pts[y] = idx
                c = self.cells[idx]
                c.faces = []
                self.cells[gaps[k]].faces.append(idx)
                self.cells[gaps[k + 1]].faces.append(idx)
            line_points.append(pts)
            line_gaps.append(gaps)

        def between(i: int, lo: Fraction | None, hi: Fraction | None) -> list[int]:
            """Cells of line ``i`` within ``[lo, hi]`` (``None``: unbounded)."""
            ys = line_ys[i]
            out = []
            for k in range(len(ys) + 1):
                glo = ys[k - 1] if k > 0 else None
                ghi = ys[k] if k < len(ys) else None
                if (lo is None or (glo is not None and glo >= lo)) and (
                    hi is None or (ghi is not None and ghi <= hi)
                ):
                    out.append(line_gaps[i][k])
            out += [
                idx
                for y, idx in line_points[i].items()
                if (lo is None or y >= lo) and (hi is None or y <= hi)
            ]
            return out

        n = len(xs)
        for s in range(n + 1):
            xl = xs[s - 1] if s > 0 else None
            xr = xs[s] if s < n else None
            if xl is not None and xr is not None:
                xm = (xl + xr) / 2
                across = [t for t in slanted if t[0] <= xl and t[1] >= xr]
                across.sort(key=lambda t: t[2] * xm + t[3])
            else:
                xm = xl + 1 if xl is not None else (xr - 1 if xr is not None else ZERO)
                across = []
            pieces = []
            for t in across:
                aff = (t[2], t[3])
                idx = self._add(Cell(1, xl, xr, False, aff, aff, True, (xm, t[2] * xm + t[3])))
                assert xl is not None and xr is not None
                self.cells[idx].faces = [
                    line_points[s - 1][t[2] * xl + t[3]],
                    line_points[s][t[2] * xr + t[3]],
                ]
                pieces.append(idx)
            for k in range(len(across) + 1):
                lo = across[k - 1] if k > 0 else None
                hi = across[k] if k < len(across) else None
                ylo = None if lo is None else (lo[2], lo[3])
                yhi = None if hi is None else (hi[2], hi[3])
                ly = None if ylo is None else ylo[0] * xm + ylo[1]
                hy = None if yhi is None else yhi[0] * xm + yhi[1]
                if ly is not None and hy is not None:
                    sy = (ly + hy) / 2
                elif ly is not None:
                    sy = ly + 1
                elif hy is not None:
                    sy = hy - 1
                else:
                    sy = ZERO
                idx = self._add(Cell(2, xl, xr, False, ylo, yhi, False, (xm, sy)))
                faces = []
                if k > 0:
                    faces.append(pieces[k - 1])
                if k < len(across):
                    faces.append(pieces[k])
                for i, x in ((s - 1, xl), (s, xr)):
                    if x is None:
                        continue
                    faces += between(
                        i,
                        None if ylo is None else ylo[0] * x + ylo[1],
                        None if yhi is None else yhi[0] * x + yhi[1],
                    )
                self.cells[idx].faces = faces
        for c in self.cells:
            c.free = not self.blocked(c.sample)
        for idx, c in enumerate(self.cells):
            c.faces = [f for f in c.faces if self.cells[f].free] if c.free else []
            for f in c.faces:
                self.cells[f].cofaces.append(idx)
        bx0, bx1, by0, by1 = self.bbox
        for c in self.cells:
            c.box = _closure_box(c)
            ymin, ymax = c.box[2], c.box[3]
            if c.x_closed:
                x_out = c.xlo is not None and (c.xlo < bx0 or c.xlo > bx1)
            else:
                x_out = (c.xhi is not None and c.xhi <= bx0) or (c.xlo is not None and c.xlo >= bx1)
            y_out = (ymax is not None and ymax < by0) or (ymin is not None and ymin > by1)
            c.far = x_out or y_out

    def locate(self, p: Sequence[Any]) -> int:
        """The cell holding the point ``p``."""
        q = _pt(p)
        for idx, c in enumerate(self.cells):
            if c.contains(q):
                return idx
        raise AssertionError(f"no cell holds {q}")  # pragma: no cover - the cells tile

    def component_escapes(self, start: Sequence[Any] = (0, 0)) -> bool:
        """The start's free component is unbounded (the pair comes apart)."""
        first = self.locate(start)
        if not self.cells[first].free:
            raise ValueError("the start overlaps an obstacle")
        seen = {first}
        queue = deque([first])
        while queue:
            idx = queue.popleft()
            c = self.cells[idx]
            if c.unbounded or c.far:
                return True
            for n in c.faces + c.cofaces:
                if n not in seen:
                    seen.add(n)
                    queue.append(n)
        return False


def _closure_box(
    c: Cell,
) -> tuple[Fraction | None, Fraction | None, Fraction | None, Fraction | None]:
    if c.xlo is None or c.xhi is None:
        return (c.xlo, c.xhi, None, None)  # an outer slab has no segments: y unbounded
    ends = (c.xlo, c.xhi)
    ymin = None if c.ylo is None else min(c.ylo[0] * x + c.ylo[1] for x in ends)
    ymax = None if c.yhi is None else max(c.yhi[0] * x + c.yhi[1] for x in ends)
    return (c.xlo, c.xhi, ymin, ymax)


# --------------------------------------------------------------------------- triples in R^4
_ROLE: dict[int, tuple[Fraction, Fraction]] = {0: (ONE, ZERO), 1: (ZERO, ONE), 2: (-ONE, ONE)}
"""The ``x`` of each plane as a linear form of ``(u, w) = (a_x, b_x)``: ``a``, ``b``, ``b - a``."""


def _form(aff: Affine, role: int) -> Lin:
    m, c = aff
    cu, cw = _ROLE[role]
    return (m * cu, m * cw, c)


def _le(a: Lin | None, b: Lin | None, strict: bool, out: list[Constraint]) -> bool:
    """Add ``a < b`` (or ``<=``); ``None`` ends are infinite (always true). False when the
    constraint is a violated constant."""
    if a is None or b is None:
        return True
    con = (a[0] - b[0], a[1] - b[1], a[2] - b[2], strict)
    if con[0] == 0 and con[1] == 0:
        return con[2] < 0 if strict else con[2] <= 0
    out.append(con)
    return True


def _sub(a: Lin | None, b: Lin | None) -> Lin | None:
    if a is None or b is None:
        return None
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _system(cells: Sequence[Cell], closed: bool) -> list[Constraint] | None:
    """The constraints on ``(u, w)`` for the triple's set to have a point over them; ``None``
    when a constant one already fails. ``closed``: the cells' closures."""
    out: list[Constraint] = []
    for role, c in enumerate(cells):
        cu, cw = _ROLE[role]
        x = (cu, cw, ZERO)
        strict = not (closed or c.x_closed)
        lo = None if c.xlo is None else (ZERO, ZERO, c.xlo)
        hi = None if c.xhi is None else (ZERO, ZERO, c.xhi)
        if not (_le(lo, x, strict, out) and _le(x, hi, strict, out)):
            return None
    ends = []
    for role, c in enumerate(cells):
        lo = None if c.ylo is None else _form(c.ylo, role)
        hi = None if c.yhi is None else _form(c.yhi, role)
        ends.append((lo, hi, closed or c.y_closed))
    (l1, h1, c1), (l2, h2, c2), (l3, h3, c3) = ends
    for lo, hi, cl in ends:  # each fibre nonempty
        if not _le(lo, hi, not cl, out):
            return None
    jl, jh, jc = _sub(l2, h1), _sub(h2, l1), c1 and c2  # b_y - a_y ranges over [jl, jh]
    if not (_le(jl, h3, not (jc and c3), out) and _le(l3, jh, not (jc and c3), out)):
        return None
    return out


def _feasible(cons: list[Constraint]) -> bool:
    """Fourier-Motzkin elimination of ``w`` then ``u``, exactly."""
    for k in (1, 0):
        pos, neg, rest = [], [], []
        for c in cons:
            (pos if c[k] > 0 else neg if c[k] < 0 else rest).append(c)
        new: set[Constraint] = set(rest)
        for p in pos:
            sp = 1 / p[k]
            for n in neg:
                sn = -1 / n[k]
                new.add(
                    (
                        p[0] * sp + n[0] * sn,
                        p[1] * sp + n[1] * sn,
                        p[2] * sp + n[2] * sn,
                        p[3] or n[3],
                    )
                )
        cons = []
        for c in new:
            if c[0] == 0 and c[1] == 0:
                if not (c[2] < 0 if c[3] else c[2] <= 0):
                    return False
            else:
                cons.append(c)
    return True


def triple_nonempty(cells: Sequence[Cell]) -> bool:
    """``{(a, b) : a in f1, b in f2, b - a in f3}`` is nonempty, exactly."""
    cons = _system(cells, closed=False)
    return cons is not None and _feasible(cons)


def triple_unbounded(cells: Sequence[Cell]) -> bool:
    """The (nonempty) triple's set is unbounded: its closure has a nonzero recession
    direction ``(da, db)`` with ``da`` in the first cell's cone, ``db`` in the second's and
    ``db - da`` in the third's."""
    cones = [c.recession() for c in cells]
    cons = _system(cones, closed=True)
    if cons is None:
        return False
    for k in (0, 1):  # a nonzero x component: scale it to +-1 or beyond
        for sign in (ONE, -ONE):
            extra = [ZERO, ZERO, ONE, False]
            extra[k] = -sign
            if _feasible([*cons, (extra[0], extra[1], extra[2], False)]):
                return True
    # x components zero: each y direction lies in a closed cone [lo, hi] at x = 0
    ranges = [(None if c.ylo is None else ZERO, None if c.yhi is None else ZERO) for c in cones]

    def within(v: Fraction, r: tuple[Fraction | None, Fraction | None]) -> bool:
        return (r[0] is None or v >= r[0]) and (r[1] is None or v <= r[1])

    for da, db in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1)):
        if all(within(Fraction(v), r) for v, r in zip((da, db, db - da), ranges, strict=True)):
            return True
    return False


def _boxes_meet(cells: Sequence[Cell]) -> bool:
    """Necessary for a nonempty triple: the third closure box meets the second minus the
    first."""
    b1, b2, b3 = (c.box for c in cells)
    for k in (0, 2):  # x, then y
        lo = None if b2[k] is None or b1[k + 1] is None else b2[k] - b1[k + 1]
        hi = None if b2[k + 1] is None or b1[k] is None else b2[k + 1] - b1[k]
        if lo is not None and b3[k + 1] is not None and lo > b3[k + 1]:
            return False
        if hi is not None and b3[k] is not None and hi < b3[k]:
            return False
    return True


@dataclass
class _Search:
    """Breadth-first search over free triples from the start (see the module docstring)."""

    planes: tuple[FreeComplex, FreeComplex, FreeComplex]
    max_cells: int
    visited: int = 0
    _nonempty: dict[tuple[int, int, int], bool] = field(default_factory=dict)

    def cells(self, t: tuple[int, int, int]) -> tuple[Cell, Cell, Cell]:
        return (
            self.planes[0].cells[t[0]],
            self.planes[1].cells[t[1]],
            self.planes[2].cells[t[2]],
        )

    def goal(self, t: tuple[int, int, int]) -> bool:
        cs = self.cells(t)
        if sum(c.far for c in cs) >= 2:
            return True
        return any(c.unbounded for c in cs) and triple_unbounded(cs)

    def neighbours(self, t: tuple[int, int, int]) -> Iterator[tuple[int, int, int]]:
        cs = self.cells(t)
        for attr in ("faces", "cofaces"):
            options = [[t[i], *getattr(cs[i], attr)] for i in range(3)]
            for g1 in options[0]:
                c1 = self.planes[0].cells[g1]
                for g2 in options[1]:
                    c2 = self.planes[1].cells[g2]
                    for g3 in options[2]:
                        key = (g1, g2, g3)
                        if key == t:
                            continue
                        known = self._nonempty.get(key)
                        if known is None:
                            trio = (c1, c2, self.planes[2].cells[g3])
                            known = _boxes_meet(trio) and triple_nonempty(trio)
                            self._nonempty[key] = known
                        if known:
                            yield key

    def escapes(self, start: tuple[int, int, int]) -> bool | None:
        """The start component is unbounded; ``None`` when ``max_cells`` ran out."""
        seen = {start}
        queue = deque([start])
        self.visited = 1
        if self.goal(start):
            return True
        while queue:
            t = queue.popleft()
            for n in self.neighbours(t):
                if n in seen:
                    continue
                seen.add(n)
                self.visited += 1
                if self.goal(n):
                    return True
                if self.visited >= self.max_cells:
                    return None
                queue.append(n)
        return False


# --------------------------------------------------------------------------- verdicts
@dataclass(frozen=True)
class OracleResult:
    """What the oracle decided.

    Attributes
    ----------
    verdict : str or None
        ``"disassemblable"``, ``"partial"`` or ``"interlocked"``; ``None`` when the search in
        ``R^4`` ran out of cells (undecided).
    pairs : dict
        For every pair of part indices ``(i, j)``: its own start component is unbounded.
    separates : bool or None
        The start component of all the parts together is unbounded.
    cells : int
        Free configuration cells visited in ``R^4`` (0 when no such search ran).
    """

    verdict: str | None
    pairs: dict[tuple[int, int], bool]
    separates: bool | None
    cells: int = 0


def _pieces(part: Sequence[Sequence[Sequence[Any]]]) -> list[Polygon]:
    return merge_convex([convex_hull(p) for p in part])


def pair_plane(x: Sequence[Polygon], y: Sequence[Polygon]) -> FreeComplex:
    """The plane of ``y``'s offset relative to ``x`` (obstacles ``P - Q``)."""
    return FreeComplex(sorted({obstacle(p, q) for p in x for q in y}))


def pair_escapes(
    x: Sequence[Sequence[Sequence[Any]]], y: Sequence[Sequence[Sequence[Any]]]
) -> bool:
    """Two parts alone, from where they are: they come apart by translations.

    >>> pair_escapes([[(0, 0), (2, 0), (2, 1), (0, 1)]], [[(0, 1), (1, 1), (1, 2)]])
    True
    """
    return pair_plane(_pieces(x), _pieces(y)).component_escapes()


def decide(
    parts: Sequence[Sequence[Sequence[Sequence[Any]]]], *, max_cells: int = DEFAULT_MAX_CELLS
) -> OracleResult:
    """The verdict of complete translational disassembly of 1 to 3 parts.

    Parameters
    ----------
    parts : sequence of parts
        Each a sequence of convex polygons (point sequences; every piece is taken as the
        convex hull of its points); the first part is the base. Interiors must not overlap.
    max_cells : int
        Free configuration cells the search in ``R^4`` may visit (3 parts only).

    Returns
    -------
    OracleResult

    Raises
    ------
    ValueError
        More than 3 parts, a piece without area, or parts that overlap where they are.
    """
    if not 1 <= len(parts) <= 3:
        raise ValueError("the oracle takes 1 to 3 parts")
    polys = [_pieces(p) for p in parts]
    if overlapping(polys):
        raise ValueError(f"parts overlap where they are: {overlapping(polys)}")
    if len(polys) == 1:
        return OracleResult("disassemblable", {}, True)
    planes = {
        (i, j): pair_plane(polys[i], polys[j])
        for i in range(len(polys))
        for j in range(i + 1, len(polys))
    }
    pairs = {k: v.component_escapes() for k, v in planes.items()}
    if len(polys) == 2:
        ok = pairs[(0, 1)]
        return OracleResult("disassemblable" if ok else "interlocked", pairs, ok)
    if sum(not v for v in pairs.values()) >= 2:
        return OracleResult("interlocked", pairs, False)
    search = _Search((planes[(0, 1)], planes[(0, 2)], planes[(1, 2)]), max_cells)
    start = tuple(planes[k].locate((0, 0)) for k in ((0, 1), (0, 2), (1, 2)))
    found = search.escapes((start[0], start[1], start[2]))
    if found is None:
        verdict = None
    elif not found:
        verdict = "interlocked"
    else:
        verdict = "disassemblable" if all(pairs.values()) else "partial"
    return OracleResult(verdict, pairs, found, search.visited)


def assembly_pieces(assembly: Any) -> list[list[Polygon]]:
    """The convex pieces of a planar :class:`assemblyplan.problem.Assembly`'s parts, base first,
    taken exactly from their float coordinates."""
    order = [assembly.base] + [n for n in assembly.names if n != assembly.base]
    return [
        [convex_hull([tuple(v) for v in piece.tolist()]) for piece in assembly.part(n).pieces]
        for n in order
    ]


def decide_assembly(assembly: Any, *, max_cells: int = DEFAULT_MAX_CELLS) -> OracleResult:
    """:func:`decide` on an assembly's own convex pieces (base first)."""
    if assembly.dimension != 2:
        raise ValueError("the oracle is planar")
    return decide(assembly_pieces(assembly), max_cells=max_cells)
