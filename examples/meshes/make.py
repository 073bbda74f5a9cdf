"""Generate the mesh examples: binary STL parts, one assembly file and one expected file each.

Run from the repository root::

    .venv/bin/python examples/meshes/make.py

For every example ``NAME`` it writes ``examples/meshes/NAME/PART.stl`` (one closed, outward
mesh per part, written by trimesh as binary STL), ``examples/meshes/NAME.json`` (format 1, the
parts referencing those files) and ``examples/meshes/NAME.expected.json`` (the answer; see
``README.md`` beside this file for why each answer is what it is). The output is
deterministic: the same bytes on every run.

Most solids are *layered*: a stack of slabs ``z0 <= z <= z1``, each the extrusion of a planar
region (a shapely polygon, possibly with holes, or several). The horizontal faces between two
slabs are the regions where one slab has material and the other does not; every ring is noded
with every vertex lying on it, so the surface has no T-junction, and every face is a vertical
rectangle (two triangles) or a triangle of a constrained Delaunay triangulation of a horizontal
region (shapely). The voxel puzzles are the boundary faces of their unit cubes, two triangles
per exposed cube face. Every mesh is checked here to be closed (each directed edge used as
often as its reverse) and to enclose a positive volume before it is written.

Needs numpy, shapely (2.1 or later) and trimesh; nothing of ``assemblyplan`` is imported.
"""

from __future__ import annotations

import itertools
import json
import math
import shutil
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import shapely
import trimesh
from shapely.geometry import Polygon, box
from shapely.geometry.polygon import orient

HERE = Path(__file__).resolve().parent
VOXEL = HERE.parent / "voxel"

Point = tuple[float, float]
Slab = tuple[float, float, Any]  # z0, z1, a shapely (multi)polygon or None

# ---------------------------------------------------------------------------------------------
# meshes


class MeshBuilder:
    """Triangles over exactly merged vertices."""

    def __init__(self) -> None:
        self.index: dict[tuple[float, float, float], int] = {}
        self.faces: list[tuple[int, int, int]] = []

    def vertex(self, p: Sequence[float]) -> int:
        key = (float(p[0]), float(p[1]), float(p[2]))
        if key not in self.index:
            self.index[key] = len(self.index)
        return self.index[key]

    def triangle(self, a: Sequence[float], b: Sequence[float], c: Sequence[float]) -> None:
        self.faces.append((self.vertex(a), self.vertex(b), self.vertex(c)))

    def quad(self, a: Sequence[float], b: Sequence[float], c: Sequence[float], d: Sequence[float]):
        """``a b c d`` counter-clockwise seen from outside."""
        self.triangle(a, b, c)
        self.triangle(a, c, d)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        V = np.array(list(self.index), dtype=np.float64).reshape(-1, 3)
        F = np.array(self.faces, dtype=np.int64).reshape(-1, 3)
        return V, F


def check_solid(V: np.ndarray, F: np.ndarray, what: str) -> None:
    """Closed (every directed edge as often as its reverse), no zero-area triangle, outward."""
    edges = Counter()
    for a, b, c in F.tolist():
        for u, v in ((a, b), (b, c), (c, a)):
            edges[(u, v)] += 1
    for (u, v), n in edges.items():
        if edges.get((v, u), 0) != n:
            raise AssertionError(f"{what}: edge {V[u]} -> {V[v]} used {n} times, reverse not")
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    if (np.linalg.norm(np.cross(b - a, c - a), axis=1) <= 1e-12).any():
        raise AssertionError(f"{what}: a triangle of zero area")
    volume = float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)
    if not volume > 0:
        raise AssertionError(f"{what}: volume {volume}")


def _regions(geom: Any) -> list[Polygon]:
    """The polygons of a shapely result (empty, polygon, multipolygon or collection)."""
    if geom is None or geom.is_empty:
        return []
    if isinstance(geom, Polygon):
        return [geom]
    out: list[Polygon] = []
    for g in getattr(geom, "geoms", []):
        out += _regions(g)
    return [p for p in out if p.area > 1e-12]


