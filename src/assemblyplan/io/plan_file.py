"""Plan files: a plan read from JSON text under the limits (DESIGN.md §4; ``docs/formats.md``).

:func:`load_plan` reads at most ``max_bytes`` of a file; :func:`loads_plan` decodes its JSON
without recursing (nesting at most ``2 * max_plan_depth + 16`` levels), refuses numbers of more
than ``max_digits`` digits, and builds the :class:`~assemblyplan.plan.Plan` (a tree of at most
``max_plan_depth`` levels, coordinates within ``max_coordinate``).
"""

from __future__ import annotations

import os

from assemblyplan.errors import InputError
from assemblyplan.limits import DEFAULT_LIMITS, Limits
from assemblyplan.plan import Plan

__all__ = ["load_plan", "loads_plan"]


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
