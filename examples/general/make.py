"""Generate the non-orthogonal benchmark assemblies in ``examples/general/``.

Run from the project root::

    .venv/bin/python examples/general/make.py

It removes every ``*.json`` of this folder and writes the assemblies again, each ``NAME.json``
with its ``NAME.expected.json``. Every family draws its sizes, slopes, counts and positions
from ``random.Random(seed)`` with a fixed seed per example, so the output is the same on every
run. Coordinates are small integers (a few halves in the sheared solids).

Families (``README.md`` in this folder argues each verdict):

* ``chevron-*`` (2D): pins whose V-tips sit in tilted V-notches of a base; a pin tilted right
  that touches a pin tilted left on its right freezes both.
* ``wedges-*`` (2D): a row of trapezoid tiles between the converging walls of a trough;
  tiles that widen upwards (keys) lift out, tiles that narrow upwards (wedges) are locked
  until a neighbour has gone; a row of wedges only is jammed.
* ``ring-*`` (2D): a frame with a closed slanted hole; the parts in the hole never leave,
  the blocks on the frame's slanted roof do.
* ``pocket-*`` (2D): blocks in a slanted channel under a lip; each slides along the channel
  to a shaft and then up (two moves), after the plug in the shaft; with a shaft narrower than
  the blocks they never leave.
* ``dovetail-*`` (3D): sheared dovetail sliders in a sheared dovetail groove; they move only
  along the groove, and leave through an open end.
* ``extruded-*`` (3D): planar examples of the families above extruded along a slanted axis
  between two plates of the base, which keep every part in the plane of its motion.

Checks made here: no two parts overlap (shapely, in the plane and for the cross-sections of the
extrusions); for every planar example that comes apart, the removal sequence written in its
notes is replayed with exact swept areas (the region a part covers while it moves along a
segment is the Minkowski sum of the part and the segment); every file is loaded back with
``assemblyplan.api.load``, which rejects overlapping parts.
"""

from __future__ import annotations

import itertools
import json
import random
import sys
from collections.abc import Callable, Sequence
from fractions import Fraction
from pathlib import Path

from shapely.geometry import Polygon
from shapely.geometry.polygon import orient
from shapely.ops import unary_union

HERE = Path(__file__).resolve().parent

Pt = tuple[Fraction, Fraction]
Ring = list[Pt]
Move = tuple[list[str], tuple[Fraction, Fraction] | str]  # a segment, or "out" along a direction


def F(x: object) -> Fraction:
    return Fraction(x)  # type: ignore[arg-type]


def num(v: Fraction) -> int | float:
    v = F(v)
    return int(v) if v.denominator == 1 else float(v)


def rect(x0: object, y0: object, x1: object, y1: object) -> Ring:
    x0, y0, x1, y1 = F(x0), F(y0), F(x1), F(y1)
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def ring(*pts: tuple[object, object]) -> Ring:
    return [(F(x), F(y)) for x, y in pts]


def poly(r: Ring) -> Polygon:
    return Polygon([(float(x), float(y)) for x, y in r])


def cross(o: Pt, a: Pt, b: Pt) -> Fraction:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def ccw(r: Ring) -> Ring:
    area = sum(
        r[i][0] * r[(i + 1) % len(r)][1] - r[(i + 1) % len(r)][0] * r[i][1] for i in range(len(r))
    )
    return r if area > 0 else r[::-1]


def convex(r: Ring) -> bool:
    r = ccw(r)
    n = len(r)
    return all(cross(r[i - 1], r[i], r[(i + 1) % n]) > 0 for i in range(n))


def clean(r: Ring) -> Ring:
    """Drop repeated and collinear vertices (exactly)."""
    out: Ring = []
    for p in r:
        if not out or out[-1] != p:
            out.append(p)
    if out[0] == out[-1]:
        out.pop()
    changed = True
    while changed:
        changed = False
        n = len(out)
        for i in range(n):
            if cross(out[i - 1], out[i], out[(i + 1) % n]) == 0:
                del out[i]
                changed = True
                break
    return out


def frac_ring(coords: Sequence[tuple[float, float]]) -> Ring:
    pts = [(F(x).limit_denominator(64), F(y).limit_denominator(64)) for x, y in coords]
    for (x, y), (fx, fy) in zip(coords, pts, strict=True):
        if abs(float(fx) - x) > 1e-9 or abs(float(fy) - y) > 1e-9:
            raise ValueError(f"coordinate {(x, y)} is not a simple fraction")
    return clean(pts)


# ---------------------------------------------------------------------------------------------
# planar parts: a part is a shapely polygon (possibly with holes), built from rings


class Part2:
    def __init__(self, name: str, *rings: Ring, minus: Sequence[Ring] = ()) -> None:
        self.name = name
        g = unary_union([poly(r) for r in rings])
        for r in minus:
            g = g.difference(poly(r))
        if g.geom_type != "Polygon":
            raise ValueError(f"{name}: not one polygon ({g.geom_type})")
        self.geom = orient(g, 1.0)

    def entry(self) -> dict[str, object]:
        ext = frac_ring(list(self.geom.exterior.coords)[:-1])
        d: dict[str, object] = {"name": self.name, "polygon": [[num(x), num(y)] for x, y in ext]}
        if self.geom.interiors:
            d["holes"] = [
                [[num(x), num(y)] for x, y in frac_ring(list(h.coords)[:-1])]
                for h in self.geom.interiors
            ]
        return d


