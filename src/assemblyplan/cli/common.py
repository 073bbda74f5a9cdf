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
>>> time_limit("2.5"), time_limit(None)
(2.5, None)
>>> time_limit("inf")
Traceback (most recent call last):
...
assemblyplan.cli.common.UsageError: --time-limit must be a positive finite number of seconds \
(leave it out for no limit); got inf
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager, suppress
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
    """Whether two paths name the same file: equal after resolving links, or (when both exist)
    the same inode (:func:`os.path.samefile`: hard links too)."""
    pa, pb = Path(a), Path(b)
    try:
        if pa.resolve() == pb.resolve():
            return True
        return pa.exists() and pb.exists() and os.path.samefile(pa, pb)
    except (OSError, RuntimeError):  # RuntimeError: a symlink loop (Python < 3.13)
        return False


def refuse_overwrite(output: str | Path | None, *inputs: str | Path) -> None:
    """:class:`UsageError` when ``output`` is one of the ``inputs``."""
    if output is None:
        return
    for source in inputs:
        if same_file(output, source):
            raise UsageError(f"refusing to overwrite the input file {source}")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class Output:
    """A file the command writes, checked before the work starts and written safely at the end.

    The rules (README.md, "Output files"): never over an input file (the same path after
    resolving links, or the same file by :func:`os.path.samefile`: hard links too); an
    existing file only with ``--force`` (``force``); the data goes to a temporary file in the
    same folder, which is renamed into place once complete, so the file is either the old one
    or the whole new one, never a part. Each fault is a :class:`UsageError` (exit 2).

    Examples
    --------
    >>> import tempfile
    >>> scratch = tempfile.TemporaryDirectory()
    >>> folder = Path(scratch.name)
    >>> out = Output(folder / "plan.json")
    >>> out.write_text("{}\\n")
    >>> Output(folder / "plan.json")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    assemblyplan.cli.common.UsageError: ...plan.json exists (use --force to overwrite)
    >>> same = folder / "plan.json"
    >>> Output(same, inputs=[same], force=True)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    assemblyplan.cli.common.UsageError: refusing to overwrite the input file ...plan.json
    >>> sorted(p.name for p in folder.iterdir())  # no temporary file is left behind
    ['plan.json']
    >>> scratch.cleanup()
    """

    def __init__(
        self, path: str | Path, *, inputs: Iterable[str | Path] = (), force: bool = False
    ) -> None:
        self.path = Path(path)
        self.inputs = tuple(inputs)
        self.force = force
        self.check()

    def __str__(self) -> str:
        return str(self.path)

    def check(self) -> None:
        """:class:`UsageError` unless the file may be written now."""
        refuse_overwrite(self.path, *self.inputs)
        if self.path.is_dir():
            raise UsageError(f"cannot write {self.path}: it is a folder")
        if os.path.lexists(self.path) and not self.force:
            raise UsageError(f"{self.path} exists (use --force to overwrite)")
        folder = self.path.parent
        if not folder.is_dir():
            raise UsageError(f"cannot write {self.path}: no such folder {folder}")
        if not os.access(folder, os.W_OK | os.X_OK):
            raise UsageError(f"cannot write {self.path}: the folder {folder} is not writable")

    @contextmanager
    def staged(self, suffix: str = ".tmp") -> Iterator[Path]:
        """A new temporary file beside the output, for a writer that takes a path; renamed
        into place when the block ends, removed when it raises."""
        tmp = self.temporary(suffix)
        try:
            try:
                yield tmp
            except OSError as exc:
                raise UsageError(f"cannot write {self.path}: {exc.strerror or exc}") from None
            self.commit(tmp)
        finally:
            discard(tmp)

    def write_bytes(self, data: bytes) -> None:
        """Write ``data`` (atomically, see the class)."""
        with self.staged() as tmp:
            tmp.write_bytes(data)

    def write_text(self, text: str) -> None:
        """Write ``text`` as UTF-8 (atomically, see the class)."""
        self.write_bytes(text.encode("utf-8"))

    def write_json(self, data: Any) -> None:
        """Write ``data`` as indented JSON (atomically, see the class)."""
        self.write_text(dumps_json(data) + "\n")

    def temporary(self, suffix: str = ".tmp") -> Path:
        """A new empty temporary file beside the output (after :meth:`check`), for
        :meth:`commit` (or :func:`discard`)."""
        self.check()
        try:
            fd, name = tempfile.mkstemp(
                prefix=f".{self.path.name}.", suffix=suffix, dir=self.path.parent
            )
        except OSError as exc:
            raise UsageError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        os.close(fd)
        return Path(name)

    def commit(self, tmp: Path) -> None:
        """Rename the complete temporary file ``tmp`` onto the output; without ``force`` only
        while the output still does not exist (by a hard link where the file system has
        them, so a file that appeared meanwhile is not replaced either)."""
        refuse_overwrite(self.path, *self.inputs)  # again: a link may have appeared meanwhile
        try:
            fd = os.open(tmp, os.O_RDONLY)
            try:
                os.fsync(fd)  # the data on disk before the name points at it
            finally:
                os.close(fd)
            mode = None
            if self.force and self.path.exists():
                mode = self.path.stat().st_mode & 0o7777
            os.chmod(tmp, 0o666 & ~_umask() if mode is None else mode)
            if self.force:
                os.replace(tmp, self.path)
                return
            try:
                os.link(tmp, self.path)  # fails if the output exists: never replaced unasked
            except FileExistsError:
                raise UsageError(f"{self.path} exists (use --force to overwrite)") from None
            except OSError:  # no hard links on this file system
                if os.path.lexists(self.path):
                    raise UsageError(f"{self.path} exists (use --force to overwrite)") from None
                os.replace(tmp, self.path)
        except OSError as exc:
            raise UsageError(f"cannot write {self.path}: {exc.strerror or exc}") from None


