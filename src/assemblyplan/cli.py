"""The ``assemblyplan`` command line.

Subcommands (more arrive with the planners):

* ``assemblyplan bench unbounded [--quick] [--planning] [--json FILE]``: the paper's Table 2
  (§5.1) measured here, beside the paper's figures; ``--planning`` adds planning-size cells.

Exit codes: 0 success, 2 bad input or usage, 4 internal error. No traceback reaches the user
unless ``ASSEMBLYPLAN_DEBUG=1`` is set.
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
EXIT_USAGE = 2
EXIT_INTERNAL = 4


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="assemblyplan",
        description="Decide whether an assembly of rigid parts can be taken apart by "
        "translations, and how.",
    )
    p.add_argument("-V", "--version", action="store_true", help="print the version and exit")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)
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
    return p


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
        if args.command == "bench" and args.bench == "unbounded":
            return _bench_unbounded(args)
        parser.print_help()
        return EXIT_USAGE
    except InputError as exc:
        print(f"assemblyplan: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("assemblyplan: interrupted", file=sys.stderr)
        return 130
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
