"""What the subcommands share: exit codes, usage errors, files in and out, the planner flags.

Every subcommand module (:mod:`~assemblyplan.cli.plan`, :mod:`~assemblyplan.cli.verify`, ...)
adds its parser with ``add_parser(subparsers)`` and runs with ``run(args) -> int``; a misuse
that argparse cannot see (a flag that does not apply, an output onto the input) raises
:class:`UsageError`, which :func:`assemblyplan.cli.main` prints as one line and turns into
exit code 2.

Examples
--------
>>> plural(1, "cell"), plural(2, "cell"), plural(0, "configuration")
('1 cell', '2 cells', '0 configurations')
>>> applicable_flags("mhanded")
('--no-heuristic', '--search', '--min-hands', '--unbounded-test')
>>> time_limit("inf") is None, time_limit("2.5")
(True, 2.5)
>>> time_limit("0")
Traceback (most recent call last):
...
assemblyplan.cli.common.UsageError: --time-limit must be a positive number of seconds \
(inf for no limit); got 0
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

EXIT_OK = 0
"""``plan``: disassemblable; ``verify``: the plan holds; other commands: done."""
EXIT_INTERLOCKED = 1
"""``plan``: proved interlocked; ``verify``: the plan fails."""
EXIT_USAGE = 2
"""Bad input or usage."""
EXIT_UNKNOWN = 3
"""``plan``: unknown (a budget ran out or a solver gave up)."""
EXIT_INTERNAL = 4
"""A bug: please report it."""
EXIT_PARTIAL = 5
"""``plan``: partial (some groups come apart, a remaining one is proved interlocked)."""


class UsageError(Exception):
    """A misuse of the command line: printed as one line, exit code 2."""


def plural(n: int, word: str, many: str | None = None) -> str:
    """``"1 cell"``, ``"2 cells"`` (``many``: the plural when it is not ``word + "s"``)."""
    return f"{n} {word if n == 1 else many or word + 's'}"


# -- files -------------------------------------------------------------------------------------


def is_puzzle(path: str) -> bool:
    """Whether ``path`` names a BurrTools puzzle (``.xmpuzzle``)."""
    return path.lower().endswith(".xmpuzzle")


def same_file(a: str | Path, b: str | Path) -> bool:
    """Whether two paths name the same file (after resolving links; or the same inode)."""
    pa, pb = Path(a), Path(b)
    try:
        if pa.resolve() == pb.resolve():
            return True
        return pa.exists() and pb.exists() and pa.samefile(pb)
    except OSError:
        return False


def refuse_overwrite(output: str | Path | None, *inputs: str | Path) -> None:
    """:class:`UsageError` when ``output`` is one of the ``inputs``."""
    if output is None:
        return
    for source in inputs:
        if same_file(output, source):
            raise UsageError(f"refusing to overwrite the input file {source}")


PUZZLE_FLAGS = {
    "problem": "--problem",
    "solution": "--solution",
    "all": "--all",
    "fewest": "--fewest",
    "export": "--export",
}
"""The dest of each BurrTools-only flag and its spelling (defaults None or False)."""


def add_puzzle_args(group: Any) -> None:
    """``--problem`` and ``--solution`` (defaults None, so that a use can be seen)."""
    group.add_argument(
        "--problem", type=int, default=None, metavar="N", help=".xmpuzzle: problem N (from 0)"
    )
    group.add_argument(
        "--solution",
        type=int,
        default=None,
        metavar="K",
        help=".xmpuzzle: stored solution K (from 0; plan: default every one, else the first)",
    )


def check_puzzle_flags(args: argparse.Namespace) -> None:
    """:class:`UsageError` for a BurrTools-only flag given with a file that is no puzzle."""
    if is_puzzle(args.file):
        return
    for dest, flag in PUZZLE_FLAGS.items():
        value = getattr(args, dest, None)
        if value is not None and value is not False:  # --problem 0 is given too
            raise UsageError(f"{flag} applies to BurrTools .xmpuzzle files only")


def load_assembly(args: argparse.Namespace) -> Any:
    """The assembly of ``args.file``; for a puzzle, of ``--problem`` / ``--solution``."""
    check_puzzle_flags(args)
    if is_puzzle(args.file):
        from assemblyplan.io import load_xmpuzzle

        return load_xmpuzzle(args.file, args.problem or 0, args.solution or 0)
    from assemblyplan.api import load

    return load(args.file)


def load_plan(path: str) -> Any:
    """A plan file (:class:`~assemblyplan.plan.Plan`); :class:`InputError` naming the file."""
    from assemblyplan.errors import InputError
    from assemblyplan.plan import Plan

    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    except (OSError, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) else "not UTF-8 text"
        raise InputError(f"{path}: cannot read ({why})") from None
    try:
        return Plan.from_dict(data)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def save_json(path: str, data: Any) -> bool:
    """Write ``data`` as JSON to ``path``; False (and one line on stderr) when it fails."""
    try:
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(data, fh, indent=2)
            fh.write("\n")
    except OSError as exc:
        print(f"assemblyplan: cannot write {path}: {exc.strerror}", file=sys.stderr)
        return False
    return True


def write_json(path: str | None, data: Any) -> int:
    """Write ``data`` to ``path`` (if given) and say so; the exit code."""
    if not path:
        return EXIT_OK
    if not save_json(path, data):
        return EXIT_USAGE
    print(f"wrote {path}")
    return EXIT_OK


# -- progress ----------------------------------------------------------------------------------


def progress_message(msg: str) -> None:
    """A benchmark's progress line, on stderr."""
    print(msg, file=sys.stderr, flush=True)


