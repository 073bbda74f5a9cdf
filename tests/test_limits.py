"""Limits at load time (issue 12): every limit of :class:`assemblyplan.io.limits.Limits` refuses a
malformed file (JSON, SVG, ``.xmpuzzle`` gzip, plan) with a one-line ``InputError`` that starts
with the file, names the part or field and the limit, within seconds and small memory; loaders
check the budget; nothing recurses with the nesting of its input.

Where the default would need a huge file, the limit is lowered through the ``limits`` keyword;
the decompression bomb and the counts that would loop or allocate use the real defaults.
"""

from __future__ import annotations

import gzip
import json
import math
import re
import sys
import time
import tracemalloc
import zlib
from dataclasses import fields, replace
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.errors import InputError
from assemblyplan.io import load, load_json, load_svg, loads_json, loads_svg
from assemblyplan.io.jsondecode import decode_json, loads_iterative
from assemblyplan.io.limits import DEFAULT_LIMITS, Limits
from assemblyplan.io.plan_file import load_plan, loads_plan
from assemblyplan.io.xmpuzzle import (
    level_string,
    parse_xmpuzzle,
    read_xmpuzzle,
    separation_faults,
    separation_info,
)
from assemblyplan.plans import Plan, PlanNode
from assemblyplan.problem import make_assembly, planar_part

DOCS = Path(__file__).resolve().parents[1] / "docs" / "formats.md"


def refused(call, source, *fragments, seconds=5.0):
    """``call()`` raises a one-line InputError starting with ``source`` and holding
    ``fragments``, within ``seconds``; the message."""
    t0 = time.perf_counter()
    with pytest.raises(InputError) as info:
        call()
    elapsed = time.perf_counter() - t0
    message = str(info.value)
    assert "\n" not in message, message
    assert message.startswith(f"{source}: "), message
    for fragment in fragments:
        assert fragment in message, message
    assert elapsed < seconds, f"{elapsed:.1f} s: {message}"
    return message


def small(**changes):
    return replace(DEFAULT_LIMITS, **changes)


def square(x, y=0, s=1):
    return [[x, y], [x + s, y], [x + s, y + s], [x, y + s]]


def json_doc(n=2, dimension=2):
    if dimension == 3:
        parts = [{"name": f"P{i}", "boxes": [[i, 0, 0, i + 1, 1, 1]]} for i in range(n)]
    else:
        parts = [{"name": f"P{i}", "polygon": square(i)} for i in range(n)]
    return {"format": 1, "dimension": dimension, "parts": parts}


def write(tmp_path, name, content, *, compress=False):
    path = tmp_path / name
    if isinstance(content, str):
        content = content.encode("utf-8")
    path.write_bytes(gzip.compress(content) if compress else content)
    return path


def write_json(tmp_path, doc, name="f.json"):
    return write(tmp_path, name, doc if isinstance(doc, str) else json.dumps(doc))


# ---------------------------------------------------------------------------------------------
# the Limits value and its documentation


def test_limits_are_validated_and_frozen():
    with pytest.raises(ValueError, match="max_parts must be a positive whole number"):
        Limits(max_parts=0)
    with pytest.raises(ValueError, match="max_coordinate must be a positive finite number"):
        Limits(max_coordinate=math.inf)
    with pytest.raises(ValueError, match="max_cells"):
        Limits(max_cells=2.5)  # type: ignore[arg-type]
    with pytest.raises(AttributeError):
        DEFAULT_LIMITS.max_parts = 1  # type: ignore[misc]


def test_every_limit_is_in_the_format_reference():
    text = DOCS.read_text(encoding="utf-8")
    rows = dict(re.findall(r"^\| `(max_\w+)` \| ([^|]+) \|", text, flags=re.M))
    assert set(rows) == {f.name for f in fields(Limits)}
    for f in fields(Limits):
        shown = rows[f.name].strip().replace(",", "").replace(" ", "")
        value = getattr(DEFAULT_LIMITS, f.name)
        assert float(eval(shown.replace("^", "**").replace("MiB", "*2**20"))) == value, f.name


