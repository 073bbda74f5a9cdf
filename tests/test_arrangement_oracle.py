"""The exact arrangement oracle (``tests/arrangement_oracle.py``) on cases with known answers.

Hand-made planar assemblies with slanted edges and exact contacts: a block lifting off a base,
a peg in a V-notch, parts locked in a closed pocket (tight and with room to rattle), a
two-step L-pocket, dovetails; with two moving parts, a stack, a pair that jams a dovetail, a
block resting on a locked plug (``partial``), and a part that must make way for another.
Then the pieces of the method itself: the cells of a plane tile it and are each free or
blocked as a whole, the tests of triples, and the input checks.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import pytest

try:  # tests/ on sys.path (rootdir-less "prepend" import mode)
    from arrangement_oracle import (
        FreeComplex,
        convex_hull,
        decide,
        decide_assembly,
        merge_convex,
        obstacle,
        overlapping,
        pair_escapes,
        pair_plane,
        triangulate,
        triple_nonempty,
        triple_unbounded,
    )
except ImportError:  # pragma: no cover - tests/ is a package
    from tests.arrangement_oracle import (
        FreeComplex,
        convex_hull,
        decide,
        decide_assembly,
        merge_convex,
        obstacle,
        overlapping,
        pair_escapes,
        pair_plane,
        triangulate,
        triple_nonempty,
        triple_unbounded,
    )


def box(x0: int, y0: int, x1: int, y1: int) -> list[tuple[int, int]]:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


BASE = [box(0, -1, 6, 0)]
V_NOTCH = triangulate([(0, 0), (6, 0), (6, 3), (4, 3), (3, 1), (2, 3), (0, 3)])
DOVETAIL = triangulate([(0, 0), (6, 0), (6, 3), (4, 3), (5, 1), (1, 1), (2, 3), (0, 3)])
DOVE_PLUG = [(1, 1), (5, 1), (4, 3), (2, 3)]
# a frame around a hexagonal hole (1,2) (2,1) (4,1) (5,2) (4,3) (2,3), as convex pieces
FRAME = [
    box(0, 0, 6, 1),
    box(0, 3, 6, 4),
    [(0, 1), (2, 1), (1, 2), (0, 2)],
    [(0, 2), (1, 2), (2, 3), (0, 3)],
    [(4, 1), (6, 1), (6, 2), (5, 2)],
    [(5, 2), (6, 2), (6, 3), (4, 3)],
]
HEXAGON = [(1, 2), (2, 1), (4, 1), (5, 2), (4, 3), (2, 3)]
# an L-shaped pocket open upwards on the right: slide right along the floor, then lift
L_RING = [(0, 0), (5, 0), (5, 3), (4, 3), (4, 1), (1, 1), (1, 2), (3, 2), (3, 3), (0, 3)]
L_POCKET = triangulate(L_RING)


# --------------------------------------------------------------------------- one moving part
def test_block_on_a_base_lifts_off() -> None:
    out = decide([BASE, [box(1, 0, 2, 1)]])
    assert out.verdict == "disassemblable" and out.pairs == {(0, 1): True}


def test_slanted_block_on_a_slanted_roof_lifts_off() -> None:
    roof = triangulate([(0, 0), (4, 0), (4, 2), (0, 4)])
    wedge = [(2, 3), (4, 2), (4, 3)]  # its long edge lies on the roof
    assert decide([roof, [wedge]]).verdict == "disassemblable"


def test_peg_in_a_v_notch_lifts_out() -> None:
    assert decide([V_NOTCH, [[(3, 1), (4, 3), (2, 3)]]]).verdict == "disassemblable"
    tall = triangulate([(3, 1), (4, 3), (4, 5), (2, 5), (2, 3)])
    assert decide([V_NOTCH, tall]).verdict == "disassemblable"


def test_part_locked_in_a_closed_pocket() -> None:
    tight = decide([FRAME, [HEXAGON]])
    assert tight.verdict == "interlocked"
    plane = pair_plane(FRAME, [convex_hull(HEXAGON)])
    start = plane.cells[plane.locate((0, 0))]
    assert start.dim == 0 and start.free and not start.faces and not start.cofaces
    loose = decide([FRAME, [box(2, 1, 3, 2)]])  # room to rattle, never out
    assert loose.verdict == "interlocked"
    loose_plane = pair_plane(FRAME, [convex_hull(box(2, 1, 3, 2))])
    assert loose_plane.cells[loose_plane.locate((0, 0))].cofaces  # it does move


def test_two_step_l_pocket() -> None:
    """Right along the floor, then up through the opening; with the opening too narrow for
    the block it stays inside."""
    assert decide([L_POCKET, [box(1, 1, 2, 2)]]).verdict == "disassemblable"
    wide = decide([L_POCKET, [box(1, 1, 3, 2)]])  # two wide: its way up is one wide
    assert wide.verdict == "interlocked"


def test_dovetail_plug_is_locked_but_a_v_would_not_be() -> None:
    assert decide([DOVETAIL, [DOVE_PLUG]]).verdict == "interlocked"
    slanted = triangulate([(0, 0), (6, 0), (6, 3), (5, 3), (4, 1), (2, 1), (1, 3), (0, 3)])
    assert decide([slanted, [[(2, 1), (4, 1), (5, 3), (1, 3)]]]).verdict == "disassemblable"


def test_diagonal_exit_along_a_slanted_channel() -> None:
    """A channel up and to the right: the slanted block leaves along it; where the channel
    turns into a vertical shaft one unit wide the block (two wide) cannot turn with it."""
    floor = box(0, -1, 9, 0)
    block = [(2, 0), (3, 0), (4, 1), (3, 1)]
    straight = [
        floor,
        *triangulate([(0, 0), (2, 0), (7, 5), (0, 5)]),
        *triangulate([(3, 0), (9, 0), (9, 5), (8, 5)]),
    ]
    assert decide([straight, [block]]).verdict == "disassemblable"
    turning = [
        floor,
        *triangulate([(0, 0), (2, 0), (5, 3), (5, 5), (0, 5)]),
        *triangulate([(3, 0), (9, 0), (9, 5), (6, 5), (6, 3)]),
    ]
    assert overlapping([turning, [[(2, 0), (3, 0), (6, 3), (5, 3)]]]) == []
    assert decide([turning, [block]]).verdict == "interlocked"


# --------------------------------------------------------------------------- two moving parts
def test_stack_comes_apart() -> None:
    out = decide([BASE, [box(0, 0, 2, 1)], [box(0, 1, 1, 2)]])
    assert out.verdict == "disassemblable"
    assert out.pairs == {(0, 1): True, (0, 2): True, (1, 2): True}


def test_two_halves_jam_a_dovetail() -> None:
    """Each half alone slides to the middle and out; together neither can move at all."""
    left, right = [(1, 1), (3, 1), (3, 3), (2, 3)], [(3, 1), (5, 1), (4, 3), (3, 3)]
    assert pair_escapes(DOVETAIL, [left]) and pair_escapes(DOVETAIL, [right])
    out = decide([DOVETAIL, [left], [right]])
    assert out.verdict == "interlocked" and all(out.pairs.values())
    assert out.separates is False and out.cells == 1


def test_block_on_a_locked_plug_is_partial() -> None:
    out = decide([DOVETAIL, [DOVE_PLUG], [box(2, 3, 3, 4)]])
    assert out.verdict == "partial"
    assert out.pairs == {(0, 1): False, (0, 2): True, (1, 2): True}


def test_two_parts_locked_with_the_base_are_interlocked_without_a_search() -> None:
    out = decide([FRAME, [box(2, 1, 3, 2)], [box(3, 1, 4, 2)]])
    assert out.verdict == "interlocked" and out.cells == 0


def test_a_part_makes_way_for_another() -> None:
    """B sits under the lip of the L-pocket and can leave only to the right and up, through
    the place of A; A leaves first. A part too wide for the way up stays: ``partial``."""
    b, a = box(1, 1, 2, 2), box(3, 1, 4, 3)
    assert overlapping([L_POCKET, [b], [a]]) == []
    out = decide([L_POCKET, [b], [a]])
    assert out.verdict == "disassemblable" and out.separates
    assert decide([L_POCKET, [box(1, 1, 3, 2)], [a]]).verdict == "partial"


def test_three_parts_nested_coordination() -> None:
    """A block wedged between two slanted parts in a V: all three touch one another."""
    out = decide([V_NOTCH, [[(3, 1), (4, 3), (3, 3)]], [[(3, 1), (3, 3), (2, 3)]]])
    assert out.verdict == "disassemblable"


# --------------------------------------------------------------------------- the machinery
def test_cells_tile_the_plane_and_are_free_or_blocked_whole() -> None:
    obstacles = sorted(
        {obstacle(p, q) for p in merge_convex(DOVETAIL) for q in [convex_hull(DOVE_PLUG)]}
    )
    plane = FreeComplex(obstacles)
    xs = [Fraction(k, 2) for k in range(-14, 15)]
    ys = [Fraction(k, 3) for k in range(-18, 19, 2)]
    for x, y in itertools.product(xs, ys):
        holding = [c for c in plane.cells if c.contains((x, y))]
        assert len(holding) == 1, (x, y)
        assert holding[0].free == (not plane.blocked((x, y))), (x, y)
    for c in plane.cells:
        for f in c.faces:
            assert c.free and plane.cells[f].free and plane.cells[f].dim < c.dim


def test_triple_tests() -> None:
    """Cells of the three planes of ``a``, ``b`` and ``b - a``."""
    plane = FreeComplex([convex_hull(box(0, 0, 1, 1))])
    half = next(c for c in plane.cells if c.xhi is None)  # x > 1
    point = plane.cells[plane.locate((1, 1))]
    assert triple_nonempty([half, half, half])
    assert triple_nonempty([point, point, plane.cells[plane.locate((0, 0))]])
    assert not triple_nonempty([point, point, half])  # b - a = 0 is not beyond x = 1
    assert triple_unbounded([half, half, half])
    assert not triple_unbounded([point, point, plane.cells[plane.locate((0, 0))]])


def test_merge_keeps_the_union() -> None:
    pieces = triangulate([(0, 0), (4, 0), (4, 3), (3, 3), (3, 1), (1, 1), (1, 3), (0, 3)])
    merged = merge_convex(pieces)
    assert len(merged) < len(pieces)
    area = sum(abs(_area(p)) for p in merged)
    assert area == 4 * 3 - 2 * 2


def _area(poly: tuple[tuple[Fraction, Fraction], ...]) -> Fraction:
    n = len(poly)
    s = sum(
        (poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1] for i in range(n)),
        Fraction(0),
    )
    return s / 2


def test_an_assembly_is_read_from_its_own_pieces() -> None:
    from assemblyplan.problem import make_assembly, planar_part

    ring = [(0, 0), (6, 0), (6, 3), (4, 3), (5, 1), (1, 1), (2, 3), (0, 3)]
    asm = make_assembly(
        "dove",
        2,
        [planar_part("F", ring), planar_part("A", DOVE_PLUG), planar_part("B", box(2, 3, 3, 4))],
    )
    assert decide_assembly(asm).verdict == "partial"


def test_input_checks() -> None:
    with pytest.raises(ValueError, match="overlap"):
        decide([BASE, [box(0, -1, 1, 1)]])
    with pytest.raises(ValueError, match="1 to 3"):
        decide([BASE, [box(0, 0, 1, 1)], [box(1, 0, 2, 1)], [box(2, 0, 3, 1)]])
    with pytest.raises(ValueError, match="no area"):
        decide([BASE, [[(0, 0), (1, 1), (2, 2)]]])
    assert decide([BASE]).verdict == "disassemblable"
    floats = decide([[[(0.0, -1.0), (2.0, -1.0), (2.0, 0.0), (0.0, 0.0)]], [box(0, 0, 1, 1)]])
    assert floats.verdict == "disassemblable"
