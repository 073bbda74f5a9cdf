"""The m-handed benchmark (paper §5.2): per example, pairs, cells with and without the heuristic.

For every example (planar or spatial, §4.2.2) whose expected file names the m-handed method, it runs
twice: as it runs by default (the projection heuristic of §4.2.1, then the pruned search) and as
the paper's baseline without the heuristic, walking the disjunctive normal form cell by cell
(``search="dnf"``). The baseline has a budget; when it runs out, its time for all ``2^s`` cells
(``s`` the disjunctive pairs) is extrapolated from the cells it did test, as the paper does for
Fig. 9b ("2^14 cells ... about 800 s"). Times include loading and verification.

Examples
--------
>>> from assemblyplan.bench.mhanded import PAPER_MHANDED
>>> PAPER_MHANDED["fig9b-blocked"]["seconds"]
0.55
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from assemblyplan.bench.cells_text import cell
from assemblyplan.errors import InputError

__all__ = ["PAPER_MHANDED", "example_files", "format_mhanded", "run_mhanded"]

PAPER_MHANDED: dict[str, dict[str, Any]] = {
    "fig8-four-hands": {"seconds": 0.02, "note": "unboundedness test 0.02 s; four hands"},
    "fig8-16-parts": {"seconds": None, "note": "a small fraction of a second"},
    "fig9a-separable": {"seconds": 0.55, "note": "0.5 s projections + 0.05 s test"},
    "fig9b-blocked": {
        "seconds": 0.55,
        "seconds_without": 800.0,
        "cells_without": 2**14,
        "note": "0.55 s; without the reduction 2^14 cells, about 800 s",
    },
}
"""The paper's figures (Sun Ultra-60, 2000) for the examples that model its figures."""


def example_files(paths: Sequence[str | Path]) -> list[tuple[Path, dict[str, Any]]]:
    """Assembly files with an m-handed ``.expected.json`` beside them, from files or folders."""
    found: list[tuple[Path, dict[str, Any]]] = []
    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            candidates = sorted(
                q for q in p.glob("*.json") if not q.name.endswith(".expected.json")
            )
        elif p.exists():
            candidates = [p]
        else:
            raise InputError(f"{p}: no such file or directory")
        for q in candidates:
            exp = q.with_name(q.name.removesuffix(".json") + ".expected.json")
            if not exp.exists():
                continue
            expected = json.loads(exp.read_text(encoding="utf-8"))
            if expected.get("method", "mhanded") == "mhanded":
                found.append((q, expected))
    return found


