"""``assemblyplan plan``: plan a disassembly, have it verified, print a summary or the plan.

``--method`` picks a planner of the registry (:func:`assemblyplan.planners.names`); each
planner flag sets one option of that planner (:data:`~assemblyplan.cli.common.PLANNER_FLAGS`),
and a flag the planner does not have is a usage error. The exit code is the verdict's
(:attr:`assemblyplan.plans.Verdict.exit_code`): 0 disassemblable, 1 interlocked, 5 partial,
3 unknown. A BurrTools puzzle (``.xmpuzzle``) plans every stored assembly of a problem, each
with the pieces it places (the ones it leaves out are named: a line ``not placed: ...`` and
``extra["unplaced"]``). Planning every stored assembly (no ``--solution``, or ``--all``), one
that cannot be built is a line ``not planned: <file>: problem P: solution K: <fault>`` (in
JSON an entry ``{"problem", "solution", "error", ...}``) and the others are still planned; the
exit code is then 2 (:func:`puzzle_exit`). A fault of the one ``--solution K`` chosen is an
error, exit 2, as for any input.

Examples
--------
>>> combined_exit(["disassemblable", "partial", "interlocked"])
1
>>> combined_exit(["interlocked", "unknown"]), combined_exit(["partial"]), combined_exit([])
(3, 5, 0)
>>> puzzle_exit(["disassemblable"], 0), puzzle_exit(["disassemblable"], 1)
(0, 2)
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import Any

from assemblyplan import planners
from assemblyplan.cli.batch import add_batch_flags, check_batch_flags, run_batch
from assemblyplan.cli.common import (
    Output,
    RemovedFlag,
    UsageError,
    add_force,
    add_inputs,
    add_limit_flags,
    add_planner_flags,
    add_puzzle_args,
    budget_cells,
    check_planner_flags,
    check_puzzle_flags,
    dumps_json,
    given_options,
    is_puzzle,
    limits_from,
    load_inputs,
    output,
    plural,
    progress_bar,
    resolve_inputs,
    same_file,
    time_limit,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``plan`` subcommand."""
    pl: argparse.ArgumentParser = subparsers.add_parser(
        "plan",
        help="plan a disassembly of an assembly file and verify it",
        description="Plan how to take an assembly apart (.json, .svg, a BurrTools "
        ".xmpuzzle, a folder of mesh files or a list of them), check the plan with the "
        "independent verifier, and print a summary or the plan. Exit code: 0 disassemblable, "
        "1 interlocked, 5 partial, 3 unknown, 2 usage or bad input (also when a stored "
        "assembly of a puzzle could not be planned; the others still are).",
    )
    add_inputs(pl, "assembly file (.json, .svg, a BurrTools .xmpuzzle, or one mesh file)")
    pl.add_argument(
        "--method",
        default="translational",
        choices=list(planners.names()),
        help="planner: translational = coordinated straight-line moves, complete disassembly, "
        "group moves when orthogonal and the D-node search otherwise (paper §4.3, §5.3; "
        "default); dnodes = the D-node search everywhere; moves = group moves along the axes "
        "(orthogonal assemblies); mhanded = one simultaneous one-shot motion per step (§4.2)",
    )
    pl.add_argument(
        "--quiet", action="store_true", help="no progress bar on stderr for long searches"
    )
    pl.add_argument(
        "--progress",
        action="store_true",
        help="when stderr is no terminal (a log), a progress line every few seconds",
    )
    pl.add_argument("--json", action="store_true", help="print the plan as JSON")
    pl.add_argument("-o", "--output", metavar="PLAN", help="write the plan to this JSON file")
    add_force(pl)
    add_limit_flags(pl)
    pl.add_argument(
        "--time-limit",
        metavar="S",
        help="seconds for the whole command before 'unknown' (a positive finite number; "
        "no limit without the flag)",
    )
    pl.add_argument(
        "--budget-cells",
        type=int,
        metavar="N",
        help="most cells or configurations tested before 'unknown'",
    )
    flags = pl.add_argument_group(
        "planner flags (each applies to the methods that have the option)",
        "translational, dnodes: --order, --no-reduction, --unbounded-test, --no-decoupling, "
        "--no-peeling; moves: --no-decoupling, --no-peeling; mhanded: --no-heuristic, "
        "--search, --min-hands, --unbounded-test",
    )
    add_planner_flags(flags)
    for flag, instead in (
        ("--engine", "the method chooses the search (--method moves, --method dnodes)"),
        ("--best-first", "use --order best"),
        ("--cells", "the cell deciders are compared by 'assemblyplan bench' only"),
    ):
        nargs = 0 if flag == "--best-first" else "?"
        pl.add_argument(flag, action=RemovedFlag, nargs=nargs, instead=instead)
    burr = pl.add_argument_group("BurrTools puzzles (.xmpuzzle)")
    add_puzzle_args(burr)
    burr.add_argument(
        "--all", action="store_true", help="every stored solution of the problem (the default)"
    )
    burr.add_argument(
        "--fewest",
        action="store_true",
        help="also report the fewest moves to the first separation (plain breadth-first move "
        "search, no backtracking over separations)",
    )
    burr.add_argument(
        "--export",
        metavar="OUT.xmpuzzle",
        help="write a copy of the puzzle with our plans stored as BurrTools separations",
    )
    add_batch_flags(pl)
    pl.set_defaults(func=run)
    return pl


