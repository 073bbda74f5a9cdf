"""Pictures of plans: GIF and storyboard files, the motion they show, and their error cases.

Besides the files, the figures themselves are looked at (``figures`` records every figure
:func:`animate` makes): where the base is drawn, what the view holds, where removed parts are
put and their labels, how many panels a storyboard has and what they say.
"""

from __future__ import annotations

import itertools
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import plan as make_plan_of
from assemblyplan.errors import InputError
from assemblyplan.io import load
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part
from assemblyplan.viz import animate, draw_assembly
from assemblyplan.viz.frame import spread_labels
from assemblyplan.viz.layout import layout, put_aside
from assemblyplan.viz.timeline import ESCAPE_MARGIN, MAX_PANELS, build_segments, make_timeline

pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")
ImageSequence = pytest.importorskip("PIL.ImageSequence")

DPI = 40
Z = (0.0, 0.0)
NAMES = ("frame", "peg", "side")
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def example(name, method="translational"):
    """An example assembly and its plan (planned here)."""
    asm = load(EXAMPLES / name)
    return asm, make_plan_of(asm, method, time_limit=60)


def panel_titles(fig):
    """The panels' titles of a storyboard figure (every text but the assembly's name)."""
    return [t.get_text() for t in fig.texts if t.get_text() != fig.get_suptitle()]


def bar(name, y, x0=0.0, x1=3.0):
    return planar_part(name, [[x0, y], [x1, y], [x1, y + 1], [x0, y + 1]])


def u_frame():
    """A U-shaped frame (with a window) holding a peg in its slot, and a block on its right."""
    frame = planar_part(
        "frame",
        [[0, 0], [6, 0], [6, 4], [3, 4], [3, 1], [1, 1], [1, 4], [0, 4]],
        [[[4, 1.5], [5, 1.5], [5, 2.5], [4, 2.5]]],
    )
    peg = planar_part("peg", [[1, 1], [3, 1], [3, 3], [1, 3]])
    side = planar_part("side", [[6, 0], [8, 0], [8, 2], [6, 2]])
    return make_assembly("U-frame", 2, [frame, peg, side])


def path_plan():
    """Two waypoints (peg up, side right by half a unit), then all three escape."""
    start = dict.fromkeys(NAMES, Z)
    moved = {"frame": Z, "peg": (0.0, 0.5), "side": (0.5, 0.0)}
    escape = {"frame": Z, "peg": (0.0, 1.0), "side": (1.0, 0.0)}
    return Plan("disassemblable", PlanNode(NAMES, (start, moved), escape), verified=True)


def tree_plan():
    """Peg and side leave upward together; the child then takes them apart (side right)."""
    child = PlanNode(("peg", "side"), ({"peg": Z, "side": Z},), {"peg": Z, "side": (1.0, 0.0)})
    escape = {"frame": Z, "peg": (0.0, 1.0), "side": (0.0, 1.0)}
    root = PlanNode(NAMES, (dict.fromkeys(NAMES, Z),), escape, (child,))
    return Plan("disassemblable", root, verified=True)


def gif_frames(path):
    with Image.open(path) as im:
        assert im.format == "GIF"
        size, n = im.size, im.n_frames
        frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(im)]
    return size, n, frames


@pytest.mark.parametrize("make_plan", [path_plan, tree_plan], ids=["path", "tree"])
def test_gif_shows_the_motion(tmp_path, make_plan):
    target = tmp_path / "plan.gif"
    out = animate(u_frame(), make_plan(), target, fps=10, seconds=2, dpi=DPI)
    assert out == target and out.is_file()
    (width, height), n, frames = gif_frames(out)
    assert n > 10
    assert width == 6 * DPI and height % 2 == 0 and 0.4 * width < height < 2 * width
    changed = np.any(frames[0] != frames[-1], axis=2).mean()
    assert changed > 0.01, "the first and last frame should differ where parts moved"