# ---------------------------------------------------------------------------------------------
# JSON assembly files


@pytest.mark.parametrize(
    ("literal", "fragment"),
    [
        ("1e13", "max_coordinate"),
        ("-1e200", "max_coordinate"),
        ("1e308", "max_coordinate"),
        ("1e999", "too large to be finite"),
        ("1" + "0" * 40, "max_digits"),
        ("1" + "0" * 4300, "max_digits"),
        ("0." + "1" * 5000, "max_digits"),
    ],
)
def test_json_coordinates_and_digits(tmp_path, literal, fragment):
    text = json.dumps(json_doc()).replace("[2, 1]", f"[2, {literal}]", 1)
    path = write_json(tmp_path, text)
    refused(lambda: load_json(path), path, "part 'P1': the polygon point 2", fragment)


def test_json_3d_coordinates(tmp_path):
    text = json.dumps(json_doc(dimension=3)).replace("[1, 0, 0, 2, 1, 1]", "[1, 0, 0, 2e13, 1, 1]")
    path = write_json(tmp_path, text)
    refused(lambda: load(path), path, "part 'P1': box 0", "max_coordinate")


def test_json_a_long_number_anywhere_is_one_clean_line(tmp_path):
    path = write_json(
        tmp_path, json.dumps(json_doc()).replace('"format": 1', '"format": 1' + "0" * 4300)
    )
    refused(lambda: load_json(path), path, "unsupported format 1000")


def test_json_nesting(tmp_path):
    deep = "[" * 20000 + "]" * 20000
    path = write_json(tmp_path, '{"format": 1, "dimension": 2, "parts": ' + deep + "}")
    refused(
        lambda: load_json(path),
        path,
        "JSON nested 20001 levels deep",
        "limit is 10000 (max_nesting)",
    )
    # nested deeply but within the limit: parsed without recursion, reported in one line
    expected = {
        "parts": "part at index 0 must be an object",
        "groups": "group 0 has a member that is not a part name: a list",
        "name": "'name' must be a string; got a list",
        "base": "'base' must be the name of a part; got a list",
    }
    for key in expected:
        d = json_doc()
        d[key] = "DEEP"
        text = json.dumps(d).replace('"DEEP"', "[" * 5000 + "]" * 5000)
        path = write_json(tmp_path, text, f"{key}.json")
        refused(lambda path=path: load_json(path), path, expected[key])
    # a real document nests 5 deep: a lower limit refuses it
    path = write_json(tmp_path, json_doc())
    refused(lambda: load_json(path, limits=small(max_nesting=4)), path, "nested 5 levels deep")
    assert len(load_json(path, limits=small(max_nesting=5)).parts) == 2


def test_json_part_count(tmp_path):
    path = write_json(tmp_path, json_doc(DEFAULT_LIMITS.max_parts + 1))
    refused(
        lambda: load_json(path),
        path,
        "'parts': 5001 parts; the limit is 5000 (max_parts)",
        seconds=3,
    )
    path = write_json(tmp_path, json_doc(4), "four.json")
    refused(lambda: load_json(path, limits=small(max_parts=3)), path, "4 parts; the limit is 3")


def test_json_vertices(tmp_path):
    nine = [[math.cos(k / 9 * 2 * math.pi), math.sin(k / 9 * 2 * math.pi)] for k in range(9)]
    lim = small(max_vertices=8)
    path = write_json(
        tmp_path, {"format": 1, "dimension": 2, "parts": [{"name": "A", "polygon": nine}]}
    )
    refused(
        lambda: load_json(path, limits=lim),
        path,
        "part 'A': the polygon has 9 vertices",
        "(max_vertices)",
    )
    holed = {"name": "A", "polygon": [[0, 0], [9, 0], [9, 9], [0, 9], [0, 5]], "holes": [square(3)]}
    path = write_json(tmp_path, {"format": 1, "dimension": 2, "parts": [holed]}, "holes.json")
    refused(lambda: load_json(path, limits=lim), path, "the polygon and its holes have 9 vertices")
    points = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)] + [[0.5, 0.5, 1.5]]
    doc = {"format": 1, "dimension": 3, "parts": [{"name": "A", "convex_pieces": [points]}]}
    path = write_json(tmp_path, doc, "piece.json")
    refused(lambda: load_json(path, limits=lim), path, "part 'A': piece 0 has 9 vertices")


