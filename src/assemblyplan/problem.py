"""Parts and assemblies: validated, immutable values (the assembly files of ``docs/formats.md``).

A :class:`Part` is a union of convex pieces (``(m, D)`` vertex arrays; in the plane ccw convex
polygons, in space the corners of convex polytopes) and, for planar parts, the polygons it was
given as (used by the verifier and the pictures). :func:`planar_part` builds a planar part from
a polygon with holes, :func:`spatial_part` a spatial one from convex pieces (point sets whose
hulls are the pieces) or axis-aligned boxes. An :class:`Assembly` is the parts in their initial
placement, the base held fixed, and the groups of parts that may stay together.
:func:`make_assembly` validates: unique names, one dimension, an existing base and group
members, and no two parts whose interiors overlap (touching parts are legal; overlapping ones
are reported by pair and overlap area in 2D, overlap volume in 3D). Overlaps are decided per
pair of parts, relative to that pair (its diameters, its own frame), never to the whole
assembly, so far-away parts, translation and scale change nothing (``docs/formats.md``).

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> a = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                              planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> a.names, a.base, a.dimension
(('A', 'B'), 'A', 2)
>>> make_assembly("bad", 2, [planar_part("A", [[0, 0], [2, 0], [2, 2], [0, 2]]),
...                          planar_part("B", [[1, 1], [3, 1], [3, 3], [1, 3]])])
Traceback (most recent call last):
...
assemblyplan.errors.InputError: bad: parts overlap ... A and B (area 1) 1 deep;...

In space, boxes touching face to face are legal, overlapping ones are reported by volume:

>>> from assemblyplan.problem import spatial_part
>>> a = make_assembly("cubes", 3, [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]),
...                                spatial_part("B", boxes=[[1, 0, 0, 2, 1, 1]])])
>>> a.dimension, len(a.part("A").pieces[0]), a.part("A").polygons
(3, 8, ())
>>> make_assembly("bad", 3, [spatial_part("A", boxes=[[0, 0, 0, 2, 2, 2]]),
...                          spatial_part("B", boxes=[[1, 1, 1, 3, 3, 3]])])
Traceback (most recent call last):
...
assemblyplan.errors.InputError: bad: parts overlap ... A and B (volume 1) 1 deep;...

An overlap parameter (paper §6) allows a pair to interpenetrate by a given depth:

>>> from assemblyplan.overlap import Overlap
>>> a = make_assembly("press fit", 3, [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]),
...                                    spatial_part("B", boxes=[[0.99, 0, 0, 2, 1, 1]])],
...                   overlap=Overlap(0.02))
>>> a.overlap.eps("A", "B")
0.02
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.errors import InputError
from assemblyplan.geometry.decompose import convex_pieces
from assemblyplan.geometry.gauss_map import GaussMap, gauss_map, minkowski_halfspaces
from assemblyplan.geometry.obstacles import as_box, obstacle_halfspaces
from assemblyplan.geometry.polygon import PolygonWithHoles, make_polygon
from assemblyplan.geometry.polytope import (
    box_polytope,
    intersection_volume,
    make_polytope,
    polytope_corners,
)
from assemblyplan.overlap import NO_OVERLAP, Overlap
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["Assembly", "Part", "Surface", "make_assembly", "planar_part", "spatial_part"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False, repr=False)
class Surface:
    """A closed, outward-oriented triangle surface in a part's frame (a mesh part's boundary).

    Attributes
    ----------
    vertices : (n, 3) float array
        Read-only.
    faces : (m, 3) int array
        Vertex indices, counter-clockwise seen from outside (read-only).
    owners : tuple of str
        Per triangle, the part it belongs to when a part holds several parts as one; empty for
        a part of its own.

    Examples
    --------
    >>> tet = Surface.of([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
    ...                  [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> tet.triangles.shape, tet.vertices.flags.writeable
    ((4, 3, 3), False)
    """

    vertices: FloatArray
    faces: NDArray[np.intp]
    owners: tuple[str, ...] = ()

    def __repr__(self) -> str:
        """``Surface(4 vertices, 4 triangles)``: counts, not arrays."""
        v, f = len(self.vertices), len(self.faces)
        return f"Surface({_count(v, 'vertex', 'vertices')}, {_count(f, 'triangle')})"

    @staticmethod
    def of(vertices: Any, faces: Any, owners: Sequence[str] = ()) -> Surface:
        """A surface from array-likes (copied, read-only)."""
        v = np.array(vertices, dtype=np.float64).reshape(-1, 3)
        f = np.array(faces, dtype=np.intp).reshape(-1, 3)
        v.setflags(write=False)
        f.setflags(write=False)
        return Surface(v, f, tuple(owners))

    @property
    def triangles(self) -> FloatArray:
        """``(m, 3, 3)``: the corners of every triangle."""
        return self.vertices[self.faces]

    def owner(self, triangle: int, default: str) -> str:
        """The part triangle ``triangle`` came from (``default`` unless parts were held as one)."""
        return self.owners[triangle] if self.owners else default


@dataclass(frozen=True, eq=False, repr=False)
class Part:
    """A rigid part: a union of convex pieces.

    Attributes
    ----------
    name : str
    dimension : int
        2 or 3.
    pieces : tuple of (m, D) float arrays
        Convex pieces (read-only). In 2D each is a ccw convex polygon without repeated vertices.
    polygons : tuple of PolygonWithHoles
        The planar outline the part was given as (empty in 3D).
    owners : tuple of str
        Per piece, the part it belongs to when this part holds several parts as one
        (:meth:`Assembly.held_still`; their pairwise overlap allowances stay theirs); empty
        for a part of its own.
    surface : Surface or None
        The closed triangle surface the part was read from (a mesh part), kept beside its
        pieces so that checks need not trust the decomposition; ``None`` otherwise.

    Examples
    --------
    >>> planar_part("block", [[1, 1], [2, 1], [2, 2], [1, 2]])
    Part('block', 2D, 1 piece, bounds (1, 1)-(2, 2))
    >>> spatial_part("peg", boxes=[[1, 1, 0, 2, 2, 3], [0, 0, 3, 3, 3, 4]])
    Part('peg', 3D, 2 pieces, bounds (0, 0, 0)-(3, 3, 4))
    """

    name: str
    dimension: int
    pieces: tuple[FloatArray, ...]
    polygons: tuple[PolygonWithHoles, ...] = ()
    owners: tuple[str, ...] = ()
    surface: Surface | None = None

    def __repr__(self) -> str:
        """The name, the dimension, the pieces counted and the bounding box."""
        out = f"Part({self.name!r}, {self.dimension}D, {_count(len(self.pieces), 'piece')}"
        if self.surface is not None:
            out += f", mesh of {_count(len(self.surface.faces), 'triangle')}"
        if self.owners:
            out += f", holding {', '.join(dict.fromkeys(self.owners))}"
        if not self.pieces:
            return out + ")"
        lo, hi = (_point(c) for c in self.bounds)
        return f"{out}, bounds {lo}-{hi})"

    def owner(self, piece: int) -> str:
        """The part piece ``piece`` came from (this part, unless parts were held as one)."""
        return self.owners[piece] if self.owners else self.name

    @functools.cached_property
    def bounds(self) -> FloatArray:
        """``(2, D)`` array: lower and upper corner of the bounding box (read-only, computed
        once: every subassembly's compilation asks again)."""
        pts = np.vstack(self.pieces)
        out = np.array([pts.min(axis=0), pts.max(axis=0)])
        out.setflags(write=False)
        return out

    @functools.cached_property
    def boxes(self) -> tuple[tuple[FloatArray, FloatArray] | None, ...]:
        """Per piece its ``(lo, hi)`` corners when it is an axis-aligned box, else ``None``
        (computed once: every subassembly's compilation asks again)."""
        return tuple(as_box(p) for p in self.pieces)

    @functools.cached_property
    def centre(self) -> FloatArray:
        """The centre of the bounding box: the frame of :meth:`gauss` and :meth:`facets`."""
        b = self.bounds
        out = (b[0] + b[1]) / 2
        out.setflags(write=False)
        return out

    @functools.cached_property
    def _memo(self) -> dict[Any, Any]:
        return {}

    def gauss(self, piece: int, tol: Tolerance = DEFAULT_TOLERANCE) -> GaussMap:
        """The Gauss map of a 3D piece about :attr:`centre` (made once)."""
        key = ("gauss", piece, tol)
        g = self._memo.get(key)
        if g is None:
            g = self._memo[key] = gauss_map(self.pieces[piece] - self.centre, tol=tol)
        return g

    def normals(self, piece: int) -> FloatArray:
        """Outer unit normals of a 3D piece's hull (made once; facets split into triangles
        give repeated normals: enough for separating-axis tests, not a facet list)."""
        key = ("normals", piece)
        n = self._memo.get(key)
        if n is None:
            from scipy.spatial import ConvexHull

            pts = self.pieces[piece]
            n = ConvexHull(pts - pts.mean(axis=0)).equations[:, :3]
            n = np.unique(n, axis=0)  # triangles of one facet with equal normals, once
            n.setflags(write=False)
            self._memo[key] = n
        return n

    def facets(
        self, piece: int, other: Part, other_piece: int, tol: Tolerance = DEFAULT_TOLERANCE
    ) -> tuple[FloatArray, FloatArray]:
        """``(N, c)``: the facets of the obstacle ``B (+) (-A)`` of 3D piece ``A`` of this part
        and ``B`` of ``other``, each about its part's :attr:`centre`
        (:func:`~assemblyplan.geometry.gauss_map.minkowski_halfspaces`, made once: every
        subassembly's compilation asks again). In place the obstacle is
        ``N y <= c + N (other.centre - self.centre)``."""
        key = ("facets", piece, other, other_piece, tol)
        f = self._memo.get(key)
        if f is None:
            g = other.gauss(other_piece, tol)
            f = self._memo[key] = minkowski_halfspaces(g, self.gauss(piece, tol).negated(), tol=tol)
        return f


_SHOWN = 8  # part names an assembly's repr lists


def _count(n: int, word: str, words: str | None = None) -> str:
    """``1 piece``, ``2 pieces``."""
    return f"{n} {word if n == 1 else (words or word + 's')}"


def _point(coords: Any) -> str:
    """``(1, 2.5)``: a corner, in short form."""
    return "(" + ", ".join(f"{float(x):g}" for x in coords) + ")"


def _held_surface(parts: Sequence[Part]) -> Surface | None:
    """The surfaces of parts held as one, each triangle owned by its part (``None`` unless
    every part has one)."""
    if not parts or any(p.surface is None for p in parts):
        return None
    surfaces = [p.surface for p in parts if p.surface is not None]
    starts = np.cumsum([0] + [len(s.vertices) for s in surfaces])
    owners = [
        s.owner(t, p.name)
        for p, s in zip(parts, surfaces, strict=True)
        for t in range(len(s.faces))
    ]
    return Surface.of(
        np.vstack([s.vertices for s in surfaces]),
        np.vstack([s.faces + k for s, k in zip(surfaces, starts[:-1], strict=True)]),
        owners,
    )


@dataclass(frozen=True, eq=False, repr=False)
class Assembly:
    """Parts in their initial placement (offsets 0), with the base held fixed.

    Attributes
    ----------
    name : str
    dimension : int
    parts : tuple of Part
    base : str
        The part held fixed (the first part unless the input names one).
    groups : tuple of tuple of str
        Sets of parts that may stay together (complete disassembly need not separate them).
    source : str
        Where the assembly came from (a file path, or "" when built in code).
    overlap : Overlap
        The interpenetration allowed per pair of parts (paper §6; none by default).

    Examples
    --------
    >>> frame = planar_part("frame", [[0, 0], [3, 0], [3, 1], [0, 1]])
    >>> block = planar_part("block", [[1, 1], [2, 1], [2, 2], [1, 2]])
    >>> make_assembly("maze", 2, [frame, block])
    Assembly('maze', 2D, 2 parts: frame (base), block)
    """

    name: str
    dimension: int
    parts: tuple[Part, ...]
    base: str
    groups: tuple[tuple[str, ...], ...] = ()
    source: str = ""
    _index: dict[str, int] = field(default_factory=dict, repr=False)
    overlap: Overlap = NO_OVERLAP

    def __repr__(self) -> str:
        """The name, the dimension and the parts (the first few, the base marked)."""
        shown = [f"{n} (base)" if n == self.base else n for n in self.names[:_SHOWN]]
        if len(self.parts) > _SHOWN:
            shown.append(f"... {len(self.parts) - _SHOWN} more")
        out = f"Assembly({self.name!r}, {self.dimension}D, {_count(len(self.parts), 'part')}"
        if shown:
            out += ": " + ", ".join(shown)
        if self.groups:
            out += f"; {_count(len(self.groups), 'group')} that may stay together"
        if self.overlap.nonzero:
            out += "; overlap allowed"
        return out + ")"

    def eps(self, i: int, a: int, j: int, b: int) -> float:
        """The depth piece ``a`` of part ``i`` may enter piece ``b`` of part ``j`` by (file
        units, :class:`~assemblyplan.overlap.Overlap`)."""
        return self.overlap.eps(self.parts[i].owner(a), self.parts[j].owner(b))

    @property
    def names(self) -> tuple[str, ...]:
        """Part names in input order."""
        return tuple(p.name for p in self.parts)

    def index(self, name: str) -> int:
        """Position of the part called ``name``."""
        return self._index[name]

    def part(self, name: str) -> Part:
        """The part called ``name``."""
        return self.parts[self._index[name]]

    def held_still(self, held: Sequence[str], names: Sequence[str], name: str) -> Assembly:
        """The parts ``names`` with the parts ``held`` as one part ``name`` (their pieces), the
        fixed base: the others move among them as if they were one rigid frame.

        Examples
        --------
        >>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABC")]
        >>> asm = make_assembly("row", 3, row).held_still(["A", "C"], ["B"], "A+C")
        >>> asm.names, asm.base, len(asm.part("A+C").pieces)
        (('A+C', 'B'), 'A+C', 2)
        """
        fixed = Part(
            name,
            self.dimension,
            tuple(pc for n in held for pc in self.part(n).pieces),
            tuple(pg for n in held for pg in self.part(n).polygons),
            tuple(self.part(n).owner(k) for n in held for k in range(len(self.part(n).pieces))),
            _held_surface([self.part(n) for n in held]),
        )
        # what the held parts computed of their pieces holds for the pieces together (their
        # cached values, set as the cached properties would: peeling holds parts many times)
        fixed.__dict__["boxes"] = tuple(b for n in held for b in self.part(n).boxes)
        sub = self.subassembly(names)
        parts = (fixed, *sub.parts)
        return replace(sub, parts=parts, base=name, _index={p.name: i for i, p in enumerate(parts)})

    def subassembly(self, names: Sequence[str]) -> Assembly:
        """The assembly of the parts ``names`` (input order kept), in the same placement.

        The base stays the base when it is among them; otherwise the first of them is. A group
        that may stay together keeps its parts among them (any of its subsets may stay together).
        """
        wanted = set(names)
        parts = tuple(p for p in self.parts if p.name in wanted)
        base = self.base if self.base in wanted else parts[0].name
        groups = tuple(
            tuple(n for n in g if n in wanted)
            for g in self.groups
            if len(wanted.intersection(g)) > 1
        )
        index = {p.name: i for i, p in enumerate(parts)}
        return Assembly(
            self.name, self.dimension, parts, base, groups, self.source, index, self.overlap
        )

    @functools.cached_property
    def bounds(self) -> FloatArray:
        """``(2, D)`` bounding box of the whole assembly."""
        b = np.array([p.bounds for p in self.parts])
        out = np.array([b[:, 0].min(axis=0), b[:, 1].max(axis=0)])
        out.setflags(write=False)
        return out

    @functools.cached_property
    def scale(self) -> float:
        """Length of the diagonal of the bounding box: the unit of every length tolerance."""
        lo, hi = self.bounds
        return float(np.linalg.norm(hi - lo)) or 1.0


def planar_part(
    name: str, polygon: Any, holes: Sequence[Any] = (), *, budget: Budget | None = None
) -> Part:
    """Build a validated planar part from a polygon with holes.

    Parameters
    ----------
    name : str
    polygon : array_like of shape (m, 2)
        Exterior ring.
    holes : sequence of array_like
        Hole rings.
    budget : Budget or None
        Checked during the validation and the convex decomposition, long native calls
        included (:class:`~assemblyplan.budget.Exhausted` propagates).

    Returns
    -------
    Part

    Raises
    ------
    InputError
        Naming the part and the fault of its polygon.
    """
    try:
        poly = make_polygon(polygon, holes, budget=budget)
    except ValueError as exc:
        raise InputError(f"part {name!r}: {exc}") from None
    return Part(name, 2, convex_pieces(poly, budget=budget), (poly,))


def spatial_part(
    name: str,
    convex_pieces: Any = None,
    boxes: Any = None,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
) -> Part:
    """Build a validated spatial part from convex pieces or axis-aligned boxes.

    Parameters
    ----------
    name : str
    convex_pieces : sequence of array_like of shape (n, 3), optional
        Point sets; each piece is the convex hull of its points.
    boxes : sequence of array_like of shape (6,), optional
        ``[xmin, ymin, zmin, xmax, ymax, zmax]`` each. Exactly one of ``convex_pieces`` and
        ``boxes`` is given.
    tol : Tolerance
        For the hulls of the point sets (:func:`~assemblyplan.geometry.polytope.make_polytope`).
    budget : Budget or None
        Checked before every piece (:class:`~assemblyplan.budget.Exhausted` propagates).

    Returns
    -------
    Part
        ``dimension`` 3; ``pieces`` the pieces' corners (read-only ``(m, 3)`` arrays, sorted
        lexicographically; a box has its 8 corners); ``polygons`` empty.

    Raises
    ------
    InputError
        Neither or both of ``convex_pieces`` and ``boxes``, no pieces, or a bad piece:
        ``"part 'A': piece 2: its points lie on one plane (zero volume)"``, for boxes
        ``"part 'A': box 0: zmin 1 is not less than zmax 1 (...)"``.

    Examples
    --------
    >>> tet = spatial_part("T", convex_pieces=[[[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1],
    ...                                         [0.1, 0.1, 0.1]]])
    >>> tet.dimension, tet.pieces[0].tolist()
    (3, [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    >>> spatial_part("F", convex_pieces=[[[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]])
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: part 'F': piece 0: its points lie on one plane (zero volume)
    >>> spatial_part("E")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: part 'E': give exactly one of convex_pieces and boxes
    """
    if (convex_pieces is None) == (boxes is None):
        raise InputError(f"part {name!r}: give exactly one of convex_pieces and boxes")
    raw = convex_pieces if boxes is None else boxes
    kind, field_name = ("piece", "convex_pieces") if boxes is None else ("box", "boxes")
    try:
        if isinstance(raw, str | bytes):
            raise TypeError
        entries = list(raw)
    except TypeError:
        raise InputError(f"part {name!r}: {field_name} must be a list; got {raw!r}") from None
    if not entries:
        raise InputError(f"part {name!r}: no pieces (a part needs at least one)")
    pieces: list[FloatArray] = []
    for k, entry in enumerate(entries):
        if budget is not None:
            budget.check()
        what = f"{kind} {k}"
        try:
            if boxes is None:
                corners = polytope_corners(entry, what, tol=tol)
                if corners.shape[1] != 3:
                    raise ValueError(f"{what}: expected [x, y, z] points; got 2 coordinates")
                pieces.append(corners)
            else:
                corners = np.asarray(entry, dtype=np.float64)
                if corners.shape != (6,):
                    raise ValueError(
                        f"{what}: expected [xmin, ymin, zmin, xmax, ymax, zmax]; "
                        f"got shape {corners.shape}"
                    )
                pieces.append(_box_corners(corners, what))
        except (TypeError, ValueError) as exc:
            message = str(exc) if str(exc).startswith(what) else f"{what}: not numbers ({exc})"
            raise InputError(f"part {name!r}: {message}") from None
    return Part(name, 3, tuple(pieces))


def _box_corners(corners: FloatArray, what: str) -> FloatArray:
    """The 8 corners of ``[xmin, ymin, zmin, xmax, ymax, zmax]`` in lexicographic order, as
    :func:`~assemblyplan.geometry.polytope.box_polytope` gives them (read-only), without
    building the polytope; a bad box raises its :class:`ValueError`."""
    lo, hi = corners[:3] + 0.0, corners[3:] + 0.0
    if not (np.all(np.isfinite(corners)) and np.all(lo < hi)):
        box_polytope(lo, hi, what)  # raises, naming the axis
    out = np.array(list(itertools.product(*zip(lo, hi, strict=True))))
    out.setflags(write=False)
    return out


def _threshold(tol: Tolerance, d_max: float, d_min: float, dimension: int) -> float:
    """The overlap accepted as touching between two parts of diameters ``d_max >= d_min``:
    ``tol.contact * d_max * d_min`` (area) in 2D, ``tol.contact * d_max * d_min**2`` (volume)
    in 3D: a sliver ``tol.contact * d_max`` deep over a contact no larger than the smaller
    part. Relative to the pair only, so far-away parts, translation and scaling change nothing.
    """
    return tol.contact * d_max * d_min ** (dimension - 1)


def _overlaps(
    parts: Sequence[Part], tol: Tolerance, budget: Budget | None = None
) -> list[tuple[str, str, float]]:
    """Pairs of planar parts whose interiors overlap by more than :func:`_threshold`, with the
    area, each pair measured in its own frame (its lower corner at the origin)."""
    import shapely

    shapes = []
    for part in parts:
        if budget is not None:
            budget.check()
        shapes.append(shapely.union_all([p.to_shapely() for p in part.polygons]))
    bounds = shapely.bounds(np.array(shapes, dtype=object)).reshape(-1, 2, 2)  # (n, lo/hi, xy)
    diameters = np.hypot(*(bounds[:, 1] - bounds[:, 0]).T)
    tree = shapely.STRtree(shapes)
    found = []
    left, right = tree.query(shapes, predicate="intersects")
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i >= j:
            continue
        if budget is not None:
            budget.check()
        lo = np.minimum(bounds[i, 0], bounds[j, 0])
        a, b = (shapely.transform(shapes[k], lambda c, lo=lo: c - lo) for k in (i, j))
        area = float(a.intersection(b).area)
        d_max, d_min = max(diameters[i], diameters[j]), min(diameters[i], diameters[j])
        if area > _threshold(tol, d_max, d_min, 2):
            found.append((parts[i].name, parts[j].name, area))
    return found


def _piece_bounds(part: Part) -> FloatArray:
    """``(pieces, 2, D)``: lower and upper corner of every piece of a part."""
    return np.array([[p.min(axis=0), p.max(axis=0)] for p in part.pieces])


def _check_solid(part: Part, tol: Tolerance, where: str) -> None:
    """Every piece of a part that is not a box spans a volume (parts built directly, not by
    :func:`spatial_part`, are checked here); :class:`InputError` naming the piece otherwise."""
    boxes = part.boxes
    for k, piece in enumerate(part.pieces):
        if boxes is not None and boxes[k] is not None:
            continue
        try:
            polytope_corners(piece - piece.min(axis=0), f"piece {k}", tol=tol)
        except ValueError as exc:
            raise InputError(f"{where}: part {part.name!r}: {exc}") from None


def _penetration(pi: Part, a: int, pj: Part, b: int, tol: Tolerance) -> float:
    """How deep two convex pieces are inside each other: the least overlap of their
    projections over the facet normals of ``B (+) (-A)`` (positive exactly when their
    interiors meet; their common part lies in a slab that wide)."""
    N, c = pi.facets(a, pj, b, tol)
    return float((c + N @ (pj.centre - pi.centre)).min())


def _piece_overlap(
    pa: FloatArray,
    pb: FloatArray,
    lo: FloatArray,
    tol: Tolerance,
    what: tuple[str, str],
    made: dict[str, Any],
) -> float:
    """Overlap volume of two convex pieces, measured with ``lo`` as the origin (``made``
    keeps the polytopes built for one pair of parts: a piece meeting many is built once)."""
    try:
        for key, pts in zip(what, (pa, pb), strict=True):
            if key not in made:
                made[key] = make_polytope(pts - lo, key, tol=tol)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    return intersection_volume(made[what[0]], made[what[1]], tol=tol)


_ALL_PAIRS = 4096  # piece pairs compared at once; more are swept along x


def _box_pairs(a: FloatArray, b: FloatArray, budget: Budget | None = None) -> list[tuple[int, int]]:
    """Index pairs of the boxes ``a`` ``(n, 2, D)`` and ``b`` ``(m, 2, D)`` that overlap with
    positive volume, in the order of ``a``, then ``b``; all at once when ``n * m`` is small,
    else by a sweep along x (memory linear in ``n + m``).

    >>> a = np.array([[[0, 0], [2, 2]], [[5, 5], [6, 6]]], dtype=float)
    >>> _box_pairs(a, np.array([[[1, 1], [3, 3]], [[2, 0], [4, 1]]], dtype=float))
    [(0, 0)]
    """

    def overlapping(box: FloatArray, others: FloatArray) -> NDArray[np.bool_]:
        lo = np.maximum(box[0], others[:, 0])
        hi = np.minimum(box[1], others[:, 1])
        return np.all(hi > lo, axis=1)

    if len(a) * len(b) <= _ALL_PAIRS:
        gap = np.minimum(a[:, None, 1], b[None, :, 1]) - np.maximum(a[:, None, 0], b[None, :, 0])
        ia, ib = np.nonzero(np.all(gap > 0, axis=2))
        return list(zip(ia.tolist(), ib.tolist(), strict=True))
    found: list[tuple[int, int]] = []
    ob = np.argsort(b[:, 0, 0], kind="stable")
    bx = b[ob, 0, 0]
    for i in range(len(a)):  # b starting in [a's xmin, a's xmax)
        if budget is not None and i % 256 == 0:
            budget.check()
        near = ob[np.searchsorted(bx, a[i, 0, 0]) : np.searchsorted(bx, a[i, 1, 0])]
        found += [(i, int(j)) for j in near[overlapping(a[i], b[near])]]
    oa = np.argsort(a[:, 0, 0], kind="stable")
    ax = a[oa, 0, 0]
    for j in range(len(b)):  # a starting in (b's xmin, b's xmax)
        if budget is not None and j % 256 == 0:
            budget.check()
        near = oa[np.searchsorted(ax, b[j, 0, 0], side="right") : np.searchsorted(ax, b[j, 1, 0])]
        found += [(int(i), j) for i in near[overlapping(b[j], a[near])]]
    return sorted(found)


def _overlaps_3d(
    parts: Sequence[Part], tol: Tolerance, where: str, budget: Budget | None = None
) -> list[tuple[str, str, float]]:
    """Pairs of spatial parts whose pieces overlap by more than :func:`_threshold`, with the
    volume; every pair of pieces is measured in the pair's own frame (its lower corner at the
    origin), boxes exactly."""
    pieces = []
    for part in parts:
        if budget is not None:
            budget.check()
        _check_solid(part, tol, where)
        pieces.append(_piece_bounds(part))
    part_boxes = np.array([[b[:, 0].min(axis=0), b[:, 1].max(axis=0)] for b in pieces])
    diameters = np.linalg.norm(part_boxes[:, 1] - part_boxes[:, 0], axis=1)
    # sweep along x: the parts after i in the order of xmin that start before i ends
    order = np.argsort(part_boxes[:, 0, 0], kind="stable")
    xmin = part_boxes[order, 0, 0]
    pairs = []
    for rank, i in enumerate(order.tolist()):
        if budget is not None:
            budget.check()
        end = int(np.searchsorted(xmin, part_boxes[i, 1, 0], side="left"))
        near = order[rank + 1 : end]
        lo = np.maximum(part_boxes[i, 0], part_boxes[near, 0])
        hi = np.minimum(part_boxes[i, 1], part_boxes[near, 1])
        pairs += [(min(i, j), max(i, j)) for j in near[np.all(hi > lo, axis=1)].tolist()]
    found = []
    for i, j in sorted(pairs):  # in input order, as the messages list them
        if budget is not None:
            budget.check()
        bi, bj = pieces[i], pieces[j]
        origin = np.minimum(part_boxes[i, 0], part_boxes[j, 0])
        boxes_i, boxes_j = parts[i].boxes, parts[j].boxes
        d_max, d_min = max(diameters[i], diameters[j]), min(diameters[i], diameters[j])
        volume = 0.0
        made: dict[str, Any] = {}
        for a, b in _box_pairs(bi, bj, budget):
            if budget is not None:
                budget.check()
            if boxes_i[a] is not None and boxes_j[b] is not None:
                gap = np.minimum(bi[a, 1], bj[b, 1]) - np.maximum(bi[a, 0], bj[b, 0])
                volume += float(np.prod(gap))
                continue
            what = (f"part {parts[i].name!r}: piece {a}", f"part {parts[j].name!r}: piece {b}")
            try:
                pa, pb = parts[i].pieces[a], parts[j].pieces[b]
                if _penetration(parts[i], a, parts[j], b, tol) <= tol.contact * d_max:
                    continue  # touching or apart: in a slab that thin, no volume to count
                volume += _piece_overlap(pa, pb, origin, tol, what, made)
            except (InputError, ValueError) as exc:
                raise InputError(f"{where}: {exc}") from None
        if volume > _threshold(tol, d_max, d_min, 3):
            found.append((parts[i].name, parts[j].name, volume))
    return found


def make_assembly(
    name: str,
    dimension: int,
    parts: Sequence[Part],
    base: str | None = None,
    groups: Sequence[Sequence[str]] = (),
    source: str = "",
    *,
    overlap: Overlap = NO_OVERLAP,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
) -> Assembly:
    """Validate parts and build an :class:`Assembly`.

    Parameters
    ----------
    name : str
    dimension : int
        2 or 3.
    parts : sequence of Part
    base : str or None
        Part held fixed; the first part when ``None``.
    groups : sequence of sequence of str
        Parts that may stay together.
    source : str
        File the assembly came from, for messages.
    tol : Tolerance
        Decided per pair of parts, relative to that pair only: the interiors of two parts of
        diameters (bounding-box diagonals) ``D >= d`` may overlap by at most
        ``tol.contact * D * d`` in area (2D) or ``tol.contact * D * d**2`` in volume (3D), a
        sliver ``tol.contact * D`` deep over a contact no larger than the smaller part; each
        pair is measured with its own lower corner as the origin. Touching parts are legal at
        any scale and position; a far-away part changes nothing.
    overlap : Overlap
        Interpenetration allowed per pair (paper §6): a pair whose convex pieces enter each
        other by at most its ``eps`` (penetration depth, plus the contact depth
        ``tol.contact`` times the larger diameter) is accepted.
    budget : Budget or None
        Checked between parts and between the pairs compared (:class:`Exhausted` propagates).

    Returns
    -------
    Assembly

    Raises
    ------
    InputError
        No parts, mixed dimensions, duplicate names, a missing base or group member,
        a degenerate 3D piece (naming the part and the piece index), or overlapping parts
        (each overlapping pair named with its overlap area in 2D, its volume in 3D).
    """
    where = source or name
    if dimension not in (2, 3):
        raise InputError(f"{where}: dimension must be 2 or 3; got {dimension!r}")
    if len(parts) < 1:
        raise InputError(f"{where}: an assembly needs at least one part")
    seen: dict[str, int] = {}
    for i, p in enumerate(parts):
        if p.dimension != dimension:
            raise InputError(f"{where}: part {p.name!r} is {p.dimension}D in a {dimension}D file")
        if p.name in seen:
            raise InputError(f"{where}: duplicate part name {p.name!r} (parts {seen[p.name]}, {i})")
        seen[p.name] = i
    base_name = parts[0].name if base is None else base
    if base_name not in seen:
        raise InputError(f"{where}: the base {base_name!r} is not a part")
    clean_groups = []
    for g in groups:
        missing = [m for m in g if m not in seen]
        if missing:
            raise InputError(f"{where}: group {list(g)} names unknown parts {missing}")
        clean_groups.append(tuple(g))
    unknown = sorted(overlap.names() - set(seen))
    if unknown:
        raise InputError(f"{where}: the overlap names unknown parts {unknown}")
    asm = Assembly(
        name, dimension, tuple(parts), base_name, tuple(clean_groups), source, seen, overlap
    )
    if dimension == 2:
        bad = _overlaps(parts, tol, budget)
    else:
        bad = _overlaps_3d(parts, tol, where, budget)
    measure = "area" if dimension == 2 else "volume"
    listed = []
    for a, b, amount in bad:
        i, j = seen[a], seen[b]
        depth = _depth(parts[i], parts[j], tol)
        eps = overlap.eps(a, b)
        if eps > 0 and depth <= eps + tol.contact * _diameter(parts[i], parts[j]):
            continue  # within the pair's allowance
        allowed = f" (allowed {eps:.6g})" if eps > 0 else ""
        listed.append(f"{a} and {b} ({measure} {amount:.6g}) {depth:.6g} deep{allowed}")
    if listed:
        raise InputError(
            f"{where}: parts overlap in the given placement: {', '.join(listed)}; "
            f'allow a depth with --overlap EPS or the file\'s "overlap"'
        )
    return asm


def _diameter(p: Part, q: Part) -> float:
    """The larger of the two parts' bounding-box diagonals."""
    return max(float(np.linalg.norm(np.subtract(*x.bounds[::-1]))) for x in (p, q))


def _depth(p: Part, q: Part, tol: Tolerance) -> float:
    """The largest penetration depth of a convex piece of ``p`` into one of ``q`` (0 when
    none enters another), measured in the pair's own frame: for convex pieces ``A``, ``B``
    the depth is ``min_f c_f`` of the obstacle ``B (+) (-A) = {N y <= c}`` at ``y = 0``."""
    origin = np.minimum(p.bounds[0], q.bounds[0])
    deepest = 0.0
    for A in p.pieces:
        for B in q.pieces:
            lo = np.maximum(A.min(axis=0), B.min(axis=0))
            hi = np.minimum(A.max(axis=0), B.max(axis=0))
            if np.any(hi <= lo):
                continue
            _, c = obstacle_halfspaces(A - origin, B - origin, tol=tol)
            deepest = max(deepest, float(np.min(c)))
    return deepest
