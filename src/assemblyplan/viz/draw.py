"""Drawing an assembly with matplotlib: coloured parts with holes, the base, labels, arrows.

This module draws planar assemblies; 3D assemblies are drawn by
:mod:`assemblyplan.viz.draw3d`, what both kinds of picture share (colours, limits, arrow
positions) is in :mod:`assemblyplan.viz.frame`, and :func:`draw_assembly` picks by the
assembly's dimension. Each planar part is one
``PathPatch`` (its polygons and their holes in one compound path), coloured from the
``tab20`` cycle (dark shades first, so neighbours in the input differ strongly), with its name
at its label point; labels that would overlap are moved apart (the base's first, then those of
the parts not faded: :func:`assemblyplan.viz.frame.spread_labels`). The base (the part held
fixed) is drawn with a dark hatch and labelled ``"<name> (base)"``. A :class:`Scene` keeps the
artists so that an animation moves them by changing their transforms instead of redrawing the
figure from scratch; dashed lines trace the motion of parts over several steps (``trails``).

matplotlib is an optional dependency (extra ``viz``); it is imported inside the functions and
only the Agg canvas is used, so nothing here touches the global backend or rcParams.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.viz import draw_assembly
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> ax = draw_assembly(asm, offsets={"B": (0.5, 0.0)})
>>> [t.get_text() for t in ax.texts]
['A (base)', 'B']
>>> bool(ax.get_xlim()[1] > 2.5)
True
>>> from assemblyplan.problem import Assembly
>>> draw_assembly(Assembly("line", 1, asm.parts, "A"))
Traceback (most recent call last):
...
assemblyplan.errors.InputError: pictures are made of 2D and 3D assemblies; 'line' is 1D
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance
from assemblyplan.viz.draw3d import VIEW, Scene3D, check_view, content_points, fit_limits
from assemblyplan.viz.frame import (
    DARK,
    INSTALL_HINT,
    arrow_starts,
    check_dimension,
    new_figure,
    part_colours,
    place_labels,
    require_matplotlib,
    scene_limits,
)
from assemblyplan.viz.shapes import Outline, outline
from assemblyplan.viz.solids import MAX_TRIANGLES

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "INSTALL_HINT",
    "Scene",
    "arrow_starts",
    "check_dimension",
    "draw_assembly",
    "new_figure",
    "part_colours",
]

FloatArray = NDArray[np.float64]

FADED_ALPHA = 0.22
BASE_HATCH = "///"


def check_planar(assembly: Assembly) -> None:
    """Raise :class:`InputError` unless ``assembly`` is planar (for the planar :class:`Scene`)."""
    if assembly.dimension != 2:
        raise InputError(
            f"{assembly.name!r} is {assembly.dimension}D; a planar Scene draws 2D assemblies"
        )


def _path(outline_: Outline) -> Any:
    from matplotlib.path import Path

    verts: list[FloatArray] = []
    codes: list[Any] = []
    for exterior, holes in outline_.rings:
        for ring in (exterior, *holes):
            verts.append(np.vstack([ring, ring[:1]]))
            codes.extend([Path.MOVETO, *[Path.LINETO] * (len(ring) - 1), Path.CLOSEPOLY])
    return Path(np.vstack(verts), codes)


class Scene:
    """The artists of one planar assembly on one Axes, moved by :meth:`update`.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    assembly : Assembly
        A planar assembly.
    fontsize : float
        Size of the part labels in points.
    outlines : mapping of str to Outline or None
        The parts' outlines when already computed (:func:`assemblyplan.viz.shapes.outline`).
    tol : Tolerance
        For the outlines computed here (``tol.label``: precision of the label points).
    """

    def __init__(
        self,
        ax: Axes,
        assembly: Assembly,
        fontsize: float = 7.0,
        outlines: Mapping[str, Outline] | None = None,
        tol: Tolerance = DEFAULT_TOLERANCE,
    ) -> None:
        from matplotlib.patches import PathPatch

        check_planar(assembly)
        self.ax = ax
        self.assembly = assembly
        self.outlines = (
            dict(outlines) if outlines else {p.name: outline(p, tol) for p in assembly.parts}
        )
        self.patches: dict[str, Any] = {}
        self.labels: dict[str, Any] = {}
        self._arrows: list[Any] = []
        self._trails: list[Any] = []
        self._moved: dict[str, FloatArray] = {}
        self._faded: frozenset[str] = frozenset()
        self._leaders: list[Any] = []
        self._limited = False
        colours = part_colours(len(assembly.parts))
        for colour, part in zip(colours, assembly.parts, strict=True):
            o = self.outlines[part.name]
            base = part.name == assembly.base
            patch = PathPatch(
                _path(o),
                facecolor=colour,
                edgecolor=DARK if base else "0.25",
                linewidth=1.3 if base else 0.8,
                hatch=BASE_HATCH if base else None,
                zorder=3 if base else 2,
            )
            ax.add_patch(patch)
            self.patches[part.name] = patch
            text = ax.text(
                float(o.label_point[0]),
                float(o.label_point[1]),
                f"{part.name} (base)" if base else part.name,
                ha="center",
                va="center",
                fontsize=fontsize,
                zorder=6,
                bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.75},
            )
            self.labels[part.name] = text
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])

    def set_limits(self, limits: FloatArray) -> None:
        """Fix the view to the ``(2, 2)`` box ``limits`` (and keep the labels apart in it)."""
        self.ax.set_xlim(limits[0, 0], limits[1, 0])
        self.ax.set_ylim(limits[0, 1], limits[1, 1])
        self._limited = True
        self.label_boxes()

    def label_boxes(self) -> dict[str, FloatArray]:
        """Move overlapping labels apart; each label's box in pixels (``x0, y0, x1, y1``).

        The base's label is placed first, then those of the parts not faded, then the faded
        ones, each in the assembly's order (:func:`assemblyplan.viz.frame.spread_labels`).
        """
        base = self.assembly.base
        names = sorted(self.labels, key=lambda n: (n != base, n in self._faded))
        self.ax.apply_aspect()  # the Axes' final box, as drawn
        points = self.ax.transData.transform(
            [self.outlines[n].label_point + self._moved.get(n, 0.0) for n in names]
        )
        texts = [self.labels[n] for n in names]
        boxes = place_labels(texts, points, self.ax.transData, self.ax, self._leaders)
        return dict(zip(names, boxes, strict=True))

    def arrow_starts(
        self, offsets: Mapping[str, FloatArray], arrows: Sequence[tuple[Sequence[str], FloatArray]]
    ) -> list[tuple[FloatArray, FloatArray]]:
        """``(start, vector)`` of the arrows drawn (see :func:`arrow_starts`)."""
        return arrow_starts(self.outlines, offsets, arrows)

    def update(
        self,
        offsets: Mapping[str, Any] | None = None,
        faded: Collection[str] = (),
        arrows: Sequence[tuple[Sequence[str], FloatArray]] = (),
        trails: Sequence[tuple[str, FloatArray]] = (),
    ) -> None:
        """Move every part to its offset, fade ``faded``, draw ``arrows`` (group, vector) and
        ``trails`` (part, ``(k, 2)`` offsets it passes through)."""
        from matplotlib.lines import Line2D
        from matplotlib.patches import FancyArrowPatch
        from matplotlib.transforms import Affine2D

        offsets = offsets or {}
        moved = {n: np.asarray(offsets.get(n, (0.0, 0.0)), dtype=np.float64) for n in self.outlines}
        self._moved, self._faded = moved, frozenset(faded)
        for name, patch in self.patches.items():
            off = moved[name]
            patch.set_transform(Affine2D().translate(off[0], off[1]) + self.ax.transData)
            alpha = FADED_ALPHA if name in faded else 1.0
            patch.set_alpha(alpha)
            text = self.labels[name]
            text.set_position(self.outlines[name].label_point + off)
            text.set_alpha(0.4 if name in faded else 1.0)
        for artist in self._arrows:
            artist.remove()
        self._arrows = []
        for start, vec in self.arrow_starts(moved, arrows):
            arrow = FancyArrowPatch(
                tuple(start),
                tuple(start + vec),
                arrowstyle="-|>",
                mutation_scale=12,
                linewidth=1.8,
                color=DARK,
                zorder=5,
                shrinkA=0,
                shrinkB=0,
            )
            self.ax.add_patch(arrow)
            self._arrows.append(arrow)
        for line in self._trails:
            line.remove()
        self._trails = []
        for name, track in trails:
            xy = self.outlines[name].label_point + np.asarray(track, dtype=np.float64)
            line = Line2D(*xy.T, color=DARK, linewidth=1.0, linestyle="--", marker=".", zorder=5)
            self.ax.add_line(line)
            self._trails.append(line)
        if self._limited:
            self.label_boxes()


def draw_assembly(
    assembly: Assembly,
    ax: Axes | None = None,
    offsets: Mapping[str, Sequence[float]] | None = None,
    *,
    faded: Collection[str] = (),
    view: tuple[float, float] | None = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
    max_triangles: int | None = MAX_TRIANGLES,
) -> Axes:
    """Draw one snapshot of a planar or 3D assembly.

    Parameters
    ----------
    assembly : Assembly
        A 2D or 3D assembly.
    ax : matplotlib.axes.Axes or None
        Where to draw (for a 3D assembly an Axes made with ``projection="3d"``); a new figure
        on an Agg canvas when ``None`` (save it with ``ax.figure.savefig(path)``).
    offsets : mapping of str to (D,) sequence or None
        Each part's offset from its input placement (missing parts stay at 0).
    faded : collection of str
        Parts drawn faded.
    view : (float, float) or None
        Elevation and azimuth of the camera in degrees (used in 3D, checked always); ``None``
        is :data:`assemblyplan.viz.draw3d.VIEW`.
    tol : Tolerance
        Pictures' thresholds: ``tol.render`` (coplanar faces of 3D parts drawn as one),
        ``tol.label`` (precision of planar label points).
    max_triangles : int or None
        3D: the budget of the drawing, beyond which large mesh parts are drawn simplified
        (:func:`assemblyplan.viz.solids.solids`); ``None`` for no limit.

    Returns
    -------
    matplotlib.axes.Axes
        With fixed limits around the drawn parts, equal aspect and no ticks (in 3D the
        limits have the parts' ranges, centred on the drawing as the camera sees it; see
        :func:`assemblyplan.viz.draw3d.fit_limits`).

    Raises
    ------
    InputError
        For an assembly neither 2D nor 3D, offsets naming unknown parts or of the wrong
        length, a bad ``view``, or a 3D assembly with a planar ``ax``.
    ImportError
        When matplotlib is not installed.
    """
    check_dimension(assembly)
    require_matplotlib()
    unknown = sorted(set(offsets or {}) - set(assembly.names))
    if unknown:
        raise InputError(f"offsets name parts the assembly does not have: {unknown}")
    moved = {n: np.asarray(v, dtype=np.float64) for n, v in (offsets or {}).items()}
    wrong = sorted(n for n, v in moved.items() if v.shape != (assembly.dimension,))
    if wrong:
        raise InputError(f"offsets of {wrong} must have {assembly.dimension} numbers each")
    camera = check_view(VIEW if view is None else view)
    if assembly.dimension == 3:
        if ax is None:
            ax = new_figure(5.0, 4.0, 100).add_subplot(projection="3d")
            assert ax is not None
        scene3d = Scene3D(ax, assembly, view=camera, tol=tol, max_triangles=max_triangles)
        content = content_points(scene3d.solids, [(moved, [])])
        scene3d.set_limits(fit_limits(content, camera), content)
        scene3d.update(moved, faded)
    else:
        if ax is None:
            ax = new_figure(5.0, 4.0, 100).add_subplot()
            assert ax is not None
        scene = Scene(ax, assembly, tol=tol)
        scene.set_limits(scene_limits(scene.outlines, [(moved, [])]))
        scene.update(moved, faded)
    ax.set_title(assembly.name)
    return ax
