"""The jobs of a batch on local worker processes (``--jobs N``).

:func:`run_local` plans the jobs on a :class:`~concurrent.futures.ProcessPoolExecutor` of
``workers`` processes, started with ``spawn`` (a fresh interpreter each, which sets
``OPENBLAS_NUM_THREADS=1`` before numpy loads, as the command line does) and hands each row to
``on_row`` as it arrives. :func:`~assemblyplan.batch.rows.run_job` turns every fault of a job
into its row; what it cannot catch is a worker process that dies (killed, out of memory, a
crash in native code), which breaks the whole pool. Each worker therefore reports the job it
starts, and when the pool breaks:

1. the jobs that had not started are planned again on a new pool;
2. each job that had started and not finished is planned again alone, on a pool of one
   worker: the one whose worker dies again gets the row
   :data:`~assemblyplan.batch.rows.WORKER_DIED`; the others were only stopped with the pool,
   and are planned.

So a dying worker costs one row, never the batch. When the batch is interrupted, the workers
still planning are ended (a job without a time limit could run on for long).

Examples
--------
>>> from assemblyplan.batch.jobs import Job
>>> from assemblyplan.batch.rows import Settings
>>> rows = []
>>> run_local([Job("x.json", "/nonexistent/x.json")], Settings(), 1, rows.append)
>>> [(r.file, r.error.startswith("x.json: ")) for r in rows]
[('x.json', True)]
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import suppress
from typing import Any

from assemblyplan.batch.jobs import Job
from assemblyplan.batch.rows import INTERNAL, WORKER_DIED, Row, Settings, failed_row, run_job

__all__ = ["POLL_SECONDS", "Work", "run_local"]

Work = Callable[[Job, Settings], Row]
"""What plans one job (:func:`~assemblyplan.batch.rows.run_job`); a module-level function, so
that it can be sent to a worker."""
POLL_SECONDS = 0.5
"""How often ``tick`` is called while jobs run."""

_started: Any = None
"""In a worker process: the queue on which it reports the job it starts."""


def _start_worker(started: Any) -> None:
    global _started
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    _started = started


def _job(work: Work, index: int, job: Job, settings: Settings) -> Row:
    """In a worker: say which job starts (synchronously, so a crash cannot lose it), plan it."""
    _started.put((index, os.getpid()))
    return work(job, settings)


def run_local(
    jobs: Sequence[Job],
    settings: Settings,
    workers: int,
    on_row: Callable[[Row], None],
    *,
    tick: Callable[[], None] | None = None,
    work: Work = run_job,
) -> None:
    """Plan ``jobs`` on ``workers`` local processes; ``on_row`` gets every row (in the order
    they finish), ``tick`` is called every :data:`POLL_SECONDS` meanwhile."""
    if workers < 1:
        raise ValueError(f"workers must be at least 1; got {workers}")
    todo = list(jobs)
    while todo:
        todo, suspects = _pool(todo, settings, min(workers, len(todo)), on_row, tick, work)
        for job in suspects:  # alone: a worker that dies now died of this job
            _, died = _pool([job], settings, 1, on_row, tick, work)
            if died:
                on_row(failed_row(job, settings, WORKER_DIED))


def _pool(
    jobs: list[Job],
    settings: Settings,
    workers: int,
    on_row: Callable[[Row], None],
    tick: Callable[[], None] | None,
    work: Work,
) -> tuple[list[Job], list[Job]]:
    """Run ``jobs`` on one pool until they are done or it breaks; then the jobs not started
    and the jobs started but not finished (all unfinished ones, if none is known to have
    started)."""
    ctx = multiprocessing.get_context("spawn")
    started_queue = ctx.SimpleQueue()
    started: dict[int, int] = {}  # job index -> the worker's process id
    finished: set[int] = set()
    broken = False
    pool = ProcessPoolExecutor(
        workers, mp_context=ctx, initializer=_start_worker, initargs=(started_queue,)
    )
    try:
        futures: dict[Future[Row], int] = {
            pool.submit(_job, work, i, job, settings): i for i, job in enumerate(jobs)
        }
        pending = set(futures)
        while pending and not broken:
            done, pending = wait(pending, timeout=POLL_SECONDS, return_when=FIRST_COMPLETED)
            _drain(started_queue, started)
            for future in sorted(done, key=futures.__getitem__):
                i = futures[future]
                try:
                    row = future.result()
                except BrokenProcessPool:
                    broken = True
                    continue
                except Exception as exc:  # e.g. a result that could not be sent back
                    row = failed_row(jobs[i], settings, f"{INTERNAL}{type(exc).__name__}: {exc}")
                finished.add(i)
                on_row(row)
            if tick is not None:
                tick()
    except BaseException:  # interrupted: stop the workers' jobs too, not only the queue
        pool.shutdown(wait=False, cancel_futures=True)
        _drain(started_queue, started)
        _stop({pid for i, pid in started.items() if i not in finished})
        raise
    pool.shutdown(wait=True)
    _drain(started_queue, started)
    unfinished = [i for i in range(len(jobs)) if i not in finished]
    if not broken:
        return [], []
    suspects = [i for i in unfinished if i in started] or unfinished
    rest = [jobs[i] for i in unfinished if i not in suspects]
    return rest, [jobs[i] for i in suspects]


def _drain(queue: Any, into: dict[int, int]) -> None:
    while not queue.empty():
        index, pid = queue.get()
        into[index] = pid


def _stop(pids: set[int]) -> None:
    """End the worker processes still planning (a job without a time limit could run on)."""
    for pid in sorted(pids):
        with suppress(OSError):  # already gone
            os.kill(pid, signal.SIGTERM)