def combined_exit(verdicts: Sequence[Any]) -> int:
    """The exit code of several plans: 3 if any unknown, else 1 if any interlocked, else 5 if
    any partial, else 0."""
    from assemblyplan.plans import Verdict

    found = {Verdict(str(v)) for v in verdicts}
    for verdict in (Verdict.UNKNOWN, Verdict.INTERLOCKED, Verdict.PARTIAL):
        if verdict in found:
            return verdict.exit_code
    return Verdict.DISASSEMBLABLE.exit_code


def puzzle_exit(verdicts: Sequence[Any], faults: int) -> int:
    """The exit code of a puzzle's plans: 2 (bad input) when ``faults`` stored assemblies
    could not be planned, else :func:`combined_exit` of the verdicts."""
    from assemblyplan.cli.common import EXIT_USAGE

    return EXIT_USAGE if faults else combined_exit(verdicts)


def _check(args: argparse.Namespace) -> tuple[dict[str, Any], Output | None, Output | None]:
    """Every misuse of ``plan`` as a :class:`UsageError` (before any work); the planner options
    given, the plan file (``-o``) and the exported puzzle (``--export``)."""
    read = resolve_inputs(args)
    check_puzzle_flags(args)
    options = given_options(args)
    check_planner_flags(args.method, options)
    args.time_limit = time_limit(args.time_limit)
    budget_cells(args.budget_cells)
    if args.output and args.export and same_file(args.output, args.export):
        raise UsageError(f"-o and --export name the same file {args.output}")
    return options, output(args.output, args, *read), output(args.export, args, *read)


def run(args: argparse.Namespace) -> int:
    """Plan ``args.file``; the exit code of the verdict."""
    from assemblyplan.budget import Budget

    check_batch_flags(args)
    if args.summary is not None:
        return run_batch(args)
    # one budget for the whole command: started before the planners and the file are loaded
    seconds = time_limit(args.time_limit)
    budget = Budget(seconds, budget_cells(args.budget_cells))
    options, plan_out, export_out = _check(args)
    bar = progress_bar(args.quiet, args.progress)
    budget.progress = bar
    if is_puzzle(args.file):
        return _run_puzzle(args, options, budget, plan_out, export_out)
    from assemblyplan.api import plan
    from assemblyplan.budget import Exhausted

    try:
        try:
            # loading is inside --time-limit too
            asm = load_inputs(args, budget)
        except Exhausted as exc:
            return _unknown_while_loading(args, exc, budget, plan_out)
        result = plan(asm, args.method, budget=budget, **options)
    finally:
        if bar is not None:
            bar.close()
    return _emit(args, result, plan_out, lambda: summary(asm, result), asm)