def discard(tmp: Path) -> None:
    """Remove a temporary file, if it is still there."""
    with suppress(OSError):
        tmp.unlink()


def output(
    path: str | Path | None, args: argparse.Namespace, *inputs: str | Path | None
) -> Output | None:
    """The :class:`Output` of an output flag (None when not given), with ``args.force`` and
    the inputs given."""
    if path is None:
        return None
    return Output(
        path, inputs=[p for p in inputs if p is not None], force=bool(getattr(args, "force", False))
    )


def add_force(parser: Any) -> None:
    """``--force``: overwrite existing output files (never an input file)."""
    parser.add_argument(
        "--force",
        action="store_true",
        help="overwrite existing output files (an input file is never overwritten)",
    )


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


LIMIT_FLAGS = {
    "max_parts": "--max-parts",
    "max_vertices": "--max-vertices",
    "max_cells": "--max-cells",
    "max_triangles": "--max-triangles",
    "max_bytes": "--max-bytes",
}
"""The load-time limits a real file could need more of (:mod:`assemblyplan.limits`), and
their flags."""


def add_limit_flags(parser: Any) -> None:
    """``--max-parts``, ``--max-vertices``, ``--max-cells``, ``--max-triangles``,
    ``--max-bytes``."""
    from assemblyplan.limits import DEFAULT_LIMITS

    group = parser.add_argument_group("input limits (docs/formats.md)")
    what = {
        "max_parts": "parts of an assembly",
        "max_vertices": "vertices of one polygon, 3D piece or mesh",
        "max_cells": "grid cells of a BurrTools shape, and of all of them",
        "max_triangles": "triangles of one mesh file",
        "max_bytes": "bytes of a file (and of a gzip file inflated)",
    }
    for field, flag in LIMIT_FLAGS.items():
        group.add_argument(
            flag,
            type=int,
            metavar="N",
            help=f"most {what[field]} read (default {getattr(DEFAULT_LIMITS, field):,})",
        )


def limits_from(args: argparse.Namespace) -> Any:
    """The :class:`~assemblyplan.limits.Limits` of the command: the defaults, with the limit
    flags given (:class:`UsageError` for a value that is not a positive whole number)."""
    from dataclasses import replace

    from assemblyplan.limits import DEFAULT_LIMITS

    given = {f: getattr(args, f) for f in LIMIT_FLAGS if getattr(args, f, None) is not None}
    try:
        return replace(DEFAULT_LIMITS, **given)
    except ValueError:
        bad = next(f for f, v in given.items() if v < 1)
        raise UsageError(
            f"{LIMIT_FLAGS[bad]} must be a positive whole number; got {given[bad]}"
        ) from None


def add_inputs(parser: Any, what: str) -> None:
    """The positional ``FILE ...`` (dest ``inputs``) and ``--base NAME``."""
    parser.add_argument(
        "inputs",
        nargs="+",
        metavar="FILE",
        help=f"{what}; or a folder of mesh files (.stl, .obj, .ply, .off: one part per file, "
        "named by its stem, sorted by name), or several mesh files (one part each, in the "
        "order given)",
    )
    add_base(parser)


