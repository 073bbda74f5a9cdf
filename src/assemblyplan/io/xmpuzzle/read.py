"""Parsing a BurrTools ``.xmpuzzle`` file (gzip or plain XML) into a :class:`Puzzle`.

:func:`parse_xmpuzzle` reads bytes or text, :func:`read_xmpuzzle` a file. The bytes are
gunzipped when they start with gzip's magic number and decoded as UTF-8, else latin-1; only the
cube grid (``gridType`` 0) is read. Every fault of a file is an
:class:`~assemblyplan.errors.InputError` whose message starts with the file and names the shape,
problem, solution or piece and the fault: broken gzip or XML, a missing or non-integer
attribute, a voxel text of the wrong length or with a bad character, an unknown shape id, an
orientation out of range, a wrong number of placements, an inconsistent separation tree.

Reading snaps no coordinate (every number of the file is an integer), so it takes no
:class:`~assemblyplan.tolerance.Tolerance`.

Conventions chosen here:

- An old-style unplaced piece (orientation 255, :data:`UNPLACED_OLD`) reads as unplaced, like
  the newer ``x``.
- Nested ``<group group count/>`` entries give the first ``count`` copies of the shape to the
  first group, the next ones to the next group; the remaining copies are in group 0 (none).

Examples
--------
>>> from assemblyplan.io.xmpuzzle.read import parse_xmpuzzle
>>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1" name="Cube">#</voxel>'
...     '</shapes><problems><problem><shapes><shape id="0" count="2"/></shapes><solutions>'
...     '<solution><assembly>0 0 0 0 0 0 1 255</assembly></solution></solutions></problem>'
...     '</problems></puzzle>', "cube.xmpuzzle")
>>> p.shapes[0].label, [piece.copy for piece in p.problems[0].pieces]
('Cube', [0, 1])
>>> p.problems[0].solutions[0].placements
(Placement(x=0, y=0, z=0, t=0), None)
"""

from __future__ import annotations

import gzip
import re
import xml.etree.ElementTree as ET
import zlib

import numpy as np

from assemblyplan.io.assembly_json import PathLike, read_source
from assemblyplan.io.burr_orientations import ORIENTATIONS
from assemblyplan.io.xmpuzzle.model import (
    FREED,
    Piece,
    Placement,
    Problem,
    Puzzle,
    Separation,
    Shape,
    Solution,
    fail,
    info_tree,
    readonly,
)

__all__ = ["UNPLACED_OLD", "parse_xmpuzzle", "read_xmpuzzle"]

UNPLACED_OLD = 255
"""The orientation number old BurrTools files write for an unplaced piece."""

_GRIDS = {
    0: "cubes",
    1: "triangular prisms",
    2: "spheres",
    3: "rhombic dodecahedra",
    4: "tetrahedra-octahedra",
}
_CELL = re.compile(r"([_#+])(\d*)")
_GZIP_MAGIC = b"\x1f\x8b"


# ---------------------------------------------------------------------------------------------
# parsing helpers


def _int(text: str, where: str, what: str) -> int:
    try:
        return int(text.strip())
    except ValueError:
        raise fail(where, f"{what} must be an integer; got {text!r}") from None


def _attr(elem: ET.Element, name: str, where: str, default: int | None = None) -> int:
    raw = elem.get(name)
    if raw is None or raw.strip() == "":
        if default is None:
            raise fail(where, f"<{elem.tag}> has no attribute {name!r}")
        return default
    return _int(raw, where, f"attribute {name!r} of <{elem.tag}>")


def _ints(text: str | None, where: str, what: str) -> list[int]:
    out = []
    for token in (text or "").split():
        out.append(_int(token, where, f"every number of {what}"))
    return out


def decode_text(data: bytes | str, source: str) -> tuple[ET.Element, str]:
    """The root element and the encoding (``"utf-8"`` or ``"latin-1"``) of a file's bytes."""
    if isinstance(data, str):
        text, encoding = data, "utf-8"
    else:
        if data[:2] == _GZIP_MAGIC:
            try:
                data = gzip.decompress(data)
            except (OSError, EOFError, zlib.error) as exc:
                raise fail(source, f"not a valid gzip file ({exc})") from None
        try:
            text, encoding = data.decode("utf-8-sig"), "utf-8"
        except UnicodeDecodeError:
            text, encoding = data.decode("latin-1"), "latin-1"
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise fail(source, f"not well-formed XML ({exc})") from None
    if root.tag != "puzzle":
        raise fail(source, f"not a BurrTools puzzle: the root element is <{root.tag}>")
    return root, encoding


