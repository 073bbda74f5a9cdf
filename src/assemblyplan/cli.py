"""The ``assemblyplan`` command line.

Subcommands:

* ``assemblyplan plan FILE [--method mhanded] [--json] [-o plan.json] [--min-hands] ...``:
  plan a disassembly, verify it, print a summary (or the plan as JSON).
* ``assemblyplan plan PUZZLE.xmpuzzle [--problem N] [--solution K | --all] [--export OUT]``:
  every stored assembly of a BurrTools puzzle, with BurrTools' move counts and level strings.
* ``assemblyplan convert PUZZLE.xmpuzzle -o DIR``: the stored assemblies as JSON files.
* ``assemblyplan verify FILE plan.json``: re-check a plan file with the independent verifier.
* ``assemblyplan animate FILE plan.json -o out.gif|out.mp4|out.png``: pictures of a plan.
* ``assemblyplan bench unbounded [--quick] [--planning] [--json FILE]``: the paper's Table 2
  (§5.1) measured here, beside the paper's figures; ``--planning`` adds planning-size cells.
* ``assemblyplan bench mhanded [PATHS]``: the m-handed examples with and without the heuristic
  (§5.2).
* ``assemblyplan bench translational [PATHS]``, ``assemblyplan bench burr PATHS``: translational
  examples by engine; BurrTools puzzles against their stored disassemblies.

Exit codes: 0 success (``plan``: a motion was found; ``verify``: the plan holds), 1 proved
interlocked (``verify``: the plan fails), 2 bad input or usage, 3 unknown (a budget ran out),
4 internal error. No traceback reaches the user unless ``ASSEMBLYPLAN_DEBUG=1`` is set.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from typing import Any

EXIT_OK = 0
EXIT_INTERLOCKED = 1
EXIT_USAGE = 2
EXIT_UNKNOWN = 3
EXIT_INTERNAL = 4


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="assemblyplan",
        description="Decide whether an assembly of rigid parts can be taken apart by "
        "translations, and how.",
    )
    p.add_argument("-V", "--version", action="store_true", help="print the version and exit")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)
    pl = sub.add_parser(
        "plan",
        help="plan a disassembly of an assembly file and verify it",
        description="Plan how to take an assembly apart (.json or .svg), check the plan with "
        "the independent verifier, and print a summary or the plan.",
    )
    pl.add_argument("file", help="assembly file (.json, .svg, or a BurrTools .xmpuzzle)")
    pl.add_argument(
        "--method",
        default="translational",
        choices=["translational", "mhanded"],
        help="planner: translational = coordinated straight-line moves through "
        "configuration-space cells, complete disassembly (paper §4.3, default); mhanded = one "
        "simultaneous one-shot motion per step (paper §4.2)",
    )
    pl.add_argument(
        "--engine",
        default="auto",
        choices=["auto", "dnodes", "facets", "moves"],
        help="translational: D-node search (any polytopes; per-pair floorgraph cells when "
        "orthogonal), facets (D-nodes of one facet per obstacle, to compare), group moves along "
        "the axes (orthogonal assemblies, exact and fast), or auto (moves when orthogonal; "
        "default)",
    )
    pl.add_argument(
        "--order",
        default="breadth",
        choices=["breadth", "depth", "best"],
        help="translational D-node search: breadth first (fewest cell changes; default), depth "
        "first (successors built as they are taken, the parts that just moved first: fast "
        "when a long way leads out, with longer plans) or best first (the most open D-node)",
    )
    pl.add_argument(
        "--best-first",
        action="store_true",
        help="the same as --order best",
    )
    pl.add_argument(
        "--no-reduction",
        action="store_true",
        help="translational: keep every obstacle in every D-node (paper §4.3.5, to compare)",
    )
    pl.add_argument(
        "--no-decoupling",
        action="store_true",
        help="translational: do not split the assembly at a part that separates its reduced "
        "D-node graph (paper §5.3), nor peel groups off a frame of a few parts (to compare)",
    )
    pl.add_argument(
        "--quiet", action="store_true", help="no progress bar on stderr for long searches"
    )
    pl.add_argument("--json", action="store_true", help="print the plan as JSON")
    pl.add_argument("-o", "--output", metavar="PLAN", help="write the plan to this JSON file")
    pl.add_argument(
        "--min-hands",
        action="store_true",
        help="also find the fewest hands of a one-shot motion (proved optimal, or a bound)",
    )
    pl.add_argument("--time-limit", type=float, metavar="S", help="seconds before 'unknown'")
    pl.add_argument(
        "--budget-cells", type=int, metavar="N", help="most cells tested before 'unknown'"
    )
    pl.add_argument(
        "--no-heuristic",
        action="store_true",
        help="mhanded: do not drop disjunctions implied by the convex cell (paper §4.2.1)",
    )
    pl.add_argument(
        "--search",
        default="backtrack",
        choices=["backtrack", "dnf"],
        help="mhanded: explore the normal form by pruned backtracking (default) or cell by "
        "cell as the paper does",
    )
    pl.add_argument(
        "--unbounded-test", default="new", choices=["new", "simple"], help="paper §3.3 or §3.2"
    )
    pl.add_argument(
        "--cells",
        default="auto",
        choices=["auto", "lp", "graph", "mixed"],
        help="D-node search: decide cells by LPs, or by graph algorithms on difference "
        "constraints (orthogonal assemblies), mixed (graph feasibility, LP unboundedness "
        "tests), or auto (graph when orthogonal; default)",
    )
    burr = pl.add_argument_group("BurrTools puzzles (.xmpuzzle)")
    _puzzle_args(burr)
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
    ve = sub.add_parser("verify", help="check a plan file with the independent verifier")
    ve.add_argument("file", help="assembly file")
    ve.add_argument("plan", help="plan file (JSON) written by 'assemblyplan plan -o'")
    _puzzle_args(ve)
    cv = sub.add_parser(
        "convert",
        help="write the stored assemblies of a BurrTools puzzle as assembly JSON files",
        description="Write every stored solution of every problem of a .xmpuzzle file as an "
        "assembly file (format 1) named STEM-pN-sK.json in DIR.",
    )
    cv.add_argument("file", help="BurrTools puzzle (.xmpuzzle)")
    cv.add_argument("-o", "--output", required=True, metavar="DIR", help="folder to write")
    an = sub.add_parser("animate", help="draw a plan: GIF or MP4 animation, PNG storyboard")
    an.add_argument("file", help="assembly file")
    an.add_argument("plan", help="plan file (JSON)")
    _puzzle_args(an)
    an.add_argument(
        "-o", "--output", required=True, metavar="OUT", help="out.gif, out.mp4 or out.png"
    )
    an.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    an.add_argument("--seconds", type=float, default=4.0, help="length of the animation")
    bench = sub.add_parser("bench", help="reproduce the paper's tables on this machine")
    bsub = bench.add_subparsers(dest="bench", metavar="BENCHMARK", required=True)
    ub = bsub.add_parser(
        "unbounded",
        help="Table 2: simple vs new unboundedness test on random cells (paper §5.1)",
        description="Table 2 of the paper (random homogeneous cells a-h), measured here, "
        "with one bare feasibility LP per cell (the lower bound of Lemma 4) and the paper's "
        "figures beside ours.",
    )
    ub.add_argument(
        "--quick",
        action="store_true",
        help="cap the simple test at a few feasibility tests and extrapolate (T = 2 d t / f), "
        "as the paper does; finishes in under a minute",
    )
    ub.add_argument(
        "--planning",
        action="store_true",
        help="also measure planning-size cells (d = 10, 20, 40, sparse pair rows)",
    )
    ub.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    ub.add_argument("--seed", type=int, default=0, help="random seed of the cells (default 0)")
    ub.add_argument(
        "--scale",
        type=_positive_float,
        default=1.0,
        metavar="S",
        help="run the cases at S times the paper's dimensions (default 1; e.g. 0.1 for a "
        "smoke run)",
    )
    mb = bsub.add_parser(
        "mhanded",
        help="m-handed examples with and without the heuristic (paper §5.2)",
        description="Per m-handed example: parts, separated and nonseparated pairs, cells "
        "tested with the heuristic and without it (plain normal form, budgeted and "
        "extrapolated), unboundedness tests, time; the paper's figures beside ours.",
    )
    mb.add_argument(
        "paths", nargs="*", default=["examples"], help="example files or folders (examples/)"
    )
    mb.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    mb.add_argument(
        "--baseline-budget",
        type=int,
        default=2**14 + 1,
        metavar="N",
        help="cells the baseline without the heuristic may test (default 2^14 + 1)",
    )
    tb = bsub.add_parser(
        "translational",
        help="translational examples: engines and D-node reduction (paper §4.3, §5.3)",
        description="Per translational example: verdict, moves to the first separation, "
        "nodes, unboundedness tests, LPs and seconds, with the default engine, the D-node "
        "search, and the D-node search without reduction.",
    )
    tb.add_argument(
        "paths", nargs="*", default=["examples", "examples/voxel"], help="files or folders"
    )
    tb.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    tb.add_argument(
        "--time-limit", type=float, default=30.0, metavar="S", help="seconds per run (30)"
    )
    tb.add_argument(
        "--runs",
        default="auto,dnodes,no-reduction",
        help="comma-separated runs among auto, dnodes, depth-first, no-reduction",
    )
    bb = bsub.add_parser(
        "burr",
        help="BurrTools puzzles: every stored assembly planned, moves against the stored ones",
        description="Per .xmpuzzle file: pieces, assemblies checked, verdicts, agreement of our "
        "first separation with the stored one (no more moves), seconds per assembly.",
    )
    bb.add_argument("paths", nargs="+", help=".xmpuzzle files or folders")
    bb.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    bb.add_argument(
        "--time-limit", type=float, default=60.0, metavar="S", help="seconds per assembly (60)"
    )
    pp = bsub.add_parser(
        "paper",
        help="Tables 3-5 of the paper (§5.3): cube, bookcase, desks, simple vs new test",
        description="The D-node search with LP cells on the paper's models (examples/paper): "
        "U-tests and seconds in the simple test, the new test and the rest of the search, for "
        "the first unbounded cell (Table 3), complete disassembly (Table 4) and complete "
        "disassembly without reduction (Table 5), decoupled and not, beside the paper's.",
    )
    pp.add_argument("folder", nargs="?", default="examples/paper", help="the models' folder")
    pp.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    pp.add_argument(
        "--time-limit", type=float, default=120.0, metavar="S", help="seconds per run (120)"
    )
    pp.add_argument("--tables", default="3,4,5", help="comma-separated among 3, 4, 5")
    pp.add_argument(
        "--orders",
        default="breadth",
        help="D-node search orders, comma-separated among breadth, depth, best (breadth; Table "
        "5 takes the first)",
    )
    return p


def _puzzle_args(group: Any) -> None:
    group.add_argument(
        "--problem", type=int, default=0, metavar="N", help=".xmpuzzle: problem N (from 0)"
    )
    group.add_argument(
        "--solution",
        type=int,
        metavar="K",
        help=".xmpuzzle: stored solution K (from 0; plan: default every one, else the first)",
    )


def _is_puzzle(path: str) -> bool:
    return path.lower().endswith(".xmpuzzle")


def _load_assembly(args: argparse.Namespace) -> Any:
    """The assembly of ``args.file``; for a puzzle, of ``--problem`` / ``--solution``."""
    from assemblyplan.api import load

    if _is_puzzle(args.file):
        from assemblyplan.io import load_xmpuzzle

        return load_xmpuzzle(args.file, args.problem, args.solution or 0)
    return load(args.file)


def _table(rows: Any, text: str, key: str, json_path: str | None, missing: str) -> int:
    """Print a benchmark's table and write its rows as ``{key: rows}``; usage error if none."""
    if not rows:
        print(f"assemblyplan: {missing}", file=sys.stderr)
        return EXIT_USAGE
    print(text)
    return _write_json(json_path, {key: rows})


