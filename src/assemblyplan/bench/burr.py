"""``assemblyplan bench burr``: BurrTools puzzles, every stored assembly planned and compared.

Per ``.xmpuzzle`` file and problem: pieces, stored assemblies checked, verdicts, how many of our
first separations need no more moves (in BurrTools' sense) than the stored separation, and the
seconds per assembly (median and maximum) of loading, planning the complete disassembly and
verifying the plan (:func:`assemblyplan.puzzles.plan_solution`), beside the planning time alone.
BurrTools (C++) re-disassembles such assemblies in 0.1-30 ms on this kind of machine.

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

from assemblyplan.errors import InputError
from assemblyplan.io.xmpuzzle import read_xmpuzzle
from assemblyplan.puzzles import plan_solution

__all__ = ["format_burr", "puzzle_files", "run_burr"]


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


def run_burr(
    paths: Sequence[str],
    *,
    time_limit: float | None = 60.0,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Plan every stored assembly of every problem of the files; one row per file and problem."""
    rows = []
    for path in puzzle_files(paths):
        puzzle = read_xmpuzzle(path)
        for prob in puzzle.problems:
            if not prob.solutions:
                continue
            verdicts: dict[str, int] = {}
            seconds, planning, levels = [], [], []
            stored = within = 0
            for sol in prob.solutions:
                if progress is not None:
                    progress(f"{path.name} problem {prob.index} solution {sol.index} ...")
                r = plan_solution(puzzle, prob.index, sol.index, time_limit=time_limit)
                verdict = r.plan.verdict.value
                verdicts[verdict] = verdicts.get(verdict, 0) + 1
                seconds.append(r.seconds)
                planning.append(float(r.plan.stats.seconds.get("complete", 0.0)))
                levels.append(r.level or "-")
                if r.stored_moves is not None:
                    stored += 1
                    within += bool(r.within_stored)
            rows.append(
                {
                    "file": path.name,
                    "problem": prob.index,
                    "pieces": len(prob.pieces),
                    "assemblies": len(prob.solutions),
                    "verdicts": verdicts,
                    "stored": stored,
                    "within_stored": within,
                    "levels": levels,
                    "median_s": statistics.median(seconds),
                    "max_s": max(seconds),
                    "median_plan_s": statistics.median(planning),
                    "max_plan_s": max(planning),
                }
            )
    return rows


def format_burr(rows: Sequence[dict[str, Any]]) -> str:
    """A markdown table of :func:`run_burr` rows."""
    head = (
        "| file | problem | pieces | assemblies | verdicts | ours <= stored | levels "
        "| s / assembly (median, max) | planning s (median, max) |"
    )
    lines = [head, "|---" * 9 + "|"]
    for r in rows:
        verdicts = ", ".join(f"{k} {v}" for k, v in sorted(r["verdicts"].items()))
        levels = " ".join(r["levels"][:4]) + (" ..." if len(r["levels"]) > 4 else "")
        lines.append(
            f"| {r['file']} | {r['problem']} | {r['pieces']} | {r['assemblies']} | {verdicts} "
            f"| {r['within_stored']} / {r['stored']} | {levels} "
            f"| {r['median_s']:.3f}, {r['max_s']:.3f} "
            f"| {r['median_plan_s']:.3f}, {r['max_plan_s']:.3f} |"
        )
    return "\n".join(lines)
