"""Generate the non-orthogonal example assemblies in ``examples/`` (run from the project root).

    .venv/bin/python examples/make_general.py    # rewrites examples/{vpin,dovetail,slant}-*.json

Every part is a list of convex pieces with small integer corners, its faces slanted on purpose
(slopes 1:2, 1:3, 2:1, ...). A planar part is written as one polygon, the union of its pieces
(shapely); a spatial part is written as ``convex_pieces``, each piece the points of one convex
solid. Parts touch along edges and faces and at vertices; no two overlap (checked here, piece by
piece). The expected-answer files (``*.expected.json``) are written by hand; this script only
writes the assemblies. ``examples/README.md`` explains each example.

The planar V-pin assemblies are extruded to 3D by :func:`extrude`: every piece becomes a prism
``0 <= z <= H``, and the base gets two plates, under and over everything, so that no part can
move along z and the spatial assembly behaves as the planar one.
"""

from __future__ import annotations

import itertools
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from shapely.geometry import Polygon
from shapely.geometry.polygon import orient
from shapely.ops import unary_union

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from make_planar import exact_ring  # noqa: E402 (a sibling script: its exact ring writer)

Num = int | float
Point2 = tuple[Num, Num]
Point3 = tuple[Num, Num, Num]
Piece2 = list[Point2]  # a convex polygon, counter-clockwise
Piece3 = list[Point3]  # the points of a convex solid
Parts2 = list[tuple[str, list[Piece2]]]
Parts3 = list[tuple[str, list[Piece3]]]


# ---------------------------------------------------------------------------------------------
# helpers


def rect(x0: int, y0: int, x1: int, y1: int) -> Piece2:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def cross(o: Point2, a: Point2, b: Point2) -> int:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def check_convex(name: str, piece: Piece2) -> None:
    n = len(piece)
    for i in range(n):
        if cross(piece[i - 1], piece[i], piece[(i + 1) % n]) <= 0:
            raise ValueError(f"{name}: piece {piece} is not strictly convex and counter-clockwise")


def shape(pieces: Sequence[Piece2]) -> Polygon:
    u = unary_union([Polygon(p) for p in pieces])
    if u.geom_type != "Polygon":
        raise ValueError(f"union is a {u.geom_type}, not one polygon")
    return u


def _pieces_of(geom: object) -> list[Polygon]:
    kind = getattr(geom, "geom_type", "")
    if kind == "Polygon":
        return [geom] if geom.area > 0 else []  # type: ignore[attr-defined]
    return [g for part in getattr(geom, "geoms", []) for g in _pieces_of(part)]


def _convex(poly: Polygon) -> bool:
    return abs(poly.convex_hull.area - poly.area) <= 1e-9 * max(1.0, poly.area)


def convex_pieces(poly: Polygon) -> list[Piece2]:
    """A polygon cut into few convex pieces: vertical strips through every vertex (each strip
    of the polygon is a row of trapezoids), then neighbours merged while the union is convex."""
    xs = sorted({x for x, _ in poly.exterior.coords})
    _, ymin, _, ymax = poly.bounds
    cells = [
        c
        for a, b in itertools.pairwise(xs)
        for c in _pieces_of(poly.intersection(Polygon(rect(a, ymin - 1, b, ymax + 1))))
    ]
    merged = True
    while merged:
        merged = False
        for i, j in itertools.combinations(range(len(cells)), 2):
            if cells[i].intersection(cells[j]).length > 0:
                u = unary_union([cells[i], cells[j]])
                if u.geom_type == "Polygon" and _convex(u):
                    cells[i] = u
                    del cells[j]
                    merged = True
                    break
    out = []
    for c in cells:
        ring = exact_ring(list(orient(c.simplify(0), 1.0).exterior.coords))
        out.append([(x, y) for x, y in ring])
    return out


def planar_entry(name: str, pieces: Sequence[Piece2]) -> dict[str, object]:
    poly = orient(shape(pieces), 1.0)
    if poly.interiors:
        raise ValueError(f"{name}: the planar parts here have no holes")
    return {"name": name, "polygon": exact_ring(list(poly.exterior.coords))}


def _check_planar(name: str, parts: Parts2) -> None:
    names = [n for n, _ in parts]
    if len(set(names)) != len(names):
        raise ValueError(f"{name}: duplicate part names")
    for n, pieces in parts:
        for p in pieces:
            check_convex(n, p)
        for i, p in enumerate(pieces):
            for q in pieces[i + 1 :]:
                if Polygon(p).intersection(Polygon(q)).area > 0:
                    raise ValueError(f"{name}: pieces of {n} overlap")
    for i, (ni, si) in enumerate(parts):
        for nj, sj in parts[i + 1 :]:
            if shape(si).intersection(shape(sj)).area > 0:
                raise ValueError(f"{name}: {ni} and {nj} overlap")


