"""``assemblyplan bench paper``: the paper's Tables 3, 4 and 5 (§5.3) on our models.

For every model of ``examples/paper/`` (the cube of Fig. 4, the bookcase of Fig. 1b, the desks of
Fig. 11; Fig. 7's container too) the D-node search is run as the paper ran it (over per-pair
floorgraph cells), with every U-test an LP, once the new unboundedness test (§3.3) and once the
simple one (§3.2); the cells' feasibility is decided by graph algorithms (``cells="mixed"``)
so that the columns measure the tests:

* **Table 3**: the search to the first unbounded cell;
* **Table 4**: complete disassembly (§5.3: separate, recurse);
* **Table 5**: complete disassembly without D-node reduction.

Columns as in the paper: parts, U-tests, seconds spent in the simple test, in the new test, and
in the rest of the search (the search time of the run with the new test, without its U-tests);
decoupled (§5.3) and not; the paper's figures beside ours. Every table is run breadth first
(the paper's order) and, with ``orders``, depth first too. A last column gives our default
planner (the group-move search for these orthogonal models, decoupling on): planning and
verification, the best of three runs after a warm-up run so that no row pays the imports.
Runs that reach the time limit answer "unknown" and their counts are lower bounds.
:func:`paper_targets` reads the targets off the rows (10 times the paper's totals, the
simple test's cost, reduction, decoupling).

Examples
--------
>>> from assemblyplan.bench.paper import PAPER, format_paper
>>> sorted(PAPER)
['fig11-desk1', 'fig11-desk2', 'fig1b-bookcase', 'fig4-cube']
>>> PAPER["fig4-cube"]["table4"]
(132, 12.42, 2.05, 10.94)
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from assemblyplan.api import load, plan, run
from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners.decouple import decoupling_split
from assemblyplan.planners.floorgraph import search_pairs
from assemblyplan.planners.split import SplitOptions, plan_split
from assemblyplan.planners.translational import search

__all__ = ["PAPER", "format_paper", "paper_targets", "run_paper"]

PAPER: dict[str, dict[str, Any]] = {
    "fig4-cube": {
        "parts": 12,
        "table3": (38, 5.91, 1.00, 7.24),
        "table4": (132, 12.42, 2.05, 10.94),
        "table5": (None, 22.59, 3.34, 33.85),
    },
    "fig1b-bookcase": {
        "parts": 17,
        "table3": (147, 50.71, 9.82, 14.83),
        "table4": (277, 55.82, 10.42, 16.23),
        "table5": (None, 115.31, 16.62, 77.90),
    },
    "fig11-desk1": {
        "parts": 9,
        "table3": (504, 25.17, 2.61, 7.64),
        "table3 decoupled": (25, 0.37, 0.03, 0.18),
        "table4": (960, 37.10, 3.86, 10.35),
        "table4 decoupled": (118, 1.24, 0.10, 0.54),
    },
    "fig11-desk2": {
        "parts": 9,
        "table3": (256, 11.14, 1.23, 13.09),
        "table3 decoupled": (32, 0.50, 0.08, 0.52),
        "table5": (None, 195.93, 22.7, 1635.18),
    },
}
"""The paper's Tables 3-5: (U-tests, simple s, new s, search s); desk2's complete search is
its Table 3 row (it cannot be disassembled), so Table 4 has no desk2 row."""


def _search(system: Any, method: str, limit: float, order: str) -> Any:
    """The D-node search (floorgraph cells for these orthogonal models), cells decided by
    graph algorithms and every U-test by the LP test ``method``."""
    if system.boxes is not None:
        return search_pairs(
            system, cells="mixed", unbounded_test=method, budget=Budget(limit), order=order
        )
    return search(system, cells="lp", unbounded_test=method, budget=Budget(limit), order=order)


def _first_cell(
    path: Path, method: str, decoupled: bool, limit: float, order: str
) -> dict[str, Any]:
    """Table 3: the D-node search (LP cells) to the first unbounded cell."""
    asm = load(str(path))
    t0 = time.perf_counter()
    system = compile_translational(asm)
    systems = [system]
    if decoupled:
        split = decoupling_split(asm, system, "dnodes")
        if split is not None:
            shared, groups = split
            systems = [
                compile_translational(replace(asm.subassembly(g), base=shared)) for g in groups
            ]
    utests, useconds, verdicts = 0, 0.0, []
    for s in systems:
        r = _search(s, method, limit, order)
        utests += r.stats["utests"]
        useconds += r.stats["utest_seconds"]
        verdicts.append(r.verdict)
    verdict = (
        "unknown"
        if "unknown" in verdicts
        else "disassemblable"
        if "disassemblable" in verdicts
        else "interlocked"
    )
    if len(systems) > 1 and verdict == "disassemblable":
        verdict = "first cells found"  # per subproblem: not a verdict on the whole
    return {
        "verdict": verdict,
        "utests": utests,
        "utest_seconds": useconds,
        "seconds": time.perf_counter() - t0,
        "problems": len(systems),
    }


def _complete(
    path: Path, method: str, decoupled: bool, reduction: bool, limit: float, order: str
) -> dict[str, Any]:
    """Tables 4 and 5: complete disassembly with the D-node search (LP cells)."""
    asm = load(str(path))
    t0 = time.perf_counter()
    options = SplitOptions(
        engine="dnodes",
        cells="mixed",  # a switch for comparisons: graph feasibility, LP unboundedness tests
        unbounded_test=method,
        decoupling=decoupled,
        reduction=reduction,
        order=order,
    )
    p = run(asm, plan_split, options, Budget(limit))
    return {
        "verdict": p.verdict.value,
        "verified": p.verified,
        "utests": p.stats.unboundedness_tests,
        "utest_seconds": p.stats.utest_seconds,
        "seconds": float(p.stats.seconds.get("complete", time.perf_counter() - t0)),
        "problems": len(p.extra.get("decoupled", {}).get("groups", [None]))
        + len(p.extra.get("peeled", {}).get("groups", [])),
    }


def _default(path: Path, limit: float, repeats: int = 3) -> dict[str, Any]:
    """The default planner: planning and verification (the file read before the clock), the
    best of ``repeats`` runs."""
    asm = load(str(path))
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        p = plan(asm, time_limit=limit)
        best = min(best, time.perf_counter() - t0)
    return {
        "verdict": p.verdict.value,
        "verified": p.verified,
        "seconds": best,
        "engine": p.extra.get("engine"),
        "decoupled": p.extra.get("decoupled"),
    }


def run_paper(
    folder: str = "examples/paper",
    *,
    time_limit: float = 120.0,
    tables: Sequence[str] = ("3", "4", "5"),
    orders: Sequence[str] = ("breadth",),
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """One row per model, table, order and decoupling choice, with both unboundedness tests."""
    rows: list[dict[str, Any]] = []
    paths = [Path(folder) / f"{name}.json" for name in PAPER]
    if not any(p.exists() for p in paths):
        return rows
    warm = next(p for p in paths if p.exists())
    _default(warm, time_limit, 1)  # imports: no row pays them
    for name, path in zip(PAPER, paths, strict=True):
        if not path.exists():
            continue
        parts = len(load(str(path)).parts)
        default = _default(path, time_limit)
        for table in tables:
            # the desks decouple at the container (§5.3); the bookcase is peeled (Table 4)
            split = name.startswith("fig11") or (name == "fig1b-bookcase" and table == "4")
            choices = [False, True] if split and table != "5" else [False]
            if table == "4" and name == "fig11-desk2":
                continue  # the paper's Table 3 row is desk2's complete search
            if table == "5" and name == "fig11-desk1":
                continue  # not in the paper's Table 5
            for order in orders if table != "5" else orders[:1]:
                for decoupled in choices:
                    if progress is not None:
                        tag = (" decoupled" if decoupled else "") + f" {order} first"
                        progress(f"table {table}: {name}{tag} ...")
                    runs = {}
                    for method in ("new", "simple"):
                        if table == "3":
                            runs[method] = _first_cell(path, method, decoupled, time_limit, order)
                        else:
                            runs[method] = _complete(
                                path, method, decoupled, table == "4", time_limit, order
                            )
                    new, simple = runs["new"], runs["simple"]
                    key = f"table{table}" + (" decoupled" if decoupled else "")
                    rows.append(
                        {
                            "table": table,
                            "model": name,
                            "decoupled": decoupled,
                            "order": order,
                            "parts": parts,
                            "problems": new["problems"],
                            "verdict": new["verdict"],
                            "utests": new["utests"],
                            "simple_s": simple["utest_seconds"],
                            "new_s": new["utest_seconds"],
                            "search_s": new["seconds"] - new["utest_seconds"],
                            "total_new_s": new["seconds"],
                            "total_simple_s": simple["seconds"],
                            "simple_verdict": simple["verdict"],
                            "simple_utests": simple["utests"],
                            "paper": PAPER[name].get(key),
                            "default_s": default["seconds"],
                            "default_verdict": default["verdict"],
                        }
                    )
    return rows


def _row(
    rows: Sequence[dict[str, Any]], table: str, model: str, decoupled: bool = False
) -> dict[str, Any] | None:
    """The breadth-first row (else the first) of a table, model and decoupling choice."""
    sel = [
        r
        for r in rows
        if r["table"] == table and r["model"] == model and r["decoupled"] == decoupled
    ]
    sel.sort(key=lambda r: r.get("order", "breadth") != "breadth")
    return sel[0] if sel else None


def paper_targets(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """The issue's targets, read off the rows: ``target``, ``ours``, ``met`` (``None`` when a
    needed row is missing). A run cut by the time limit counts as at least its time."""
    out: list[dict[str, Any]] = []

    def add(target: str, ours: str, met: bool | None) -> None:
        out.append({"target": target, "ours": ours, "met": met})

    totals = {
        "fig4-cube": ("4", False, 10.94 + 2.05),
        "fig1b-bookcase": ("4", False, 16.23 + 10.42),
        "fig11-desk1": ("4", True, 0.54 + 0.10),
        "fig11-desk2": ("3", False, 13.09 + 1.23),
    }
    for model, (table, dec, paper_total) in totals.items():
        r = _row(rows, table, model, dec)
        if r is None:
            continue
        goal = paper_total / 10
        # the D-node search's best run of that table (any order, decoupled or not)
        runs = [
            q
            for q in rows
            if q["table"] == table and q["model"] == model and q["verdict"] != "unknown"
        ]
        fast = min(runs, key=lambda q: q["total_new_s"]) if runs else r
        how = ", ".join(
            w
            for w in (
                "decoupled" if fast["decoupled"] else "",
                f"{fast.get('order', 'breadth')} first",
            )
            if w
        )
        best = min(r["default_s"], fast["total_new_s"] if runs else np.inf)
        what = "proved interlocked" if model == "fig11-desk2" else "complete disassembly"
        add(
            f"{model}: {what} in at most {goal:.3g} s (paper {paper_total:.2f} s / 10)",
            f"default planner {r['default_s']:.3f} s; D-node search {fast['total_new_s']:.2f} s"
            f" ({how}, {fast['verdict']})",
            bool(best <= goal),
        )
    r = _row(rows, "4", "fig4-cube")
    if r is not None and r["new_s"] > 0:
        ratio = r["simple_s"] / r["new_s"]
        add(
            "simple test at least 5 x the new one over a whole search (cube, Table 4)",
            f"{ratio:.1f} x ({r['simple_s']:.2f} s / {r['new_s']:.3f} s)",
            bool(ratio >= 5),
        )
    for model in ("fig4-cube", "fig1b-bookcase"):
        a, b = _row(rows, "4", model), _row(rows, "5", model)
        if a is None or b is None:
            continue
        ratio = b["utests"] / max(a["utests"], 1)
        bound = "at least " if b["verdict"] == "unknown" else ""
        add(
            f"{model}: reduction cuts cells at least 3 x (Table 5 / Table 4 U-tests)",
            f"{bound}{ratio:.0f} x ({b['utests']} / {a['utests']})",
            bool(ratio >= 3) if (b["verdict"] != "unknown" or ratio >= 3) else None,
        )
    a, b = _row(rows, "3", "fig11-desk2"), _row(rows, "5", "fig11-desk2")
    if a is not None and b is not None:
        ratio = b["total_new_s"] / max(a["total_new_s"], sys.float_info.min)
        bound = "at least " if b["verdict"] == "unknown" else ""
        add(
            "fig11-desk2: reduction at least 100 x faster (Table 5 / Table 3, new test)",
            f"{bound}{ratio:.0f} x ({b['total_new_s']:.1f} s / {a['total_new_s']:.2f} s)",
            bool(ratio >= 100) if (b["verdict"] != "unknown" or ratio >= 100) else None,
        )
    a, b = _row(rows, "4", "fig11-desk1"), _row(rows, "4", "fig11-desk1", True)
    if a is not None and b is not None:
        ratio = a["total_new_s"] / max(b["total_new_s"], sys.float_info.min)
        add(
            "fig11-desk1: decoupling at least 10 x faster (Table 4, new test)",
            f"{ratio:.1f} x ({a['total_new_s']:.2f} s / {b['total_new_s']:.2f} s; U-tests "
            f"{a['utests']} / {b['utests']})",
            bool(ratio >= 10),
        )
    return out


def _fmt(x: Any, digits: int = 2) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}f}"
    return str(x)


def format_paper(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown tables, one per paper table, ours beside the paper's; ``>`` marks times of runs
    that the time limit cut (the simple test's with the U-tests it got through)."""
    titles = {
        "3": "Table 3: search for the first unbounded cell",
        "4": "Table 4: complete disassembly",
        "5": "Table 5: complete disassembly without D-node reduction",
    }
    out: list[str] = []
    for table in ("3", "4", "5"):
        sel = [r for r in rows if r["table"] == table]
        if not sel:
            continue
        out += [
            f"{titles[table]} (seconds; ours | the paper's)",
            "",
            "| model | parts | verdict | U-tests | simple | new | search | total (new) "
            "| paper U-tests | paper simple | paper new | paper search | default planner |",
            "|---" * 13 + "|",
        ]
        for r in sel:
            paper = r["paper"] or (None, None, None, None)
            label = r["model"] + (" (decoupled)" if r["decoupled"] else "")
            if r.get("order", "breadth") != "breadth":
                label += f" ({r['order']} first)"
            parts = (
                f"{r['problems']} problems of {r['parts']}"
                if r["problems"] > 1
                else str(r["parts"])
            )
            cut = ">" if r["verdict"] == "unknown" else ""  # the time limit: lower bounds
            simple = _fmt(r["simple_s"])
            if r.get("simple_verdict") == "unknown":
                simple = f">{simple} ({r.get('simple_utests', '?')} tests)"
            out.append(
                f"| {label} | {parts} | {r['verdict']} | {r['utests']} | {simple} "
                f"| {cut}{_fmt(r['new_s'], 3)} | {cut}{_fmt(r['search_s'])} "
                f"| {cut}{_fmt(r['total_new_s'])} "
                f"| {_fmt(paper[0])} | {_fmt(paper[1])} | {_fmt(paper[2])} | {_fmt(paper[3])} "
                f"| {_fmt(r['default_s'], 3)} ({r['default_verdict']}) |"
            )
        out.append("")
    targets = paper_targets(rows)
    if targets:
        out += ["Targets", "", "| target | ours | met |", "|---|---|---|"]
        for t in targets:
            met = "?" if t["met"] is None else "yes" if t["met"] else "no"
            out.append(f"| {t['target']} | {t['ours']} | {met} |")
        out.append("")
    return "\n".join(out)
