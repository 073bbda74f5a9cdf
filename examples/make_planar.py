"""Generate the planar example assemblies in ``examples/`` (run from the project root).

    .venv/bin/python examples/make_planar.py          # rewrites examples/*.json

Every example is built from rectangles and triangles with integer corners, combined with
shapely, and written as a format-1 assembly file (one part per line). The expected-answer files
(``*.expected.json``) are written by hand from the planner's measured answers; this script only
writes the assemblies. ``examples/README.md`` explains each example.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path

import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.polygon import orient
from shapely.ops import unary_union

HERE = Path(__file__).resolve().parent

Shape = Polygon
Parts = list[tuple[str, Shape]]


# ---------------------------------------------------------------------------------------------
# helpers


def rect(x0: float, y0: float, x1: float, y1: float) -> Shape:
    return box(x0, y0, x1, y1)


def tri(*pts: tuple[float, float]) -> Shape:
    return Polygon(pts)


def rot(shape: Shape, k: int = 1) -> Shape:
    """Rotate by ``k`` quarter turns counter-clockwise about the origin, (x, y) -> (-y, x)."""
    ext = list(shape.exterior.coords)
    holes = [list(h.coords) for h in shape.interiors]
    for _ in range(k % 4):
        ext = [(-y, x) for x, y in ext]
        holes = [[(-y, x) for x, y in h] for h in holes]
    return Polygon(ext, holes)


def shift(shape: Shape, dx: float, dy: float) -> Shape:
    return shapely.affinity.translate(shape, dx, dy)


def union(*shapes: Shape) -> Shape:
    u = unary_union(shapes)
    if u.geom_type != "Polygon":
        raise ValueError(f"union is a {u.geom_type}, not one polygon")
    return u


def exact_number(v: float) -> int | float:
    f = Fraction(v).limit_denominator(64)
    if abs(float(f) - v) > 1e-12:
        raise ValueError(f"coordinate {v!r} is not a simple fraction")
    return int(f) if f.denominator == 1 else float(f)


def exact_ring(coords: list[tuple[float, float]]) -> list[list[int | float]]:
    pts = [(exact_number(x), exact_number(y)) for x, y in coords[:-1]]
    # drop collinear vertices (exact arithmetic on the simple fractions)
    out = []
    n = len(pts)
    for i in range(n):
        ax, ay = pts[i - 1]
        bx, by = pts[i]
        cx, cy = pts[(i + 1) % n]
        cross = Fraction(bx - ax) * Fraction(cy - by) - Fraction(by - ay) * Fraction(cx - bx)
        if cross != 0:
            out.append([bx, by])
    return out


def part_entry(name: str, shape: Shape) -> dict[str, object]:
    shape = orient(shape.simplify(0), 1.0)
    entry: dict[str, object] = {"name": name, "polygon": exact_ring(list(shape.exterior.coords))}
    holes = [exact_ring(list(h.coords)) for h in shape.interiors]
    if holes:
        entry["holes"] = holes
    return entry


def document(name: str, base: str, parts: Parts) -> dict[str, object]:
    names = [n for n, _ in parts]
    if len(set(names)) != len(names):
        raise ValueError(f"{name}: duplicate part names")
    for i, (ni, si) in enumerate(parts):
        for nj, sj in parts[i + 1 :]:
            if si.intersection(sj).area > 1e-9:
                raise ValueError(f"{name}: {ni} and {nj} overlap")
    return {
        "format": 1,
        "name": name,
        "dimension": 2,
        "base": base,
        "parts": [part_entry(n, s) for n, s in parts],
    }


def text(doc: dict[str, object]) -> str:
    lines = ["{"]
    for key, value in doc.items():
        if key != "parts":
            lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    rows = [f"    {json.dumps(p)}" for p in doc["parts"]]  # type: ignore[attr-defined]
    lines += ['  "parts": [', ",\n".join(rows), "  ]", "}"]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------
# the examples


def fig3_no_separated() -> Parts:
    """A cup holding two blocks that meet along a slanted face, and a lid on top.

    Every pair touches (no separated pair). The left block A is wedged under the right block B
    (their common face leans left), so A cannot rise alone; B and the lid can.
    """
    cup = rect(0, 0, 12, 8).difference(rect(1, 1, 11, 8))
    a = Polygon([(1, 1), (6, 1), (5, 8), (1, 8)])
    b = Polygon([(6, 1), (11, 1), (11, 8), (5, 8)])
    lid = rect(0, 8, 12, 9)
    return [("cup", cup), ("A", a), ("B", b), ("lid", lid)]


HUB = 10  # the four-hands hub is the square [-HUB, HUB]^2
SLOT = (-1, 2, HUB, 4)  # P1's slot: x from the back wall -1 out to the side, y in [2, 4]


def _pinwheel_blade() -> Shape:
    """Part P1 of the four-hands pinwheel (the others are its quarter turns).

    A stem in the slot [-1, 10] x [2, 4] of the hub (so relative to the hub P1 can only slide
    out along +x), sticking out to x = 14, and a hook down the hub's right side and under its
    bottom, ending in a wedge under the slanted end of P4. The top right corner of P1's stem is
    cut along a slope 1:2 and filled by P2's wedge: P1 sliding out alone runs into it, P2
    rising lifts it away.
    """
    x0, lo, _, hi = SLOT
    end = HUB + 4  # 14
    cut = tri((end - 4, hi), (end, hi), (end, hi - 2))  # P2's wedge, taken from P1's stem
    wedge = rot(cut, -1)  # P1's wedge under P4: (4, -10), (4, -14), (2, -14)
    return union(
        rect(x0, lo, end, hi).difference(cut),
        rect(HUB, -end, end, lo),  # the hook down the hub's right side
        rect(hi, -end, HUB, -HUB),  # ... and under its bottom, up to P4's stem
        wedge,
    )


def fig8_four_hands() -> Parts:
    hub = rect(-HUB, -HUB, HUB, HUB)
    for k in range(4):
        hub = hub.difference(rot(rect(*SLOT), k))
    blade = _pinwheel_blade()
    return [("hub", hub)] + [(f"P{k + 1}", rot(blade, k)) for k in range(4)]


def fig8_16_parts() -> Parts:
    """Four sides of four nested, fanned drawers; each side's last drawer is held by the next side.

    Right side: drawer k = 0..3 slides in a straight slot of the hub, from the back wall x = 0
    out through the hub's side x = 24, along the direction (1, k/8) (so all 16 directions are
    distinct). Drawer k >= 1 has a tab covering the end of drawer k-1, so drawer k-1 cannot be
    faster (in x) than drawer k. The outermost drawer's end is cut along a slope 1:2 and held by
    the wedge of the first drawer of the next side (sliding out along +y), whose hook runs over
    the top of the hub. The other three sides are quarter turns of this one.
    """
    half = 24
    hub = rect(-half, -half, half, half)
    lows = [2 + 3 * k for k in range(4)]  # drawer k: y from lows[k] + x k/8 to that + 2
    ends = [half + 2 + 2 * k for k in range(4)]  # 26, 28, 30, 32

    def y_low(k: int, x: float) -> float:
        return lows[k] + Fraction(k, 8) * x

    def band(k: int, x1: float) -> Shape:
        return Polygon(
            [(0, y_low(k, 0)), (x1, y_low(k, x1)), (x1, y_low(k, x1) + 2), (0, y_low(k, 0) + 2)]
        )

    for k in range(4):
        for j in range(4):
            hub = hub.difference(rot(band(j, half), k))
    drawers = []
    for k in range(4):
        shape = band(k, ends[k])
        if k > 0:
            x0, x1 = ends[k - 1], ends[k]
            tab = Polygon([(x0, lows[0]), (x1, lows[0]), (x1, y_low(k, x1)), (x0, y_low(k, x0))])
            shape = union(shape, tab)
        drawers.append(shape)
    # the wedge of the next side's first drawer that holds the outermost drawer: the corner of
    # drawer 3 above the line from p (on its top edge) down along (2, -1) to q
    e3 = ends[3]
    p = (e3 - 4, y_low(3, e3 - 4) + 2)
    q = (e3, p[1] - 2)
    cut = tri(p, (e3, y_low(3, e3) + 2), q)
    drawers[3] = drawers[3].difference(cut)
    # the first drawer of the next side (sliding out along +y): its hook over the top of the
    # hub, the filler above drawer 3 and the wedge; drawer 0 carries its quarter turn back
    hook = union(
        rect(-2, half, e3, half + 2),
        Polygon([(half, y_low(3, half) + 2), p, q, (e3, half + 2), (half, half + 2)]),
    )
    drawers[0] = union(drawers[0], rot(hook, -1))
    names = ["R", "T", "L", "B"]  # right, top, left, bottom sides
    parts: Parts = [("hub", hub)]
    for k in range(4):
        for j, d in enumerate(drawers):
            parts.append((f"{names[k]}{j + 1}", rot(d, k)))
    return parts


def _fig9(lip: bool) -> Parts:
    """Six stepped blocks in a box and a lid whose stem slides in a slot of the right wall.

    Block i's upper half overhangs block i-1, so block i-1 cannot rise faster than block i;
    the lid rests on blocks 5 and 6 and is held by its stem in the slot (it can only rise).
    Neighbouring blocks touch, and the lid touches blocks 5 and 6 and the box: 7 + 7 = 14
    nonseparated pairs; the other 14 pairs are separated. With ``lip`` a small overhang of the
    box closes the slot above the stem: the lid cannot rise, hence no block can.
    """
    xs = [1 + 4 * i for i in range(6)]  # block i: bottom [x, x+4] x [0, 2], top [x-1, x+3] x [2, 4]
    right = xs[-1] + 4  # 25: inner side of the right wall
    blocks = []
    for i, x in enumerate(xs):
        top = rect(x - 1, 2, x + 3, 4) if i < 5 else rect(x - 1, 2, right, 4)
        blocks.append(union(rect(x, 0, x + 4, 2), top))
    wall_top = 7 if lip else 6
    box_ = union(
        rect(-2, -2, right + 4, 0),  # floor
        rect(-2, 0, 0, 4),  # left wall ...
        rect(-2, 0, 1, 2),  # ... with the step under block 1's overhang
        rect(right, 0, right + 1, 4),  # right wall, left of the slot
        rect(right + 2, 0, right + 4, wall_top),  # right wall, right of the slot
        rect(right + 1, 0, right + 2, 1),  # bottom of the slot
    )
    if lip:
        box_ = union(box_, rect(right + 1, 6, right + 2, 7))
    lid = union(rect(xs[4] + 1, 4, right + 2, 5), rect(right + 1, 1, right + 2, 6))
    parts: Parts = [("box", box_)]
    parts += [(f"B{i + 1}", b) for i, b in enumerate(blocks)]
    parts.append(("lid", lid))
    return parts


def fig9a_separable() -> Parts:
    return _fig9(lip=False)


def fig9b_blocked() -> Parts:
    return _fig9(lip=True)


def scatter_20() -> Parts:
    """Twenty convex parts, pairwise apart: squares, triangles and hexagons on a 5 x 4 grid."""
    shapes = [
        rect(0, 0, 2, 2),
        tri((0, 0), (3, 0), (1, 2)),
        Polygon([(1, 0), (2, 0), (3, 1), (2, 2), (1, 2), (0, 1)]),
        rect(0, 0, 3, 1),
        tri((0, 2), (1, 0), (2, 2)),
    ]
    parts: Parts = []
    for row in range(4):
        for col in range(5):
            s = shapes[(row + 2 * col) % len(shapes)]
            parts.append((f"S{len(parts) + 1:02d}", shift(s, 4 * col + row % 2, 4 * row)))
    return parts


def ring_interlocked() -> Parts:
    ring = Polygon([(0, 0), (8, 0), (8, 8), (0, 8)], [[(2, 2), (6, 2), (6, 6), (2, 6)]])
    return [("ring", ring), ("peg", rect(3, 3, 5, 5))]


def l_pocket_two_moves() -> Parts:
    """A block at the far end of the foot of an L-shaped pocket: right, then up, to get out."""
    base = rect(0, 0, 10, 10).difference(union(rect(1, 1, 7, 3), rect(7, 1, 9, 10)))
    return [("base", base), ("block", rect(1, 1, 3, 3))]


def stack_3() -> Parts:
    return [("floor", rect(0, 0, 6, 1)), ("bar1", rect(1, 1, 5, 2)), ("bar2", rect(2, 2, 4, 3))]


EXAMPLES: dict[str, tuple[str, Callable[[], Parts]]] = {
    "fig3-no-separated": ("cup", fig3_no_separated),
    "fig8-four-hands": ("hub", fig8_four_hands),
    "fig8-16-parts": ("hub", fig8_16_parts),
    "fig9a-separable": ("box", fig9a_separable),
    "fig9b-blocked": ("box", fig9b_blocked),
    "scatter-20": ("S01", scatter_20),
    "ring-interlocked": ("ring", ring_interlocked),
    "l-pocket-two-moves": ("base", l_pocket_two_moves),
    "stack-3": ("floor", stack_3),
}


def main(argv: list[str]) -> int:
    wanted = argv or list(EXAMPLES)
    for name in wanted:
        base, build = EXAMPLES[name]
        path = HERE / f"{name}.json"
        path.write_text(text(document(name, base, build())), encoding="utf-8")
        print(f"wrote {path.relative_to(HERE.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
