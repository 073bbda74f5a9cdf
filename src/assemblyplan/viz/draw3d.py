"""Drawing a 3D assembly with mplot3d: see-through coloured parts, the base, labels, arrows.

Every part is drawn as its boundary faces (:func:`assemblyplan.viz.solids.solids`: those of
its convex pieces, or of its own triangle surface for a mesh part, large meshes simplified to
keep the drawing within a budget of triangles): planar polygons, semi-transparent with dark
edges (fainter on narrow faces, :data:`FINE`), so that parts inside a shell stay visible
(:data:`FACE_ALPHA` for the faces turned towards the camera, the lower :data:`BACK_ALPHA` for
those seen through them). All faces of
the assembly are one ``Poly3DCollection``, so mplot3d's painter's algorithm orders them face by
face across parts (separate collections would be ordered part by part, which goes wrong for a
part inside another). Colours come from the same ``tab20`` cycle as the planar pictures, shaded
by a fixed light so that the sides of a box differ; the base (the part held fixed) is a darker
shade of its colour with near-black edges and labelled ``"<name> (base)"``. Labels are written
at the parts' label points on top of the faces, arrows (``Axes3D.quiver``) above the faces and
below the labels; labels that would overlap on the screen are moved apart
(:func:`assemblyplan.viz.frame.spread_labels`), and dashed lines trace the motion of parts over
several steps (``trails``). The camera is orthographic at a fixed elevation and azimuth
(:data:`VIEW`), with equal scale on the three axes (``set_box_aspect`` from the limits), and the
drawing zoomed to fill its Axes (:meth:`Scene3D.set_limits`, :func:`fit_limits`). Instead of
mplot3d's axes, a small triad in a corner of the drawing (the emptiest) shows the directions of
x, y and z as the camera sees them (:data:`TRIAD`).

matplotlib is an optional dependency (extra ``viz``), imported inside the functions; only the
Agg canvas is used.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import Part, make_assembly
>>> from assemblyplan.viz import draw_assembly
>>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> asm = make_assembly("cubes", 3, [Part("A", 3, (cube,)), Part("B", 3, (cube + [1, 0, 0],))])
>>> ax = draw_assembly(asm, offsets={"B": (0.5, 0.0, 0.0)})
>>> ax.name, [t.get_text() for t in ax.texts]
('3d', ['A (base)', 'B', 'x', 'y', 'z'])
>>> ax.figure.canvas.draw()  # mplot3d projects the faces when drawing
>>> len(ax.collections[0].get_paths())  # six quadrilaterals per cube
12
>>> bool(ax.get_xlim()[1] > 2.5), ax.elev, ax.azim
(True, 25.0, -60.0)
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance
from assemblyplan.viz.frame import DARK, arrow_starts, part_colours, place_labels
from assemblyplan.viz.solids import MAX_TRIANGLES, Solid
from assemblyplan.viz.solids import solids as solids_of

__all__ = [
    "BACK_ALPHA",
    "FACE_ALPHA",
    "FINE",
    "VIEW",
    "Scene3D",
    "add_axes3d",
    "check_view",
    "content_points",
    "face_widths",
    "fit_limits",
    "picture_plane",
    "projected_aspect",
    "screen_axes",
]

FloatArray = NDArray[np.float64]

VIEW = (25.0, -60.0)
"""Default camera: elevation and azimuth in degrees (matplotlib's ``view_init``)."""

FACE_ALPHA = 0.55
"""Opacity of the faces turned towards the camera (edges are opaque)."""

BACK_ALPHA = 0.15
"""Opacity of the faces turned away from the camera (seen through the part's front faces)."""

FADED_FACE_ALPHA = 0.08
FADED_EDGE_ALPHA = 0.25
BASE_SHADE = 0.78
"""The base's colour is its palette colour times this (darker), its edges near black."""

BASE_EDGE = (0.0, 0.0, 0.0)
EDGE = (0.2, 0.2, 0.2)
LIGHT = np.array([-0.2, -0.5, 0.85]) / math.sqrt(1.0125)
"""Direction towards the light that shades the faces: brightness ``0.7 + 0.3 cos``."""

TRIAD = 0.1
"""Length of the axis triad's arms, as a fraction of the longer side of the drawing."""

TRIAD_LEAST = 12.0
"""The shortest the triad's arms are, in pixels."""

LETTER = 1.35
"""Where the triad's letters are: this many arm lengths from its origin."""

FILL = 0.92
"""Fraction of its square Axes that the drawing fills (in its longer direction)."""

FINE = 0.008
"""Faces narrower than this fraction of the assembly's size (its bounding-box diagonal; a
face's width is twice its area over its perimeter) have fainter edges: of opacity
``(2 * width / (FINE * size) - 1) ** 2``, none below half of it. A finely divided surface (a
mesh part's triangles) is then seen by its shading, not as a net of dark lines, while the edges
of larger faces stay as they were."""


def face_widths(faces: Sequence[tuple[FloatArray, ...]], normals: FloatArray) -> FloatArray:
    """``(f,)``: the width of every face, twice its area over its perimeter (holes counted in
    both), 0 for a face of no area.

    Examples
    --------
    >>> square = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]], dtype=float)
    >>> sliver = np.array([[0, 0, 0], [10, 0, 0], [10, 0.1, 0], [0, 0.1, 0]])
    >>> face_widths([(square,), (sliver,)], np.array([[0, 0, 1.0]] * 2)).round(4).tolist()
    [1.0, 0.099]
    >>> face_widths([], np.zeros((0, 3))).tolist()
    []
    """
    rings = [r for f in faces for r in f]
    if not rings:
        return np.zeros(0)
    owner = np.repeat(np.arange(len(faces)), [len(f) for f in faces])
    sizes = np.array([len(r) for r in rings])
    first = np.r_[0, np.cumsum(sizes)[:-1]]
    points = np.concatenate(rings)
    start = np.repeat(first, sizes)
    after = points[start + (np.arange(len(points)) - start + 1) % np.repeat(sizes, sizes)]
    cross = np.add.reduceat(np.cross(points, after), first, axis=0)
    area = np.einsum("ij,ij->i", cross, np.asarray(normals)[owner]) / 2
    length = np.add.reduceat(np.linalg.norm(after - points, axis=1), first)
    area = np.bincount(owner, area, len(faces))
    perimeter = np.bincount(owner, length, len(faces))
    width = np.zeros(len(faces))
    np.divide(2 * np.maximum(area, 0.0), perimeter, out=width, where=perimeter > 0)
    return width


def check_view(view: Any) -> tuple[float, float]:
    """``view`` as ``(elevation, azimuth)`` floats, or :class:`InputError`.

    Examples
    --------
    >>> check_view((30, -45))
    (30.0, -45.0)
    >>> check_view((30,))
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: view must be (elevation, azimuth) in degrees; got (30,)
    """
    try:
        elev, azim = (float(v) for v in view)
    except (TypeError, ValueError):
        elev = azim = math.nan
    if not (math.isfinite(elev) and math.isfinite(azim)) or isinstance(view, str):
        raise InputError(f"view must be (elevation, azimuth) in degrees; got {view!r}")
    return elev, azim


def _screen(view: tuple[float, float]) -> FloatArray:
    """Rows: the screen's right and up directions and the direction towards the camera."""
    elev, azim = np.radians(view)
    return np.array(
        [
            [-np.sin(azim), np.cos(azim), 0.0],
            [-np.sin(elev) * np.cos(azim), -np.sin(elev) * np.sin(azim), np.cos(elev)],
            [np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev)],
        ]
    )


