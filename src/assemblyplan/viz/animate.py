"""Animations and storyboards of a disassembly plan (the paper's Fig. 8).

:func:`animate` plays a plan tree on a planar or 3D assembly and writes a ``.gif`` (Pillow), an
``.mp4`` (ffmpeg) or a ``.png`` storyboard. The motion follows
:mod:`assemblyplan.viz.timeline`: the base never moves; a node's path, then its escape until
each group is clear of the group that stays by 15% of the assembly size, then the groups
removed are put aside at places of their own around the assembly, in order of removal
(:mod:`assemblyplan.viz.layout`), where the nodes that take them apart are played; while a
node plays, the parts outside it are drawn faded. The last picture shows every part where it
ended, unfaded. Arrows show the motion of each moving group (its displacement along a path
segment, its escape velocity in an escape; one arrow from each of its parts): in the animation
those of the motion in progress (in the first frames, the first motion), in the storyboard
those of the step named in the panel's title, which follows the snapshot. The view is the same
for every frame: it holds every position visited, which the places keep near the assembly.

A storyboard has one panel per step of the plan and one for the end, or, when that would be
more than :data:`~assemblyplan.viz.timeline.MAX_PANELS` panels, one per separation with its
steps listed (:meth:`assemblyplan.viz.timeline.Timeline.key_frames`); each titled with its time
in the animation, at most :data:`COLUMNS` panels a row. A plan in which nothing moves (an
interlocked assembly) is one panel naming the verdict and the parts that are stuck.

A 3D assembly is drawn by :class:`assemblyplan.viz.draw3d.Scene3D`: see-through faces with dark
edges, seen from a fixed camera (``view``, elevation and azimuth in degrees) with equal scale
on the three axes and an axis triad; removed parts are put aside in the coordinate plane the
camera faces most (:func:`assemblyplan.viz.draw3d.picture_plane`), apart as the camera sees
them. Mesh parts are drawn from their own triangle surfaces, and when the faces of all parts
stand for more than ``max_triangles`` triangles (default
:data:`~assemblyplan.viz.solids.MAX_TRIANGLES`) the large meshes are drawn simplified
(:func:`assemblyplan.viz.solids.solids`). Labels that would overlap are moved apart, with a
thin line to their part.

matplotlib and Pillow are optional (extra ``viz``) and imported inside the functions; the Agg
canvas is used directly, so no backend or rcParams is changed.

Examples
--------
>>> import pathlib, tempfile
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plans import Plan, PlanNode
>>> from assemblyplan.viz import animate
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> zero = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
>>> plan = Plan("disassemblable", PlanNode(("A", "B"), (zero,), {"A": (0, 0), "B": (1, 0)}))
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> animate(asm, plan, out / "two.gif", fps=5, seconds=1, dpi=30).name
'two.gif'
>>> animate(asm, plan, out / "two.png", dpi=30).stat().st_size > 0
True
>>> import numpy as np
>>> from assemblyplan.problem import Part
>>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> cubes = make_assembly("cubes", 3, [Part("A", 3, (cube,)), Part("B", 3, (cube + [1, 0, 0],))])
>>> zero3 = {"A": (0.0, 0.0, 0.0), "B": (0.0, 0.0, 0.0)}
>>> plan3 = Plan("disassemblable", PlanNode(("A", "B"), (zero3,), {"A": (0, 0, 0), "B": (0, 0, 1)}))
>>> animate(cubes, plan3, out / "cubes.png", dpi=20, view=(30, -45)).is_file()
True
>>> animate(cubes, plan3, out / "cubes.gif", max_triangles=0)
Traceback (most recent call last):
...
assemblyplan.errors.InputError: max_triangles must be a positive whole number or None; got 0
>>> animate(asm, plan, out / "two.svg")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
assemblyplan.errors.InputError: cannot write 'two.svg': ...; use one of .gif, .mp4, .png
"""

from __future__ import annotations

import math
import os
import shutil
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

import numpy as np