def test_json_bytes(tmp_path):
    path = write_json(tmp_path, json_doc())
    refused(
        lambda: load_json(path, limits=small(max_bytes=100)),
        path,
        "larger than the limit of 100 bytes (max_bytes)",
    )
    refused(
        lambda: loads_json(json.dumps(json_doc()), "t", limits=small(max_bytes=100)),
        "t",
        "(max_bytes)",
    )


# ---------------------------------------------------------------------------------------------
# SVG drawings


def svg(body, **root):
    attrs = "".join(f' {k}="{v}"' for k, v in root.items())
    return f'<svg xmlns="http://www.w3.org/2000/svg"{attrs}>{body}</svg>'


@pytest.mark.parametrize(
    ("body", "fragments"),
    [
        ('<polygon id="P" points="0,0 1e13,0 0,1"/>', ["part 'P' (<polygon>)", "max_coordinate"]),
        (
            '<rect id="R" width="1" height="1" transform="scale(1e200)"/>',
            ["part 'R' (<rect>)", "after its transforms", "max_coordinate"],
        ),
        (
            '<g transform="scale(1e200)">'
            '<rect id="R" width="1" height="1" transform="scale(1e200)"/></g>',
            ["part 'R' (<rect>)", "too large to be finite"],
        ),
        (
            '<polygon id="P" points="0,0 1,0 0,1' + "0" * 40 + '"/>',
            ["part 'P' (<polygon>)", "max_digits"],
        ),
        (
            '<rect id="R" width="1' + "0" * 4300 + '" height="1"/>',
            ["part 'R' (<rect>)", "max_digits"],
        ),
        ('<path id="D" d="M0 0 H1 V1' + "0" * 4300 + ' Z"/>', ["part 'D' (<path>)", "max_digits"]),
        (
            '<rect id="R" width="1" height="1" transform="translate(1' + "0" * 4300 + ')"/>',
            ["part 'R'", "max_digits"],
        ),
    ],
)
def test_svg_coordinates_and_digits(tmp_path, body, fragments):
    path = write(tmp_path, "f.svg", svg(body))
    refused(lambda: load_svg(path), path, *fragments)


def test_svg_nesting_and_elements(tmp_path):
    rect = '<rect id="A" width="1" height="1"/>'
    path = write(tmp_path, "deep.svg", svg("<g>" * 20000 + rect + "</g>" * 20000))
    refused(
        lambda: load_svg(path), path, "XML elements nested more than 10000 deep", "(max_nesting)"
    )
    path = write(tmp_path, "g.svg", svg("<g>" * 30 + rect + "</g>" * 30))
    refused(lambda: load_svg(path, limits=small(max_nesting=10)), path, "nested more than 10 deep")
    assert load_svg(path).names == ("A",)
    many = "".join(f'<rect id="R{i}" x="{i}" width="1" height="1"/>' for i in range(11))
    path = write(tmp_path, "many.svg", svg(many))
    refused(
        lambda: load_svg(path, limits=small(max_elements=10)),
        path,
        "more than 10 XML elements",
        "(max_elements)",
    )
    refused(
        lambda: load_svg(path, limits=small(max_parts=10)),
        path,
        "11 parts or more; the limit is 10 (max_parts)",
    )
    refused(lambda: load_svg(path, limits=small(max_bytes=100)), path, "(max_bytes)")


def test_svg_part_count_default(tmp_path):
    many = "".join(f'<rect id="R{i}" x="{i}" width="1" height="1"/>' for i in range(5001))
    path = write(tmp_path, "many.svg", svg(many))
    refused(
        lambda: load_svg(path), path, "5001 parts or more; the limit is 5000 (max_parts)", seconds=3
    )


