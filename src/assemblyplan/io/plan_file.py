"""Plan files: a plan read from JSON text under the limits (``docs/formats.md``, "Plan files"),
and the JSON object written for a plan.

:func:`load_plan` reads at most ``max_bytes`` of a file; :func:`loads_plan` decodes its JSON
without recursing (nesting at most ``2 * max_plan_depth + 16`` levels), refuses numbers of more
than ``max_digits`` digits, and builds the :class:`~assemblyplan.plans.Plan` (a tree of at most
``max_plan_depth`` levels, coordinates within ``max_coordinate``). :func:`plan_json` is what
``assemblyplan plan`` writes: the plan of an assembly on the integer grid with its grid
coordinates as whole numbers (:func:`on_grid`).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from assemblyplan.errors import InputError
from assemblyplan.limits import DEFAULT_LIMITS, Limits
from assemblyplan.plans import Plan
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["load_plan", "loads_plan", "on_grid", "plan_json"]


def on_grid(assembly: Assembly) -> bool:
    """Whether the assembly is on the integer grid: every vertex of every part, as read, has
    whole-number coordinates (a planar part's polygons, a spatial part's pieces and, for a mesh
    part, its surface).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> sq = lambda x, s: [[x, 0], [x + s, 0], [x + s, s], [x, s]]
    >>> on_grid(make_assembly("a", 2, [planar_part("A", sq(0, 1)), planar_part("B", sq(1, 1))]))
    True
    >>> on_grid(make_assembly("b", 2, [planar_part("A", sq(0, 1)), planar_part("B", sq(1, 0.5))]))
    False
    """
    for part in assembly.parts:
        rings: list[Any] = [r for p in part.polygons for r in (p.exterior, *p.holes)]
        if not part.polygons:
            rings.extend(part.pieces)
        if part.surface is not None:
            rings.append(part.surface.vertices)
        if any(not np.array_equal(r, np.round(r)) for r in rings):
            return False
    return True


def plan_json(plan: Plan, assembly: Assembly, tol: Tolerance = DEFAULT_TOLERANCE) -> dict[str, Any]:
    """The plan file's JSON object of a plan of ``assembly`` (:meth:`Plan.to_dict`).

    When the assembly is on the integer grid (:func:`on_grid`), a waypoint or escape
    coordinate within ``tol.roundoff`` times the assembly's size (at least 1) of a whole number
    is written as that whole number: a move of 4 computed as ``3.9999999999999996`` is written
    ``4``. Only round-off is removed (the verifier accepts far larger deviations), and only
    where whole numbers are expected: on an input off the grid every coordinate is written as
    computed.

    Examples
    --------
    >>> from assemblyplan.plans import PlanNode
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]
    >>> asm = make_assembly("two", 2, [planar_part("A", sq(0)), planar_part("B", sq(1))])
    >>> o = (0.0, 0.0)
    >>> node = PlanNode(("A", "B"), ({"A": o, "B": o}, {"A": o, "B": (0.9999999999999999, 0.5)}),
    ...                 {"A": o, "B": (1.0, 0.0)})
    >>> plan_json(Plan("disassemblable", node), asm)["tree"]["path"][1]
    {'A': [0, 0], 'B': [1, 0.5]}
    """
    integral = tol.roundoff * max(1.0, assembly.scale) if on_grid(assembly) else None
    return plan.to_dict(integral=integral)


def loads_plan(text: str, source: str = "<string>", *, limits: Limits | None = None) -> Plan:
    """A plan from the text of a plan file, under :mod:`assemblyplan.io.limits`.

    The JSON is decoded without recursion past python's limit; it may nest at most
    ``2 * max_plan_depth + 16`` levels (two per tree level, and the fields of a node), a
    number has at most ``max_digits`` digits, the tree at most ``max_plan_depth`` levels.
    Every fault is an :class:`InputError` starting with ``source``.

    Examples
    --------
    >>> loads_plan('{"verdict": "interlocked", "tree": null}').verdict.value
    'interlocked'
    >>> chain = '{"parts": ["A"], "path": [{"A": [0]}], "children": [' * 5000
    >>> loads_plan('{"verdict": "disassemblable", "tree": ' + chain, "p.json")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: p.json: JSON nested 10003 levels deep; the limit is 4016 \
(max_plan_depth: a plan tree of 2000 levels nests 2 per level, and 16 more)
    """
    from assemblyplan.io.jsondecode import decode_json

    lim = DEFAULT_LIMITS if limits is None else limits
    data = decode_json(
        text,
        source,
        lim,
        nesting=2 * lim.max_plan_depth + 16,
        nesting_field=(
            f"max_plan_depth: a plan tree of {lim.max_plan_depth} levels nests 2 per level, "
            "and 16 more"
        ),
        numbers="refuse",
    )
    try:
        return Plan.from_dict(data, limits=lim)
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None


def load_plan(path: str | os.PathLike[str], *, limits: Limits | None = None) -> Plan:
    """A plan file (see :func:`loads_plan`); at most ``max_bytes`` are read.

    Examples
    --------
    >>> load_plan("/nonexistent/plan.json")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: /nonexistent/plan.json: no such file
    """
    from assemblyplan.io.limits import read_capped

    lim = DEFAULT_LIMITS if limits is None else limits
    data = read_capped(path, lim)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    return loads_plan(text, str(path), limits=lim)