def _write_json(path: str | None, data: Any) -> int:
    """Write ``data`` to ``path`` (if given) and say so; the exit code."""
    if not path:
        return EXIT_OK
    try:
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(data, fh, indent=2)
            fh.write("\n")
    except OSError as exc:
        print(f"assemblyplan: cannot write {path}: {exc.strerror}", file=sys.stderr)
        return EXIT_USAGE
    print(f"wrote {path}")
    return EXIT_OK


def _bench_translational(args: argparse.Namespace) -> int:
    from pathlib import Path

    from assemblyplan.bench.translational import format_translational, run_translational

    paths = [p for p in args.paths if Path(p).exists()] or args.paths
    rows = run_translational(
        paths,
        time_limit=args.time_limit,
        runs=tuple(r.strip() for r in args.runs.split(",")),
        progress=_progress,
    )
    missing = "no translational examples with expected answers"
    return _table(rows, format_translational(rows), "translational", args.json, missing)


def _bench_mhanded(args: argparse.Namespace) -> int:
    from assemblyplan.bench.mhanded import format_mhanded, run_mhanded

    rows = run_mhanded(args.paths, baseline_budget=args.baseline_budget, progress=_progress)
    missing = "no m-handed examples with expected answers found"
    return _table(rows, format_mhanded(rows), "mhanded", args.json, missing)


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"must be in (0, 1]; got {text}")
    return value


