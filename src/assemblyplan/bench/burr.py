"""``assemblyplan bench burr``: BurrTools puzzles, every stored assembly planned and compared.

Per ``.xmpuzzle`` file and problem: pieces, stored assemblies checked, verdicts, how many of our
first separations need no more moves (in BurrTools' sense) than the stored separation, and the
seconds per assembly (median and maximum) of loading, planning the complete disassembly and
verifying the plan (:func:`assemblyplan.puzzles.plan_solution`), beside the planning time alone.
BurrTools (C++) re-disassembles such assemblies in 0.1-30 ms on this kind of machine.

A stored assembly is planned with the pieces it places (a problem with a piece range or
optional pieces lists more; the pieces column then says how many are placed). A file that
cannot be read, or a stored assembly that cannot be planned, is a row of the table naming the
file, the solution and the fault, and the rest is still measured; :func:`burr_exit` is 2 then.

Examples
--------
>>> from assemblyplan.bench.burr import format_burr
>>> table = format_burr([{"file": "x.xmpuzzle", "problem": 0, "pieces": 2, "assemblies": 1,
...     "verdicts": {"disassemblable": 1}, "stored": 1, "within_stored": 1, "levels": ["1"],
...     "median_s": 0.01, "max_s": 0.01, "median_plan_s": 0.005, "max_plan_s": 0.005}])
>>> print(table.splitlines()[-1])
| x.xmpuzzle | 0 | 2 | 1 | disassemblable 1 | 1 / 1 | 1 | 0.010, 0.010 | 0.005, 0.005 |
"""

from __future__ import annotations

import statistics
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from assemblyplan.budget import Exhausted
from assemblyplan.errors import InputError
from assemblyplan.io.xmpuzzle import read_xmpuzzle
from assemblyplan.puzzles import PuzzleFault, try_plan_solution

__all__ = ["burr_exit", "format_burr", "puzzle_files", "run_burr"]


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


def _fault_row(file: str, problem: int | None, solution: int | None, error: str) -> dict[str, Any]:
    return {"file": file, "problem": problem, "solution": solution, "error": error}


def run_burr(
    paths: Sequence[str],
    *,
    time_limit: float | None = 60.0,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Plan every stored assembly of every problem of the files; one row per file and problem.

    Each stored assembly is planned with the pieces it places; ``placed`` gives the fewest and
    most pieces placed. A file that cannot be read is a row ``{"file", "problem": None,
    "solution": None, "error"}``, and a stored assembly that cannot be planned a row ``{"file",
    "problem", "solution", "error"}`` after its problem's row; the other files and assemblies
    are still planned (:func:`burr_exit` gives the exit code).
    """
    rows: list[dict[str, Any]] = []
    for path in puzzle_files(paths):
        try:
            puzzle = read_xmpuzzle(path)
        except InputError as exc:
            rows.append(_fault_row(path.name, None, None, str(exc)))
            continue
        for prob in puzzle.problems:
            if not prob.solutions:
                continue
            verdicts: dict[str, int] = {}
            seconds, planning, levels, placed = [], [], [], []
            stored = within = 0
            faults = []
            for sol in prob.solutions:
                if progress is not None:
                    progress(f"{path.name} problem {prob.index} solution {sol.index} ...")
                try:
                    r = try_plan_solution(puzzle, prob.index, sol.index, time_limit=time_limit)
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
                if isinstance(r, PuzzleFault):
                    faults.append(_fault_row(path.name, prob.index, sol.index, r.error))
                    continue
                verdict = r.plan.verdict.value
                verdicts[verdict] = verdicts.get(verdict, 0) + 1
                seconds.append(r.seconds)
                planning.append(float(r.plan.stats.seconds.get("complete", 0.0)))
                levels.append(r.level or "-")
                placed.append(len(r.assembly.parts))
                if r.stored_moves is not None:
                    stored += 1
                    within += bool(r.within_stored)
            rows.append(
                {
                    "file": path.name,
                    "problem": prob.index,
                    "pieces": len(prob.pieces),
                    "placed": [min(placed), max(placed)] if placed else None,
                    "assemblies": len(seconds),
                    "failed": len(faults),
                    "verdicts": verdicts,
                    "stored": stored,
                    "within_stored": within,
                    "levels": levels,
                    "median_s": statistics.median(seconds) if seconds else None,
                    "max_s": max(seconds) if seconds else None,
                    "median_plan_s": statistics.median(planning) if planning else None,
                    "max_plan_s": max(planning) if planning else None,
                }
            )
            rows.extend(faults)
    return rows


def burr_exit(rows: Sequence[dict[str, Any]]) -> int:
    """The exit code of a :func:`run_burr` table: 2 when a file or a stored assembly failed
    (a row with ``"error"``), else 0 (the verdicts are the table's, not the exit code's).

    >>> burr_exit([{"file": "a.xmpuzzle", "problem": None, "solution": None, "error": "x"}])
    2
    """
    return 2 if any("error" in r for r in rows) else 0


def _seconds(a: float | None, b: float | None) -> str:
    return "-" if a is None or b is None else f"{a:.3f}, {b:.3f}"


def _cell(text: str) -> str:
    """``text`` fit for one markdown table cell."""
    return " ".join(text.split()).replace("|", "\\|")


def format_burr(rows: Sequence[dict[str, Any]]) -> str:
    """A markdown table of :func:`run_burr` rows.

    A failed file or stored assembly is a row of its own: the solution (``-`` for the file)
    in the assemblies column, ``FAILED: <fault>`` in the verdicts column.

    >>> print(format_burr([{"file": "b.xmpuzzle", "problem": 0, "solution": 2,
    ...     "error": "b.xmpuzzle: problem 0: solution 2: pieces overlap"}]).splitlines()[-1])
    | b.xmpuzzle | 0 | - | solution 2 | FAILED: b.xmpuzzle: problem 0: solution 2: pieces \
overlap | - | - | - | - |
    """
    head = (
        "| file | problem | pieces | assemblies | verdicts | ours <= stored | levels "
        "| s / assembly (median, max) | planning s (median, max) |"
    )
    lines = [head, "|---" * 9 + "|"]
    for r in rows:
        if "error" in r:
            problem = "-" if r.get("problem") is None else r["problem"]
            which = "-" if r.get("solution") is None else f"solution {r['solution']}"
            lines.append(
                f"| {r['file']} | {problem} | - | {which} | FAILED: {_cell(str(r['error']))} "
                "| - | - | - | - |"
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
        lines.append(
            f"| {r['file']} | {r['problem']} | {pieces} | {r['assemblies']} | {verdicts} "
            f"| {r['within_stored']} / {r['stored']} | {levels} "
            f"| {_seconds(r['median_s'], r['max_s'])} "
            f"| {_seconds(r['median_plan_s'], r['max_plan_s'])} |"
        )
    return "\n".join(lines)
