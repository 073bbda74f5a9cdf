"""``assemblyplan bench burr``: BurrTools puzzles, every stored assembly planned and compared.

Per ``.xmpuzzle`` file and problem: pieces, stored assemblies checked, verdicts, how many of our
first separations need no more moves (in BurrTools' sense) than the stored separation, and per
stored assembly three times, each as a median and a maximum: *loading* (reading the file and
building the assembly), *planning* (the complete disassembly, the constraints compiled on the
way: ``Plan.stats.seconds["complete"]``) and *verification* (one run of the independent
verifier on the final plan). With ``repeat`` every stored assembly is loaded, planned and
verified that many times and each time is the least of the runs (the machine may be busy with
other work). A fourth time comes from a reference table (:func:`read_reference`: a CSV file of
``file,seconds``, e.g. BurrTools' own disassembler on the same files), matched on the file's
name and blank where it has none.

A stored assembly is planned with the pieces it places (a problem with a piece range or
optional pieces lists more; the pieces column then says how many are placed). A file that
cannot be read, or a stored assembly that cannot be planned, is a row of the table naming the
file, the solution and the fault, and the rest is still measured; :func:`burr_exit` is 2 then.

Examples
--------
>>> from assemblyplan.bench.burr import format_burr
>>> table = format_burr([{"file": "x.xmpuzzle", "problem": 0, "pieces": 2, "assemblies": 1,
...     "verdicts": {"disassemblable": 1}, "stored": 1, "within_stored": 1, "levels": ["1"],
...     "median_load_s": 0.002, "max_load_s": 0.002, "median_plan_s": 0.005,
...     "max_plan_s": 0.005, "median_verify_s": 0.001, "max_verify_s": 0.001,
...     "reference_s": 0.0002}])
>>> print(table.splitlines()[-1])
| x.xmpuzzle | 0 | 2 | 1 | disassemblable 1 | 1 / 1 | 1 | 0.0020, 0.0020 | 0.0050, 0.0050 \
| 0.0010, 0.0010 | 0.0002 |
"""

from __future__ import annotations

import csv
import math
import statistics
import time
from collections.abc import Callable, Sequence
from contextlib import suppress
from pathlib import Path
from typing import Any

from assemblyplan.api import verify
from assemblyplan.budget import Exhausted
from assemblyplan.errors import InputError
from assemblyplan.io.xmpuzzle import read_xmpuzzle, solution_assembly
from assemblyplan.puzzles import PuzzleFault, PuzzleResult, try_plan_solution

__all__ = ["burr_exit", "format_burr", "puzzle_files", "read_reference", "run_burr"]


def puzzle_files(paths: Sequence[str]) -> list[Path]:
    """The ``.xmpuzzle`` files named or found (recursively) in the folders, sorted."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(sorted(q for q in p.rglob("*") if q.suffix.lower() == ".xmpuzzle"))
        elif p.exists():
            out.append(p)
        else:
            raise InputError(f"{p}: no such file or folder")
    return out


def read_reference(path: str | Path) -> dict[str, float]:
    """Reference seconds per file name from a CSV file with the columns ``file,seconds``.

    ``file`` may be a name or a path (only the name is kept); ``seconds`` a non-negative
    number. Other columns are ignored.

    Raises
    ------
    InputError
        The file cannot be read, lacks a column, names a file twice or holds a bad number
        (the message names the file and the line).

    Examples
    --------
    >>> import tempfile, os
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     name = os.path.join(tmp, "burrtools.csv")
    ...     with open(name, "w") as f:
    ...         _ = f.write("file,seconds\\ndata/PelikanBurr.xmpuzzle,0.065\\n")
    ...     read_reference(name)
    {'PelikanBurr.xmpuzzle': 0.065}
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the reference table ({exc})") from None
    rows = csv.DictReader(text.splitlines())
    missing = [c for c in ("file", "seconds") if c not in (rows.fieldnames or [])]
    if missing:
        raise InputError(f"{path}: the reference table needs the columns file,seconds")
    out: dict[str, float] = {}
    for line, row in enumerate(rows, start=2):
        name = Path((row.get("file") or "").strip()).name
        raw = (row.get("seconds") or "").strip()
        try:
            seconds = float(raw)
        except ValueError:
            seconds = math.nan
        if not name:
            raise InputError(f"{path}: line {line}: no file name")
        if not (math.isfinite(seconds) and seconds >= 0):
            raise InputError(f"{path}: line {line}: seconds must be a number >= 0; got {raw!r}")
        if name in out:
            raise InputError(f"{path}: line {line}: {name} is listed twice")
        out[name] = seconds
    return out