@pytest.mark.parametrize(
    ("body", "fragment"),
    [
        (
            '<polygon id="P" points="' + " ".join(f"{k},{k * k}" for k in range(9)) + '"/>',
            "more than 8 points",
        ),
        ('<path id="D" d="M0 0 H1 V1 H2 V2 H3 V3 H4 V4 Z"/>', "9 vertices; the limit is 8"),
        (
            '<path id="D" d="M0 0 h1 v1 z M0 2 h1 v1 h-1 z M0 4 h1 z"/>',
            "9 vertices; the limit is 8",
        ),
        (
            '<path id="D" d="M' + " ".join(f"{k} {k * k}" for k in range(9)) + 'Z"/>',
            "more than 8 vertices",
        ),
    ],
)
def test_svg_vertices(tmp_path, body, fragment):
    path = write(tmp_path, "v.svg", svg(body))
    message = refused(lambda: load_svg(path, limits=small(max_vertices=8)), path, fragment)
    assert "(max_vertices)" in message


# ---------------------------------------------------------------------------------------------
# BurrTools .xmpuzzle files (gzip, as BurrTools writes them)


def puzzle(voxels=None, shapes=None, solution=None, extra=""):
    voxels = (
        voxels
        or '<voxel x="1" y="1" z="1" type="0">#</voxel><voxel x="1" y="1" z="1" type="0">#</voxel>'
    )
    shapes = shapes or '<shape id="0" count="1"/><shape id="1" count="1"/>'
    solution = solution or "<assembly>0 0 0 0 1 0 0 0</assembly>"
    return (
        '<?xml version="1.0"?><puzzle version="2"><gridType type="0"/>'
        f"<shapes>{voxels}</shapes><problems><problem><shapes>{shapes}</shapes>"
        f"<solutions><solution>{solution}{extra}</solution></solutions></problem></problems>"
        "</puzzle>"
    )


def test_the_puzzle_helper_is_valid(tmp_path):
    path = write(tmp_path, "ok.xmpuzzle", puzzle(), compress=True)
    assert load(path).names == ("S1", "S2")


@pytest.mark.parametrize(
    ("old", "new", "fragments"),
    [
        (
            "1 0 0 0</assembly>",
            "9223372036854775808 0 0 0</assembly>",
            ["piece 1", "outside the 64-bit integers"],
        ),
        (
            "1 0 0 0</assembly>",
            "-9223372036854775809 0 0 0</assembly>",
            ["piece 1", "outside the 64-bit"],
        ),
        (
            "1 0 0 0</assembly>",
            "1" + "0" * 40 + " 0 0 0</assembly>",
            ["piece 1", "41 digits", "(max_digits)"],
        ),
        ("1 0 0 0</assembly>", "1" + "0" * 4300 + " 0 0 0</assembly>", ["piece 1", "4301 digits"]),
        (
            'x="1" y="1"',
            'x="1' + "0" * 4300 + '" y="1"',
            ["shape 0", "attribute 'x'", "(max_digits)"],
        ),
        ("1 0 0 0</assembly>", "10000000000000 0 0 0</assembly>", ["piece 1", "max_coordinate"]),
        (
            'x="1" y="1"',
            'hx="-10000000000000" x="1" y="1"',
            ["shape 0", "hotspot", "max_coordinate"],
        ),
        (
            '<shape id="1" count="1"/>',
            '<shape id="1" count="-1"/>',
            ["shape entry 1", "negative count -1"],
        ),
        (
            '<shape id="1" count="1"/>',
            '<shape id="1" max="-3"/>',
            ["shape entry 1", "negative count -3"],
        ),
        (
            '<shape id="1" count="1"/>',
            '<shape id="1" count="1" group="-2"/>',
            ["negative group -2"],
        ),
        (
            '<shape id="1" count="1"/>',
            '<shape id="1" count="1"><group group="1" count="-2"/></shape>',
            ["shape entry 1", "negative count -2"],
        ),
        (
            '<shape id="1" count="1"/>',
            '<shape id="1" count="1"><group group="-1" count="1"/></shape>',
            ["negative group -1"],
        ),
        (
            '<shape id="1" count="1"/>',
            '<shape id="1" count="1"><group group="1" count="9223372036854775807"/></shape>',
            ["hold 9223372036854775807 copies; the shape has 1"],
        ),
    ],
)
def test_xmpuzzle_integers(tmp_path, old, new, fragments):
    text = puzzle()
    assert old in text
    path = write(tmp_path, "f.xmpuzzle", text.replace(old, new, 1), compress=True)
    refused(lambda: read_xmpuzzle(path), path, *fragments)