def picture_plane(view: tuple[float, float]) -> tuple[int, int]:
    """The two axes of the coordinate plane the camera looks at most directly.

    Removed parts are laid out in it (:func:`assemblyplan.viz.layout.layout`), so that on the
    screen they stand beside the assembly rather than in front of it or behind it.

    Examples
    --------
    >>> picture_plane(VIEW), picture_plane((90.0, 0.0)), picture_plane((0.0, 0.0))
    ((0, 2), (0, 1), (1, 2))
    """
    depth = int(np.argmax(np.abs(_screen(view)[2])))
    first, second = (a for a in range(3) if a != depth)
    return first, second


def screen_axes(view: tuple[float, float]) -> FloatArray:
    """``(2, 3)``: the world directions of the screen's right and up as seen from ``view``.

    Examples
    --------
    >>> (screen_axes((0.0, -90.0)).round(6) + 0.0).tolist()  # from the front: x right, z up
    [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    out: FloatArray = _screen(view)[:2]
    return out


def projected_aspect(points: FloatArray, view: tuple[float, float]) -> float:
    """Height over width of the ``(n, 3)`` ``points`` seen orthographically from ``view``.

    Examples
    --------
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    >>> round(projected_aspect(cube, (90.0, -90.0)), 6)  # from above: a square
    1.0
    >>> round(projected_aspect(cube * [1, 1, 2], (0.0, -90.0)), 6)  # from the front
    2.0
    """
    right, up, _ = _screen(view) @ np.asarray(points, dtype=np.float64).T
    width = float(np.ptp(right))
    return float(np.ptp(up)) / width if width > 0 else 1.0


def content_points(
    solids: Mapping[str, Solid],
    poses: Sequence[tuple[Mapping[str, FloatArray], Sequence[tuple[FloatArray, FloatArray]]]],
) -> FloatArray:
    """``(n, 3)`` points a picture must show: every part's vertices at every pose, every arrow.

    ``poses`` lists ``(offsets, [(arrow start, arrow vector), ...])`` as for
    :func:`~assemblyplan.viz.frame.scene_limits`.
    """
    corners = {n: np.vstack([np.vstack(f) for f in s.faces]) for n, s in solids.items()}
    points = []
    for offsets, arrows in poses:
        for name, verts in corners.items():
            points.append(verts + np.asarray(offsets.get(name, np.zeros(3)), dtype=np.float64))
        for start, vec in arrows:
            points.append(np.array([start, start + vec]))
    return np.vstack(points)


def fit_limits(points: FloatArray, view: tuple[float, float], margin: float = 0.06) -> FloatArray:
    """``(2, 3)`` axis limits for a drawing of ``points`` seen from ``view``.

    The limits have the points' ranges plus ``margin`` times the largest range on each side
    (so equal scale keeps the drawing's proportions), centred where the middle of the points
    as seen on the screen is (mplot3d centres the limits' box in its Axes). The box therefore
    need not contain the points (the axes are hidden, and nothing is clipped to them).

    Examples
    --------
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    >>> (fit_limits(cube, VIEW, margin=0.0).round(6) + 0.0).tolist()
    [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]
    """
    pts = np.asarray(points, dtype=np.float64)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    largest = float(max(hi - lo))
    half = (hi - lo) / 2 + (margin * largest if largest > 0 else 0.5)
    screen = _screen(view)
    seen = pts @ screen.T
    middle = ((seen.min(axis=0) + seen.max(axis=0)) / 2) @ screen
    return np.array([middle - half, middle + half])


def add_axes3d(fig: Any, region: tuple[float, float, float, float]) -> Any:
    """A 3D Axes whose drawing fills ``region`` (left, bottom, width, height in inches).

    mplot3d draws in a square box; the box is centred on ``region`` with the region's longer
    side, so that a drawing of the region's aspect (:meth:`Scene3D.set_limits` fills the box in
    the drawing's longer direction) fills it. The background is transparent, so boxes of
    neighbouring regions may overlap.
    """
    fig_w, fig_h = fig.get_size_inches()
    left, bottom, width, height = region
    side = max(width, height)
    rect = (
        (left + (width - side) / 2) / fig_w,
        (bottom + (height - side) / 2) / fig_h,
        side / fig_w,
        side / fig_h,
    )
    ax = fig.add_axes(rect, projection="3d")
    ax.patch.set_visible(False)
    return ax


def _projected(ax: Any, points: FloatArray) -> FloatArray:
    """``(n, 2)``: the ``(n, 3)`` ``points`` in the 2D data coordinates of a 3D Axes."""
    from mpl_toolkits.mplot3d import proj3d  # type: ignore[import-untyped]

    xs, ys, _ = proj3d.proj_transform(*np.asarray(points, dtype=np.float64).T, ax.get_proj())
    return np.column_stack([xs, ys])


def _codes(face: tuple[FloatArray, ...]) -> tuple[FloatArray, NDArray[np.uint8]]:
    """A face's rings as one vertex array (each ring closed) and its path codes."""
    from matplotlib.path import Path

    verts, codes = [], []
    for ring in face:
        verts.append(np.vstack([ring, ring[:1]]))
        codes.extend([Path.MOVETO, *[Path.LINETO] * (len(ring) - 1), Path.CLOSEPOLY])
    return np.vstack(verts), np.array(codes, dtype=np.uint8)


class Scene3D:
    """The artists of one 3D assembly on one 3D Axes, moved by :meth:`update`.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        An Axes made with ``projection="3d"``.
    assembly : Assembly
        A 3D assembly.
    fontsize : float
        Size of the part labels in points.
    solids : mapping of str to Solid or None
        The parts' faces when already computed (:func:`assemblyplan.viz.solids.solid`).
    view : (float, float)
        Elevation and azimuth of the camera in degrees.
    tol : Tolerance
        For the solids computed here (``tol.render``: coplanar faces drawn as one).
    max_triangles : int or None
        For the solids computed here: the budget of the drawing, beyond which large mesh parts
        are drawn simplified (:func:`assemblyplan.viz.solids.solids`); ``None`` for no limit.
    """

    def __init__(
        self,
        ax: Any,
        assembly: Assembly,
        fontsize: float = 7.0,
        solids: Mapping[str, Solid] | None = None,
        view: tuple[float, float] = VIEW,
        tol: Tolerance = DEFAULT_TOLERANCE,
        max_triangles: int | None = MAX_TRIANGLES,
    ) -> None:
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

        if assembly.dimension != 3:
            raise InputError(f"{assembly.name!r} is {assembly.dimension}D; Scene3D draws 3D ones")
        if getattr(ax, "name", "") != "3d":
            raise InputError("a 3D assembly is drawn on a 3D Axes (add_subplot(projection='3d'))")
        self.ax = ax
        self.assembly = assembly
        self.solids = dict(solids) if solids else solids_of(assembly.parts, tol, max_triangles)
        self.labels: dict[str, Any] = {}
        self._arrows: Any = None
        self._trails: list[Any] = []
        self._moved: dict[str, FloatArray] = {}
        self._faded: frozenset[str] = frozenset()
        self._leaders: list[Any] = []
        self._limited = False
        self._region: tuple[float, float, float, float] | None = None
        self._view = view
        owner, faces, codes, faces_rgb, edges_rgb, alphas = [], [], [], [], [], []
        colours = part_colours(len(assembly.parts))
        eye = _screen(view)[2]
        lows, highs = zip(*(s.bounds for s in self.solids.values()), strict=True)
        fine = FINE * float(np.linalg.norm(np.max(highs, axis=0) - np.min(lows, axis=0)))
        edge_alpha = []
        for colour, part in zip(colours, assembly.parts, strict=True):
            s = self.solids[part.name]
            base = part.name == assembly.base
            rgb = np.array(colour[:3]) * (BASE_SHADE if base else 1.0)
            shade = 0.7 + 0.3 * (s.normals @ LIGHT)
            front = s.normals @ eye > 0
            edge_alpha.append(np.clip(2 * face_widths(s.faces, s.normals) / fine - 1, 0, 1) ** 2)
            for face, light, facing in zip(s.faces, shade, front, strict=True):
                verts, code = _codes(face)
                owner.append(part.name)
                faces.append(verts)
                codes.append(code)
                faces_rgb.append(rgb * light)
                edges_rgb.append(BASE_EDGE if base else EDGE)
                alphas.append(FACE_ALPHA if facing else BACK_ALPHA)
            self.labels[part.name] = self.ax.text(
                *s.label_point.tolist(),
                f"{part.name} (base)" if base else part.name,
                ha="center",
                va="center",
                fontsize=fontsize,
                zorder=6,
                bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.75},
            )
        self._owner = np.array(owner, dtype=object)
        self._faces = faces
        self._codes = codes
        self._face_rgb = np.array(faces_rgb, dtype=np.float64).reshape(-1, 3)
        self._edge_rgb = np.array(edges_rgb, dtype=np.float64).reshape(-1, 3)
        self._alpha = np.array(alphas, dtype=np.float64)
        self._edge_alpha = np.concatenate(edge_alpha)
        self.faces = Poly3DCollection([], linewidths=0.8, zorder=2)
        self.faces.set_verts_and_codes(faces, codes)
        ax.add_collection(self.faces)
        self.ax.computed_zorder = False  # faces, then arrows, then labels
        self.ax.set_proj_type("ortho")
        self.ax.view_init(elev=view[0], azim=view[1])
        self.ax.set_axis_off()
        self.triad = self._add_triad(fontsize)
        self.update()

    def _add_triad(self, fontsize: float) -> list[Any]:
        """Three short lines and their letters, drawn in the Axes' own coordinates."""
        from matplotlib.lines import Line2D

        artists: list[Any] = []
        for letter in "xyz":
            line = Line2D([0, 0], [0, 0], color="0.3", linewidth=1.1, transform=self.ax.transAxes)
            self.ax.add_line(line)
            text = self.ax.text2D(
                0, 0, letter, transform=self.ax.transAxes, fontsize=fontsize, color="0.2",
                ha="center", va="center", zorder=6,
                bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.75},
            )  # fmt: skip
            artists.append((line, text))
        return artists

    def _area(self) -> FloatArray:
        """The drawing's region in pixels (``x0, y0, x1, y1``): the one given to
        :meth:`set_limits`, else the part of the Axes inside the figure."""
        if self._region is not None:
            left, bottom, width, height = self._region
            return np.array([left, bottom, left + width, bottom + height]) * self.ax.figure.dpi
        box, page = self.ax.bbox.extents, self.ax.figure.bbox.extents
        return np.array([*np.maximum(box[:2], page[:2]), *np.minimum(box[2:], page[2:])])

    def _place_triad(self, content: FloatArray) -> None:
        """Put the triad in the corner of the drawing's region, or else of ``content`` (as
        drawn), in which it covers the fewest of its points (lower left first), arms along x, y
        and z as the camera sees them."""
        pixels = self.ax.transData.transform(_projected(self.ax, content))
        lo, hi = pixels.min(axis=0), pixels.max(axis=0)
        arm = max(TRIAD * float(max(hi - lo)), TRIAD_LEAST)
        screen = _screen(self._view)[:2]  # rows: right and up, in world coordinates
        ends = np.vstack([np.zeros(2), LETTER * arm * screen.T])  # origin, letters
        pad = arm * 0.25  # room for the letters around their points
        low, high = ends.min(axis=0) - pad, ends.max(axis=0) + pad
        area = self._area()
        best: tuple[int, FloatArray] | None = None
        for box_lo, box_hi in ((area[:2], area[2:]), (lo, hi)):
            for corner in ((0, 0), (1, 0), (0, 1), (1, 1)):  # lower left, lower right, ...
                origin = np.where(corner, box_hi - high, box_lo - low)
                inside = np.all((pixels >= origin + low) & (pixels <= origin + high), axis=1)
                if best is None or int(inside.sum()) < best[0]:
                    best = (int(inside.sum()), origin)
        assert best is not None
        origin = best[1]
        to_axes = self.ax.transAxes.inverted()
        for k, (line, text) in enumerate(self.triad):
            tip = origin + arm * screen[:, k]
            label = origin + LETTER * arm * screen[:, k]
            (x0, y0), (x1, y1), (lx, ly) = to_axes.transform([origin, tip, label])
            line.set_data([x0, x1], [y0, y1])
            text.set_position((lx, ly))

    def set_limits(
        self,
        limits: FloatArray,
        content: FloatArray | None = None,
        region: tuple[float, float, float, float] | None = None,
    ) -> None:
        """Fix the view to the ``(2, 3)`` box ``limits``, with equal scale on every axis.

        The drawing is zoomed so that ``content`` (``(n, 3)`` points; the corners of
        ``limits`` when ``None``), as the camera sees it, fills :data:`FILL` of the Axes'
        square in its longer direction (see :func:`fit_limits` for limits centred on it).
        ``region`` (left, bottom, width, height in inches, as for :func:`add_axes3d`) is where
        the drawing may be: the triad and the labels stay in it (``None``: the Axes).
        """
        self._region = region
        self.ax.set_xlim3d(limits[0, 0], limits[1, 0])
        self.ax.set_ylim3d(limits[0, 1], limits[1, 1])
        self.ax.set_zlim3d(limits[0, 2], limits[1, 2])
        aspect = tuple(float(r) for r in limits[1] - limits[0])
        self.ax.set_box_aspect(aspect)
        if content is None:
            content = np.array(
                [[x, y, z] for x in limits[:, 0] for y in limits[:, 1] for z in limits[:, 2]]
            )
        xs, ys = _projected(self.ax, content).T
        (x0, y0), (x1, y1) = self.ax.viewLim.get_points()
        reach_x = float(np.max(np.abs(xs))) or 1.0
        reach_y = float(np.max(np.abs(ys))) or 1.0
        zoom = FILL * min(min(-x0, x1) / reach_x, min(-y0, y1) / reach_y)
        self.ax.set_box_aspect(aspect, zoom=zoom)
        self._limited = True
        self._place_triad(content)
        self.label_boxes()

    def label_boxes(self) -> dict[str, FloatArray]:
        """Move overlapping labels apart; each label's box in pixels (``x0, y0, x1, y1``).

        Labels are projected as the camera sees them; the base's is placed first, then those
        of the parts not faded, then the faded ones (:func:`~.frame.spread_labels`).
        """
        base = self.assembly.base
        names = sorted(self.labels, key=lambda n: (n != base, n in self._faded))
        at = np.array([self.solids[n].label_point + self._moved.get(n, 0.0) for n in names])
        points = self.ax.transData.transform(_projected(self.ax, at))
        texts = [self.labels[n] for n in names]
        area = self._area().tolist()
        boxes = place_labels(texts, points, self.ax.transData, self.ax, self._leaders, area)
        return dict(zip(names, boxes, strict=True))

    def arrow_starts(
        self, offsets: Mapping[str, FloatArray], arrows: Sequence[tuple[Sequence[str], FloatArray]]
    ) -> list[tuple[FloatArray, FloatArray]]:
        """``(start, vector)`` of the arrows drawn (see :func:`~.frame.arrow_starts`)."""
        return arrow_starts(self.solids, offsets, arrows)

    def update(
        self,
        offsets: Mapping[str, Any] | None = None,
        faded: Collection[str] = (),
        arrows: Sequence[tuple[Sequence[str], FloatArray]] = (),
        trails: Sequence[tuple[str, FloatArray]] = (),
    ) -> None:
        """Move every part to its offset, fade ``faded``, draw ``arrows`` (group, vector) and
        ``trails`` (part, ``(k, 3)`` offsets it passes through)."""
        offsets = offsets or {}
        moved = {n: np.asarray(offsets.get(n, np.zeros(3)), dtype=np.float64) for n in self.solids}
        self._moved, self._faded = moved, frozenset(faded)
        shifted = [v + moved[n] for v, n in zip(self._faces, self._owner, strict=True)]
        self.faces.set_verts_and_codes(shifted, self._codes)
        dimmed = np.array([n in faded for n in self._owner], dtype=bool)
        face_alpha = np.where(dimmed, FADED_FACE_ALPHA, self._alpha)
        edge_alpha = np.where(dimmed, FADED_EDGE_ALPHA, 1.0) * self._edge_alpha
        self.faces.set_facecolor(np.column_stack([self._face_rgb, face_alpha]))
        self.faces.set_edgecolor(np.column_stack([self._edge_rgb, edge_alpha]))
        for name, text in self.labels.items():
            text.set_position_3d(self.solids[name].label_point + moved[name])
            text.set_alpha(0.4 if name in faded else 1.0)
        if self._arrows is not None:
            self._arrows.remove()
            self._arrows = None
        starts = self.arrow_starts(moved, arrows)
        if starts:
            xyz = np.array([s for s, _ in starts])
            uvw = np.array([v for _, v in starts])
            self._arrows = self.ax.quiver(
                *xyz.T,
                *uvw.T,
                arrow_length_ratio=0.3,
                color=DARK,
                linewidth=1.6,
                zorder=5,
            )
        for line in self._trails:
            line.remove()
        self._trails = []
        for name, track in trails:
            xyz = self.solids[name].label_point + np.asarray(track, dtype=np.float64)
            (line,) = self.ax.plot(
                *xyz.T, color=DARK, linewidth=1.0, linestyle="--", marker=".", zorder=5
            )
            self._trails.append(line)
        if self._limited:
            self.label_boxes()
