"""Assembly files in JSON, ``"format": 1`` (``docs/formats.md``; planar and spatial parts).

The document this module reads and writes::

    {"format": 1, "name": "demo", "dimension": 2, "base": "frame",
     "groups": [["a", "b"]],
     "parts": [{"name": "frame", "polygon": [[x, y], ...], "holes": [[[x, y], ...], ...]},
               ...]}

    {"format": 1, "name": "cubes", "dimension": 3,
     "parts": [{"name": "A", "boxes": [[xmin, ymin, zmin, xmax, ymax, zmax], ...]},
               {"name": "B", "convex_pieces": [[[x, y, z], ...], ...]},
               {"name": "C", "mesh": "c.stl", "transform": [[1, 0, 0, 2], ..., [0, 0, 0, 1]]}]}

A planar part (``"dimension": 2``) is a ``polygon`` with optional ``holes``; a spatial part
(``"dimension": 3``) is ``convex_pieces`` (a list of point sets, each piece the convex hull of
its points), ``boxes`` (axis-aligned, ``[xmin, ymin, zmin, xmax, ymax, zmax]`` each) or
``mesh``: the path of a mesh file (STL, OBJ, PLY, OFF; relative to the assembly file's folder,
or absolute), with an optional ``transform`` (4x4, row-major), read by
:func:`assemblyplan.io.mesh.mesh_part`. ``name`` (default: the file's stem), ``base`` (the part
held fixed; default: the first part), ``groups`` (parts that may stay together) and a part's
``holes`` are optional. The remaining fields of ``docs/formats.md`` (``voxels``, ``overlap``,
``eps``,
``placement``) are refused with a message saying they are not supported yet, and so are
``convex_pieces``, ``boxes`` and ``mesh`` in a 2D file; a ``polygon`` in a 3D file is refused
as a 2D field. A document read from text (:func:`loads_json`) has no folder to resolve a
relative mesh path in unless it is given one (``folder=``).

Loading validates the whole document at the boundary (STYLE.md, practice 7): JSON syntax (with
line and column), the format version, unknown or repeated keys (so typos are caught), types,
``NaN`` / ``Infinity`` literals, and through :func:`assemblyplan.problem.planar_part`,
:func:`assemblyplan.problem.spatial_part` and :func:`assemblyplan.problem.make_assembly`
self-intersecting rings, rings with fewer than three distinct vertices or zero area, holes
outside their polygon, degenerate 3D pieces (fewer than four distinct points, all on one plane
or line) and boxes with an empty extent, duplicate names, a base or group member that is not a
part, and parts whose interiors overlap (named by pair with the overlap area, in 3D the overlap
volume; touching parts are legal). Every fault is an :class:`~assemblyplan.errors.InputError`
whose message starts with the file, names the part (by name, or by index when it has no usable
name), in 3D the piece or box index, and says what is wrong. The limits of
:mod:`assemblyplan.io.limits` (``limits=``: bytes, nesting, digits, coordinates, parts,
vertices) are checked before the work they bound, and ``budget=`` is checked between parts.

Examples
--------
>>> from assemblyplan.io.assembly_json import dump_json, loads_json
>>> asm = loads_json('''{"format": 1, "name": "pair", "dimension": 2, "parts": [
...     {"name": "A", "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]},
...     {"name": "B", "polygon": [[1, 0], [2, 0], [2, 1], [1, 1]]}]}''')
>>> asm.names, asm.base
(('A', 'B'), 'A')
>>> dump_json(asm)["parts"][1]
{'name': 'B', 'polygon': [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]}
>>> cubes = loads_json('''{"format": 1, "dimension": 3, "parts": [
...     {"name": "A", "boxes": [[0, 0, 0, 1, 1, 1]]},
...     {"name": "B", "convex_pieces": [[[1, 0, 0], [2, 0, 0], [1, 1, 0], [1, 0, 1]]]}]}''')
>>> cubes.dimension, [len(p.pieces[0]) for p in cubes.parts]
(3, [8, 4])
>>> dump_json(cubes)["parts"][1]["convex_pieces"]
[[[1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0], [2.0, 0.0, 0.0]]]
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from assemblyplan.budget import Budget
from assemblyplan.errors import InputError
from assemblyplan.io.jsondecode import LongNumber, decode_json
from assemblyplan.io.limits import (
    DEFAULT_LIMITS,
    Limits,
    check_coordinate,
    check_count,
    check_digits,
    read_capped,
)
from assemblyplan.overlap import Overlap
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part, spatial_part

__all__ = [
    "FORMAT",
    "PART_KEYS",
    "PART_KEYS_3D",
    "TOP_KEYS",
    "dump_json",
    "load_json",
    "loads_json",
    "save_json",
]

FORMAT = 1
"""The version of the assembly file this module reads and writes."""

TOP_KEYS = ("format", "name", "dimension", "base", "groups", "overlap", "parts")
"""Keys allowed at the top of a format-1 document."""

PART_KEYS = ("name", "polygon", "holes")
"""Keys allowed in a part of a format-1 document with ``"dimension": 2`` (planar parts)."""

PART_KEYS_3D = ("name", "convex_pieces", "boxes", "mesh", "transform")
"""Keys allowed in a part of a format-1 document with ``"dimension": 3`` (one geometry each;
``transform`` only with ``mesh``)."""

_LATER_TOP = ("eps", "placement")
_LATER_PART = ("convex_pieces", "boxes", "voxels", "voxel_size", "mesh", "transform")
_LATER_PART_3D = ("voxels", "voxel_size")
_COMING: dict[str, str] = {}

PathLike = str | os.PathLike[str]


# ---------------------------------------------------------------------------------------------
# reading files (shared with the SVG loader)


def read_source(path: PathLike, limits: Limits = DEFAULT_LIMITS) -> bytes:
    """The bytes of ``path`` (at most ``limits.max_bytes``), or an :class:`InputError` saying
    why they cannot be read.

    Examples
    --------
    >>> read_source("/nonexistent/x.json")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: /nonexistent/x.json: no such file
    """
    return read_capped(path, limits)


def default_name(source: str) -> str:
    """The assembly name used when the file gives none: the file's stem (``"assembly"``)."""
    if source.startswith("<"):
        return "assembly"
    return Path(source).stem or "assembly"


