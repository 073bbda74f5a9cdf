"""``assemblyplan show``: the HTML page of a plan, from the command line and in a browser.

The browser test opens the page of a 3D plan in Debian's chromium (``/usr/bin/chromium``,
installed by the Makefile's set-up where it can be) through playwright, which starts it with a
fresh profile of its own and downloads no browser: the page must load without console errors,
and the pictures at the first and at the last step must differ and not be blank.
"""

from __future__ import annotations

import html
import io
import json
import os
from pathlib import Path

import numpy as np
import pytest

from assemblyplan.api import load
from assemblyplan.cli import main
from assemblyplan.plans import Plan

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CHROMIUM = "/usr/bin/chromium"
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",  # WebGL in software, for the 3D scene
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

pytest.importorskip("plotly", reason="plotly is not installed (pip install 'assemblyplan[viz]')")


def _one_line_error(capsys, *words: str) -> str:
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def _planned(tmp_path: Path, capsys, name: str) -> tuple[str, Path]:
    path = str(EXAMPLES / f"{name}.json")
    plan_file = tmp_path / f"{Path(name).name}-plan.json"
    assert main(["plan", path, "-o", str(plan_file)]) == 0
    capsys.readouterr()
    return path, plan_file


@pytest.fixture(scope="module")
def cube_page(tmp_path_factory) -> tuple[Path, Plan, object]:
    """The page of the paper's cube (3D, 12 parts, 11 separations)."""
    folder = tmp_path_factory.mktemp("show")
    path = str(EXAMPLES / "paper" / "fig4-cube.json")
    plan_file, page = folder / "cube-plan.json", folder / "cube.html"
    assert main(["plan", path, "-o", str(plan_file)]) == 0
    assert main(["show", path, str(plan_file), "-o", str(page)]) == 0
    plan = Plan.from_dict(json.loads(plan_file.read_text()))
    return page, plan, load(path)


def test_show_writes_one_page_with_plotly_inline_and_the_moves(cube_page):
    page, plan, asm = cube_page
    text = page.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    assert '<script src="' not in text  # nothing fetched: it opens offline
    assert "Plotly.newPlot" in text and "plotly.js v" in text  # the library's own banner
    steps = plan.steps(asm.base)
    assert len(steps) > 1
    for k, s in enumerate(steps, start=1):
        assert f'<li data-frame="{k}" value="{s.index}">{html.escape(s.text)}</li>' in text
    assert f'"label":"{len(steps)}"' in text.replace(" ", "")  # a slider step per move


def test_the_3d_camera_frames_the_start_not_the_whole_scene(cube_page):
    """The scene's range holds every pose (parts laid out far apart), so plotly's default
    camera would show the assembly small: the page's camera looks at the start from closer."""
    page, _, _ = cube_page
    text = page.read_text(encoding="utf-8")
    at = text.index('"camera":')
    camera, _ = json.JSONDecoder().raw_decode(text, at + len('"camera":'))
    at = text.index('"aspectratio":')
    ratio, _ = json.JSONDecoder().raw_decode(text, at + len('"aspectratio":'))
    centre = np.array([camera["center"][a] for a in "xyz"])
    eye = np.array([camera["eye"][a] for a in "xyz"])
    half = np.array([ratio[a] for a in "xyz"]) / 2
    assert np.all(np.abs(centre) <= half)  # inside the scene box
    assert 0.3 <= np.linalg.norm(eye - centre) < np.linalg.norm([1.25, 1.25, 1.25])
    assert camera["up"] == {"x": 0, "y": 0, "z": 1}


def test_show_draws_planar_plans_too(tmp_path, capsys):
    path, plan_file = _planned(tmp_path, capsys, "maze-three-turns")
    out = tmp_path / "maze.html"
    assert main(["show", path, str(plan_file), "-o", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    text = out.read_text(encoding="utf-8")
    plan = Plan.from_dict(json.loads(plan_file.read_text()))
    for s in plan.steps(load(path).base):
        assert html.escape(s.text) in text
    assert '"fill":"toself"' in text.replace(" ", "")


def test_show_refuses_to_overwrite_its_input(tmp_path, capsys):
    path, plan_file = _planned(tmp_path, capsys, "stack-3")
    before = plan_file.read_bytes()
    assert main(["show", path, str(plan_file), "-o", str(plan_file), "--force"]) == 2
    _one_line_error(capsys, "refusing to overwrite the input file")
    assert plan_file.read_bytes() == before
    out = tmp_path / "stack.html"
    out.write_text("old")
    assert main(["show", path, str(plan_file), "-o", str(out)]) == 2
    _one_line_error(capsys, "exists (use --force to overwrite)")
    assert out.read_text() == "old"
    assert main(["show", path, str(plan_file), "-o", str(out), "--force"]) == 0
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")


def test_a_bad_plan_file_is_a_one_line_error(tmp_path, capsys):
    path, plan_file = _planned(tmp_path, capsys, "stack-3")
    broken = tmp_path / "broken.json"
    broken.write_text('{"verdict": "disassemblable", "tree": ')
    out = tmp_path / "out.html"
    assert main(["show", path, str(broken), "-o", str(out)]) == 2
    _one_line_error(capsys, str(broken))
    stranger = tmp_path / "stranger.json"  # a plan of parts the assembly does not have
    stranger.write_text(plan_file.read_text().replace('"bar2"', '"nobody"'))
    assert main(["show", path, str(stranger), "-o", str(out)]) == 2
    _one_line_error(capsys, str(stranger), "nobody")
    assert main(["show", path, str(plan_file), "-o", str(tmp_path / "out.png")]) == 2
    _one_line_error(capsys, "use one of .html, .htm")
    assert not out.exists()


def _browser_or_skip():
    if not os.access(CHROMIUM, os.X_OK):
        pytest.skip(f"no {CHROMIUM} (Debian's chromium; 'make' installs it when run as root)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed (pip install 'assemblyplan[test]')")
    return sync_playwright


def _picture(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def test_the_page_of_a_3d_plan_runs_in_a_browser(cube_page):
    sync_playwright = _browser_or_skip()
    page_file, plan, asm = cube_page
    last = len(plan.steps(asm.base))
    shots, problems = {}, []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        try:
            for step in (0, last):
                page = browser.new_page(viewport={"width": 1200, "height": 800})
                page.on(
                    "console",
                    lambda m: problems.append(m.text) if m.type == "error" else None,
                )
                page.on("pageerror", lambda e: problems.append(str(e)))
                page.goto(f"{page_file.as_uri()}#step={step}")
                page.wait_for_selector("body[data-ready=yes]", timeout=120_000)
                current = page.evaluate("document.querySelector('li.current').textContent")
                assert current == ("start" if step == 0 else plan.steps(asm.base)[-1].text)
                canvas = page.locator("#plot")
                shots[step] = _picture(canvas.screenshot())
                page.close()
        finally:
            browser.close()
    assert problems == []
    first, end = shots[0], shots[last]
    assert first.shape == end.shape
    for shot in (first, end):
        colours = np.unique(shot.reshape(-1, 3), axis=0)
        assert len(colours) > 20  # parts, edges, axes and text: not one flat colour
    changed = np.any(first != end, axis=2).mean()
    assert changed > 0.01  # the parts moved
