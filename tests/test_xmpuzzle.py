"""BurrTools ``.xmpuzzle`` files: reading, assemblies of solutions, separation trees, export.

The small files are written here; the three real samples in ``$ASSEMBLYPLAN_BURR_SAMPLES`` are read
in place (never copied) and their tests skip when that directory is absent.
"""

from __future__ import annotations

import gzip
import json
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from assemblyplan.errors import InputError
from assemblyplan.io.burr_orientations import ORIENTATIONS, orientation
from assemblyplan.io.xmpuzzle import (
    FREED,
    Placement,
    Separation,
    first_separation_moves,
    level_string,
    parse_xmpuzzle,
    part_positions,
    piece_names,
    placed_cells,
    puzzle_assemblies,
    read_xmpuzzle,
    separation_faults,
    separation_from_plan,
    separation_info,
    separation_xml,
    solution_assembly,
    voxel_boxes,
    write_xmpuzzle,
)
from assemblyplan.plans import PlanNode

# BurrTools' own files, when the machine has them (not in the repository): its orientation
# table as JSON and a folder of its sample puzzles; the tests that read them skip otherwise.
ORIENTATION_JSON = Path(os.environ.get("ASSEMBLYPLAN_BURR_ORIENTATIONS", "/nonexistent"))
SAMPLES = Path(os.environ.get("ASSEMBLYPLAN_BURR_SAMPLES", "/nonexistent"))


def puzzle_text(shapes: str, problem: str, grid: str = '<gridType type="0"/>', comment="") -> str:
    return (
        f'<?xml version="1.0"?>\n<puzzle version="2">{grid}<colors/><shapes>{shapes}</shapes>'
        f"<problems>{problem}</problems><comment>{comment}</comment></puzzle>"
    )


# A 3x3x2 block with a through slot at (1, 1, *) and a 1x1x2 peg in it.
PEG_SHAPES = (
    '<voxel x="3" y="3" z="2" name="Block" type="0">####_########_####</voxel>'
    '<voxel x="1" y="1" z="2" name="Peg" type="0">#1#2</voxel>'
    '<voxel x="3" y="3" z="2" name="Result" type="0">##################</voxel>'
)
PEG_PROBLEM = (
    '<problem name="peg" state="2"><shapes><shape id="0" count="1"/><shape id="1" count="1"/>'
    '</shapes><result id="2"/><bitmap/><solutions><solution>'
    "<assembly>0 0 0 0 1 1 0 0</assembly>"
    "<separationInfo>2 0 0</separationInfo>"
    "</solution></solutions></problem>"
)
PEG = puzzle_text(PEG_SHAPES, PEG_PROBLEM, comment="Désigné à la main")

# Three unit cubes in an L: Base at the origin, P at +x, Q at +y.
L_SHAPES = (
    '<voxel x="1" y="1" z="1" name="Base" type="0">#</voxel>'
    '<voxel x="1" y="1" z="1" type="0">#</voxel>'
)
L_PROBLEM = (
    '<problem name="L"><shapes><shape id="0" count="1"/><shape id="1" count="2"/></shapes>'
    "<solutions><solution><assembly>0 0 0 0 1 0 0 0 0 1 0 0</assembly></solution>"
    "</solutions></problem>"
)
L = puzzle_text(L_SHAPES, L_PROBLEM)


def write(path: Path, text: str, *, compress: bool = True, encoding: str = "utf-8") -> Path:
    data = text.encode(encoding)
    path.write_bytes(gzip.compress(data) if compress else data)
    return path


def cell_set(cells) -> set[tuple[int, ...]]:
    return {tuple(int(v) for v in c) for c in np.asarray(cells).reshape(-1, 3)}


def box_cells(boxes) -> list[tuple[int, int, int]]:
    out = []
    for x0, y0, z0, x1, y1, z1 in boxes:
        out += [(x, y, z) for x in range(x0, x1) for y in range(y0, y1) for z in range(z0, z1)]
    return out


# ---------------------------------------------------------------------------------------------
# orientations


def test_orientation_table_is_the_48_signed_permutations():
    mats = np.array(ORIENTATIONS)
    assert mats.shape == (48, 3, 3)
    assert len({m.tobytes() for m in mats}) == 48
    for t, m in enumerate(mats):
        assert np.array_equal(m @ m.T, np.eye(3, dtype=int))
        assert round(np.linalg.det(m)) == (1 if t < 24 else -1)
    assert np.array_equal(orientation(0), np.eye(3, dtype=int))
    with pytest.raises(ValueError, match="out of range"):
        orientation(-1)
    assert not orientation(3).flags.writeable