def check_no_overlap(name: str, parts: Sequence[Part2]) -> None:
    names = [p.name for p in parts]
    if len(set(names)) != len(names):
        raise ValueError(f"{name}: duplicate part names")
    for i, a in enumerate(parts):
        for b in parts[i + 1 :]:
            if a.geom.intersection(b.geom).area > 1e-9:
                raise ValueError(f"{name}: {a.name} and {b.name} overlap")


def swept(g: Polygon, dx: float, dy: float) -> Polygon:
    """The Minkowski sum of a polygon and the segment [0, (dx, dy)]: exact for any polygon."""
    from shapely.affinity import translate

    pieces = [g, translate(g, dx, dy)]
    for ring_ in [g.exterior, *g.interiors]:
        c = list(ring_.coords)
        for (x0, y0), (x1, y1) in itertools.pairwise(c):
            quad = Polygon([(x0, y0), (x1, y1), (x1 + dx, y1 + dy), (x0 + dx, y0 + dy)])
            if quad.area > 0:
                pieces.append(quad)
    return unary_union(pieces)


def replay(name: str, parts: Sequence[Part2], moves: Sequence[Move]) -> None:
    """Replay a removal sequence: every moving part's swept region must miss every other part.

    A move ``(names, (dx, dy))`` moves those parts by that vector; ``(names, "out:dx,dy")``
    moves them along (dx, dy) until they are beyond every remaining part (then removes them).
    """
    from shapely.affinity import translate

    geoms = {p.name: p.geom for p in parts}
    for movers, vec in moves:
        others = unary_union([g for n, g in geoms.items() if n not in movers])
        if isinstance(vec, str):
            dx, dy = (float(v) for v in vec.removeprefix("out:").split(","))
            rest = [geoms[n] for n in geoms if n not in movers]
            hi = max(x * dx + y * dy for g in rest for x, y in g.exterior.coords)
            lo = min(x * dx + y * dy for n in movers for x, y in geoms[n].exterior.coords)
            t = (hi - lo) / (dx * dx + dy * dy) + 1.0
            dx, dy = dx * t, dy * t
        else:
            dx, dy = float(vec[0]), float(vec[1])
        for n in movers:
            area = swept(geoms[n], dx, dy).intersection(others).area
            if area > 1e-9:
                raise ValueError(f"{name}: move of {movers} by {vec} hits (area {area})")
        for n in movers:
            if isinstance(vec, str):
                del geoms[n]
            else:
                geoms[n] = translate(geoms[n], dx, dy)
    if set(geoms) != {parts[0].name}:
        raise ValueError(f"{name}: the sequence leaves {sorted(geoms)}")


# ---------------------------------------------------------------------------------------------
# documents


def write(name: str, doc: dict[str, object], verdict: str, notes: str) -> None:
    parts = doc["parts"]
    assert isinstance(parts, list)
    if not 3 <= len(parts) <= 6:
        raise ValueError(f"{name}: {len(parts)} parts")
    doc = {"format": 1, "name": name, **doc}
    lines = ["{"]
    for key, value in doc.items():
        if key != "parts":
            lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    rows = []
    for p in parts:
        if "convex_pieces" in p:
            pcs = ",\n".join(f"      {json.dumps(q)}" for q in p["convex_pieces"])
            rows.append(
                f'    {{"name": {json.dumps(p["name"])}, "convex_pieces": [\n{pcs}\n    ]}}'
            )
        else:
            rows.append(f"    {json.dumps(p)}")
    lines += ['  "parts": [', ",\n".join(rows), "  ]", "}"]
    (HERE / f"{name}.json").write_text("\n".join(lines) + "\n", encoding="utf-8")
    expected = {"method": "translational", "parts": len(parts), "verdict": verdict, "notes": notes}
    (HERE / f"{name}.expected.json").write_text(json.dumps(expected, indent=2) + "\n")


def planar(
    name: str, parts: Sequence[Part2], verdict: str, notes: str, moves: Sequence[Move]
) -> None:
    check_no_overlap(name, parts)
    if verdict == "disassemblable":
        replay(name, parts, moves)
    elif moves:  # the parts that do come off; the others stay
        gone = {n for m, _ in moves for n in m}
        _replay_partial(name, parts, moves, [p for p in parts if p.name not in gone])
    doc = {"dimension": 2, "base": parts[0].name, "parts": [p.entry() for p in parts]}
    write(name, doc, verdict, notes)


def _replay_partial(
    name: str, parts: Sequence[Part2], moves: Sequence[Move], stuck: Sequence[Part2]
) -> None:
    """Replay the moves of the parts that come off; the stuck ones stay where they are."""
    try:
        replay(name, parts, moves)
    except ValueError as e:
        if "leaves" not in str(e):
            raise
        left = str(e).split("leaves ")[1]
        want = str(sorted(p.name for p in stuck))
        if left != want:
            raise ValueError(f"{name}: the sequence leaves {left}, expected {want}") from None


