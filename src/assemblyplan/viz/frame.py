"""What every picture shares, planar or 3D: the matplotlib check, figures, colours, limits,
arrow positions, and labels kept apart.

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
>>> two = np.array([[10.0, 6.0], [10.0, 6.0]])  # labels 10 x 6 pixels, 4 apart: one moves up
>>> spread_labels(np.array([[0.0, 0.0], [4.0, 0.0]]), two).tolist()
[[0.0, 0.0], [0.0, 10.0]]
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
    "place_labels",
    "require_matplotlib",
    "scene_limits",
    "spread_labels",
]

FloatArray = NDArray[np.float64]

INSTALL_HINT = "install the viz extra: pip install 'assemblyplan[viz]'"
DARK = "0.12"
"""Grey level of the arrows and of the base's edges."""

LABEL_PAD = 2.0
"""Pixels kept free around a label (its white box) when labels are kept apart."""

LABEL_TRIES = tuple(
    sorted(
        ((x, y) for x in range(-2, 3) for y in range(-4, 5)),
        key=lambda step: (4 * step[0] ** 2 + step[1] ** 2, step[0] != 0, -step[1]),
    )
)
"""Where a label may go, in label widths and heights from its point: up to 2 widths and 4
heights away, nearest first (a width counting as 2 heights; ties: above first)."""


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


def spread_labels(
    points: FloatArray, sizes: FloatArray, area: Sequence[float] | None = None
) -> FloatArray:
    """Shifts that keep labels apart: each label, in order, goes to the first place of
    :data:`LABEL_TRIES` (steps of its width and height, plus :data:`LABEL_PAD`) where it
    overlaps no label placed before it and stays inside ``area``; where there is none, it stays
    at its point.

    Parameters
    ----------
    points : (n, 2) float array
        Where each label is centred, in pixels.
    sizes : (n, 2) float array
        Width and height of each label in pixels.
    area : (x0, y0, x1, y1) or None
        The region the labels must stay in (``None``: anywhere).

    Returns
    -------
    (n, 2) float array
        Each label's shift in pixels.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    dims = np.asarray(sizes, dtype=np.float64).reshape(-1, 2) + 2 * LABEL_PAD
    shifts = np.zeros_like(pts)
    placed: list[tuple[FloatArray, FloatArray]] = []
    tries = np.array(LABEL_TRIES, dtype=np.float64)
    for i in range(len(pts)):
        half = dims[i] / 2
        for step in tries:
            centre = pts[i] + step * dims[i]
            lo, hi = centre - half, centre + half
            if area is not None and (
                lo[0] < area[0] or lo[1] < area[1] or hi[0] > area[2] or hi[1] > area[3]
            ):
                continue
            if all(np.any(lo >= q_hi) or np.any(hi <= q_lo) for q_lo, q_hi in placed):
                shifts[i] = step * dims[i]
                break
        placed.append((pts[i] + shifts[i] - half, pts[i] + shifts[i] + half))
    return shifts


def place_labels(
    texts: Sequence[Any],
    points: FloatArray,
    transform: Any,
    ax: Any,
    leaders: list[Any],
    area: Sequence[float] | None = None,
) -> FloatArray:
    """Shift matplotlib ``texts`` (in order of priority) apart by :func:`spread_labels`.

    ``points`` are their anchors in pixels, ``transform`` the transform of their positions
    (the Axes' data transform); each text's transform becomes ``transform`` offset by its
    shift, and a thin line leads from the anchor of each shifted label to it (the lines of
    ``leaders`` are removed, the new ones put in it). Labels stay in ``area`` (pixels ``x0, y0,
    x1, y1``; ``None``: the part of the Axes inside the figure). Returns the label boxes,
    ``(n, 4)`` pixels ``x0, y0, x1, y1``.
    """
    from matplotlib.lines import Line2D
    from matplotlib.transforms import IdentityTransform, offset_copy

    renderer = ax.figure.canvas.get_renderer()
    sizes = np.array([t.get_window_extent(renderer).size for t in texts]).reshape(-1, 2)
    if area is None:  # within the Axes and the figure
        box, page = ax.bbox.extents, ax.figure.bbox.extents
        area = (
            max(box[0], page[0]),
            max(box[1], page[1]),
            min(box[2], page[2]),
            min(box[3], page[3]),
        )
    shifts = spread_labels(points, sizes, area)
    for text, (dx, dy) in zip(texts, shifts, strict=True):
        text.set_transform(offset_copy(transform, x=float(dx), y=float(dy), units="dots"))
    anchors = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    centres = anchors + shifts
    boxes = np.hstack([centres - sizes / 2, centres + sizes / 2])
    for line in leaders:
        line.remove()
    leaders.clear()
    for anchor, box, shift, text in zip(anchors, boxes, shifts, texts, strict=True):
        if not np.any(shift):
            continue
        end = np.clip(anchor, box[:2], box[2:])  # the nearest point of the label's box
        line = Line2D(
            [anchor[0], end[0]], [anchor[1], end[1]], transform=IdentityTransform(),
            color="0.3", linewidth=0.6, alpha=text.get_alpha(), zorder=5.5,
        )  # fmt: skip
        line.set_clip_on(False)
        ax.add_artist(line)
        leaders.append(line)
    return boxes