def _fault_row(file: str, problem: int | None, solution: int | None, error: str) -> dict[str, Any]:
    return {"file": file, "problem": problem, "solution": solution, "error": error}


def _timed(puzzle: Any, path: Path, problem: int, solution: int, time_limit: float | None) -> Any:
    """One stored assembly planned: the result (or fault) and its load, planning and
    verification seconds (``None`` for a fault)."""
    t = time.perf_counter()
    with suppress(InputError):  # what loading costs (a fault is the planner's to report)
        solution_assembly(puzzle, problem, solution, skip_unplaced=True)
    build = time.perf_counter() - t
    r = try_plan_solution(puzzle, problem, solution, time_limit=time_limit)
    if isinstance(r, PuzzleFault):
        return r, None
    t = time.perf_counter()
    verify(r.assembly, r.plan)
    checked = time.perf_counter() - t
    return r, (build, float(r.plan.stats.seconds.get("complete", 0.0)), checked)


def run_burr(
    paths: Sequence[str],
    *,
    time_limit: float | None = 60.0,
    repeat: int = 1,
    reference: dict[str, float] | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Plan every stored assembly of every problem of the files; one row per file and problem.

    Each stored assembly is planned with the pieces it places; ``placed`` gives the fewest and
    most pieces placed. Times per stored assembly (the least of ``repeat`` runs):
    ``*_load_s`` (reading the file and building the assembly), ``*_plan_s`` (the complete
    disassembly), ``*_verify_s`` (the verifier on the plan), as ``median_*`` and ``max_*``;
    ``median_s`` and ``max_s`` are their sums. ``reference_s`` is the file's entry of
    ``reference`` (``None`` without one). A file that cannot be read is a row ``{"file",
    "problem": None, "solution": None, "error"}``, and a stored assembly that cannot be
    planned a row ``{"file", "problem", "solution", "error"}`` after its problem's row; the
    other files and assemblies are still planned (:func:`burr_exit` gives the exit code).
    """
    if repeat < 1:
        raise ValueError(f"repeat must be at least 1; got {repeat}")
    rows: list[dict[str, Any]] = []
    for path in puzzle_files(paths):
        ref = None if reference is None else reference.get(path.name)
        try:
            t = time.perf_counter()
            puzzle = read_xmpuzzle(path)
            read = time.perf_counter() - t
            for _ in range(repeat - 1):
                t = time.perf_counter()
                read_xmpuzzle(path)
                read = min(read, time.perf_counter() - t)
        except InputError as exc:
            rows.append({**_fault_row(path.name, None, None, str(exc)), "reference_s": ref})
            continue
        for prob in puzzle.problems:
            if not prob.solutions:
                continue
            verdicts: dict[str, int] = {}
            times: list[tuple[float, float, float]] = []
            levels, placed = [], []
            stored = within = 0
            faults = []
            for sol in prob.solutions:
                if progress is not None:
                    progress(f"{path.name} problem {prob.index} solution {sol.index} ...")
                try:
                    runs = [
                        _timed(puzzle, path, prob.index, sol.index, time_limit)
                        for _ in range(repeat)
                    ]
                except Exhausted as exc:  # the budget ran out while the assembly was built
                    faults.append(
                        _fault_row(
                            path.name,
                            prob.index,
                            sol.index,
                            f"{path}: problem {prob.index}: solution {sol.index}: undecided "
                            f"({exc.reason.value}) while building the assembly",
                        )
                    )
                    continue
                r, _ = runs[0]
                if isinstance(r, PuzzleFault):
                    faults.append(_fault_row(path.name, prob.index, sol.index, r.error))
                    continue
                assert isinstance(r, PuzzleResult)
                each = [t for _, t in runs if t is not None]
                times.append(
                    (
                        read + min(t[0] for t in each),
                        min(t[1] for t in each),
                        min(t[2] for t in each),
                    )
                )
                verdict = r.plan.verdict.value
                verdicts[verdict] = verdicts.get(verdict, 0) + 1
                levels.append(r.level or "-")
                placed.append(len(r.assembly.parts))
                if r.stored_moves is not None:
                    stored += 1
                    within += bool(r.within_stored)
            row: dict[str, Any] = {
                "file": path.name,
                "problem": prob.index,
                "pieces": len(prob.pieces),
                "placed": [min(placed), max(placed)] if placed else None,
                "assemblies": len(times),
                "failed": len(faults),
                "verdicts": verdicts,
                "stored": stored,
                "within_stored": within,
                "levels": levels,
                "median_s": statistics.median(map(sum, times)) if times else None,
                "max_s": max(map(sum, times)) if times else None,
            }
            for at, key in enumerate(("load", "plan", "verify")):
                column = [t[at] for t in times]
                row[f"median_{key}_s"] = statistics.median(column) if column else None
                row[f"max_{key}_s"] = max(column) if column else None
            row["reference_s"] = ref
            rows.append(row)
            rows.extend({**f, "reference_s": ref} for f in faults)
    return rows


def burr_exit(rows: Sequence[dict[str, Any]]) -> int:
    """The exit code of a :func:`run_burr` table: 2 when a file or a stored assembly failed
    (a row with ``"error"``), else 0 (the verdicts are the table's, not the exit code's).

    >>> burr_exit([{"file": "a.xmpuzzle", "problem": None, "solution": None, "error": "x"}])
    2
    """
    return 2 if any("error" in r for r in rows) else 0


def _seconds(a: float | None, b: float | None) -> str:
    return "-" if a is None or b is None else f"{a:.4f}, {b:.4f}"


def _cell(text: str) -> str:
    """``text`` fit for one markdown table cell."""
    return " ".join(text.split()).replace("|", "\\|")


def format_burr(rows: Sequence[dict[str, Any]]) -> str:
    """A markdown table of :func:`run_burr` rows.

    A failed file or stored assembly is a row of its own: the solution (``-`` for the file)
    in the assemblies column, ``FAILED: <fault>`` in the verdicts column. The reference
    column is blank for a file without a reference time.

    >>> print(format_burr([{"file": "b.xmpuzzle", "problem": 0, "solution": 2,
    ...     "error": "b.xmpuzzle: problem 0: solution 2: pieces overlap"}]).splitlines()[-1])
    | b.xmpuzzle | 0 | - | solution 2 | FAILED: b.xmpuzzle: problem 0: solution 2: pieces \
overlap | - | - | - | - | - |  |
    """
    head = (
        "| file | problem | pieces | assemblies | verdicts | ours <= stored | levels "
        "| load s (median, max) | planning s (median, max) | verification s (median, max) "
        "| reference s |"
    )
    lines = [head, "|---" * 11 + "|"]
    for r in rows:
        ref = r.get("reference_s")
        reference = "" if ref is None else f"{ref:.4f}"
        if "error" in r:
            problem = "-" if r.get("problem") is None else r["problem"]
            which = "-" if r.get("solution") is None else f"solution {r['solution']}"
            lines.append(
                f"| {r['file']} | {problem} | - | {which} | FAILED: {_cell(str(r['error']))} "
                f"| - | - | - | - | - | {reference} |"
            )
            continue
        verdicts = ", ".join(f"{k} {v}" for k, v in sorted(r["verdicts"].items()))
        if r.get("failed"):
            verdicts += (", " if verdicts else "") + f"failed {r['failed']}"
        levels = " ".join(r["levels"][:4]) + (" ..." if len(r["levels"]) > 4 else "")
        pieces = str(r["pieces"])
        placed = r.get("placed")
        if placed and tuple(placed) != (r["pieces"], r["pieces"]):
            lo, hi = placed
            pieces += f" ({lo} placed)" if lo == hi else f" ({lo}-{hi} placed)"
        times = " | ".join(
            _seconds(r.get(f"median_{key}_s"), r.get(f"max_{key}_s"))
            for key in ("load", "plan", "verify")
        )
        lines.append(
            f"| {r['file']} | {r['problem']} | {pieces} | {r['assemblies']} | {verdicts} "
            f"| {r['within_stored']} / {r['stored']} | {levels} | {times} | {reference} |"
        )
    return "\n".join(lines)
