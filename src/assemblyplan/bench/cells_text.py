"""Table cells of the benchmark commands: a number in its format, or ``-`` when missing.

Examples
--------
>>> from assemblyplan.bench.cells_text import cell
>>> cell(0.12345, ".3f"), cell(None, ".3f"), cell(7)
('0.123', '-', '7')
"""

from __future__ import annotations

from typing import Any

__all__ = ["cell"]


def cell(x: Any, fmt: str = "") -> str:
    """``x`` formatted with ``fmt``, or ``"-"`` for ``None`` (a figure not measured)."""
    return "-" if x is None else format(x, fmt)