@pytest.mark.parametrize("make_plan", [path_plan, tree_plan], ids=["path", "tree"])
def test_storyboard_has_a_panel_per_step(tmp_path, make_plan, figures):
    out = animate(u_frame(), make_plan(), tmp_path / "board.png", dpi=DPI)
    with Image.open(out) as im:
        assert im.format == "PNG"
        im.load()
        width, height = im.size
    assert width > height > 0  # three panels in a row
    keys = make_timeline(u_frame(), make_plan(), fps=20, seconds=4).key_frames()
    assert len(keys) == 3  # two steps and the end
    assert keys[-1].label == "end" and not keys[-1].faded and not keys[-1].arrows
    assert [k.time for k in keys] == sorted(k.time for k in keys)
    (fig,) = figures
    assert len(fig.axes) == 3
    titles = panel_titles(fig)
    assert [t.split("\n")[1].split(":")[0] for t in titles] == ["step 1/2", "step 2/2", "end"]


def shuttle(moves):
    """A block on a long bar that slides ``moves`` times to and fro, then lifts off."""
    asm = make_assembly("shuttle", 2, [bar("rail", 0, 0, 10), bar("block", 1, 0, 1)])
    path = tuple({"rail": Z, "block": (float(i % 2), 0.0)} for i in range(moves + 1))
    node = PlanNode(("rail", "block"), path, {"rail": Z, "block": (0.0, 1.0)})
    return asm, Plan("disassemblable", node)


def tower(n):
    """``n`` bars stacked on the base, taken off one by one from the top (n - 1 separations)."""
    names = [f"b{i:02d}" for i in range(n)]
    asm = make_assembly("tower", 2, [bar(name, i) for i, name in enumerate(names)])
    node = None
    for k in range(2, n + 1):  # the node of the k lowest bars lifts its top bar off
        kept = names[:k]
        escape = {m: ((0.0, 1.0) if m == kept[-1] else Z) for m in kept}
        node = PlanNode(tuple(kept), (dict.fromkeys(kept, Z),), escape, (node,) if node else ())
    return asm, Plan("disassemblable", node)


def step_numbers(label):
    """The step numbers a panel's title covers (``step 3/9`` or ``steps 3-5/9``)."""
    head = label.split(":")[0].split()[1]
    first, _, last = head.split("/")[0].partition("-")
    return list(range(int(first), int(last or first) + 1))


@pytest.mark.parametrize("moves", [3, MAX_PANELS - 2, MAX_PANELS - 1, 60])
def test_a_storyboard_shows_every_move(moves, tmp_path, figures):
    asm, plan = shuttle(moves)
    keys = make_timeline(asm, plan, fps=20, seconds=4).key_frames()
    steps = moves + 1  # the moves and the escape
    if steps + 1 <= MAX_PANELS:  # a panel per step, and the end
        assert len(keys) == steps + 1
        assert [step_numbers(k.label) for k in keys[:-1]] == [[i] for i in range(1, steps + 1)]
    else:  # one separation: one panel listing its steps, and the end
        assert len(keys) == 2
        assert step_numbers(keys[0].label) == list(range(1, steps + 1))
        assert keys[0].label.count("move block") == moves
        assert [name for name, _ in keys[0].trails] == ["block"]
    animate(asm, plan, tmp_path / "board.png", dpi=DPI)
    (fig,) = figures
    assert len(fig.axes) == len(keys)
    rows = {round(ax.get_position().y0, 6) for ax in fig.axes}
    assert len(rows) == math.ceil(len(keys) / 6)


def test_a_storyboard_of_many_separations_shares_panels(tmp_path, figures):
    asm, plan = tower(40)  # 39 separations of one step each
    keys = make_timeline(asm, plan, fps=20, seconds=4).key_frames()
    assert len(keys) == MAX_PANELS and keys[-1].label == "end"
    covered = [n for k in keys[:-1] for n in step_numbers(k.label)]
    assert covered == list(range(1, 40))  # every step, each in one panel, in order
    animate(asm, plan, tmp_path / "tower.png", dpi=DPI)
    (fig,) = figures
    assert len(fig.axes) == MAX_PANELS
    assert len({round(ax.get_position().y0, 6) for ax in fig.axes}) == MAX_PANELS // 6