from assemblyplan.errors import InputError
from assemblyplan.plans import Plan
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance
from assemblyplan.viz.draw import Scene
from assemblyplan.viz.draw3d import (
    VIEW,
    Scene3D,
    add_axes3d,
    check_view,
    content_points,
    fit_limits,
    picture_plane,
    projected_aspect,
    screen_axes,
)
from assemblyplan.viz.frame import (
    INSTALL_HINT,
    arrow_starts,
    check_dimension,
    new_figure,
    require_matplotlib,
    scene_limits,
)
from assemblyplan.viz.shapes import Outline, outline
from assemblyplan.viz.solids import MAX_TRIANGLES, Solid, solids
from assemblyplan.viz.timeline import Frame, Timeline, make_timeline

Shapes = dict[str, Outline] | dict[str, Solid]

__all__ = ["ANIMATION_WIDTH", "PANEL_WIDTH", "SUFFIXES", "animate"]

SUFFIXES = (".gif", ".mp4", ".png")
"""The output formats :func:`animate` writes, chosen by the file's suffix."""

ANIMATION_WIDTH = 6.0
"""Width of an animation in inches (``6 * dpi`` pixels; the height follows the scene)."""

PANEL_WIDTH = 2.4
"""Width of one storyboard panel in inches."""

TITLE_SPACE = 0.6
"""Inches above the drawing for the assembly name and the step."""

COLUMNS = 6
"""The most panels in a row of a storyboard."""

LINE_HEIGHT = 0.115
"""Inches per line of a panel's title."""


def _check(
    assembly: Assembly, out: Path, fps: int, seconds: float, dpi: float, max_triangles: Any
) -> str:
    suffix = out.suffix.lower()
    if suffix not in SUFFIXES:
        raise InputError(
            f"cannot write {out.name!r}: unsupported suffix {out.suffix!r}; "
            f"use one of {', '.join(SUFFIXES)}"
        )
    check_dimension(assembly)
    if isinstance(fps, bool) or not isinstance(fps, int) or fps <= 0:
        raise InputError(f"fps must be a positive whole number; got {fps!r}")
    if max_triangles is not None and (
        isinstance(max_triangles, bool) or not isinstance(max_triangles, int) or max_triangles < 1
    ):
        raise InputError(
            f"max_triangles must be a positive whole number or None; got {max_triangles!r}"
        )
    for name, value in (("seconds", seconds), ("dpi", dpi)):
        if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
            raise InputError(f"{name} must be a positive number; got {value!r}")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"cannot write {str(out)!r}: the folder {str(parent)!r} does not exist")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise InputError(
            f"cannot write {out.name!r}: ffmpeg is needed for .mp4 and was not found on PATH; "
            "write .gif or .png instead"
        )
    return suffix


@dataclass(frozen=True)
class _View:
    """What every picture of one animation shares: the fixed limits and, in 3D, the camera."""

    limits: np.ndarray  # (2, D)
    camera: tuple[float, float]
    content: np.ndarray | None = None  # 3D: (n, 3) points every picture must show

    @property
    def aspect(self) -> float:
        """Height over width of the drawing (in 3D as the camera sees it)."""
        if self.content is not None:
            return float(np.clip(projected_aspect(self.content, self.camera), 0.5, 1.3))
        width, height = self.limits[1] - self.limits[0]
        return float(np.clip(height / width, 0.3, 1.6))


def _view(shapes: Shapes, frames: list[Frame], camera: tuple[float, float]) -> _View:
    poses = [(f.offsets, arrow_starts(shapes, f.offsets, f.arrows)) for f in frames]
    for f in frames:  # the points of the storyboard's trails
        poses.extend(({n: p}, []) for n, track in f.trails for p in track)
    if all(isinstance(s, Solid) for s in shapes.values()):
        content = content_points(cast("dict[str, Solid]", shapes), poses)
        return _View(fit_limits(content, camera), camera, content)
    return _View(scene_limits(shapes, poses), camera)


def _scene(ax: Any, assembly: Assembly, fontsize: float, shapes: Shapes, view: _View) -> Any:
    """A planar or 3D scene of ``assembly`` on ``ax`` (its limits still to be set)."""
    if assembly.dimension == 3:
        return Scene3D(ax, assembly, fontsize, cast("dict[str, Solid]", shapes), view.camera)
    return Scene(ax, assembly, fontsize, cast("dict[str, Outline]", shapes))