def planar_document(name: str, base: str, parts: Parts2) -> dict[str, object]:
    _check_planar(name, parts)
    return {
        "format": 1,
        "name": name,
        "dimension": 2,
        "base": base,
        "parts": [planar_entry(n, p) for n, p in parts],
    }


def spatial_document(name: str, base: str, parts: Parts3) -> dict[str, object]:
    names = [n for n, _ in parts]
    if len(set(names)) != len(names):
        raise ValueError(f"{name}: duplicate part names")
    return {
        "format": 1,
        "name": name,
        "dimension": 3,
        "base": base,
        "parts": [
            {"name": n, "convex_pieces": [list(map(list, p)) for p in ps]} for n, ps in parts
        ],
    }


def text(doc: dict[str, object]) -> str:
    """One part per line (a spatial part: one piece per line)."""
    lines = ["{"]
    for key, value in doc.items():
        if key != "parts":
            lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    rows = []
    for p in doc["parts"]:  # type: ignore[attr-defined]
        if "convex_pieces" in p:
            pieces = ",\n".join(f"      {json.dumps(q)}" for q in p["convex_pieces"])
            head = f'    {{"name": {json.dumps(p["name"])}, "convex_pieces": ['
            rows.append(f"{head}\n{pieces}\n    ]}}")
        else:
            rows.append(f"    {json.dumps(p)}")
    lines += ['  "parts": [', ",\n".join(rows), "  ]", "}"]
    return "\n".join(lines) + "\n"


def prism(piece: Piece2, z0: int, z1: int) -> Piece3:
    return [(x, y, z0) for x, y in piece] + [(x, y, z1) for x, y in piece]


def box3(x0: int, y0: int, z0: int, x1: int, y1: int, z1: int) -> Piece3:
    return prism(rect(x0, y0, x1, y1), z0, z1)


HEIGHT = 2  # extrusions: parts between z = 0 and z = HEIGHT, plates 1 thick under and over


def extrude(parts: Parts2, base: str) -> Parts3:
    """Every piece a prism of height ``HEIGHT``; the base also gets a plate under and over all.

    The plates cover the bounding rectangle of the whole assembly, so every part lies between
    them, touching both: no part can move along z, and the motions are those of the plane.
    """
    xs = [x for _, ps in parts for p in ps for x, _ in p]
    ys = [y for _, ps in parts for p in ps for _, y in p]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    out: Parts3 = []
    for name, pieces in parts:
        solid = [prism(p, 0, HEIGHT) for p in pieces]
        if name == base:
            solid += [box3(x0, y0, -1, x1, y1, 0), box3(x0, y0, HEIGHT, x1, y1, HEIGHT + 1)]
        out.append((name, solid))
    return out


# ---------------------------------------------------------------------------------------------
# V-pins


def vnotch(apex: Point2, left: Point2, right: Point2) -> Piece2:
    """The triangle of a V-shaped notch: its apex and its two ends on the base's top y = 0."""
    return [apex, right, left]


def _vpins(k: int, lip: bool = False) -> Parts2:
    """A base with ``k`` V-notches along its top edge, fanned, and a V-tipped pin in each.

    Pin i's wedge tip fills notch i, so relative to the base pin i can only move inside the
    cone spanned by the notch's walls: (-1, 2)..(-2, 1) for the left pin (up and to the left),
    (-1, 3)..(1, 3) for a middle pin (up), (1, 2)..(2, 1) for the right pin (up and to the
    right). Pin i + 1 has a second wedge tip on its left side, in a notch of pin i that opens
    to the right between the walls (3, 1) and (3, -1): relative to pin i, pin i + 1 can only
    move inside that cone (within 18.4 degrees of +x). The cones do not meet, so every pin is
    held by its neighbours: pin i alone would drive its notch into the tip of pin i + 1 and its
    tip into the notch of pin i - 1. Moving all pins at once, each along its own notch, opens
    all joints (e.g. (-1, 1), (0, 1), (1, 1): neighbours part along +x): ``k`` hands, no fewer.

    Pins are 10 wide and 6 high above the base's top; the side tips are 3 deep. With ``lip``
    (``k == 2``) the base gets a post left of pin 1 and a lip over it: pin 1 can then rise
    only by a finite amount (up to 4 along (-1, 1) keeps it clear of post and lip), enough to
    leave its notch and let pin 2's tip out of its side notch, but every ray of its notch's
    cone ends in the post or the lip.
    """
    if k not in (2, 3) or (lip and k != 2):
        raise ValueError("k is 2 or 3; the lip is for k == 2")
    pins: Parts2 = []
    notches: list[Piece2] = []
    for i in range(k):
        x = -4 + 10 * i  # the pin's body: [x, x + 10] x [0, 6]
        if i == 0:  # the left pin leaves up-left: notch walls along (-2, 1) and (-1, 2)
            tip = vnotch((x + 8, -4), (x, 0), (x + 6, 0))
        elif i == k - 1:  # the right pin leaves up-right: walls along (1, 2) and (2, 1)
            tip = vnotch((x + 2, -4), (x + 4, 0), (x + 10, 0))
        else:  # a middle pin leaves upwards: walls along (-1, 3) and (1, 3)
            tip = vnotch((x + 5, -6), (x + 3, 0), (x + 7, 0))
        notches.append(tip)
        right = x + 10
        if i < k - 1:  # a side notch opening right: apex (right - 3, 3), walls (3, +-1)
            lower = [(x, 0), (right, 0), (right, 2), (right - 3, 3), (x, 3)]
            upper = [(x, 3), (right - 3, 3), (right, 4), (right, 6), (x, 6)]
            body = [lower, upper]
        else:
            body = [rect(x, 0, right, 6)]
        pieces = [tip, *body]
        if i > 0:  # the side tip in the previous pin's side notch
            pieces.append([(x - 3, 3), (x, 2), (x, 4)])
        pins.append((f"P{i + 1}", pieces))
    x_end = -4 + 10 * k  # right end of the last pin
    left, right = (-11 if lip else -6), x_end + 2
    # the base: a block under the pins, its top cut by the notches, in convex pieces
    depth = -8
    base = _block_with_notches(left, right, depth, notches)
    if lip:
        base += [rect(-11, 0, -10, 15), rect(-10, 14, -6, 15)]  # post and lip over pin 1
    return [("base", base), *pins]


