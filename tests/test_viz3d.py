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
from assemblyplan.plan import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, make_assembly
from assemblyplan.viz import animate, draw_assembly
from assemblyplan.viz.solids import solid
from assemblyplan.viz.timeline import ESCAPE_MARGIN, build_segments, make_timeline

pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")
ImageSequence = pytest.importorskip("PIL.ImageSequence")

DPI = 30
Z = (0.0, 0.0, 0.0)
NAMES = ("box", "peg", "side")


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
        "step 1/3: move peg",
        "step 2/3: separate box+side | peg",
        "step 3/3: box+side: separate box | side",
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
    assert [s.kind for s in segments] == ["move", "escape", "escape"]
    for before, after in itertools.pairwise(segments):
        for name in asm.names:
            np.testing.assert_allclose(after.start[name], before.end[name])
    for s in segments:
        np.testing.assert_allclose(s.end["box"], 0.0)  # the base never moves
    margin = ESCAPE_MARGIN * asm.scale
    for escape, (a, b) in [(segments[1], ("box", "peg")), (segments[2], ("box", "side"))]:
        lo_a, hi_a = asm.part(a).bounds + escape.end[a]
        lo_b, hi_b = asm.part(b).bounds + escape.end[b]
        gap = np.maximum(lo_b - hi_a, lo_a - hi_b)
        assert gap.max() >= margin - 1e-9, (a, b, gap)
    assert segments[1].end["peg"][2] > 1.5 and segments[2].end["side"][0] > 0
    tl = make_timeline(asm, hand_plan(), fps=10, seconds=2)
    arrows = tl.start_frame().arrows
    assert [group for group, _ in arrows] == [("peg",)]
    assert tuple(np.sign(arrows[0][1])) == (0.0, 0.0, 1.0)


def test_draw_assembly_in_3d(tmp_path):
    asm = assembly()
    ax = draw_assembly(asm, offsets={"peg": (0.0, 0.0, 4.0)}, faded=["side"], view=(30, -50))
    assert ax.name == "3d" and (ax.elev, ax.azim) == (30.0, -50.0)
    assert sorted(t.get_text() for t in ax.texts) == ["box (base)", "peg", "side"]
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