def fmt_moves(moves: Sequence[Move]) -> str:
    out = []
    for movers, vec in moves:
        who = "+".join(movers)
        if isinstance(vec, str):
            out.append(f"{who} out along ({vec.removeprefix('out:')})")
        else:
            out.append(f"{who} by ({num(vec[0])}, {num(vec[1])})")
    return "; ".join(out)


# ---------------------------------------------------------------------------------------------
# 2D family: chevron rows (pins in tilted V-notches)


def chevron(rng: random.Random, tilts: str) -> tuple[list[Part2], list[str], list[Ring]]:
    """Pins P1.. side by side on a base, each with a V-tip in a notch of the base's top y = 0.

    A notch is the triangle apex (below y = 0) and two ends on y = 0; the pin's tip fills it,
    so relative to the base the pin can move only inside the cone spanned by the notch walls
    (apex to end): tilt R, both walls lean right (every escape direction has dx > 0); L, both
    lean left; U, the cone holds the vertical. Neighbouring pins share a vertical side (from
    y = 0 to the lower pin's top, whose corner lies on the taller pin's side).
    """
    pins: list[Part2] = []
    notches: list[Ring] = []
    x = 0
    for k, t in enumerate(tilts):
        w = rng.randint(6, 8)
        h = rng.randint(3, 6)
        d = rng.randint(2, 3)
        if t == "U":
            a = rng.randint(3, w - 3)
            notch = ring(
                (x + a, -d), (x + a + rng.randint(1, 2), 0), (x + a - rng.randint(1, 2), 0)
            )
        elif t == "R":
            a = 1
            p = rng.randint(1, 2)
            q = rng.randint(p + 2, w - a - 1)
            notch = ring((x + a, -d), (x + a + q, 0), (x + a + p, 0))
        else:
            a = w - 1
            p = rng.randint(1, 2)
            q = rng.randint(p + 2, a - 1)
            notch = ring((x + a, -d), (x + a - p, 0), (x + a - q, 0))
        notches.append(notch)
        pins.append(Part2(f"P{k + 1}", rect(x, 0, x + w, h), notch))
        x += w
    depth = 5
    base = Part2("base", rect(-2, -depth, x + 2, 0), minus=notches)
    return [base, *pins], list(tilts), notches


def chevron_verdict(tilts: str) -> tuple[str, set[int]]:
    frozen: set[int] = set()
    for i in range(len(tilts) - 1):
        if tilts[i] == "R" and tilts[i + 1] == "L":
            j = i
            while j >= 0 and tilts[j] == "R":
                frozen.add(j)
                j -= 1
            j = i + 1
            while j < len(tilts) and tilts[j] == "L":
                frozen.add(j)
                j += 1
    if not frozen:
        return "disassemblable", frozen
    if len(frozen) == len(tilts):
        return "interlocked", frozen
    return "partial", frozen


def chevron_moves(tilts: str, notches: list[Ring], frozen: set[int]) -> list[Move]:
    """U pins straight up; then R runs from their right end, L runs from their left end."""
    gone: set[int] = set()
    moves: list[Move] = []

    def wall_dir(k: int) -> str:  # along the notch's steeper wall
        apex, e1, e2 = notches[k]
        ends = sorted([e1, e2], key=lambda e: abs(e[0] - apex[0]))
        e = ends[0]
        return f"out:{num(e[0] - apex[0])},{num(e[1] - apex[1])}"

    for k, t in enumerate(tilts):
        if t == "U" and k not in frozen:
            moves.append(([f"P{k + 1}"], "out:0,1"))
            gone.add(k)
    n = len(tilts)
    progress = True
    while progress:
        progress = False
        for k in range(n):
            if k in gone or k in frozen:
                continue
            right_free = k == n - 1 or (k + 1) in gone
            left_free = k == 0 or (k - 1) in gone
            if (tilts[k] == "R" and right_free) or (tilts[k] == "L" and left_free):
                moves.append(([f"P{k + 1}"], wall_dir(k)))
                gone.add(k)
                progress = True
    return moves


def make_chevron(name: str, seed: int, tilts: str) -> None:
    rng = random.Random(seed)
    parts, _, notches = chevron(rng, tilts)
    verdict, frozen = chevron_verdict(tilts)
    moves = chevron_moves(tilts, notches, frozen)
    fz = ", ".join(f"P{k + 1}" for k in sorted(frozen)) or "none"
    notes = (
        f"Chevron row, tilts {'-'.join(tilts)} (seed {seed}): a pin tilted R can only move with "
        "dx > 0 relative to the base, L with dx < 0, U straight up is allowed; neighbours share a "
        "vertical side, so the left one never moves faster to the right than the right one. An R "
        "pin directly left of an L pin freezes both, and the freeze spreads left along R pins and "
        f"right along L pins. Frozen: {fz}. Removal of the others: {fmt_moves(moves) or '-'}."
    )
    planar(name, parts, verdict, notes, moves)