def test_orientation_table_equals_burrtools_json():
    if not ORIENTATION_JSON.exists():
        pytest.skip("BurrTools' orientation table absent ($ASSEMBLYPLAN_BURR_ORIENTATIONS)")
    table = json.loads(ORIENTATION_JSON.read_text(encoding="utf-8"))["matrices"]
    assert [[list(r) for r in m] for m in ORIENTATIONS] == table


def reference_matrix(t: int) -> np.ndarray:
    if ORIENTATION_JSON.exists():
        return np.array(json.loads(ORIENTATION_JSON.read_text(encoding="utf-8"))["matrices"][t])
    return np.array(ORIENTATIONS[t])


# ---------------------------------------------------------------------------------------------
# voxel boxes


def check_boxes(cells) -> list[list[int]]:
    boxes = voxel_boxes(np.array(sorted(cells), dtype=int).reshape(-1, 3))
    covered = box_cells(boxes)
    assert all(b[i] < b[i + 3] for b in boxes for i in range(3))
    assert len(covered) == len(set(covered)), "boxes overlap"
    assert set(covered) == set(cells), "boxes do not cover exactly the cells"
    return boxes


def test_voxel_boxes_small_cases():
    assert check_boxes(set()) == []
    assert check_boxes({(2, 3, 4)}) == [[2, 3, 4, 3, 4, 5]]
    block = {(x, y, z) for x in range(3) for y in range(2) for z in range(4)}
    assert check_boxes(block) == [[0, 0, 0, 3, 2, 4]]
    # a block with a through slot needs 4 boxes
    slotted = {(x, y, z) for x in range(3) for y in range(3) for z in range(2)} - {
        (1, 1, 0),
        (1, 1, 1),
    }
    assert len(check_boxes(slotted)) == 4
    with pytest.raises(ValueError, match="integer"):
        voxel_boxes([[0.5, 0, 0]])


@given(st.sets(st.tuples(st.integers(-3, 3), st.integers(-2, 2), st.integers(0, 3)), max_size=60))
def test_voxel_boxes_cover_exactly_and_are_disjoint(cells):
    boxes = check_boxes(cells)
    assert len(boxes) <= len(cells)


# ---------------------------------------------------------------------------------------------
# reading small files


@pytest.mark.parametrize("compress", [True, False])
def test_peg_in_slot_reads_gzip_and_plain_with_latin1_comment(tmp_path, compress):
    path = write(tmp_path / "peg.xmpuzzle", PEG, compress=compress, encoding="latin-1")
    puzzle = read_xmpuzzle(path)
    assert puzzle.source == str(path)
    assert puzzle.comment == "Désigné à la main"
    block, peg, result = puzzle.shapes
    assert (block.name, block.size, block.hotspot) == ("Block", (3, 3, 2), (0, 0, 0))
    assert len(block.cells) == 16 and (1, 1, 0) not in cell_set(block.cells)
    assert peg.cells.tolist() == [[0, 0, 0], [0, 0, 1]] and peg.colors.tolist() == [1, 2]
    assert len(result.cells) == 18 and len(result.optional) == 0
    problem = puzzle.problems[0]
    assert problem.name == "peg" and problem.result == 2
    assert [(p.index, p.shape, p.copy, p.group) for p in problem.pieces] == [
        (0, 0, 0, 0),
        (1, 1, 0, 0),
    ]
    sol = problem.solutions[0]
    assert sol.placements == (Placement(0, 0, 0, 0), Placement(1, 1, 0, 0))
    assert sol.separation is None and sol.separation_info == (2, 0, 0)
    assert level_string(sol.separation_info) == "1"

    asm = solution_assembly(puzzle)
    assert asm.name == "peg problem 0 solution 0"
    assert asm.names == ("Block", "Peg") and asm.base == "Block" and asm.dimension == 3
    assert asm.source == str(path)
    assert len(asm.part("Block").pieces) == 4
    assert asm.part("Peg").bounds.tolist() == [[1, 1, 0], [2, 2, 2]]
    assert part_positions(puzzle) == {"Block": (0, 0, 0), "Peg": (1, 1, 0)}
    # the parts are exactly the placed voxels, which fill the result shape
    placed = set()
    for piece, placement in zip(problem.pieces, sol.placements, strict=True):
        placed |= cell_set(placed_cells(puzzle.shapes[piece.shape], placement))
    assert placed == cell_set(result.cells)


def test_plain_utf8_and_latin1_bytes_give_the_same_puzzle(tmp_path):
    a = read_xmpuzzle(write(tmp_path / "a.xmpuzzle", PEG, compress=False, encoding="utf-8"))
    b = read_xmpuzzle(write(tmp_path / "b.xmpuzzle", PEG, compress=True, encoding="latin-1"))
    assert a.comment == b.comment == "Désigné à la main"
    assert a.problems == b.problems