def _block_with_notches(x0: int, x1: int, y0: int, notches: list[Piece2]) -> list[Piece2]:
    """The block [x0, x1] x [y0, 0] minus the V-notches, in convex pieces."""
    block = Polygon(rect(x0, y0, x1, 0)).difference(unary_union([Polygon(n) for n in notches]))
    return convex_pieces(block)


def vpin_2() -> Parts2:
    return _vpins(2)


def vpin_3() -> Parts2:
    return _vpins(3)


def vpin_2_two_moves() -> Parts2:
    return _vpins(2, lip=True)


# ---------------------------------------------------------------------------------------------
# dovetail


def dovetail_stopped() -> Parts3:
    """A tail in a dovetail groove along x that is closed at x = 0: it can only slide out +x.

    Cross-section (y, z): the groove is 4 wide at its floor z = 1 and 2 wide at the top z = 3,
    its walls slanted 1:2 (normals (0, 2, -1) and (0, -2, -1) into the tail). The floor gives
    v_z >= 0, the walls 2 v_y - v_z >= 0 and -2 v_y - v_z >= 0, so v_y = v_z = 0; the end
    wall gives v_x >= 0. The tail has a rail on top (a handle) above the base.
    """
    n = 8  # length of the groove
    base = [
        box3(-1, 0, 0, n, 6, 1),  # floor
        box3(-1, 0, 1, 0, 6, 3),  # the end wall that stops the groove
        [(0, 0, 1), (n, 0, 1), (0, 1, 1), (n, 1, 1), (0, 0, 3), (n, 0, 3), (0, 2, 3), (n, 2, 3)],
        [(0, 5, 1), (n, 5, 1), (0, 6, 1), (n, 6, 1), (0, 4, 3), (n, 4, 3), (0, 6, 3), (n, 6, 3)],
    ]
    tail = [
        [(0, 1, 1), (n, 1, 1), (0, 5, 1), (n, 5, 1), (0, 2, 3), (n, 2, 3), (0, 4, 3), (n, 4, 3)],
        box3(0, 2, 3, n, 4, 4),  # the rail on top
    ]
    return [("base", base), ("tail", tail)]


# ---------------------------------------------------------------------------------------------
# a slanted key-and-blocks puzzle


Box = tuple[int, int, int, int, int, int]


def _inside(c: tuple[int, int, int], b: Box) -> bool:
    return all(b[i] <= c[i] < b[i + 3] for i in range(3))


def boxes_of(outer: Box, holes: list[Box]) -> list[Box]:
    """The unit cells of ``outer`` outside every hole, merged greedily into boxes (runs along
    x, then those stacked along y, then along z)."""
    x0, y0, z0, x1, y1, z1 = outer
    cells = {
        (x, y, z)
        for x in range(x0, x1)
        for y in range(y0, y1)
        for z in range(z0, z1)
        if not any(_inside((x, y, z), h) for h in holes)
    }
    out: list[Box] = []
    for z in range(z0, z1):
        for y in range(y0, y1):
            for x in range(x0, x1):
                if (x, y, z) not in cells:
                    continue
                xe = x
                while (xe, y, z) in cells:
                    xe += 1
                ye = y + 1
                while all((i, ye, z) in cells for i in range(x, xe)):
                    ye += 1
                ze = z + 1
                while all((i, j, ze) in cells for i in range(x, xe) for j in range(y, ye)):
                    ze += 1
                for i in range(x, xe):
                    for j in range(y, ye):
                        for k in range(z, ze):
                            cells.discard((i, j, k))
                out.append((x, y, z, xe, ye, ze))
    return out


