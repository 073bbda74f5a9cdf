"""``assemblyplan verify FILE PLAN``: re-check a plan file with the independent verifier.

The verifier (:func:`assemblyplan.checker.verify`) checks every motion of the plan, that the plan
belongs to this assembly, that the verdict agrees with the tree, and re-checks each negative
claim (parts claimed interlocked) by the plan's certificate when it has one. The output says how
many motions were checked and, for ``interlocked`` and ``partial`` plans, one line per claim:
re-checked by a certificate, or not re-checked. Exit code 0 when the plan holds, 1 when it
fails.
"""

from __future__ import annotations

import argparse
from typing import Any

from assemblyplan.cli.common import (
    EXIT_INTERLOCKED,
    EXIT_OK,
    add_base,
    add_limit_flags,
    add_puzzle_args,
    load_assembly,
    load_plan,
    plural,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``verify`` subcommand."""
    ve: argparse.ArgumentParser = subparsers.add_parser(
        "verify",
        help="check a plan file with the independent verifier",
        description="Re-check a plan file against an assembly with the independent verifier: "
        "its motions, that it was made for this assembly, and its claims of interlocked parts "
        "(by the plan's certificate, when it has one). Exit code 0 when the plan holds, 1 when "
        "it fails, 2 for bad input.",
    )
    ve.add_argument(
        "file", help="assembly file, mesh file, or folder of mesh files (one part per file)"
    )
    add_base(ve)
    ve.add_argument("plan", help="plan file (JSON) written by 'assemblyplan plan -o'")
    add_puzzle_args(ve)
    add_limit_flags(ve)
    ve.set_defaults(func=run)
    return ve


def report_lines(report: Any, plan: Any) -> list[str]:
    """The lines under the head: the faults, then how each claim was treated.

    Examples
    --------
    >>> from types import SimpleNamespace as NS
    >>> report_lines(NS(failures=(), claims=("claim for (A) re-checked",)), NS(verdict="x"))
    ['  claim for (A) re-checked']
    """
    lines = [f"  {failure}" for failure in report.failures]
    claims = tuple(getattr(report, "claims", ()) or ())
    lines += [f"  {claim}" for claim in claims]
    verdict = str(plan.verdict)
    if not claims and verdict in ("interlocked", "partial"):
        lines.append(f"  the {verdict} claim is not re-checked (the verifier lists no claims)")
    if verdict == "unknown":
        lines.append("  the verdict is unknown: only the motions are checked, nothing is claimed")
    return lines


def run(args: argparse.Namespace) -> int:
    """Verify ``args.plan`` for ``args.file``; 0 when it holds, 1 when it fails."""
    from assemblyplan.api import verify

    asm = load_assembly(args)
    plan = load_plan(args.plan)
    report = verify(asm, plan)
    checked = plural(int(report.steps_checked), "motion")
    if report.ok:
        print(f"{args.plan}: the plan holds for {args.file} ({checked} checked)")
    else:
        print(f"{args.plan}: the plan FAILS for {args.file} ({checked} checked):")
    for line in report_lines(report, plan):
        print(line)
    return EXIT_OK if report.ok else EXIT_INTERLOCKED