def add_base(parser: Any) -> None:
    """``--base NAME``: the part held fixed instead of the file's base; ``--overlap EPS``."""
    parser.add_argument(
        "--base",
        metavar="NAME",
        help="the part held fixed (default: the file's base, else the first part)",
    )
    parser.add_argument(
        "--overlap",
        metavar="EPS",
        type=_overlap,
        help="interpenetration depth allowed for every pair of parts (paper §6; file units; "
        'pairs the file\'s "overlap" lists keep theirs); JSON and mesh input',
    )


def _overlap(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0; got {text}")
    return value


def resolve_inputs(args: argparse.Namespace) -> list[str]:
    """Check ``args.inputs`` (one file or folder, or several mesh files) and set ``args.file``
    to the one input (the first of several); the files that will be read, which no output may
    replace.

    Raises
    ------
    UsageError
        Several inputs of which one is not a mesh file; ``--base`` with a puzzle.
    InputError
        A folder without mesh files, or with an entry named as a mesh that is no file.
    """
    from assemblyplan.io.mesh import MESH_SUFFIXES, is_mesh, mesh_files

    inputs = [str(p) for p in args.inputs]
    args.file = inputs[0]
    if len(inputs) > 1:
        for p in inputs:
            if not is_mesh(p):
                raise UsageError(
                    f"several inputs are read as mesh files ({', '.join(MESH_SUFFIXES)}), one "
                    f"part each; {p} is not one"
                )
        return inputs
    if getattr(args, "base", None) is not None and is_puzzle(inputs[0]):
        raise UsageError("--base does not apply to BurrTools .xmpuzzle files")
    if Path(inputs[0]).is_dir():
        return [str(p) for p in mesh_files(inputs[0])]
    return inputs


def load_inputs(args: argparse.Namespace, budget: Any = None) -> Any:
    """The assembly of ``args.inputs`` (after :func:`resolve_inputs`), with ``--base``."""
    from assemblyplan.api import load

    target = args.inputs[0] if len(args.inputs) == 1 else list(args.inputs)
    return load(
        target, base=args.base, budget=budget, limits=limits_from(args), overlap=args.overlap
    )


def load_assembly(args: argparse.Namespace) -> Any:
    """The assembly of ``args.file`` (a file or a folder of mesh files, with ``--base`` when
    the command has it); for a puzzle, of ``--problem`` / ``--solution``."""
    check_puzzle_flags(args)
    limits = limits_from(args)
    base = getattr(args, "base", None)
    overlap = getattr(args, "overlap", None)
    if is_puzzle(args.file):
        if base is not None:
            raise UsageError("--base does not apply to BurrTools .xmpuzzle files")
        if overlap is not None:
            raise UsageError("--overlap does not apply to BurrTools .xmpuzzle files")
        from assemblyplan.io import load_xmpuzzle

        return load_xmpuzzle(args.file, args.problem or 0, args.solution or 0, limits=limits)
    from assemblyplan.api import load

    return load(args.file, base=base, limits=limits, overlap=overlap)


def load_plan(path: str) -> Any:
    """A plan file (:func:`assemblyplan.io.plan_file.load_plan`: its size, nesting, depth and
    numbers limited); :class:`InputError` naming the file."""
    from assemblyplan.io.plan_file import load_plan as _load_plan

    return _load_plan(path)


# -- progress ----------------------------------------------------------------------------------


def progress_message(msg: str) -> None:
    """A benchmark's progress line, on stderr."""
    print(msg, file=sys.stderr, flush=True)


PROGRESS_SECONDS = 5.0
"""``--progress``: seconds between two progress lines on a stderr that is no terminal."""


def search_status(stats: dict[str, Any]) -> str:
    """A search's progress (keys ``nodes`` or ``cells``, ``utests``, ``frontier``; missing
    keys count as 0).

    >>> search_status({"nodes": 12, "utests": 40})
    'searched 12  unboundedness tests 40  frontier 0'
    """
    cells = stats.get("nodes", stats.get("cells", 0))
    return (
        f"searched {cells}  unboundedness tests {stats.get('utests', 0)}  "
        f"frontier {stats.get('frontier', 0)}"
    )


def batch_status(done: int, total: int, failed: int) -> str:
    """A batch's progress.

    >>> batch_status(12, 40, 3)
    '12/40 done, 3 failed'
    """
    return f"{done}/{total} done, {failed} failed"


class ProgressBar:
    """One self-overwriting status line on stderr (a terminal), shown after the first second.

    Called with a search's statistics (:func:`search_status`); :meth:`batch` shows a batch's
    count of jobs instead.
    """

    def __init__(self) -> None:
        self.t0 = time.perf_counter()
        self.shown = False

    def __call__(self, stats: dict[str, Any]) -> None:
        self._show(search_status(stats) + " ")

    def batch(self, done: int, total: int, failed: int) -> None:
        """Show how many jobs of a batch are done and how many failed."""
        self._show(batch_status(done, total, failed) + " ")

    def _show(self, text: str) -> None:
        elapsed = time.perf_counter() - self.t0
        if elapsed < 1.0:
            return
        self.shown = True
        print(f"\r  {text} {elapsed:.1f} s   ", end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        """End the status line (if it was shown)."""
        if self.shown:
            print(file=sys.stderr)


class ProgressLines:
    """``--progress`` on a stderr that is no terminal (a log file, CI): one line at the first
    report, then at most one every ``every`` seconds, and at :meth:`close` the last status if
    it was not printed; each line ends with the seconds since the start (``12/40 done, 3
    failed, 41 s``).

    Examples
    --------
    >>> ticks = iter([0.0, 0.1, 2.0, 6.0, 7.0])
    >>> lines = ProgressLines(every=5.0, clock=lambda: next(ticks), stream=sys.stdout)
    >>> lines.batch(0, 3, 0); lines.batch(1, 3, 0); lines.batch(2, 3, 1)
      0/3 done, 0 failed, 0 s
      2/3 done, 1 failed, 6 s
    >>> lines.batch(3, 3, 1); lines.close()
      3/3 done, 1 failed, 7 s
    """

    def __init__(
        self,
        every: float = PROGRESS_SECONDS,
        *,
        clock: Callable[[], float] = time.perf_counter,
        stream: Any = None,
    ) -> None:
        self.every = every
        self.clock = clock
        self.stream = stream
        self.t0 = clock()
        self.printed: float | None = None
        self.pending: tuple[str, float] | None = None

    def __call__(self, stats: dict[str, Any]) -> None:
        self._status(search_status(stats).replace("  ", ", "))

    def batch(self, done: int, total: int, failed: int) -> None:
        """Report how many jobs of a batch are done and how many failed."""
        self._status(batch_status(done, total, failed))

    def _status(self, text: str) -> None:
        now = self.clock()
        self.pending = (text, now)
        if self.printed is None or now - self.printed >= self.every:
            self._print(text, now)

    def _print(self, text: str, now: float) -> None:
        stream = sys.stderr if self.stream is None else self.stream
        print(f"  {text}, {now - self.t0:.0f} s", file=stream, flush=True)
        self.printed = now
        self.pending = None

    def close(self) -> None:
        """Print the last status (with its time), if it was not printed."""
        if self.pending is not None:
            self._print(*self.pending)


def progress_bar(quiet: bool, lines: bool = False) -> ProgressBar | ProgressLines | None:
    """How a command shows its progress on stderr: none if ``quiet``; on a terminal a
    :class:`ProgressBar`; elsewhere :class:`ProgressLines` if ``lines`` (``--progress``),
    else none."""
    if quiet:
        return None
    if sys.stderr.isatty():
        return ProgressBar()
    return ProgressLines() if lines else None


# -- budgets -----------------------------------------------------------------------------------


def time_limit(text: str | float | None) -> float | None:
    """``--time-limit``: a positive finite number of seconds; None (the flag not given) is no
    limit.

    Raises
    ------
    UsageError
        For nan, inf, 0, a negative number or no number.
    """
    if text is None:
        return None
    try:
        value = float(text)
    except (TypeError, ValueError):
        value = math.nan
    if not (value > 0 and math.isfinite(value)):  # nan fails both
        raise UsageError(
            "--time-limit must be a positive finite number of seconds (leave it out for no "
            f"limit); got {text}"
        )
    return value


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


def _nesting(data: Any) -> int:
    """How deep lists and dicts nest in ``data`` (counted without recursion)."""
    deepest, stack = 0, [(data, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, dict):
            item = list(item.values())
        if isinstance(item, list | tuple):
            deepest = max(deepest, depth)
            stack.extend((x, depth + 1) for x in item)
    return deepest


def dumps_json(data: Any) -> str:
    """``json.dumps(data, indent=2)`` for data of any depth the limits allow: the encoder
    recurses once per level, so for a deep plan tree (2 levels per node) python's recursion
    limit is raised for the call, and restored.

    Examples
    --------
    >>> deep: dict[str, Any] = {}
    >>> node = deep
    >>> for _ in range(3000):
    ...     node["children"] = [{}]
    ...     node = node["children"][0]
    >>> len(dumps_json(deep)) > 3000
    True
    """
    from assemblyplan.plans import recursion_limit

    with recursion_limit(3 * _nesting(data)):
        return json.dumps(data, indent=2)
