"""The jobs of a batch on a Dask cluster (``--scheduler ADDRESS``).

:func:`run_dask` connects a :class:`distributed.Client` to the scheduler at ``address``,
submits one task per job (:func:`~assemblyplan.batch.rows.run_job`, each with its own budget)
and hands each row to ``on_row`` as it arrives. The workers need assemblyplan installed and
read the files by the absolute paths of the jobs (a shared file system); start them with
``OPENBLAS_NUM_THREADS=1`` in their environment (numpy reads it once, when it loads). A task
that fails on the cluster's side (a worker that died too often, ``KilledWorker``; a task that
was cancelled) is the row of its job with the error, never the end of the batch.

Dask is an optional dependency (``pip install 'assemblyplan[batch]'``): this module is imported
only for ``--scheduler``, and it imports ``distributed`` only when called.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

from assemblyplan.batch.jobs import Job
from assemblyplan.batch.rows import INTERNAL, Row, Settings, failed_row, run_job
from assemblyplan.errors import InputError

__all__ = ["CONNECT_SECONDS", "INSTALL_HINT", "POLL_SECONDS", "require_dask", "run_dask"]

INSTALL_HINT = "--scheduler needs Dask: pip install 'assemblyplan[batch]'"
"""The message of the :class:`ImportError` raised when ``distributed`` is missing."""
CONNECT_SECONDS = 20
"""How long to try to reach the scheduler."""
POLL_SECONDS = 0.5
"""How often ``tick`` is called while jobs run."""


def require_dask() -> None:
    """:class:`ImportError` with :data:`INSTALL_HINT` unless ``distributed`` can be imported."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise ImportError(INSTALL_HINT) from None


def _client(address: str) -> Any:
    require_dask()
    from distributed import Client

    try:
        return Client(address, timeout=CONNECT_SECONDS, set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise InputError(
            f"cannot reach the Dask scheduler at {address}: {type(exc).__name__}: {exc}"
        ) from None


def run_dask(
    jobs: Sequence[Job],
    settings: Settings,
    address: str,
    on_row: Callable[[Row], None],
    *,
    tick: Callable[[], None] | None = None,
) -> None:
    """Plan ``jobs`` on the Dask cluster whose scheduler is at ``address``; ``on_row`` gets
    every row (in the order they finish), ``tick`` is called every :data:`POLL_SECONDS`.

    Raises
    ------
    ImportError
        ``distributed`` is not installed (:data:`INSTALL_HINT`).
    InputError
        The scheduler cannot be reached.
    """
    client = _client(address)
    try:
        futures = {
            client.submit(run_job, job, settings, pure=False): i for i, job in enumerate(jobs)
        }
        pending = set(futures)
        while pending:
            done = {f for f in pending if f.done()}  # the client's own state: no round trip
            pending -= done
            for future in sorted(done, key=futures.__getitem__):
                on_row(_row(future, jobs[futures[future]], settings))
            if tick is not None:
                tick()
            if pending and not done:
                time.sleep(POLL_SECONDS)
    finally:
        client.close()


def _row(future: Any, job: Job, settings: Settings) -> Row:
    try:
        row = future.result()
    except Exception as exc:  # the cluster's fault, not the job's: a row all the same
        return failed_row(
            job, settings, f"{INTERNAL}the Dask task failed: {type(exc).__name__}: {exc}"
        )
    if not isinstance(row, Row):
        return failed_row(job, settings, f"{INTERNAL}the Dask task returned {type(row).__name__}")
    return row
