"""Pictures of plans: GIF and storyboard files, the motion they show, and their error cases."""

from __future__ import annotations

import itertools
import shutil

import numpy as np
import pytest

from assemblyplan.errors import InputError
from assemblyplan.plan import Plan, PlanNode
from assemblyplan.problem import Assembly, Part, make_assembly, planar_part
from assemblyplan.viz import animate, draw_assembly
from assemblyplan.viz.timeline import ESCAPE_MARGIN, build_segments, make_timeline

pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")
ImageSequence = pytest.importorskip("PIL.ImageSequence")

DPI = 40
Z = (0.0, 0.0)
NAMES = ("frame", "peg", "side")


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
def test_storyboard_is_a_wide_png(tmp_path, make_plan):
    out = animate(u_frame(), make_plan(), tmp_path / "board.png", dpi=DPI)
    with Image.open(out) as im:
        assert im.format == "PNG"
        im.load()
        width, height = im.size
    assert width > height > 0
    keys = make_timeline(u_frame(), make_plan(), fps=20, seconds=4).key_frames()
    assert 4 <= len(keys) <= 8
    assert keys[-1].label == "end" and not keys[-1].faded and not keys[-1].arrows
    assert [k.time for k in keys] == sorted(k.time for k in keys)


def test_tree_motion_is_continuous_and_child_is_shifted():
    asm = u_frame()
    segments = build_segments(asm, tree_plan())
    assert [s.kind for s in segments] == ["escape", "escape"]
    for before, after in itertools.pairwise(segments):
        for name in asm.names:
            np.testing.assert_allclose(after.start[name], before.end[name])
    root, child = segments
    assert child.active == {"peg", "side"}
    lift = root.end["peg"]
    assert lift[1] > 0 and lift[0] == 0
    np.testing.assert_allclose(child.end["peg"], lift)  # the peg is the child's still group
    assert child.end["side"][0] > 0 and child.end["side"][1] == lift[1]
    for s in segments:
        np.testing.assert_allclose(s.end["frame"], 0.0)  # the base never moves


def test_escape_clears_the_groups_bounding_boxes():
    asm = u_frame()
    escape = build_segments(asm, path_plan())[-1]
    boxes = {n: asm.part(n).bounds + escape.end[n] for n in asm.names}
    margin = ESCAPE_MARGIN * asm.scale
    for a, b in [("frame", "peg"), ("frame", "side"), ("peg", "side")]:
        gap = np.maximum(boxes[b][0] - boxes[a][1], boxes[a][0] - boxes[b][1])
        assert gap.max() >= margin - 1e-9, (a, b, gap)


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
