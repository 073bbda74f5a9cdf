"""The budget benchmark: does ``--time-limit T`` bound the whole command?

Each case is one ``assemblyplan plan`` command line on one of the hardest inputs we ship,
run in a fresh process (so start-up, imports, loading, compiling, splitting, every search and
the verification are all inside the measured time) with ``--time-limit T`` for every ``T``
asked for. Reported: the wall-clock seconds, the verdict and reason, the exit code, and whether
the command returned within ``T + 0.5`` s (the target). The inputs come from the
examples folder; a case whose file is missing is skipped.

Examples
--------
>>> from assemblyplan.bench.budget import CASES, format_budget
>>> [c[0] for c in CASES][:2]
['bookcase (D-nodes)', 'cube (D-nodes)']
>>> print(format_budget([{"case": "x", "limit": 1.0, "seconds": 1.2, "verdict": "unknown",
...                       "reason": "time_limit", "exit": 3, "within": True}]))
case                              T (s)  wall (s)  verdict        reason        exit  within T+0.5
x                                   1.0      1.20  unknown        time_limit       3  yes
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

__all__ = ["CASES", "MARGIN", "format_budget", "run_budget"]

MARGIN = 0.5
"""Seconds a command may take beyond its time limit (the issue's target)."""

CASES: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("bookcase (D-nodes)", "paper/fig1b-bookcase.json", ("--method", "dnodes")),
    ("cube (D-nodes)", "paper/fig4-cube.json", ("--method", "dnodes")),
    (
        "desk2 (D-nodes, no decoupling)",
        "paper/fig11-desk2.json",
        ("--method", "dnodes", "--no-decoupling"),
    ),
    (
        "bookcase, no reduction",
        "paper/fig1b-bookcase.json",
        ("--method", "dnodes", "--no-reduction"),
    ),
    ("fig8-16-parts (D-nodes)", "fig8-16-parts.json", ("--method", "dnodes")),
    ("fig8-16-parts (min hands)", "fig8-16-parts.json", ("--method", "mhanded", "--min-hands")),
    ("cage-8p-16m (all stored)", "burr/cage-8p-16m.xmpuzzle", ("--all",)),
)
"""Per case: its name, the input (relative to the examples folder) and the flags."""


def run_budget(
    examples: str | Path = "examples",
    *,
    limits: Sequence[float] = (1.0, 5.0),
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Run every case with every time limit; one row per run.

    Parameters
    ----------
    examples : path
        The examples folder.
    limits : sequence of float
        The time limits (seconds).
    progress : callable or None
        Called with one line per run.

    Returns
    -------
    list of dict
        ``case``, ``limit``, ``seconds`` (wall clock of the whole process), ``verdict``,
        ``reason``, ``exit`` and ``within`` (returned within ``limit + MARGIN``).
    """
    folder = Path(examples)
    rows = []
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    for name, rel, flags in CASES:
        path = folder / rel
        if not path.exists():
            continue
        for limit in limits:
            cmd = [sys.executable, "-m", "assemblyplan.cli", "plan", str(path), "--json"]
            cmd += ["--quiet", "--time-limit", str(limit), *flags]
            t0 = time.perf_counter()
            done = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
            seconds = time.perf_counter() - t0
            verdict, reason = _verdict(done.stdout)
            row = {
                "case": name,
                "limit": float(limit),
                "seconds": seconds,
                "verdict": verdict,
                "reason": reason,
                "exit": done.returncode,
                "within": seconds <= limit + MARGIN,
            }
            rows.append(row)
            if progress is not None:
                progress(f"{name}, T = {limit:g} s: {verdict} in {seconds:.2f} s")
    return rows


def _verdict(stdout: str) -> tuple[str, str | None]:
    """The verdict and reason of ``plan --json`` output (one plan, or a list of them)."""
    try:
        data = json.loads(stdout)
    except json.JSONDecodeError:
        return "error", None
    plans = data if isinstance(data, list) else [data]
    verdicts = [str(p.get("verdict")) for p in plans]
    reasons = [str(p["reason"]) for p in plans if p.get("reason")]
    for v in ("unknown", "interlocked", "partial"):
        if v in verdicts:
            return v, (reasons[0] if reasons else None)
    return (verdicts[0] if verdicts else "error"), None


def format_budget(rows: Sequence[dict[str, Any]]) -> str:
    """The benchmark as a plain-text table."""
    lines = [
        f"{'case':<32} {'T (s)':>6}  {'wall (s)':>8}  {'verdict':<14} {'reason':<13} "
        f"{'exit':>4}  within T+{MARGIN:g}"
    ]
    for r in rows:
        lines.append(
            f"{r['case']:<32} {r['limit']:>6.1f}  {r['seconds']:>8.2f}  {r['verdict']:<14} "
            f"{r['reason'] or '-':<13} {r['exit']:>4}  {'yes' if r['within'] else 'NO'}"
        )
    return "\n".join(lines)
