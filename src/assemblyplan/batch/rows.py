"""One job of a batch planned into one row of the summary (:func:`run_job`).

A worker process (or a Dask worker) calls :func:`run_job` with a
:class:`~assemblyplan.batch.jobs.Job` and the batch's :class:`Settings`: it makes the job's own
:class:`~assemblyplan.budget.Budget` (``time_limit``, ``budget_cells``; loading included, as
on the command line), loads the assembly, plans it with
:func:`assemblyplan.api.plan` (a stored assembly of a puzzle with
:func:`assemblyplan.puzzles.plan_solution`) and returns a :class:`Row`. It never raises: bad
input is the row's ``error`` (the loader's one-line message), any other exception is an
``internal error: Type: message`` (:func:`is_internal`), and a budget that ran out while
loading is the verdict ``unknown`` with its reason. Error messages name the file as the
summary shows it, not the absolute path the worker read. As on the command line, numpy's
``RuntimeWarning`` notes are silenced unless ``ASSEMBLYPLAN_DEBUG`` is set, which also prints
the traceback of an internal error on the worker's stderr.

Examples
--------
>>> from assemblyplan.batch.jobs import Job
>>> row = run_job(Job("missing.json", "/nonexistent/missing.json"), Settings())
>>> row.verdict, row.error.startswith("missing.json: "), is_internal(row.error)
('', True, False)
>>> is_internal(failed_row(Job("a.svg", "/a.svg"), Settings(), WORKER_DIED).error)
True
"""

from __future__ import annotations

import os
import time
import traceback
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from assemblyplan.batch.jobs import Job
from assemblyplan.errors import InputError
from assemblyplan.limits import DEFAULT_LIMITS, Limits

__all__ = ["INTERNAL", "WORKER_DIED", "Row", "Settings", "failed_row", "is_internal", "run_job"]

INTERNAL = "internal error: "
"""How the error of a row that failed by a bug (or a worker's death) starts."""
WORKER_DIED = (
    INTERNAL + "the worker process died while planning it (killed, or out of memory); "
    "the other jobs were planned"
)
"""The error of the row whose job a worker process died with."""


@dataclass(frozen=True)
class Settings:
    """What every job of a batch is planned with.

    Attributes
    ----------
    method : str
        A planner of the registry (:func:`assemblyplan.planners.names`).
    options : mapping
        The planner's options (checked before the batch starts).
    time_limit : float or None
        Seconds for each job, loading included (None: no limit).
    budget_cells : int or None
        Most cells tested by each job.
    limits : Limits
        The input limits.
    overlap : float or None
        The interpenetration depth allowed (JSON and mesh input).
    """

    method: str = "translational"
    options: Mapping[str, Any] = field(default_factory=dict)
    time_limit: float | None = None
    budget_cells: int | None = None
    limits: Limits = DEFAULT_LIMITS
    overlap: float | None = None


@dataclass(frozen=True)
class Row:
    """One row of the summary (the columns of :data:`assemblyplan.batch.table.COLUMNS`).

    Attributes
    ----------
    file : str
    problem, solution : int or None
        The stored assembly of a puzzle; None (blank) for other files.
    parts : int or None
        Parts of the assembly (None when it could not be loaded).
    method : str
    verdict : str
        ``disassemblable``, ``interlocked``, ``partial``, ``unknown``; blank for a failed row.
    reason : str
        Why an ``unknown`` verdict is unknown (``time_limit``, ...).
    hands : int or None
        m-handed plans: the hands of the first motion.
    moves : int or None
        Translational plans: the moves of the first separation, the move out included (the
        plan's ``moves``).
    level : str
        Puzzles: BurrTools' level string of the plan (its first number the first
        separation's moves).
    verified : bool or None
        The plan's ``verified``.
    seconds : float or None
        Wall-clock seconds of the job (loading, planning, verifying).
    error : str
        Blank unless the row failed: the fault, in one line.
    """

    file: str
    problem: int | None = None
    solution: int | None = None
    parts: int | None = None
    method: str = ""
    verdict: str = ""
    reason: str = ""
    hands: int | None = None
    moves: int | None = None
    level: str = ""
    verified: bool | None = None
    seconds: float | None = None
    error: str = ""