# ---------------------------------------------------------------------------------------------
# JSON decoding with the faults python's json module lets through


class _NonFinite:
    """Stands for a ``NaN`` / ``Infinity`` literal, so the validator can name where it was."""

    __slots__ = ("literal",)

    def __init__(self, literal: str) -> None:
        self.literal = literal

    def __repr__(self) -> str:
        return self.literal


class _Object(dict[str, Any]):
    """A JSON object that remembers keys given more than once (json keeps the last silently)."""

    def __init__(self, pairs: Sequence[tuple[str, Any]]) -> None:
        super().__init__()
        repeated: list[str] = []
        for key, value in pairs:
            if key in self and key not in repeated:
                repeated.append(key)
            self[key] = value
        self.repeated = tuple(repeated)


def _decode(text: str, source: str, limits: Limits) -> Any:
    return decode_json(text, source, limits, parse_constant=_NonFinite, object_pairs_hook=_Object)


def _too_deep(value: Any, levels: int) -> bool:
    """Whether lists / objects nest more than ``levels`` deep in ``value`` (no recursion)."""
    stack = [(value, 0)]
    while stack:
        v, depth = stack.pop()
        if isinstance(v, list | dict):
            if depth >= levels:
                return True
            stack.extend((x, depth + 1) for x in (v.values() if isinstance(v, dict) else v))
    return False


def _kind(value: Any) -> str:
    """The JSON type of ``value``, for messages."""
    if isinstance(value, _NonFinite):
        return f"the literal {value.literal}"
    if isinstance(value, LongNumber):
        return f"a number with too many digits ({value!r})"
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return f"the string {json.dumps(value)}"
    if isinstance(value, bool):
        return json.dumps(value)
    if value is None:
        return "null"
    return f"the number {value!r}"


def _show(value: Any) -> str:
    """A short JSON rendering of ``value`` for messages."""
    if isinstance(value, _NonFinite):
        return value.literal
    if isinstance(value, LongNumber):
        return repr(value)
    if _too_deep(value, 8):
        return "[[[[..." if isinstance(value, list) else "{...}"
    try:
        text = json.dumps(value, default=repr)
    except ValueError:
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# ---------------------------------------------------------------------------------------------
# validation


