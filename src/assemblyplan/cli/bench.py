"""``assemblyplan bench ...``: the paper's tables measured on this machine.

Each benchmark is a subcommand of ``bench`` that calls :mod:`assemblyplan.bench`:
``unbounded`` (Table 2, §5.1), ``mhanded`` (§5.2), ``translational`` (§4.3, §5.3), ``burr``
(BurrTools puzzles), ``paper`` (Tables 3-5, §5.3) and ``meshes`` (mesh assemblies). Each
prints its table and, with ``--json FILE``, writes the measured numbers.

Examples
--------
>>> scale("0.5")
0.5
>>> scale("7")
Traceback (most recent call last):
...
argparse.ArgumentTypeError: must be in (0, 1]; got 7
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from assemblyplan.cli.common import (
    EXIT_OK,
    EXIT_USAGE,
    Output,
    UsageError,
    add_force,
    output,
    progress_message,
    time_limit,
)


def scale(text: str) -> float:
    """``--scale``: a number in (0, 1]."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"must be in (0, 1]; got {text}")
    return value


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``bench`` subcommand and its benchmarks."""
    bench: argparse.ArgumentParser = subparsers.add_parser(
        "bench", help="reproduce the paper's tables on this machine"
    )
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
    add_force(ub)
    ub.add_argument("--seed", type=int, default=0, help="random seed of the cells (default 0)")
    ub.add_argument(
        "--scale",
        type=scale,
        default=1.0,
        metavar="S",
        help="run the cases at S times the paper's dimensions (default 1; e.g. 0.1 for a "
        "smoke run)",
    )
    ub.set_defaults(func=run_unbounded)
    mb = bsub.add_parser(
        "mhanded",
        help="m-handed examples with and without the heuristic (paper §5.2)",
        description="Per m-handed example: parts, separated and nonseparated pairs, cells "
        "tested with the heuristic and without it (plain normal form, budgeted and "
        "extrapolated), unboundedness tests, time; the paper's figures beside ours.",
    )
    mb.add_argument(
        "paths",
        nargs="*",
        default=[],
        help="example files or folders (default: examples/, here or in the repository)",
    )
    mb.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    add_force(mb)
    mb.add_argument(
        "--baseline-budget",
        type=int,
        default=2**14 + 1,
        metavar="N",
        help="cells the baseline without the heuristic may test (default 2^14 + 1)",
    )
    mb.set_defaults(func=run_mhanded)
    tb = bsub.add_parser(
        "translational",
        help="translational examples: engines and D-node reduction (paper §4.3, §5.3)",
        description="Per translational example: verdict, moves to the first separation, "
        "nodes, unboundedness tests, LPs and seconds, with the default engine, the D-node "
        "search, and the D-node search without reduction.",
    )
    tb.add_argument(
        "paths",
        nargs="*",
        default=[],
        help="files or folders (default: examples/ and examples/voxel/, here or in the repository)",
    )
    tb.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    add_force(tb)
    tb.add_argument("--time-limit", default="30", metavar="S", help="seconds per run (30)")
    tb.add_argument(
        "--runs",
        default="auto,dnodes,no-reduction",
        help="comma-separated runs among auto, dnodes, depth-first, no-reduction",
    )
    tb.set_defaults(func=run_translational)
    meb = bsub.add_parser(
        "meshes",
        help="mesh assemblies: triangles, convex pieces, loading and planning seconds",
        description="Per mesh example: parts, triangles, convex pieces after decomposition, "
        "seconds of loading (reading and decomposition), obstacles compiled, the verdict "
        "against the expected one, seconds to the first separation and in all.",
    )
    meb.add_argument(
        "paths",
        nargs="*",
        default=[],
        help="assembly files, folders of them, folders of mesh files (default: examples/meshes/)",
    )
    meb.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    add_force(meb)
    meb.add_argument(
        "--time-limit", default="60", metavar="S", help="seconds per example, loading included (60)"
    )
    meb.add_argument(
        "--scale",
        metavar="N[,N...]",
        help="instead of the examples: the bolted plate (a plate and 4 bolts) with N-sided "
        "round faces, for each N (8 <= N <= 4096): how time grows with the triangles",
    )
    meb.set_defaults(func=run_meshes)
    bb = bsub.add_parser(
        "burr",
        help="BurrTools puzzles: every stored assembly planned, moves against the stored ones",
        description="Per .xmpuzzle file: pieces, assemblies checked, verdicts, agreement of our "
        "first separation with the stored one (no more moves), and per assembly the seconds of "
        "loading, planning and verification, beside a reference time (--reference).",
    )
    bb.add_argument("paths", nargs="+", help=".xmpuzzle files or folders")
    bb.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    add_force(bb)
    bb.add_argument("--time-limit", default="60", metavar="S", help="seconds per assembly (60)")
    bb.add_argument(
        "--reference",
        metavar="FILE.csv",
        help="reference seconds per puzzle file (columns file,seconds; matched on the file's "
        "name), shown beside ours: e.g. BurrTools' own disassembler",
    )
    bb.add_argument(
        "--repeat",
        type=_repeat,
        default=1,
        metavar="N",
        help="plan every assembly N times and keep the least of each time (1)",
    )
    bb.set_defaults(func=run_burr)
    pp = bsub.add_parser(
        "paper",
        help="Tables 3-5 of the paper (§5.3): cube, bookcase, desks, simple vs new test",
        description="The D-node search with LP cells on the paper's models (examples/paper): "
        "unboundedness tests and seconds in the simple test, the new test and the rest of the "
        "search, for the first unbounded cell (Table 3), complete disassembly (Table 4) and "
        "complete disassembly without reduction (Table 5), decoupled and not, beside the "
        "paper's.",
    )
    pp.add_argument(
        "folder", nargs="?", default=None, help="the models' folder (default: examples/paper/)"
    )
    pp.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    add_force(pp)
    pp.add_argument("--time-limit", default="120", metavar="S", help="seconds per run (120)")
    pp.add_argument("--tables", default="3,4,5", help="comma-separated among 3, 4, 5")
    pp.add_argument(
        "--orders",
        default="breadth",
        help="D-node search orders, comma-separated among breadth, depth, best (breadth; Table "
        "5 takes the first)",
    )
    pp.set_defaults(func=run_paper)
    bg = bsub.add_parser(
        "budget",
        help="does --time-limit T bound the whole command? the hardest examples, T = 1 and 5",
        description="Each case is one 'assemblyplan plan' command on one of the hardest "
        "inputs, run in a fresh process with --time-limit T: wall-clock seconds (start-up, "
        "loading and verification included), verdict, reason, exit code, and whether it "
        "returned within T + 0.5 s.",
    )
    bg.add_argument(
        "folder", nargs="?", default=None, help="the examples folder (default: examples/)"
    )
    bg.add_argument("--json", metavar="FILE", help="write the measured numbers to FILE")
    add_force(bg)
    bg.add_argument("--limits", default="1,5", help="comma-separated time limits in seconds (1,5)")
    bg.set_defaults(func=run_budget)
    return bench


def examples_folder(sub: str, command: str, *, cwd: Path | None = None) -> str:
    """The default examples folder of a benchmark: ``examples/SUB`` of the current folder, else
    that of the repository the package runs from; a :class:`UsageError` saying how to point the
    benchmark at one when neither exists.

    Examples
    --------
    >>> import tempfile
    >>> Path(examples_folder("paper", "paper", cwd=Path(tempfile.gettempdir()))).name
    'paper'
    """
    here = (cwd or Path.cwd()) / "examples" / sub
    if here.is_dir():
        return str(here) if cwd is not None else str(Path("examples") / sub)
    import assemblyplan

    clone = Path(assemblyplan.__file__).resolve().parents[2] / "examples" / sub
    if clone.is_dir():
        return str(clone)
    shown = "/".join(("examples", sub)).rstrip("/")
    raise UsageError(
        f"bench {command}: no {shown}/ folder here or beside the package; "
        f"point it at the examples: assemblyplan bench {command} PATH"
    )


def _repeat(text: str) -> int:
    """``--repeat``: a whole number from 1."""
    if not text.strip().isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number from 1; got {text}")
    return int(text)


def _per_run(text: str) -> float:
    """A benchmark's ``--time-limit`` (it has a default): positive finite seconds."""
    seconds = time_limit(text)
    assert seconds is not None  # the flag has a default
    return seconds