def is_internal(error: str) -> bool:
    """Whether a row's error is a bug or a worker's death (not a fault of the input)."""
    return error.startswith(INTERNAL)


def failed_row(
    job: Job,
    settings: Settings,
    error: str,
    seconds: float | None = None,
    parts: int | None = None,
) -> Row:
    """The row of a job that failed with ``error`` (made one line); ``parts`` when the
    assembly was loaded."""
    one_line = " ".join(error.split())
    return Row(
        job.file,
        job.problem,
        job.solution,
        parts,
        method=settings.method,
        error=one_line,
        seconds=seconds,
    )


def _shown(message: str, job: Job) -> str:
    """The message with the absolute path read replaced by the file as the summary shows it."""
    return message.replace(job.path, job.file.rstrip("/") or job.file)


def run_job(job: Job, settings: Settings) -> Row:
    """Plan one job into its row; never raises (see the module)."""
    # before numpy loads in a fresh worker: one BLAS thread, as the command line sets it
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    debug = bool(os.environ.get("ASSEMBLYPLAN_DEBUG"))
    t0 = time.perf_counter()
    loaded: dict[str, int] = {}  # the parts, once the assembly is loaded
    try:
        with warnings.catch_warnings():
            if not debug:  # numpy's overflow notes are not for users (as on the command line)
                warnings.simplefilter("ignore", RuntimeWarning)
            row = _plan(job, settings, loaded)
    except (InputError, ImportError) as exc:  # bad input; an optional package missing
        error = _shown(str(exc), job)
    except Exception as exc:  # a bug: the row says so, the batch goes on
        if debug:
            traceback.print_exc()
        error = f"{INTERNAL}{type(exc).__name__}: {_shown(str(exc), job)}"
    else:
        return replace(row, seconds=time.perf_counter() - t0)
    return failed_row(job, settings, error, time.perf_counter() - t0, loaded.get("parts"))


def _plan(job: Job, settings: Settings, loaded: dict[str, int]) -> Row:
    from assemblyplan.budget import Budget, Exhausted

    budget = Budget(settings.time_limit, settings.budget_cells)
    base = Row(job.file, job.problem, job.solution, method=settings.method)
    try:
        if job.kind == "puzzle":
            return _plan_puzzle(job, settings, budget, base, loaded)
        from assemblyplan.api import load, plan

        asm = load(job.path, budget=budget, limits=settings.limits, overlap=settings.overlap)
        base = replace(base, parts=len(asm.parts))
        loaded["parts"] = len(asm.parts)
        result = plan(asm, settings.method, budget=budget, **settings.options)
    except Exhausted as exc:  # the budget ran out while loading: unknown, as on the command line
        return replace(base, parts=loaded.get("parts"), verdict="unknown", reason=exc.reason.value)
    return _filled(base, result)


def _plan_puzzle(
    job: Job, settings: Settings, budget: Any, base: Row, loaded: dict[str, int]
) -> Row:
    from assemblyplan.io.xmpuzzle import read_xmpuzzle, unplaced_pieces
    from assemblyplan.puzzles import plan_solution

    if settings.method == "mhanded":
        raise InputError(
            f"{job.file}: puzzles are planned with --method translational, dnodes or moves"
        )
    if job.problem is None or job.solution is None:
        raise ValueError(f"a puzzle job names its problem and solution; got {job}")
    puzzle = read_xmpuzzle(job.path, budget=budget, limits=settings.limits)
    pieces = len(puzzle.problems[job.problem].pieces)
    loaded["parts"] = pieces - len(unplaced_pieces(puzzle, job.problem, job.solution))
    r = plan_solution(
        puzzle,
        job.problem,
        job.solution,
        method=settings.method,
        budget=budget,
        **settings.options,
    )
    return replace(_filled(replace(base, parts=len(r.assembly.parts)), r.plan), level=r.level or "")


def _filled(base: Row, plan: Any) -> Row:
    """The row of a plan."""
    return replace(
        base,
        verdict=plan.verdict.value,
        reason=plan.reason or "",
        hands=plan.extra.get("hands"),
        moves=plan.extra.get("moves"),
        verified=bool(plan.verified),
    )