def _grid(root: ET.Element, source: str) -> None:
    grid = root.find("gridType")
    kind = 0 if grid is None else _attr(grid, "type", source, default=0)
    if kind != 0:
        name = _GRIDS.get(kind, "unknown")
        raise fail(
            source,
            f"unsupported grid: gridType {kind} ({name}); only the cube grid (type 0) is read",
        )


def _shape(elem: ET.Element, index: int, source: str) -> Shape:
    name = elem.get("name", "")
    where = f"{source}: shape {index}" + (f" {name!r}" if name else "")
    kind = _attr(elem, "type", where, default=0)
    if kind != 0:
        raise fail(where, f"unsupported grid: voxel type {kind}; only cubes (type 0) are read")
    size = tuple(_attr(elem, axis, where) for axis in "xyz")
    if min(size) < 0:
        raise fail(where, f"negative size {size}")
    hotspot = tuple(_attr(elem, f"h{axis}", where, default=0) for axis in "xyz")
    text = "".join((elem.text or "").split())
    kinds: list[str] = []
    colors: list[int] = []
    pos = 0
    while pos < len(text):
        m = _CELL.match(text, pos)
        if m is None:
            raise fail(
                where, f"the voxel text has {text[pos]!r} at position {pos} (expected _ # +)"
            )
        kinds.append(m.group(1))
        colors.append(int(m.group(2) or 0))
        pos = m.end()
    sx, sy, sz = size
    if len(kinds) != sx * sy * sz:
        raise fail(
            where,
            f"the voxel text has {len(kinds)} cells; "
            f"expected x*y*z = {sx}*{sy}*{sz} = {sx * sy * sz}",
        )
    filled, color, optional = [], [], []
    for i, (k, c) in enumerate(zip(kinds, colors, strict=True)):
        cell = (i % sx, (i // sx) % sy, i // (sx * sy))
        if k == "#":
            filled.append(cell)
            color.append(c)
        elif k == "+":
            optional.append(cell)
    return Shape(
        index,
        name,
        (sx, sy, sz),
        (hotspot[0], hotspot[1], hotspot[2]),
        readonly(filled, (3,)),
        readonly(color),
        readonly(optional, (3,)),
    )


def _pieces(elem: ET.Element, where: str, n_shapes: int) -> tuple[Piece, ...]:
    pieces: list[Piece] = []
    copies: dict[int, int] = {}
    listed = elem.find("shapes")
    for k, entry in enumerate([] if listed is None else listed.findall("shape")):
        here = f"{where}: shape entry {k}"
        sid = _attr(entry, "id", here)
        if not 0 <= sid < n_shapes:
            raise fail(here, f"unknown shape id {sid} (the file has {n_shapes} shapes)")
        if entry.get("count") is not None:
            count = _attr(entry, "count", here)
        else:
            count = _attr(entry, "max", here, default=1)
        if count < 0:
            raise fail(here, f"negative count {count}")
        group = _attr(entry, "group", here, default=0)
        groups = [group] * count
        if group == 0:
            groups = []
            for split in entry.findall("group"):
                gid = _attr(split, "group", here)
                groups += [gid] * _attr(split, "count", here)
            if len(groups) > count:
                raise fail(
                    here, f"its <group> entries hold {len(groups)} copies; the shape has {count}"
                )
            groups += [0] * (count - len(groups))
        for g in groups:
            copy = copies.get(sid, 0)
            copies[sid] = copy + 1
            pieces.append(Piece(len(pieces), sid, copy, g))
    return tuple(pieces)


def _placements(text: str | None, where: str, n_pieces: int) -> tuple[Placement | None, ...]:
    tokens = (text or "").split()
    out: list[Placement | None] = []
    pos = 0
    while pos < len(tokens):
        here = f"{where}: piece {len(out)}"
        if tokens[pos].lower() == "x":
            out.append(None)
            pos += 1
            continue
        if pos + 4 > len(tokens):
            raise fail(here, f"incomplete placement {' '.join(tokens[pos:])!r} (expected x y z t)")
        x, y, z, t = (_int(s, here, "a placement") for s in tokens[pos : pos + 4])
        pos += 4
        if t == UNPLACED_OLD:
            out.append(None)
            continue
        if not 0 <= t < len(ORIENTATIONS):
            raise fail(here, f"orientation {t} is out of range 0..{len(ORIENTATIONS) - 1}")
        out.append(Placement(x, y, z, t))
    if len(out) != n_pieces:
        raise fail(
            where,
            f"wrong number of placements: {len(out)} given, the problem has {n_pieces} pieces",
        )
    return tuple(out)


def _separation(elem: ET.Element, where: str, n_pieces: int) -> Separation:
    listed = elem.find("pieces")
    if listed is None:
        raise fail(where, "<pieces> is missing")
    count = _attr(listed, "count", where)
    pieces = _ints(listed.text, where, "<pieces>")
    if len(pieces) != count:
        raise fail(where, f"<pieces count={count!r}> lists {len(pieces)} pieces")
    bad = [p for p in pieces if not 0 <= p < n_pieces]
    if bad:
        raise fail(where, f"<pieces> names piece {bad[0]}; the problem has {n_pieces} pieces")
    if len(set(pieces)) != len(pieces):
        raise fail(where, "<pieces> lists a piece twice")
    states = []
    for k, state in enumerate(elem.findall("state")):
        rows = []
        for axis in ("dx", "dy", "dz"):
            e = state.find(axis)
            if e is None:
                raise fail(where, f"state {k}: <{axis}> is missing")
            values = _ints(e.text, where, f"state {k} <{axis}>")
            if len(values) != count:
                raise fail(
                    where, f"state {k}: <{axis}> has {len(values)} numbers; expected {count}"
                )
            rows.append(values)
        states.append(np.array(rows, dtype=np.int64).T.reshape(count, 3))
    if not states:
        raise fail(where, "no <state>")
    children: dict[str, Separation] = {}
    subs = elem.findall("separation")
    if subs:
        freed = np.any(np.abs(states[-1]) > FREED, axis=1)
        sides = {
            "removed": {p for p, f in zip(pieces, freed, strict=True) if f},
            "left": {p for p, f in zip(pieces, freed, strict=True) if not f},
        }
        if not sides["removed"] or not sides["left"]:
            raise fail(where, "has sub-separations but its last state does not split the pieces")
        for sub in subs:
            kind = sub.get("type", "")
            if kind not in sides:
                raise fail(where, f"a sub-separation has type {kind!r} (expected removed or left)")
            if kind in children:
                raise fail(where, f"more than one {kind!r} sub-separation")
            child = _separation(sub, f"{where}.{kind}", n_pieces)
            if set(child.pieces) != sides[kind]:
                raise fail(
                    f"{where}.{kind}",
                    f"lists pieces {sorted(child.pieces)}; the last state of its parent "
                    f"{'frees' if kind == 'removed' else 'leaves'} {sorted(sides[kind])}",
                )
            children[kind] = child
    return Separation(
        tuple(pieces), np.array(states), children.get("removed"), children.get("left")
    )


def _separation_info(text: str | None, where: str) -> tuple[int, ...]:
    values = _ints(text, where, "<separationInfo>")
    if any(v < 0 for v in values):
        raise fail(where, "<separationInfo> has a negative number")
    try:
        _, end = info_tree(values)
    except ValueError as exc:
        raise fail(where, f"<separationInfo>: {exc}") from None
    if end != len(values):
        raise fail(where, f"<separationInfo> has {len(values) - end} numbers after its tree")
    return tuple(values)


def _problem(elem: ET.Element, index: int, source: str, n_shapes: int) -> Problem:
    name = elem.get("name", "")
    where = f"{source}: problem {index}" + (f" {name!r}" if name else "")
    pieces = _pieces(elem, where, n_shapes)
    result_elem = elem.find("result")
    result = None
    if result_elem is not None:
        result = _attr(result_elem, "id", where)
        if not 0 <= result < n_shapes:
            raise fail(where, f"<result> names unknown shape id {result} ({n_shapes} shapes)")
    solutions = []
    listed = elem.find("solutions")
    for k, sol in enumerate([] if listed is None else listed.findall("solution")):
        here = f"{where}: solution {k}"
        assembly = sol.find("assembly")
        if assembly is None:
            raise fail(here, "<assembly> is missing")
        placements = _placements(assembly.text, here, len(pieces))
        sep_elem = sol.find("separation")
        sep = (
            None if sep_elem is None else _separation(sep_elem, f"{here}: separation", len(pieces))
        )
        if sep is not None:
            placed = {i for i, p in enumerate(placements) if p is not None}
            if set(sep.pieces) != placed:
                raise fail(
                    f"{here}: separation",
                    f"lists pieces {sorted(sep.pieces)}; the placed pieces are {sorted(placed)}",
                )
        info_elem = sol.find("separationInfo")
        info = None if info_elem is None else _separation_info(info_elem.text, here)
        solutions.append(Solution(k, placements, sep, info))
    return Problem(index, name, pieces, result, tuple(solutions))


# ---------------------------------------------------------------------------------------------
# reading


def parse_xmpuzzle(data: bytes | str, source: str = "<string>") -> Puzzle:
    """Read a puzzle from the bytes (gzip or plain XML) or the text of a ``.xmpuzzle`` file.

    Parameters
    ----------
    data : bytes or str
        The file's bytes (gzip-compressed or not; UTF-8, else latin-1) or its decoded text.
    source : str
        Where the data came from; it starts every error message.

    Returns
    -------
    Puzzle

    Raises
    ------
    InputError
        Broken gzip or XML, a grid other than cubes, a missing or non-integer attribute, a
        voxel text of the wrong length or with a bad character, an unknown shape id, an
        orientation out of range, a wrong number of placements, an inconsistent separation
        tree; naming the shape / problem / solution / piece.

    Examples
    --------
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="2" y="2" z="1">#_+#1</voxel></shapes>'
    ...                    '</puzzle>')
    >>> s = p.shapes[0]
    >>> s.size, s.cells.tolist(), s.colors.tolist(), s.optional.tolist(), p.problems
    ((2, 2, 1), [[0, 0, 0], [1, 1, 0]], [0, 1], [[0, 1, 0]], ())
    >>> parse_xmpuzzle('<puzzle><shapes><voxel x="2" y="2" z="1">#_#</voxel></shapes></puzzle>')
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: <string>: shape 0: the voxel text has 3 cells; expected \
x*y*z = 2*2*1 = 4
    >>> parse_xmpuzzle(b"\\x1f\\x8bnot gzip", "b.xmpuzzle")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: b.xmpuzzle: not a valid gzip file (...)
    """
    root, _ = decode_text(data, source)
    _grid(root, source)
    shapes_elem = root.find("shapes")
    voxels = [] if shapes_elem is None else shapes_elem.findall("voxel")
    shapes = tuple(_shape(v, i, source) for i, v in enumerate(voxels))
    problems_elem = root.find("problems")
    problem_elems = [] if problems_elem is None else problems_elem.findall("problem")
    problems = tuple(_problem(e, i, source, len(shapes)) for i, e in enumerate(problem_elems))
    comment_elem = root.find("comment")
    comment = "" if comment_elem is None else (comment_elem.text or "")
    return Puzzle(source, shapes, problems, comment)


def read_xmpuzzle(path: PathLike) -> Puzzle:
    """Read a BurrTools ``.xmpuzzle`` file (see :func:`parse_xmpuzzle`).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    Puzzle
        With ``source`` set to ``str(path)``.

    Raises
    ------
    InputError
        A missing or unreadable file, or any fault of its content; every message starts with
        the path.

    Examples
    --------
    >>> read_xmpuzzle("/nonexistent/p.xmpuzzle")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: /nonexistent/p.xmpuzzle: no such file
    """
    return parse_xmpuzzle(read_source(path), str(path))
