"""Parsing a BurrTools ``.xmpuzzle`` file (gzip or plain XML) into a :class:`Puzzle`.

:func:`parse_xmpuzzle` reads bytes or text, :func:`read_xmpuzzle` a file. The bytes are
gunzipped when they start with gzip's magic number and decoded as UTF-8, else latin-1; only the
cube grid (``gridType`` 0) is read. Every fault of a file is an
:class:`~assemblyplan.errors.InputError` whose message starts with the file and names the shape,
problem, solution or piece and the fault: broken gzip or XML, a missing or non-integer
attribute, a voxel text of the wrong length or with a bad character, an unknown shape id, an
orientation out of range, a wrong number of placements, an inconsistent separation tree.

Reading snaps no coordinate (every number of the file is an integer), so it takes no
:class:`~assemblyplan.tolerance.Tolerance`. It takes the limits of :mod:`assemblyplan.io.limits`:
gzip is inflated in chunks and stops at ``max_bytes``, the XML is parsed incrementally (nesting,
elements), every integer has at most ``max_digits`` digits and fits in 64 bits, positions are
within ``max_coordinate``, a shape's grid (and all shapes' together) within ``max_cells``, a
problem's pieces within ``max_parts`` (checked on the copy counts, before any copy is made),
and counts are not negative. Separation trees are read without recursion.

Conventions chosen here:

- An old-style unplaced piece (orientation 255, :data:`UNPLACED_OLD`) reads as unplaced, like
  the newer ``x``.
- A piece range ``min``..``max`` gives ``max`` pieces; a solution leaves the ones it does not
  use unplaced.
- A ``<solution>`` without ``<assembly>`` (BurrTools may keep only its ``<separationInfo>``)
  is read with every piece unplaced and ``Solution.has_assembly`` false; it is refused when it
  is assembled, not when the file is read.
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

import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from assemblyplan.budget import Budget
from assemblyplan.io.assembly_json import PathLike, read_source
from assemblyplan.io.burr_orientations import ORIENTATIONS
from assemblyplan.io.limits import (
    DEFAULT_LIMITS,
    INT64_MAX,
    INT64_MIN,
    Limits,
    digit_count,
    gunzip_capped,
    parse_xml,
)
from assemblyplan.io.xmpuzzle.model import (
    FREED,
    IntArray,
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
_GZIP_MAGIC = b"\x1f\x8b"
_COLOUR_DIGITS = 18  # a colour number of more digits would not fit in int64
_IS_SYMBOL = np.isin(np.arange(256), [ord("_"), ord("#"), ord("+")])
_IS_DIGIT = np.isin(np.arange(256), np.arange(ord("0"), ord("9") + 1))


# ---------------------------------------------------------------------------------------------
# parsing helpers


def _int(text: str, where: str, what: str, limits: Limits = DEFAULT_LIMITS) -> int:
    """An integer of the file: at most ``max_digits`` digits and within int64."""
    s = text.strip()
    if len(s) > limits.max_digits:
        n = digit_count(s)
        if n > limits.max_digits:
            raise fail(
                where,
                f"{what} has {n} digits ({s[:20]}...); the limit is {limits.max_digits} "
                "(max_digits)",
            )
    try:
        value = int(s)
    except ValueError:
        shown = text if len(text) <= 40 else text[:37] + "..."
        raise fail(where, f"{what} must be an integer; got {shown!r}") from None
    if not INT64_MIN <= value <= INT64_MAX:
        raise fail(where, f"{what} is {value}, outside the 64-bit integers")
    return value


def _attr(
    elem: ET.Element,
    name: str,
    where: str,
    default: int | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> int:
    raw = elem.get(name)
    if raw is None or raw.strip() == "":
        if default is None:
            raise fail(where, f"<{elem.tag}> has no attribute {name!r}")
        return default
    return _int(raw, where, f"attribute {name!r} of <{elem.tag}>", limits)


def _ints(text: str | None, where: str, what: str, limits: Limits = DEFAULT_LIMITS) -> list[int]:
    return [_int(t, where, f"every number of {what}", limits) for t in (text or "").split()]


def _coordinates(values: Any, where: str, what: str, limits: Limits) -> None:
    """Refuse positions beyond ``max_coordinate``."""
    arr = np.asarray(values, dtype=np.int64)
    if arr.size and int(np.abs(arr).max()) > limits.max_coordinate:
        raise fail(
            where,
            f"{what} has the coordinate {int(arr.flat[np.abs(arr).argmax()])}, too large: the "
            f"limit is {limits.max_coordinate:g} in absolute value (max_coordinate)",
        )


def decode_text(
    data: bytes | str,
    source: str,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> tuple[ET.Element, str]:
    """The root element and the encoding (``"utf-8"`` or ``"latin-1"``) of a file's bytes.

    Gzip is inflated in chunks up to ``max_bytes``; the XML is parsed incrementally under
    ``max_elements`` and a nesting of ``max(max_nesting, max_parts + 16)`` (a separation tree
    nests once per level, and has fewer levels than pieces).
    """
    if len(data) > limits.max_bytes:
        raise fail(source, f"larger than the limit of {limits.max_bytes} bytes (max_bytes)")
    if isinstance(data, str):
        text, encoding = data, "utf-8"
    else:
        if data[:2] == _GZIP_MAGIC:
            data = gunzip_capped(data, source, limits, budget)
        try:
            text, encoding = data.decode("utf-8-sig"), "utf-8"
        except UnicodeDecodeError:
            text, encoding = data.decode("latin-1"), "latin-1"
    del data
    nesting = max(limits.max_nesting, limits.max_parts + 16)
    try:
        root = parse_xml(text, source, limits, budget, nesting=nesting)
    except ET.ParseError as exc:
        raise fail(source, f"not well-formed XML ({exc})") from None
    if root.tag != "puzzle":
        raise fail(source, f"not a BurrTools puzzle: the root element is <{root.tag}>")
    return root, encoding


def _grid(root: ET.Element, source: str, limits: Limits = DEFAULT_LIMITS) -> None:
    grid = root.find("gridType")
    kind = 0 if grid is None else _attr(grid, "type", source, 0, limits)
    if kind != 0:
        name = _GRIDS.get(kind, "unknown")
        raise fail(
            source,
            f"unsupported grid: gridType {kind} ({name}); only the cube grid (type 0) is read",
        )


def _voxel_text(text: str, where: str) -> tuple[IntArray, IntArray, IntArray]:
    """``(cell index, kind code, colour)`` of every cell of a voxel text (no whitespace).

    A cell is ``_``, ``#`` or ``+``, optionally followed by a colour number (vectorised: a
    shape may have millions of cells).
    """
    try:
        codes: Any = np.frombuffer(text.encode("ascii"), dtype=np.uint8)
    except UnicodeEncodeError as exc:
        raise fail(
            where,
            f"the voxel text has {text[exc.start]!r} at position {exc.start} (expected _ # +)",
        ) from None
    is_symbol = _IS_SYMBOL[codes]
    is_digit = _IS_DIGIT[codes]
    bad = ~(is_symbol | is_digit)
    if len(codes) and is_digit[0]:
        bad[0] = True
    if bad.any():
        pos = int(np.argmax(bad))
        raise fail(where, f"the voxel text has {text[pos]!r} at position {pos} (expected _ # +)")
    del bad
    starts = np.flatnonzero(is_symbol)
    colours = np.zeros(len(starts), dtype=np.int64)
    if is_digit.any():
        owner = np.cumsum(is_symbol, dtype=np.int32)[is_digit] - 1  # the cell of each digit
        digit_at = np.flatnonzero(is_digit)
        ends = np.append(starts[1:], len(codes))  # one past each cell's text
        place = ends[owner] - 1 - digit_at  # the digit's power of ten
        del digit_at, ends
        if int(place.max()) >= _COLOUR_DIGITS:
            cell = int(owner[np.argmax(place)])
            raise fail(
                where,
                f"the voxel text has a colour number of more than {_COLOUR_DIGITS} digits at "
                f"position {int(starts[cell])}",
            )
        values = codes[is_digit].astype(np.int64) - ord("0")
        tens = place > 0  # most colours have one digit
        values[tens] *= 10 ** place[tens].astype(np.int64)
        first = np.flatnonzero(np.diff(owner, prepend=-1))  # each coloured cell's first digit
        colours[owner[first]] = np.add.reduceat(values, first)
    return starts, codes[starts].astype(np.int64), colours


def _shape(
    elem: ET.Element,
    index: int,
    source: str,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> Shape:
    name = elem.get("name", "")
    where = f"{source}: shape {index}" + (f" {name!r}" if name else "")
    kind = _attr(elem, "type", where, 0, limits)
    if kind != 0:
        raise fail(where, f"unsupported grid: voxel type {kind}; only cubes (type 0) are read")
    size = tuple(_attr(elem, axis, where, None, limits) for axis in "xyz")
    if min(size) < 0:
        raise fail(where, f"negative size {size}")
    sx, sy, sz = size
    if sx * sy * sz > limits.max_cells:
        raise fail(
            where,
            f"x*y*z = {sx}*{sy}*{sz} = {sx * sy * sz} grid cells; the limit is "
            f"{limits.max_cells} (max_cells)",
        )
    hotspot = tuple(_attr(elem, f"h{axis}", where, 0, limits) for axis in "xyz")
    _coordinates(hotspot, where, "the hotspot", limits)
    text = "".join((elem.text or "").split())
    if budget is not None:
        budget.check()
    _, kinds, colours = _voxel_text(text, where)
    if budget is not None:
        budget.check()
    if len(kinds) != sx * sy * sz:
        raise fail(
            where,
            f"the voxel text has {len(kinds)} cells; "
            f"expected x*y*z = {sx}*{sy}*{sz} = {sx * sy * sz}",
        )

    def cells(mask: Any) -> IntArray:
        i = np.flatnonzero(mask).astype(np.int64)
        if len(i) == 0:
            return readonly(np.zeros((0, 3), dtype=np.int64))
        return readonly(np.stack([i % sx, (i // sx) % sy, i // (sx * sy)], axis=1))

    filled = kinds == ord("#")
    return Shape(
        index,
        name,
        (sx, sy, sz),
        (hotspot[0], hotspot[1], hotspot[2]),
        cells(filled),
        readonly(colours[filled]),
        cells(kinds == ord("+")),
    )


def _pieces(
    elem: ET.Element,
    where: str,
    n_shapes: int,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> tuple[Piece, ...]:
    pieces: list[Piece] = []
    copies: dict[int, int] = {}
    listed = elem.find("shapes")
    for k, entry in enumerate([] if listed is None else listed.findall("shape")):
        if budget is not None:
            budget.check()
        here = f"{where}: shape entry {k}"
        sid = _attr(entry, "id", here, None, limits)
        if not 0 <= sid < n_shapes:
            raise fail(here, f"unknown shape id {sid} (the file has {n_shapes} shapes)")
        if entry.get("count") is not None:
            count = _attr(entry, "count", here, None, limits)
        else:
            count = _attr(entry, "max", here, 1, limits)
        if count < 0:
            raise fail(here, f"negative count {count}")
        if len(pieces) + count > limits.max_parts:
            raise fail(
                here,
                f"{count} copies make {len(pieces) + count} pieces; the limit is "
                f"{limits.max_parts} (max_parts)",
            )
        group = _attr(entry, "group", here, 0, limits)
        if group < 0:
            raise fail(here, f"negative group {group}")
        groups = [group] * count
        if group == 0:
            splits = []
            for split in entry.findall("group"):
                gid = _attr(split, "group", here, None, limits)
                n = _attr(split, "count", here, None, limits)
                if gid < 0:
                    raise fail(here, f"<group> has the negative group {gid}")
                if n < 0:
                    raise fail(here, f"<group group={gid!r}> has the negative count {n}")
                splits.append((gid, n))
            held = sum(n for _, n in splits)
            if held > count:
                raise fail(here, f"its <group> entries hold {held} copies; the shape has {count}")
            groups = [gid for gid, n in splits for _ in range(n)]
            groups += [0] * (count - len(groups))
        for g in groups:
            copy = copies.get(sid, 0)
            copies[sid] = copy + 1
            pieces.append(Piece(len(pieces), sid, copy, g))
    return tuple(pieces)


def _placements(
    text: str | None, where: str, n_pieces: int, limits: Limits = DEFAULT_LIMITS
) -> tuple[Placement | None, ...]:
    tokens = (text or "").split()
    out: list[Placement | None] = []
    pos = 0
    while pos < len(tokens):
        here = f"{where}: piece {len(out)}"
        if len(out) >= n_pieces:
            break  # reported below, with the count
        if tokens[pos].lower() == "x":
            out.append(None)
            pos += 1
            continue
        if pos + 4 > len(tokens):
            raise fail(here, f"incomplete placement {' '.join(tokens[pos:])!r} (expected x y z t)")
        x, y, z, t = (_int(s, here, "a placement", limits) for s in tokens[pos : pos + 4])
        pos += 4
        if t == UNPLACED_OLD:
            out.append(None)
            continue
        if not 0 <= t < len(ORIENTATIONS):
            raise fail(here, f"orientation {t} is out of range 0..{len(ORIENTATIONS) - 1}")
        _coordinates((x, y, z), here, "the placement", limits)
        out.append(Placement(x, y, z, t))
    if len(out) != n_pieces or pos < len(tokens):
        given = len(out) + _placement_count(tokens[pos:])
        raise fail(
            where,
            f"wrong number of placements: {given} given, the problem has {n_pieces} pieces",
        )
    return tuple(out)


def _placement_count(tokens: list[str]) -> int:
    """How many placements the remaining tokens hold (``x`` or four numbers each)."""
    n = pos = 0
    while pos < len(tokens):
        pos += 1 if tokens[pos].lower() == "x" else 4
        n += 1
    return n


class _Node:
    """A separation while it is read: its own data and its children (by kind)."""

    __slots__ = ("children", "pieces", "states")

    def __init__(self, pieces: tuple[int, ...], states: IntArray) -> None:
        self.pieces = pieces
        self.states = states
        self.children: dict[str, _Node] = {}


def _separation_node(
    elem: ET.Element, where: str, n_pieces: int, limits: Limits
) -> tuple[_Node, dict[str, set[int]]]:
    """One ``<separation>`` without its subtrees: the node and the pieces of each side."""
    listed = elem.find("pieces")
    if listed is None:
        raise fail(where, "<pieces> is missing")
    count = _attr(listed, "count", where, None, limits)
    pieces = _ints(listed.text, where, "<pieces>", limits)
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
            values = _ints(e.text, where, f"state {k} <{axis}>", limits)
            if len(values) != count:
                raise fail(
                    where, f"state {k}: <{axis}> has {len(values)} numbers; expected {count}"
                )
            rows.append(values)
        _coordinates(rows, where, f"state {k}", limits)
        states.append(np.array(rows, dtype=np.int64).T.reshape(count, 3))
    if not states:
        raise fail(where, "no <state>")
    freed = np.any(np.abs(states[-1]) > FREED, axis=1)
    sides = {
        "removed": {p for p, f in zip(pieces, freed, strict=True) if f},
        "left": {p for p, f in zip(pieces, freed, strict=True) if not f},
    }
    return _Node(tuple(pieces), np.array(states)), sides


def _separation(
    elem: ET.Element,
    where: str,
    n_pieces: int,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> Separation:
    """A ``<separation>`` tree, read without recursion (trees nest once per level)."""
    root, root_sides = _separation_node(elem, where, n_pieces, limits)
    order = [root]
    todo = [(elem, where, root, root_sides)]
    while todo:
        if budget is not None:
            budget.check()
        el, here, node, sides = todo.pop()
        subs = el.findall("separation")
        if not subs:
            continue
        if not sides["removed"] or not sides["left"]:
            raise fail(here, "has sub-separations but its last state does not split the pieces")
        found: list[tuple[ET.Element, str, _Node, dict[str, set[int]]]] = []
        for sub in subs:
            kind = sub.get("type", "")
            if kind not in sides:
                raise fail(here, f"a sub-separation has type {kind!r} (expected removed or left)")
            if kind in node.children:
                raise fail(here, f"more than one {kind!r} sub-separation")
            label = f"{here}.{kind}"
            child, child_sides = _separation_node(sub, label, n_pieces, limits)
            if set(child.pieces) != sides[kind]:
                raise fail(
                    label,
                    f"lists pieces {sorted(child.pieces)}; the last state of its parent "
                    f"{'frees' if kind == 'removed' else 'leaves'} {sorted(sides[kind])}",
                )
            node.children[kind] = child
            order.append(child)
            found.append((sub, label, child, child_sides))
        todo.extend(reversed(found))
    built: dict[int, Separation] = {}
    for node in reversed(order):  # children after their parents in ``order``
        removed = node.children.get("removed")
        left = node.children.get("left")
        built[id(node)] = Separation(
            node.pieces,
            node.states,
            None if removed is None else built[id(removed)],
            None if left is None else built[id(left)],
        )
    return built[id(root)]


def _separation_info(
    text: str | None, where: str, limits: Limits = DEFAULT_LIMITS
) -> tuple[int, ...]:
    values = _ints(text, where, "<separationInfo>", limits)
    if any(v < 0 for v in values):
        raise fail(where, "<separationInfo> has a negative number")
    try:
        _, end = info_tree(values)
    except ValueError as exc:
        raise fail(where, f"<separationInfo>: {exc}") from None
    if end != len(values):
        raise fail(where, f"<separationInfo> has {len(values) - end} numbers after its tree")
    return tuple(values)


def _problem(
    elem: ET.Element,
    index: int,
    source: str,
    n_shapes: int,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> Problem:
    name = elem.get("name", "")
    where = f"{source}: problem {index}" + (f" {name!r}" if name else "")
    pieces = _pieces(elem, where, n_shapes, limits, budget)
    result_elem = elem.find("result")
    result = None
    if result_elem is not None:
        result = _attr(result_elem, "id", where, None, limits)
        if not 0 <= result < n_shapes:
            raise fail(where, f"<result> names unknown shape id {result} ({n_shapes} shapes)")
    solutions = []
    listed = elem.find("solutions")
    for k, sol in enumerate([] if listed is None else listed.findall("solution")):
        if budget is not None:
            budget.check()
        here = f"{where}: solution {k}"
        assembly = sol.find("assembly")
        if assembly is None:  # e.g. only <separationInfo>: kept, but not assemblable
            placements: tuple[Placement | None, ...] = (None,) * len(pieces)
        else:
            placements = _placements(assembly.text, here, len(pieces), limits)
        sep_elem = sol.find("separation")
        sep = (
            None
            if sep_elem is None
            else _separation(sep_elem, f"{here}: separation", len(pieces), limits, budget)
        )
        if sep is not None and assembly is not None:
            placed = {i for i, p in enumerate(placements) if p is not None}
            if set(sep.pieces) != placed:
                raise fail(
                    f"{here}: separation",
                    f"lists pieces {sorted(sep.pieces)}; the placed pieces are {sorted(placed)}",
                )
        info_elem = sol.find("separationInfo")
        info = None if info_elem is None else _separation_info(info_elem.text, here, limits)
        solutions.append(Solution(k, placements, sep, info, assembly is not None))
    return Problem(index, name, pieces, result, tuple(solutions))


# ---------------------------------------------------------------------------------------------
# reading


def parse_xmpuzzle(
    data: bytes | str,
    source: str = "<string>",
    *,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> Puzzle:
    """Read a puzzle from the bytes (gzip or plain XML) or the text of a ``.xmpuzzle`` file.

    Parameters
    ----------
    data : bytes or str
        The file's bytes (gzip-compressed or not; UTF-8, else latin-1) or its decoded text.
    source : str
        Where the data came from; it starts every error message.
    limits : Limits
        Bytes (inflated too), XML nesting and elements, digits and int64, coordinates, grid
        cells (per shape and in all), pieces per problem (:mod:`assemblyplan.io.limits`).
    budget : Budget or None
        Checked while inflating and parsing, and between shapes, problems, solutions and
        separation nodes; :class:`~assemblyplan.budget.Exhausted` propagates.

    Returns
    -------
    Puzzle

    Raises
    ------
    InputError
        Broken gzip or XML, a grid other than cubes, a missing or non-integer attribute, a
        voxel text of the wrong length or with a bad character, an unknown shape id, an
        orientation out of range, a wrong number of placements, an inconsistent separation
        tree, a limit exceeded; naming the shape / problem / solution / piece.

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
    root, _ = decode_text(data, source, limits, budget)
    _grid(root, source, limits)
    shapes_elem = root.find("shapes")
    voxels = [] if shapes_elem is None else shapes_elem.findall("voxel")
    shapes = []
    cells = 0
    for i, v in enumerate(voxels):
        if budget is not None:
            budget.check()
        shape = _shape(v, i, source, limits, budget)
        cells += int(np.prod(shape.size))
        if cells > limits.max_cells:
            raise fail(
                f"{source}: shape {i}",
                f"the shapes up to this one have {cells} grid cells; the limit is "
                f"{limits.max_cells} (max_cells) for all shapes together",
            )
        shapes.append(shape)
    problems_elem = root.find("problems")
    problem_elems = [] if problems_elem is None else problems_elem.findall("problem")
    problems = tuple(
        _problem(e, i, source, len(shapes), limits, budget) for i, e in enumerate(problem_elems)
    )
    comment_elem = root.find("comment")
    comment = "" if comment_elem is None else (comment_elem.text or "")
    return Puzzle(source, tuple(shapes), problems, comment)


def read_xmpuzzle(
    path: PathLike, *, limits: Limits = DEFAULT_LIMITS, budget: Budget | None = None
) -> Puzzle:
    """Read a BurrTools ``.xmpuzzle`` file (see :func:`parse_xmpuzzle`).

    Parameters
    ----------
    path : str or os.PathLike
    limits : Limits
        See :func:`parse_xmpuzzle`; ``max_bytes`` bounds the file.
    budget : Budget or None
        See :func:`parse_xmpuzzle`.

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
    return parse_xmpuzzle(read_source(path, limits), str(path), limits=limits, budget=budget)