def _json_output(args: argparse.Namespace, *inputs: Any) -> Output | None:
    """``--json FILE`` of a benchmark, checked before it measures anything (not onto one of
    its input files or folders; an existing file only with ``--force``)."""
    flat: list[str] = []
    for item in inputs:
        flat += [item] if isinstance(item, str) else list(item)
    return output(args.json, args, *flat)


def _table(rows: Any, text: str, key: str, out: Output | None, missing: str) -> int:
    """Print a benchmark's table and write its rows as ``{key: rows}``; usage error if none."""
    if not rows:
        print(f"assemblyplan: {missing}", file=sys.stderr)
        return EXIT_USAGE
    print(text)
    if out is not None:
        out.write_json({key: rows})
        print(f"wrote {out}")
    return EXIT_OK


def run_unbounded(args: argparse.Namespace) -> int:
    """``bench unbounded``: Table 2."""
    from assemblyplan.bench import unbounded as ub

    target = _json_output(args)  # fail before a minute of measuring, not after
    t0 = time.perf_counter()
    out: dict[str, Any] = {"seed": args.seed, "quick": bool(args.quick), "scale": args.scale}
    rows = ub.run_table2(
        quick=args.quick, seed=args.seed, progress=progress_message, d_scale=args.scale
    )
    out["table2"] = rows
    print(ub.format_table2(rows))
    if args.planning:
        prow = ub.run_planning(seed=args.seed, quick=args.quick)
        out["planning"] = prow
        print()
        print(ub.format_planning(prow))
    out["seconds"] = time.perf_counter() - t0
    if target is not None:
        target.write_json(out)
        print(f"wrote {target}")
    return EXIT_OK


