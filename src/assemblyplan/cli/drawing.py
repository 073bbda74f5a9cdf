"""What the drawing commands (``animate``, ``show``) share: their inputs and output flags, the
``--draw-triangles`` budget, and the checks before anything is drawn."""

from __future__ import annotations

import argparse
from collections.abc import Collection
from typing import Any

from assemblyplan.cli.common import (
    UsageError,
    add_base,
    add_force,
    add_limit_flags,
    add_puzzle_args,
    load_assembly,
    load_plan,
    output,
)


def add_drawing_args(parser: argparse.ArgumentParser, out: str, out_help: str, what: str) -> None:
    """The assembly, the plan, the output ``-o out``, ``--force``, the limits and
    ``--draw-triangles`` (``what``: what the simplified parts are drawn for)."""
    parser.add_argument(
        "file", help="assembly file, mesh file, or folder of mesh files (one part per file)"
    )
    add_base(parser)
    parser.add_argument("plan", help="plan file (JSON)")
    add_puzzle_args(parser)
    parser.add_argument("-o", "--output", required=True, metavar=out, help=out_help)
    add_force(parser)
    add_limit_flags(parser)
    parser.add_argument(
        "--draw-triangles",
        metavar="N",
        help="3D: most triangles drawn, all parts together; larger mesh parts are drawn "
        f"simplified, for {what} only (default 20,000)",  # viz.solids.MAX_TRIANGLES
    )


def draw_triangles(text: str | None) -> int | None:
    """``--draw-triangles``: a positive whole number; None (no flag) is the default budget of
    :func:`assemblyplan.viz.animate`.

    Raises
    ------
    UsageError
        For anything else.

    Examples
    --------
    >>> draw_triangles("5000"), draw_triangles(None)
    (5000, None)
    >>> draw_triangles("0")
    Traceback (most recent call last):
    ...
    assemblyplan.cli.common.UsageError: --draw-triangles must be a positive whole number; got '0'
    """
    if text is None:
        return None
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise UsageError(f"--draw-triangles must be a positive whole number; got {text!r}")
    return value


def drawing_inputs(args: argparse.Namespace, suffixes: Collection[str]) -> tuple[Any, ...]:
    """``(target, assembly, plan, triangle budget)`` of a drawing command, refusing an output
    suffix not among ``suffixes`` (lower case) before anything is loaded."""
    from assemblyplan.errors import InputError

    budget = draw_triangles(args.draw_triangles)
    target = output(args.output, args, args.file, args.plan)
    assert target is not None  # -o is required
    suffix = target.path.suffix
    if suffix.lower() not in suffixes:
        raise InputError(
            f"cannot write {target.path.name!r}: unsupported suffix {suffix!r}; "
            f"use one of {', '.join(suffixes)}"
        )
    return target, load_assembly(args), load_plan(args.plan), budget