@pytest.mark.parametrize("attribute", ["count", "max"])
def test_xmpuzzle_a_piece_count_of_2e8_is_refused_at_once(tmp_path, attribute):
    text = puzzle(shapes=f'<shape id="0" {attribute}="200000000"/>')
    path = write(tmp_path, "many.xmpuzzle", text, compress=True)
    refused(
        lambda: read_xmpuzzle(path),
        path,
        "problem 0: shape entry 0: 200000000 copies make 200000000 pieces; "
        "the limit is 5000 (max_parts)",
        seconds=1,
    )
    shapes = '<shape id="0" count="3000"/><shape id="1" count="3000"/>'
    path = write(tmp_path, "sum.xmpuzzle", puzzle(shapes=shapes), compress=True)
    refused(
        lambda: read_xmpuzzle(path), path, "shape entry 1: 3000 copies make 6000 pieces", seconds=1
    )


def test_xmpuzzle_grid_cells(tmp_path):
    huge = '<voxel x="1000" y="1000" z="1000" type="0"></voxel>'
    path = write(
        tmp_path, "huge.xmpuzzle", puzzle(voxels=huge, shapes='<shape id="0"/>'), compress=True
    )
    refused(
        lambda: read_xmpuzzle(path),
        path,
        "shape 0: x*y*z = 1000*1000*1000 = 1000000000 grid cells; "
        "the limit is 10000000 (max_cells)",
        seconds=1,
    )
    cube = '<voxel x="4" y="4" z="4" type="0">' + "#" * 64 + "</voxel>"
    path = write(
        tmp_path,
        "two.xmpuzzle",
        puzzle(voxels=cube * 2, shapes='<shape id="0"/>', solution="<assembly>0 0 0 0</assembly>"),
        compress=True,
    )
    lim = small(max_cells=100)
    refused(
        lambda: read_xmpuzzle(path, limits=lim),
        path,
        "shape 1: the shapes up to this one have 128 grid cells",
        "all shapes together",
    )
    assert len(read_xmpuzzle(path, limits=small(max_cells=128)).shapes) == 2
    refused(
        lambda: read_xmpuzzle(path, limits=small(max_cells=50)),
        path,
        "shape 0: x*y*z = 4*4*4 = 64 grid cells",
    )


def gzip_bomb(head: bytes, blocks: int, block: bytes = b" " * 2**20) -> bytes:
    """A gzip file of ``head`` and ``blocks`` copies of ``block``, built from one compressed
    block (a full flush makes every copy compress to the same bytes)."""
    packer = zlib.compressobj(9, zlib.DEFLATED, -15)
    first = packer.compress(head) + packer.flush(zlib.Z_FULL_FLUSH)
    same = packer.compress(block) + packer.flush(zlib.Z_FULL_FLUSH)
    last = packer.flush(zlib.Z_FINISH)
    crc = zlib.crc32(head)
    for _ in range(blocks):
        crc = zlib.crc32(block, crc)
    size = (len(head) + blocks * len(block)) % 2**32
    header = b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x02\xff"
    trailer = crc.to_bytes(4, "little") + size.to_bytes(4, "little")
    return header + first + same * blocks + last + trailer


def test_the_gzip_bomb_is_a_valid_gzip_file():
    assert gzip.decompress(gzip_bomb(b"<puzzle>", 3, b"ab" * 100)) == b"<puzzle>" + b"ab" * 300