def _fail(source: str, message: str) -> InputError:
    return InputError(f"{source}: {message}")


def _check_keys(
    obj: _Object,
    allowed: Sequence[str],
    later: Sequence[str],
    where: str,
    misplaced: dict[str, str] | None = None,
) -> None:
    """Raise ``ValueError`` (message without the file) for unknown or repeated keys.

    ``misplaced`` maps keys that belong to the other dimension to the message saying so.
    """
    prefix = f"{where}: " if where else ""
    if obj.repeated:
        raise ValueError(f"{prefix}the key {obj.repeated[0]!r} is given more than once")
    for key in obj:
        if misplaced and key in misplaced:
            raise ValueError(f"{prefix}{misplaced[key]}")
        if key in later and key in _COMING:
            raise ValueError(f"{prefix}{_COMING[key]}")
        if key in later:
            raise ValueError(
                f"{prefix}{key!r} is not supported yet by this loader "
                f"(format 1 reads {', '.join(repr(k) for k in allowed)})"
            )
        if key not in allowed:
            listed = ", ".join(repr(k) for k in allowed)
            raise ValueError(f"{prefix}unknown key {key!r} (allowed: {listed})")


def _format_version(doc: _Object) -> None:
    if "format" not in doc:
        raise ValueError(f"'format' is missing (this loader reads \"format\": {FORMAT})")
    fmt = doc["format"]
    if isinstance(fmt, bool) or fmt != FORMAT or not isinstance(fmt, int | float):
        got = _show(fmt)
        raise ValueError(f'unsupported format {got} (this loader reads "format": {FORMAT})')


def _dimension(doc: _Object) -> int:
    if "dimension" not in doc:
        raise ValueError("'dimension' is missing (2 for planar parts, 3 for spatial ones)")
    dim = doc["dimension"]
    if isinstance(dim, bool) or not isinstance(dim, int | float) or dim not in (2, 3):
        raise ValueError(
            f"'dimension' must be 2 (planar parts) or 3 (spatial parts); got {_kind(dim)}"
        )
    return int(dim)


