"""Batches: every assembly under a folder planned, one row of a summary table per assembly.

``assemblyplan plan DIR --summary results.csv`` runs through these modules, each importing
only those before it:

- :mod:`~assemblyplan.batch.jobs`: the assemblies under a folder (:func:`find_jobs`): assembly
  files told apart from plan files by their content, every stored assembly of a BurrTools
  puzzle, a folder of mesh files as one assembly;
- :mod:`~assemblyplan.batch.rows`: one job planned into one :class:`Row` (:func:`run_job`,
  which never raises: a fault is the row's ``error``);
- :mod:`~assemblyplan.batch.table`: the rows as CSV text and back, in a fixed order, and the
  rows of an earlier summary merged with new ones (``--resume``);
- :mod:`~assemblyplan.batch.local`: the jobs on local worker processes (``--jobs N``), a worker
  that dies costing only the row of the job it was planning;
- :mod:`~assemblyplan.batch.cluster`: the jobs on a Dask cluster (``--scheduler ADDRESS``;
  ``pip install 'assemblyplan[batch]'``), imported only then.

Each job has a budget of its own (``time_limit``, ``budget_cells`` of :class:`Settings`), and
the rows' order depends only on the files (by file, then problem and solution), never on the
order in which the jobs finish.

Examples
--------
>>> import tempfile
>>> from pathlib import Path
>>> from assemblyplan.batch import Settings, find_jobs, rows_csv, run_job
>>> folder = tempfile.TemporaryDirectory()
>>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
>>> text = ('{"format": 1, "name": "one", "dimension": 2, "parts": '
...         '[{"name": "A", "polygon": %s}]}' % square)
>>> _ = (Path(folder.name) / "one.json").write_text(text)
>>> _ = (Path(folder.name) / "notes.json").write_text('{"verdict": "interlocked"}')
>>> jobs, faults = find_jobs([folder.name])
>>> [Path(j.file).name for j in jobs], faults
(['one.json'], [])
>>> row = run_job(jobs[0], Settings())
>>> row.verdict, row.parts, row.verified, row.error
('disassemblable', 1, True, '')
>>> print(rows_csv([row]).splitlines()[0])
file,problem,solution,parts,method,verdict,reason,hands,moves,level,verified,seconds,error
>>> folder.cleanup()
"""

from __future__ import annotations

from assemblyplan.batch.jobs import Job, find_jobs
from assemblyplan.batch.rows import Row, Settings, failed_row, is_internal, run_job
from assemblyplan.batch.table import COLUMNS, merge_rows, read_summary, row_key, rows_csv

__all__ = [
    "COLUMNS",
    "Job",
    "Row",
    "Settings",
    "failed_row",
    "find_jobs",
    "is_internal",
    "merge_rows",
    "read_summary",
    "row_key",
    "rows_csv",
    "run_job",
]
