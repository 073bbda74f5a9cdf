"""Limits on what is read: sizes, counts, digits, nesting, depths (``docs/formats.md``).

A shared module (like :mod:`assemblyplan.tolerance`): the loaders of :mod:`assemblyplan.io`
and the plan files of :mod:`assemblyplan.plans` take ``limits: Limits = DEFAULT_LIMITS``; a file
beyond a limit is refused before the work it would cause, with a one-line
:class:`~assemblyplan.errors.InputError` naming the file, the part or field, what was too large
and the limit (by its field name, so that it can be raised with :func:`dataclasses.replace`).
Beyond the limits float geometry is meaningless (coordinates), a reader would have to inflate or
allocate without bound (bytes, cells, counts), or python would recurse (nesting); within them,
loading takes seconds and well under a gigabyte. The reading helpers are in
:mod:`assemblyplan.io.limits`.

Examples
--------
>>> from dataclasses import replace
>>> from assemblyplan.limits import DEFAULT_LIMITS, Limits, check_count
>>> DEFAULT_LIMITS.max_parts, DEFAULT_LIMITS.max_coordinate
(5000, 1000000000000.0)
>>> small = replace(DEFAULT_LIMITS, max_parts=2)
>>> check_count(3, small, "max_parts", "f.json", "parts")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: f.json: 3 parts; the limit is 2 (max_parts)
>>> Limits(max_digits=0)
Traceback (most recent call last):
...
ValueError: Limits.max_digits must be a positive whole number; got 0
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from assemblyplan.errors import InputError

__all__ = [
    "DEFAULT_LIMITS",
    "Limits",
    "check_coordinate",
    "check_count",
    "check_digits",
    "digit_count",
]


@dataclass(frozen=True, slots=True)
class Limits:
    """The most a loader reads; each field documented with where it is checked.

    Attributes
    ----------
    max_bytes : int
        Bytes read from one file, and bytes a gzip-compressed ``.xmpuzzle`` inflates to
        (streamed: inflating stops at the limit). 256 MiB.
    max_nesting : int
        Depth of nested JSON arrays and objects (assembly and plan files) and of nested XML
        elements (SVG, ``.xmpuzzle``). Every walk is iterative, so this bounds work, not
        python's stack; plan files and BurrTools separation trees may nest deeper than this
        when ``2 * max_plan_depth`` or ``max_parts`` say so. 10,000.
    max_elements : int
        XML elements in an SVG or ``.xmpuzzle`` file (counted while parsing: the tree of
        elements is what takes memory). 2,000,000.
    max_digits : int
        Digits of one number (JSON, SVG, ``.xmpuzzle``): a float has 17 significant digits, so
        more is a fault (python's ``int`` would parse 4,300). 30.
    max_coordinate : float
        Largest absolute value of a coordinate in file units (JSON points and boxes, SVG points
        after their transforms, ``.xmpuzzle`` positions, sizes and hotspots, plan waypoints and
        velocities); beyond it float geometry is meaningless (its round-off exceeds the unit).
        Coordinates must be finite too. 1e12.
    max_parts : int
        Parts of an assembly: JSON ``parts``, SVG shapes, pieces of a ``.xmpuzzle`` problem
        (checked against the copy counts before any copy is made), files of a folder or list
        of meshes. 5,000.
    max_vertices : int
        Vertices of one polygon ring (JSON polygon or hole, SVG polygon or subpath), points
        of one 3D convex piece, and distinct vertices of one mesh file. 1,000,000.
    max_cells : int
        Grid cells ``x * y * z`` of one BurrTools shape, and of all shapes of a file together.
        10,000,000.
    max_plan_depth : int
        Levels of a plan tree (the root is level 1) read from a plan file or a dict. 2,000.
    max_triangles : int
        Triangles of one mesh file (STL, OBJ, PLY, OFF; polygons counted after they are split
        into triangles; binary STL: its count, before it is parsed); a mesh's distinct
        vertices are bounded by ``max_vertices``. 1,000,000.
    """

    max_bytes: int = 256 * 2**20
    max_nesting: int = 10_000
    max_elements: int = 2_000_000
    max_digits: int = 30
    max_coordinate: float = 1e12
    max_parts: int = 5000
    max_vertices: int = 1_000_000
    max_cells: int = 10_000_000
    max_plan_depth: int = 2000
    max_triangles: int = 1_000_000

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "max_coordinate":
                if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
                    raise ValueError(
                        f"Limits.{f.name} must be a positive finite number; got {value!r}"
                    )
            elif isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"Limits.{f.name} must be a positive whole number; got {value!r}")


DEFAULT_LIMITS = Limits()
"""The limits every loader uses unless given others."""


# ---------------------------------------------------------------------------------------------
# checks


def check_count(n: int, limits: Limits, field: str, where: str, what: str) -> None:
    """:class:`InputError` ``"<where>: <n> <what>; the limit is <limit> (<field>)"`` when ``n``
    exceeds ``limits.<field>``."""
    limit = getattr(limits, field)
    if n > limit:
        raise InputError(f"{where}: {n} {what}; the limit is {limit} ({field})")


def digit_count(text: str) -> int:
    """Digits in a number's text (mantissa and exponent).

    >>> digit_count("-12.5e-300")
    6
    """
    return sum(ch.isdigit() for ch in text)


def check_digits(text: str, limits: Limits, what: str) -> None:
    """``ValueError`` (message without the file) when ``text`` has more than ``max_digits``
    digits; ``what`` names where the number is."""
    if len(text) > limits.max_digits:
        n = digit_count(text)
        if n > limits.max_digits:
            shown = text if len(text) <= 24 else text[:20] + "..."
            raise ValueError(
                f"{what} has a number too large to read: {shown} has {n} digits; the limit "
                f"is {limits.max_digits} (max_digits)"
            )


def check_coordinate(x: float, limits: Limits, what: str) -> None:
    """``ValueError`` (message without the file) for a coordinate that is not finite or whose
    magnitude exceeds ``max_coordinate``."""
    if not math.isfinite(x):
        raise ValueError(f"{what} has a coordinate too large to be finite: {x!r}")
    if abs(x) > limits.max_coordinate:
        raise ValueError(
            f"{what} has the coordinate {x:.6g}, too large: the limit is "
            f"{limits.max_coordinate:g} in absolute value (max_coordinate)"
        )
