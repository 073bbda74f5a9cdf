"""The unboundedness benchmark: the paper's Table 2 (§5.1) and planning-size cells.

:func:`run_table2` rebuilds the eight random cells of Table 2 (:func:`~assemblyplan.bench.cells.
table2_case`) and times, per cell:

* the **simple test** (§3.2) with a budget of feasibility tests like the paper's (which stopped
  the bounded cells after ``f`` tests and extrapolated ``T = 2 d t / f``);
* the **two steps of the new test** (§3.3) separately, as the paper's columns ``t_h, unb_h`` (the
  rank step on the stacked unit rows) and ``t_f, unb_f`` (step 3 alone: the LP with the combined
  direction, run even when the rank step has already decided);
* the **whole new test** as the package runs it (``unboundedness_test``, which stops at the first
  step that decides), with its verdict checked against the construction;
* **one bare feasibility LP**, the paper's step-3 LP ``{A x >= 0, A_eq x = 0, a*.x = 1}`` with
  ``a*`` the sum of *all* unit rows (equality rows too, so that equality-only cells give a real
  LP), solved once by HiGHS' simplex with presolve off: the floor any one-LP method pays. The
  ratio ``t_new / t_bare`` is the overhead of the certified test over that floor.

:func:`run_planning` does the same on the small sparse contact cells a planner meets
(:func:`~assemblyplan.bench.cells.planning_cell`), as medians in microseconds.

Nothing is configured at import time; callers that care set ``OPENBLAS_NUM_THREADS=1`` before
numpy loads (the command line does).

Examples
--------
>>> rows = run_planning(ks=(3,), samples=3)
>>> [(r["k"], r["variant"], r["new_ok"]) for r in rows]
[(3, 'bounded', 3), (3, 'unbounded', 3)]
>>> "k" in format_planning(rows)
True
"""

from __future__ import annotations

import json
import math
import statistics
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from assemblyplan.bench.cells import TABLE2_CASES, Cell, planning_cell, table2_case
from assemblyplan.lp.highs import HighsBackend, RawSolution
from assemblyplan.lp.new import combined_direction, new_test, step3
from assemblyplan.lp.rank import rank_step
from assemblyplan.lp.system import LinearSystem, normalise
from assemblyplan.lp.unboundedness import unboundedness_test
from assemblyplan.tolerance import DEFAULT_TOLERANCE

__all__ = [
    "NOTES_PLANNING",
    "PAPER_TABLE2",
    "bare_lp",
    "format_planning",
    "format_table2",
    "run_planning",
    "run_table2",
    "simple_cap",
    "to_json",
]

T = TypeVar("T")
Row = dict[str, Any]
Progress = Callable[[str], None] | None


def _paper(
    t: float, f: int, big_t: float, t_h: float, unb_h: bool, t_f: float, unb_f: bool
) -> dict[str, float | int | bool]:
    return {"t": t, "f": f, "T": big_t, "t_h": t_h, "unb_h": unb_h, "t_f": t_f, "unb_f": unb_f}


PAPER_TABLE2: Mapping[str, Mapping[str, float | int | bool]] = {
    "a": _paper(0.1, 1, 0.1, 0.2, True, 0.1, False),
    "b": _paper(7.8, 80, 7.8, 0.2, False, 0.1, False),
    "c": _paper(10, 1, 10, 20, True, 7.6, False),
    "d": _paper(60, 8, 3000, 20, False, 8.1, False),
    "e": _paper(1.1, 1, 1.1, 6.6, True, 0.8, True),
    "f": _paper(976, 8, 48800, 54, False, 119, False),
    "g": _paper(171, 1, 171, 399, True, 135, False),
    "h": _paper(1233, 4, 308250, 841, False, 275, False),
}
"""Paper Table 2 (seconds on a SUN Ultra-60): simple ``t, f, T``; new ``t_h, unb_h, t_f, unb_f``."""

NOTES_PLANNING: Mapping[int, Mapping[str, float]] = {
    5: {"rank_us": 30, "new_us": 288, "bare_us": 174, "simple_us": 1800},
    10: {"rank_us": 85, "new_us": 587, "bare_us": 366, "simple_us": 7905},
    20: {"rank_us": 465, "new_us": 2005, "bare_us": 1322, "simple_us": 55872},
}
"""The prototype's bounded planning cells, microseconds."""