def test_tree_motion_is_continuous_and_child_is_played_where_it_was_put():
    asm = u_frame()
    segments = build_segments(asm, tree_plan())
    assert [s.kind for s in segments] == ["escape", "park", "escape", "park"]
    for before, after in itertools.pairwise(segments):
        for name in asm.names:
            np.testing.assert_allclose(after.start[name], before.end[name])
    lift, aside, split, done = segments
    assert done.active == {"peg", "side"} and set(done.end) == set(asm.names)
    assert lift.end["peg"][1] > 0 and lift.end["peg"][0] == 0
    np.testing.assert_allclose(lift.end["peg"], lift.end["side"])  # they leave together
    shift = aside.end["peg"] - lift.end["peg"]
    np.testing.assert_allclose(aside.end["side"] - lift.end["side"], shift)  # put aside as one
    assert split.active == {"peg", "side"} and split.node == "peg+side"
    np.testing.assert_allclose(split.end["peg"], aside.end["peg"])  # the child's anchor stays
    assert split.end["side"][0] > aside.end["side"][0]  # the side leaves it to the right
    assert split.end["side"][1] == aside.end["side"][1]
    for s in segments:
        np.testing.assert_allclose(s.end["frame"], 0.0)  # the base never moves


def test_escape_clears_the_groups_bounding_boxes():
    asm = u_frame()
    escape = next(s for s in build_segments(asm, path_plan()) if s.kind == "escape")
    boxes = {n: asm.part(n).bounds + escape.end[n] for n in asm.names}
    margin = ESCAPE_MARGIN * asm.scale
    for a, b, room in [("frame", "peg", margin), ("frame", "side", margin), ("peg", "side", 0)]:
        room = room or margin / 4  # groups that leave are clear of the base, and of each other
        gap = np.maximum(boxes[b][0] - boxes[a][1], boxes[a][0] - boxes[b][1])
        assert gap.max() >= room - 1e-9, (a, b, gap)


def test_a_fast_group_stops_when_clear_and_the_plan_motion_is_kept_until_then():
    asm, plan = example("fig8-four-hands.json", "mhanded")
    escape = next(s for s in build_segments(asm, plan) if s.kind == "escape")
    velocity = {n: np.asarray(plan.tree.escape[n], dtype=float) for n in asm.names}
    stops = {n: escape.until.get(n, 1.0) for n in asm.names if n != asm.base}
    assert min(stops.values()) < 1.0 == max(stops.values())  # the fast ones stop first
    moved = {n: escape.end[n] - escape.start[n] for n in stops}
    for n, m in moved.items():  # each along its own velocity (the hub's is 0)
        v = velocity[n]
        assert abs(m[0] * v[1] - m[1] * v[0]) < 1e-9 * np.linalg.norm(m) * np.linalg.norm(v)
    for s in (0.1, 0.5, 0.9):  # before a group stops, all move with the plan's velocities
        at = escape.at(s)
        moving = [n for n in stops if s <= stops[n]]
        times = {n: float(np.linalg.norm(at[n]) / np.linalg.norm(velocity[n])) for n in moving}
        assert max(times.values()) - min(times.values()) < 1e-9 * max(times.values())
    assert max(np.linalg.norm(m) for m in moved.values()) < asm.scale  # nobody flies off


def test_first_frame_has_arrows_of_the_moving_groups():
    tl = make_timeline(u_frame(), path_plan(), fps=10, seconds=2)
    moving = sorted(g for group, _ in tl.start_frame().arrows for g in group)
    assert moving == ["peg", "side"]
    escape_arrows = tl.key_frames()[1].arrows  # the pose before the escape
    directions = {g: tuple(np.sign(v)) for group, v in escape_arrows for g in group}
    assert directions == {"peg": (0.0, 1.0), "side": (1.0, 0.0)}


