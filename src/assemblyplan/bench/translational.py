"""The translational benchmark (paper §4.3, §5.3): engines and D-node reduction per example.

For every example whose expected-answer file names the translational method, the complete
disassembly is planned four ways: the default (group moves along the axes when the assembly is
orthogonal, the D-node search otherwise), the D-node search with reduction (breadth first, and
depth first), and the D-node search without reduction; each with a time limit, "unknown" when
it runs out. Reported per run: the verdict, the moves to the first separation, the nodes of the
first search (configurations or D-nodes), unboundedness tests, LP calls and seconds (planning
only, and the whole call with loading and verification). When the expected file states
``burr_moves`` (BurrTools' count of moves to the first separation), it is shown beside the
moves found.

Examples
--------
>>> from assemblyplan.bench.translational import RUNS
>>> [name for name, _, _ in RUNS]
['auto', 'dnodes', 'depth-first', 'no-reduction']
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from assemblyplan.bench.cells_text import cell
from assemblyplan.errors import InputError

__all__ = ["RUNS", "format_translational", "run_translational"]

RUNS: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("auto", "translational", {}),
    ("dnodes", "dnodes", {}),
    ("depth-first", "dnodes", {"order": "depth"}),
    ("no-reduction", "dnodes", {"reduction": False}),
)
"""Per run: its name, the planner and the planner's options."""


def _files(paths: Sequence[str | Path]) -> list[tuple[Path, dict[str, Any]]]:
    found = []
    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            cands = sorted(q for q in p.glob("*.json") if not q.name.endswith(".expected.json"))
        elif p.exists():
            cands = [p]
        else:
            raise InputError(f"{p}: no such file or directory")
        for q in cands:
            exp = q.with_name(q.name.removesuffix(".json") + ".expected.json")
            if exp.exists():
                e = json.loads(exp.read_text(encoding="utf-8"))
                if e.get("method") == "translational":
                    found.append((q, e))
    return found


def run_translational(
    paths: Sequence[str | Path],
    *,
    time_limit: float = 30.0,
    runs: Sequence[str] = ("auto", "dnodes", "no-reduction"),
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Measure every translational example.

    Parameters
    ----------
    paths : sequence of paths
        Example files or folders.
    time_limit : float
        Seconds per planning call.
    runs : sequence of str
        Which of :data:`RUNS` to make.
    progress : callable or None
        Called with one line per run.

    Returns
    -------
    list of dict
        One row per example and run.
    """
    from assemblyplan.api import load, plan

    files = _files(paths)
    if files:
        plan(load(str(files[0][0])))  # warm-up: imports, HiGHS, shapely
    rows = []
    for path, expected in files:
        for run, method, options in RUNS:
            if run not in runs:
                continue
            t0 = time.perf_counter()
            asm = load(str(path))
            p = plan(asm, method, time_limit=time_limit, **options)
            total = time.perf_counter() - t0
            first = p.extra.get("first_separation") or {}
            sec = p.stats.seconds
            row = {
                "name": path.name.removesuffix(".json"),
                "run": run,
                "parts": len(asm.parts),
                "dimension": asm.dimension,
                "engine": p.extra.get("engine"),
                "verdict": p.verdict.value,
                "expected": expected.get("verdict"),
                "verified": p.verified,
                "moves": p.extra.get("moves"),
                "burr_moves": expected.get("burr_moves"),
                "nodes": first.get("cells"),
                "utests": first.get("unboundedness_tests"),
                "lps": first.get("lp_calls"),
                "start_active": first.get("start_active_obstacles"),
                "first_seconds": sec.get("first_separation"),
                "planning_seconds": sec.get("complete"),
                "total_seconds": total,
            }
            rows.append(row)
            if progress is not None:
                progress(f"{row['name']} [{run}]: {p.verdict} in {total:.3f} s")
    return rows


def format_translational(rows: Sequence[dict[str, Any]]) -> str:
    """The benchmark as a plain-text table."""

    head = (
        f"{'example':<24} {'run':<12} {'D':>1} {'parts':>5} {'engine':<7} {'verdict':<15} "
        f"{'ok':<3} {'moves':>5} {'burr':>5} {'nodes':>7} {'U-tests':>7} {'LPs':>7} "
        f"{'active':>6} {'first s':>8} {'plan s':>8} {'total s':>8}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        ok = (
            "yes" if r["verdict"] == r["expected"] else ("?" if r["verdict"] == "unknown" else "NO")
        )
        lines.append(
            f"{r['name']:<24} {r['run']:<12} {r['dimension']:>1} {r['parts']:>5} "
            f"{cell(r['engine']):<7} {r['verdict']:<15} {ok:<3} {cell(r['moves']):>5} "
            f"{cell(r['burr_moves']):>5} {cell(r['nodes']):>7} {cell(r['utests']):>7} "
            f"{cell(r['lps']):>7} {cell(r['start_active']):>6} "
            f"{cell(r['first_seconds'], '.4f'):>8} {cell(r['planning_seconds'], '.4f'):>8} "
            f"{r['total_seconds']:>8.3f}"
        )
    lines.append(
        "nodes: configurations (moves engine) or D-nodes of the first search; active: obstacles "
        "in the reduced start D-node; first s: search to the first separation; plan s: complete "
        "disassembly; total s: with loading and verification. ok '?': the time limit ran out."
    )
    return "\n".join(lines)