# ---------------------------------------------------------------------------------------------
# 2D family: trapezoid rows in a trough (wedges and keys)


def wedges(rng: random.Random, n: int, kind: str) -> tuple[list[Part2], list[int], list[int], int]:
    """A trough (floor and two walls, height h) holding n tiles T1..Tn side by side.

    Line j (j = 0..n) runs from (b_j, 0) to (b_j + lean_j, h); line 0 is the left wall's face,
    line n the right wall's; tile k lies between lines k - 1 and k. kind "free": no two
    adjacent tiles narrow upwards (lean_k < lean_(k-1)), at least one does; "jam": every tile
    narrows upwards (leans strictly decreasing). Bottom and top widths at least 4.
    """
    while True:
        h = rng.randint(3, 4)
        if kind == "jam":
            leans = sorted(rng.sample(range(-2, 3), n + 1), reverse=True)
        else:
            leans = [rng.randint(-2, 2) for _ in range(n + 1)]
            leans[0] = rng.randint(1, 2)
            leans[-1] = rng.randint(-2, -1)
        widths = [rng.randint(4, 6) for _ in range(n)]
        narrow = [leans[k] < leans[k - 1] for k in range(1, n + 1)]
        tops = [widths[k - 1] + leans[k] - leans[k - 1] for k in range(1, n + 1)]
        if min(tops) < 4:
            continue
        if kind == "free" and (
            not any(narrow) or any(narrow[k] and narrow[k + 1] for k in range(n - 1))
        ):
            continue
        break
    b = [0]
    for w in widths:
        b.append(b[-1] + w)
    lines = [((b[j], 0), (b[j] + leans[j], h)) for j in range(n + 1)]
    m = 3
    floor = rect(-m, -2, b[-1] + m, 0)
    left = ring((-m, 0), lines[0][0], lines[0][1], (-m, h))
    right = ring(lines[n][0], (b[-1] + m, 0), (b[-1] + m, h), lines[n][1])
    base = Part2("base", floor, left, right)
    tiles = [
        Part2(f"T{k}", ring(lines[k - 1][0], lines[k][0], lines[k][1], lines[k - 1][1]))
        for k in range(1, n + 1)
    ]
    return [base, *tiles], leans, b, h


def wedge_moves(leans: list[int], n: int) -> list[Move]:
    narrow = [leans[k] < leans[k - 1] for k in range(1, n + 1)]
    moves: list[Move] = []
    gone: set[int] = set()
    for k in range(1, n + 1):
        if not narrow[k - 1]:  # a key: along its left line (inside its own widening strip)
            moves.append(([f"T{k}"], f"out:{leans[k - 1]},{4}" if leans[k - 1] else "out:0,1"))
            gone.add(k)
    for k in range(1, n + 1):
        if k in gone:
            continue
        left_open, right_open = (k - 1) in gone, (k + 1) in gone
        if left_open and right_open:
            moves.append(([f"T{k}"], "out:0,1"))
        elif left_open:  # against the right wall: slide along it
            moves.append(([f"T{k}"], f"out:{leans[k]},{4}" if leans[k] else "out:0,1"))
        else:
            moves.append(([f"T{k}"], f"out:{leans[k - 1]},{4}" if leans[k - 1] else "out:0,1"))
        gone.add(k)
    return moves


def make_wedges(name: str, seed: int, n: int, kind: str, cap: bool = False) -> None:
    rng = random.Random(seed)
    parts, leans, b, h = wedges(rng, n, kind)
    # wedge_moves writes directions (lean, 4): the height is h
    narrow = [leans[k] < leans[k - 1] for k in range(1, n + 1)]
    moves = [
        (m, v if v == "out:0,1" else f"out:{v.split(':')[1].split(',')[0]},{h}")
        for m, v in wedge_moves(leans, n)
    ]
    kinds = "".join("W" if x else "K" for x in narrow)
    if kind == "jam":
        verdict = "interlocked"
        why = (
            "every tile narrows upwards (leans strictly decreasing): summing the contact "
            "inequalities h (u_(j+1) - u_j) >= lean_j (w_(j+1) - w_j) over the lines, walls "
            "fixed, gives 0 >= sum_k w_k (lean_(k-1) - lean_k), so no tile rises (w_k >= 0 on "
            "the floor) and then none slides: nothing moves at all"
        )
        moves = []
        if cap:
            verdict = "partial"
            x0 = -3
            cap_part = Part2("cap", ring((x0, h), (x0 + 2, h), (x0 + 3, h + 2), (x0 + 1, h + 2)))
            parts.append(cap_part)
            moves = [(["cap"], "out:0,1")]
            why += "; the cap on the left wall's top lifts off, the trough and the tiles stay"
    else:
        verdict = "disassemblable"
        why = (
            "keys (tiles not narrowing upwards) leave inside their own widening strip; then every "
            "wedge has an empty neighbour at least 4 wide and leaves straight up, or along the "
            "wall it leans on"
        )
    notes = (
        f"Trapezoid row in a trough, {n} tiles (seed {seed}), height {h}, line leans "
        f"{leans} over the height, bottom corners at x = {b}; tiles {kinds} (W narrows upwards: a "
        f"wedge, K does not: a key). {why}. Removal: {fmt_moves(moves) or '-'}."
    )
    planar(name, parts, verdict, notes, moves)


