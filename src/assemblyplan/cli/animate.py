"""``assemblyplan animate FILE PLAN -o OUT``: draw a plan as a GIF or MP4 animation or a PNG
storyboard (:func:`assemblyplan.viz.animate`)."""

from __future__ import annotations

import argparse
from typing import Any

from assemblyplan.cli.common import (
    EXIT_OK,
    add_puzzle_args,
    load_assembly,
    load_plan,
    refuse_overwrite,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``animate`` subcommand."""
    an: argparse.ArgumentParser = subparsers.add_parser(
        "animate", help="draw a plan: GIF or MP4 animation, PNG storyboard"
    )
    an.add_argument("file", help="assembly file")
    an.add_argument("plan", help="plan file (JSON)")
    add_puzzle_args(an)
    an.add_argument(
        "-o", "--output", required=True, metavar="OUT", help="out.gif, out.mp4 or out.png"
    )
    an.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    an.add_argument("--seconds", type=float, default=4.0, help="length of the animation")
    an.set_defaults(func=run)
    return an


def run(args: argparse.Namespace) -> int:
    """Draw ``args.plan`` of ``args.file`` into ``args.output``."""
    from assemblyplan.viz import animate

    refuse_overwrite(args.output, args.file, args.plan)
    asm = load_assembly(args)
    plan = load_plan(args.plan)
    out = animate(asm, plan, args.output, fps=args.fps, seconds=args.seconds)
    print(f"wrote {out}")
    return EXIT_OK
