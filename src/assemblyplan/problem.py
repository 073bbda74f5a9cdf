"""Parts and assemblies: validated, immutable values (DESIGN.md §2, §4).

A :class:`Part` is a union of convex pieces (``(m, D)`` vertex arrays; in the plane ccw convex
polygons, in space the corners of convex polytopes) and, for planar parts, the polygons it was
given as (used by the verifier and the pictures). :func:`planar_part` builds a planar part from
a polygon with holes, :func:`spatial_part` a spatial one from convex pieces (point sets whose
hulls are the pieces) or axis-aligned boxes. An :class:`Assembly` is the parts in their initial
placement, the base held fixed, and the groups of parts that may stay together.
:func:`make_assembly` validates: unique names, one dimension, an existing base and group
members, and no two parts whose interiors overlap (touching parts are legal; overlapping ones
are reported by pair and overlap area in 2D, overlap volume in 3D).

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
assemblyplan.errors.InputError: bad: parts overlap in the given placement: A and B (area 1)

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
assemblyplan.errors.InputError: bad: parts overlap in the given placement: A and B (volume 1)
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.geometry.decompose import convex_pieces
from assemblyplan.geometry.obstacles import as_box
from assemblyplan.geometry.polygon import PolygonWithHoles, make_polygon
from assemblyplan.geometry.polytope import (
    ConvexPolytope,
    box_polytope,
    intersection_volume,
    make_polytope,
)
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["Assembly", "Part", "make_assembly", "planar_part", "spatial_part"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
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
    """

    name: str
    dimension: int
    pieces: tuple[FloatArray, ...]
    polygons: tuple[PolygonWithHoles, ...] = ()

    @property
    def bounds(self) -> FloatArray:
        """``(2, D)`` array: lower and upper corner of the bounding box."""
        pts = np.vstack(self.pieces)
        return np.array([pts.min(axis=0), pts.max(axis=0)])

    @functools.cached_property
    def boxes(self) -> tuple[tuple[FloatArray, FloatArray] | None, ...]:
        """Per piece its ``(lo, hi)`` corners when it is an axis-aligned box, else ``None``
        (computed once: every subassembly's compilation asks again)."""
        return tuple(as_box(p) for p in self.pieces)


@dataclass(frozen=True, eq=False)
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
    """

    name: str
    dimension: int
    parts: tuple[Part, ...]
    base: str
    groups: tuple[tuple[str, ...], ...] = ()
    source: str = ""
    _index: dict[str, int] = field(default_factory=dict, repr=False)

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
        )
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
        return Assembly(self.name, self.dimension, parts, base, groups, self.source, index)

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


def planar_part(name: str, polygon: Any, holes: Sequence[Any] = ()) -> Part:
    """Build a validated planar part from a polygon with holes.

    Parameters
    ----------
    name : str
    polygon : array_like of shape (m, 2)
        Exterior ring.
    holes : sequence of array_like
        Hole rings.

    Returns
    -------
    Part

    Raises
    ------
    InputError
        Naming the part and the fault of its polygon.
    """
    try:
        poly = make_polygon(polygon, holes)
    except ValueError as exc:
        raise InputError(f"part {name!r}: {exc}") from None
    return Part(name, 2, convex_pieces(poly), (poly,))


def spatial_part(name: str, convex_pieces: Any = None, boxes: Any = None) -> Part:
    """Build a validated spatial part from convex pieces or axis-aligned boxes.

    Parameters
    ----------
    name : str
    convex_pieces : sequence of array_like of shape (n, 3), optional
        Point sets; each piece is the convex hull of its points.
    boxes : sequence of array_like of shape (6,), optional
        ``[xmin, ymin, zmin, xmax, ymax, zmax]`` each. Exactly one of ``convex_pieces`` and
        ``boxes`` is given.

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
    polytopes: list[ConvexPolytope] = []
    for k, entry in enumerate(entries):
        what = f"{kind} {k}"
        try:
            if boxes is None:
                poly = make_polytope(entry, what)
                if poly.dimension != 3:
                    raise ValueError(f"{what}: expected [x, y, z] points; got 2 coordinates")
            else:
                corners = np.asarray(entry, dtype=np.float64)
                if corners.shape != (6,):
                    raise ValueError(
                        f"{what}: expected [xmin, ymin, zmin, xmax, ymax, zmax]; "
                        f"got shape {corners.shape}"
                    )
                poly = box_polytope(corners[:3], corners[3:], what)
        except (TypeError, ValueError) as exc:
            message = str(exc) if str(exc).startswith(what) else f"{what}: not numbers ({exc})"
            raise InputError(f"part {name!r}: {message}") from None
        polytopes.append(poly)
    return Part(name, 3, tuple(p.vertices for p in polytopes))


