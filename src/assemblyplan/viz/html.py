"""An interactive HTML page of a plan: the parts, a step slider, a play button, the moves.

:func:`plan_html` draws a planar or 3D assembly with plotly and writes one self-contained
page (plotly.js inline, nothing fetched: it opens offline). Planar parts are filled polygons
(their holes left open), 3D parts are triangle meshes (the boundary faces of
:func:`assemblyplan.viz.solids.solids`, a mesh part simplified when all parts stand for more
than ``max_triangles`` triangles) with their face edges drawn. One plotly frame per pose of
:func:`assemblyplan.viz.poses.plan_poses` (the start, then after each step of
:meth:`~assemblyplan.plans.Plan.steps`; the parts taken out laid out apart); the slider
picks a step, the play button runs them in turn with a few frames between two steps
(:func:`between_frames`). The parts of the separation under way are drawn solid, the others
faded. 3D scenes orbit and zoom with the mouse (plotly's scene); the axes are shown with equal
scale, their ranges fixed to hold every pose, and the camera starts close on the assembly as
it is at the start (zoom out to follow the parts laid out apart). Beside the plot the move
list (one notation, numbered per separation): clicking a move shows it, the current one is
marked, and the page's address may name a step to open at (``plan.html#step=3``).

plotly is optional (extra ``viz``) and imported inside :func:`plan_html`.

Examples
--------
>>> import pathlib, tempfile
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plans import Plan, PlanNode
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> o = (0.0, 0.0)
>>> plan = Plan("disassemblable", PlanNode(("A", "B"), ({"A": o, "B": o},), {"A": o, "B": (1, 0)}))
>>> page = plan_html(asm, plan)
>>> "B out +x" in page, '<script src="http' in page, page.count("<li data-frame=")
(True, False, 2)
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.plans import Plan
from assemblyplan.problem import Assembly
from assemblyplan.steps import separations
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance
from assemblyplan.viz.poses import Poses, plan_poses

__all__ = [
    "FADED_OPACITY",
    "FRAME_NUMBERS",
    "INSTALL_HINT",
    "between_frames",
    "plan_html",
]

FloatArray = NDArray[np.float64]

INSTALL_HINT = "the HTML view needs plotly: pip install 'assemblyplan[viz]'"

FADED_OPACITY = 0.25
"""Opacity of the parts outside the separation under way."""

FRAME_NUMBERS = 1_500_000
"""Most coordinates written in the frames of a page, all frames together (the moving parts'
vertices and edges once per frame): the triangle budget shrinks to keep a page within a few
tens of megabytes, and the frames between steps are left out first."""

MAX_BETWEEN = 6
"""Most frames played between two steps."""

FRAME_MS = 60
"""Milliseconds per frame when playing."""

CAMERA_EYE = (1.25, 1.25, 1.25)
"""Direction of the 3D camera from what it looks at (plotly's default)."""
CAMERA_FILL = 2.0
"""The 3D camera's distance in sizes of the assembly at the start (plotly's default camera
frames a box of size 1 from :data:`CAMERA_EYE`)."""
CAMERA_CLOSEST = 0.3
"""The nearest the 3D camera comes (in the scene's camera units)."""

DIGITS = 7
"""Significant digits of the coordinates written, relative to the assembly's size."""

PALETTE = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    "#bcbd22", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94", "#f7b6d2",
    "#9edae5", "#dbdb8d",
)  # fmt: skip
"""Colours of the parts in turn (the base is grey)."""

BASE_COLOUR = "#9e9e9e"
EDGE_COLOUR = "#303030"


@dataclass(frozen=True, eq=False)
class _Shape:
    """One part drawn at offset 0: its outline (with ``nan`` between rings) and, in 3D, its
    triangles."""

    name: str
    outline: FloatArray  # (m, D), rows of nan between rings
    vertices: FloatArray | None  # (v, 3) for a 3D part
    triangles: NDArray[np.int64] | None  # (t, 3)
    label: FloatArray  # (D,)
    bounds: FloatArray  # (2, D)


def _rings_2d(part: Any, tol: Tolerance) -> _Shape:
    from assemblyplan.viz.shapes import outline

    o = outline(part, tol)
    rows: list[FloatArray] = []
    gap = np.full((1, 2), np.nan)
    for exterior, holes in o.rings:
        for ring in (exterior, *holes):
            rows += [ring, ring[:1], gap]
    return _Shape(part.name, np.vstack(rows[:-1]), None, None, o.label_point, o.bounds)