def _progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _bench_unbounded(args: argparse.Namespace) -> int:
    from assemblyplan.bench import unbounded as ub

    sink = None
    if args.json:  # fail before a minute of measuring, not after
        try:
            sink = open(args.json, "w", encoding="utf-8")  # noqa: SIM115
        except OSError as exc:
            print(f"assemblyplan: cannot write {args.json}: {exc.strerror}", file=sys.stderr)
            return EXIT_USAGE
    t0 = time.perf_counter()
    out: dict[str, Any] = {"seed": args.seed, "quick": bool(args.quick), "scale": args.scale}
    try:
        rows = ub.run_table2(
            quick=args.quick, seed=args.seed, progress=_progress, d_scale=args.scale
        )
        out["table2"] = rows
        print(ub.format_table2(rows))
        if args.planning:
            prow = ub.run_planning(seed=args.seed, quick=args.quick)
            out["planning"] = prow
            print()
            print(ub.format_planning(prow))
        out["seconds"] = time.perf_counter() - t0
        if sink is not None:
            json.dump(out, sink, indent=2)
            sink.write("\n")
            print(f"wrote {args.json}")
    finally:
        if sink is not None:
            sink.close()
    return EXIT_OK


def _load_plan(path: str) -> Any:
    from assemblyplan.errors import InputError
    from assemblyplan.plan import Plan

    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        return Plan.from_dict(data)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def _fmt_vec(v: Sequence[float]) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def _summary(asm: Any, plan: Any) -> str:
    lines = [f"{asm.name}: {len(asm.parts)} parts, base {asm.base!r}: {plan.verdict}"]
    extra, stats = plan.extra, plan.stats
    if extra.get("method") == "translational":
        return _summary_translational(asm, plan)
    if plan.verdict == "disassemblable":
        hands = extra.get("hands")
        lines.append(f"  one-shot motion with {hands} hand{'s' if hands != 1 else ''}:")
        vel = extra.get("velocities") or {}
        for group in extra.get("groups", []):
            v = vel.get(group[0], [0.0, 0.0])
            label = "stays (base)" if asm.base in group else f"moves {_fmt_vec(v)}"
            lines.append(f"    {', '.join(group)}: {label}")
        if "min_hands" in extra:
            how = "proved" if extra.get("min_hands_proved") else "upper bound"
            lines.append(f"  fewest hands: {extra['min_hands']} ({how})")
        if plan.stuck:
            lines.append(
                "  stay together (no one-shot motion separates them): "
                + "; ".join(", ".join(s) for s in plan.stuck)
            )
        lines.append(f"  verified: {'yes' if plan.verified else 'no'}")
    elif plan.verdict == "interlocked":
        lines.append("  no one-shot translation separates any part (exhaustive search)")
    else:
        lines.append(f"  undecided: {stats.get('decided_by', '')}")
    sec = stats.get("seconds", {})
    lines.append(
        f"  cells tested {stats.get('cells_tested', 0)}, settled by the heuristic "
        f"{stats.get('heuristic_settled', 0)}, unboundedness tests "
        f"{stats.get('unboundedness_tests', 0)}, LP calls {stats.get('lp_calls', 0)}, "
        f"{sec.get('total', 0.0):.3f} s"
    )
    return "\n".join(lines)