def simple_cap(d: int, quick: bool) -> int | None:
    """Budget of feasibility tests for the simple test: full for ``d < 200``, else 2 (quick) or 8.

    The paper ran case b (d = 40) to completion and stopped the larger bounded cells after 8
    tests (4 for h); quick mode stops after 2 so that every case stays within seconds.

    Examples
    --------
    >>> simple_cap(40, True), simple_cap(200, True), simple_cap(500, False)
    (None, 2, 8)
    """
    if d < 200:
        return None
    return 2 if quick else 8


def _timed(
    fn: Callable[[], T], *, tiny: float = 0.02, budget: float = 0.1, max_repeats: int = 25
) -> tuple[float, T]:
    """Run ``fn``; when one run takes under ``tiny`` seconds, repeat and return the median time."""
    t0 = time.perf_counter()
    out = fn()
    times = [time.perf_counter() - t0]
    if times[0] < tiny:
        while len(times) < max_repeats and sum(times) < budget:
            t0 = time.perf_counter()
            out = fn()
            times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def bare_lp(sys: LinearSystem, backend: HighsBackend) -> RawSolution:
    """One bare LP: the paper's step 3 ``{A x >= 0, A_eq x = 0, a*.x = 1}``, simplex, no presolve.

    ``a*`` is the sum of *all* unit rows, equality rows included, so that a cell without
    inequalities still gives a real LP (then infeasible: ``a*`` lies in the row space of
    ``A_eq``). No certificate is read or checked: this is the cost floor of one LP.

    Parameters
    ----------
    sys : LinearSystem
        A normalised system (unit rows); right-hand sides are ignored.
    backend : HighsBackend

    Returns
    -------
    RawSolution

    Examples
    --------
    >>> import numpy as np
    >>> from assemblyplan.lp import HighsBackend
    >>> from assemblyplan.lp.system import normalise
    >>> be = HighsBackend()
    >>> bare_lp(normalise(np.array([[1.0, 0.0], [0.0, 1.0]])), be).highs_status
    'kOptimal'
    >>> square = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    >>> bare_lp(normalise(square), be).highs_status
    'kInfeasible'
    """
    M = sys.stacked()
    n, m = len(sys.A), len(sys.A_eq)
    astar = M.sum(axis=0)
    rows = np.vstack([M, astar[None, :]])
    lo = np.concatenate([np.zeros(n + m), [1.0]])
    up = np.concatenate([np.full(n, np.inf), np.zeros(m), [1.0]])
    return backend.solve(np.zeros(sys.d), rows, lo, up, solver="simplex", presolve=False)


def _warm_up(backend: HighsBackend) -> None:
    """Load LAPACK, scipy's QR and HiGHS once so that the first timed case does not pay for it."""
    rng = np.random.default_rng(12345)
    for d in (8, 120):
        A = rng.standard_normal((d + 3, d))
        s = normalise(A)
        rank_step(s.stacked(), DEFAULT_TOLERANCE, "svd")
        rank_step(s.stacked(), DEFAULT_TOLERANCE, "qr")
        unboundedness_test(A, backend=backend)
        unboundedness_test(A[:4, :4], method="simple", backend=backend)
        bare_lp(s, backend)