def test_groups_counts_and_nested_groups():
    shapes = (
        '<voxel x="1" y="1" z="1" name="C" type="0">#</voxel>'
        '<voxel x="1" y="1" z="1" name="D" type="0">#</voxel>'
    )
    problem = (
        "<problem><shapes>"
        '<shape id="0" min="1" max="3"><group group="1" count="2"/></shape>'
        '<shape id="1" count="2" group="1"/>'
        '<shape id="1"/>'
        "</shapes><solutions><solution>"
        "<assembly>0 0 0 0 1 0 0 0 2 0 0 0 3 0 0 0 4 0 0 0 5 0 0 0</assembly>"
        "</solution></solutions></problem>"
    )
    puzzle = parse_xmpuzzle(puzzle_text(shapes, problem), "g.xmpuzzle")
    pieces = puzzle.problems[0].pieces
    assert [(p.shape, p.copy, p.group) for p in pieces] == [
        (0, 0, 1),
        (0, 1, 1),
        (0, 2, 0),
        (1, 0, 1),
        (1, 1, 1),
        (1, 2, 0),
    ]
    assert piece_names(puzzle) == ("C-1", "C-2", "C-3", "D-1", "D-2", "D-3")
    asm = solution_assembly(puzzle)
    assert asm.groups == (("C-1", "C-2", "D-1", "D-2"),)
    assert asm.base == "C-1"


def test_rotated_placement_with_hotspot_follows_the_orientation_table():
    # an L of three cells in a 2x2x1 box with hotspot (1, 0, 0)
    shapes = (
        '<voxel x="2" y="2" z="1" hx="1" hy="0" hz="0" name="L" type="0">###_</voxel>'
        '<voxel x="1" y="1" z="1" name="Dot" type="0">#</voxel>'
    )
    problem = (
        '<problem><shapes><shape id="0"/><shape id="1"/></shapes><solutions><solution>'
        "<assembly>5 5 5 13 9 9 9 0</assembly></solution><solution>"
        "<assembly>0 0 0 30 9 9 9 0</assembly></solution></solutions></problem>"
    )
    puzzle = parse_xmpuzzle(puzzle_text(shapes, problem), "rot.xmpuzzle")
    shape = puzzle.shapes[0]
    assert shape.hotspot == (1, 0, 0)
    assert shape.cells.tolist() == [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    for k, (position, t) in enumerate([((5, 5, 5), 13), ((0, 0, 0), 30)]):
        placement = puzzle.problems[0].solutions[k].placements[0]
        assert placement == Placement(*position, t)
        expected = (shape.cells - [1, 0, 0]) @ reference_matrix(t).T + position
        assert cell_set(placed_cells(shape, placement)) == cell_set(expected)
        boxes = solution_assembly(puzzle, 0, k).part("L").pieces
        corners = np.vstack(boxes)
        assert corners.min(axis=0).tolist() == (expected.min(axis=0)).tolist()
        assert corners.max(axis=0).tolist() == (expected.max(axis=0) + 1).tolist()
    # by hand: R[13] maps (x, y, z) to ...
    m = np.array(ORIENTATIONS[13])
    hand = sorted((m @ (np.array(v) - [1, 0, 0]) + 5).tolist() for v in shape.cells.tolist())
    assert sorted(placed_cells(shape, Placement(5, 5, 5, 13)).tolist()) == hand


def test_unsupported_grids_are_refused():
    for kind, name in [(1, "triangular prisms"), (3, "rhombic dodecahedra")]:
        text = puzzle_text(L_SHAPES, L_PROBLEM, grid=f'<gridType type="{kind}"/>')
        with pytest.raises(InputError, match=rf"^x.xmpuzzle: unsupported grid: gridType {kind}"):
            parse_xmpuzzle(text, "x.xmpuzzle")
        with pytest.raises(InputError, match=name):
            parse_xmpuzzle(text, "x.xmpuzzle")
    # a missing gridType is the cube grid
    assert len(parse_xmpuzzle(puzzle_text(L_SHAPES, L_PROBLEM, grid="")).shapes) == 2


def test_broken_containers(tmp_path):
    good = gzip.compress(PEG.encode())
    broken = tmp_path / "broken.xmpuzzle"
    broken.write_bytes(good[: len(good) // 2])
    with pytest.raises(InputError, match=rf"^{broken}: not a valid gzip file"):
        read_xmpuzzle(broken)
    bad_xml = write(tmp_path / "bad.xmpuzzle", PEG.replace("</shapes>", "", 1))
    with pytest.raises(InputError, match=rf"^{bad_xml}: not well-formed XML \(.*line 2"):
        read_xmpuzzle(bad_xml)
    other = write(tmp_path / "other.xmpuzzle", "<svg/>")
    with pytest.raises(InputError, match="root element is <svg>"):
        read_xmpuzzle(other)
    with pytest.raises(InputError, match="no such file"):
        read_xmpuzzle(tmp_path / "missing.xmpuzzle")


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            "####_########_####</voxel>",
            "####_####</voxel>",
            "shape 0 'Block': the voxel text has 9",
        ),
        ("####_########_####</voxel>", "####_####x####_####</voxel>", "has 'x' at position 9"),
        (
            '<voxel x="3" y="3" z="2" name="Block"',
            '<voxel x="3" y="3" name="Block"',
            "no attribute 'z'",
        ),
        ('x="1" y="1" z="2" name="Peg"', 'x="1" y="one" z="2" name="Peg"', "attribute 'y'"),
        ('<shape id="1" count="1"/>', '<shape id="7" count="1"/>', "unknown shape id 7"),
        ('<result id="2"/>', '<result id="9"/>', "unknown shape id 9"),
        ("1 1 0 0</assembly>", "1 1 0 48</assembly>", "solution 0: piece 1: orientation 48"),
        ("1 1 0 0</assembly>", "1 1 0</assembly>", "piece 1: incomplete placement"),
        ("1 1 0 0</assembly>", "1 1 0 0 x</assembly>", "wrong number of placements: 3 given"),
        ("<separationInfo>2 0 0", "<separationInfo>2 0", "tree is incomplete"),
    ],
)
def test_faults_name_the_file_and_the_place(old, new, message):
    assert old in PEG
    with pytest.raises(InputError, match=r"^peg\.xmpuzzle: ") as info:
        parse_xmpuzzle(PEG.replace(old, new, 1), "peg.xmpuzzle")
    assert message in str(info.value)
    if "solution" in message:
        assert "problem 0 'peg'" in str(info.value)