class _ProgressBar:
    """One self-overwriting status line on stderr, shown after the first second."""

    def __init__(self) -> None:
        self.t0 = time.perf_counter()
        self.shown = False

    def __call__(self, stats: dict[str, Any]) -> None:
        elapsed = time.perf_counter() - self.t0
        if elapsed < 1.0:
            return
        self.shown = True
        print(
            f"\r  cells {stats.get('nodes', 0)}  U-tests {stats.get('utests', 0)}  "
            f"frontier {stats.get('frontier', 0)}  {elapsed:.1f} s   ",
            end="",
            file=sys.stderr,
            flush=True,
        )

    def close(self) -> None:
        if self.shown:
            print(file=sys.stderr)


def _summary_translational(asm: Any, plan: Any) -> str:
    stats = plan.stats
    lines = [f"{asm.name}: {len(asm.parts)} parts, base {asm.base!r}: {plan.verdict}"]

    def walk(node: Any, depth: int) -> None:
        pad = "  " * (depth + 1)
        moves = len(node.path) - 1
        if node.escape is None:
            lines.append(f"{pad}{', '.join(node.parts)}: stuck")
            return
        groups = node.groups()
        parts = " | ".join(", ".join(g) for g in groups)
        lines.append(f"{pad}{moves} move{'s' if moves != 1 else ''}, then apart: {parts}")
        for child in node.children:
            walk(child, depth + 1)

    if plan.tree is not None:
        walk(plan.tree, 0)
    undecided = {tuple(u) for u in plan.extra.get("undecided", [])}
    proved = [s for s in plan.stuck if tuple(s) not in undecided]
    if proved:
        lines.append("  interlocked subassemblies: " + "; ".join(", ".join(s) for s in proved))
    if undecided:
        lines.append(
            "  not taken apart within the budget (unknown): "
            + "; ".join(", ".join(u) for u in sorted(undecided))
        )
    if plan.verdict == "disassemblable":
        lines.append(f"  verified: {'yes' if plan.verified else 'no'}")
    sec = stats.get("seconds", {})
    unit = "configurations" if stats.get("engine") == "moves" else "cells"
    split = stats.get("decoupled") or stats.get("peeled")
    what = "first searches of the problems split off" if split else "first separation"
    lines.append(
        f"  {what} ({stats.get('engine')}): {stats.get('cells_visited', 0)} {unit}, "
        f"{stats.get('unboundedness_tests', 0)} U-tests, {stats.get('lp_calls', 0)} LPs"
        + (f", {stats['graph_calls']} graph calls" if stats.get("graph_calls") else "")
        + "; "
        f"total {sec.get('total', 0.0):.3f} s"
    )
    return "\n".join(lines)