def test_xmpuzzle_decompression_bomb_with_the_default_limit(tmp_path):
    """A gzip file of about 300 KB (deflate packs at most ~1000:1) inflating to 300 MB: refused
    once 256 MiB are inflated, in bounded memory."""
    path = write(tmp_path, "bomb.xmpuzzle", gzip_bomb(b"<puzzle>", 300))
    assert path.stat().st_size < 400_000
    tracemalloc.start()
    try:
        refused(
            lambda: read_xmpuzzle(path),
            path,
            "inflates to more than the limit of 268435456 bytes (max_bytes)",
            seconds=10,
        )
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 600 * 2**20


def test_xmpuzzle_bytes_nesting_and_elements(tmp_path):
    text = puzzle()
    path = write(tmp_path, "z.xmpuzzle", text, compress=True)
    refused(
        lambda: read_xmpuzzle(path, limits=small(max_bytes=len(text) - 1)),
        path,
        "inflates to more than",
    )
    plain = write(tmp_path, "p.xmpuzzle", text)
    refused(
        lambda: read_xmpuzzle(plain, limits=small(max_bytes=100)),
        plain,
        "larger than the limit of 100 bytes",
    )
    lim = small(max_nesting=10, max_parts=4)  # .xmpuzzle nesting: max(max_nesting, max_parts + 16)
    deep = write(
        tmp_path,
        "deep.xmpuzzle",
        text.replace("<gridType", "<a>" * 30 + "</a>" * 30 + "<gridType"),
        compress=True,
    )
    refused(lambda: read_xmpuzzle(deep, limits=lim), deep, "nested more than 20 deep")
    refused(
        lambda: read_xmpuzzle(path, limits=small(max_elements=10)),
        path,
        "more than 10 XML elements",
    )


def test_xmpuzzle_separation_states_are_bounded(tmp_path):
    sep = (
        '<separation><pieces count="2">0 1</pieces>'
        "<state><dx>0 1</dx><dy>0 0</dy><dz>0 0</dz></state>"
        "<state><dx>0 10000000000000</dx><dy>0 0</dy><dz>0 0</dz></state></separation>"
    )
    path = write(tmp_path, "s.xmpuzzle", puzzle(extra=sep), compress=True)
    refused(lambda: read_xmpuzzle(path), path, "solution 0: separation: state 1", "max_coordinate")
    negative = sep.replace('count="2"', 'count="-1"')
    path = write(tmp_path, "n.xmpuzzle", puzzle(extra=negative), compress=True)
    refused(lambda: read_xmpuzzle(path), path, "<pieces count=-1> lists 2 pieces")


def _chain_puzzle(n):
    """``n`` unit cubes in a row, with a stored separation that removes the last cube at each
    level (``n - 1`` levels, nested as "left" subtrees)."""
    voxels = '<voxel x="1" y="1" z="1" type="0">#</voxel>'
    shapes = f'<shape id="0" count="{n}"/>'
    solution = "<assembly>" + " ".join(f"{i} 0 0 0" for i in range(n)) + "</assembly>"

    def node(k):  # pieces 0..k-1, piece k-1 leaves along +x
        xs = " ".join(str(i) for i in range(k))
        out = " ".join([*(str(i) for i in range(k - 1)), str(k - 1 + 20000)])
        zeros = " ".join("0" for _ in range(k))
        return (
            f'<pieces count="{k}">{xs}</pieces>'
            f"<state><dx>{xs}</dx><dy>{zeros}</dy><dz>{zeros}</dz></state>"
            f"<state><dx>{out}</dx><dy>{zeros}</dy><dz>{zeros}</dz></state>"
        )

    sep = "<separation>" + node(n)
    for k in range(n - 1, 1, -1):
        sep += '<separation type="left">' + node(k)
    sep += "</separation>" * (n - 1)
    return puzzle(voxels=voxels, shapes=shapes, solution=solution + sep)


