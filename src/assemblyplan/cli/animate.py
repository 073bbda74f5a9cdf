"""``assemblyplan animate FILE PLAN -o OUT``: draw a plan as a GIF or MP4 animation or a PNG
storyboard (:func:`assemblyplan.viz.animate`)."""

from __future__ import annotations

import argparse
from typing import Any

from assemblyplan.cli.common import EXIT_OK
from assemblyplan.cli.drawing import add_drawing_args, drawing_inputs


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``animate`` subcommand."""
    an: argparse.ArgumentParser = subparsers.add_parser(
        "animate", help="draw a plan: GIF or MP4 animation, PNG storyboard"
    )
    add_drawing_args(an, "OUT", "out.gif, out.mp4 or out.png", "the pictures")
    an.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    an.add_argument("--seconds", type=float, default=4.0, help="length of the animation")
    an.set_defaults(func=run)
    return an


def run(args: argparse.Namespace) -> int:
    """Draw ``args.plan`` of ``args.file`` into ``args.output``."""
    from assemblyplan.errors import InputError
    from assemblyplan.viz import animate
    from assemblyplan.viz.animate import SUFFIXES
    from assemblyplan.viz.solids import MAX_TRIANGLES

    target, asm, plan, budget = drawing_inputs(args, SUFFIXES)
    suffix = target.path.suffix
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