def _plan_options(args: argparse.Namespace, bar: Any) -> dict[str, Any]:
    return {
        "reduction": not args.no_reduction,
        "time_limit": args.time_limit,
        "budget_cells": args.budget_cells,
        "unbounded_test": args.unbounded_test,
        "progress": bar,
        "engine": args.engine,
        "order": "best" if args.best_first else args.order,
        "cells": args.cells,
        "decoupling": not args.no_decoupling,
    }


def _save(path: str, data: Any) -> bool:
    try:
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(data, fh, indent=2)
            fh.write("\n")
    except OSError as exc:
        print(f"assemblyplan: cannot write {path}: {exc.strerror}", file=sys.stderr)
        return False
    return True


def _exit_code(verdicts: Sequence[str]) -> int:
    if "unknown" in verdicts:
        return EXIT_UNKNOWN
    if "interlocked" in verdicts:
        return EXIT_INTERLOCKED
    return EXIT_OK


def _burr_line(r: Any) -> str:
    if r.moves is None:
        ours = "no separation" if r.plan.verdict != "disassemblable" else "not in voxel moves"
    else:
        ours = f"level {r.level} (first separation {r.moves} moves)"
    line = f"  BurrTools: {ours}"
    if r.stored_level is not None:
        line += f"; stored level {r.stored_level} ({r.stored_moves} moves)"
        if r.within_stored is not None:
            line += ": no more moves" if r.within_stored else ": MORE moves than stored"
    if r.fewest_moves is not None:
        line += f"; fewest to the first separation: {r.fewest_moves}"
    return line