def test_deep_separation_trees_are_read_and_walked_without_recursion():
    depth = len(__import__("inspect").stack())
    text = _chain_puzzle(120)
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(depth + 60)  # far fewer frames than the tree has levels
    try:
        parsed = parse_xmpuzzle(text, "chain.xmpuzzle")
        sep = parsed.problems[0].solutions[0].separation
        faults = separation_faults(sep)
        info = separation_info(sep)
        level = level_string(sep)
    finally:
        sys.setrecursionlimit(old)
    assert faults == ()
    assert len(info) == 2 * 119 + 1 and level == "1"
    deep_info = " ".join(["3"] * 5000 + ["0"] * 5001)
    text = puzzle(extra=f"<separationInfo>{deep_info}</separationInfo>")
    stored = parse_xmpuzzle(text, "info.xmpuzzle").problems[0].solutions[0].separation_info
    assert level_string(stored) == ".".join(["2"] * 5000)


def test_a_deep_separation_beyond_the_nesting_limit_is_refused():
    lim = small(max_nesting=10, max_parts=10)
    refused(
        lambda: parse_xmpuzzle(_chain_puzzle(30), "chain.xmpuzzle", limits=lim),
        "chain.xmpuzzle",
        "(max_",
    )


# ---------------------------------------------------------------------------------------------
# plan files


def _chain_text(levels):
    node = '{"parts": ["A", "B"], "path": [{"A": [0, 0], "B": [0, 0]}]'
    return (
        '{"verdict": "disassemblable", "tree": '
        + (node + ', "children": [') * (levels - 1)
        + node
        + "}"
        + "]}" * (levels - 1)
        + "}"
    )


def test_plan_trees_5000_levels_deep_are_refused(tmp_path):
    path = write(tmp_path, "deep.plan.json", _chain_text(5000))
    refused(lambda: load_plan(path), path, "JSON nested 10003 levels deep", "max_plan_depth")
    data = {"parts": ["A"], "path": [{"A": [0.0]}]}
    for _ in range(4999):
        data = {"parts": ["A"], "path": [{"A": [0.0]}], "children": [data]}
    refused(
        lambda: Plan.from_dict({"verdict": "disassemblable", "tree": data}),
        "plan.tree",
        "more than 2000 levels; the limit is 2000 (max_plan_depth)",
    )


def test_plan_trees_within_the_limit_round_trip_without_recursion():
    plan = loads_plan(_chain_text(1900), "ok.plan.json")
    node, levels = plan.tree, 1
    while node.children:
        node, levels = node.children[0], levels + 1
    assert levels == 1900
    again = Plan.from_dict(plan.to_dict())
    a, b = again.to_dict()["tree"], plan.to_dict()["tree"]
    while a is not None:  # dict equality would recurse
        assert a["parts"] == b["parts"] and a["path"] == b["path"]
        a, b = (d["children"][0] if "children" in d else None for d in (a, b))
    lim = small(max_plan_depth=1000)
    refused(lambda: loads_plan(_chain_text(1900), "p", limits=lim), "p", "the limit is 2016")
    refused(
        lambda: PlanNode.from_dict(plan.to_dict()["tree"], limits=lim),
        "tree",
        "more than 1000 levels",
    )


@pytest.mark.parametrize(
    ("old", "new", "fragments"),
    [
        ('"B": [0, 0]', '"B": [0, -1e308]', ["plan.tree.path[0]['B']", "max_coordinate"]),
        ('"B": [0, 0]', '"B": [0, NaN]', ["plan.tree.path[0]['B'] has the value nan"]),
        ('"B": [0, 0]', '"B": [0, Infinity]', ["has the value inf"]),
        ('"B": [0, 0]', '"B": [0, 1e999]', ["has the value inf"]),
        ('"B": [0, 0]', '"B": [0, 1' + "0" * 4300 + "]", ["4301 digits", "(max_digits)"]),
    ],
)
def test_plan_numbers(tmp_path, old, new, fragments):
    text = _chain_text(2)
    assert old in text
    path = write(tmp_path, "p.json", text.replace(old, new, 1))
    refused(lambda: load_plan(path), path, *fragments)


