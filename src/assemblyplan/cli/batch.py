"""``assemblyplan plan DIR... --summary results.csv``: a batch, one summary row per assembly.

Every assembly under the folders given (:func:`assemblyplan.batch.find_jobs`: assembly files,
every stored assembly of each BurrTools puzzle, folders of mesh files) is planned with its own
budget (``--time-limit``, ``--budget-cells``), on ``--jobs N`` local processes
(:mod:`assemblyplan.batch.local`) or on a Dask cluster (``--scheduler ADDRESS``,
:mod:`assemblyplan.batch.cluster`), and becomes one row of a CSV summary
(:mod:`assemblyplan.batch.table`) sorted by file, problem and solution. A job that fails (bad
input, an internal error, a worker that died) is a row with its ``error``; the others go on.

The summary is an :class:`~assemblyplan.cli.common.Output`: never over an input, over an
existing file only with ``--force`` (or ``--resume``, which keeps the rows it has: matched by
file, problem, solution and method, they are not planned again). It is rewritten (through a
temporary file) every few seconds while the batch runs, so an interrupted batch leaves the rows
done so far, for ``--resume``. The exit code: 4 if a row failed by an internal error, else 2 if
a row failed, else that of the verdicts (:func:`assemblyplan.cli.plan.combined_exit`).

Examples
--------
>>> parser = argparse.ArgumentParser()
>>> add_batch_flags(parser)
>>> args = parser.parse_args(["--jobs", "2"])
>>> check_batch_flags(args)
Traceback (most recent call last):
...
assemblyplan.cli.common.UsageError: --jobs applies to batches only (with --summary CSV)
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from collections.abc import Sequence
from typing import Any

from assemblyplan.cli.common import (
    EXIT_INTERNAL,
    EXIT_USAGE,
    Output,
    UsageError,
    budget_cells,
    check_planner_flags,
    given_options,
    limits_from,
    plural,
    progress_bar,
    time_limit,
)

__all__ = ["BATCH_FLAGS", "WRITE_SECONDS", "add_batch_flags", "check_batch_flags", "run_batch"]

BATCH_FLAGS = {"jobs": "--jobs", "scheduler": "--scheduler", "resume": "--resume"}
"""The flags that apply to batches only (dest and spelling; defaults None or False)."""
NOT_IN_BATCHES = {
    "output": "-o",
    "json": "--json",
    "export": "--export",
    "base": "--base",
    "problem": "--problem",
    "solution": "--solution",
    "fewest": "--fewest",
}
"""The flags of ``plan`` that do not apply to a batch."""
WRITE_SECONDS = 2.0
"""Seconds between two writes of the summary while the batch runs."""


def add_batch_flags(parser: Any) -> None:
    """``--summary CSV``, ``--jobs N``, ``--scheduler ADDRESS``, ``--resume``."""
    group = parser.add_argument_group(
        "batches (every assembly under the folders given, one summary row each)"
    )
    group.add_argument(
        "--summary",
        metavar="CSV",
        help="plan every assembly under the folders (and files) given: assembly .json files "
        "(not plan files), .svg, every stored assembly of each .xmpuzzle, and each folder of "
        "mesh files that no assembly file uses; each with its own --time-limit and "
        "--budget-cells; one CSV row each (docs/formats.md)",
    )
    group.add_argument(
        "--jobs", type=int, metavar="N", help="plan on N local processes (default 1)"
    )
    group.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="plan on the Dask cluster of this scheduler (tcp://host:8786; "
        "pip install 'assemblyplan[batch]')",
    )
    group.add_argument(
        "--resume",
        action="store_true",
        help="keep the rows the summary already has (same file, problem, solution and "
        "method) and plan only the others",
    )


def check_batch_flags(args: argparse.Namespace) -> None:
    """:class:`UsageError` for a batch flag without ``--summary`` (or a flag that does not apply
    to batches with it), and for ``--progress`` with ``--quiet``."""
    if getattr(args, "progress", False) and getattr(args, "quiet", False):
        raise UsageError("--progress and --quiet contradict each other: give one")
    batch = getattr(args, "summary", None) is not None
    flags = NOT_IN_BATCHES if batch else BATCH_FLAGS
    for dest, flag in flags.items():
        value = getattr(args, dest, None)
        if value is not None and value is not False:
            if batch:
                raise UsageError(
                    f"{flag} does not apply to --summary (a batch plans every stored assembly "
                    "of every problem, each assembly with its own base, and writes only the "
                    "summary)"
                )
            raise UsageError(f"{flag} applies to batches only (with --summary CSV)")
    if not batch:
        return
    if args.jobs is not None and args.jobs < 1:
        raise UsageError(f"--jobs must be a whole number from 1; got {args.jobs}")
    if args.jobs is not None and args.scheduler is not None:
        raise UsageError("--jobs and --scheduler: the cluster's workers do the work, give one")
    if args.resume and args.force:
        raise UsageError("--resume keeps the summary's rows and --force replaces them: give one")


class _Summary:
    """The summary file, rewritten whole (through :class:`Output`) as rows arrive."""

    def __init__(self, out: Output, old: Sequence[Any]) -> None:
        self.out = out
        self.old = list(old)
        self.new: list[Any] = []
        self.written: float | None = None
        self.dirty = False

    def add(self, row: Any) -> None:
        self.new.append(row)
        self.dirty = True
        if self.written is None or time.perf_counter() - self.written >= WRITE_SECONDS:
            self.write()

    def write(self) -> None:
        from assemblyplan.batch import merge_rows, rows_csv

        if not self.dirty:
            return
        self.out.write_text(rows_csv(merge_rows(self.old, self.new)))
        self.out.force = True  # the file is ours from now on: rewritten as rows arrive
        self.written = time.perf_counter()
        self.dirty = False


def run_batch(args: argparse.Namespace) -> int:
    """Run the batch of ``args`` (after :func:`check_batch_flags`); the exit code."""
    from assemblyplan.batch import Row, Settings, failed_row, find_jobs, read_summary, row_key

    options = given_options(args)
    check_planner_flags(args.method, options)
    settings = Settings(
        method=args.method,
        options=options,
        time_limit=time_limit(args.time_limit),
        budget_cells=budget_cells(args.budget_cells),
        limits=limits_from(args),
        overlap=args.overlap,
    )
    if args.scheduler is not None:
        from assemblyplan.batch.cluster import require_dask

        require_dask()
    # the summary is checked before the folders are listed, and again against what they hold
    out = Output(args.summary, inputs=args.inputs, force=args.force or args.resume)
    jobs, faults = find_jobs(args.inputs, settings.limits)
    if not jobs and not faults:
        raise UsageError(
            f"no assemblies under {', '.join(args.inputs)} (assembly .json files, .svg, "
            ".xmpuzzle, folders of mesh files)"
        )
    out.inputs = (*args.inputs, *(j.path for j in jobs))
    out.check()
    old = read_summary(args.summary) if args.resume else []
    done_keys = {row_key(r) for r in old}

    def key(job: Any) -> Any:
        return row_key(Row(job.file, job.problem, job.solution, method=settings.method))

    batch_keys = {key(j) for j in jobs} | {key(j) for j, _ in faults}
    todo = [j for j in jobs if key(j) not in done_keys]
    fault_rows = [failed_row(j, settings, e) for j, e in faults if key(j) not in done_keys]
    summary = _Summary(out, old)
    progress = progress_bar(args.quiet, args.progress)
    counts = {"done": len(batch_keys) - len(todo) - len(fault_rows), "failed": 0}

    def on_row(row: Any) -> None:
        summary.add(row)
        counts["done"] += 1
        counts["failed"] += bool(row.error)
        tick()

    def tick() -> None:
        if progress is not None:
            progress.batch(counts["done"], len(batch_keys), counts["failed"])

    try:
        tick()
        for row in fault_rows:
            on_row(row)
        if todo and args.scheduler is not None:
            from assemblyplan.batch.cluster import run_dask

            run_dask(todo, settings, args.scheduler, on_row, tick=tick)
        elif todo:
            from assemblyplan.batch.local import run_local

            run_local(todo, settings, args.jobs or 1, on_row, tick=tick)
    finally:
        summary.write()  # the rows not written yet (also when interrupted)
        if progress is not None:
            progress.close()
    rows = [r for r in summary.old + summary.new if row_key(r) in batch_keys]
    resumed = len(batch_keys) - len(todo) - len(fault_rows)
    return _report(rows, resumed, str(out))


def _report(rows: Sequence[Any], resumed: int, where: str) -> int:
    """Print the batch's counts; its exit code."""
    import sys

    from assemblyplan.batch import is_internal
    from assemblyplan.cli.plan import combined_exit

    verdicts = Counter(r.verdict for r in rows if not r.error)
    failed = [r for r in rows if r.error]
    parts = [f"{n} {v}" for v, n in sorted(verdicts.items())]
    if failed:
        parts.append(f"{len(failed)} failed")
    again = f" ({resumed} resumed)" if resumed else ""
    print(f"{plural(len(rows), 'assembly', 'assemblies')}{again}: {', '.join(parts) or 'none'}")
    print(f"wrote {where}")
    if failed:
        print(
            f"assemblyplan: {len(failed)} of {plural(len(rows), 'row')} failed (see the error "
            f"column of {where})",
            file=sys.stderr,
        )
    if any(is_internal(r.error) for r in failed):
        return EXIT_INTERNAL
    if failed:
        return EXIT_USAGE
    return combined_exit([r.verdict for r in rows])