def test_unplaced_pieces():
    text = PEG.replace("0 0 0 0 1 1 0 0", "0 0 0 0 x")
    puzzle = parse_xmpuzzle(text, "u.xmpuzzle")
    assert puzzle.problems[0].solutions[0].placements == (Placement(0, 0, 0, 0), None)
    with pytest.raises(InputError, match=r"^u\.xmpuzzle: problem 0 'peg': solution 0: piece 1"):
        solution_assembly(puzzle)
    assert solution_assembly(puzzle, skip_unplaced=True).names == ("Block",)
    assert part_positions(puzzle) == {"Block": (0, 0, 0)}
    # old files mark an unplaced piece by orientation 255
    old = parse_xmpuzzle(PEG.replace("1 1 0 0</assembly>", "0 0 0 255</assembly>"), "o")
    assert old.problems[0].solutions[0].placements[1] is None


def test_missing_problem_solution_and_no_solutions():
    puzzle = parse_xmpuzzle(PEG, "peg.xmpuzzle")
    with pytest.raises(InputError, match="no problem 3"):
        solution_assembly(puzzle, 3)
    with pytest.raises(InputError, match="no solution 1"):
        solution_assembly(puzzle, 0, 1)
    [(k, asm)] = list(puzzle_assemblies(puzzle))
    assert k == 0 and asm.names == ("Block", "Peg")
    empty = parse_xmpuzzle(
        PEG.replace(PEG_PROBLEM[PEG_PROBLEM.index("<solutions>") :], "</problem>")
    )
    with pytest.raises(InputError, match="stores no solutions"):
        puzzle_assemblies(empty)


def test_overlapping_pieces_are_reported_by_make_assembly():
    puzzle = parse_xmpuzzle(PEG.replace("1 1 0 0</assembly>", "0 0 0 0</assembly>"), "ov")
    with pytest.raises(InputError, match="overlap"):
        solution_assembly(puzzle)


# ---------------------------------------------------------------------------------------------
# separation trees


def leaf(pieces, start, moving, axis, sign=1):
    """Two states: ``start`` then the pieces at positions ``moving`` shifted far along axis."""
    start = np.array(start)
    final = start.copy()
    final[moving, axis] += 20000 * sign
    return Separation(tuple(pieces), np.array([start, final]))