def _run_puzzle(
    args: argparse.Namespace,
    options: dict[str, Any],
    budget: Any,
    plan_out: Output | None,
    export_out: Output | None,
) -> int:
    from assemblyplan.budget import Exhausted
    from assemblyplan.io.plan_file import plan_json
    from assemblyplan.io.xmpuzzle import read_xmpuzzle, write_xmpuzzle
    from assemblyplan.puzzles import PuzzleFault, plan_solution, select_solutions, try_plan_solution

    if args.method == "mhanded":
        raise UsageError("puzzles are planned with --method translational, dnodes or moves")
    try:
        try:
            # inside --time-limit too
            puzzle = read_xmpuzzle(args.file, budget=budget, limits=limits_from(args))
        except Exhausted as exc:
            return _unknown_while_loading(args, exc, budget, plan_out)
        problem = args.problem or 0
        one = None if args.all else args.solution
        chosen = select_solutions(puzzle, problem, one)
        # every stored assembly: one that cannot be built is reported, the rest still planned
        attempt = plan_solution if one is not None else try_plan_solution
        entries: list[Any] = []
        for k in chosen:
            r = attempt(
                puzzle, problem, k, fewest=args.fewest, method=args.method, budget=budget, **options
            )
            entries.append(r)
            if args.json:
                continue
            if isinstance(r, PuzzleFault):
                print(f"not planned: {r.error}")
                continue
            print(summary(r.assembly, r.plan))
            if r.unplaced:
                print(f"  not placed: {', '.join(r.unplaced)}")
            print(_burr_line(r))
    finally:
        if budget.progress is not None:
            budget.progress.close()
    results = [r for r in entries if not isinstance(r, PuzzleFault)]
    faults = [r for r in entries if isinstance(r, PuzzleFault)]
    data: Any = [
        r.to_dict() if isinstance(r, PuzzleFault) else plan_json(r.plan, r.assembly)
        for r in entries
    ]
    if len(entries) == 1:
        data = data[0]
    if plan_out is not None:
        plan_out.write_json(data)
    exported = False
    if export_out is not None:
        separated = [(r, r.separation) for r in results if r.separation is not None]
        if separated:
            # every separation into one copy of the puzzle, renamed into place once complete
            with export_out.staged(".xmpuzzle") as tmp:
                source = args.file
                for r, sep in separated:
                    write_xmpuzzle(source, tmp, r.problem, r.solution, sep)
                    source = str(tmp)
            exported = True
        else:
            print("assemblyplan: nothing to export (no plan in voxel moves)", file=sys.stderr)
    if args.json:
        print(dumps_json(data))
    else:
        if args.output:
            print(f"wrote {args.output}")
        if exported:
            print(f"wrote {args.export}")
    if faults:
        tried = plural(len(entries), "stored assembly", "stored assemblies")
        which = ", ".join(str(f.solution) for f in faults)
        print(
            f"assemblyplan: {len(faults)} of {tried} not planned (solution {which}); exit code 2",
            file=sys.stderr,
        )
    return puzzle_exit([r.plan.verdict for r in results], len(faults))


def _unknown_while_loading(
    args: argparse.Namespace, exc: Any, budget: Any, plan_out: Output | None
) -> int:
    """The budget ran out while the file was read: verdict ``unknown`` (exit 3), no tree."""
    from assemblyplan.plans import Plan, Stats, Verdict

    seconds = float(budget.elapsed())
    result = Plan(
        Verdict.UNKNOWN,
        None,
        stats=Stats(seconds={"load": seconds, "total": seconds}),
        extra={"method": args.method, "undecided_while": "loading"},
        reason=exc.reason.value,
    )
    text = (
        f"{args.file}: unknown (undecided): reason {exc.reason.value} while reading the "
        f"file; {seconds:.3f} s"
    )
    return _emit(args, result, plan_out, lambda: text)


def _emit(
    args: argparse.Namespace,
    result: Any,
    plan_out: Output | None,
    text: Callable[[], str],
    asm: Any = None,
) -> int:
    """Write the plan (``-o``), print it as JSON or as the text ``text()``; its exit code.
    With the assembly ``asm``, grid coordinates are written as whole numbers
    (:func:`assemblyplan.io.plan_file.plan_json`)."""
    from assemblyplan.io.plan_file import plan_json

    data = result.to_dict() if asm is None else plan_json(result, asm)
    if plan_out is not None:
        plan_out.write_json(data)
    if args.json:
        print(dumps_json(data))
    else:
        print(text())
        if plan_out is not None:
            print(f"wrote {plan_out}")
    return int(result.verdict.exit_code)


def _burr_line(r: Any) -> str:
    if r.moves is None:
        ours = "no separation" if r.plan.verdict != "disassemblable" else "not in voxel moves"
    else:
        ours = f"level {r.level} (first separation {plural(r.moves, 'move')})"
    line = f"  BurrTools: {ours}"
    if r.stored_level is not None:
        line += f"; stored level {r.stored_level} ({plural(r.stored_moves, 'move')})"
        if r.within_stored is not None:
            line += ": no more moves" if r.within_stored else ": MORE moves than stored"
    if r.fewest_moves is not None:
        line += f"; fewest to the first separation: {r.fewest_moves}"
    return line


