"""Assembly input: format-1 JSON files and SVG drawings (``docs/formats.md``; io layer).

Every bad input is an ``InputError`` whose message starts with the file and names the part and
the fault; the same assembly written as JSON and drawn as SVG loads to the same parts; saving and
loading again preserves the polygons exactly. Areas are checked against shapely.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely

from assemblyplan.errors import InputError
from assemblyplan.io import (
    dump_json,
    load,
    load_json,
    load_svg,
    loads_json,
    loads_svg,
    save_json,
)
from assemblyplan.io.svg import parse_path, parse_transform
from assemblyplan.problem import Assembly, make_assembly, planar_part, spatial_part

DATA = Path(__file__).parent / "data" / "io"

SQUARE_A = [[0, 0], [1, 0], [1, 1], [0, 1]]
SQUARE_B = [[1, 0], [2, 0], [2, 1], [1, 1]]


def doc(parts=None, **top):
    """A valid format-1 document (two touching unit squares) with fields replaced."""
    d = {"format": 1, "name": "t", "dimension": 2}
    if parts is None:
        parts = [{"name": "A", "polygon": SQUARE_A}, {"name": "B", "polygon": SQUARE_B}]
    d["parts"] = parts
    d.update(top)
    return d


def write(tmp_path: Path, name: str, content) -> Path:
    path = tmp_path / name
    text = content if isinstance(content, str) else json.dumps(content)
    path.write_text(text, encoding="utf-8")
    return path


def error(path: Path, *fragments: str) -> str:
    """Load ``path``; assert an InputError starting with the path and containing ``fragments``."""
    with pytest.raises(InputError) as info:
        load(path)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return message


def shape(asm: Assembly, name: str):
    (poly,) = asm.part(name).polygons
    return poly.to_shapely()


# ---------------------------------------------------------------------------------------------
# valid input


def test_the_json_fixture_loads_with_shapely_areas():
    asm = load(DATA / "frame.json")
    assert asm.name == "frame-demo" and asm.base == "frame" and asm.dimension == 2
    assert asm.names == ("frame", "peg", "lid", "wedge")
    expected = {
        "frame": shapely.Polygon(
            [(0, 0), (6, 0), (6, 4), (0, 4)], [[(2, 1), (4, 1), (4, 3), (2, 3)]]
        ),
        "peg": shapely.Polygon([(2, 1), (4, 1), (3, 3)]),
        "lid": shapely.box(0, 4, 6, 5),
        "wedge": shapely.Polygon([(6, 0), (8, 0), (6, 3)]),
    }
    for name, want in expected.items():
        got = shape(asm, name)
        assert got.equals(want), name
        assert asm.part(name).polygons[0].area == pytest.approx(want.area)
        # the convex pieces tile the part
        pieces = shapely.union_all([shapely.Polygon(p) for p in asm.part(name).pieces])
        assert pieces.symmetric_difference(want).area == pytest.approx(0.0, abs=1e-12)
    assert asm.source == str(DATA / "frame.json")


def test_the_svg_fixture_is_the_same_assembly():
    """polygon, rect, path with a hole, nested <g transform>, rotate, namespaces, y flipped."""
    from_json = load(DATA / "frame.json")
    from_svg = load(DATA / "frame.svg")
    assert from_svg.names == from_json.names  # <defs> and editor metadata are skipped
    assert from_svg.name == from_json.name and from_svg.base == from_json.base
    for name in from_json.names:
        a, b = shape(from_json, name), shape(from_svg, name)
        assert a.symmetric_difference(b).area == pytest.approx(0.0, abs=1e-12), name
        assert a.area == pytest.approx(b.area)
        assert len(from_svg.part(name).polygons[0].holes) == len(a.interiors)


def test_polygons_are_normalised():
    cw = [[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]]  # clockwise, closing vertex repeated
    hole_ccw = [[0.25, 0.25], [0.75, 0.25], [0.75, 0.75], [0.25, 0.75]]
    asm = loads_json(json.dumps(doc([{"name": "A", "polygon": cw, "holes": [hole_ccw]}])))
    poly = asm.part("A").polygons[0]
    assert poly.exterior.tolist() == [[0, 0], [1, 0], [1, 1], [0, 1]]
    assert poly.area == pytest.approx(0.75)
    assert not poly.exterior.flags.writeable


def test_touching_parts_are_legal(tmp_path):
    corner = {"name": "C", "polygon": [[2, 1], [3, 1], [3, 2], [2, 2]]}  # touches B at a corner
    parts = [{"name": "A", "polygon": SQUARE_A}, {"name": "B", "polygon": SQUARE_B}, corner]
    asm = load(write(tmp_path, "touch.json", doc(parts)))
    assert asm.names == ("A", "B", "C") and asm.base == "A"
    svg = """<svg><rect id="A" x="0" y="0" width="1" height="1"/>
             <rect id="B" x="1" y="0" width="1" height="1"/></svg>"""
    assert load(write(tmp_path, "touch.svg", svg)).names == ("A", "B")


def test_optional_fields(tmp_path):
    asm = load(write(tmp_path, "bare.json", {k: v for k, v in doc().items() if k != "name"}))
    assert asm.name == "bare" and asm.base == "A" and asm.groups == ()
    asm = loads_json(json.dumps(doc(base="B", groups=[["A", "B"]])))
    assert asm.base == "B" and asm.groups == (("A", "B"),)
    assert asm.source == "<string>"


def test_load_chooses_by_suffix(tmp_path):
    upper = write(tmp_path, "UP.JSON", doc())
    assert load(upper).names == ("A", "B")
    assert load_json(DATA / "frame.json").names == load_svg(DATA / "frame.svg").names
    error(tmp_path / "x.step", "unsupported file type '.step'", "supported: .json, .svg")
    error(tmp_path / "noext", "unsupported file type (no suffix)")
    error(tmp_path / "missing.json", "no such file")
    with pytest.raises(InputError, match=r"missing\.svg: no such file"):
        load_svg(tmp_path / "missing.svg")
    (tmp_path / "dir.json").mkdir()
    with pytest.raises(InputError, match="is a directory"):
        load_json(tmp_path / "dir.json")


# ---------------------------------------------------------------------------------------------
# JSON: document faults


def test_json_syntax_error_gives_line_and_column(tmp_path):
    path = write(tmp_path, "syntax.json", '{\n  "format": 1,\n  "parts": [,]\n}')
    error(path, "invalid JSON at line 3, column 13")


def test_not_utf8(tmp_path):
    path = tmp_path / "latin.json"
    path.write_bytes(b'{"name": "\xe9"}')
    error(path, "not UTF-8")


@pytest.mark.parametrize(
    ("top", "fragments"),
    [
        ({"format": None}, ["'format' is missing", '"format": 1']),
        ({"format": 2}, ["unsupported format 2"]),
        ({"format": "1"}, ['unsupported format "1"']),
        ({"format": True}, ["unsupported format true"]),
        ({"dimension": 3}, ["part 'A': 'polygon' is for 2D parts", "'convex_pieces' or 'boxes'"]),
        ({"dimension": 4}, ["'dimension' must be 2", "4"]),
        ({"dimension": "2"}, ["'dimension' must be 2"]),
        ({"parts": []}, ["'parts' must be a non-empty list"]),
        ({"parts": {"A": SQUARE_A}}, ["'parts' must be a non-empty list"]),
        ({"name": 7}, ["'name' must be a string"]),
        ({"base": 0}, ["'base' must be the name of a part"]),
        ({"base": "Z"}, ["the base 'Z' is not a part"]),
        ({"bsae": "A"}, ["unknown key 'bsae'", "allowed: 'format', 'name', 'dimension', 'base'"]),
        ({"eps": 0.1}, ["'eps' is not supported yet by this loader"]),
        ({"groups": "AB"}, ["'groups' must be a list of lists of part names"]),
        ({"groups": [[]]}, ["group 0 must be a non-empty list"]),
        ({"groups": [["A", 1]]}, ["group 0 has a member that is not a part name"]),
        ({"groups": [["A", "A"]]}, ["group 0 lists part 'A' twice"]),
        ({"groups": [["A"], ["A", "B"]]}, ["group 1 lists part 'A' also in group 0"]),
        ({"groups": [["A", "Q"]]}, ["names unknown parts ['Q']"]),
    ],
)
def test_top_level_faults(tmp_path, top, fragments):
    d = doc()
    for key, value in top.items():
        if value is None:
            d.pop(key)
        else:
            d[key] = value
    error(write(tmp_path, "top.json", d), *fragments)


def test_missing_dimension_and_parts(tmp_path):
    d = doc()
    del d["dimension"]
    error(write(tmp_path, "nodim.json", d), "'dimension' is missing")
    d = doc()
    del d["parts"]
    error(write(tmp_path, "noparts.json", d), "'parts' is missing")


def test_document_must_be_an_object(tmp_path):
    error(write(tmp_path, "list.json", "[1, 2]"), "the document must be a JSON object; got a list")


def test_repeated_keys_are_caught(tmp_path):
    text = '{"format": 1, "dimension": 2, "dimension": 2, "parts": []}'
    error(write(tmp_path, "dup.json", text), "the key 'dimension' is given more than once")
    text = json.dumps(doc()).replace(
        '"polygon"', '"polygon": [[5, 5], [6, 5], [6, 6]], "polygon"', 1
    )
    error(write(tmp_path, "dup2.json", text), "part 'A': the key 'polygon' is given more than once")


# ---------------------------------------------------------------------------------------------
# JSON: part faults, each naming the part


@pytest.mark.parametrize(
    ("part", "fragments"),
    [
        (
            {"name": "B", "polygon": SQUARE_B, "hole": []},
            ["part 'B': unknown key 'hole'", "allowed: 'name', 'polygon', 'holes'"],
        ),
        ({"name": "B", "boxes": [[0, 0, 1, 1]]}, ["part 'B': 'boxes' is not supported yet"]),
        ({"polygon": SQUARE_B}, ["part at index 1: 'name' is missing"]),
        ({"name": "", "polygon": SQUARE_B}, ["part at index 1: 'name' must be a non-empty string"]),
        ({"name": 3, "polygon": SQUARE_B}, ["part at index 1: 'name' must be a non-empty string"]),
        ({"nmae": "B", "polygon": SQUARE_B}, ["part at index 1: unknown key 'nmae'"]),
        ({"name": "B"}, ["part 'B': 'polygon' is missing"]),
        ({"name": "B", "polygon": "square"}, ["part 'B': the polygon must be a list of [x, y]"]),
        (
            {"name": "B", "polygon": [[1, 0, 0], [2, 0], [2, 1]]},
            ["part 'B': the polygon point 0 must be [x, y]; got [1, 0, 0]"],
        ),
        (
            {"name": "B", "polygon": [[1, 0], [2, "0"], [2, 1]]},
            ["part 'B': the polygon point 1 has a coordinate that is not a number", '"0"'],
        ),
        (
            {"name": "B", "polygon": [[1, 0], [2, 0], [2, True]]},
            ["part 'B': the polygon point 2 has a coordinate that is not a number: true"],
        ),
        (
            {"name": "B", "polygon": [[1, 0], [2, 1], [2, 0], [1, 1]]},
            ["part 'B': the polygon is self-intersecting"],
        ),
        (
            {"name": "B", "polygon": [[1, 0], [2, 0], [1, 0], [2, 0]]},
            ["part 'B': the polygon has fewer than three distinct vertices"],
        ),
        (
            {"name": "B", "polygon": [[1, 0], [2, 0], [3, 0]]},
            ["part 'B': the polygon has zero area"],
        ),
        (
            {"name": "B", "polygon": SQUARE_B, "holes": [[[5, 5], [6, 5], [6, 6]]]},
            ["part 'B': hole 0 is not inside the polygon"],
        ),
        (
            {"name": "B", "polygon": SQUARE_B, "holes": [[[1.5, 0.5], [1.6, 0.5]]]},
            ["part 'B': hole 0 has fewer than three distinct vertices"],
        ),
        (
            {
                "name": "B",
                "polygon": SQUARE_B,
                "holes": [[[1.1, 0.1], [1.9, 0.9], [1.9, 0.3], [1.1, 0.9]]],
            },
            ["part 'B': hole 0 is self-intersecting"],
        ),
        (
            {"name": "B", "polygon": SQUARE_B, "holes": [[1.5, 0.5]]},
            ["part 'B': hole 0 point 0 must be [x, y]; got 1.5"],
        ),
        (
            {"name": "B", "polygon": SQUARE_B, "holes": ["ring"]},
            ["part 'B': hole 0 must be a list of [x, y] points"],
        ),
        ({"name": "B", "polygon": SQUARE_B, "holes": {}}, ["part 'B': 'holes' must be a list"]),
        ({"name": "A", "polygon": SQUARE_B}, ["duplicate part name 'A' (parts 0, 1)"]),
        ("B", ["part at index 1 must be an object", 'the string "B"']),
    ],
)
def test_part_faults(tmp_path, part, fragments):
    path = write(tmp_path, "part.json", doc([{"name": "A", "polygon": SQUARE_A}, part]))
    error(path, *fragments)


def test_the_message_has_the_documented_form(tmp_path):
    path = write(
        tmp_path,
        "x.json",
        doc([{"name": "B", "polygon": SQUARE_B, "holes": [[[5, 5], [6, 5], [6, 6]]]}]),
    )
    assert error(path) == f"{path}: part 'B': hole 0 is not inside the polygon"


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_nan_and_infinity_literals_are_refused(tmp_path, literal):
    text = json.dumps(doc()).replace("[2, 1]", f"[2, {literal}]")
    message = error(write(tmp_path, "nan.json", text), "part 'B': the polygon point 2", literal)
    assert "finite" in message
    text = json.dumps(doc()).replace('"format": 1', f'"format": {literal}')
    error(write(tmp_path, "nanfmt.json", text), f"unsupported format {literal}")


def test_overflowing_numbers_are_refused(tmp_path):
    text = json.dumps(doc()).replace("[2, 1]", "[2, 1e999]")
    error(write(tmp_path, "big.json", text), "part 'B': the polygon point 2", "too large")
    text = json.dumps(doc()).replace("[2, 1]", "[2, 1" + "0" * 400 + "]")
    error(write(tmp_path, "bigint.json", text), "part 'B': the polygon point 2", "too large")


def test_overlapping_parts_name_the_pairs_and_area(tmp_path):
    message = error(
        DATA / "overlap.json", "parts overlap in the given placement", "left and right (area 1)"
    )
    assert "apart" not in message
    parts = [
        {"name": "A", "polygon": [[0, 0], [2, 0], [2, 2], [0, 2]]},
        {"name": "B", "polygon": [[1, 1], [3, 1], [3, 3], [1, 3]]},
        {"name": "C", "polygon": [[1.5, 1.5], [1.75, 1.5], [1.75, 1.75], [1.5, 1.75]]},
    ]
    error(
        write(tmp_path, "three.json", doc(parts)),
        "A and B (area 1)",
        "A and C (area 0.0625)",
        "B and C (area 0.0625)",
    )
    # a part inside another's hole is fine; one that pokes out of the hole is not
    frame = {
        "name": "F",
        "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]],
        "holes": [[[1, 1], [3, 1], [3, 3], [1, 3]]],
    }
    inside = {"name": "P", "polygon": [[1, 1], [3, 1], [3, 3], [1, 3]]}
    assert load(write(tmp_path, "fits.json", doc([frame, inside]))).names == ("F", "P")
    poking = {"name": "P", "polygon": [[1, 1], [3.5, 1], [3.5, 3], [1, 3]]}
    error(write(tmp_path, "pokes.json", doc([frame, poking])), "F and P (area 1)")


# ---------------------------------------------------------------------------------------------
# JSON: writing


def test_save_and_load_preserve_polygons(tmp_path):
    for original in (load(DATA / "frame.json"), load(DATA / "frame.svg")):
        target = tmp_path / "saved.json"
        save_json(original, target)
        again = load_json(target)
        assert again.names == original.names and again.base == original.base
        assert again.name == original.name and again.groups == original.groups
        for a, b in zip(original.parts, again.parts, strict=True):
            pa, pb = a.polygons[0], b.polygons[0]
            np.testing.assert_array_equal(pa.exterior, pb.exterior)
            assert len(pa.holes) == len(pb.holes)
            for ha, hb in zip(pa.holes, pb.holes, strict=True):
                np.testing.assert_array_equal(ha, hb)
    assert json.loads(target.read_text())["format"] == 1


def test_dump_json_writes_format_1_and_round_trips_awkward_floats():
    third = 1.0 / 3.0
    parts = [
        {"name": "A", "polygon": [[0, 0], [third, 0], [third, math.pi], [0, 1e-7]]},
        {"name": "B", "polygon": [[third, 0], [1, 0], [1, 1], [third, 1]]},
    ]
    asm = loads_json(json.dumps(doc(parts, groups=[["A", "B"]])))
    dumped = dump_json(asm)
    assert set(dumped) == {"format", "name", "dimension", "base", "groups", "parts"}
    assert dumped["format"] == 1 and dumped["groups"] == [["A", "B"]]
    assert "holes" not in dumped["parts"][0]
    again = loads_json(json.dumps(dumped))
    np.testing.assert_array_equal(
        again.part("A").polygons[0].exterior, asm.part("A").polygons[0].exterior
    )


def test_save_json_to_an_unwritable_place(tmp_path):
    asm = load(DATA / "frame.json")
    with pytest.raises(InputError, match="cannot write"):
        save_json(asm, tmp_path / "no" / "such" / "dir.json")


# ---------------------------------------------------------------------------------------------
# SVG: geometry


def test_path_grammar():
    assert parse_path("M0 0L1 0L1 1z") == [[(0, 0), (1, 0), (1, 1)]]
    # implicit linetos after a moveto (relative after m), H/V, no separators before signs
    assert parse_path("m1,1 1,0 0,1-1,0z") == [[(1, 1), (2, 1), (2, 2), (1, 2)]]
    assert parse_path("M0 0H2V2H0Z") == [[(0, 0), (2, 0), (2, 2), (0, 2)]]
    assert parse_path("M.5.5l.5 0 0 .5") == [[(0.5, 0.5), (1, 0.5), (1, 1)]]
    assert parse_path("M0,0 L1e1,0 10,1E1") == [[(0, 0), (10, 0), (10, 10)]]
    # repeated command letters and several subpaths, the second relative to the first's start
    _, hole = parse_path("M0 0 L4 0 L4 4 L0 4 Z m1 1 l2 0 l0 2 l-2 0 z")
    assert hole == [(1, 1), (3, 1), (3, 3), (1, 3)]
    # a drawing command right after Z starts a new subpath at the old start point
    assert parse_path("M0 0 L1 0 L0 1 Z L-1 0 L0 -1") == [
        [(0, 0), (1, 0), (0, 1)],
        [(0, 0), (-1, 0), (0, -1)],
    ]
    for bad, fragment in [
        ("", "empty"),
        ("L0 0 1 1", "must start with a moveto"),
        ("M0 0 L1", "needs 2 numbers"),
        ("M0 0 H", "needs 1 number"),
        ("M0 0 X1 1", "unknown path command 'X'"),
        ("M0 0 L1 # 2", "unexpected '#'"),
        ("M0 0 L1 1 Z 2 2", "numbers after a closepath"),
    ]:
        with pytest.raises(ValueError, match=fragment):
            parse_path(bad)


def test_transform_grammar():
    m = parse_transform("translate(1, 2) rotate(90) scale(2 3)")
    want = (
        np.array([[1, 0, 1], [0, 1, 2], [0, 0, 1]])
        @ np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
        @ np.diag([2, 3, 1])
    )
    np.testing.assert_allclose(m, want, atol=1e-15)
    np.testing.assert_allclose(
        parse_transform("matrix(1,2,3,4,5,6)"), [[1, 3, 5], [2, 4, 6], [0, 0, 1]]
    )
    np.testing.assert_allclose(
        parse_transform("rotate(180 1 1)") @ [0, 0, 1], [2, 2, 1], atol=1e-15
    )
    np.testing.assert_allclose(parse_transform("skewX(45)")[0, 1], 1.0)
    np.testing.assert_allclose(parse_transform("scale(2)")[:2, :2], 2 * np.eye(2))
    for bad, fragment in [
        ("rotate(1 2)", "rotate takes 1 or 3 numbers; got 2"),
        ("translate()", "translate takes 1 or 2 numbers; got 0"),
        ("translate(1) garbage", "cannot read 'garbage'"),
        ("scale(x)", "scale: unexpected 'x'"),
    ]:
        with pytest.raises(ValueError, match=fragment):
            parse_transform(bad)


def test_svg_y_axis_is_flipped_and_transforms_compose():
    svg = """<svg>
      <rect id="R" x="0" y="0" width="2" height="1"/>
      <g transform="translate(10 0)">
        <g transform="rotate(90)">
          <polygon id="P" transform="scale(2)" points="0 0 1 0 1 1"/>
        </g>
      </g>
    </svg>"""
    asm = loads_svg(svg)
    # SVG y in [0, 1] is y in [-1, 0] in the assembly's y-up frame
    assert shape(asm, "R").equals(shapely.box(0, -1, 2, 0))
    # scale(2): (0,0) (2,0) (2,2); rotate(90): (0,0) (0,2) (-2,2); translate: (10,0) (10,2) (8,2)
    want = shapely.Polygon([(10, 0), (10, -2), (8, -2)])
    assert shape(asm, "P").symmetric_difference(want).area == pytest.approx(0, abs=1e-12)
    assert asm.part("P").polygons[0].area == pytest.approx(2.0)
    assert all(not np.signbit(v) or v != 0 for v in asm.part("R").polygons[0].exterior.ravel())


def test_svg_reflecting_transform_keeps_a_valid_part():
    asm = loads_svg('<svg><polygon id="P" transform="scale(-1 1)" points="0,0 1,0 0,1"/></svg>')
    poly = asm.part("P").polygons[0]
    assert poly.area == pytest.approx(0.5)  # reoriented ccw, positive area


def test_svg_defaults_for_name_and_base(tmp_path):
    path = write(
        tmp_path,
        "drawing.svg",
        '<svg><rect id="A" width="1" height="1"/><rect id="B" x="1" width="1" '
        'height="1" data-base="true"/></svg>',
    )
    asm = load(path)
    assert asm.name == "drawing" and asm.base == "B" and asm.source == str(path)
    asm = loads_svg('<svg><rect id="A" width="1" height="1" data-base="false"/></svg>')
    assert asm.name == "assembly" and asm.base == "A"


def test_svg_rect_units():
    asm = loads_svg('<svg><rect id="A" x="1px" y="0" width="2px" height="3" rx="0"/></svg>')
    assert shape(asm, "A").equals(shapely.box(1, -3, 3, 0))


# ---------------------------------------------------------------------------------------------
# SVG: faults, each naming the file, the part and the fault


@pytest.mark.parametrize(
    "curve", ["C 1 1 2 1 2 0", "c1 1 2 1 2 0", "S 1 1 2 0", "Q 1 1 2 0", "t 2 0", "A 1 1 0 0 1 2 0"]
)
def test_svg_curves_are_refused_naming_the_part(tmp_path, curve):
    path = write(tmp_path, "curve.svg", f'<svg><path id="blob" d="M0 0 {curve} L2 -2 Z"/></svg>')
    error(path, "part 'blob' (<path>)", f"curve command {curve[0]!r} is not supported")


@pytest.mark.parametrize(
    ("body", "fragments"),
    [
        (
            '<rect id="A" width="1" height="1"/><rect width="1" height="1" x="2"/>',
            ["shape 1 in document order (a <rect>) has no 'id'"],
        ),
        (
            '<rect id="R" width="2" height="2" rx="0.5"/>',
            ["part 'R' (<rect>): rounded corners (rx, ry) are not supported"],
        ),
        ('<rect id="R" width="2" height="2" ry="1"/>', ["part 'R' (<rect>): rounded corners"]),
        ('<rect id="R" width="0" height="2"/>', ["part 'R' (<rect>): a <rect> needs positive"]),
        ('<rect id="R" height="2"/>', ["part 'R' (<rect>): the attribute 'width' is missing"]),
        (
            '<rect id="R" width="2mm" height="2"/>',
            ["part 'R' (<rect>): width='2mm' is not a number"],
        ),
        (
            '<polygon id="P" points="0,0 1,0 1"/>',
            ["part 'P' (<polygon>): 'points' has an odd number"],
        ),
        ('<polygon id="P" points="0,0 1,0 a,1"/>', ["part 'P' (<polygon>): unexpected 'a'"]),
        ('<polygon id="P"/>', ["part 'P' (<polygon>): the attribute 'points' is missing"]),
        ('<polygon id="P" points="0,0 1,0 1,1e999"/>', ["part 'P' (<polygon>): ", "too large"]),
        ('<path id="Q"/>', ["part 'Q' (<path>): the attribute 'd' is missing"]),
        ('<path id="Q" d="L 1 1"/>', ["part 'Q' (<path>): path data must start with a moveto"]),
        (
            '<polygon id="P" transform="skew(3)" points="0,0 1,0 1,1"/>',
            ["part 'P': transform 'skew(3)': cannot read"],
        ),
        (
            '<g id="layer" transform="rotate(1,2)"><polygon id="P" points="0,0 1,0 1,1"/></g>',
            ["<g id='layer'>: transform 'rotate(1,2)': rotate takes 1 or 3 numbers"],
        ),
        (
            '<circle id="C" cx="0" cy="0" r="1"/>',
            ["<circle id='C'>: <circle> elements are not supported", "straight-segment <path>"],
        ),
        ('<g><polyline points="0,0 1,0 1,1"/></g>', ["<polyline>: <polyline> elements are not"]),
        (
            '<rect id="A" width="1" height="1" data-base="true"/>'
            '<rect id="B" x="1" width="1" height="1" data-base="true"/>',
            ["more than one part has data-base=\"true\": 'A', 'B'"],
        ),
        (
            '<rect id="A" width="1" height="1" data-base="yes"/>',
            ["part 'A' (<rect>): data-base must be \"true\" or \"false\"; got 'yes'"],
        ),
        ("<title>nothing</title>", ["no parts: the drawing has no <polygon>, <rect> or <path>"]),
        (
            '<polygon id="P" points="0,0 1,1 1,0 0,1"/>',
            ["part 'P': the polygon is self-intersecting"],
        ),
        ('<polygon id="P" points="0,0 1,0 2,0"/>', ["part 'P': the polygon has zero area"]),
        (
            '<polygon id="P" points="0,0 1,0 0,0"/>',
            ["part 'P': the polygon has fewer than three distinct vertices"],
        ),
        (
            '<path id="F" d="M0 0 H4 V4 H0 Z M5 5 h1 v1 z"/>',
            ["part 'F': hole 0 is not inside the polygon"],
        ),
        (
            '<rect id="A" width="1" height="1"/><rect id="A" x="1" width="1" height="1"/>',
            ["duplicate part name 'A' (parts 0, 1)"],
        ),
        (
            '<rect id="A" width="2" height="2"/><rect id="B" x="1" y="1" width="2" height="2"/>',
            ["parts overlap in the given placement: A and B (area 1)"],
        ),
    ],
)
def test_svg_faults(tmp_path, body, fragments):
    path = write(tmp_path, "bad.svg", f'<svg xmlns="http://www.w3.org/2000/svg">{body}</svg>')
    error(path, *fragments)


def test_svg_xml_errors(tmp_path):
    error(
        write(tmp_path, "broken.svg", "<svg>\n  <rect id='A'>\n</svg>"),
        "invalid SVG (XML) at line 3, column 3",
        "mismatched tag",
    )
    error(
        write(tmp_path, "html.svg", "<html><rect id='A' width='1' height='1'/></html>"),
        "the root element is <html>, not <svg>",
    )


def test_svg_shapes_in_foreign_namespaces_are_not_parts():
    svg = """<svg xmlns="http://www.w3.org/2000/svg" xmlns:x="urn:example">
      <x:rect id="meta" width="1" height="1"/>
      <rect id="A" width="1" height="1"/>
    </svg>"""
    assert loads_svg(svg).names == ("A",)


# ---------------------------------------------------------------------------------------------
# overlaps decided per pair, relative to the pair (issue 12): far parts, translation, scale


def _square(name, x, y, s):
    return planar_part(name, [[x, y], [x + s, y], [x + s, y + s], [x, y + s]])


def _box(name, x, y, z, s):
    return spatial_part(name, boxes=[[x, y, z, x + s, y + s, z + s]])


HINT = '; allow a depth with --overlap EPS or the file\'s "overlap"'


def test_identical_squares_overlap_even_beside_a_far_away_part():
    parts = [_square("A", 0, 0, 10), _square("B", 0, 0, 10), _square("far", 1e6, 0, 10)]
    with pytest.raises(InputError) as info:
        make_assembly("t", 2, parts)
    assert str(info.value) == (
        "t: parts overlap in the given placement: A and B (area 100) 10 deep" + HINT
    )
    text = json.dumps(
        doc(
            [
                {"name": p.name, "polygon": p.polygons[0].exterior.tolist()}
                for p in (parts[0], parts[1], parts[2])
            ]
        )
    )
    with pytest.raises(InputError, match=r"^f\.json: .*A and B \(area 100\) 10 deep; allow"):
        loads_json(text, "f.json")


def test_identical_boxes_overlap_even_beside_a_far_away_part():
    parts = [_box("A", 0, 0, 0, 1), _box("B", 0, 0, 0, 1), _box("far", 1e6, 0, 0, 1)]
    with pytest.raises(InputError) as info:
        make_assembly("t", 3, parts)
    assert str(info.value) == (
        "t: parts overlap in the given placement: A and B (volume 1) 1 deep" + HINT
    )
    pieces = [[[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]]
    tets = [spatial_part(n, convex_pieces=pieces) for n in "AB"] + [_box("far", 1e6, 0, 0, 1)]
    with pytest.raises(InputError, match=r"A and B \(volume 0.166667\)"):
        make_assembly("t", 3, tets)


def test_a_small_part_inside_a_large_one_overlaps():
    parts = [_square("big", 0, 0, 1e4), _square("small", 10, 10, 1)]
    with pytest.raises(InputError, match=r"big and small \(area 1\)"):
        make_assembly("t", 2, parts)
    boxes = [_box("big", 0, 0, 0, 1e3), _box("small", 10, 10, 10, 1)]
    with pytest.raises(InputError, match=r"big and small \(volume 1\)"):
        make_assembly("t", 3, boxes)


def _planar_scene(s, t, overlap=0.0):
    """Touching parts (squares in a row, two triangles sharing a diagonal, a peg in a frame's
    hole) of size ``s`` translated by ``t``; ``overlap`` pushes the second square into the
    first by that fraction of ``s``."""

    def at(points):
        return [[t + s * x, t + s * y] for x, y in points]

    return [
        planar_part("A", at([[0, 0], [1, 0], [1, 1], [0, 1]])),
        planar_part(
            "B", at([[1 - overlap, 0], [2 - overlap, 0], [2 - overlap, 1], [1 - overlap, 1]])
        ),
        planar_part("T1", at([[3, 0], [4.3, 0], [3, 1.7]])),
        planar_part("T2", at([[4.3, 0], [4.3, 1.7], [3, 1.7]])),
        planar_part(
            "frame",
            at([[0, 2], [3, 2], [3, 5], [0, 5]]),
            [at([[1, 3], [1, 4], [2, 4], [2, 3]])],
        ),
        planar_part("peg", at([[1, 3], [2, 3], [2, 4], [1, 4]])),
    ]


def _spatial_scene(s, t, overlap=0.0):
    def at(points):
        return [[t + s * c for c in p] for p in points]

    tet = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    opposite = [[1, 1, 1], [1, 0, 0], [0, 1, 0], [0, 0, 1]]  # across the face x + y + z = 1
    shifted = [[x + 3, y, z] for x, y, z in tet]
    return [
        spatial_part("A", boxes=[[*at([[0, 0, 0]])[0], *at([[1, 1, 1]])[0]]]),
        spatial_part("B", boxes=[[*at([[1 - overlap, 0, 0]])[0], *at([[2 - overlap, 1, 1]])[0]]]),
        spatial_part("T1", convex_pieces=[at(shifted)]),
        spatial_part("T2", convex_pieces=[at([[x + 3, y, z] for x, y, z in opposite])]),
    ]


SCALES = [
    pytest.param(scale, shift)  # a 1e-3 square at 1e6 was once "zero area" (ring_area)
    for scale in (1e-3, 1.0, 1e3)
    for shift in (0.0, 1e6)
]


@pytest.mark.parametrize(("scale", "shift"), SCALES)
def test_touching_planar_parts_load_at_any_scale_and_position(scale, shift):
    assert len(make_assembly("p", 2, _planar_scene(scale, shift)).parts) == 6
    with pytest.raises(InputError, match=r"A and B \(area "):
        make_assembly("p", 2, _planar_scene(scale, shift, overlap=0.25))
    far = _square("far", shift + 1e6 * max(scale, 1.0), 0, scale)
    assert len(make_assembly("p", 2, [*_planar_scene(scale, shift), far]).parts) == 7


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
@pytest.mark.parametrize("shift", [0.0, 1e6])
def test_touching_spatial_parts_load_at_any_scale_and_position(scale, shift):
    assert len(make_assembly("s", 3, _spatial_scene(scale, shift)).parts) == 4
    with pytest.raises(InputError, match=r"A and B \(volume "):
        make_assembly("s", 3, _spatial_scene(scale, shift, overlap=0.25))
    far = _box("far", shift + 1e6 * max(scale, 1.0), 0, 0, scale)
    assert len(make_assembly("s", 3, [*_spatial_scene(scale, shift), far]).parts) == 5


def test_parts_of_many_boxes_are_compared_piece_by_piece():
    """100 x 100 piece pairs (more than are compared at once): the overlap of two combs."""
    comb = [[i, 0, 0, i + 1, 1, 1] for i in range(0, 200, 2)]
    shifted = [[x0 + 1, y0, z0, x1 + 1, y1, z1] for x0, y0, z0, x1, y1, z1 in comb]
    a, b = spatial_part("A", boxes=comb), spatial_part("B", boxes=shifted)
    assert len(make_assembly("combs", 3, [a, b]).parts) == 2  # interleaved, touching
    inside = [[x0 + 0.5, y0, z0, x1 + 0.5, y1, z1] for x0, y0, z0, x1, y1, z1 in comb]
    with pytest.raises(InputError, match=r"A and C \(volume 50\)"):
        make_assembly("combs", 3, [a, b, spatial_part("C", boxes=inside)])