def test_level_strings_follow_burrtools_moves_text():
    one = leaf((0, 1), [[0, 0, 0], [1, 0, 0]], [1], 0)
    assert level_string(one) == "1" and first_separation_moves(one) == 1
    # root 3 moves; left has a 3-state node; removed has only 2-state nodes
    states = np.array([[[0, 0, 0]] * 4, [[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 0, 0]]])
    left3 = Separation(
        (0, 3),
        np.array([[[0, 0, 0], [0, 0, 0]], [[0, 0, 0], [0, 1, 0]], [[0, 0, 0], [0, 20001, 0]]]),
    )
    removed = leaf((1, 2), [[0, 0, 0], [1, 0, 0]], [1], 0)
    root = Separation(
        (0, 1, 2, 3), np.concatenate([states, states[-1:], states[-1:]]), removed, left3
    )
    assert root.moves == 3
    assert level_string(root) == "3.2"
    assert separation_info(root) == (4, 3, 0, 0, 2, 0, 0)
    assert level_string(separation_info(root)) == "3.2"
    # a removed subtree with several states shows after the left one
    root2 = Separation(root.pieces, root.states, left3, removed)
    assert level_string(root2) == "3.2"
    assert level_string([4, 3, 0, 0, 3, 0, 0]) == "3.2.2"
    assert level_string([4, 2, 0, 0, 3, 0, 0]) == "3.2"
    assert first_separation_moves([4, 3, 0, 0, 3, 0, 0]) == 3
    with pytest.raises(ValueError, match="separationInfo"):
        level_string([4, 3])


def test_separation_faults_find_bad_replays():
    good = leaf((0, 1), [[0, 0, 0], [1, 0, 0]], [1], 0)
    assert separation_faults(good) == ()
    diagonal = Separation((0, 1), np.array([[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [2, 1, 0]]]))
    faults = separation_faults(diagonal)
    assert any("not along one axis" in f for f in faults)
    assert any("frees 0 of 2" in f for f in faults)
    early = Separation((0, 1), np.array([[[0, 0, 0], [20001, 0, 0]], [[0, 0, 0], [20001, 0, 0]]]))
    assert any("before the last state" in f for f in separation_faults(early))
    wrong_child = Separation(
        (0, 1, 2),
        np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 0, 0], [20001, 0, 0], [20002, 0, 0]]]),
        removed=leaf((1, 2), [[0, 0, 0], [5, 0, 0]], [1], 0),
    )
    assert any("does not start where" in f for f in separation_faults(wrong_child))


def test_stored_separation_reads_and_replays():
    sep_xml = (
        '<separation><pieces count="3">0 1 2</pieces>'
        "<state><dx>0 1 0</dx><dy>0 0 1</dy><dz>0 0 0</dz></state>"
        "<state><dx>0 1 0</dx><dy>0 0 1</dy><dz>0 1 0</dz></state>"
        "<state><dx>0 20001 0</dx><dy>0 0 1</dy><dz>0 1 0</dz></state>"
        '<separation type="left"><pieces count="2">0 2</pieces>'
        "<state><dx>5 5</dx><dy>0 1</dy><dz>0 0</dz></state>"
        "<state><dx>5 5</dx><dy>0 -29999</dy><dz>0 0</dz></state></separation>"
        "</separation>"
    )
    text = L.replace("0 1 0 0</assembly>", "0 1 0 0</assembly>" + sep_xml)
    puzzle = parse_xmpuzzle(text, "l.xmpuzzle")
    sep = puzzle.problems[0].solutions[0].separation
    assert sep is not None and sep.pieces == (0, 1, 2)
    assert sep.states[:, 1].tolist() == [[1, 0, 0], [1, 0, 1], [20001, 0, 1]]
    assert sep.removed is None and sep.left is not None and sep.left.pieces == (0, 2)
    assert separation_faults(sep) == ()
    assert level_string(sep) == "2" and first_separation_moves(sep) == 2
    assert separation_info(sep) == (3, 2, 0, 0, 0)
    # the sub-separation must hold the pieces its parent's last state leaves
    bad = text.replace('<pieces count="2">0 2</pieces>', '<pieces count="2">0 1</pieces>')
    with pytest.raises(InputError, match=r"solution 0: separation\.left: lists pieces \[0, 1\]"):
        parse_xmpuzzle(bad, "l.xmpuzzle")
    short = text.replace("<dz>0 1 0</dz></state>", "<dz>0 1</dz></state>", 1)
    with pytest.raises(InputError, match="state 1: <dz> has 2 numbers; expected 3"):
        parse_xmpuzzle(short, "l.xmpuzzle")


# ---------------------------------------------------------------------------------------------
# replaying a separation on the voxels