def _set_limits(
    scene: Any, view: _View, region: tuple[float, float, float, float] | None = None
) -> None:
    if isinstance(scene, Scene3D):
        scene.set_limits(view.limits, view.content, region)
    else:
        scene.set_limits(view.limits)


def _even_inches(inches: float, dpi: float) -> float:
    """``inches`` rounded so that it is an even number of pixels (video encoders need it)."""
    return max(2, 2 * round(inches * dpi / 2)) / dpi


def _write_animation(
    assembly: Assembly,
    timeline: Timeline,
    shapes: Shapes,
    view: _View,
    out: Path,
    suffix: str,
    fps: int,
    dpi: float,
) -> None:
    from matplotlib import animation

    if suffix == ".gif":
        try:
            import PIL  # noqa: F401
        except ImportError as exc:
            raise ImportError(INSTALL_HINT) from exc
        writer: Any = animation.PillowWriter(fps=fps)
    else:
        writer = animation.FFMpegWriter(fps=fps, codec="h264")  # yuv420p, even size
    width = _even_inches(ANIMATION_WIDTH, dpi)
    drawing = width * view.aspect
    height = _even_inches(drawing + TITLE_SPACE, dpi)
    fig = new_figure(width, height, dpi)
    region = None
    if assembly.dimension == 3:
        top = height - TITLE_SPACE
        region = (0.02, 0.02, width - 0.04, top - 0.02)
        ax = add_axes3d(fig, region)
        title = fig.text(0.5, (top + 0.06) / height, "", ha="center", va="bottom", fontsize=9)
    else:
        ax = fig.add_axes((0.02, 0.02, 0.96, 1 - (TITLE_SPACE + 0.04) / height))
    fig.suptitle(assembly.name, fontsize=11, y=1 - 0.08 / height, va="top")
    scene = _scene(ax, assembly, 8.5, shapes, view)
    _set_limits(scene, view, region)
    if assembly.dimension != 3:
        title = ax.set_title("", fontsize=9)
    with writer.saving(fig, os.fspath(out), dpi):
        for frame in timeline.frames():
            scene.update(frame.offsets, frame.faded, frame.arrows)
            title.set_text(frame.label)
            writer.grab_frame()


def _grid(n: int) -> tuple[int, int]:
    """Rows and columns of a storyboard of ``n`` panels: at most :data:`COLUMNS` a row, the
    rows as even as can be."""
    rows = math.ceil(n / COLUMNS)
    return rows, math.ceil(n / rows)


def _write_storyboard(
    assembly: Assembly,
    timeline: Timeline,
    shapes: Shapes,
    view: _View,
    out: Path,
    dpi: float,
) -> None:
    keys = timeline.key_frames()
    n = len(keys)
    nrows, ncols = _grid(n)
    width = PANEL_WIDTH * (2 if n == 1 else 1)  # a lone panel says why nothing moves
    titles = [_panel_title(frame, 44 * (2 if n == 1 else 1), timeline.moves) for frame in keys]
    title_h = LINE_HEIGHT * max(t.count("\n") + 1 for t in titles) + 0.1
    drawing = width * view.aspect
    panel_h = drawing + title_h
    fig = new_figure(ncols * width, nrows * panel_h + 0.4, dpi)
    fig_w, fig_h = fig.get_figwidth(), fig.get_figheight()
    fig.suptitle(assembly.name, fontsize=10, y=1 - 0.06 / fig_h, va="top")
    for k, (frame, title) in enumerate(zip(keys, titles, strict=True)):
        row, col = divmod(k, ncols)
        left, bottom = col * width, (nrows - 1 - row) * panel_h
        region = (left + 0.05, bottom + 0.03, width - 0.1, drawing)
        if assembly.dimension == 3:  # mplot3d's square boxes: placed by hand
            ax = add_axes3d(fig, region)
        else:
            x, y, w, h = region
            ax = fig.add_axes((x / fig_w, y / fig_h, w / fig_w, h / fig_h))
        scene = _scene(ax, assembly, 5.5, shapes, view)
        _set_limits(scene, view, region)
        scene.update(frame.offsets, frame.faded, frame.arrows, frame.trails)
        x, y = (left + width / 2) / fig_w, (bottom + panel_h - 0.05) / fig_h
        fig.text(x, y, title, ha="center", va="top", fontsize=6.5)
    fig.savefig(os.fspath(out), dpi=dpi)