def _plan_puzzle(args: argparse.Namespace) -> int:
    from assemblyplan.io.xmpuzzle import read_xmpuzzle, write_xmpuzzle
    from assemblyplan.puzzles import plan_solution, select_solutions

    if args.method != "translational":
        print(
            "assemblyplan: error: puzzles are planned with --method translational", file=sys.stderr
        )
        return EXIT_USAGE
    puzzle = read_xmpuzzle(args.file)
    chosen = select_solutions(puzzle, args.problem, None if args.all else args.solution)
    results = []
    for k in chosen:
        bar = None if args.quiet or not sys.stderr.isatty() else _ProgressBar()
        r = plan_solution(puzzle, args.problem, k, fewest=args.fewest, **_plan_options(args, bar))
        if bar is not None:
            bar.close()
        results.append(r)
        if not args.json:
            print(_summary(r.assembly, r.plan))
            print(_burr_line(r))
    data: Any = [r.plan.to_dict() for r in results]
    if len(results) == 1:
        data = data[0]
    if args.output and not _save(args.output, data):
        return EXIT_USAGE
    if args.export:
        first = True
        for r in results:
            if r.separation is None:
                continue
            write_xmpuzzle(
                args.file if first else args.export,
                args.export,
                r.problem,
                r.solution,
                r.separation,
            )
            first = False
        if first:
            print("assemblyplan: nothing to export (no plan in voxel moves)", file=sys.stderr)
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        if args.output:
            print(f"wrote {args.output}")
        if args.export and not first:
            print(f"wrote {args.export}")
    return _exit_code([r.plan.verdict for r in results])


def _convert(args: argparse.Namespace) -> int:
    from pathlib import Path

    from assemblyplan.errors import InputError
    from assemblyplan.io import save_json
    from assemblyplan.io.xmpuzzle import read_xmpuzzle, solution_assembly

    if not _is_puzzle(args.file):
        raise InputError(f"{args.file}: convert reads BurrTools .xmpuzzle files")
    puzzle = read_xmpuzzle(args.file)
    out = Path(args.output)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"assemblyplan: cannot create {out}: {exc.strerror}", file=sys.stderr)
        return EXIT_USAGE
    stem = Path(args.file).name[: -len(".xmpuzzle")]
    written = 0
    for prob in puzzle.problems:
        for sol in prob.solutions:
            asm = solution_assembly(puzzle, prob.index, sol.index)
            path = out / f"{stem}-p{prob.index}-s{sol.index}.json"
            save_json(asm, path)
            print(f"wrote {path} ({len(asm.parts)} parts)")
            written += 1
    if not written:
        raise InputError(f"{args.file}: no stored solutions to convert")
    return EXIT_OK


def _bench_burr(args: argparse.Namespace) -> int:
    from assemblyplan.bench.burr import format_burr, run_burr

    rows = run_burr(args.paths, time_limit=args.time_limit, progress=_progress)
    return _table(rows, format_burr(rows), "burr", args.json, "no .xmpuzzle files found")


