"""``assemblyplan animate FILE PLAN -o OUT``: draw a plan as a GIF or MP4 animation or a PNG
storyboard (:func:`assemblyplan.viz.animate`)."""

from __future__ import annotations

import argparse
from typing import Any

from assemblyplan.cli.common import (
    EXIT_OK,
    UsageError,
    add_base,
    add_force,
    add_limit_flags,
    add_puzzle_args,
    load_assembly,
    load_plan,
    output,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``animate`` subcommand."""
    an: argparse.ArgumentParser = subparsers.add_parser(
        "animate", help="draw a plan: GIF or MP4 animation, PNG storyboard"
    )
    an.add_argument(
        "file", help="assembly file, mesh file, or folder of mesh files (one part per file)"
    )
    add_base(an)
    an.add_argument("plan", help="plan file (JSON)")
    add_puzzle_args(an)
    an.add_argument(
        "-o", "--output", required=True, metavar="OUT", help="out.gif, out.mp4 or out.png"
    )
    add_force(an)
    add_limit_flags(an)
    an.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    an.add_argument("--seconds", type=float, default=4.0, help="length of the animation")
    an.add_argument(
        "--draw-triangles",
        metavar="N",
        help="3D: most triangles drawn, all parts together; larger mesh parts are drawn "
        "simplified, for the pictures only (default 20,000)",  # viz.solids.MAX_TRIANGLES
    )
    an.set_defaults(func=run)
    return an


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


def run(args: argparse.Namespace) -> int:
    """Draw ``args.plan`` of ``args.file`` into ``args.output``."""
    from assemblyplan.errors import InputError
    from assemblyplan.viz import animate
    from assemblyplan.viz.animate import SUFFIXES
    from assemblyplan.viz.solids import MAX_TRIANGLES

    budget = draw_triangles(args.draw_triangles)
    target = output(args.output, args, args.file, args.plan)
    assert target is not None  # -o is required
    suffix = target.path.suffix
    if suffix.lower() not in SUFFIXES:
        raise InputError(
            f"cannot write {target.path.name!r}: unsupported suffix {suffix!r}; "
            f"use one of {', '.join(SUFFIXES)}"
        )
    asm = load_assembly(args)
    plan = load_plan(args.plan)
    # drawn into a temporary file of the same suffix beside the output, then renamed
    with target.staged(suffix) as tmp:
        try:
            animate(
                asm,
                plan,
                tmp,
                fps=args.fps,
                seconds=args.seconds,
                max_triangles=MAX_TRIANGLES if budget is None else budget,
            )
        except InputError as exc:  # its message names the temporary file: name the output
            text = str(exc).replace(str(tmp), str(target)).replace(tmp.name, target.path.name)
            raise InputError(text) from None
    print(f"wrote {target}")
    return EXIT_OK