def run_mhanded(
    paths: Sequence[str | Path],
    *,
    baseline_budget: int = 2**14 + 1,
    baseline_seconds: float = 60.0,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Measure every m-handed example.

    Parameters
    ----------
    paths : sequence of paths
        Example files or folders (``examples/``).
    baseline_budget : int
        Most cells the baseline (no heuristic, plain normal form) tests.
    baseline_seconds : float
        Time limit of the baseline per example.
    progress : callable or None
        Called with one line per example.

    Returns
    -------
    list of dict
        Per example: ``name``, ``parts``, ``separated``, ``nonseparated``, ``disjunctive``,
        ``verdict``, ``hands``, ``cells``, ``settled``, ``utests``, ``seconds`` (load + plan +
        verify), and the baseline's ``base_verdict``, ``base_cells``, ``base_seconds``,
        ``base_complete`` and ``base_extrapolated`` (seconds for all ``2^s`` cells), the ratio,
        and the paper's figures.
    """
    from assemblyplan.api import load, plan
    from assemblyplan.budget import Budget
    from assemblyplan.constraints.mhanded import compile_mhanded
    from assemblyplan.planners.mhanded import plan_mhanded

    def planning(r: Any) -> float:
        return float(r.stats.get("seconds", {}).get("total", 0.0))

    files = example_files(paths)
    if files:  # warm up imports, HiGHS and shapely so that the first row is not skewed
        plan(load(str(files[0][0])), "mhanded")
    rows = []
    for path, _expected in files:
        t0 = time.perf_counter()
        asm = load(str(path))
        p = plan(asm, "mhanded")
        seconds = time.perf_counter() - t0
        st = p.extra["first_separation"]
        # the paper's order (heuristic, then the normal form) and its baseline are switches of
        # the one-shot planner for comparisons, run here on the compiled system
        t2 = time.perf_counter()
        system = compile_mhanded(asm)
        compiling = time.perf_counter() - t2
        ph = plan_mhanded(system, convex_first=False)
        paper_order = time.perf_counter() - t2
        t1 = time.perf_counter()
        b = plan_mhanded(
            system,
            budget=Budget(baseline_seconds, baseline_budget),
            heuristic=False,
            search="dnf",
            convex_first=False,
        )
        base_seconds = time.perf_counter() - t1 + compiling  # as if compiled on its own
        s = int(st.get("disjunctive_pairs", 0))
        cells_b = int(b.stats.get("cells_tested", 0))
        complete = b.verdict != "unknown"
        extrapolated = base_seconds if complete else base_seconds * (2**s) / max(cells_b, 1)
        name = path.name.removesuffix(".json")
        paper = PAPER_MHANDED.get(name, {})
        row = {
            "name": name,
            "parts": len(asm.parts),
            "separated": st.get("separated_pairs"),
            "nonseparated": st.get("nonseparated_pairs"),
            "disjunctive": s,
            "verdict": p.verdict,
            "verified": p.verified,
            "hands": p.extra.get("hands"),
            "cells": st.get("cells_tested"),
            "settled": st.get("heuristic_settled"),
            "utests": st.get("unboundedness_tests"),
            "decided_by": p.extra.get("decided_by"),
            "seconds": seconds,
            "heur_cells": ph.stats.get("cells_tested"),
            "heur_settled": ph.stats.get("heuristic_settled"),
            "heur_seconds": paper_order,
            "heur_planning": planning(ph),
            "base_planning": planning(b),
            "base_verdict": b.verdict,
            "base_cells": cells_b,
            "base_seconds": base_seconds,
            "base_complete": complete,
            "base_extrapolated": extrapolated,
            "speedup": extrapolated / paper_order if paper_order > 0 else None,
            "planning_speedup": (
                planning(b) / planning(ph) if complete and planning(ph) > 0 else None
            ),
            "paper_seconds": paper.get("seconds"),
            "paper_seconds_without": paper.get("seconds_without"),
        }
        rows.append(row)
        if progress is not None:
            progress(f"{name}: {p.verdict} in {seconds:.3f} s; baseline {cells_b} cells")
    return rows


def format_mhanded(rows: Sequence[dict[str, Any]]) -> str:
    """The benchmark as a plain-text table."""
    head = (
        f"{'example':<22} {'parts':>5} {'sep':>4} {'nonsep':>6} {'s':>3} "
        f"{'verdict':<15} {'hands':>5} {'cells':>5} {'U-tests':>7} {'time s':>8} | "
        f"{'cells':>5} {'settled':>7} {'time s':>8} | {'cells':>6} {'time s':>8} "
        f"{'all 2^s s':>10} {'speedup':>9} {'planning':>9} | {'paper s':>7} {'paper w/o':>9}"
    )
    lines = [head, "-" * len(head)]

    for r in rows:
        cells_b = f"{r['base_cells']}{'' if r['base_complete'] else '+'}"
        lines.append(
            f"{r['name']:<22} {r['parts']:>5} {r['separated']:>4} {r['nonseparated']:>6} "
            f"{r['disjunctive']:>3} {r['verdict']:<15} {cell(r['hands'], 'd'):>5} "
            f"{r['cells']:>5} {r['utests']:>7} {r['seconds']:>8.3f} | "
            f"{r['heur_cells']:>5} {r['heur_settled']:>7} {r['heur_seconds']:>8.3f} | "
            f"{cells_b:>6} {r['base_seconds']:>8.3f} {r['base_extrapolated']:>10.3g} "
            f"{cell(r['speedup'], '.3g'):>9} {cell(r['planning_speedup'], '.3g'):>9} | "
            f"{cell(r['paper_seconds'], 'g'):>7} "
            f"{cell(r['paper_seconds_without'], 'g'):>9}"
        )
    lines.append(
        "Columns: default planner (convex cell first) | the paper's order (projection "
        "heuristic, then the normal form) | the paper's baseline without the heuristic, cell by "
        "cell ('+': budget ran out; 'all 2^s s' extrapolates to every cell; speedup = that over "
        "the paper's order with the heuristic; planning = the same ratio without loading, "
        "compiling and verifying, when the baseline finished). Times include loading and "
        "verification."
    )
    return "\n".join(lines)