class ProgressBar:
    """One self-overwriting status line on stderr, shown after the first second.

    Called with a search's statistics (keys ``nodes``, ``utests``, ``frontier``; missing keys
    count as 0).
    """

    def __init__(self) -> None:
        self.t0 = time.perf_counter()
        self.shown = False

    def __call__(self, stats: dict[str, Any]) -> None:
        elapsed = time.perf_counter() - self.t0
        if elapsed < 1.0:
            return
        self.shown = True
        cells = stats.get("nodes", stats.get("cells", 0))
        print(
            f"\r  searched {cells}  unboundedness tests {stats.get('utests', 0)}  "
            f"frontier {stats.get('frontier', 0)}  {elapsed:.1f} s   ",
            end="",
            file=sys.stderr,
            flush=True,
        )

    def close(self) -> None:
        """End the status line (if it was shown)."""
        if self.shown:
            print(file=sys.stderr)


def progress_bar(quiet: bool) -> ProgressBar | None:
    """A progress bar, unless ``quiet`` or stderr is not a terminal."""
    return None if quiet or not sys.stderr.isatty() else ProgressBar()


# -- budgets -----------------------------------------------------------------------------------


def time_limit(text: str | float | None) -> float | None:
    """``--time-limit``: positive seconds; ``inf`` (or None) is no limit.

    Raises
    ------
    UsageError
        For nan, 0, a negative number or no number.
    """
    if text is None:
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not value > 0:  # also nan
        raise UsageError(
            f"--time-limit must be a positive number of seconds (inf for no limit); got {text}"
        )
    return None if math.isinf(value) else value


def budget_cells(value: int | None) -> int | None:
    """``--budget-cells``: a whole number from 0 (:class:`UsageError` when negative)."""
    if value is not None and value < 0:
        raise UsageError(f"--budget-cells must be a whole number from 0; got {value}")
    return value


# -- planner flags -----------------------------------------------------------------------------


@dataclass(frozen=True)
class PlannerFlag:
    """A command-line flag that sets one planner option."""

    option: str
    """The option's name in the planners' options dataclasses (also the argparse dest)."""
    flag: str
    value: Any = None
    """The option's value when the flag is given (None: the flag takes the value)."""
    choices: tuple[str, ...] = ()
    help: str = ""


