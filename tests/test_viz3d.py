"""3D pictures of plans: GIF and storyboard files, the faces drawn, the motion, and error cases.

The assembly: a box with an open-top cavity (the base, five slabs), a cube in the cavity that
leaves upward, and a cube beside the box that leaves sideways. The plan is built by hand: a
two-waypoint path lifts the inner cube, it escapes upward, and a child takes the outer cube
off the box.
"""

from __future__ import annotations

import itertools
import shutil

import numpy as np
import pytest

from assemblyplan.errors import InputError
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, make_assembly
from assemblyplan.viz import animate, draw_assembly
from assemblyplan.viz.draw3d import VIEW, picture_plane, screen_axes
from assemblyplan.viz.layout import layout
from assemblyplan.viz.solids import solid
from assemblyplan.viz.timeline import ESCAPE_MARGIN, build_segments, make_timeline

pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")
ImageSequence = pytest.importorskip("PIL.ImageSequence")

DPI = 30
Z = (0.0, 0.0, 0.0)
NAMES = ("box", "peg", "side")
TRIAD = ["x", "y", "z"]


def block(lo, hi):
    """The 8 corners of the axis-aligned box ``lo``-``hi``."""
    return np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )


def slabs():
    """A 4 x 4 x 4 box with a 2 x 2 x 3 cavity open at the top, as five convex slabs."""
    return (
        block((0, 0, 0), (4, 4, 1)),  # floor
        block((0, 0, 1), (1, 4, 4)),  # walls at x = 0 and x = 4 (full depth)
        block((3, 0, 1), (4, 4, 4)),
        block((1, 0, 1), (3, 1, 4)),  # walls at y = 0 and y = 4 (between them)
        block((1, 3, 1), (3, 4, 4)),
    )


def assembly():
    box = Part("box", 3, slabs())
    peg = Part("peg", 3, (block((1.5, 1.5, 1), (2.5, 2.5, 2)),))
    side = Part("side", 3, (block((4, 0, 0), (5, 1, 1)),))
    return make_assembly("cavity", 3, [box, peg, side])


def hand_plan():
    """Lift the peg (two waypoints), it escapes upward; the child slides the side off the box."""
    lifted = {"box": Z, "peg": (0.0, 0.0, 1.5), "side": Z}
    escape = {"box": Z, "peg": (0.0, 0.0, 1.0), "side": Z}
    child = PlanNode(("box", "side"), ({"box": Z, "side": Z},), {"box": Z, "side": (1.0, 0, 0)})
    root = PlanNode(NAMES, (dict.fromkeys(NAMES, Z), lifted), escape, (child,))
    return Plan("disassemblable", root)


def gif_frames(path):
    with Image.open(path) as im:
        assert im.format == "GIF"
        size, n = im.size, im.n_frames
        frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(im)]
    return size, n, frames


def area(ring):
    """Area of a planar 3D polygon (Newell's formula)."""
    return 0.5 * float(np.linalg.norm(np.cross(ring, np.roll(ring, -1, axis=0)).sum(axis=0)))


def test_gif_shows_the_motion(tmp_path):
    target = tmp_path / "cavity.gif"
    out = animate(assembly(), hand_plan(), target, fps=10, seconds=2, dpi=DPI)
    assert out == target and out.is_file()
    (width, height), n, frames = gif_frames(out)
    assert n > 10
    assert width == 6 * DPI and height % 2 == 0 and 0.4 * width < height < 2 * width
    changed = np.any(frames[0] != frames[-1], axis=2).mean()
    assert changed > 0.01, "the first and last frame should differ where parts moved"
    distinct = {f.tobytes() for f in frames}
    assert len(distinct) > 8, "the motion frames should differ from each other"


def test_storyboard_is_a_png(tmp_path):
    out = animate(assembly(), hand_plan(), tmp_path / "board.png", dpi=DPI)
    with Image.open(out) as im:
        assert im.format == "PNG"
        im.load()
        pixels = np.asarray(im.convert("RGB"))
    height, width, _ = pixels.shape
    assert width > height > 0  # four panels in one row
    assert (pixels.min(axis=2) < 128).mean() > 0.005, "the panels should show dark edges"
    keys = make_timeline(assembly(), hand_plan(), fps=20, seconds=4).key_frames()
    assert [k.label for k in keys] == [
        "step 1/3: move peg +z",
        "step 2/3: separate box+side | peg",
        "step 3/3: separate box | side",  # the box keeps the base: played in place
        "end",
    ]
    assert keys[2].faded == {"peg"} and not keys[-1].faded and not keys[-1].arrows


def test_view_changes_the_picture_and_is_checked(tmp_path):
    default = animate(assembly(), hand_plan(), tmp_path / "a.png", dpi=DPI)
    other = animate(assembly(), hand_plan(), tmp_path / "b.png", dpi=DPI, view=(60, 20))
    with Image.open(default) as a, Image.open(other) as b:
        assert a.size != b.size or np.any(np.asarray(a) != np.asarray(b))
    with pytest.raises(InputError, match=r"view must be \(elevation, azimuth\)"):
        animate(assembly(), hand_plan(), tmp_path / "c.png", view=(25.0, float("inf")))
    with pytest.raises(InputError, match="view must be"):
        animate(assembly(), hand_plan(), tmp_path / "c.png", view="top")


