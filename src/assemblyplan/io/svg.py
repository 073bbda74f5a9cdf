"""Planar assemblies drawn in SVG (the parts of an assembly file, ``docs/formats.md``).

Each ``<polygon points=...>``, ``<rect x y width height>`` and ``<path d=...>`` made only of
straight segments is one part, named by its ``id``. A path's first subpath is the part's
exterior and every following subpath a hole. Path data may use ``M L H V Z`` in absolute and
relative form (``m l h v z``), implicit repeated coordinates (extra pairs after a moveto are
linetos) and comma or space separators; curves (``C S Q T A``) are refused, naming the part.

``transform`` attributes (``matrix``, ``translate``, ``scale``, ``rotate``, ``skewX``,
``skewY``, in lists applied right to left) on the part and on every enclosing ``<g>`` (and
``<a>``, and the root ``<svg>``) are composed. Then **y is flipped** (``y -> -y``): SVG's y axis
points down, the assembly's frame is y up, so the picture keeps its orientation. Coordinates are
user units; the root's ``width``, ``height`` and ``viewBox`` are ignored.

``data-base="true"`` on one part marks the base (default: the first part); ``data-name`` on the
root names the assembly (default: the file's stem). Elements in the SVG namespace or in none
are read; other namespaces (editor metadata) and elements that draw nothing (``defs``,
``title``, ``text``, ...) are skipped; ``circle``, ``ellipse``, ``line``, ``polyline``, ``use``,
``image`` and nested ``svg`` are refused rather than silently dropped. Validation is that of
:func:`assemblyplan.problem.planar_part` and :func:`assemblyplan.problem.make_assembly`
(self-intersection, degenerate rings, holes outside, duplicate ids, overlapping parts); every
fault is an :class:`~assemblyplan.errors.InputError` starting with the file and naming the part.
The XML is parsed incrementally under the limits of :mod:`assemblyplan.io.limits` (nesting,
elements, bytes; then digits, coordinates after the transforms, parts, vertices per part).

Examples
--------
>>> from assemblyplan.io.svg import loads_svg
>>> asm = loads_svg('''<svg xmlns="http://www.w3.org/2000/svg" data-name="pair">
...   <rect id="A" x="0" y="-1" width="1" height="1"/>
...   <g transform="translate(1 0)"><polygon id="B" points="0,0 1,0 1,-1 0,-1"/></g>
... </svg>''')
>>> asm.name, asm.names
('pair', ('A', 'B'))
>>> asm.part("B").polygons[0].exterior.tolist()
[[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.errors import InputError
from assemblyplan.io.assembly_json import PathLike, default_name, read_source
from assemblyplan.io.limits import DEFAULT_LIMITS, Limits, check_count, check_digits, parse_xml
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part

__all__ = ["load_svg", "loads_svg", "parse_path", "parse_transform"]

FloatArray = NDArray[np.float64]

SVG_NS = "http://www.w3.org/2000/svg"
SHAPES = ("polygon", "rect", "path")
CONTAINERS = ("g", "a")
REFUSED = ("circle", "ellipse", "line", "polyline", "use", "image", "svg")
_FLIP = np.diag([1.0, -1.0, 1.0])

_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
_SEPARATOR = re.compile(r"[\s,]*")
_TRANSFORM = re.compile(r"\s*,?\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^()]*)\)")
_ARITY = {
    "matrix": (6,),
    "translate": (1, 2),
    "scale": (1, 2),
    "rotate": (1, 3),
    "skewX": (1,),
    "skewY": (1,),
}
_PATH_COMMANDS = "MmLlHhVvZz"
_CURVES = "CcSsQqTtAa"


# ---------------------------------------------------------------------------------------------
# attribute grammars (each raises ValueError with the fault; the caller adds file and part)


def _short(text: str, most: int = 60) -> str:
    """``text``, cut to ``most`` characters for a message."""
    return text if len(text) <= most else text[: most - 3] + "..."


def _number(m: re.Match[str], limits: Limits, what: str) -> float:
    """The value of a matched number, refused when it has more than ``max_digits`` digits
    (``what`` names where it is)."""
    text = m.group()
    if len(text) > limits.max_digits:
        check_digits(text, limits, what)
    return float(text)


def _numbers(
    text: str,
    limits: Limits = DEFAULT_LIMITS,
    most: int | None = None,
    what: str = "the list of numbers",
) -> list[float]:
    """Numbers separated by whitespace and/or commas (SVG's number-list grammar); at most
    ``most`` of them (a :class:`ValueError` saying so beyond)."""
    values: list[float] = []
    pos = _SEPARATOR.match(text, 0).end()  # type: ignore[union-attr]
    while pos < len(text):
        m = _NUMBER.match(text, pos)
        if m is None:
            raise ValueError(f"unexpected {text[pos]!r} at character {pos} of {_short(text)!r}")
        if most is not None and len(values) >= most:
            raise ValueError(
                f"more than {most // 2} points; the limit is {limits.max_vertices} vertices "
                "(max_vertices)"
            )
        value = _number(m, limits, what)
        if not math.isfinite(value):
            raise ValueError(f"the number {m.group()!r} is too large to be finite")
        values.append(value)
        pos = _SEPARATOR.match(text, m.end()).end()  # type: ignore[union-attr]
    return values


def parse_transform(text: str, limits: Limits = DEFAULT_LIMITS) -> FloatArray:
    """The ``3 x 3`` affine matrix of an SVG ``transform`` attribute.

    Parameters
    ----------
    text : str
        A list of ``matrix(a b c d e f)``, ``translate(tx [ty])``, ``scale(sx [sy])``,
        ``rotate(deg [cx cy])``, ``skewX(deg)``, ``skewY(deg)``; the rightmost applies first.

    Returns
    -------
    (3, 3) float array
        Maps ``[x, y, 1]`` (SVG's y-down frame) to the parent's coordinates.

    Raises
    ------
    ValueError
        An unknown function, a wrong number of arguments, or stray text.

    Examples
    --------
    >>> parse_transform("translate(10) scale(2, 3)").tolist()
    [[2.0, 0.0, 10.0], [0.0, 3.0, 0.0], [0.0, 0.0, 1.0]]
    >>> parse_transform("rotate(90)").round(12).tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    >>> parse_transform("")[0].tolist()
    [1.0, 0.0, 0.0]
    >>> parse_transform("shear(1)")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: transform 'shear(1)': cannot read 'shear(1)' (expected matrix, translate, ...)
    """
    total = np.eye(3)
    shown = _short(text)
    pos = 0
    while text[pos:].strip(" \t\r\n,"):
        m = _TRANSFORM.match(text, pos)
        if m is None:
            raise ValueError(
                f"transform {shown!r}: cannot read {_short(text[pos:].strip())!r} "
                "(expected matrix, translate, scale, rotate, skewX or skewY)"
            )
        name, raw = m.group(1), m.group(2)
        try:
            args = _numbers(raw, limits, what=name)
        except ValueError as exc:
            raise ValueError(f"transform {shown!r}: {name}: {exc}") from None
        if len(args) not in _ARITY[name]:
            counts = " or ".join(str(n) for n in _ARITY[name])
            raise ValueError(f"transform {shown!r}: {name} takes {counts} numbers; got {len(args)}")
        with np.errstate(over="ignore", invalid="ignore"):  # inf is refused when placed
            total = total @ _function(name, args)
        pos = m.end()
    return total


def _function(name: str, args: list[float]) -> FloatArray:
    m = np.eye(3)
    if name == "matrix":
        a, b, c, d, e, f = args
        m[:2] = [[a, c, e], [b, d, f]]
    elif name == "translate":
        m[0, 2] = args[0]
        m[1, 2] = args[1] if len(args) > 1 else 0.0
    elif name == "scale":
        m[0, 0] = args[0]
        m[1, 1] = args[1] if len(args) > 1 else args[0]
    elif name == "rotate":
        t = math.radians(args[0])
        m[:2, :2] = [[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]]
        if len(args) == 3:
            cx, cy = args[1], args[2]
            m[:2, 2] = np.array([cx, cy]) - m[:2, :2] @ np.array([cx, cy])
    elif name == "skewX":
        m[0, 1] = math.tan(math.radians(args[0]))
    else:  # skewY
        m[1, 0] = math.tan(math.radians(args[0]))
    return m


def _path_tokens(d: str, limits: Limits = DEFAULT_LIMITS) -> list[str | float]:
    tokens: list[str | float] = []
    numbers = 0
    most = 2 * limits.max_vertices  # every vertex takes one or two numbers
    pos = 0
    while True:
        pos = _SEPARATOR.match(d, pos).end()  # type: ignore[union-attr]
        if pos >= len(d):
            return tokens
        ch = d[pos]
        if ch.isalpha() and ch not in "eE":
            if ch in _CURVES:
                raise ValueError(
                    f"the curve command {ch!r} is not supported; only straight segments "
                    "(M, L, H, V, Z and their relative forms m, l, h, v, z)"
                )
            if ch not in _PATH_COMMANDS:
                raise ValueError(f"unknown path command {ch!r} at character {pos}")
            tokens.append(ch)
            pos += 1
            continue
        m = _NUMBER.match(d, pos)
        if m is None:
            raise ValueError(f"unexpected {ch!r} at character {pos} of the path data")
        numbers += 1
        if numbers > most:
            raise ValueError(
                f"the path data has more than {limits.max_vertices} vertices; the limit is "
                f"{limits.max_vertices} (max_vertices)"
            )
        value = _number(m, limits, "the path data")
        if not math.isfinite(value):
            raise ValueError(f"the number {m.group()!r} is too large to be finite")
        tokens.append(value)
        pos = m.end()


def parse_path(d: str, limits: Limits = DEFAULT_LIMITS) -> list[list[tuple[float, float]]]:
    """The subpaths of straight-segment SVG path data, as lists of points (SVG frame).

    Parameters
    ----------
    d : str
        Path data with ``M L H V Z`` / ``m l h v z`` only.
    limits : Limits
        ``max_digits`` per number, ``max_vertices`` for all subpaths together.

    Returns
    -------
    list of list of (x, y)
        One ring per subpath, without a closing vertex added (a ring may be left open; it is
        closed implicitly, as SVG fills it).

    Raises
    ------
    ValueError
        A curve command, a missing moveto, a command with too few numbers, stray text, or a
        limit exceeded.

    Examples
    --------
    >>> outer, hole = parse_path("M0,0 4,0 4,4 0,4z m1,1 h2 v2 h-2 z")
    >>> outer
    [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]
    >>> hole
    [(1.0, 1.0), (3.0, 1.0), (3.0, 3.0), (1.0, 3.0)]
    >>> parse_path("M 0 0 Q 1 1 2 0 Z")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: the curve command 'Q' is not supported; only straight segments (M, L, H, V, Z ...)
    """
    tokens = _path_tokens(d, limits)
    if not tokens:
        raise ValueError("the path data is empty")
    if tokens[0] not in ("M", "m"):
        raise ValueError(f"path data must start with a moveto (M or m); got {tokens[0]!r}")
    rings: list[list[tuple[float, float]]] = []
    ring: list[tuple[float, float]] | None = None
    x = y = 0.0
    start = (0.0, 0.0)
    command = ""
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if isinstance(token, str):
            command = token
            i += 1
            if command in "Zz":
                if ring is not None:
                    rings.append(ring)
                ring = None
                x, y = start
                continue
        elif command in "Zz":
            raise ValueError(f"numbers after a closepath ({command!r}) need a command first")
        n = 1 if command in "HhVv" else 2
        args = tokens[i : i + n]
        if len(args) < n or not all(isinstance(a, float) for a in args):
            raise ValueError(f"the {command!r} command needs {n} number{'s' * (n > 1)}")
        i += n
        values = [float(a) for a in args]
        relative = command.islower()
        if command in "Hh":
            x = x + values[0] if relative else values[0]
        elif command in "Vv":
            y = y + values[0] if relative else values[0]
        else:
            x, y = (x + values[0], y + values[1]) if relative else (values[0], values[1])
        if command in "Mm":
            if ring is not None:
                rings.append(ring)
            ring = [(x, y)]
            start = (x, y)
            command = "l" if relative else "L"  # further pairs are implicit linetos
        else:
            if ring is None:  # a drawing command right after Z starts a subpath at its start
                ring = [start]
            ring.append((x, y))
    if ring is not None:
        rings.append(ring)
    return rings


def _length(
    el: ET.Element, attr: str, default: float | None = None, limits: Limits = DEFAULT_LIMITS
) -> float:
    raw = el.get(attr)
    if raw is None or raw.strip() == "":
        if default is None:
            raise ValueError(f"the attribute {attr!r} is missing")
        return default
    text = raw.strip()
    if text.endswith("px"):
        text = text[:-2]
    m = _NUMBER.fullmatch(text.strip())
    if m is None:
        raise ValueError(f"{attr}={_short(raw, 40)!r} is not a number in user units")
    value = _number(m, limits, repr(attr))
    if not math.isfinite(value):
        raise ValueError(f"{attr}={raw!r} is too large to be finite")
    return value


# ---------------------------------------------------------------------------------------------
# the document


def _local(tag: str) -> tuple[str, str]:
    """``(namespace, local name)`` of an ElementTree tag."""
    if tag.startswith("{"):
        ns, _, name = tag[1:].partition("}")
        return ns, name
    return "", tag


@dataclass(frozen=True)
class _Shape:
    element: ET.Element
    kind: str
    index: int
    matrix: FloatArray


def _label(el: ET.Element, kind: str) -> str:
    ident = el.get("id")
    return f"<{kind} id={ident!r}>" if ident else f"<{kind}>"


def _shapes(root: ET.Element, source: str, limits: Limits = DEFAULT_LIMITS) -> list[_Shape]:
    """The part elements in document order, each with its composed transform (SVG frame)."""

    def transform(el: ET.Element, kind: str) -> FloatArray:
        try:
            return parse_transform(el.get("transform", ""), limits)
        except ValueError as exc:
            ident = el.get("id")
            who = f"part {ident!r}" if ident and kind in SHAPES else _label(el, kind)
            raise InputError(f"{source}: {who}: {exc}") from None

    found: list[_Shape] = []
    root_matrix = transform(root, "svg")
    # depth-first in document order, without recursion (deeply nested groups are legal XML)
    stack: list[tuple[ET.Element, FloatArray]] = [(c, root_matrix) for c in reversed(root)]
    while stack:
        el, matrix = stack.pop()
        if not isinstance(el.tag, str):  # comments, processing instructions
            continue
        ns, kind = _local(el.tag)
        if ns not in ("", SVG_NS):
            continue  # editor metadata (inkscape, sodipodi, ...)
        if kind in CONTAINERS:
            with np.errstate(over="ignore", invalid="ignore"):
                inner = matrix @ transform(el, kind)
            stack.extend((c, inner) for c in reversed(el))
        elif kind in SHAPES:
            check_count(len(found) + 1, limits, "max_parts", source, "parts or more")
            with np.errstate(over="ignore", invalid="ignore"):  # inf is refused when placed
                placed = matrix @ transform(el, kind)
            found.append(_Shape(el, kind, len(found), placed))
        elif kind in REFUSED:
            raise InputError(
                f"{source}: {_label(el, kind)}: <{kind}> elements are not supported "
                "(parts are <polygon>, <rect> or straight-segment <path>)"
            )
    return found


def _rings(shape: _Shape, limits: Limits = DEFAULT_LIMITS) -> list[list[tuple[float, float]]]:
    el = shape.element
    if shape.kind == "polygon":
        raw = el.get("points")
        if raw is None:
            raise ValueError("the attribute 'points' is missing")
        values = _numbers(raw, limits, most=2 * limits.max_vertices, what="'points'")
        if len(values) % 2:
            raise ValueError(f"'points' has an odd number of coordinates ({len(values)})")
        return [list(zip(values[::2], values[1::2], strict=True))]
    if shape.kind == "rect":
        x, y = _length(el, "x", 0.0, limits), _length(el, "y", 0.0, limits)
        w, h = _length(el, "width", None, limits), _length(el, "height", None, limits)
        if w <= 0 or h <= 0:
            raise ValueError(f"a <rect> needs positive width and height; got {w:g} x {h:g}")
        if _length(el, "rx", 0.0, limits) != 0 or _length(el, "ry", 0.0, limits) != 0:
            raise ValueError("rounded corners (rx, ry) are not supported; use a <path>")
        return [[(x, y), (x + w, y), (x + w, y + h), (x, y + h)]]
    d = el.get("d")
    if d is None:
        raise ValueError("the attribute 'd' is missing")
    return parse_path(d, limits)


def _place(
    ring: list[tuple[float, float]], matrix: FloatArray, limits: Limits = DEFAULT_LIMITS
) -> FloatArray:
    """Apply the composed transform, then flip y; ``+ 0.0`` turns ``-0.0`` into ``0.0``.

    The placed coordinates must be finite and at most ``max_coordinate`` in absolute value.
    """
    if not ring:
        return np.zeros((0, 2))
    pts = np.asarray(ring, dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore"):
        full = _FLIP @ matrix
        out: FloatArray = pts @ full[:2, :2].T + full[:2, 2] + 0.0
    if not np.isfinite(out).all():
        raise ValueError("a point is too large to be finite after its transforms")
    big = float(np.abs(out).max())
    if big > limits.max_coordinate:
        raise ValueError(
            f"a point has the coordinate {big:.6g} after its transforms, too large: the limit "
            f"is {limits.max_coordinate:g} in absolute value (max_coordinate)"
        )
    return out


def _is_base(shape: _Shape, name: str) -> bool:
    raw = shape.element.get("data-base")
    if raw is None:
        return False
    value = raw.strip().lower()
    if value not in ("true", "false"):
        raise ValueError(f'data-base must be "true" or "false"; got {_short(raw)!r}')
    return value == "true"


def _part(
    shape: _Shape, source: str, limits: Limits = DEFAULT_LIMITS, budget: Budget | None = None
) -> tuple[Part, bool]:
    name = shape.element.get("id", "").strip()
    if not name:
        raise InputError(
            f"{source}: shape {shape.index} in document order (a <{shape.kind}>) has no 'id'; "
            "every part is named by its id"
        )
    try:
        rings = _rings(shape, limits)
        base = _is_base(shape, name)
        if not rings:
            raise ValueError("the path draws nothing")
        total = sum(len(r) for r in rings)
        if total > limits.max_vertices:
            raise ValueError(f"{total} vertices; the limit is {limits.max_vertices} (max_vertices)")
        placed = [_place(r, shape.matrix, limits) for r in rings]
    except ValueError as exc:
        raise InputError(f"{source}: part {name!r} (<{shape.kind}>): {exc}") from None
    try:
        return planar_part(name, placed[0], placed[1:], budget=budget), base
    except InputError as exc:  # "part 'B': hole 0 is not inside the polygon"
        raise InputError(f"{source}: {exc}") from None


# ---------------------------------------------------------------------------------------------
# public API


def loads_svg(
    text: str | bytes,
    source: str = "<string>",
    *,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> Assembly:
    """Read an assembly from the text of an SVG drawing (see the module docstring).

    Parameters
    ----------
    text : str or bytes
        The document (bytes are decoded by the XML parser, honouring the XML declaration).
    source : str
        Where the text came from; it starts every error message and becomes
        ``Assembly.source``.
    limits : Limits
        Bytes, XML nesting and elements, digits, coordinates (after the transforms), parts,
        vertices per part (:mod:`assemblyplan.io.limits`).
    budget : Budget or None
        Checked while parsing and between parts; :class:`~assemblyplan.budget.Exhausted`
        propagates.

    Returns
    -------
    Assembly
        In a y-up frame (the drawing's y flipped).

    Raises
    ------
    InputError
        Naming the source, the part (or the element) and the fault, or a limit exceeded.

    Examples
    --------
    A frame with a hole (a path with two subpaths) and a peg in it, touching:

    >>> svg = '''<svg data-name="peg">
    ...   <path id="frame" data-base="true" d="M0 0 H4 V-4 H0 Z M1 -1 h2 v-2 h-2 z"/>
    ...   <rect id="peg" x="1" y="-3" width="2" height="1"/>
    ... </svg>'''
    >>> asm = loads_svg(svg)
    >>> asm.base, [round(p.polygons[0].area, 9) for p in asm.parts]
    ('frame', [12.0, 2.0])
    >>> loads_svg(svg.replace("h-2 z", "q -1 1 -2 0 z"), source="peg.svg")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: peg.svg: part 'frame' (<path>): the curve command 'q' is ...
    """
    if len(text) > limits.max_bytes:
        raise InputError(
            f"{source}: the document is larger than the limit of {limits.max_bytes} bytes "
            "(max_bytes)"
        )
    try:
        root = parse_xml(text, source, limits, budget)
    except ET.ParseError as exc:
        line, column = exc.position
        reason = str(exc).split(":")[0]
        raise InputError(
            f"{source}: invalid SVG (XML) at line {line}, column {column + 1}: {reason}"
        ) from None
    ns, kind = _local(root.tag)
    if kind != "svg" or ns not in ("", SVG_NS):
        raise InputError(f"{source}: the root element is <{kind}>, not <svg>")
    shapes = _shapes(root, source, limits)
    if not shapes:
        raise InputError(f"{source}: no parts: the drawing has no <polygon>, <rect> or <path>")
    parts: list[Part] = []
    bases: list[str] = []
    for shape in shapes:
        if budget is not None:
            budget.check()
        part, is_base = _part(shape, source, limits, budget)
        parts.append(part)
        if is_base:
            bases.append(part.name)
    if len(bases) > 1:
        listed = ", ".join(repr(b) for b in bases)
        raise InputError(f'{source}: more than one part has data-base="true": {listed}')
    name = root.get("data-name") or default_name(source)
    return make_assembly(name, 2, parts, bases[0] if bases else None, source=source, budget=budget)


def load_svg(
    path: PathLike, *, limits: Limits = DEFAULT_LIMITS, budget: Budget | None = None
) -> Assembly:
    """Read an assembly from an SVG file (see the module docstring; y is flipped to point up).

    Parameters
    ----------
    path : str or os.PathLike
    limits : Limits
        See :func:`loads_svg`; ``max_bytes`` bounds the file.
    budget : Budget or None
        See :func:`loads_svg`.

    Returns
    -------
    Assembly
        With ``source`` set to ``str(path)``; named by the root's ``data-name`` or the file's
        stem.

    Raises
    ------
    InputError
        A missing or unreadable file, or any fault of the drawing; every message starts with
        the path.
    """
    return loads_svg(read_source(path, limits), str(path), limits=limits, budget=budget)