def _rings(poly: Polygon) -> list[list[Point]]:
    """Exterior counter-clockwise, holes clockwise, without the closing point."""
    p = orient(poly, 1.0)
    rings = [p.exterior, *p.interiors]
    return [[(float(x), float(y)) for x, y in list(r.coords)[:-1]] for r in rings]


def _node(ring: list[Point], points: np.ndarray) -> list[Point]:
    """The ring with every point of ``points`` that lies inside one of its edges inserted."""
    out: list[Point] = []
    for k, a in enumerate(ring):
        b = ring[(k + 1) % len(ring)]
        out.append(a)
        ax, ay = a
        dx, dy = b[0] - ax, b[1] - ay
        length2 = dx * dx + dy * dy
        rel = points - np.array(a)
        t = (rel[:, 0] * dx + rel[:, 1] * dy) / length2
        cross = rel[:, 0] * dy - rel[:, 1] * dx
        on = (np.abs(cross) <= 1e-9 * math.sqrt(length2)) & (t > 1e-9) & (t < 1 - 1e-9)
        for j in np.flatnonzero(on)[np.argsort(t[on])]:
            out.append((float(points[j, 0]), float(points[j, 1])))
    return out


def _triangulate(poly: Polygon) -> list[tuple[Point, Point, Point]]:
    """Counter-clockwise triangles tiling ``poly`` with its own vertices."""
    tris = []
    for t in shapely.constrained_delaunay_triangles(poly).geoms:
        a, b, c = [(float(x), float(y)) for x, y in list(t.exterior.coords)[:3]]
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0:
            b, c = c, b
        tris.append((a, b, c))
    got = sum(abs(shapely.area(Polygon(t))) for t in tris)
    assert abs(got - poly.area) <= 1e-9 * max(1.0, poly.area), (got, poly.area)
    return tris


def _fan(poly: Polygon) -> list[tuple[Point, Point, Point]] | None:
    """A fan about the centroid for a convex polygon without holes (else ``None``)."""
    if poly.interiors or abs(poly.convex_hull.area - poly.area) > 1e-12 * poly.area:
        return None
    (ring,) = _rings(poly)
    c = (float(poly.centroid.x), float(poly.centroid.y))
    return [(c, ring[k], ring[(k + 1) % len(ring)]) for k in range(len(ring))]


