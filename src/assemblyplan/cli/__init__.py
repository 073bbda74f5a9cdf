"""The ``assemblyplan`` command line.

Subcommands, one module each (``add_parser(subparsers)`` and ``run(args) -> int``):

* ``assemblyplan plan FILE|DIR|MESH... [--method translational|dnodes|moves|mhanded]
  [--base NAME] [--json] [-o PLAN] [--force]``
  (:mod:`~assemblyplan.cli.plan`): plan a disassembly, verify it, print a summary or the plan;
  a folder of mesh files or several mesh files are an assembly of one part per file; for a
  BurrTools ``.xmpuzzle`` every stored assembly of a problem (``--problem N``,
  ``--solution K | --all``, ``--fewest``, ``--export OUT``).
* ``assemblyplan verify FILE PLAN`` (:mod:`~assemblyplan.cli.verify`): re-check a plan file
  with the independent verifier.
* ``assemblyplan convert PUZZLE.xmpuzzle -o DIR`` (:mod:`~assemblyplan.cli.convert`): the
  stored assemblies as JSON files; ``assemblyplan convert DIR|MESH... -o OUT.json [--inline]
  [--base NAME]``: mesh files as one assembly file.
* ``assemblyplan animate FILE PLAN -o out.gif|out.mp4|out.png``
  (:mod:`~assemblyplan.cli.animate`): pictures of a plan.
* ``assemblyplan show FILE PLAN -o plan.html`` (:mod:`~assemblyplan.cli.show`): an interactive
  page of a plan (step slider, play button, the numbered moves), self-contained.
* ``assemblyplan bench unbounded|mhanded|translational|burr|paper|meshes``
  (:mod:`~assemblyplan.cli.bench`): the paper's tables measured here.

Shared helpers are in :mod:`~assemblyplan.cli.common`. Every file a command writes goes
through :class:`~assemblyplan.cli.common.Output`: never over an input file, over an existing
file only with ``--force``, written to a temporary file in the same folder and renamed into
place. ``--time-limit`` is a positive finite number of seconds (no flag: no limit) and covers
the whole command, loading included.

Exit codes: 0 success (``plan``: disassemblable; ``verify``: the plan holds), 1 ``plan``:
proved interlocked (``verify``: the plan fails), 2 bad input or usage, 3 ``plan``: unknown (a
budget ran out), 4 internal error, 5 ``plan``: partial (some groups come apart, a remaining one
is proved interlocked). No traceback reaches the user unless ``ASSEMBLYPLAN_DEBUG=1`` is set.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Sequence

from assemblyplan.cli import animate, bench, convert, plan, show, verify
from assemblyplan.cli.common import EXIT_INTERNAL, EXIT_OK, EXIT_USAGE, UsageError

__all__ = ["main"]

SUBCOMMANDS = (plan, verify, convert, animate, show, bench)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="assemblyplan",
        description="Decide whether an assembly of rigid parts can be taken apart by "
        "translations, and how.",
    )
    p.add_argument("-V", "--version", action="store_true", help="print the version and exit")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in SUBCOMMANDS:
        module.add_parser(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    Examples
    --------
    >>> main(["bench"])  # usage and the error go to stderr
    2
    """
    # Before numpy loads: one BLAS thread (two made small SVDs erratic on 2-core machines).
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv in (["--version"], ["-V"]):
        from assemblyplan import __version__

        print(f"assemblyplan {__version__}")
        return EXIT_OK
    from assemblyplan.errors import InputError

    try:
        try:
            args = _parser().parse_args(argv)
        except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
            return int(exc.code or 0)
        with warnings.catch_warnings():
            if not os.environ.get("ASSEMBLYPLAN_DEBUG"):  # numpy's overflow notes: not for users
                warnings.simplefilter("ignore", RuntimeWarning)
            return int(args.func(args))
    except (UsageError, InputError) as exc:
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