# -- the text summary --------------------------------------------------------------------------


_HEADS = {
    "disassemblable": "disassemblable",
    "interlocked": "interlocked (proved)",
    "partial": "partial (some groups come apart; the rest is proved interlocked)",
    "unknown": "unknown (undecided)",
}
_ONESHOT_HEADS = {
    "interlocked": "interlocked (proved for one-shot motions)",
    "partial": "partial (some groups come apart; no one-shot motion separates the rest)",
}


def _names(groups: Any) -> str:
    return "; ".join(", ".join(g) for g in groups)


def _fmt_vec(v: Sequence[float]) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def summary(asm: Any, plan: Any) -> str:
    """The text summary of a plan: the verdict first, then the plan, the claims, the counts."""
    verdict = str(plan.verdict)
    oneshot = plan.extra.get("method") == "mhanded"
    head = _HEADS.get(verdict, verdict)
    if oneshot:
        head = _ONESHOT_HEADS.get(verdict, head)
    lines = [f"{asm.name}: {plural(len(asm.parts), 'part')}, base {asm.base!r}: {head}"]
    decided_by = plan.extra.get("decided_by")
    searched = len(asm.parts) > 1  # a single part: nothing to do, no search ran
    if decided_by:
        lines.append(f"  {decided_by}")
    if searched:
        lines += _oneshot_lines(asm, plan) if oneshot else _tree_lines(plan, asm.base)
    lines += _verdict_lines(plan, oneshot)
    if plan.tree is not None and plan.tree.escape is not None:
        lines.append(f"  verified: {'yes' if plan.verified else 'no'}")
    if verdict != "unknown" and searched:  # the unknown line has the counts
        lines += _count_lines(plan, oneshot)
    return "\n".join(lines)


def _undecided(plan: Any) -> set[tuple[str, ...]]:
    return {tuple(u) for u in plan.extra.get("undecided", []) or []}


LISTED_MOVES = 12
"""The text summary lists every move of a separation of at most this many moves; of a longer
one its first ``LISTED_MOVES - 2`` and its last (the move out), with ``... k more`` between."""

LISTED_SEPARATIONS = 20
"""The text summary lists the moves of this many separations; the rest are counted in one line
(stuck and undecided groups are always named). The plan file has every move."""


def _listed(steps: Sequence[Any]) -> list[str]:
    """The lines of one separation's moves (:data:`LISTED_MOVES`)."""
    lines = [f"    {s.index}. {s.text}" for s in steps]
    if len(lines) <= LISTED_MOVES:
        return lines
    head = LISTED_MOVES - 2
    return [*lines[:head], f"    ... {len(lines) - head - 1} more", lines[-1]]


def _tree_lines(plan: Any, base: str | None = None) -> list[str]:
    """Per separation (prefix order of the tree) its groups and its moves, numbered, in the
    notation of :func:`assemblyplan.steps.plan_steps`; the stuck and undecided groups."""
    from assemblyplan.steps import separations

    lines: list[str] = []
    undecided = _undecided(plan)
    by_separation: dict[int, list[Any]] = {}
    for step in plan.steps(base):
        by_separation.setdefault(step.separation, []).append(step)
    hidden, hidden_moves = 0, 0
    for number, _, node in separations(plan.tree):
        if node.escape is None:
            what = "undecided" if tuple(node.parts) in undecided else "stuck"
            lines.append(f"  {', '.join(node.parts)}: {what}")
            continue
        if number == 0:  # one group: nothing comes apart here
            continue
        steps = by_separation[number]
        if number > LISTED_SEPARATIONS:
            hidden, hidden_moves = hidden + 1, hidden_moves + len(steps)
            continue
        groups = " | ".join(", ".join(g) for g in node.groups())
        lines.append(f"  separation {number}: {groups}; {plural(len(steps), 'move')}")
        lines += _listed(steps)
    if hidden:
        lines.append(
            f"  ... {plural(hidden, 'more separation')} ({plural(hidden_moves, 'move')}; the "
            "plan file lists them all)"
        )
    return lines