def test_mp4(tmp_path):
    if shutil.which("ffmpeg") is None:
        pytest.skip("ffmpeg is not installed")
    out = animate(u_frame(), path_plan(), tmp_path / "plan.mp4", fps=5, seconds=1, dpi=DPI)
    assert out.stat().st_size > 0


def test_mp4_without_ffmpeg_is_input_error(tmp_path, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(InputError, match=r"ffmpeg is needed for \.mp4.*\.gif or \.png"):
        animate(u_frame(), path_plan(), tmp_path / "plan.mp4")
    assert not (tmp_path / "plan.mp4").exists()


def test_bad_suffix_lists_the_supported_ones(tmp_path):
    with pytest.raises(InputError, match=r"'\.svg'; use one of \.gif, \.mp4, \.png"):
        animate(u_frame(), path_plan(), tmp_path / "plan.svg")


def test_3d_is_drawn_and_other_dimensions_are_input_errors(tmp_path):
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    moved = cube + np.array([1.0, 0.0, 0.0])
    asm = make_assembly("cubes", 3, [Part("A", 3, (cube,)), Part("B", 3, (moved,))])
    zero = {"A": (0.0, 0.0, 0.0), "B": (0.0, 0.0, 0.0)}
    plan = Plan("disassemblable", PlanNode(("A", "B"), (zero,), {"A": zero["A"], "B": (1, 0, 0)}))
    assert animate(asm, plan, tmp_path / "cubes.png", dpi=DPI).is_file()
    assert draw_assembly(asm).name == "3d"
    for dim in (1, 4):
        parts = (Part("A", dim, (np.eye(dim + 1, dim),)), Part("B", dim, (np.eye(dim + 1, dim),)))
        odd = Assembly(f"{dim}d", dim, parts, "A", _index={"A": 0, "B": 1})
        message = rf"pictures are made of 2D and 3D assemblies; '{dim}d' is {dim}D"
        with pytest.raises(InputError, match=message):
            animate(odd, plan, tmp_path / "odd.gif")
        with pytest.raises(InputError, match=message):
            draw_assembly(odd)
    assert not (tmp_path / "odd.gif").exists()


def test_plan_naming_unknown_parts_is_input_error(tmp_path):
    plan = Plan("disassemblable", PlanNode(("frame", "lid"), ({"frame": Z, "lid": Z},)))
    with pytest.raises(InputError, match=r"plan\.tree\.parts.*\['lid'\]"):
        animate(u_frame(), plan, tmp_path / "plan.png")


def test_missing_folder_and_bad_numbers(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        animate(u_frame(), path_plan(), tmp_path / "no" / "plan.gif")
    with pytest.raises(InputError, match="fps must be a positive whole number"):
        animate(u_frame(), path_plan(), tmp_path / "plan.gif", fps=0)
    with pytest.raises(InputError, match="seconds must be a positive number"):
        animate(u_frame(), path_plan(), tmp_path / "plan.gif", seconds=float("nan"))


def test_plan_without_tree_gives_still_pictures(tmp_path):
    plan = Plan("interlocked", None, stuck=(NAMES,))
    png = animate(u_frame(), plan, tmp_path / "still.png", dpi=DPI)
    gif = animate(u_frame(), plan, tmp_path / "still.gif", fps=5, seconds=1, dpi=DPI)
    assert png.is_file()
    _, _, frames = gif_frames(gif)
    assert all(np.array_equal(frames[0], f) for f in frames)


def test_missing_matplotlib_names_the_extra(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(ImportError, match=r"pip install 'assemblyplan\[viz\]'"):
        animate(u_frame(), path_plan(), tmp_path / "plan.png")
    with pytest.raises(ImportError, match=r"install the viz extra"):
        draw_assembly(u_frame())


def test_draw_assembly_snapshot(tmp_path):
    from matplotlib.path import Path

    asm = u_frame()
    ax = draw_assembly(asm, offsets={"peg": (0.0, 3.0)})
    assert sorted(t.get_text() for t in ax.texts) == ["frame (base)", "peg", "side"]
    frame_patch = ax.patches[0]
    assert frame_patch.get_hatch() == "///"
    assert list(frame_patch.get_path().codes).count(Path.MOVETO) == 2  # outline and window
    assert len({p.get_facecolor() for p in ax.patches}) == 3
    assert ax.get_ylim()[1] >= 6.0 and not ax.get_xticks().size
    ax.figure.savefig(tmp_path / "snap.png")
    with Image.open(tmp_path / "snap.png") as im:
        assert im.size[0] > 0
    with pytest.raises(InputError, match="lid"):
        draw_assembly(asm, offsets={"lid": (0.0, 0.0)})


# -- the base stays, the view is framed on the assembly, removed parts lie apart ------------


def test_the_base_stays_fixed_in_every_picture(tmp_path, figures):
    asm, plan = example("stack-3.json")  # its plan moves the base away from the bars
    assert np.any(plan.tree.escape[asm.base])
    tl = make_timeline(asm, plan, fps=10, seconds=2)
    for frame in [*tl.frames(), *tl.key_frames()]:
        np.testing.assert_array_equal(frame.offsets[asm.base], 0.0)
    assert any(np.any(f.offsets["bar1"]) for f in tl.frames())  # the others do move
    from assemblyplan.viz.draw import Scene
    from assemblyplan.viz.frame import new_figure

    ax = new_figure(4, 3, DPI).add_subplot()
    scene = Scene(ax, asm)
    corner = asm.part(asm.base).bounds[0]
    drawn = set()
    for frame in tl.frames():
        scene.update(frame.offsets, frame.faded, frame.arrows)
        transform = scene.patches[asm.base].get_transform() - ax.transData
        drawn.add(tuple(np.round(transform.transform(corner), 9)))
    assert drawn == {tuple(corner)}
    animate(asm, plan, tmp_path / "stack.png", dpi=DPI)
    (fig,) = figures
    for ax in fig.axes:  # every panel draws the base's outline where the file has it
        base = next(p for p in ax.patches if p.get_hatch())
        shift = base.get_transform() - ax.transData
        np.testing.assert_allclose(shift.transform(corner), corner)


@pytest.mark.parametrize("suffix", [".png", ".gif"])
def test_the_view_is_framed_on_the_assembly(tmp_path, figures, suffix):
    asm, plan = example("fig8-four-hands.json", "mhanded")  # one hand 8 times faster
    animate(asm, plan, tmp_path / f"hands{suffix}", fps=5, seconds=2, dpi=DPI)
    (fig,) = figures
    lo, hi = asm.bounds
    for ax in fig.axes:
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        assert (hi[0] - lo[0]) / (x1 - x0) > 0.3 and (hi[1] - lo[1]) / (y1 - y0) > 0.3
        assert x0 < lo[0] and hi[0] < x1 and y0 < lo[1] and hi[1] < y1


def boxes_apart(a, b, room=0.0):
    """Whether two ``(2, D)`` boxes are at least ``room`` apart along some axis."""
    return bool(np.any(np.maximum(b[0] - a[1], a[0] - b[1]) >= room))


def test_removed_parts_are_put_aside_apart_on_the_side_they_left_by():
    asm, plan = example("fig8-four-hands.json", "mhanded")
    lay = layout(plan, {p.name: p.bounds for p in asm.parts}, asm.base)
    assert [r.parts for r in lay.removals] == [("P1",), ("P2",), ("P3",), ("P4",)]
    boxes = [lay.centre] + [r.box for r in lay.removals]
    for i, j in itertools.combinations(range(len(boxes)), 2):
        assert boxes_apart(boxes[i], boxes[j], lay.gap / 2 - 1e-9), (i, j)
    for r in lay.removals:  # the part is drawn in its place
        (name,) = r.parts
        part = asm.part(name).bounds + r.offsets[name]
        assert np.all(part[0] >= r.box[0] - 1e-9) and np.all(part[1] <= r.box[1] + 1e-9)
        side = np.flatnonzero(r.direction)[0]  # each hand leaves along one axis
        middle = (r.box[0] + r.box[1]) / 2 - (lay.centre[0] + lay.centre[1]) / 2
        assert np.sign(middle[side]) == np.sign(r.direction[side]), name
    again = layout(plan, {p.name: p.bounds for p in asm.parts}, asm.base)  # pure
    for a, b in zip(lay.removals, again.removals, strict=True):
        np.testing.assert_array_equal(a.box, b.box)


def crowd(n):
    """A base and ``n`` small pegs in a row on it, all lifted off one after another."""
    parts = [bar("base", 0, 0, 2 * n)] + [bar(f"peg{i}", 1, 2 * i, 2 * i + 0.5) for i in range(n)]
    asm = make_assembly("crowd", 2, parts)
    node = None
    for k in range(1, n + 1):  # peg(k-1) leaves the node of the base and pegs 0..k-1
        kept = ["base"] + [f"peg{i}" for i in range(k)]
        escape = {m: ((0.0, 1.0) if m == kept[-1] else Z) for m in kept}
        node = PlanNode(tuple(kept), (dict.fromkeys(kept, Z),), escape, (node,) if node else ())
    return asm, Plan("disassemblable", node)


@pytest.mark.parametrize(
    "make", [lambda: example("fig8-four-hands.json", "mhanded"), lambda: crowd(12)]
)
def test_labels_of_parts_put_aside_do_not_overlap(tmp_path, figures, make):
    asm, plan = make()
    animate(asm, plan, tmp_path / "end.png", dpi=DPI)
    fig = figures[0]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    last = fig.axes[-1]  # the end: every part put aside, nothing faded
    boxes = {t.get_text(): t.get_window_extent(renderer) for t in last.texts}
    assert set(boxes) == {f"{asm.base} (base)", *(n for n in asm.names if n != asm.base)}
    for (a, box_a), (b, box_b) in itertools.combinations(boxes.items(), 2):
        assert not box_a.overlaps(box_b), (a, b)


def test_put_aside_prefers_the_side_the_group_left_by():
    unit = np.array([[0.0, 0.0], [1.0, 1.0]])
    for direction in ([1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]):
        u = np.array(direction)
        shift = put_aside([unit], unit, u, (0, 1), 0.25)
        placed = unit + shift
        assert boxes_apart(unit, placed, 0.25 - 1e-12)
        assert ((placed[0] + placed[1]) / 2 - 0.5) @ u > 0, direction


def test_spread_labels_keeps_labels_apart():
    points = np.zeros((8, 2))  # eight labels at one point
    sizes = np.full((8, 2), [20.0, 8.0])
    shifts = spread_labels(points, sizes)
    boxes = [(p - s / 2, p + s / 2) for p, s in zip(points + shifts, sizes, strict=True)]
    for (lo_a, hi_a), (lo_b, hi_b) in itertools.combinations(boxes, 2):
        assert np.any(lo_a >= hi_b) or np.any(lo_b >= hi_a)
    assert np.all(shifts[0] == 0)  # the first keeps its place


# -- a plan in which nothing moves --------------------------------------------------------


def test_an_interlocked_storyboard_is_one_panel_naming_the_stuck_parts(tmp_path, figures):
    asm, plan = example("ring-interlocked.json")
    assert plan.verdict == "interlocked" and plan.tree is not None
    keys = make_timeline(asm, plan, fps=20, seconds=4).key_frames()
    assert len(keys) == 1
    assert keys[0].label == "interlocked: no part moves; stuck: ring+peg"
    animate(asm, plan, tmp_path / "ring.png", dpi=DPI)
    (fig,) = figures
    assert len(fig.axes) == 1 and panel_titles(fig) == [keys[0].label]