def replay_is_free(puzzle, problem, solution, sep) -> None:
    """Every state, and every unit step between states, leaves the pieces disjoint.

    Positions in a state are the placement positions plus an offset (up to one translation per
    node, which does not matter). The removing move is followed until the moving pieces' box
    is clear of the others'.
    """
    prob = puzzle.problems[problem]
    sol = prob.solutions[solution]

    def cells(i, offset):
        piece = prob.pieces[i]
        return placed_cells(puzzle.shapes[piece.shape], sol.placements[i]) + offset

    def disjoint(groups):
        allc = np.vstack(groups)
        return len(cell_set(allc)) == len(allc)

    def walk(node):
        pieces = list(node.pieces)
        base = np.array([sol.placements[i].position for i in pieces])
        for k in range(node.states.shape[0]):
            offsets = node.states[k] - base
            if k == node.states.shape[0] - 1:
                break
            assert disjoint([cells(i, offsets[j]) for j, i in enumerate(pieces)]), (node, k)
            d = node.states[k + 1] - node.states[k]
            moved = np.any(d != 0, axis=1)
            step = d[moved][0]
            axis = int(np.flatnonzero(step)[0])
            unit = np.sign(step)
            last = k + 1 == node.states.shape[0] - 1
            n_steps = 64 if last else int(abs(step[axis]))
            for u in range(1, n_steps + 1):
                moving = [cells(i, offsets[j] + u * unit) for j, i in enumerate(pieces) if moved[j]]
                still = [cells(i, offsets[j]) for j, i in enumerate(pieces) if not moved[j]]
                assert disjoint(moving + still), (node.pieces, k, u)
                if last:
                    m, s = np.vstack(moving), np.vstack(still)
                    if m[:, axis].min() > s[:, axis].max() or m[:, axis].max() < s[:, axis].min():
                        break
            else:
                assert not last, "the removed pieces never clear the others"
        for child in (node.removed, node.left):
            if child is not None:
                walk(child)

    walk(sep)


# ---------------------------------------------------------------------------------------------
# export


def test_export_peg_plan_round_trips_through_a_file(tmp_path):
    src = write(tmp_path / "peg.xmpuzzle", PEG, compress=False, encoding="latin-1")
    puzzle = read_xmpuzzle(src)
    zero = (0.0, 0.0, 0.0)
    tree = PlanNode(
        ("Block", "Peg"),
        ({"Block": zero, "Peg": zero}, {"Block": zero, "Peg": (0.0, 0.0, 1.0)}),
        {"Block": zero, "Peg": (0.0, 0.0, 1.0)},
    )
    sep = separation_from_plan(puzzle, 0, 0, tree)
    assert sep.pieces == (0, 1)
    assert sep.states.tolist() == [
        [[0, 0, 0], [1, 1, 0]],
        [[0, 0, 0], [1, 1, 1]],
        [[0, 0, 0], [1, 1, 20001]],
    ]
    assert sep.removed is None and sep.left is None
    assert level_string(sep) == "2" and first_separation_moves(sep) == 2
    replay_is_free(puzzle, 0, 0, sep)

    dst = tmp_path / "out.xmpuzzle"
    write_xmpuzzle(src, dst, 0, 0, sep)
    assert dst.read_bytes()[:2] == b"\x1f\x8b"
    again = read_xmpuzzle(dst)
    stored = again.problems[0].solutions[0]
    assert stored.separation_info is None  # replaced
    assert stored.separation is not None
    assert stored.separation.pieces == sep.pieces
    assert np.array_equal(stored.separation.states, sep.states)
    assert again.comment == "Désigné à la main"
    assert gzip.decompress(dst.read_bytes()).decode("latin-1").count("<separation>") == 1
    assert again.problems[0].pieces == puzzle.problems[0].pieces
    assert again.problems[0].solutions[0].placements == puzzle.problems[0].solutions[0].placements
    # writing again replaces the separation instead of adding one
    write_xmpuzzle(dst, dst, 0, 0, sep)
    assert gzip.decompress(dst.read_bytes()).decode("latin-1").count("<separation>") == 1