def _face_triangles(face: Sequence[FloatArray], normal: FloatArray) -> tuple[FloatArray, Any]:
    """Vertices and triangles of one planar face (exterior, then holes)."""
    ring = np.asarray(face[0], dtype=np.float64)
    if len(face) == 1 and len(ring) == 3:
        return ring, np.array([[0, 1, 2]])
    import shapely

    origin = ring[0]
    e1 = ring[1] - ring[0]
    e1 = e1 - np.dot(e1, normal) * normal
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    basis = np.array([e1, e2]).T  # (3, 2)
    flat = [(np.asarray(r, dtype=np.float64) - origin) @ basis for r in face]
    polygon = shapely.Polygon(flat[0], flat[1:])
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(polygon))
    if len(tris) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    corners = np.array([np.asarray(t.exterior.coords)[:3] for t in tris])  # (t, 3, 2)
    points = origin + corners.reshape(-1, 2) @ basis.T
    return points, np.arange(len(points)).reshape(-1, 3)


def _solid_3d(solid: Any) -> _Shape:
    verts: list[FloatArray] = []
    tris: list[Any] = []
    rows: list[FloatArray] = []
    gap = np.full((1, 3), np.nan)
    count = 0
    for face, normal in zip(solid.faces, solid.normals, strict=True):
        v, t = _face_triangles(face, np.asarray(normal, dtype=np.float64))
        verts.append(v)
        tris.append(np.asarray(t, dtype=np.int64) + count)
        count += len(v)
        for ring in face:
            rows += [np.asarray(ring, dtype=np.float64), np.asarray(ring[:1]), gap]
    outline = np.vstack(rows[:-1]) if rows else np.zeros((0, 3))
    return _Shape(
        solid.name,
        outline,
        np.vstack(verts) if verts else np.zeros((0, 3)),
        np.vstack(tris) if tris else np.zeros((0, 3), dtype=np.int64),
        np.asarray(solid.label_point, dtype=np.float64),
        np.asarray(solid.bounds, dtype=np.float64),
    )


def _shapes(assembly: Assembly, tol: Tolerance, max_triangles: int | None) -> list[_Shape]:
    if assembly.dimension == 2:
        return [_rings_2d(p, tol) for p in assembly.parts]
    from assemblyplan.viz.solids import solids

    drawn = solids(assembly.parts, tol, max_triangles)
    return [_solid_3d(drawn[p.name]) for p in assembly.parts]


def between_frames(numbers_per_frame: int, steps: int, budget: int = FRAME_NUMBERS) -> int:
    """Frames played between two steps: as many as the budget of coordinates allows (the
    steps' own frames first), at most :data:`MAX_BETWEEN`.

    Examples
    --------
    >>> between_frames(1000, 10), between_frames(100_000, 10), between_frames(0, 3)
    (6, 0, 6)
    """
    if numbers_per_frame <= 0:
        return MAX_BETWEEN
    per_step = budget // (numbers_per_frame * max(steps, 1)) - 1
    return int(min(MAX_BETWEEN, max(per_step, 0)))


def _numbers(values: FloatArray, digits: int) -> list[float | None]:
    """A coordinate array as a JSON list, ``nan`` as ``null``, rounded to ``digits``."""
    flat = np.round(values, digits)
    return [None if math.isnan(x) else float(x) for x in flat.tolist()]


def _colours(assembly: Assembly) -> dict[str, str]:
    out, k = {}, 0
    for name in assembly.names:
        if name == assembly.base:
            out[name] = BASE_COLOUR
        else:
            out[name] = PALETTE[k % len(PALETTE)]
            k += 1
    return out