def run_mhanded(args: argparse.Namespace) -> int:
    """``bench mhanded``: the m-handed examples with and without the heuristic."""
    from assemblyplan.bench.mhanded import format_mhanded
    from assemblyplan.bench.mhanded import run_mhanded as measure

    args.paths = args.paths or [examples_folder("", "mhanded")]
    target = _json_output(args, args.paths)
    rows = measure(args.paths, baseline_budget=args.baseline_budget, progress=progress_message)
    missing = "no m-handed examples with expected answers found"
    return _table(rows, format_mhanded(rows), "mhanded", target, missing)


def run_translational(args: argparse.Namespace) -> int:
    """``bench translational``: the translational examples by engine."""
    from assemblyplan.bench.translational import format_translational
    from assemblyplan.bench.translational import run_translational as measure

    if not args.paths:
        args.paths = [examples_folder("", "translational")]
        args.paths.append(str(Path(args.paths[0]) / "voxel"))
    target = _json_output(args, args.paths)
    seconds = _per_run(args.time_limit)
    paths = [p for p in args.paths if Path(p).exists()] or args.paths
    rows = measure(
        paths,
        time_limit=seconds,
        runs=tuple(r.strip() for r in args.runs.split(",")),
        progress=progress_message,
    )
    missing = "no translational examples with expected answers"
    return _table(rows, format_translational(rows), "translational", target, missing)


def run_meshes(args: argparse.Namespace) -> int:
    """``bench meshes``: mesh assemblies loaded, decomposed and planned."""
    from assemblyplan.bench.meshes import format_meshes
    from assemblyplan.bench.meshes import run_meshes as measure

    if not args.paths and args.scale is None:
        args.paths = [examples_folder("meshes", "meshes")]
    target = _json_output(args, args.paths)
    seconds = _per_run(args.time_limit)
    if args.scale is not None:
        from assemblyplan.bench.meshes import run_scale

        sides = _sides(args.scale)
        rows = run_scale(sides, time_limit=seconds, progress=progress_message)
    else:
        rows = measure(args.paths, time_limit=seconds, progress=progress_message)
    return _table(rows, format_meshes(rows), "meshes", target, "no mesh examples found")


def _sides(text: str) -> list[int]:
    """``--scale``: comma-separated whole numbers from 8 to 4096."""
    out = []
    for item in text.split(","):
        item = item.strip()
        if not item.isdigit() or not 8 <= int(item) <= 4096:
            raise UsageError(f"--scale: {item!r} is not a whole number from 8 to 4096")
        out.append(int(item))
    return out


def run_burr(args: argparse.Namespace) -> int:
    """``bench burr``: BurrTools puzzles against their stored disassemblies."""
    from assemblyplan.bench.burr import burr_exit, format_burr, read_reference
    from assemblyplan.bench.burr import run_burr as measure

    inputs = [*args.paths, *([args.reference] if args.reference else [])]
    target = _json_output(args, inputs)
    seconds = _per_run(args.time_limit)
    reference = read_reference(args.reference) if args.reference else None
    rows = measure(
        args.paths,
        time_limit=seconds,
        repeat=args.repeat,
        reference=reference,
        progress=progress_message,
    )
    code = _table(rows, format_burr(rows), "burr", target, "no .xmpuzzle files found")
    return code if code != EXIT_OK else burr_exit(rows)  # 2: a file or an assembly failed


def run_paper(args: argparse.Namespace) -> int:
    """``bench paper``: Tables 3-5."""
    from assemblyplan.bench.paper import format_paper
    from assemblyplan.bench.paper import run_paper as measure

    args.folder = args.folder or examples_folder("paper", "paper")
    target = _json_output(args, args.folder)
    seconds = _per_run(args.time_limit)
    tables = tuple(t.strip() for t in args.tables.split(","))
    orders = tuple(t.strip() for t in args.orders.split(","))
    bad = [t for t in tables if t not in ("3", "4", "5")]
    bad += [o for o in orders if o not in ("breadth", "depth", "best")]
    if bad:
        print(f"assemblyplan: bench paper: unknown table or order {bad[0]!r}", file=sys.stderr)
        return EXIT_USAGE
    rows = measure(
        args.folder,
        time_limit=seconds,
        tables=tables,
        orders=orders,
        progress=progress_message,
    )
    missing = f"no paper models in {args.folder}"
    return _table(rows, format_paper(rows), "paper", target, missing)


def run_budget(args: argparse.Namespace) -> int:
    """``bench budget``: the time limit against the wall clock."""
    from assemblyplan.bench.budget import format_budget
    from assemblyplan.bench.budget import run_budget as measure

    args.folder = args.folder or examples_folder("", "budget")
    target = _json_output(args, args.folder)
    try:
        limits = [float(t) for t in args.limits.split(",")]
    except ValueError:
        limits = []
    if not limits or not all(0 < t < float("inf") for t in limits):
        print(f"assemblyplan: bench budget: bad --limits {args.limits!r}", file=sys.stderr)
        return EXIT_USAGE
    rows = measure(args.folder, limits=limits, progress=progress_message)
    missing = f"no budget cases found in {args.folder}"
    return _table(rows, format_budget(rows), "budget", target, missing)
