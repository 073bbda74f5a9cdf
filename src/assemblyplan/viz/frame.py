"""What every picture shares, planar or 3D: the matplotlib check, figures, colours, limits,
arrow positions.

:mod:`assemblyplan.viz.draw` (planar scenes), :mod:`assemblyplan.viz.draw3d` (3D scenes) and
:mod:`assemblyplan.viz.animate` all build on this module, which imports none of them.
matplotlib is an optional dependency (extra ``viz``), imported inside the functions; only the
Agg canvas is used, so nothing here touches the global backend or rcParams.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import planar_part
>>> from assemblyplan.viz.shapes import outline
>>> o = {"A": outline(planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]))}
>>> scene_limits(o, [({"A": np.array([1.0, 0.0])}, [])], margin=0.5).tolist()  # A moved right
[[0.5, -0.5], [2.5, 1.5]]
>>> [(s.tolist(), v.tolist()) for s, v in arrow_starts(o, {}, [(["A"], np.array([0.0, 1.0]))])]
[([0.5, 0.5], [0.0, 1.0])]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.problem import Assembly

if TYPE_CHECKING:
    from assemblyplan.viz.shapes import Outline
    from assemblyplan.viz.solids import Solid

__all__ = [
    "DARK",
    "INSTALL_HINT",
    "arrow_starts",
    "check_dimension",
    "new_figure",
    "part_colours",
    "require_matplotlib",
    "scene_limits",
]

FloatArray = NDArray[np.float64]

INSTALL_HINT = "install the viz extra: pip install 'assemblyplan[viz]'"
DARK = "0.12"
"""Grey level of the arrows and of the base's edges."""


def require_matplotlib() -> None:
    """Raise :class:`ImportError` with the install hint when matplotlib is missing."""
    try:
        import matplotlib  # noqa: F401
    except ImportError as exc:
        raise ImportError(INSTALL_HINT) from exc


def check_dimension(assembly: Assembly) -> None:
    """Raise :class:`InputError` unless ``assembly`` is 2D or 3D (the pictures that exist)."""
    if assembly.dimension not in (2, 3):
        raise InputError(
            f"pictures are made of 2D and 3D assemblies; {assembly.name!r} is {assembly.dimension}D"
        )


def new_figure(width: float, height: float, dpi: float) -> Any:
    """A matplotlib ``Figure`` on its own Agg canvas (no pyplot, no global state)."""
    require_matplotlib()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def part_colours(n: int) -> list[tuple[float, float, float, float]]:
    """``n`` RGBA colours from the ``tab20`` cycle, its ten dark shades before the light ones.

    Examples
    --------
    >>> cs = part_colours(21)
    >>> len(set(cs[:20])), cs[0] == cs[20]
    (20, True)
    """
    require_matplotlib()
    from matplotlib import colormaps

    cmap = colormaps["tab20"]
    order = [*range(0, 20, 2), *range(1, 20, 2)]
    return [tuple(float(c) for c in cmap(order[i % 20])) for i in range(n)]  # type: ignore[misc]


def scene_limits(
    outlines: Mapping[str, Outline | Solid],
    poses: Sequence[tuple[Mapping[str, FloatArray], Sequence[tuple[FloatArray, FloatArray]]]],
    margin: float = 0.06,
) -> FloatArray:
    """``(2, D)`` box holding every part at every pose and every arrow, with a margin.

    ``outlines`` are the parts' planar outlines or 3D solids (only their ``bounds`` are
    read); ``poses`` lists ``(offsets, [(arrow start, arrow vector), ...])``; the margin is a
    fraction of the box's largest side.
    """
    lows, highs = [], []
    for offsets, arrows in poses:
        for name, o in outlines.items():
            off = np.asarray(offsets.get(name, np.zeros(o.bounds.shape[1])), dtype=np.float64)
            lows.append(o.bounds[0] + off)
            highs.append(o.bounds[1] + off)
        for origin, vec in arrows:
            lows.extend([origin, origin + vec])
            highs.extend([origin, origin + vec])
    lo, hi = np.min(lows, axis=0), np.max(highs, axis=0)
    pad = margin * float(max(hi - lo)) or 1.0
    return np.array([lo - pad, hi + pad])


def arrow_starts(
    outlines: Mapping[str, Outline | Solid],
    offsets: Mapping[str, FloatArray],
    arrows: Sequence[tuple[Sequence[str], FloatArray]],
) -> list[tuple[FloatArray, FloatArray]]:
    """``(start, vector)`` of every arrow drawn for ``arrows`` (group, vector).

    A group's vector is drawn once for each of its parts, from the part's label point (the
    centroid of a group can lie outside all of its parts); ``outlines`` are planar outlines or
    3D solids.
    """
    out = []
    for group, vec in arrows:
        for name in group:
            point = outlines[name].label_point
            off = np.asarray(offsets.get(name, np.zeros_like(point)), dtype=np.float64)
            out.append((point + off, vec))
    return out
