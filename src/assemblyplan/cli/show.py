"""``assemblyplan show FILE PLAN -o plan.html``: an interactive HTML page of a plan
(:func:`assemblyplan.viz.html.plan_html`).

One self-contained page (plotly.js inline, it opens offline): the parts (planar polygons, or 3D
meshes to orbit and zoom), a step slider and a play button, and the list of moves in the
notation of :meth:`assemblyplan.plans.Plan.steps`. The output is written as every output of
the command line (:class:`~assemblyplan.cli.common.Output`): never over an input, over an
existing file only with ``--force``.
"""

from __future__ import annotations

import argparse
from typing import Any

from assemblyplan.cli.common import EXIT_OK
from assemblyplan.cli.drawing import add_drawing_args, drawing_inputs


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``show`` subcommand."""
    sh: argparse.ArgumentParser = subparsers.add_parser(
        "show",
        help="an interactive HTML page of a plan: step slider, play button, move list",
        description="Write one self-contained HTML page (it opens offline) showing a plan: the "
        "parts, a step slider and a play button, and the numbered moves of each separation.",
    )
    add_drawing_args(sh, "OUT.html", "the page", "the page")
    sh.set_defaults(func=run)
    return sh


def run(args: argparse.Namespace) -> int:
    """Write the page of ``args.plan`` on ``args.file`` to ``args.output``."""
    from assemblyplan.errors import InputError
    from assemblyplan.viz.html import plan_html

    target, asm, plan, budget = drawing_inputs(args, (".html", ".htm"))
    try:
        page = plan_html(asm, plan, max_triangles=budget)
    except InputError as exc:
        raise InputError(f"{args.plan}: {exc}") from None
    target.write_text(page)
    print(f"wrote {target}")
    return EXIT_OK