def layered(slabs: Sequence[Slab], *, fan: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The closed surface of a stack of extruded regions (module docstring).

    ``slabs`` are ``(z0, z1, region)`` with ``z1`` of one the ``z0`` of the next; ``fan``
    triangulates convex horizontal faces as fans about their centroid instead.
    """
    levels = [slabs[0][0]] + [s[1] for s in slabs]
    for (_, z1, _), (z0, _, _) in itertools.pairwise(slabs):
        assert z1 == z0, "slabs must be contiguous"
    regions = [r if r is not None else Polygon() for _, _, r in slabs]
    empty = Polygon()
    # horizontal faces at each level: up-facing (below minus above), down-facing (above minus
    # below)
    horizontal: list[tuple[float, int, list[Polygon]]] = []
    for k, z in enumerate(levels):
        below = regions[k - 1] if k > 0 else empty
        above = regions[k] if k < len(regions) else empty
        horizontal.append((z, +1, _regions(below.difference(above))))
        horizontal.append((z, -1, _regions(above.difference(below))))
    pts = []
    for r in regions:
        for poly in _regions(r):
            pts += [p for ring in _rings(poly) for p in ring]
    for _, _, polys in horizontal:
        for poly in polys:
            pts += [p for ring in _rings(poly) for p in ring]
    points = np.unique(np.array(pts, dtype=np.float64), axis=0)
    mesh = MeshBuilder()
    for (z0, z1, _), region in zip(slabs, regions, strict=True):
        for poly in _regions(region):
            for ring in _rings(poly):
                ring = _node(ring, points)
                for k, a in enumerate(ring):
                    b = ring[(k + 1) % len(ring)]
                    mesh.quad((*a, z0), (*b, z0), (*b, z1), (*a, z1))
    for z, up, polys in horizontal:
        for poly in polys:
            noded = [_node(ring, points) for ring in _rings(poly)]
            tris = _fan(poly) if fan and len(noded[0]) == len(_rings(poly)[0]) else None
            if tris is None:
                tris = _triangulate(Polygon(noded[0], noded[1:]))
            for a, b, c in tris:
                if up > 0:
                    mesh.triangle((*a, z), (*b, z), (*c, z))
                else:
                    mesh.triangle((*a, z), (*c, z), (*b, z))
    return mesh.arrays()


def voxel_surface(cells: set[tuple[int, int, int]]) -> tuple[np.ndarray, np.ndarray]:
    """The boundary of a union of unit cubes: two triangles per cube face with no cube behind it
    (cube ``(x, y, z)`` is ``[x, x + 1] x [y, y + 1] x [z, z + 1]``)."""
    mesh = MeshBuilder()
    for x, y, z in sorted(cells):
        for axis in range(3):
            for side in (0, 1):
                n = [0, 0, 0]
                n[axis] = 1 if side else -1
                if (x + n[0], y + n[1], z + n[2]) in cells:
                    continue
                u, v = (axis + 1) % 3, (axis + 2) % 3  # (axis, u, v) is right-handed
                corner = [x, y, z]
                corner[axis] += side
                quad = []
                for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = list(corner)
                    p[u] += du
                    p[v] += dv
                    quad.append(tuple(float(c) for c in p))
                if not side:  # facing -axis: the other way round
                    quad = quad[::-1]
                mesh.quad(*quad)
    return mesh.arrays()


# ---------------------------------------------------------------------------------------------
# planar shapes


def ngon(n: int, r: float, cx: float = 0.0, cy: float = 0.0, phase: float = 0.0) -> list[Point]:
    """A regular ``n``-gon of circumradius ``r``, counter-clockwise, a corner at ``phase``."""
    return [
        (
            cx + r * math.cos(phase + 2 * math.pi * k / n),
            cy + r * math.sin(phase + 2 * math.pi * k / n),
        )
        for k in range(n)
    ]


# ---------------------------------------------------------------------------------------------
# the examples

Part = tuple[str, tuple[np.ndarray, np.ndarray]]


def coaxial_cylinders() -> tuple[list[Part], dict[str, Any]]:
    """(a) A pin in a bore that fits exactly, 512 triangles each."""
    n, r, R, h = 64, 1.0, 2.0, 4.0
    circle = Polygon(ngon(n, r))
    bore = Polygon(ngon(n, R), [ngon(n, r)])
    # the pin is longer than the bore by 1 at each end; its side is split where it leaves
    pin = layered([(-1.0, 0.0, circle), (0.0, h, circle), (h, h + 1, circle)], fan=True)
    sleeve = layered([(0.0, h, bore)])
    expected = {
        "verdict": "disassemblable",
        "notes": "Two coaxial cylinders (64-sided prisms), 512 triangles each: a pin of radius 1 "
        "through a sleeve whose bore has the pin's own 64 corners (an exact fit: the pin touches "
        "every face of the bore). The sleeve is cut into 64 convex pieces, the pin is one. The "
        "pin slides out along the axis (+z or -z); every other direction runs into the bore.",
    }
    return [("sleeve", sleeve), ("pin", pin)], expected


def keyed_peg() -> tuple[list[Part], dict[str, Any]]:
    """(b) A peg with a key in the slot of a tube."""
    n, r, R, h = 48, 1.0, 1.75, 4.0
    a = math.pi / n  # the slot is centred on +x, between the inner corners at +-a
    w = r * math.sin(a)  # half its width: every point of its two sides has y = +-w exactly
    inner = [
        (r * math.cos(a + 2 * math.pi * k / n), r * math.sin(a + 2 * math.pi * k / n))
        for k in range(n)
    ]
    inner[0] = (r * math.cos(a), w)
    inner[-1] = (r * math.cos(a), -w)
    xo = math.sqrt(R * R - w * w)
    b = math.asin(w / R)
    outer = [
        (
            R * math.cos(b + (2 * math.pi - 2 * b) * k / (n - 1)),
            R * math.sin(b + (2 * math.pi - 2 * b) * k / (n - 1)),
        )
        for k in range(n)
    ]
    outer[0], outer[-1] = (xo, w), (xo, -w)
    tube = Polygon(outer + inner[::-1])  # a C: the wall with a slot through it along +x
    key = (r * math.cos(a) + xo) / 2  # the key reaches halfway into the wall
    peg = Polygon([*inner[:-1], (r * math.cos(a), -w), (key, -w), (key, w)])
    assert tube.is_valid and peg.is_valid and tube.intersection(peg).area < 1e-12
    expected = {
        "verdict": "disassemblable",
        "notes": "A tube (48-sided, wall 0.75 thick) with a slot through its wall along its whole "
        "length, and a peg that fits the bore exactly with a key reaching halfway into the slot "
        "(its sides touch the slot's). The key keeps the peg from turning, which no translation "
        "needs; the bore keeps it from moving sideways (the slot is narrower than the peg), so "
        "it leaves along the axis only, either way. The tube and the peg are not convex: both "
        "are cut into convex pieces by their face planes.",
    }
    return [("tube", layered([(0.0, h, tube)])), ("peg", layered([(0.0, h, peg)]))], expected


def rs232() -> tuple[list[Part], dict[str, Any]]:
    """(c) An RS-232-style connector (DE-9): a trapezoidal shell with pins, and its socket."""

    def trapezoid(half_bottom: float, half_top: float, half_height: float) -> list[Point]:
        return [
            (-half_bottom, -half_height),
            (half_bottom, -half_height),
            (half_top, half_height),
            (-half_top, half_height),
        ]

    outer = trapezoid(8.5, 10.0, 3.5)
    inner = trapezoid(7.5, 9.0, 2.5)
    # DE-9: five pins in the wide row, four in the narrow one, 2 apart
    centres = [(x, 1.25) for x in (-4.0, -2.0, 0.0, 2.0, 4.0)]
    centres += [(x, -1.25) for x in (-3.0, -1.0, 1.0, 3.0)]
    pins = [Polygon(ngon(8, 0.5, x, y, math.pi / 8)) for x, y in centres]
    flange = box(-12.5, -5.0, 12.5, 5.0)
    shell = Polygon(outer, [inner])
    pins_union = shapely.union_all(pins)
    # the plug: a flange (0..1), the shell on it (1..7) and nine pins standing on the floor
    # inside the shell (1..5)
    plug = layered(
        [
            (0.0, 1.0, flange),
            (1.0, 5.0, shell.union(pins_union)),
            (5.0, 7.0, shell),
        ]
    )
    # the socket: an insulator that fills the shell (1..7) with a hole for each pin (1..5),
    # and a flange on top of the shell (7..8)
    body = Polygon(inner)
    socket = layered(
        [
            (1.0, 5.0, body.difference(pins_union)),
            (5.0, 7.0, body),
            (7.0, 8.0, box(-10.5, -4.0, 10.5, 4.0)),
        ]
    )
    expected = {
        "verdict": "disassemblable",
        "notes": "An RS-232-style (DE-9) connector after the paper's Fig. 12. The plug (the "
        "base) is a flange with a trapezoidal shell on it and nine octagonal pins standing on "
        "its floor inside the shell; the socket is an insulator that fills the shell exactly, "
        "with a blind hole that fits each pin exactly, under a flange that rests on the shell's "
        "rim. The floor stops the socket going down, the shell's slanted walls and the pins "
        "stop it sideways: it must leave along the shell's axis (+z), and it does.",
    }
    return [("plug", plug), ("socket", socket)], expected


def bracket_bolts() -> tuple[list[Part], dict[str, Any]]:
    """(e) An L-bracket with two bolts exported 0.01 too thick for their holes."""
    n, r, extra = 24, 0.5, 0.01
    holes = [(4.0, 2.0), (7.5, 2.0)]
    plate = box(0.0, 0.0, 10.0, 4.0).difference(
        shapely.union_all([Polygon(ngon(n, r, x, y)) for x, y in holes])
    )
    flange = box(0.0, 0.0, 1.0, 4.0)
    bracket = layered([(0.0, 1.0, plate), (1.0, 6.0, flange)])
    parts: list[Part] = [("bracket", bracket)]
    for k, (x, y) in enumerate(holes, start=1):
        shank = Polygon(ngon(n, r + extra, x, y))
        head = Polygon(ngon(6, 1.0, x, y))
        parts.append((f"bolt{k}", layered([(-0.5, 1.0, shank), (1.0, 1.625, head)], fan=True)))
    expected = {
        "verdict": "disassemblable",
        "notes": "A CAD-like L-bracket (a plate 10 x 4 x 1 and an upright flange) with two bolts "
        "through 24-sided holes of radius 0.5; the bolts' shanks were exported with radius "
        "0.51, so each enters the plate by 0.01 all round, and their hexagonal heads rest on "
        "the plate. The file allows an overlap of 0.02 per pair (paper §6), so it loads and "
        "each bolt comes out upwards; without the overlap (--overlap 0) the load is refused: "
        "the parts overlap in the given placement.",
    }
    return parts, expected


def voxel_puzzle(name: str) -> tuple[list[Part], dict[str, Any]]:
    """(d) A voxel puzzle of ``examples/voxel``, one mesh per piece."""
    doc = json.loads((VOXEL / f"{name}.json").read_text(encoding="utf-8"))
    exp = json.loads((VOXEL / f"{name}.expected.json").read_text(encoding="utf-8"))
    parts: list[Part] = []
    for part in doc["parts"]:
        cells = set()
        for x0, y0, z0, x1, y1, z1 in part["boxes"]:
            for x in range(int(x0), int(x1)):
                for y in range(int(y0), int(y1)):
                    for z in range(int(z0), int(z1)):
                        cells.add((x, y, z))
        parts.append((part["name"], voxel_surface(cells)))
    expected = {
        "verdict": exp["verdict"],
        "notes": f"examples/voxel/{name}.json as meshes: each piece the boundary of its unit "
        "cubes (two triangles per exposed cube face; edges where a piece meets itself are used "
        "twice each way). Orthogonal, so each mesh is cut back into boxes, and the answer is "
        f"the voxel file's: {exp['verdict']}, {exp['burr_moves']} BurrTools moves to the first "
        "separation.",
    }
    base = doc.get("base", doc["parts"][0]["name"])
    return [p for p in parts if p[0] == base] + [p for p in parts if p[0] != base], expected


VOXELS = ("cage-3p-10m", "cage-4p-8m", "burr-6p-6m")

EXAMPLES: dict[str, Any] = {
    "coaxial-cylinders": (coaxial_cylinders, {}),
    "keyed-peg": (keyed_peg, {}),
    "rs232": (rs232, {}),
    "bracket-bolts": (bracket_bolts, {"overlap": 0.02}),
    **{f"voxel-{v}": ((lambda v=v: voxel_puzzle(v)), {}) for v in VOXELS},
}


def write(name: str) -> None:
    make, top = EXAMPLES[name]
    parts, expected = make()
    folder = HERE / name
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir()
    entries = []
    for part, (V, F) in parts:
        check_solid(V, F, f"{name}/{part}")
        mesh = trimesh.Trimesh(V, F, process=False)
        (folder / f"{part}.stl").write_bytes(trimesh.exchange.stl.export_stl(mesh))
        entries.append({"name": part, "mesh": f"{name}/{part}.stl"})
    head = {"format": 1, "name": name, "dimension": 3, "base": parts[0][0], **top}
    lines = [f" {json.dumps(k)}: {json.dumps(v)}," for k, v in head.items()]
    lines += [' "parts": [', ",\n".join(f"  {json.dumps(e)}" for e in entries), " ]"]
    (HERE / f"{name}.json").write_text("{\n" + "\n".join(lines) + "\n}\n", encoding="utf-8")
    exp = {"method": "translational", "parts": len(parts), **expected}
    exp = {k: exp[k] for k in ("method", "parts", "verdict", "notes")}
    (HERE / f"{name}.expected.json").write_text(json.dumps(exp, indent=2) + "\n", encoding="utf-8")
    tris = " + ".join(str(len(F)) for _, (_, F) in parts)
    print(f"{name}: {len(parts)} parts, {tris} triangles")


def main() -> None:
    for name in EXAMPLES:
        write(name)


if __name__ == "__main__":
    main()