def test_export_several_escape_groups_and_a_child(tmp_path):
    puzzle = parse_xmpuzzle(L, "l.xmpuzzle")
    names = piece_names(puzzle)
    assert names == ("Base", "S2-1", "S2-2")
    zero = (0.0, 0.0, 0.0)
    start = dict.fromkeys(names, zero)
    # P (+x) and Q (+y) leave the base at once: removed P, then a left node removing Q
    tree = PlanNode(names, (start,), {"Base": zero, "S2-1": (1.0, 0, 0), "S2-2": (0, 1.0, 0)})
    sep = separation_from_plan(puzzle, 0, 0, tree)
    assert sep.pieces == (0, 1, 2) and sep.removed is None
    assert sep.states[-1].tolist() == [[0, 0, 0], [20001, 0, 0], [0, 1, 0]]
    assert sep.left is not None and sep.left.pieces == (0, 2)
    assert sep.left.states.tolist() == [[[0, 0, 0], [0, 1, 0]], [[0, 0, 0], [0, 20001, 0]]]
    assert separation_info(sep) == (2, 2, 0, 0, 0) and level_string(sep) == "1"
    replay_is_free(puzzle, 0, 0, sep)

    # no group stands still: the base's group is "left"; the pair leaves together, then splits
    esc = {"Base": (0, -1.0, 0), "S2-1": (0, 1.0, 0), "S2-2": (0, 1.0, 0)}
    pair = ("S2-1", "S2-2")
    child = PlanNode(
        pair,
        ({"S2-1": (0, 3.0, 0), "S2-2": (0, 3.0, 0)}, {"S2-1": (0, 3.0, 0), "S2-2": (0, 4.0, 0)}),
        {"S2-1": zero, "S2-2": (0, 1.0, 0)},
    )
    with_child = PlanNode(names, (start,), esc, (child,))
    sep = separation_from_plan(puzzle, 0, 0, with_child)
    assert sep.states[-1].tolist() == [[0, 0, 0], [1, 20000, 0], [0, 20001, 0]]
    assert sep.left is None and sep.removed is not None
    assert sep.removed.pieces == (1, 2)
    assert sep.removed.states.tolist() == [
        [[1, 3, 0], [0, 4, 0]],
        [[1, 3, 0], [0, 5, 0]],
        [[1, 3, 0], [0, 20005, 0]],
    ]
    assert separation_faults(sep) == ()
    assert level_string(sep) == "1.2" and separation_info(sep) == (2, 0, 3, 0, 0)
    # without the child the pair stays together: no subtree
    assert separation_from_plan(puzzle, 0, 0, PlanNode(names, (start,), esc)).removed is None

    src = write(tmp_path / "l.xmpuzzle", L)
    write_xmpuzzle(src, tmp_path / "l2.xmpuzzle", 0, 0, sep)
    back = read_xmpuzzle(tmp_path / "l2.xmpuzzle").problems[0].solutions[0].separation
    assert back is not None and back.removed is not None
    assert np.array_equal(back.removed.states, sep.removed.states)
    assert separation_info(back) == separation_info(sep)


def test_export_refuses_what_burrtools_cannot_store():
    puzzle = parse_xmpuzzle(L, "l.xmpuzzle")
    names = piece_names(puzzle)
    zero = (0.0, 0.0, 0.0)
    start = dict.fromkeys(names, zero)
    esc = {"Base": zero, "S2-1": (1.0, 0, 0), "S2-2": (0, 1.0, 0)}

    def plan(*waypoints, escape=esc):
        return PlanNode(names, (start, *waypoints), escape)

    cases = {
        "not along one axis": {"Base": zero, "S2-1": (1.0, 1.0, 0), "S2-2": zero},
        "moves 3 groups": {"Base": zero, "S2-1": (1.0, 0, 0), "S2-2": (0, 1.0, 0)},
        "not whole voxel units": {"Base": zero, "S2-1": (0.5, 0, 0), "S2-2": zero},
    }
    for message, waypoint in cases.items():
        with pytest.raises(ValueError, match=f"not representable in BurrTools moves: .*{message}"):
            separation_from_plan(puzzle, 0, 0, plan(waypoint))
    with pytest.raises(ValueError, match="stuck"):
        separation_from_plan(puzzle, 0, 0, plan(escape=None))
    # a common translation adds no state; a tiny float error is tolerated
    shifted = {"Base": (2.0, 0, 0), "S2-1": (2.0, 0, 0), "S2-2": (2.0, 0, 1e-9)}
    assert separation_from_plan(puzzle, 0, 0, plan(shifted)).moves == 1
    with pytest.raises(InputError, match="leaves out the placed parts"):
        separation_from_plan(puzzle, 0, 0, PlanNode(names[:2], (start,), esc))
    with pytest.raises(InputError, match="does not place"):
        separation_from_plan(
            puzzle, 0, 0, PlanNode((*names, "X"), ({**start, "X": zero},), {**esc, "X": zero})
        )


def test_separation_xml_is_burrtools_shaped():
    sep = Separation(
        (0, 1, 2),
        np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 0, 0], [20001, 0, 0], [20002, 0, 0]]]),
        removed=leaf((1, 2), [[1, 0, 0], [2, 0, 0]], [1], 0),
    )
    elem = separation_xml(sep)
    assert elem.tag == "separation" and "type" not in elem.attrib
    assert elem.find("pieces").attrib == {"count": "3"} and elem.find("pieces").text == "0 1 2"
    assert [s.find("dx").text for s in elem.findall("state")] == ["0 1 2", "0 20001 20002"]
    [sub] = elem.findall("separation")
    assert sub.get("type") == "removed"
    assert sub.findall("state")[1].find("dx").text == "1 20002"