def slant(b: Box) -> Piece3:
    """A box sheared by (x, y, z) -> (x, y + z, z): its faces across y lean back 45 degrees."""
    x0, y0, z0, x1, y1, z1 = b
    return [(x, y + z, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]


def slant_key() -> Parts3:
    """Two blocks in a channel that a two-toothed key opens for them one stretch at a time.

    Built from boxes and then sheared (:func:`slant`). Before the shear: the channel runs along
    y (x in [0, 2], z in [1, 3]) and opens at the front y = 8; the blocks A1 (y in [0, 1]) and
    A2 (y in [-1, 0]) fill its cross-section. Behind A2 only a tunnel half as high goes on to
    the back, so the blocks can only move along +y. The key K slides along z in a side slot
    (x in [2, 3]) between z-shifts 0 and 2: at shift 0 its tooth t1 stands in the channel at
    y in [1, 2], right in front of A1; at shift 2, t1 is lifted into a pocket over the channel
    and tooth t2 has risen from a pocket under the channel into its right half at y in [3, 4].
    A block passes t1's stretch only with K lifted and t2's only with K lowered, so K goes up
    and down once for each block. Lowered, K can leave backwards through the tunnel, the
    channel under the floor and the side slot, but only once both blocks are past t1's
    stretch (before that t1 runs into A2). After the shear the blocks still move along +y and
    K along (0, 1, 1).
    """
    outer: Box = (-1, -4, -1, 4, 8, 5)
    holes: list[Box] = [
        (0, -1, 1, 2, 8, 3),  # the channel
        (0, -4, 1, 2, -1, 2),  # the tunnel behind it, half as high
        (0, 1, 3, 2, 2, 4),  # the pocket over the channel for t1
        (1, -4, 0, 2, 4, 1),  # the pocket under the channel for t2, and its way back
        (2, -4, 0, 3, 4, 4),  # the side slot of the key's bar, open at the back
    ]
    base = boxes_of(outer, holes)
    key = [(2, -1, 0, 3, 4, 2), (0, 1, 1, 2, 2, 2), (1, 3, 0, 2, 4, 1)]  # bar, t1, t2
    a1 = [(0, 0, 1, 2, 1, 3)]
    a2 = [(0, -1, 1, 2, 0, 3)]
    parts = [("base", base), ("K", key), ("A1", a1), ("A2", a2)]
    for i, (ni, bi) in enumerate(parts):  # no overlaps (boxes before the shear)
        for nj, bj in parts[i + 1 :]:
            for p in bi:
                for q in bj:
                    if all(max(p[k], q[k]) < min(p[k + 3], q[k + 3]) for k in range(3)):
                        raise ValueError(f"slant-key: {ni} and {nj} overlap")
    return [(n, [slant(b) for b in bs]) for n, bs in parts]


SPATIAL: dict[str, tuple[str, Callable[[], Parts3]]] = {
    "dovetail-stopped": ("base", dovetail_stopped),
    "slant-key": ("base", slant_key),
}


PLANAR: dict[str, tuple[str, Callable[[], Parts2]]] = {
    "vpin-2": ("base", vpin_2),
    "vpin-3": ("base", vpin_3),
    "vpin-2-two-moves": ("base", vpin_2_two_moves),
}

EXTRUDED: dict[str, str] = {
    "vpin-2-extruded": "vpin-2",
    "vpin-3-extruded": "vpin-3",
    "vpin-2-two-moves-extruded": "vpin-2-two-moves",
}


def main(argv: list[str]) -> int:
    wanted = argv or [*PLANAR, *EXTRUDED, *SPATIAL]
    for name in wanted:
        if name in PLANAR:
            base, build = PLANAR[name]
            doc = planar_document(name, base, build())
        elif name in EXTRUDED:
            base, build = PLANAR[EXTRUDED[name]]
            parts = build()
            _check_planar(name, parts)
            doc = spatial_document(name, base, extrude(parts, base))
        elif name in SPATIAL:
            base, build3 = SPATIAL[name]
            doc = spatial_document(name, base, build3())
        else:
            raise SystemExit(f"unknown example {name!r}")
        path = HERE / f"{name}.json"
        path.write_text(text(doc), encoding="utf-8")
        print(f"wrote {path.relative_to(HERE.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