PLANNER_FLAGS: tuple[PlannerFlag, ...] = (
    PlannerFlag(
        "order",
        "--order",
        choices=("breadth", "depth", "best"),
        help="D-node search order: breadth first (fewest cell changes; default), depth first "
        "(fast when a long way leads out, plans straightened afterwards) or best first (the "
        "most open D-node first)",
    ),
    PlannerFlag(
        "reduction",
        "--no-reduction",
        False,
        help="keep every obstacle in every D-node (no reduction, paper §4.3.5; to compare)",
    ),
    PlannerFlag(
        "unbounded_test",
        "--unbounded-test",
        choices=("new", "simple"),
        help="the unboundedness test: new (paper §3.3, default) or simple (§3.2)",
    ),
    PlannerFlag(
        "decoupling",
        "--no-decoupling",
        False,
        help="do not split the assembly at a part that separates its interaction graph "
        "(paper §5.3), nor peel groups off (to compare)",
    ),
    PlannerFlag(
        "peeling",
        "--no-peeling",
        False,
        help="do not peel off the groups that the base and up to two parts separate",
    ),
    PlannerFlag(
        "min_hands",
        "--min-hands",
        True,
        help="also find the fewest hands of a one-shot motion (proved optimal, or a bound)",
    ),
    PlannerFlag(
        "heuristic",
        "--no-heuristic",
        False,
        help="do not drop disjunctions implied by the convex cell (paper §4.2.1)",
    ),
    PlannerFlag(
        "search",
        "--search",
        choices=("backtrack", "dnf"),
        help="explore the normal form by pruned backtracking (default) or cell by cell as the "
        "paper does",
    ),
)
"""Every planner flag of ``plan``, in the order of ``--help``."""

_BY_OPTION = {f.option: f for f in PLANNER_FLAGS}


def add_planner_flags(parser: Any) -> None:
    """Add :data:`PLANNER_FLAGS` to a parser (or group); each defaults to None (not given)."""
    for f in PLANNER_FLAGS:
        if f.value is None:
            parser.add_argument(
                f.flag, dest=f.option, default=None, choices=list(f.choices), help=f.help
            )
        else:
            parser.add_argument(
                f.flag,
                dest=f.option,
                action="store_const",
                const=f.value,
                default=None,
                help=f.help,
            )


def applicable_flags(method: str) -> tuple[str, ...]:
    """The flags of planner ``method``, in the order of its options."""
    from assemblyplan import planners

    return tuple(_BY_OPTION[o].flag for o in planners.option_names(method) if o in _BY_OPTION)


def given_options(args: argparse.Namespace) -> dict[str, Any]:
    """The planner options of the flags given (each mapped to its option's value)."""
    return {
        f.option: getattr(args, f.option)
        for f in PLANNER_FLAGS
        if getattr(args, f.option, None) is not None
    }


def check_planner_flags(method: str, options: Iterable[str]) -> None:
    """:class:`UsageError` naming the first given flag that planner ``method`` does not have."""
    from assemblyplan import planners

    known = set(planners.option_names(method))
    for option in options:
        if option not in known:
            raise UsageError(
                f"{_BY_OPTION[option].flag} does not apply to --method {method} "
                f"(its flags: {', '.join(applicable_flags(method)) or 'none'})"
            )


class RemovedFlag(argparse.Action):
    """A flag that no longer exists: a usage error saying what to use instead (hidden)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any) -> None:
        self.instead = kwargs.pop("instead")
        kwargs.setdefault("help", argparse.SUPPRESS)
        super().__init__(option_strings, dest, **kwargs)

    def __call__(
        self, parser: Any, namespace: Any, values: Any, option_string: str | None = None
    ) -> None:
        raise UsageError(f"{option_string} was removed: {self.instead}")