# ---------------------------------------------------------------------------------------------
# the real samples


def sample(name: str):
    path = SAMPLES / f"{name}.xmpuzzle"
    if not path.exists():
        pytest.skip(f"{path} absent")
    return read_xmpuzzle(path)


@pytest.mark.parametrize("name", ["AlPackino", "CubeInCage", "PelikanBurr"])
def test_samples_load_assemble_and_replay(name):
    puzzle = sample(name)
    for problem in puzzle.problems:
        pairs = list(puzzle_assemblies(puzzle, problem.index))
        assert [k for k, _ in pairs] == [s.index for s in problem.solutions]
        result = puzzle.shapes[problem.result]
        for (k, asm), sol in zip(pairs, problem.solutions, strict=True):
            assert asm.names == piece_names(puzzle, problem.index)
            assert asm.base == asm.names[0]
            placed = set()
            for piece, placement in zip(problem.pieces, sol.placements, strict=True):
                cells = cell_set(placed_cells(puzzle.shapes[piece.shape], placement))
                placed |= cells
                # the part's boxes have the volume of its voxels (and cover them: test above)
                part = asm.parts[piece.index]
                volume = sum(np.prod(np.ptp(box, axis=0)) for box in part.pieces)
                assert volume == len(cells) == len(puzzle.shapes[piece.shape].cells)
            # the pieces fill the target: every filled cell, never outside the optional ones
            assert cell_set(result.cells) <= placed
            assert placed <= cell_set(result.cells) | cell_set(result.optional)
            sep = sol.separation
            assert sep is not None
            assert separation_faults(sep) == ()
            positions = np.array([sol.placements[i].position for i in sep.pieces])
            assert np.array_equal(sep.states[0], positions)
            replay_is_free(puzzle, problem.index, k, sep)


def test_alpackino_packing_box_is_a_piece():
    puzzle = sample("AlPackino")
    [problem] = puzzle.problems
    assert len(problem.pieces) == 13 and len(problem.solutions) == 1
    assert piece_names(puzzle)[:3] == ("Box", "S2-1", "S2-2")
    sep = problem.solutions[0].separation
    assert first_separation_moves(sep) == 1
    assert level_string(sep) == "1.1.1.1.1.2.1.3.1.2.1.2"
    # the first move takes piece 2 out along +z (older files shift by 30000)
    freed = np.flatnonzero(np.any(np.abs(sep.states[-1]) > FREED, axis=1))
    assert [sep.pieces[i] for i in freed] == [2]
    assert sep.states[-1][freed[0]].tolist() == [1, 4, 30003]


def test_cube_in_cage_groups_and_multi_move_separation():
    puzzle = sample("CubeInCage")
    [problem] = puzzle.problems
    assert [p.group for p in problem.pieces] == [1, 1, 1, 0, 0, 0]
    asm = solution_assembly(puzzle)
    assert asm.groups == (("Frame1", "Frame2-1", "Frame2-2"),)
    sep = problem.solutions[0].separation
    assert sep.pieces == (0, 3, 4, 5, 1, 2)
    assert sep.moves == first_separation_moves(sep) == 4
    assert separation_info(sep) == (5, 10, 4, 0, 0, 0, 0)
    assert level_string(sep) == "4.9.3"
    # the cage (one group) is what is left at the end, with no subtree
    assert sep.left.left.pieces == (0, 5, 1, 2) and sep.left.left.left is None


def test_pelikan_burr_takes_98_moves():
    puzzle = sample("PelikanBurr")
    sep = puzzle.problems[0].solutions[0].separation
    assert first_separation_moves(sep) == 98
    assert level_string(sep) == "98.2.4.2"
    assert sep.removed.pieces == (3, 4)


def test_sample_separation_survives_write_and_read(tmp_path):
    puzzle = sample("CubeInCage")
    sep = puzzle.problems[0].solutions[0].separation
    dst = tmp_path / "cage.xmpuzzle"
    write_xmpuzzle(SAMPLES / "CubeInCage.xmpuzzle", dst, 0, 0, sep)
    back = read_xmpuzzle(dst)
    again = back.problems[0].solutions[0].separation
    assert separation_info(again) == separation_info(sep)
    assert np.array_equal(again.left.states, sep.left.states)
    assert back.comment == puzzle.comment