def _bench_paper(args: argparse.Namespace) -> int:
    from assemblyplan.bench.paper import format_paper, run_paper

    tables = tuple(t.strip() for t in args.tables.split(","))
    orders = tuple(t.strip() for t in args.orders.split(","))
    bad = [t for t in tables if t not in ("3", "4", "5")]
    bad += [o for o in orders if o not in ("breadth", "depth", "best")]
    if bad:
        print(f"assemblyplan: bench paper: unknown table or order {bad[0]!r}", file=sys.stderr)
        return EXIT_USAGE
    rows = run_paper(
        args.folder, time_limit=args.time_limit, tables=tables, orders=orders, progress=_progress
    )
    missing = f"no paper models in {args.folder}"
    return _table(rows, format_paper(rows), "paper", args.json, missing)


def _plan(args: argparse.Namespace) -> int:
    from assemblyplan.api import load, plan

    if _is_puzzle(args.file):
        return _plan_puzzle(args)
    asm = load(args.file)
    bar = None if args.quiet or not sys.stderr.isatty() else _ProgressBar()
    result = plan(
        asm,
        args.method,
        heuristic=not args.no_heuristic,
        search=args.search,
        min_hands=args.min_hands,
        **_plan_options(args, bar),
    )
    if bar is not None:
        bar.close()
    data = result.to_dict()
    if args.output and not _save(args.output, data):
        return EXIT_USAGE
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print(_summary(asm, result))
        if args.output:
            print(f"wrote {args.output}")
    return {"disassemblable": EXIT_OK, "interlocked": EXIT_INTERLOCKED}.get(
        result.verdict, EXIT_UNKNOWN
    )


def _verify(args: argparse.Namespace) -> int:
    from assemblyplan.api import verify

    asm = _load_assembly(args)
    plan = _load_plan(args.plan)
    report = verify(asm, plan)
    if report.ok:
        print(f"{args.plan}: the plan holds for {args.file} ({report.steps_checked} steps checked)")
        return EXIT_OK
    print(f"{args.plan}: the plan FAILS for {args.file}:")
    for failure in report.failures:
        print(f"  {failure}")
    return EXIT_INTERLOCKED


def _animate(args: argparse.Namespace) -> int:
    from assemblyplan.viz import animate

    asm = _load_assembly(args)
    plan = _load_plan(args.plan)
    out = animate(asm, plan, args.output, fps=args.fps, seconds=args.seconds)
    print(f"wrote {out}")
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    Examples
    --------
    >>> main(["bench"])  # usage and the error go to stderr
    2
    """
    # Before numpy loads: one BLAS thread (two made small SVDs erratic on 2-core machines).
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    parser = _parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv in (["--version"], ["-V"]):
        from assemblyplan import __version__

        print(f"assemblyplan {__version__}")
        return EXIT_OK
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    from assemblyplan.errors import InputError

    try:
        if args.command == "plan":
            return _plan(args)
        if args.command == "verify":
            return _verify(args)
        if args.command == "animate":
            return _animate(args)
        if args.command == "convert":
            return _convert(args)
        if args.command == "bench" and args.bench == "burr":
            return _bench_burr(args)
        if args.command == "bench" and args.bench == "paper":
            return _bench_paper(args)
        if args.command == "bench" and args.bench == "unbounded":
            return _bench_unbounded(args)
        if args.command == "bench" and args.bench == "mhanded":
            return _bench_mhanded(args)
        if args.command == "bench" and args.bench == "translational":
            return _bench_translational(args)
        parser.print_help()
        return EXIT_USAGE
    except InputError as exc:
        print(f"assemblyplan: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except ImportError as exc:  # an optional dependency is missing
        print(f"assemblyplan: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("assemblyplan: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (``| head``): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # the CLI never shows a traceback unless asked to
        if os.environ.get("ASSEMBLYPLAN_DEBUG"):
            raise
        print(
            f"assemblyplan: internal error: {type(exc).__name__}: {exc}\n"
            "(set ASSEMBLYPLAN_DEBUG=1 for a traceback, and please report it)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
