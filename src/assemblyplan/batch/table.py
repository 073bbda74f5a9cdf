"""The summary of a batch as CSV: writing rows, reading them back, merging resumed rows.

The columns (:data:`COLUMNS`, described in ``docs/formats.md``) are written in this order with
a header line; a missing value is blank; ``verified`` is ``true`` or ``false``; ``seconds``
has three decimals. Rows are sorted by file, then problem and solution (then method), so a
summary depends only on the files and the settings, never on the order in which the jobs
finished. :func:`read_summary` reads a summary back (``--resume``): a file with other columns,
or a value that does not parse, is an :class:`~assemblyplan.errors.InputError` naming the file
and the line. A row is identified by :func:`row_key` (file, problem, solution, method).

Examples
--------
>>> from assemblyplan.batch.rows import Row
>>> rows = [Row("b.json", method="mhanded", verdict="disassemblable", parts=3, hands=1,
...             verified=True, seconds=0.25),
...         Row("a.xmpuzzle", 0, 1, 4, "moves", "unknown", "time_limit", seconds=2.0)]
>>> text = rows_csv(rows)
>>> print(text, end="")
file,problem,solution,parts,method,verdict,reason,hands,moves,level,verified,seconds,error
a.xmpuzzle,0,1,4,moves,unknown,time_limit,,,,,2.000,
b.json,,,3,mhanded,disassemblable,,1,,,true,0.250,
>>> parse_rows(text, "results.csv") == sorted(rows, key=sort_key)
True
>>> row_key(rows[1])
('a.xmpuzzle', '0', '1', 'moves')
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

from assemblyplan.batch.jobs import order_key
from assemblyplan.batch.rows import Row
from assemblyplan.errors import InputError

__all__ = ["COLUMNS", "merge_rows", "parse_rows", "read_summary", "row_key", "rows_csv", "sort_key"]

COLUMNS = tuple(f.name for f in fields(Row))
"""The summary's columns, in order: the fields of :class:`~assemblyplan.batch.rows.Row`."""

_INTS = ("problem", "solution", "parts", "hands", "moves")


def _cell(name: str, value: Any) -> str:
    if value is None:
        return ""
    if name == "verified":
        return "true" if value else "false"
    if name == "seconds":
        return f"{value:.3f}"
    return str(value)


def sort_key(row: Row) -> tuple[Any, ...]:
    """The rows' order: :func:`~assemblyplan.batch.jobs.order_key`, then the method."""
    return (*order_key(row.file, row.problem, row.solution), row.method)


def row_key(row: Row) -> tuple[str, str, str, str]:
    """What identifies a row for ``--resume``: file, problem, solution and method."""
    return (row.file, _cell("problem", row.problem), _cell("solution", row.solution), row.method)


def rows_csv(rows: Iterable[Row]) -> str:
    """The summary's text: the header and the rows, sorted (:func:`sort_key`)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS)
    for row in sorted(rows, key=sort_key):
        writer.writerow(_cell(name, getattr(row, name)) for name in COLUMNS)
    return out.getvalue()


def _value(name: str, text: str, where: str) -> Any:
    if name in _INTS:
        if text == "":
            return None
        try:
            value = int(text)
        except ValueError:
            value = -1
        if value < 0:
            raise InputError(f"{where}: {name} must be blank or a whole number; got {text!r}")
        return value
    if name == "verified":
        if text not in ("", "true", "false"):
            raise InputError(f"{where}: verified must be blank, true or false; got {text!r}")
        return None if text == "" else text == "true"
    if name == "seconds":
        if text == "":
            return None
        try:
            return float(text)
        except ValueError:
            raise InputError(f"{where}: seconds must be blank or a number; got {text!r}") from None
    return text


def parse_rows(text: str, source: str) -> list[Row]:
    """The rows of a summary's text (``source`` names it in errors), in the file's order.

    Raises
    ------
    InputError
        No header, other columns than :data:`COLUMNS`, a line with more or fewer cells, or a
        value that does not parse.
    """
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next(reader)
    except StopIteration:
        raise InputError(f"{source}: empty (not a summary of 'plan --summary')") from None
    except csv.Error as exc:
        raise InputError(f"{source}: not a CSV file ({exc})") from None
    if tuple(header) != COLUMNS:
        raise InputError(
            f"{source}: not a summary of 'plan --summary' (its columns are not {','.join(COLUMNS)})"
        )
    rows = []
    try:
        for cells in reader:
            where = f"{source}: line {reader.line_num}"
            if not cells:
                continue
            if len(cells) != len(COLUMNS):
                raise InputError(f"{where}: {len(cells)} cells, not {len(COLUMNS)}")
            values: Mapping[str, Any] = {
                n: _value(n, c, where) for n, c in zip(COLUMNS, cells, strict=True)
            }
            rows.append(Row(**values))
    except csv.Error as exc:
        raise InputError(f"{source}: line {reader.line_num}: {exc}") from None
    return rows


def read_summary(path: str | Path) -> list[Row]:
    """The rows of a summary file (see :func:`parse_rows`); none when it does not exist.

    Raises
    ------
    InputError
        The file cannot be read, is not UTF-8, or is not a summary.
    """
    p = Path(path)
    if not p.exists():
        return []
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{p}: cannot read the summary ({exc})") from None
    return parse_rows(text, str(p))


def merge_rows(old: Iterable[Row], new: Iterable[Row]) -> list[Row]:
    """The rows of an earlier summary and new ones, one per :func:`row_key` (a new row
    replaces an old one with its key), sorted.

    >>> from assemblyplan.batch.rows import Row
    >>> merged = merge_rows([Row("a", method="m", verdict="unknown"), Row("c", method="m")],
    ...                     [Row("b", method="m"), Row("a", method="m", verdict="interlocked")])
    >>> [(r.file, r.verdict) for r in merged]
    [('a', 'interlocked'), ('b', ''), ('c', '')]
    """
    by_key = {row_key(r): r for r in old}
    by_key.update((row_key(r), r) for r in new)
    return sorted(by_key.values(), key=sort_key)