def _oneshot_lines(asm: Any, plan: Any) -> list[str]:
    extra = plan.extra
    if plan.tree is None or plan.tree.escape is None:
        return []
    hands = extra.get("hands")
    word = "hand" if hands == 1 else "hands"
    lines = [f"  one-shot motion with {hands} {word}:"]
    vel = extra.get("velocities") or {}
    for group in extra.get("groups") or []:
        v = vel.get(group[0], [0.0] * asm.dimension)
        label = "stays (base)" if asm.base in group else f"moves {_fmt_vec(v)}"
        lines.append(f"    {', '.join(group)}: {label}")
    if "min_hands" in extra:
        how = "proved" if extra.get("min_hands_proved") else "upper bound"
        lines.append(f"  fewest hands: {extra['min_hands']} ({how})")
    children = len(plan.tree.children)
    if children:
        lines.append(f"  then {plural(children, 'group')} taken apart by one-shot motions in turn")
    return lines


def _certificate_note(plan: Any) -> str:
    if plan.certificate is not None:
        return "certificate attached ('assemblyplan verify' re-checks it)"
    return "no certificate ('assemblyplan verify' cannot re-check the claim)"


def _verdict_lines(plan: Any, oneshot: bool) -> list[str]:
    verdict = str(plan.verdict)
    undecided = _undecided(plan)
    proved = [s for s in plan.stuck if tuple(s) not in undecided]
    by = " by a one-shot motion" if oneshot else ""
    lines: list[str] = []
    if verdict == "interlocked":
        lines.append(
            f"  proved interlocked: no {'one-shot ' if oneshot else ''}motion separates any "
            f"part (exhaustive search); {_certificate_note(plan)}"
        )
    elif proved:
        lines.append(
            f"  proved interlocked (cannot be separated{by}): {_names(proved)}; "
            + _certificate_note(plan)
        )
    if undecided:
        lines.append(f"  undecided (search gave out): {_names(sorted(undecided))}")
    if verdict == "unknown":
        s = plan.stats
        unit = "configuration" if plan.extra.get("engine") == "moves" else "cell"
        lines.append(
            f"  unknown: reason {plan.reason}; explored {plural(s.cells, unit)}, "
            f"{plural(s.unboundedness_tests, 'unboundedness test')}, {plural(s.lp_calls, 'LP')}; "
            f"{float(s.seconds.get('total', 0.0)):.3f} s"
        )
    return lines


ENGINE_WORDS = {
    "moves": "group moves along the axes",
    "dnodes": "D-node search",
    "floorgraph": "D-node search, floorgraph cells",
}
"""How the summary names the search that ran (``extra["engine"]``)."""


def _counts(*counts: tuple[int, str]) -> str:
    """``"3 cells, 2 LPs"``: the counts that are not zero (all of them when every one is)."""
    shown = [plural(n, word) for n, word in counts if n] or [plural(counts[0][0], counts[0][1])]
    return ", ".join(shown)


def _count_lines(plan: Any, oneshot: bool) -> list[str]:
    """The work done, in words: what was searched, how much, and how long it took.

    Examples
    --------
    >>> _counts((0, "cell"), (2, "LP")), _counts((0, "configuration"), (0, "LP"))
    ('2 LPs', '0 configurations')
    """
    s, extra = plan.stats, plan.extra
    total = float(s.seconds.get("total", 0.0))
    if oneshot:
        settled = (
            f", {s.heuristic_settled} pairs settled by the projection heuristic"
            if s.heuristic_settled
            else ""
        )
        work = _counts(
            (s.cells, "cell"), (s.unboundedness_tests, "unboundedness test"), (s.lp_calls, "LP")
        )
        return [f"  work: {work}{settled}; {total:.3f} s in all"]
    engine = extra.get("engine")
    unit = "configuration" if engine == "moves" else "cell"
    how = f" ({ENGINE_WORDS.get(engine, engine)})" if engine else ""
    searches = f"{plural(s.searches, 'search', 'searches')} " if s.searches else ""
    work = _counts(
        (s.cells, unit),
        (s.unboundedness_tests, "unboundedness test"),
        (s.lp_calls, "LP"),
        (s.graph_calls, "graph call"),
    )
    lines = [f"  work{how}: {searches}over {work}; {total:.3f} s in all"]
    first = extra.get("first_separation")
    if isinstance(first, dict):
        split = extra.get("decoupled") or extra.get("peeled")
        what = "first separation of each group split off" if split else "first separation"
        work = _counts(
            (int(first.get("cells") or 0), unit),
            (int(first.get("unboundedness_tests") or 0), "unboundedness test"),
            (int(first.get("lp_calls") or 0), "LP"),
        )
        lines.append(f"  {what}: {work}; {float(first.get('seconds') or 0.0):.3f} s")
    return lines