def _overlaps(parts: Sequence[Part], tol_area: float) -> list[tuple[str, str, float]]:
    import shapely

    shapes = [shapely.union_all([p.to_shapely() for p in part.polygons]) for part in parts]
    tree = shapely.STRtree(shapes)
    found = []
    left, right = tree.query(shapes, predicate="intersects")
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i < j:
            area = float(shapes[i].intersection(shapes[j]).area)
            if area > tol_area:
                found.append((parts[i].name, parts[j].name, area))
    return found


def _polytopes(part: Part, where: str) -> list[ConvexPolytope]:
    out = []
    for k, piece in enumerate(part.pieces):
        try:
            out.append(make_polytope(piece, f"piece {k}"))
        except ValueError as exc:
            raise InputError(f"{where}: part {part.name!r}: {exc}") from None
    return out


def _overlaps_3d(
    parts: Sequence[Part], tol_volume: float, where: str
) -> list[tuple[str, str, float]]:
    """Pairs of parts whose pieces overlap by more than ``tol_volume``, with the volume."""
    polys = [_polytopes(p, where) for p in parts]
    boxes = [np.array([pp.bounds for pp in ps]) for ps in polys]  # (pieces, 2, 3)
    part_boxes = np.array([[b[:, 0].min(axis=0), b[:, 1].max(axis=0)] for b in boxes])
    found = []
    for i in range(len(parts)):
        for j in range(i + 1, len(parts)):
            lo = np.maximum(part_boxes[i, 0], part_boxes[j, 0])
            hi = np.minimum(part_boxes[i, 1], part_boxes[j, 1])
            if np.any(hi <= lo):
                continue
            bi, bj = boxes[i], boxes[j]
            # piece pairs whose bounding boxes overlap with positive volume
            gap = np.minimum(bi[:, None, 1], bj[None, :, 1]) - np.maximum(
                bi[:, None, 0], bj[None, :, 0]
            )
            volume = 0.0
            for a, b in zip(*np.nonzero(np.all(gap > 0, axis=2)), strict=True):
                volume += intersection_volume(polys[i][a], polys[j][b])
            if volume > tol_volume:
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
    tol: Tolerance = DEFAULT_TOLERANCE,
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
        Interiors may overlap by at most ``tol.contact * scale**2`` in area (2D) or
        ``tol.contact * scale**3`` in volume (3D); touching parts are legal.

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
    asm = Assembly(name, dimension, tuple(parts), base_name, tuple(clean_groups), source, seen)
    if dimension == 2:
        bad = _overlaps(parts, tol.contact * asm.scale**2)
        if bad:
            listed = ", ".join(f"{a} and {b} (area {area:.6g})" for a, b, area in bad)
            raise InputError(f"{where}: parts overlap in the given placement: {listed}")
    else:
        bad = _overlaps_3d(parts, tol.contact * asm.scale**3, where)
        if bad:
            listed = ", ".join(f"{a} and {b} (volume {vol:.6g})" for a, b, vol in bad)
            raise InputError(f"{where}: parts overlap in the given placement: {listed}")
    return asm
