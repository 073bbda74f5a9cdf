"""Benchmarks of the unboundedness tests: the paper's Table 2 (§5.1) and planning-size cells.

:mod:`assemblyplan.bench.cells` generates random cells with known verdicts;
:mod:`assemblyplan.bench.unbounded` times the tests on them and formats the tables behind
``assemblyplan bench unbounded``. Names are imported lazily, so that importing this package does
not load numpy (the command line sets ``OPENBLAS_NUM_THREADS`` first).

Examples
--------
>>> import numpy as np
>>> from assemblyplan.bench import table2_case
>>> table2_case("a", np.random.default_rng(0)).A_eq.shape
(39, 40)
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_LAZY = {
    "Cell": "assemblyplan.bench.cells",
    "TABLE2_CASES": "assemblyplan.bench.cells",
    "planning_cell": "assemblyplan.bench.cells",
    "table2_case": "assemblyplan.bench.cells",
    "wendel_probability": "assemblyplan.bench.cells",
    "NOTES_PLANNING": "assemblyplan.bench.unbounded",
    "PAPER_TABLE2": "assemblyplan.bench.unbounded",
    "bare_lp": "assemblyplan.bench.unbounded",
    "format_planning": "assemblyplan.bench.unbounded",
    "format_table2": "assemblyplan.bench.unbounded",
    "run_planning": "assemblyplan.bench.unbounded",
    "run_table2": "assemblyplan.bench.unbounded",
    "to_json": "assemblyplan.bench.unbounded",
}

__all__ = [
    "NOTES_PLANNING",
    "PAPER_TABLE2",
    "TABLE2_CASES",
    "Cell",
    "bare_lp",
    "format_planning",
    "format_table2",
    "planning_cell",
    "run_planning",
    "run_table2",
    "table2_case",
    "to_json",
    "wendel_probability",
]

if TYPE_CHECKING:
    from assemblyplan.bench.cells import (
        TABLE2_CASES,
        Cell,
        planning_cell,
        table2_case,
        wendel_probability,
    )
    from assemblyplan.bench.unbounded import (
        NOTES_PLANNING,
        PAPER_TABLE2,
        bare_lp,
        format_planning,
        format_table2,
        run_planning,
        run_table2,
        to_json,
    )


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'assemblyplan.bench' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