class _Figure:
    """The plotly figure (a plain dict) of shapes at poses."""

    def __init__(self, assembly: Assembly, shapes: list[_Shape], poses: Poses) -> None:
        self.asm = assembly
        self.shapes = shapes
        self.poses = poses
        self.dim = assembly.dimension
        size = assembly.scale
        self.digits = max(0, DIGITS - math.ceil(math.log10(size)))
        zero = np.zeros(self.dim)
        self.moving = [
            k
            for k, s in enumerate(shapes)
            if any(np.any(off.get(s.name, zero) != 0) for off in poses.offsets)
        ]
        self.colours = _colours(assembly)

    def numbers_per_frame(self) -> int:
        """Coordinates a frame writes for the moving parts."""
        total = 0
        for k in self.moving:
            s = self.shapes[k]
            total += s.outline.size + (0 if s.vertices is None else s.vertices.size)
        return total

    def _coords(self, rows: FloatArray, offset: FloatArray) -> dict[str, list[float | None]]:
        moved = rows + offset
        keys = "xyz"[: self.dim]
        return {key: _numbers(moved[:, i], self.digits) for i, key in enumerate(keys)}

    def traces(self) -> list[dict[str, Any]]:
        """The first pose: per part its fill (2D) or mesh and edges (3D); then the labels."""
        out: list[dict[str, Any]] = []
        offsets, active = self.poses.offsets[0], self.poses.active[0]
        for s in self.shapes:
            colour = self.colours[s.name]
            opacity = 1.0 if s.name in active else FADED_OPACITY
            if self.dim == 2:
                out.append(
                    {
                        "type": "scatter",
                        "name": s.name,
                        "mode": "lines",
                        "fill": "toself",
                        "fillcolor": colour,
                        "line": {"color": EDGE_COLOUR, "width": 1.5},
                        "opacity": opacity,
                        "hoverinfo": "name",
                        **self._coords(s.outline, offsets[s.name]),
                    }
                )
                continue
            assert s.vertices is not None and s.triangles is not None
            out.append(
                {
                    "type": "mesh3d",
                    "name": s.name,
                    "legendgroup": s.name,
                    "showlegend": True,
                    "color": colour,
                    "flatshading": True,
                    "lighting": {"ambient": 0.55, "diffuse": 0.7, "specular": 0.05},
                    "opacity": opacity,
                    "hoverinfo": "name",
                    "i": s.triangles[:, 0].tolist(),
                    "j": s.triangles[:, 1].tolist(),
                    "k": s.triangles[:, 2].tolist(),
                    **self._coords(s.vertices, offsets[s.name]),
                }
            )
            out.append(
                {
                    "type": "scatter3d",
                    "name": s.name,
                    "legendgroup": s.name,
                    "showlegend": False,
                    "mode": "lines",
                    "line": {"color": EDGE_COLOUR, "width": 2},
                    "opacity": opacity,
                    "hoverinfo": "skip",
                    **self._coords(s.outline, offsets[s.name]),
                }
            )
        out.append(self._labels(offsets))
        return out

    def _labels(self, offsets: dict[str, FloatArray]) -> dict[str, Any]:
        points = np.array([s.label + offsets[s.name] for s in self.shapes])
        return {
            "type": "scatter" if self.dim == 2 else "scatter3d",
            "mode": "text",
            "text": [s.name for s in self.shapes],
            "textfont": {"size": 13, "color": "#000000"},
            "showlegend": False,
            "hoverinfo": "skip",
            **self._coords(points, np.zeros(self.dim)),
        }

    def frame(
        self, name: str, offsets: dict[str, FloatArray], active: frozenset[str], title: str
    ) -> Any:
        """One frame: the moving parts at ``offsets``, every part's opacity, the labels, the
        title."""
        data: list[dict[str, Any]] = []
        per = 1 if self.dim == 2 else 2
        for k, s in enumerate(self.shapes):
            opacity = 1.0 if s.name in active else FADED_OPACITY
            mesh: dict[str, Any] = {"opacity": opacity}
            edges: dict[str, Any] = {"opacity": opacity}
            if k in self.moving:
                if self.dim == 2:
                    mesh.update(self._coords(s.outline, offsets[s.name]))
                else:
                    assert s.vertices is not None
                    mesh.update(self._coords(s.vertices, offsets[s.name]))
                    edges.update(self._coords(s.outline, offsets[s.name]))
            data.append(mesh)
            if per == 2:
                data.append(edges)
        data.append(self._labels(offsets))
        return {
            "name": name,
            "data": data,
            "traces": list(range(len(data))),
            "layout": {"title": {"text": html.escape(title)}},
        }

    def titles(self) -> list[str]:
        """Per pose its title: the start, then each step with its separation's number."""
        steps = self.poses.steps
        n = len(steps)
        out = [f"start ({n} {'move' if n == 1 else 'moves'})"]
        for k, s in enumerate(steps, start=1):
            out.append(f"step {k}/{n} (separation {s.separation}, move {s.index}): {s.text}")
        return out

    def frames(self, between: int) -> list[dict[str, Any]]:
        """The frames: ``"0"`` (the start), ``"k"`` after step ``k``, and ``"k~j"`` between
        steps ``k - 1`` and ``k``."""
        poses = self.poses
        titles = self.titles()
        out = [self.frame("0", poses.offsets[0], poses.active[0], titles[0])]
        for k in range(1, len(poses.offsets)):
            before, after = poses.offsets[k - 1], poses.offsets[k]
            for j in range(1, between + 1):
                s = j / (between + 1)
                mid = {n: (1 - s) * before[n] + s * after[n] for n in after}
                out.append(self.frame(f"{k}~{j}", mid, poses.active[k], titles[k]))
            out.append(self.frame(str(k), after, poses.active[k], titles[k]))
        return out

    def ranges(self, poses: slice = slice(None)) -> FloatArray:
        """``(2, D)``: a box holding every part at every pose (or at the ``poses`` chosen),
        with a margin."""
        lows, highs = [], []
        for off in self.poses.offsets[poses]:
            for s in self.shapes:
                lows.append(s.bounds[0] + off[s.name])
                highs.append(s.bounds[1] + off[s.name])
        lo, hi = np.min(lows, axis=0), np.max(highs, axis=0)
        pad = 0.05 * float(np.max(hi - lo))
        return np.array([lo - pad, hi + pad])

    def camera(self, box: FloatArray, ratio: FloatArray) -> dict[str, Any]:
        """A 3D camera on the assembly at the start: looking at its centre from plotly's
        default direction, as close as makes it fill the view (the scene's range holds every
        pose, parts laid out far apart included, so the default camera shows the start
        small). Plotly's camera coordinates put the scene box, ``ratio`` in size, about 0."""
        start = self.ranges(slice(0, 1))
        scaled = (start - box[0]) / (box[1] - box[0]) * ratio - ratio / 2  # camera coordinates
        centre = scaled.mean(axis=0)
        size = float(np.max(scaled[1] - scaled[0]))
        dist = min(1.0, max(CAMERA_FILL * size, CAMERA_CLOSEST))
        eye = centre + dist * np.array(CAMERA_EYE)
        return {
            "center": dict(zip("xyz", centre.tolist(), strict=True)),
            "eye": dict(zip("xyz", eye.tolist(), strict=True)),
            "up": {"x": 0, "y": 0, "z": 1},
        }

    def layout(self) -> dict[str, Any]:
        """Axes of equal scale holding every pose, the slider and the play button."""
        box = self.ranges()
        steps = self.poses.steps
        slider_steps = [
            {
                "label": str(k),
                "method": "animate",
                "args": [
                    [str(k)],
                    {
                        "mode": "immediate",
                        "frame": {"duration": 0, "redraw": True},
                        "transition": {"duration": 0},
                    },
                ],
            }
            for k in range(len(steps) + 1)
        ]
        play = {
            "label": "Play",
            "method": "animate",
            "args": [
                None,
                {
                    "frame": {"duration": FRAME_MS, "redraw": True},
                    "transition": {"duration": 0},
                    "fromcurrent": True,
                    "mode": "immediate",
                },
            ],
        }
        pause = {
            "label": "Pause",
            "method": "animate",
            "args": [
                [None],
                {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"},
            ],
        }
        layout: dict[str, Any] = {
            "title": {"text": html.escape(self.titles()[0]), "font": {"size": 15}},
            "margin": {"l": 40, "r": 20, "t": 50, "b": 110},
            "legend": {"itemclick": "toggle"},
            "sliders": [
                {
                    "active": 0,
                    "steps": slider_steps,
                    "currentvalue": {"prefix": "step "},
                    "pad": {"t": 30},
                    "x": 0.18,
                    "len": 0.82,
                    "y": -0.06,
                }
            ],
            "updatemenus": [
                {
                    "type": "buttons",
                    "direction": "left",
                    "showactive": False,
                    "x": 0.0,
                    "xanchor": "left",
                    "y": -0.06,
                    "yanchor": "top",
                    "pad": {"t": 40},
                    "buttons": [play, pause],
                }
            ],
        }
        if self.dim == 2:
            layout["xaxis"] = {"range": box[:, 0].tolist(), "title": {"text": "x"}}
            layout["yaxis"] = {
                "range": box[:, 1].tolist(),
                "title": {"text": "y"},
                "scaleanchor": "x",
                "scaleratio": 1,
            }
            layout["plot_bgcolor"] = "#ffffff"
            layout["xaxis"].update({"showgrid": True, "gridcolor": "#e6e6e6", "zeroline": False})
            layout["yaxis"].update({"showgrid": True, "gridcolor": "#e6e6e6", "zeroline": False})
        else:
            sides = box[1] - box[0]
            ratio = sides / float(np.max(sides))
            layout["scene"] = {
                **{
                    f"{a}axis": {"range": box[:, i].tolist(), "title": {"text": a}}
                    for i, a in enumerate("xyz")
                },
                "aspectmode": "manual",
                "aspectratio": {a: float(r) for a, r in zip("xyz", ratio, strict=True)},
                "camera": self.camera(box, ratio),
            }
        return layout


_STYLE = """
body { font-family: system-ui, sans-serif; margin: 0; color: #202020; }
header { padding: 10px 18px 0 18px; }
header h1 { font-size: 20px; margin: 0 0 4px 0; }
header p { margin: 0; color: #505050; }
main { display: flex; align-items: flex-start; gap: 10px; padding: 0 10px 10px 10px; }
#plot { flex: 1 1 auto; min-width: 0; }
aside { order: 2; flex: 0 0 300px; max-height: 86vh; overflow-y: auto; font-size: 14px;
        border-left: 1px solid #d0d0d0; padding-left: 12px; }
aside h2 { font-size: 16px; margin: 10px 0 6px 0; }
aside h3 { font-size: 14px; margin: 10px 0 2px 0; font-weight: 600; }
aside ol { margin: 0; padding-left: 28px; }
aside li { cursor: pointer; padding: 1px 4px; border-radius: 3px; font-family: monospace; }
aside li:hover { background: #eef3fb; }
aside li.current { background: #ffe08a; }
aside p.start { margin: 0; }
"""

_SCRIPT = """
function planSteps() {
  var gd = document.getElementById('{plot_id}');
  var items = document.querySelectorAll('[data-frame]');
  var last = items.length ? items[items.length - 1].getAttribute('data-frame') : '0';
  function mark(name) {
    var key = String(name).split('~')[0];
    items.forEach(function (el) {
      var here = el.getAttribute('data-frame') === key;
      el.classList.toggle('current', here);
      if (here) { el.scrollIntoView({block: 'nearest'}); }
    });
  }
  function show(key) {
    return Plotly.animate(gd, [String(key)], {mode: 'immediate', frame: {duration: 0, redraw: true},
                                       transition: {duration: 0}});
  }
  items.forEach(function (el) {
    el.addEventListener('click', function () { show(el.getAttribute('data-frame')); });
  });
  gd.on('plotly_animatingframe', function (e) { mark(e.name); });
  gd.on('plotly_sliderchange', function (e) { mark(e.step.args[0][0]); });
  var wanted = /step=(\\d+)/.exec(window.location.hash);
  var shown = wanted ? show(Math.min(Number(wanted[1]), Number(last))) : Promise.resolve();
  shown.then(function () {
    if (!wanted) { mark('0'); }
    document.body.setAttribute('data-ready', 'yes');  // the page shows the step asked for
  });
}
if (document.readyState === 'loading') {
  document.addEventListener('DOMContentLoaded', planSteps);
} else {
  planSteps();
}
"""


def _plural(n: int, word: str) -> str:
    return f"{n} {word if n == 1 else word + 's'}"


def _move_list(plan: Plan, poses: Poses) -> str:
    """The moves beside the plot: per separation its groups, then its moves."""
    by_separation: dict[int, list[tuple[int, Any]]] = {}
    for k, step in enumerate(poses.steps, start=1):
        by_separation.setdefault(step.separation, []).append((k, step))
    out = ["<h2>Moves</h2>", '<ol class="start"><li data-frame="0" value="0">start</li></ol>']
    undecided = {tuple(u) for u in plan.extra.get("undecided", []) or []}
    named = set()
    for number, _, node in separations(plan.tree):
        if node.escape is None:
            named.add(tuple(node.parts))
            what = "undecided" if tuple(node.parts) in undecided else "stuck"
            out.append(f"<h3>{html.escape(', '.join(node.parts))}: {what}</h3>")
            continue
        if number == 0:
            continue
        groups = " | ".join(", ".join(g) for g in node.groups())
        moves = by_separation[number]
        what = html.escape(f"separation {number}: {groups} ({_plural(len(moves), 'move')})")
        out.append(f"<h3>{what}</h3>")
        out.append("<ol>")
        for k, step in moves:
            out.append(f'<li data-frame="{k}" value="{step.index}">{html.escape(step.text)}</li>')
        out.append("</ol>")
    for group in plan.stuck:
        if tuple(group) not in named:
            what = "undecided" if tuple(group) in undecided else "stuck (proved interlocked)"
            out.append(f"<h3>{html.escape(', '.join(group))}: {what}</h3>")
    if not poses.steps:
        out.append("<p>no moves</p>")
    return "\n".join(out)


def plan_html(
    assembly: Assembly,
    plan: Plan,
    *,
    max_triangles: int | None = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> str:
    """The HTML page of ``plan`` on ``assembly`` (see the module docstring).

    Parameters
    ----------
    assembly : Assembly
        Planar or 3D.
    plan : Plan
        A plan of ``assembly``; one without a tree shows the assembly with no move.
    max_triangles : int or None
        3D: most triangles drawn, all parts together (default
        :data:`~assemblyplan.viz.solids.MAX_TRIANGLES`); it shrinks further when the moving
        parts would write more than :data:`FRAME_NUMBERS` coordinates in all the frames.
    tol : Tolerance
        As for :func:`assemblyplan.viz.solids.solids` and
        :func:`assemblyplan.viz.shapes.outline`.

    Returns
    -------
    str
        The page, plotly.js inline.

    Raises
    ------
    ImportError
        plotly is missing (with the install hint).
    InputError
        The assembly is neither planar nor 3D, ``max_triangles`` is not a positive whole
        number, or the plan does not fit the assembly
        (:func:`~assemblyplan.viz.poses.plan_poses`).
    """
    try:
        import plotly.io as pio
    except ImportError as exc:
        raise ImportError(INSTALL_HINT) from exc
    from assemblyplan.viz.solids import MAX_TRIANGLES

    if assembly.dimension not in (2, 3):
        raise InputError(
            f"the HTML view shows 2D and 3D assemblies; {assembly.name!r} is {assembly.dimension}D"
        )
    if max_triangles is None:
        max_triangles = MAX_TRIANGLES
    if isinstance(max_triangles, bool) or not isinstance(max_triangles, int) or max_triangles < 1:
        raise InputError(f"max_triangles must be a positive whole number; got {max_triangles!r}")
    poses = plan_poses(assembly, plan)
    figure = _Figure(assembly, _shapes(assembly, tol, max_triangles), poses)
    frames_needed = len(poses.offsets)
    per_frame = figure.numbers_per_frame()
    if assembly.dimension == 3 and per_frame * frames_needed > FRAME_NUMBERS:
        fewer = int(max_triangles * FRAME_NUMBERS / (per_frame * frames_needed))
        figure = _Figure(assembly, _shapes(assembly, tol, max(fewer, 1)), poses)
        per_frame = figure.numbers_per_frame()
    between = between_frames(per_frame, len(poses.steps))
    fig = {
        "data": figure.traces(),
        "layout": figure.layout(),
        "frames": figure.frames(between),
    }
    div = pio.to_html(
        fig,
        include_plotlyjs=True,
        full_html=False,
        div_id="plan-plot",
        auto_play=False,
        validate=False,
        default_width="100%",
        default_height="86vh",
        post_script=_SCRIPT,
        config={"responsive": True, "displaylogo": False},
    )
    return _page(assembly, plan, poses, div)


def _page(assembly: Assembly, plan: Plan, poses: Poses, div: str) -> str:
    steps = poses.steps
    count = len({s.separation for s in steps})
    verified = "verified" if plan.verified else "not verified"
    about = (
        f"{_plural(len(assembly.parts), 'part')}, base {assembly.base}: {plan.verdict.value}; "
        f"{_plural(len(steps), 'move')} in {_plural(count, 'separation')}; {verified}"
    )
    name = html.escape(assembly.name)
    return "\n".join(
        [
            "<!DOCTYPE html>",
            '<html lang="en">',
            "<head>",
            '<meta charset="utf-8">',
            f"<title>{name}: disassembly plan</title>",
            f"<style>{_STYLE}</style>",
            "</head>",
            "<body>",
            f"<header><h1>{name}</h1><p>{html.escape(about)}</p></header>",
            "<main>",
            f"<aside>{_move_list(plan, poses)}</aside>",
            f'<div id="plot">{div}</div>',
            "</main>",
            "</body>",
            "</html>",
        ]
    )
