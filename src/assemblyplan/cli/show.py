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

from assemblyplan.cli.common import (
    EXIT_OK,
    add_base,
    add_force,
    add_limit_flags,
    add_puzzle_args,
    load_assembly,
    load_plan,
    output,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``show`` subcommand."""
    sh: argparse.ArgumentParser = subparsers.add_parser(
        "show",
        help="an interactive HTML page of a plan: step slider, play button, move list",
        description="Write one self-contained HTML page (it opens offline) showing a plan: the "
        "parts, a step slider and a play button, and the numbered moves of each separation.",
    )
    sh.add_argument(
        "file", help="assembly file, mesh file, or folder of mesh files (one part per file)"
    )
    add_base(sh)
    sh.add_argument("plan", help="plan file (JSON)")
    add_puzzle_args(sh)
    sh.add_argument("-o", "--output", required=True, metavar="OUT.html", help="the page")
    add_force(sh)
    add_limit_flags(sh)
    sh.add_argument(
        "--draw-triangles",
        metavar="N",
        help="3D: most triangles drawn, all parts together; larger mesh parts are drawn "
        "simplified, for the page only (default 20,000)",  # viz.solids.MAX_TRIANGLES
    )
    sh.set_defaults(func=run)
    return sh


def run(args: argparse.Namespace) -> int:
    """Write the page of ``args.plan`` on ``args.file`` to ``args.output``."""
    from assemblyplan.cli.animate import draw_triangles
    from assemblyplan.errors import InputError
    from assemblyplan.viz.html import plan_html

    budget = draw_triangles(args.draw_triangles)
    target = output(args.output, args, args.file, args.plan)
    assert target is not None  # -o is required
    suffix = target.path.suffix
    if suffix.lower() not in (".html", ".htm"):
        raise InputError(
            f"cannot write {target.path.name!r}: unsupported suffix {suffix!r}; use .html"
        )
    asm = load_assembly(args)
    plan = load_plan(args.plan)
    try:
        page = plan_html(asm, plan, max_triangles=budget)
    except InputError as exc:
        raise InputError(f"{args.plan}: {exc}") from None
    target.write_text(page)
    print(f"wrote {target}")
    return EXIT_OK