def _panel_title(frame: Frame, wrap: int = 44, timed: bool = True) -> str:
    label = "\n".join(textwrap.wrap(frame.label, wrap)) or frame.label  # panels side by side
    return f"t = {frame.time:.2f} s\n{label}" if timed else label


def animate(
    assembly: Assembly,
    plan: Plan,
    out_path: str | os.PathLike[str],
    *,
    fps: int = 20,
    seconds: float = 4.0,
    dpi: float = 100,
    view: tuple[float, float] = VIEW,
    tol: Tolerance = DEFAULT_TOLERANCE,
    max_triangles: int | None = MAX_TRIANGLES,
) -> Path:
    """Write an animation (``.gif``, ``.mp4``) or a storyboard (``.png``) of a plan.

    Parameters
    ----------
    assembly : Assembly
        A planar or 3D assembly.
    plan : Plan
        A plan of ``assembly``; one without a tree (nothing separates) gives still pictures.
    out_path : str or path-like
        The file to write; its suffix chooses the format: ``.gif`` (Pillow), ``.mp4``
        (ffmpeg) or ``.png`` (a storyboard: a panel per step, or per separation for a long
        plan, each titled with its time in the animation and its steps; see the module
        docstring).
    fps : int
        Frames per second of the animation.
    seconds : float
        Length of the animation (a plan of many steps takes longer: every segment gets at least
        three frames); the storyboard's times are those of the same animation.
    dpi : float
        Pixels per inch. An animation is ``6 * dpi`` pixels wide; a storyboard panel 2.4 inches
        (a lone panel twice that).
    view : (float, float)
        Elevation and azimuth of the camera in degrees, for a 3D assembly (checked, but not
        used, for a planar one); it also chooses the plane removed parts are put aside in.
    tol : Tolerance
        Pictures' thresholds: ``tol.render`` (coplanar faces of 3D parts drawn as one),
        ``tol.label`` (precision of planar label points).
    max_triangles : int or None
        3D: the most triangles the faces of all parts together may stand for; mesh parts
        beyond it are drawn simplified, the large ones first (for the pictures only:
        :func:`assemblyplan.viz.solids.solids`, :mod:`assemblyplan.viz.mesh_faces` says what
        is lost). ``None`` for no limit.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InputError
        An unsupported suffix, an assembly neither 2D nor 3D, ``.mp4`` without ffmpeg, a
        missing folder, ``fps`` or ``max_triangles`` not a positive integer, non-positive
        ``seconds`` or ``dpi``, a ``view`` that is not two finite numbers, a flat 3D piece, or
        a plan naming parts the assembly does not have.
    ImportError
        matplotlib or Pillow is missing (install the ``viz`` extra).
    """
    out = Path(out_path)
    suffix = _check(assembly, out, fps, seconds, dpi, max_triangles)
    camera = check_view(view)
    require_matplotlib()
    plane = screen = None
    if assembly.dimension == 3:  # removed parts beside the assembly as the camera sees it
        plane, screen = picture_plane(camera), screen_axes(camera)
    timeline = make_timeline(assembly, plan, fps=fps, seconds=seconds, plane=plane, screen=screen)
    shapes: Shapes
    if assembly.dimension == 3:
        shapes = solids(assembly.parts, tol, max_triangles)
    else:
        shapes = {p.name: outline(p, tol) for p in assembly.parts}
    frames = timeline.frames()
    shown = _view(shapes, frames + timeline.key_frames(), camera)
    if suffix == ".png":
        _write_storyboard(assembly, timeline, shapes, shown, out, dpi)
    else:
        _write_animation(assembly, timeline, shapes, shown, out, suffix, fps, dpi)
    return out