def _table2_row(cell: Cell, quick: bool, backend: HighsBackend) -> Row:
    tol = DEFAULT_TOLERANCE
    t_case = time.perf_counter()
    A, E = cell.A, cell.A_eq
    d = cell.d
    cap = simple_cap(d, quick)

    def simple() -> Any:
        return unboundedness_test(
            A, A_eq=E, method="simple", max_feasibility_tests=cap, backend=backend
        )

    t_s, rs = _timed(simple)
    f = rs.stats.feasibility_tests
    capped = rs.status.value == "unknown"
    big_t = 2 * d * t_s / f if capped and f else t_s

    sys = normalise(A, None, E, None, tol)
    t_h, rk = _timed(lambda: rank_step(sys.stacked(), tol))

    def lp_alone() -> Any:
        return step3(sys, combined_direction(sys.A), tol, backend)

    t_f, s3 = _timed(lp_alone)

    def new() -> Any:
        return unboundedness_test(A, A_eq=E, backend=backend)

    t_new, rn = _timed(new)
    t_bare, raw = _timed(lambda: bare_lp(sys, backend))
    paper = PAPER_TABLE2[cell.name]
    row: Row = {
        "case": cell.name,
        "d": d,
        "n_in": cell.n_in,
        "n_eq": cell.n_eq,
        "expected": cell.expected,
        "description": cell.description,
        "simple_cap": cap,
        "simple_t": t_s,
        "simple_f": f,
        "simple_T": big_t,
        "simple_T_extrapolated": capped,
        "simple_status": rs.status.value,
        "simple_ok": None if capped else rs.status.value == cell.expected,
        "t_h": t_h,
        "unb_h": rk.null_vector is not None,
        "rank": rk.rank,
        "rank_method": rk.method,
        "t_f": t_f,
        "unb_f": s3[0] == "unbounded",
        "step3_verdict": s3[0] or "undecided",
        "step3_attempts": " ".join(s3[4]),
        "t_new": t_new,
        "new_status": rn.status.value,
        "decided_by": rn.stats.decided_by,
        "new_attempts": " ".join(rn.stats.attempts),
        "new_ok": rn.status.value == cell.expected,
        "bare_t": t_bare,
        "bare_status": raw.highs_status,
        "new_over_bare": t_new / t_bare if t_bare > 0 else None,
    }
    row.update({f"paper_{key}": value for key, value in paper.items()})
    row["case_seconds"] = time.perf_counter() - t_case
    return row


def run_table2(
    quick: bool, seed: int = 0, progress: Progress = None, *, d_scale: float = 1.0
) -> list[Row]:
    """Run the Table 2 benchmark: one random cell per case a..h, every column timed.

    Parameters
    ----------
    quick : bool
        Cap the simple test at 2 feasibility tests for d >= 200 (8 otherwise; d = 40 runs to
        completion either way).
    seed : int
        Seed of the cell generator (case ``i`` uses ``default_rng([seed, i])``).
    progress : callable or None
        Called with one line per finished case.
    d_scale : float
        Scale of the cells (:func:`~assemblyplan.bench.cells.table2_case`); 1.0 is the paper's
        sizes, smaller values are for tests.

    Returns
    -------
    list of dict
        One row per case, plain ``str``/``int``/``float``/``bool``/``None`` values: see
        :func:`format_table2` for the columns; ``paper_*`` keys hold the paper's numbers.
    """
    backend = HighsBackend()
    _warm_up(backend)
    rows = []
    for i, name in enumerate(TABLE2_CASES):
        cell = table2_case(name, np.random.default_rng([seed, i]), d_scale)
        row = _table2_row(cell, quick, backend)
        rows.append(row)
        if progress is not None:
            progress(
                f"case {name}: d={cell.d} {row['new_status']} ({row['decided_by']}) "
                f"new {row['t_new']:.4g}s bare {row['bare_t']:.4g}s "
                f"simple {row['simple_t']:.4g}s in {row['case_seconds']:.1f}s"
            )
    return rows


def _planning_calls(
    A: NDArray[np.float64], sys: LinearSystem, backend: HighsBackend
) -> dict[str, Callable[[], Any]]:
    """The five measurements of one planning cell, as closures over that cell."""
    tol = DEFAULT_TOLERANCE
    return {
        "rank": lambda: rank_step(sys.stacked(), tol),
        "new": lambda: unboundedness_test(A, backend=backend),
        "ff": lambda: unboundedness_test(A, feasibility_first=True, backend=backend),
        "core": lambda: new_test(sys, tol, backend),
        "bare": lambda: bare_lp(sys, backend),
        "simple": lambda: unboundedness_test(A, method="simple", backend=backend),
    }


