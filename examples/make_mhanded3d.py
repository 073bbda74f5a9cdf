"""Generate the spatial m-handed examples ``examples/mhanded3d-*.json`` (paper §4.2.2).

    .venv/bin/python examples/make_mhanded3d.py      # run from the project root

Writes each assembly (format 1, ``dimension`` 3, convex pieces, one piece per line) and its
expected answer ``mhanded3d-*.expected.json``; ``examples/README.md`` explains them.

* ``mhanded3d-six-pyramids``: the cube ``[-1, 1]^3`` cut into the six pyramids over its faces,
  which meet at its centre; the pyramid under the bottom face is the base.
* ``mhanded3d-fig8-extruded``: the planar ``fig8-four-hands.json`` with every convex piece a
  prism 2 high, between a plate under and a plate over everything, both of the hub.
* ``mhanded3d-fig8-16-extruded``: ``fig8-16-parts.json`` extruded the same way.
* ``mhanded3d-two-pegs``: a holder with two pockets, each under a lip, holding the two pegs of
  one staple.
* ``mhanded3d-six-struts``: six convex struts in three perpendicular pairs, their contact faces
  tilted so that no proper subset comes out alone (Snoeyink and Stolfi 1994); the vertices
  are computed exactly, with fractions, and scaled to integers.
"""

from __future__ import annotations

import itertools
import json
import math
import sys
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path

HERE = Path(__file__).resolve().parent

Point3 = tuple[float, float, float]
Piece3 = list[Point3]
Parts3 = list[tuple[str, list[Piece3]]]


def number(x: float) -> int | float:
    return int(x) if float(x).is_integer() else float(x)


def box3(x0: float, y0: float, z0: float, x1: float, y1: float, z1: float) -> Piece3:
    return [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]


def prism(piece: Sequence[Sequence[float]], z0: float, z1: float) -> Piece3:
    return [(x, y, z0) for x, y in piece] + [(x, y, z1) for x, y in piece]


def document(name: str, base: str, parts: Parts3) -> dict[str, object]:
    return {
        "format": 1,
        "name": name,
        "dimension": 3,
        "base": base,
        "parts": [
            {
                "name": n,
                "convex_pieces": [[[number(c) for c in p] for p in piece] for piece in pieces],
            }
            for n, pieces in parts
        ],
    }


def text(doc: dict[str, object]) -> str:
    """One key per line, one piece per line."""
    lines = ["{"]
    for key, value in doc.items():
        if key != "parts":
            lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    rows = []
    for p in doc["parts"]:  # type: ignore[attr-defined]
        pieces = ",\n".join(f"      {json.dumps(q)}" for q in p["convex_pieces"])
        rows.append(f'    {{"name": {json.dumps(p["name"])}, "convex_pieces": [\n{pieces}\n    ]}}')
    lines += ['  "parts": [', ",\n".join(rows), "  ]", "}"]
    return "\n".join(lines) + "\n"


def write(name: str, base: str, parts: Parts3, expected: dict[str, object]) -> None:
    (HERE / f"{name}.json").write_text(text(document(name, base, parts)), encoding="utf-8")
    (HERE / f"{name}.expected.json").write_text(
        json.dumps(expected, indent=2) + "\n", encoding="utf-8"
    )


# ---------------------------------------------------------------------------------------------
# the examples