# ---------------------------------------------------------------------------------------------
# 2D family: closed slanted rings


def ring_frame(rng: random.Random) -> tuple[Ring, Ring, list[int]]:
    """A convex hexagonal hole with slanted sides, and the frame's outer ring with a roof."""
    while True:
        w = rng.randint(6, 9)
        hh = rng.randint(5, 7)
        s1, s2 = rng.randint(1, 2), rng.randint(1, 2)
        y1, y2 = rng.randint(2, hh - 2), rng.randint(2, hh - 2)
        hole = ring((s1, 0), (w - s2, 0), (w, y1), (w - s1, hh), (s2, hh), (0, y2))
        if convex(hole):
            break
    roof_run = 2 * rng.randint(7, 8)  # outer width, even: roof slope 1/2
    x0 = -(roof_run - w) // 2
    x1 = x0 + roof_run
    top = hh + 2
    outer = ring((x0, -2), (x1, -2), (x1, top + roof_run // 2), (x0, top))
    return hole, outer, [w, hh, x0, x1, top]


def cut(hole: Ring, a: Pt, b: Pt) -> tuple[Ring, Ring]:
    """Split a convex ring by the chord a-b (a, b on its boundary)."""
    g = poly(hole)
    from shapely.geometry import LineString
    from shapely.ops import split

    ax, ay = float(a[0]), float(a[1])
    bx, by = float(b[0]), float(b[1])
    dx, dy = bx - ax, by - ay
    line = LineString([(ax - dx, ay - dy), (bx + dx, by + dy)])
    pieces = sorted(split(g, line).geoms, key=lambda p: p.centroid.x)
    if len(pieces) != 2:
        raise ValueError("the chord does not split the hole")
    return tuple(frac_ring(list(orient(p, 1.0).exterior.coords)[:-1]) for p in pieces)  # type: ignore[return-value]


def make_ring(name: str, seed: int, inner: int, play: bool, outside: int) -> None:
    rng = random.Random(seed)
    hole, outer, (w, hh, x0, _, top) = ring_frame(rng)
    base = Part2("frame", outer, minus=[hole])
    pieces: list[Ring] = [hole]
    if inner >= 2:
        xa = rng.randint(3, w - 3)
        pieces = list(cut(hole, (F(xa), F(0)), (F(xa + rng.choice([-1, 1])), F(hh))))
    if play:  # the last inner part loses a strip: room to rattle in the hole
        g = poly(pieces[-1]).intersection(poly(rect(-10, 1, 100, hh)))
        pieces[-1] = frac_ring(list(orient(g, 1.0).exterior.coords)[:-1])
    parts = [base] + [Part2(f"in{k + 1}", p) for k, p in enumerate(pieces)]
    moves: list[Move] = []
    # blocks on the roof (slope 1/2 from (x0, top)): parallelograms of height 2
    u = x0 + 2 * rng.randint(0, 2)
    for k in range(outside):
        yb = top + (u - x0) // 2 + 2 * k
        blk = ring((u, yb), (u + 6, yb + 3), (u + 6, yb + 5), (u, yb + 2))
        parts.append(Part2(f"roof{k + 1}", blk))
    for k in reversed(range(outside)):
        moves.append(([f"roof{k + 1}"], "out:0,1"))
    verdict = "interlocked" if outside == 0 else "partial"
    notes = (
        f"Closed ring (seed {seed}): the frame (the base) has a convex hexagonal hole with "
        f"slanted sides, {w} wide and {hh} high, holding {len(pieces)} part(s)"
        + (
            ", the last one cut 1 lower at the bottom so that it rattles"
            if play
            else ", filling it"
        )
        + ". Whatever moves inside stays inside the bounded hole of the fixed frame, so none of "
        "these parts ever separates. "
        + (
            f"{outside} parallelogram block(s) rest on the frame's roof (slope 1/2) and lift off "
            f"straight up: {fmt_moves(moves)}."
            if outside
            else "Nothing else: interlocked."
        )
    )
    planar(name, parts, verdict, notes, moves)


# ---------------------------------------------------------------------------------------------
# 2D family: slanted pockets (slide along the channel, then up)


def pocket(
    rng: random.Random, blocks: int, narrow: bool, plug: bool, loose: bool
) -> tuple[list[Part2], list[Move], dict[str, int]]:
    """A base with a channel rising along (a, b) under a lip, and a vertical shaft at its end.

    The channel is the strip between the floor y = b x / a and the ceiling t above it, from
    the end wall x = 0 to x = L; the shaft [L - s, L] runs from the channel to the base's top Y.
    Blocks (parallelograms w wide, t high) sit in the channel from x = 0; the plug, a
    parallelogram in the top of the shaft. With ``narrow`` the shaft is 1 narrower than the
    blocks.
    """
    a, b = rng.choice([(2, 1), (3, 1), (3, 2), (1, 1)])
    w = a * rng.randint(1, 2)
    if w < 3:
        w *= 2 if a * 2 >= 3 else 3
    t = rng.randint(2, 3)
    L = w * (blocks + 1) + a * rng.randint(0, 1)
    s = w - 1 if narrow else w
    Y = (b * L) // a + t + rng.randint(3, 4)
    if (b * L) % a:
        raise ValueError("L must be a multiple of a")

    def fy(x: int) -> Fraction:
        return F(b * x) / a

    pocket_ring = ring((0, 0), (L, fy(L)), (L, Y), (L - s, Y), (L - s, fy(L - s) + t), (0, t))
    base = Part2("base", rect(-2, -2, L + 2, Y), minus=[pocket_ring])
    parts = [base]
    for k in range(blocks):
        x = k * w
        parts.append(
            Part2(
                f"B{k + 1}",
                ring((x, fy(x)), (x + w, fy(x + w)), (x + w, fy(x + w) + t), (x, fy(x) + t)),
            )
        )
    moves: list[Move] = []
    if plug:
        g = 2
        yb = Y - g - 1
        parts.append(Part2("plug", ring((L - s, yb), (L, yb + 1), (L, Y + 1), (L - s, Y + 1))))
        moves.append((["plug"], "out:0,1"))
    if loose:
        parts.append(Part2("lid", ring((-2, Y), (3, Y), (2, Y + 2), (-1, Y + 2))))
        moves.insert(0, (["lid"], "out:0,1"))
    if not narrow:
        for k in reversed(range(blocks)):
            dx = L - w - k * w
            if dx:
                moves.append(([f"B{k + 1}"], (F(dx), fy(dx))))
            moves.append(([f"B{k + 1}"], "out:0,1"))
    return parts, moves, {"a": a, "b": b, "w": w, "t": t, "L": L, "s": s, "Y": Y}


def make_pocket(name: str, seed: int, blocks: int, narrow: bool, plug: bool, loose: bool) -> None:
    rng = random.Random(seed)
    parts, moves, p = pocket(rng, blocks, narrow, plug, loose)
    geo = (
        f"channel along ({p['a']}, {p['b']}), {p['t']} high, from x = 0 to {p['L']}; blocks "
        f"{p['w']} wide; shaft {p['s']} wide up to y = {p['Y']}"
    )
    if narrow:
        verdict = "partial" if (plug or loose) else "interlocked"
        why = (
            "the shaft is narrower than the blocks, so wherever a block is in the channel part of "
            "its top edge is under the lip: floor and ceiling leave it only the channel's "
            "direction, between the end wall and the far wall, and it never leaves"
        )
    else:
        verdict = "disassemblable"
        why = (
            "floor and ceiling are parallel, so a block in the channel can only slide along it: "
            "it slides to the shaft (the one nearest first) and rises through it; no straight "
            "move frees it"
        )
    notes = (
        f"Slanted pocket (seed {seed}): {geo}"
        + ("; a plug in the shaft's top" if plug else "")
        + ("; a lid on the base's top" if loose else "")
        + f". {why}. Removal: {fmt_moves(moves) or '-'}."
    )
    planar(name, parts, verdict, notes, moves)


# ---------------------------------------------------------------------------------------------
# 3D: solids from planar rings


def strips(g: Polygon) -> list[Ring]:
    """Convex pieces of a polygon (holes allowed): cut by vertical lines through all vertices."""
    xs = sorted({x for r in [g.exterior, *g.interiors] for x, _ in r.coords})
    _, ymin, _, ymax = g.bounds
    out = []
    for x0, x1 in itertools.pairwise(xs):
        cell = g.intersection(
            Polygon([(x0, ymin - 1), (x1, ymin - 1), (x1, ymax + 1), (x0, ymax + 1)])
        )
        geoms = [cell] if cell.geom_type == "Polygon" else list(getattr(cell, "geoms", []))
        for c in geoms:
            if c.geom_type == "Polygon" and c.area > 1e-12:
                r = frac_ring(list(orient(c, 1.0).exterior.coords)[:-1])
                if not convex(r):
                    raise ValueError("strip piece not convex")
                out.append(r)
    return out


def prism(
    r: Ring, z0: Fraction, z1: Fraction, shear: tuple[Fraction, Fraction]
) -> list[list[object]]:
    """The points of the prism over ring r between heights z0 and z1, sheared: (x, y) moves by
    shear * z."""
    sx, sy = shear
    return [[num(x + sx * z), num(y + sy * z), num(z)] for z in (z0, z1) for x, y in r]


def extrude(
    name: str, parts: Sequence[Part2], height: int, shear: tuple[int, int], plates_over: bool = True
) -> list[dict[str, object]]:
    """Every part a prism of the given height, sheared; the base also gets a plate under and one
    over all of them, so that no part moves along z while it is between them."""
    sh = (F(shear[0]), F(shear[1]))
    minx, miny, maxx, maxy = unary_union([p.geom for p in parts]).bounds
    box = rect(int(minx) - 1, int(miny) - 1, int(maxx) + 1, int(maxy) + 1)
    out = []
    for k, p in enumerate(parts):
        pcs = [prism(r, F(0), F(height), sh) for r in strips(p.geom)]
        if k == 0 and plates_over:
            pcs.append(prism(box, F(-1), F(0), sh))
            pcs.append(prism(box, F(height), F(height + 1), sh))
        out.append({"name": p.name, "convex_pieces": pcs})
    return out


EXTRUSION_NOTE = (
    " Extruded to 3D: every part is the prism of its polygon between z = 0 and z = {h}, sheared "
    "by ({sx}, {sy}) per unit of z, cut into convex pieces; the base also holds a plate under "
    "and one over everything (sheared alike), touching every part, so no part can move along z "
    "while it lies between them, the contacts give the same inequalities on (vx, vy) as in the "
    "plane, and the planar verdict carries over."
)


def make_extruded(name: str, planar_name: str, h: int, shear: tuple[int, int]) -> None:
    exp = json.loads((HERE / f"{planar_name}.expected.json").read_text())
    doc2 = json.loads((HERE / f"{planar_name}.json").read_text())
    parts = []
    for p in doc2["parts"]:
        holes = [ring(*map(tuple, hr)) for hr in p.get("holes", [])]
        parts.append(Part2(p["name"], ring(*map(tuple, p["polygon"])), minus=holes))
    solids = extrude(name, parts, h, shear)
    doc = {"dimension": 3, "base": doc2["base"], "parts": solids}
    notes = (
        f"The planar example {planar_name}, extruded. "
        + exp["notes"]
        + EXTRUSION_NOTE.format(h=h, sx=shear[0], sy=shear[1])
    )
    write(name, doc, exp["verdict"], notes)


# ---------------------------------------------------------------------------------------------
# 3D family: sheared dovetails


def make_dovetail(
    name: str,
    seed: int,
    sliders: int,
    stops: str,
    play: bool = False,
    tops: int = 0,
) -> None:
    """A base with a dovetail groove (wider at the bottom) along the sheared axis (p, 1, 0).

    Cross-sections in the xz-plane, swept along y in [0, G] with x shifted by p * y: the floor
    [-m, B + m] x [-1, 0], the walls (leaning over the groove by s over the height h), and the
    sliders, the trapezoid (0, 0), (B, 0), (B - s, h), (s, h) over consecutive ranges of y.
    stops: "", "end" (a plate across the groove at y = G) or "both" (also at y = 0).
    """
    rng = random.Random(seed)
    bw = rng.randint(4, 6)
    h = rng.randint(2, 3)
    s = 1
    m = 2
    p = F(rng.choice([1, 2, -1])) / 2
    lengths = [rng.randint(2, 4) for _ in range(sliders)]
    gap = 1 if play else 0
    G = sum(lengths) + gap
    if (p * G).denominator != 1:
        G += 1
        gap += 1

    def sweep(r: Ring, y0: Fraction, y1: Fraction) -> list[list[object]]:
        # r is in the (x, z) plane; a point (x, z) at y goes to (x + p * y, y, z)
        return [[num(x + p * y), num(y), num(z)] for y in (y0, y1) for x, z in r]

    Y0, YG = F(0), F(G)
    floor = rect(-m, -1, bw + m, 0)
    lwall = ring((-m, 0), (0, 0), (s, h), (-m, h))
    rwall = ring((bw, 0), (bw + m, 0), (bw + m, h), (bw - s, h))
    base = [sweep(floor, Y0, YG), sweep(lwall, Y0, YG), sweep(rwall, Y0, YG)]
    if stops in ("end", "both"):
        base.append(sweep(rect(-m, -1, bw + m, h), YG, YG + 1))
    if stops == "both":
        base.append(sweep(rect(-m, -1, bw + m, h), F(-1), Y0))
    trap = ring((0, 0), (bw, 0), (bw - s, h), (s, h))
    parts: list[dict[str, object]] = [{"name": "base", "convex_pieces": base}]
    y = F(0)
    for k, ln in enumerate(lengths):
        parts.append({"name": f"S{k + 1}", "convex_pieces": [sweep(trap, y, y + ln)]})
        y += ln
    # blocks on top of the base, across the groove's mouth (z = h), each a sheared wedge
    top_z = F(h)
    for k in range(tops):
        y0 = F(rng.randint(0, max(0, G - 3)))
        y1 = min(YG, y0 + 3)
        wedge = ring((-1, 0), (bw + 1, 0), (bw, 2), (0, 2))
        pcs = [
            [num(x + p * yy), num(yy), num(top_z + 2 * k + z)] for yy in (y0, y1) for x, z in wedge
        ]
        parts.append({"name": f"top{k + 1}", "convex_pieces": [pcs]})
    verdict = ("partial" if tops else "interlocked") if stops == "both" else "disassemblable"
    axis = f"({num(p)}, 1, 0)"
    why = (
        "In the groove's cross-section the slider fills the trapezoid whose mouth is 2 narrower "
        "than its floor: the floor gives w >= 0 and the two overhanging walls -h u + w <= 0 and "
        "h u + w <= 0 (u across, w up), so u = w = 0, and a slider moves only along the axis "
        f"{axis} while it is in the groove (walls and floor run the groove's whole length)."
    )
    if stops == "both":
        why += (
            " Both ends are closed by plates, so every slider stays in the groove for ever"
            + (f" (the groove is {gap} longer than the sliders: they can shuffle)" if gap else "")
            + "."
        )
        if tops:
            why += f" The {tops} wedge block(s) on top lift off straight up, the highest first."
    elif stops == "end":
        why += (
            " The end y = G is closed: the sliders leave through y = 0 along -axis, S1 first "
            "(or together)."
        )
        if tops:
            why += (
                " The wedge block on top lies across the groove's mouth on the sliders and the "
                "walls: it lifts off straight up (the sliders also slide out under it)."
            )
    else:
        why += " Both ends are open: the end sliders leave first, along +axis or -axis."
    notes = (
        f"Dovetail groove (seed {seed}): floor {bw} wide, walls {h} high leaning over it by 1, "
        f"groove {G} long along {axis}, sliders of lengths {lengths}"
        + (f", stops: {stops}" if stops else ", no stops")
        + f". {why}"
    )
    write(name, {"dimension": 3, "base": "base", "parts": parts}, verdict, notes)


# ---------------------------------------------------------------------------------------------


EXAMPLES: list[tuple[str, Callable[[], None]]] = [
    ("chevron-1", lambda: make_chevron("chevron-1", 11, "RUL")),
    ("chevron-2", lambda: make_chevron("chevron-2", 12, "RL")),
    ("chevron-3", lambda: make_chevron("chevron-3", 13, "URLR")),
    ("chevron-4", lambda: make_chevron("chevron-4", 14, "LLRR")),
    ("chevron-5", lambda: make_chevron("chevron-5", 15, "RRLLU")),
    ("chevron-6", lambda: make_chevron("chevron-6", 16, "RRL")),
    ("chevron-7", lambda: make_chevron("chevron-7", 17, "LURUR")),
    ("wedges-1", lambda: make_wedges("wedges-1", 21, 2, "free")),
    ("wedges-2", lambda: make_wedges("wedges-2", 22, 3, "free")),
    ("wedges-3", lambda: make_wedges("wedges-3", 23, 4, "free")),
    ("wedges-4", lambda: make_wedges("wedges-4", 24, 5, "free")),
    ("wedges-5", lambda: make_wedges("wedges-5", 25, 3, "jam")),
    ("wedges-6", lambda: make_wedges("wedges-6", 26, 2, "jam", cap=True)),
    ("ring-1", lambda: make_ring("ring-1", 31, 2, False, 0)),
    ("ring-2", lambda: make_ring("ring-2", 32, 1, True, 1)),
    ("ring-3", lambda: make_ring("ring-3", 33, 2, False, 2)),
    ("ring-4", lambda: make_ring("ring-4", 34, 2, True, 1)),
    ("pocket-1", lambda: make_pocket("pocket-1", 41, 2, False, False, False)),
    ("pocket-2", lambda: make_pocket("pocket-2", 42, 1, False, True, False)),
    ("pocket-3", lambda: make_pocket("pocket-3", 43, 2, False, True, True)),
    ("pocket-4", lambda: make_pocket("pocket-4", 44, 1, True, True, False)),
    ("pocket-5", lambda: make_pocket("pocket-5", 45, 2, True, False, False)),
    ("dovetail-1", lambda: make_dovetail("dovetail-1", 51, 2, "")),
    ("dovetail-2", lambda: make_dovetail("dovetail-2", 52, 3, "end")),
    ("dovetail-3", lambda: make_dovetail("dovetail-3", 53, 2, "both")),
    ("dovetail-4", lambda: make_dovetail("dovetail-4", 54, 2, "both", play=True, tops=1)),
    ("dovetail-5", lambda: make_dovetail("dovetail-5", 55, 4, "end", tops=1)),
    ("dovetail-6", lambda: make_dovetail("dovetail-6", 56, 1, "both", play=True, tops=2)),
    ("extruded-chevron-3", lambda: make_extruded("extruded-chevron-3", "chevron-3", 2, (1, 0))),
    ("extruded-wedges-2", lambda: make_extruded("extruded-wedges-2", "wedges-2", 3, (0, 1))),
    ("extruded-ring-2", lambda: make_extruded("extruded-ring-2", "ring-2", 2, (1, 1))),
    ("extruded-pocket-2", lambda: make_extruded("extruded-pocket-2", "pocket-2", 2, (-1, 0))),
]


def main(argv: list[str]) -> int:
    if not argv:
        for old in HERE.glob("*.json"):
            old.unlink()
    wanted = set(argv) if argv else None
    for name, build in EXAMPLES:
        if wanted is None or name in wanted:
            build()
            print(f"wrote examples/general/{name}.json")
    from assemblyplan.api import load

    for name, _ in EXAMPLES:
        if wanted is None or name in wanted:
            asm = load(str(HERE / f"{name}.json"))  # rejects overlapping parts
            exp = json.loads((HERE / f"{name}.expected.json").read_text())
            assert len(asm.parts) == exp["parts"], name
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