def _samples_for(k: int, samples: int | Mapping[int, int] | None, quick: bool) -> int:
    if samples is None:
        full = 200 if k <= 5 else 100 if k <= 10 else 40
        return max(10, full // 4) if quick else full
    if isinstance(samples, int):
        return samples
    return int(samples[k])


def _counts(values: Sequence[str]) -> str:
    return " ".join(f"{key}:{n}" for key, n in sorted(Counter(values).items()))


def _median_us(values: Sequence[float]) -> float:
    return 1e6 * statistics.median(values)


def run_planning(
    ks: Sequence[int] = (5, 10, 20),
    samples: int | Mapping[int, int] | None = None,
    seed: int = 0,
    rows_per_pair: int = 2,
    progress: Progress = None,
    quick: bool = False,
) -> list[Row]:
    """Time the tests on planning-size contact cells, bounded and unbounded variants.

    Every cell is timed once per method (methods interleaved cell by cell, one persistent HiGHS
    backend, a few untimed warm-up cells first); the figures are medians over the cells.

    Parameters
    ----------
    ks : sequence of int
        Numbers of moving parts (``d = 2 k``).
    samples : int, mapping of k to int, or None
        Cells per ``(k, variant)``; ``None``: 200 for k <= 5, 100 for k <= 10, 40 above
        (a quarter of that, at least 10, when ``quick``).
    seed : int
        Seed (cells of ``(k, variant)`` come from ``default_rng([seed, k, variant])``).
    rows_per_pair : int
        Contact rows per pair (:func:`~assemblyplan.bench.cells.planning_cell`).
    progress : callable or None
        Called with one line per finished ``(k, variant)``.
    quick : bool
        Fewer cells by default (see ``samples``).

    Returns
    -------
    list of dict
        Per ``(k, variant)``: ``d``, median ``rows``, medians in microseconds ``rank_us`` (rank
        step on the normalised rows), ``new_us`` (whole ``unboundedness_test``, homogeneous),
        ``new_ff_us`` (the same with ``feasibility_first=True``), ``core_us`` (the new test on
        the already normalised system, :func:`assemblyplan.lp.new.new_test`, as a planner calls
        it: no validation, no result object), ``bare_us`` (:func:`bare_lp`),
        ``simple_us``; ``new_over_bare``; counts of verdicts matching the construction
        (``new_ok``, ``new_ff_ok``, ``simple_ok``) and summaries of verdicts, deciding steps and
        bare-LP statuses.
    """
    backend = HighsBackend()
    _warm_up(backend)
    tol = DEFAULT_TOLERANCE
    out: list[Row] = []
    for k in ks:
        for v, bounded in enumerate((True, False)):
            t_group = time.perf_counter()
            n = _samples_for(k, samples, quick)
            rng = np.random.default_rng([seed, k, v])
            cells = [planning_cell(k, rng, rows_per_pair, bounded=bounded) for _ in range(n)]
            warm = [planning_cell(k, rng, rows_per_pair, bounded=bounded) for _ in range(3)]
            times: dict[str, list[float]] = {
                m: [] for m in ("rank", "new", "ff", "core", "bare", "simple")
            }
            verdicts: dict[str, list[str]] = {m: [] for m in ("new", "ff", "simple", "by", "bare")}
            prepared = [(c.A, normalise(c.A, None, None, None, tol)) for c in warm + cells]
            calls = [_planning_calls(A, sys, backend) for A, sys in prepared]
            got: dict[str, list[Any]] = {key: [] for key in times}
            # Each method in its own pass over all cells (steady state, as a planner calls it),
            # in two rounds of opposite order, so that no method always runs after another.
            for round_ in (list(times), list(reversed(times))):
                for key in round_:
                    for j, call in enumerate(calls):
                        t0 = time.perf_counter()
                        res = call[key]()
                        dt = time.perf_counter() - t0
                        if j >= len(warm):
                            times[key].append(dt)
                            if round_[0] == "rank":
                                got[key].append(res)
            for rn, rf, rs, raw in zip(
                got["new"], got["ff"], got["simple"], got["bare"], strict=True
            ):
                verdicts["new"].append(rn.status.value)
                verdicts["ff"].append(rf.status.value)
                verdicts["simple"].append(rs.status.value)
                verdicts["by"].append(rn.stats.decided_by)
                verdicts["bare"].append(raw.highs_status)
            expected = "bounded" if bounded else "unbounded"
            row: Row = {
                "k": k,
                "variant": expected,
                "d": 2 * k,
                "rows": int(statistics.median(c.n_in for c in cells)),
                "cells": n,
                "rank_us": _median_us(times["rank"]),
                "new_us": _median_us(times["new"]),
                "new_ff_us": _median_us(times["ff"]),
                "core_us": _median_us(times["core"]),
                "bare_us": _median_us(times["bare"]),
                "simple_us": _median_us(times["simple"]),
            }
            row["new_over_bare"] = row["new_us"] / row["bare_us"]
            row["core_over_bare"] = row["core_us"] / row["bare_us"]
            row["new_ok"] = sum(s == expected for s in verdicts["new"])
            row["new_ff_ok"] = sum(s == expected for s in verdicts["ff"])
            row["simple_ok"] = sum(s == expected for s in verdicts["simple"])
            row["new_verdicts"] = _counts(verdicts["new"])
            row["simple_verdicts"] = _counts(verdicts["simple"])
            row["decided_by"] = _counts(verdicts["by"])
            row["bare_status"] = _counts(verdicts["bare"])
            notes = NOTES_PLANNING.get(k) if bounded else None
            for key in ("rank_us", "new_us", "bare_us", "simple_us"):
                row[f"notes_{key}"] = None if notes is None else float(notes[key])
            row["group_seconds"] = time.perf_counter() - t_group
            out.append(row)
            if progress is not None:
                progress(
                    f"k={k} {expected}: {n} cells, new {row['new_us']:.0f}us "
                    f"bare {row['bare_us']:.0f}us in {row['group_seconds']:.1f}s"
                )
    return out


# ---------------------------------------------------------------------------- formatting


def _sec(x: float | None) -> str:
    """Seconds with three significant digits and no exponent; '-' for missing."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if x == 0:
        return "0"
    if x >= 100:
        return f"{x:.0f}"
    digits = min(6, max(0, 2 - math.floor(math.log10(abs(x)))))
    return f"{x:.{digits}f}"


def _num(x: float | int | None) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int) or float(x).is_integer():
        return f"{int(x)}"
    return f"{x:g}"


def _yes(x: bool | None) -> str:
    return "-" if x is None else "yes" if x else "no"


def _ratio(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def _table(groups: list[tuple[str, list[str]]], body: list[list[str]]) -> str:
    """Plain-text table: a line of group titles over their columns, then headers and rows."""
    heads = [h for _, cols in groups for h in cols]
    widths = [len(h) for h in heads]
    for line in body:
        widths = [max(w, len(c)) for w, c in zip(widths, line, strict=True)]
    sep = " | "
    top, i = [], 0
    for title, cols in groups:
        w = sum(widths[i : i + len(cols)]) + 2 * (len(cols) - 1)
        widths[i + len(cols) - 1] += max(0, len(title) - w)  # widen a group to fit its title
        top.append(title.ljust(w))
        i += len(cols)

    def join(cells: list[str]) -> str:
        parts, j = [], 0
        for _, cols in groups:
            chunk = cells[j : j + len(cols)]
            parts.append("  ".join(c.rjust(w) for c, w in zip(chunk, widths[j:], strict=False)))
            j += len(cols)
        return sep.join(parts).rstrip()

    rule = "-" * len(join(heads))
    return "\n".join([sep.join(top).rstrip(), join(heads), rule, *(join(b) for b in body)])


def format_table2(rows: Sequence[Mapping[str, Any]]) -> str:
    """Aligned plain-text table in the layout of the paper's Table 2, ours next to the paper's.

    Times in seconds. ``T`` is extrapolated (``2 d t / f``, marked ``*``) when the simple test
    was stopped by its budget; ``ok`` says whether the new test's verdict matches the
    construction.

    Parameters
    ----------
    rows : sequence of dict
        Output of :func:`run_table2`.

    Returns
    -------
    str
    """
    groups = [
        ("cell", ["#", "d", "n>=", "n=", "unb"]),
        ("simple", ["t", "f", "T"]),
        ("new: steps", ["t_h", "unb_h", "t_f", "unb_f"]),
        ("new: whole test", ["t_new", "decided_by", "ok"]),
        ("bare LP", ["t", "status"]),
        ("ratio", ["new/bare"]),
        ("paper (Ultra-60)", ["t", "f", "T", "t_h", "unb_h", "t_f", "unb_f"]),
    ]
    body = []
    for r in rows:
        big_t = _sec(r["simple_T"]) + ("*" if r["simple_T_extrapolated"] else "")
        body.append(
            [
                str(r["case"]),
                str(r["d"]),
                str(r["n_in"]),
                str(r["n_eq"]),
                _yes(r["expected"] == "unbounded"),
                _sec(r["simple_t"]),
                str(r["simple_f"]),
                big_t,
                _sec(r["t_h"]),
                _yes(r["unb_h"]),
                _sec(r["t_f"]),
                _yes(r["unb_f"]),
                _sec(r["t_new"]),
                str(r["decided_by"]),
                "yes" if r["new_ok"] else f"NO ({r['new_status']})",
                _sec(r["bare_t"]) if isinstance(r["bare_t"], float) else "-",
                str(r["bare_status"]),
                _ratio(r["new_over_bare"]),
                _num(r["paper_t"]),
                _num(r["paper_f"]),
                _num(r["paper_T"]),
                _num(r["paper_t_h"]),
                _yes(r["paper_unb_h"]),
                _num(r["paper_t_f"]),
                _yes(r["paper_unb_f"]),
            ]
        )
    return _table(groups, body)


def format_planning(rows: Sequence[Mapping[str, Any]]) -> str:
    """Aligned plain-text table of :func:`run_planning`: medians in microseconds.

    Parameters
    ----------
    rows : sequence of dict
        Output of :func:`run_planning`.

    Returns
    -------
    str
    """
    groups = [
        ("cell", ["k", "d", "rows", "variant", "cells"]),
        ("median microseconds", ["rank", "new", "new(ff)", "core", "bare LP", "simple"]),
        ("ratio", ["new/bare", "core/bare"]),
        ("verdict ok", ["new", "ff", "simple"]),
        ("new decided by", ["step"]),
        ("notes (prototype)", ["rank", "new", "bare", "simple"]),
    ]

    def us(x: float | None) -> str:
        return "-" if x is None else f"{x:.0f}"

    body = [
        [
            str(r["k"]),
            str(r["d"]),
            str(r["rows"]),
            str(r["variant"]),
            str(r["cells"]),
            us(r["rank_us"]),
            us(r["new_us"]),
            us(r["new_ff_us"]),
            us(r["core_us"]),
            us(r["bare_us"]),
            us(r["simple_us"]),
            _ratio(r["new_over_bare"]),
            _ratio(r["core_over_bare"]),
            f"{r['new_ok']}/{r['cells']}",
            f"{r['new_ff_ok']}/{r['cells']}",
            f"{r['simple_ok']}/{r['cells']}",
            str(r["decided_by"]),
            us(r["notes_rank_us"]),
            us(r["notes_new_us"]),
            us(r["notes_bare_us"]),
            us(r["notes_simple_us"]),
        ]
        for r in rows
    ]
    return _table(groups, body)


def _plain(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def to_json(rows: Sequence[Mapping[str, Any]], **meta: Any) -> str:
    """JSON text of benchmark rows (NaN and infinities become ``null``), with optional metadata.

    Parameters
    ----------
    rows : sequence of dict
        Output of :func:`run_table2` or :func:`run_planning`.
    **meta
        Extra top-level keys (e.g. ``quick=True``, ``wall_seconds=...``).

    Returns
    -------
    str
        ``{"rows": [...], **meta}``.

    Examples
    --------
    >>> import json
    >>> json.loads(to_json([{"case": "a", "t": float("nan")}], quick=True))
    {'rows': [{'case': 'a', 't': None}], 'quick': True}
    """
    return json.dumps(_plain({"rows": list(rows), **meta}), indent=2, allow_nan=False)