def test_faces_are_the_boundary_of_the_union():
    shell = solid(assembly().part("box"))
    # bottom, 4 outer sides, the rim (a ring), the cavity floor and its 4 walls
    assert len(shell.faces) == 11
    assert sorted(len(face) for face in shell.faces) == [1] * 10 + [2]
    assert all(len(ring) == 4 for face in shell.faces for ring in face)  # no split quads
    for face, normal in zip(shell.faces, shell.normals, strict=True):
        heights = np.concatenate(face) @ normal
        np.testing.assert_allclose(heights, heights[0], atol=1e-12)  # planar
    surface = sum(area(f[0]) - sum(area(h) for h in f[1:]) for f in shell.faces)
    assert surface == pytest.approx(6 * 16 - 4 + 4 + 4 * 6)  # outside, rim hole, cavity
    assert shell.volume == pytest.approx(64 - 12)
    inside = np.all((shell.label_point >= [0, 0, 0]) & (shell.label_point <= [4, 4, 1]))
    assert inside, "the shell's label sits in its floor, not in the cavity"
    cube = solid(assembly().part("peg"))
    assert len(cube.faces) == 6 and all(len(f) == 1 and len(f[0]) == 4 for f in cube.faces)
    np.testing.assert_allclose(cube.label_point, [2.0, 2.0, 1.5])


def test_motion_is_continuous_and_escapes_clear_in_3d():
    asm = assembly()
    segments = build_segments(asm, hand_plan())
    assert [s.kind for s in segments] == ["move", "escape", "park", "escape", "park"]
    for before, after in itertools.pairwise(segments):
        for name in asm.names:
            np.testing.assert_allclose(after.start[name], before.end[name])
    for s in segments:
        np.testing.assert_allclose(s.end["box"], 0.0)  # the base never moves
    margin = ESCAPE_MARGIN * asm.scale
    for escape, (a, b) in [(segments[1], ("box", "peg")), (segments[3], ("box", "side"))]:
        lo_a, hi_a = asm.part(a).bounds + escape.end[a]
        lo_b, hi_b = asm.part(b).bounds + escape.end[b]
        gap = np.maximum(lo_b - hi_a, lo_a - hi_b)
        assert gap.max() >= margin - 1e-9, (a, b, gap)
    assert segments[1].end["peg"][2] > 1.5 and segments[3].end["side"][0] > 0
    tl = make_timeline(asm, hand_plan(), fps=10, seconds=2)
    arrows = tl.start_frame().arrows
    assert [group for group, _ in arrows] == [("peg",)]
    assert tuple(np.sign(arrows[0][1])) == (0.0, 0.0, 1.0)


def test_draw_assembly_in_3d(tmp_path):
    asm = assembly()
    ax = draw_assembly(asm, offsets={"peg": (0.0, 0.0, 4.0)}, faded=["side"], view=(30, -50))
    assert ax.name == "3d" and (ax.elev, ax.azim) == (30.0, -50.0)
    assert sorted(t.get_text() for t in ax.texts) == ["box (base)", "peg", "side", *TRIAD]
    assert np.ptp(ax.get_zlim()) >= 6.0  # the lifted peg's height is in view
    ax.figure.savefig(tmp_path / "snap.png", dpi=DPI)
    with Image.open(tmp_path / "snap.png") as im:
        assert im.size[0] > 0
    with pytest.raises(InputError, match=r"offsets of \['peg'\] must have 3 numbers"):
        draw_assembly(asm, offsets={"peg": (0.0, 1.0)})
    from matplotlib.figure import Figure

    with pytest.raises(InputError, match="3D Axes"):
        draw_assembly(asm, ax=Figure().add_subplot())


def test_flat_piece_is_input_error(tmp_path):
    """The pictures check pieces themselves (an Assembly built without make_assembly)."""
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    parts = (Part("sheet", 3, (square,)), Part("peg", 3, (block(Z, (1, 1, 1)),)))
    asm = Assembly("flat", 3, parts, "sheet", _index={"sheet": 0, "peg": 1})
    plan = Plan("disassemblable", PlanNode(("sheet", "peg"), ({"sheet": Z, "peg": Z},)))
    with pytest.raises(InputError, match=r"part 'sheet': piece 0 is flat"):
        animate(asm, plan, tmp_path / "flat.png", dpi=DPI)
    assert not (tmp_path / "flat.png").exists()


def test_mp4(tmp_path):
    if shutil.which("ffmpeg") is None:
        pytest.skip("ffmpeg is not installed")
    out = animate(assembly(), hand_plan(), tmp_path / "cavity.mp4", fps=5, seconds=1, dpi=DPI)
    assert out.stat().st_size > 0


# -- the axis triad, the base held fixed, removed parts apart on the screen ------------------