# ---------------------------------------------------------------------------------------------
# the budget while loading


class Ticks:
    """A clock that advances one second per reading: a budget of ``n`` seconds allows about
    ``n`` checks."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        self.now += 1.0
        return self.now


def row_files(tmp_path, n):
    rects = "".join(f'<rect id="P{i}" x="{i}" width="1" height="1"/>' for i in range(n))
    voxels = '<voxel x="1" y="1" z="1" type="0">#</voxel>'
    assembly = " ".join(f"{i} 0 0 0" for i in range(n))
    xmp = puzzle(
        voxels=voxels,
        shapes=f'<shape id="0" count="{n}"/>',
        solution=f"<assembly>{assembly}</assembly>",
    )
    return [
        write_json(tmp_path, json_doc(n)),
        write_json(tmp_path, json_doc(n, dimension=3), "f3.json"),
        write(tmp_path, "f.svg", svg(rects)),
        write(tmp_path, "f.xmpuzzle", xmp, compress=True),
    ]


def test_loaders_check_the_budget_between_parts(tmp_path):
    for path in row_files(tmp_path, 50):
        clock = Ticks()
        assert len(load(path, budget=Budget(10**6, clock=clock)).parts) == 50
        assert clock.now > 50, path  # at least one check per part
        with pytest.raises(Exhausted) as info:
            load(path, budget=Budget(20.0, clock=Ticks()))
        assert info.value.reason.value == "time_limit"


def test_make_assembly_checks_the_budget():
    parts = [planar_part(f"P{i}", square(i)) for i in range(30)]
    with pytest.raises(Exhausted):
        make_assembly("row", 2, parts, budget=Budget(10.0, clock=Ticks()))
    boxes = list(load_json_text(json_doc(30, dimension=3)).parts)
    with pytest.raises(Exhausted):
        make_assembly("row", 3, boxes, budget=Budget(10.0, clock=Ticks()))


def load_json_text(doc):
    return loads_json(json.dumps(doc))


def test_a_real_time_limit_stops_loading_200_squares(tmp_path):
    path = write_json(tmp_path, json_doc(200))
    t0 = time.perf_counter()
    budget = Budget(0.02)
    with pytest.raises(Exhausted):
        load(path, budget=budget)
    assert time.perf_counter() - t0 < 1.0
    assert len(loads_svg(svg('<rect id="A" width="1" height="1"/>'), budget=Budget(60)).parts) == 1


# ---------------------------------------------------------------------------------------------
# the iterative JSON parser agrees with python's


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=5), inner, max_size=4)
    ),
    max_leaves=30,
)


@given(json_values)
def test_loads_iterative_agrees_with_json(value):
    text = json.dumps(value)
    assert loads_iterative(text) == json.loads(text)
    spaced = json.dumps(value, indent=1, separators=(" , ", " : "))
    assert loads_iterative(spaced) == json.loads(spaced)


@pytest.mark.parametrize(
    "text",
    [
        "",
        "[",
        "[1,]",
        "[1 2]",
        '{"a" 1}',
        '{"a": 1,}',
        "{1: 2}",
        "[1] x",
        '"\\x"',
        "nul",
        "[-]",
        "01",
    ],
)
def test_loads_iterative_refuses_what_json_refuses(text):
    with pytest.raises(json.JSONDecodeError):
        json.loads(text)
    with pytest.raises(json.JSONDecodeError) as info:
        loads_iterative(text)
    assert info.value.pos <= len(text)


def test_deep_documents_keep_the_hooks_and_the_errors():
    deep = "[" * 1000 + '{"a": NaN, "a": 1}' + "]" * 1000
    value = decode_json(
        deep, "d", object_pairs_hook=lambda pairs: pairs, parse_constant=lambda c: c
    )
    for _ in range(1000):
        value = value[0]
    assert value == [("a", "NaN"), ("a", 1)]
    refused(
        lambda: decode_json("[" * 1000 + "1,]" + "]" * 999, "d"),
        "d",
        "invalid JSON at line 1, column 1003",
    )