def _coordinate(value: Any, what: str, limits: Limits = DEFAULT_LIMITS) -> float:
    if isinstance(value, _NonFinite):
        raise ValueError(
            f"{what} has the coordinate {value.literal}; coordinates must be finite numbers "
            "(NaN and Infinity are not allowed)"
        )
    if isinstance(value, LongNumber):
        check_digits(value.text, limits, what)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{what} has a coordinate that is not a number: {_kind(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(
            f"{what} has a coordinate too large to be finite: {_show(value)}"
        ) from None
    check_coordinate(x, limits, what)
    return x


def _vertex_count(raw: list[Any], what: str, limits: Limits) -> None:
    if len(raw) > limits.max_vertices:
        raise ValueError(
            f"{what} has {len(raw)} vertices; the limit is {limits.max_vertices} (max_vertices)"
        )


def _ring(raw: Any, what: str, limits: Limits = DEFAULT_LIMITS) -> list[list[float]]:
    """Check the JSON structure of a ring; its geometry is checked by ``planar_part``."""
    if not isinstance(raw, list):
        raise ValueError(f"{what} must be a list of [x, y] points; got {_kind(raw)}")
    _vertex_count(raw, what, limits)
    points = []
    for k, point in enumerate(raw):
        if not isinstance(point, list) or len(point) != 2:
            raise ValueError(f"{what} point {k} must be [x, y]; got {_show(point)}")
        points.append([_coordinate(c, f"{what} point {k}", limits) for c in point])
    return points


_MISPLACED_2D = {
    key: f"{key!r} is not supported yet in 2D files (it is read for 3D parts, with "
    "\"dimension\": 3); give a planar part as a 'polygon'"
    for key in ("convex_pieces", "boxes", "mesh", "transform")
}
_MISPLACED_3D = {
    key: f"{key!r} is for 2D parts; a part of a 3D file is given by 'convex_pieces' or 'boxes' "
    "(or a 'mesh' file)"
    for key in ("polygon", "holes")
}


def _points_3d(raw: Any, what: str, limits: Limits = DEFAULT_LIMITS) -> list[list[float]]:
    """Check the JSON structure of one convex piece; its geometry is checked by ``spatial_part``."""
    if not isinstance(raw, list):
        raise ValueError(f"{what} must be a list of [x, y, z] points; got {_kind(raw)}")
    _vertex_count(raw, what, limits)
    points = []
    for k, point in enumerate(raw):
        if not isinstance(point, list) or len(point) != 3:
            raise ValueError(f"{what} point {k} must be [x, y, z]; got {_show(point)}")
        points.append([_coordinate(c, f"{what} point {k}", limits) for c in point])
    return points


def _box(raw: Any, what: str, limits: Limits = DEFAULT_LIMITS) -> list[float]:
    if not isinstance(raw, list) or len(raw) != 6:
        raise ValueError(f"{what} must be [xmin, ymin, zmin, xmax, ymax, zmax]; got {_show(raw)}")
    return [_coordinate(c, what, limits) for c in raw]


def _number(value: Any, what: str, limits: Limits) -> float:
    """A finite JSON number (of a transform), or ``ValueError`` naming ``what``."""
    if isinstance(value, _NonFinite):
        raise ValueError(f"{what} is {value.literal}; it must be a finite number")
    if isinstance(value, LongNumber):
        check_digits(value.text, limits, what)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{what} must be a number; got {_kind(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(f"{what} is too large to be finite: {_show(value)}") from None
    if not math.isfinite(x):
        raise ValueError(f"{what} is too large to be finite: {_show(value)}")
    return x


def _transform(raw: Any, label: str, limits: Limits) -> list[list[float]]:
    """The JSON structure of a mesh part's ``transform``; its values are checked by
    :func:`assemblyplan.io.mesh.check_transform`."""
    if not isinstance(raw, list) or len(raw) != 4:
        raise ValueError(
            f"{label}: 'transform' must be 4 rows of 4 numbers (a 4x4 matrix, row-major); "
            f"got {_show(raw)}"
        )
    rows = []
    for i, row in enumerate(raw):
        if not isinstance(row, list) or len(row) != 4:
            raise ValueError(f"{label}: 'transform' row {i} must be 4 numbers; got {_show(row)}")
        rows.append(
            [
                _number(x, f"{label}: 'transform' row {i} column {j}", limits)
                for j, x in enumerate(row)
            ]
        )
    return rows


def _spatial_geometry(raw: _Object, label: str, limits: Limits) -> dict[str, Any]:
    """The keyword arguments of ``spatial_part`` (or, for a ``mesh`` part, of
    :func:`assemblyplan.io.mesh.mesh_part`: ``mesh`` and ``transform``) from a part of a 3D
    document."""
    given = [key for key in ("convex_pieces", "boxes", "mesh") if key in raw]
    if not given:
        raise ValueError(f"{label}: 'convex_pieces' or 'boxes' is missing (or give a 'mesh' file)")
    if len(given) >= 2:
        raise ValueError(f"{label}: give either {given[0]!r} or {given[1]!r}, not both")
    key = given[0]
    if "transform" in raw and key != "mesh":
        raise ValueError(f"{label}: 'transform' applies to 'mesh' parts only")
    if key == "mesh":
        path = raw["mesh"]
        if not isinstance(path, str) or not path or "\x00" in path:
            raise ValueError(
                f"{label}: 'mesh' must be the path of a mesh file (a non-empty string); "
                f"got {_kind(path)}"
            )
        transform = _transform(raw["transform"], label, limits) if "transform" in raw else None
        return {"mesh": path, "transform": transform}
    entries = raw[key]
    if key == "convex_pieces":
        if not isinstance(entries, list) or not entries:
            raise ValueError(
                f"{label}: 'convex_pieces' must be a non-empty list of pieces (lists of "
                f"[x, y, z] points); got {_show(entries)}"
            )
        pieces = [_points_3d(p, f"{label}: piece {k}", limits) for k, p in enumerate(entries)]
        return {"convex_pieces": pieces}
    if not isinstance(entries, list) or not entries:
        raise ValueError(
            f"{label}: 'boxes' must be a non-empty list of [xmin, ymin, zmin, xmax, ymax, zmax]; "
            f"got {_show(entries)}"
        )
    return {"boxes": [_box(b, f"{label}: box {k}", limits) for k, b in enumerate(entries)]}


def _part(
    raw: Any,
    index: int,
    source: str,
    dimension: int = 2,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
    folder: Path | None = None,
) -> Part:
    """Validate one entry of ``parts`` and build the part."""
    if not isinstance(raw, _Object):
        needs = "'polygon'" if dimension == 2 else "'convex_pieces' or 'boxes' (or 'mesh')"
        raise _fail(
            source,
            f"part at index {index} must be an object with 'name' and {needs}; got {_kind(raw)}",
        )
    name = raw.get("name")
    good_name = isinstance(name, str) and name != ""
    label = f"part {name!r}" if good_name else f"part at index {index}"
    if dimension == 3:
        try:
            _check_keys(raw, PART_KEYS_3D, _LATER_PART_3D, label, _MISPLACED_3D)
            if "name" not in raw:
                raise ValueError(f"{label}: 'name' is missing")
            if not good_name:
                raise ValueError(f"{label}: 'name' must be a non-empty string; got {_kind(name)}")
            geometry = _spatial_geometry(raw, label, limits)
        except ValueError as exc:
            raise _fail(source, str(exc)) from None
        if "mesh" in geometry:
            return _mesh_part(str(name), geometry, source, folder, limits, budget)
        try:
            return spatial_part(str(name), **geometry, budget=budget)
        except InputError as exc:  # "part 'B': piece 1: its points lie on one plane (...)"
            raise _fail(source, str(exc)) from None
    try:
        _check_keys(raw, PART_KEYS, _LATER_PART, label, _MISPLACED_2D)
        if "name" not in raw:
            raise ValueError(f"{label}: 'name' is missing")
        if not good_name:
            raise ValueError(f"{label}: 'name' must be a non-empty string; got {_kind(name)}")
        if "polygon" not in raw:
            raise ValueError(f"{label}: 'polygon' is missing")
        polygon = _ring(raw["polygon"], f"{label}: the polygon", limits)
        holes_raw = raw.get("holes", [])
        if not isinstance(holes_raw, list):
            raise ValueError(f"{label}: 'holes' must be a list of rings; got {_kind(holes_raw)}")
        holes = [_ring(h, f"{label}: hole {i}", limits) for i, h in enumerate(holes_raw)]
        total = len(polygon) + sum(len(h) for h in holes)
        if total > limits.max_vertices:
            raise ValueError(
                f"{label}: the polygon and its holes have {total} vertices; the limit is "
                f"{limits.max_vertices} (max_vertices)"
            )
    except ValueError as exc:
        raise _fail(source, str(exc)) from None
    try:
        return planar_part(str(name), polygon, holes, budget=budget)
    except InputError as exc:  # "part 'B': hole 0 is not inside the polygon"
        raise _fail(source, str(exc)) from None


def _mesh_part(
    name: str,
    geometry: dict[str, Any],
    source: str,
    folder: Path | None,
    limits: Limits,
    budget: Budget | None,
) -> Part:
    """The part of a ``mesh`` entry: its path resolved against the assembly file's folder."""
    from assemblyplan.io.mesh import mesh_part

    given = Path(geometry["mesh"])
    label = f"part {name!r}"
    if not given.is_absolute():
        if folder is None:
            raise _fail(
                source,
                f"{label}: the mesh path {str(given)!r} cannot be resolved: it is relative and "
                "the document was not read from a file (load it with load_json, or give folder=)",
            )
        given = folder / given
    return mesh_part(
        given,
        name,
        transform=geometry["transform"],
        where=f"{source}: {label}: {given}",
        limits=limits,
        budget=budget,
    )


def _groups(doc: _Object) -> list[list[str]]:
    raw = doc.get("groups", [])
    if not isinstance(raw, list):
        raise ValueError(f"'groups' must be a list of lists of part names; got {_kind(raw)}")
    groups: list[list[str]] = []
    owner: dict[str, int] = {}
    for i, group in enumerate(raw):
        if not isinstance(group, list) or not group:
            raise ValueError(
                f"group {i} must be a non-empty list of part names; got {_show(group)}"
            )
        for member in group:
            if not isinstance(member, str):
                raise ValueError(f"group {i} has a member that is not a part name: {_kind(member)}")
            if member in owner:
                where = "twice" if owner[member] == i else f"also in group {owner[member]}"
                raise ValueError(f"group {i} lists part {member!r} {where}")
            owner[member] = i
        groups.append(list(group))
    return groups


def _overlap(doc: _Object) -> Overlap:
    """The top-level ``overlap`` (paper §6): a number, or ``{"default": EPS, "pairs": [[A, B,
    EPS], ...]}``; lengths in the file's units."""
    raw = doc.get("overlap", 0)
    if isinstance(raw, bool):
        raise ValueError('\'overlap\' must be a number or {"default": EPS, "pairs": [...]}')
    if isinstance(raw, int | float):
        return Overlap(float(raw))
    if not isinstance(raw, _Object):
        raise ValueError(
            f'\'overlap\' must be a number or {{"default": EPS, "pairs": [...]}}; got {_kind(raw)}'
        )
    extra = sorted(set(raw) - {"default", "pairs"})
    if extra:
        raise ValueError(f"'overlap' has unknown keys {extra} (allowed: default, pairs)")
    default = raw.get("default", 0)
    if isinstance(default, bool) or not isinstance(default, int | float):
        raise ValueError(f"'overlap' default must be a number; got {_kind(default)}")
    pairs = raw.get("pairs", [])
    if not isinstance(pairs, list):
        raise ValueError(f"'overlap' pairs must be a list of [A, B, EPS]; got {_kind(pairs)}")
    clean = []
    for k, entry in enumerate(pairs):
        ok = isinstance(entry, list) and len(entry) == 3
        ok = ok and isinstance(entry[0], str) and isinstance(entry[1], str)
        ok = ok and not isinstance(entry[2], bool) and isinstance(entry[2], int | float)
        if not ok:
            raise ValueError(f"'overlap' pair {k} must be [A, B, EPS]; got {_show(entry)}")
        clean.append((entry[0], entry[1], float(entry[2])))
    return Overlap(float(default), tuple(clean))


def _assembly(
    doc: Any,
    source: str,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
    folder: Path | None = None,
    overlap_default: float | None = None,
) -> Assembly:
    """Validate a decoded document and build the assembly (``overlap_default``: the overlap
    of every pair the file does not list, instead of the file's default)."""
    if not isinstance(doc, _Object):
        raise _fail(source, f"the document must be a JSON object; got {_kind(doc)}")
    try:
        _format_version(doc)
        _check_keys(doc, TOP_KEYS, _LATER_TOP, "")
        dimension = _dimension(doc)
        name = doc.get("name", default_name(source))
        if not isinstance(name, str):
            raise ValueError(f"'name' must be a string; got {_kind(name)}")
        base = doc.get("base")
        if base is not None and not isinstance(base, str):
            raise ValueError(f"'base' must be the name of a part; got {_kind(base)}")
        if "parts" not in doc:
            raise ValueError("'parts' is missing")
        raw_parts = doc["parts"]
        if not isinstance(raw_parts, list) or not raw_parts:
            raise ValueError(f"'parts' must be a non-empty list of parts; got {_show(raw_parts)}")
        groups = _groups(doc)
        overlap = _overlap(doc)
        if overlap_default is not None:
            overlap = Overlap(overlap_default, overlap.pairs)
    except ValueError as exc:
        raise _fail(source, str(exc)) from None
    check_count(len(raw_parts), limits, "max_parts", f"{source}: 'parts'", "parts")
    parts = []
    for i, raw in enumerate(raw_parts):
        if budget is not None:
            budget.check()
        parts.append(_part(raw, i, source, dimension, limits, budget, folder))
    return make_assembly(
        name, dimension, parts, base, groups, source=source, overlap=overlap, budget=budget
    )


# ---------------------------------------------------------------------------------------------
# public API


def loads_json(
    text: str,
    source: str = "<string>",
    *,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
    folder: PathLike | None = None,
    overlap: float | None = None,
) -> Assembly:
    """Read an assembly from the text of a format-1 JSON assembly file.

    Parameters
    ----------
    text : str
        The document.
    source : str
        Where the text came from; it starts every error message and becomes
        ``Assembly.source``.
    limits : Limits
        Nesting, digits, coordinates, parts, vertices (:mod:`assemblyplan.io.limits`).
    budget : Budget or None
        Checked between parts (and inside them); :class:`~assemblyplan.budget.Exhausted`
        propagates.
    folder : str or os.PathLike or None
        The folder relative ``mesh`` paths are resolved in (:func:`load_json` gives the file's
        folder); without it a relative mesh path is an error.
    overlap : float or None
        The interpenetration depth allowed for every pair the file's ``"overlap"`` does not
        list (paper §6, file units), instead of the file's default (the ``--overlap`` flag).

    Returns
    -------
    Assembly
        Validated: in 2D ccw exterior rings starting at their lexicographically least vertex, cw
        holes and convex pieces; in 3D each piece as the corners of its hull (sorted
        lexicographically; a box as its 8 corners); and no two parts whose interiors overlap.

    Raises
    ------
    InputError
        Any fault of the document, naming the source, the part and the fault, or a limit
        exceeded.

    Examples
    --------
    >>> two = '''{"format": 1, "name": "two", "dimension": 2, "base": "B", "parts": [
    ...     {"name": "A", "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]},
    ...     {"name": "B", "polygon": [[1, 0], [2, 0], [2, 1], [1, 1]]}]}'''
    >>> asm = loads_json(two)
    >>> asm.name, asm.names, asm.base, asm.part("B").polygons[0].area
    ('two', ('A', 'B'), 'B', 1.0)

    Touching is legal; overlapping is not, and a literal ``NaN`` is refused:

    >>> loads_json(two.replace("[[1, 0], [2, 0]", "[[0.5, 0], [2, 0]"), source="t")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: t: parts overlap in the given placement: A and B (area 0.25) ...
    >>> loads_json(two.replace("[1, 1], [0, 1]]", "[1, NaN], [0, 1]]"), "t")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: t: part 'A': the polygon point 2 has the coordinate NaN; ...

    In 3D, overlaps are reported by volume and bad pieces by part and index:

    >>> boxes = '''{"format": 1, "dimension": 3, "parts": [
    ...     {"name": "A", "boxes": [[0, 0, 0, 2, 2, 2]]},
    ...     {"name": "B", "boxes": [[1, 1, 1, 3, 3, 3]]}]}'''
    >>> loads_json(boxes, "b")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: b: parts overlap in the given placement: A and B (volume 1) ...

    unless the file allows that depth (paper §6, ``"overlap"``: a number for every pair, or a
    default and pairs):

    >>> loads_json(boxes.replace('"parts"', '"overlap": {"pairs": [["A", "B", 1]]}, "parts"'),
    ...            "b").overlap.eps("B", "A")
    1.0
    >>> loads_json(boxes.replace("1, 1, 1, 3, 3, 3", "2, 0, 0, 3, 2, 0"), "b")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: b: part 'B': box 0: zmin 0 is not less than zmax 0 (...)
    """
    if not isinstance(text, str):
        raise InputError(f"{source}: expected the document as text; got {type(text).__name__}")
    if len(text) > limits.max_bytes:
        raise InputError(
            f"{source}: the document is larger than the limit of {limits.max_bytes} bytes "
            "(max_bytes)"
        )
    where = None if folder is None else Path(folder)
    return _assembly(_decode(text, source, limits), source, limits, budget, where, overlap)


def load_json(
    path: PathLike,
    *,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
    overlap: float | None = None,
) -> Assembly:
    """Read a format-1 JSON assembly file (see :func:`loads_json`).

    Parameters
    ----------
    path : str or os.PathLike
        The file, UTF-8 encoded.
    limits : Limits
        See :func:`loads_json`; ``max_bytes`` bounds the file.
    budget, overlap
        See :func:`loads_json`.

    Returns
    -------
    Assembly
        With ``source`` set to ``str(path)``; its name defaults to the file's stem.

    Raises
    ------
    InputError
        A missing or unreadable file, or any fault of the document; every message starts with
        the path.
    """
    source = str(path)
    data = read_source(path, limits)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{source}: not UTF-8 text (byte {exc.start})") from None
    return loads_json(
        text, source, limits=limits, budget=budget, folder=Path(path).parent, overlap=overlap
    )


def dump_json(assembly: Assembly, meshes: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The format-1 document of an assembly, as plain python data.

    Parameters
    ----------
    assembly : Assembly
        Planar with each part given as one polygon (as every planar part read by this package
        is), or spatial.
    meshes : mapping of str to str, optional
        Spatial parts to write as ``{"name": ..., "mesh": path}`` instead of their convex
        pieces (the path as it should appear in the file: relative to the file's folder).

    Returns
    -------
    dict
        ``format``, ``name``, ``dimension``, ``base``, ``groups`` and ``overlap`` (when there
        are any) and
        ``parts``. A planar part has ``name``, ``polygon`` and ``holes`` (when there are any),
        a spatial part ``name`` and ``convex_pieces`` (boxes too are written as their corners);
        the coordinates are the normalised ones of the assembly, so loading the result gives
        the same arrays.

    Raises
    ------
    InputError
        A planar part that is not a single polygon.

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> asm = make_assembly("one", 2, [planar_part("A", [[0, 0], [0, 1], [1, 0]])])
    >>> doc = dump_json(asm)
    >>> doc["format"], doc["name"], doc["dimension"], doc["base"]
    (1, 'one', 2, 'A')
    >>> doc["parts"]
    [{'name': 'A', 'polygon': [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]}]
    """
    where = assembly.source or assembly.name
    parts: list[dict[str, Any]] = []
    for part in assembly.parts:
        if assembly.dimension == 3:
            if meshes is not None and part.name in meshes:
                parts.append({"name": part.name, "mesh": meshes[part.name]})
                continue
            parts.append({"name": part.name, "convex_pieces": [p.tolist() for p in part.pieces]})
            continue
        if part.dimension != 2 or len(part.polygons) != 1:
            raise InputError(
                f"{where}: part {part.name!r}: format {FORMAT} holds one polygon per part; "
                f"this part has {len(part.polygons)}"
            )
        poly = part.polygons[0]
        entry: dict[str, Any] = {"name": part.name, "polygon": poly.exterior.tolist()}
        if poly.holes:
            entry["holes"] = [h.tolist() for h in poly.holes]
        parts.append(entry)
    doc: dict[str, Any] = {
        "format": FORMAT,
        "name": assembly.name,
        "dimension": assembly.dimension,
        "base": assembly.base,
    }
    if assembly.groups:
        doc["groups"] = [list(g) for g in assembly.groups]
    ov = assembly.overlap
    if ov.nonzero:
        doc["overlap"] = (
            {"default": ov.default, "pairs": [list(p) for p in ov.pairs]}
            if ov.pairs
            else ov.default
        )
    doc["parts"] = parts
    return doc


def _text(doc: dict[str, Any]) -> str:
    """The document as JSON text: one line per part, so files stay readable and diffable."""
    lines = ["{"]
    for key, value in doc.items():
        if key == "parts":
            continue
        lines.append(f"  {json.dumps(key)}: {json.dumps(value, ensure_ascii=False)},")
    rows = [f"    {json.dumps(p, ensure_ascii=False)}" for p in doc["parts"]]
    lines.append('  "parts": [')
    lines.append(",\n".join(rows))
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def save_json(assembly: Assembly, path: PathLike, meshes: Mapping[str, str] | None = None) -> None:
    """Write ``assembly`` to ``path`` as a format-1 JSON assembly file (see :func:`dump_json`;
    ``meshes``: parts written as paths of mesh files).

    Coordinates are written with python's shortest round-trip float representation, so
    :func:`load_json` gives back the same polygons (3D: the same piece corners) exactly.

    Raises
    ------
    InputError
        The assembly cannot be written in format 1, or the file cannot be written.
    """
    text = _text(dump_json(assembly, meshes))
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot write ({exc.strerror or exc})") from None