def triad_arms(ax):
    """The triad's letters and the direction of its arms on the screen, ``{letter: (dx, dy)}``."""
    letters = [t for t in ax.texts if t.get_text() in TRIAD]
    arms = {}
    for text, line in zip(letters, ax.lines[: len(letters)], strict=True):
        (x0, y0), (x1, y1) = ax.transAxes.transform(line.get_xydata())
        arms[text.get_text()] = np.array([x1 - x0, y1 - y0])
    return arms


@pytest.mark.parametrize("suffix", [".png", ".gif"])
def test_every_3d_picture_has_an_axis_triad(tmp_path, figures, suffix):
    animate(assembly(), hand_plan(), tmp_path / f"cavity{suffix}", fps=5, seconds=1, dpi=DPI)
    (fig,) = figures
    assert fig.axes
    right, up = screen_axes(VIEW)
    for ax in fig.axes:
        arms = triad_arms(ax)
        assert sorted(arms) == TRIAD
        for k, letter in enumerate(TRIAD):  # each arm as the camera sees that axis
            expected = np.array([right[k], up[k]])
            seen = arms[letter] / np.linalg.norm(arms[letter])
            np.testing.assert_allclose(seen, expected / np.linalg.norm(expected), atol=1e-6)
    ax = draw_assembly(assembly(), view=(60, 20))
    assert sorted(triad_arms(ax)) == TRIAD


def test_the_base_stays_fixed_in_3d(tmp_path):
    asm = assembly()
    moving_base = {"box": (0.0, 0.0, -1.0), "peg": Z, "side": (0.0, 0.0, -1.0)}
    child = PlanNode(("box", "side"), ({"box": Z, "side": Z},), {"box": (-1.0, 0, 0), "side": Z})
    plan = Plan(
        "disassemblable", PlanNode(NAMES, (dict.fromkeys(NAMES, Z),), moving_base, (child,))
    )
    tl = make_timeline(asm, plan, fps=10, seconds=2)
    for frame in [*tl.frames(), *tl.key_frames()]:
        np.testing.assert_array_equal(frame.offsets["box"], 0.0)
    ends = [s.end for s in tl.segments if s.kind == "escape"]
    assert ends[0]["peg"][2] > 0 and ends[1]["side"][0] > 0  # the others leave it instead


def pegs(n, width=1.0):
    """A slab with ``n`` pegs on it, all lifted off at once (one-shot, m-handed style)."""
    slab = Part("slab", 3, (block((0, 0, 0), (2 * n, 2, 1)),))
    parts = [slab] + [
        Part(f"p{i}", 3, (block((2 * i, 0.5, 1), (2 * i + width, 1.5, 3)),)) for i in range(n)
    ]
    asm = make_assembly("pegs", 3, parts)
    names = tuple(asm.names)
    escape = {"slab": Z, **{f"p{i}": (0.1 * i, 0.0, 1.0) for i in range(n)}}
    return asm, Plan("disassemblable", PlanNode(names, (dict.fromkeys(names, Z),), escape))


def test_parts_put_aside_do_not_overlap_as_the_camera_sees_them():
    asm, plan = pegs(8)
    for view in (VIEW, (40.0, 30.0), (70.0, -120.0)):
        right_up = screen_axes(view)
        lay = layout(
            plan, {p.name: p.bounds for p in asm.parts}, asm.base,
            plane=picture_plane(view), screen=right_up,
        )  # fmt: skip
        assert len(lay.removals) == 8
        rects = []
        for box in [lay.centre] + [r.box for r in lay.removals]:
            corners = np.array([[x, y, z] for x in box[:, 0] for y in box[:, 1] for z in box[:, 2]])
            seen = corners @ right_up.T
            rects.append((seen.min(axis=0), seen.max(axis=0)))
        for (lo_a, hi_a), (lo_b, hi_b) in itertools.combinations(rects, 2):
            assert np.any(lo_a >= hi_b - 1e-9) or np.any(lo_b >= hi_a - 1e-9), view


def test_labels_put_aside_do_not_overlap_in_3d(tmp_path, figures):
    from mpl_toolkits.mplot3d import proj3d

    asm, plan = pegs(12, 0.2)  # thin pegs: their labels are wider than they are
    animate(asm, plan, tmp_path / "pegs.png", dpi=60)
    (fig,) = figures
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    end = fig.axes[-1]  # every peg put aside
    boxes = {}
    for text in end.texts:
        if text.get_text() in TRIAD:
            continue
        xs, ys, _ = proj3d.proj_transform(*text.get_position_3d(), end.M)  # as drawn
        centre = text.get_transform().transform((float(xs), float(ys)))
        size = text.get_window_extent(renderer).size
        boxes[text.get_text()] = (centre - size / 2, centre + size / 2)
    assert len(boxes) == 13
    for (a, (lo_a, hi_a)), (b, (lo_b, hi_b)) in itertools.combinations(boxes.items(), 2):
        assert np.any(lo_a >= hi_b) or np.any(lo_b >= hi_a), (a, b)