def six_pyramids() -> Parts3:
    """The pyramids over the faces of ``[-1, 1]^3`` with apex at the centre."""
    parts: Parts3 = []
    for axis, label in enumerate("xyz"):
        for sign, side in ((1, "+"), (-1, "-")):
            face = []
            for a in (-1, 1):
                for b in (-1, 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = float(sign)
                    others = [k for k in range(3) if k != axis]
                    p[others[0]], p[others[1]] = float(a), float(b)
                    face.append((p[0], p[1], p[2]))
            parts.append((f"{side}{label}", [[(0.0, 0.0, 0.0), *face]]))
    return parts


HEIGHT = 2


def extruded(planar_file: Path) -> tuple[str, Parts3]:
    """The planar assembly's convex pieces as prisms of height ``HEIGHT`` between two plates
    of the base (they cover the bounding rectangle of the whole assembly)."""
    sys.path.insert(0, str(HERE.parent / "src"))
    from assemblyplan.api import load

    asm = load(str(planar_file))
    (x0, y0), (x1, y1) = asm.bounds
    parts: Parts3 = []
    for part in asm.parts:
        solid = [prism(p.tolist(), 0, HEIGHT) for p in part.pieces]
        if part.name == asm.base:
            solid += [box3(x0, y0, -1, x1, y1, 0), box3(x0, y0, HEIGHT, x1, y1, HEIGHT + 1)]
        parts.append((part.name, solid))
    return asm.base, parts


def two_pegs() -> Parts3:
    """A holder with two pockets and the staple whose two pegs sit in them.

    The pegs ``[2, 4] x [0, 4] x [1, 3]`` and ``[2, 4] x [6, 10] x [1, 3]`` stand on the floor,
    against a back wall (``x = 2``) and the divider between them (``4 <= y <= 6``); a bridge
    over the divider joins them. Each pocket is open at the top and towards ``+x``, and a lip
    (held by a post at the far end) touches the peg along its top front edge ``x = 4, z = 3``:
    the staple leaves straight up or straight along ``+x``, but not in between, so the pair's
    allowed set is two rays.
    """
    holder = [
        box3(0, -1, 0, 8, 11, 1),  # floor
        box3(0, -1, 1, 2, 11, 3),  # back wall
        box3(2, 4, 1, 4, 6, 3),  # divider
        box3(4, 0, 3, 5, 4, 4),  # lip over the first pocket
        box3(4, 6, 3, 5, 10, 4),  # lip over the second pocket
        box3(4, -1, 1, 5, 0, 4),  # post of the first lip
        box3(4, 10, 1, 5, 11, 4),  # post of the second lip
    ]
    staple = [
        box3(2, 0, 1, 4, 4, 3),
        box3(2, 6, 1, 4, 10, 3),
        box3(2, 4, 3, 4, 6, 4),  # bridge over the divider
    ]
    return [("holder", holder), ("staple", staple)]


Exact3 = tuple[Fraction, Fraction, Fraction]


def _det(m: Sequence[Sequence[Fraction]]) -> Fraction:
    return (
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    )


def exact_vertices(halfspaces: Sequence[tuple[Sequence[int], int]]) -> list[Exact3]:
    """The vertices of ``{p : n . p <= h}`` for bounded ``(n, h)``, exactly: every triple of
    planes solved by Cramer's rule, kept when it satisfies all the inequalities."""
    found: set[Exact3] = set()
    for rows in itertools.combinations(halfspaces, 3):
        m = [[Fraction(c) for c in n] for n, _ in rows]
        d = _det(m)
        if d == 0:
            continue
        p = []
        for k in range(3):
            mk = [
                [*row[:k], Fraction(h), *row[k + 1 :]] for row, (_, h) in zip(m, rows, strict=True)
            ]
            p.append(_det(mk) / d)
        if all(sum(c * x for c, x in zip(n, p, strict=True)) <= h for n, h in halfspaces):
            found.add((p[0], p[1], p[2]))
    return sorted(found)


STRUT = [
    ((-2, -5, -6), -9),  # underside over the strut y+ (at x = +2, below)
    ((2, 5, -6), -9),  # underside over y- (at x = -2)
    ((5, 6, 2), 9),  # side against z+ (at y = +2)
    ((-5, -6, 2), 9),  # side against z- (at y = -2)
    ((0, 0, 1), 3),  # top
    ((1, 0, 0), 3),  # the two ends
    ((-1, 0, 0), 3),
]
"""The strut ``x+``: nominally the bar ``[-3, 3] x [-1, 1] x [1, 3]`` along x over the origin,
its underside and sides tilted (a third, five sixths) so that its four contact normals
positively span space."""


def six_struts() -> Parts3:
    """Six copies of :data:`STRUT` under the rotations of the tetrahedron (chiral, like the
    tilts): ``x+`` and ``x-`` along x above and below the origin, ``y+``/``y-`` along y at
    ``x = +-2``, ``z+``/``z-`` along z at ``y = +-2``. Each strut rests on the two struts of one
    pair and is held at its sides by the other pair; opposite struts do not touch. The
    coordinates are scaled by the common denominator of the vertices, so they are integers."""
    strut = exact_vertices(STRUT)
    scale = math.lcm(*(c.denominator for p in strut for c in p))
    lower = [(x, -y, -z) for x, y, z in strut]  # a half turn about x
    copies = {"x+": strut, "x-": lower}
    for axis in "yz":
        strut = [(z, x, y) for x, y, z in strut]  # a third of a turn: x -> y -> z -> x
        lower = [(z, x, y) for x, y, z in lower]
        copies[f"{axis}+"], copies[f"{axis}-"] = strut, lower
    return [
        (name, [[(float(x * scale), float(y * scale), float(z * scale)) for x, y, z in pts]])
        for name, pts in copies.items()
    ]


def main() -> None:
    write(
        "mhanded3d-six-pyramids",
        "-z",
        six_pyramids(),
        {
            "method": "mhanded",
            "parts": 6,
            "verdict": "disassemblable",
            "min_hands": 1,
            "min_hands_proved": True,
            "separated_pairs": 0,
            "nonseparated_pairs": 15,
            "disjunctive_pairs": 3,
            "notes": "The cube cut into the six pyramids over its faces, meeting at its "
            "centre; the bottom one is the base. Every pair touches (neighbours along a "
            "triangle, opposite ones only at the centre, which makes their allowed set "
            "non-convex). The convex cell answers with every pyramid moving away from the "
            "centre (5 hands), but one hand suffices: a pyramid slides out along its own "
            "axis, staying inside the cone over its face.",
        },
    )
    base, parts = extruded(HERE / "fig8-four-hands.json")
    write(
        "mhanded3d-fig8-extruded",
        base,
        parts,
        {
            "method": "mhanded",
            "parts": 5,
            "verdict": "disassemblable",
            "hands": 4,
            "min_hands": 4,
            "min_hands_proved": True,
            "separated_pairs": 0,
            "nonseparated_pairs": 10,
            "notes": "fig8-four-hands extruded to prisms 2 high between a plate under and a "
            "plate over everything, both of the hub: no part moves along z, and the planar "
            "answer holds, four hands.",
        },
    )
    base, parts = extruded(HERE / "fig8-16-parts.json")
    write(
        "mhanded3d-fig8-16-extruded",
        base,
        parts,
        {
            "method": "mhanded",
            "parts": 17,
            "verdict": "disassemblable",
            "hands": 16,
            "min_hands": 16,
            "min_hands_proved": True,
            "separated_pairs": 80,
            "nonseparated_pairs": 56,
            "notes": "fig8-16-parts extruded the same way: the plates fix every height, and "
            "each drawer's slot in the hub leaves it one direction, so the pairs of drawers "
            "are compiled on the lines and planes those equalities leave them; the planar "
            "answer holds, sixteen hands.",
        },
    )
    write(
        "mhanded3d-two-pegs",
        "holder",
        two_pegs(),
        {
            "method": "mhanded",
            "parts": 2,
            "verdict": "disassemblable",
            "hands": 1,
            "separated_pairs": 0,
            "nonseparated_pairs": 1,
            "disjunctive_pairs": 1,
            "notes": "A staple with two pegs in two pockets of a holder, each pocket under a "
            "lip that touches its peg along an edge: the touching pair's allowed set is two "
            "rays, up and along +x, not convex (paper §4.2.2).",
        },
    )
    write(
        "mhanded3d-six-struts",
        "x-",
        six_struts(),
        {
            "method": "mhanded",
            "parts": 6,
            "verdict": "disassemblable",
            "hands": 2,
            "min_hands": 2,
            "min_hands_proved": True,
            "separated_pairs": 3,
            "nonseparated_pairs": 12,
            "disjunctive_pairs": 3,
            "notes": "Six convex struts in three perpendicular pairs, each resting on one pair "
            "and held at its sides by the other, the contact faces tilted: every proper "
            "subset is blocked in every direction by its contacts with the rest, so no part "
            "or group comes out alone (two hands in Snoeyink and Stolfi's count, one moving "
            "and one holding, do not suffice). Convex parts always come apart in one shot "
            "with each moving away from the others (5 hands); two moving groups beside the "
            "base suffice, and the min-hands search proves they are needed.",
        },
    )


if __name__ == "__main__":
    main()
