"""Write the voxel puzzles of ``examples/voxel`` as BurrTools files (``examples/burr/*.xmpuzzle``).

Standard library and numpy only; the project itself is not imported, so these files are an
encoding of the puzzles independent of ``assemblyplan.io.xmpuzzle``. Each file is gzip-compressed
XML of BurrTools' format version 2 on the cube grid (``gridType 0``):

* one ``<voxel>`` shape per part, named by the part, holding the part's voxels relative to the
  minimum of its bounding box (hotspot 0), then a result shape (the union of all parts, relative
  to the minimum of the whole puzzle);
* one ``<problem>``, named by the voxel puzzle, listing every part's shape with ``count="1"``
  in the JSON's order (the first part, the base, is piece 0) and the result shape;
* one ``<solution>`` whose ``<assembly>`` places every piece at its bounding-box minimum with
  orientation 0, so that the placed voxels are the JSON's.

Besides one such file per voxel puzzle (``NAME.xmpuzzle``) it writes:

* ``NAME-rotated.xmpuzzle`` for a few puzzles: every piece is placed in a different rotation
  ``t`` (1..23) and some have a hotspot; the shape stores ``R[t]^-1`` applied to the voxels
  (``R`` from BurrTools' orientation table, ``$ASSEMBLYPLAN_BURR_ORIENTATIONS``, read at
  generation time only) so that ``R[t] @ (v - hotspot) + (x, y, z)`` gives back the original cells;
* ``two-problems.xmpuzzle``: two voxel puzzles in one file, each a problem with its own shapes;
* ``cage-3p-5m-split.xmpuzzle``: the cage of ``cage-3p-5m`` cut into two pieces of piece group
  1, which need not be separated; the cut is chosen so that each half touches the other in all
  six axis directions (no move can ever shift one half against the other), so the puzzle and
  its move count are unchanged.

Run from the repository root::

    .venv/bin/python examples/burr/make_burr.py

The output is deterministic (gzip without a timestamp).
"""

from __future__ import annotations

import argparse
import gzip
import json
import os
from collections import deque
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
VOXEL_DIR = HERE.parent / "voxel"
ORIENTATIONS_JSON = Path(
    os.environ.get("ASSEMBLYPLAN_BURR_ORIENTATIONS", "burrtools-orientations.json")
)

# Puzzles written a second time with rotated pieces: name -> one orientation per piece, and
# the pieces (by index) that get a hotspot (the centre of their stored box, rounded up).
ROTATED = {
    "cage-4p-8m": ((5, 17, 10, 22), (1, 3)),
    "burr-6p-6m": ((1, 4, 9, 13, 18, 23), (0, 2, 5)),
    "cage-6p-10m": ((7, 2, 11, 15, 20, 6), (4,)),
}
TWO_PROBLEMS = ("cage-3p-10m", "burr-6p-7m")
SPLIT = "cage-3p-5m"

DIRECTIONS = np.array(
    [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.int64
)


def part_voxels(part: dict) -> np.ndarray:
    """(n, 3) integer min corners of the unit cubes of a part's boxes."""
    cells = []
    for x0, y0, z0, x1, y1, z1 in part["boxes"]:
        for z in range(z0, z1):
            for y in range(y0, y1):
                for x in range(x0, x1):
                    cells.append((x, y, z))
    out = np.array(sorted(set(cells)), dtype=np.int64)
    if len(out) != len(cells):
        raise ValueError(f"part {part['name']!r}: overlapping boxes")
    return out


def load_puzzle(name: str) -> list[tuple[str, np.ndarray]]:
    data = json.loads((VOXEL_DIR / f"{name}.json").read_text())
    parts = [(p["name"], part_voxels(p)) for p in data["parts"]]
    if parts[0][0] != data["base"]:
        raise ValueError(f"{name}: the base is not the first part")
    return parts


def voxel_text(cells: np.ndarray, size: tuple[int, int, int]) -> str:
    """BurrTools cell text, ``i = x + X*(y + Y*z)``, ``#`` filled, ``_`` empty."""
    sx, sy, sz = size
    grid = ["_"] * (sx * sy * sz)
    for x, y, z in cells.tolist():
        grid[x + sx * (y + sy * z)] = "#"
    return "".join(grid)


def xml_attr(value: str) -> str:
    return (
        value.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace(">", "&gt;")
    )


class Shape:
    """A stored shape: cells in the shape's own box, a hotspot."""

    def __init__(self, name: str, cells: np.ndarray, hotspot=(0, 0, 0)) -> None:
        if (cells.min(axis=0) != 0).any():
            raise ValueError(f"shape {name!r}: cells must start at 0 on every axis")
        self.name = name
        self.cells = cells
        self.size = tuple(int(v) for v in cells.max(axis=0) + 1)
        self.hotspot = tuple(int(v) for v in hotspot)

    def xml(self) -> str:
        sx, sy, sz = self.size
        hot = ""
        if any(self.hotspot):
            hx, hy, hz = self.hotspot
            hot = f' hx="{hx}" hy="{hy}" hz="{hz}"'
        return (
            f'<voxel x="{sx}" y="{sy}" z="{sz}" type="0" name="{xml_attr(self.name)}"{hot}>'
            f"{voxel_text(self.cells, self.size)}</voxel>"
        )


def plain_piece(name: str, cells: np.ndarray) -> tuple[Shape, tuple[int, int, int, int]]:
    """The shape of a part at orientation 0 and its placement (the bounding-box minimum)."""
    lo = cells.min(axis=0)
    x, y, z = (int(v) for v in lo)
    return Shape(name, cells - lo), (x, y, z, 0)


def rotated_piece(
    name: str, cells: np.ndarray, r: np.ndarray, t: int, with_hotspot: bool
) -> tuple[Shape, tuple[int, int, int, int]]:
    """A shape stored as ``R^-1`` of the part, placed at orientation ``t`` onto the part's cells.

    With ``w = R^T c`` (R is orthogonal) the stored cells are ``v = w - min(w)``; then
    ``R (v - h) + p = c`` for ``p = R (min(w) + h)``.
    """
    w = cells @ r  # rows: (R^T c)^T = c^T R
    wmin = w.min(axis=0)
    v = w - wmin
    h = ((v.max(axis=0) + 1) // 2) if with_hotspot else np.zeros(3, dtype=np.int64)
    p = r @ (wmin + h)
    shape = Shape(name, v, h)
    placed = (shape.cells - np.array(shape.hotspot)) @ r.T + p
    if not np.array_equal(np.unique(placed, axis=0), np.unique(cells, axis=0)):
        raise AssertionError(f"{name}: rotated encoding does not reproduce the cells")
    x, y, z = (int(c) for c in p)
    return shape, (x, y, z, t)


def problem_xml(
    name: str,
    first_shape: int,
    n_pieces: int,
    result: int,
    placements: list[tuple[int, int, int, int]],
    groups: dict[int, int] | None = None,
) -> str:
    groups = groups or {}
    entries = []
    for k in range(n_pieces):
        g = groups.get(k, 0)
        group = f' group="{g}"' if g else ""
        entries.append(f'<shape id="{first_shape + k}" count="1"{group}/>')
    assembly = " ".join(f"{x} {y} {z} {t}" for x, y, z, t in placements)
    return (
        f'<problem name="{xml_attr(name)}" state="2" assemblies="1" solutions="1" time="0">'
        f'<shapes>{"".join(entries)}</shapes><result id="{result}"/>'
        f"<solutions><solution><assembly>{assembly}</assembly></solution></solutions>"
        "</problem>"
    )


def puzzle_bytes(shapes: list[Shape], problems: list[str], comment: str) -> bytes:
    text = (
        '<?xml version="1.0"?>\n'
        '<puzzle version="2"><gridType type="0"/><colors/>'
        f"<shapes>{''.join(s.xml() for s in shapes)}</shapes>"
        f"<problems>{''.join(problems)}</problems>"
        f"<comment>{xml_attr(comment)}</comment></puzzle>\n"
    )
    return gzip.compress(text.encode("utf-8"), mtime=0)


def add_problem(
    shapes: list[Shape],
    name: str,
    pieces: list[tuple[Shape, tuple[int, int, int, int]]],
    union: np.ndarray,
    groups: dict[int, int] | None = None,
) -> str:
    """Append the pieces' shapes and the result shape; return the problem's XML."""
    first = len(shapes)
    shapes.extend(s for s, _ in pieces)
    shapes.append(Shape(f"{name} result", union - union.min(axis=0)))
    return problem_xml(name, first, len(pieces), len(shapes) - 1, [p for _, p in pieces], groups)


def union_of(parts: list[tuple[str, np.ndarray]]) -> np.ndarray:
    return np.unique(np.concatenate([c for _, c in parts]), axis=0)


# ---------------------------------------------------------------------------------------------
# the split cage


def connected(cells: set[tuple[int, int, int]]) -> bool:
    if not cells:
        return False
    start = next(iter(cells))
    seen = {start}
    todo = deque([start])
    while todo:
        c = todo.popleft()
        for d in DIRECTIONS.tolist():
            n = (c[0] + d[0], c[1] + d[1], c[2] + d[2])
            if n in cells and n not in seen:
                seen.add(n)
                todo.append(n)
    return len(seen) == len(cells)


def locked(a: set[tuple[int, int, int]], b: set[tuple[int, int, int]]) -> list[str]:
    """The axis directions in which ``b`` can take one unit step against ``a`` (none: locked)."""
    free = []
    for d, label in zip(DIRECTIONS.tolist(), ("+x", "-x", "+y", "-y", "+z", "-z"), strict=True):
        if not any((c[0] + d[0], c[1] + d[1], c[2] + d[2]) in a for c in b):
            free.append(label)
    return free


def split_cage(cage: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cut a cage into a lower part and a lid joined by two jigsaw tabs, so neither can move.

    The lid is the top layer of the cage plus, in one x wall and one y wall, a tab hanging from
    the lid: a neck cell under the lid and a head of three cells along the wall under the neck.
    The two wall cells beside the neck stay with the lower part and sit on the head's ends. So
    the lid rests on the lower part (-z), holds the lower part's cells above the head (+z), and
    each neck sits between two lower-part cells along its wall (+-y in an x wall, +-x in a y
    wall): one unit step of the lid against the lower part is blocked in all six directions,
    hence every BurrTools move keeps the two together. The walls are the first x wall and the
    first y wall (-x before +x, -y before +y) where the tab fits in the cage's cells.
    """
    cells = {tuple(c) for c in cage.tolist()}
    lo = [int(v) for v in cage.min(axis=0)]
    hi = [int(v) for v in cage.max(axis=0)]
    top = hi[2]
    lid = {c for c in cells if c[2] == top}

    def tab(axis: int, wall: int) -> set[tuple[int, int, int]] | None:
        along = 1 - axis  # a wall x = const runs along y, a wall y = const along x
        mid = (lo[along] + hi[along]) // 2

        def cell(u: int, z: int) -> tuple[int, int, int]:
            c = [0, 0, z]
            c[axis], c[along] = wall, u
            return (c[0], c[1], c[2])

        piece = {cell(mid, top - 1)} | {cell(mid + k, top - 2) for k in (-1, 0, 1)}
        hooks = {cell(mid - 1, top - 1), cell(mid + 1, top - 1)}
        return piece if piece | hooks <= cells else None

    for axis in (0, 1):
        for wall in (lo[axis], hi[axis]):
            t = tab(axis, wall)
            if t is not None:
                lid |= t
                break
        else:
            raise ValueError(f"no wall across axis {axis} takes a tab")
    lower = cells - lid
    if not connected(lower) or not connected(lid):
        raise ValueError("the cut leaves a cage half disconnected")
    free = locked(lower, lid)
    if free:
        raise ValueError(f"the lid can step {free} against the lower part")
    return (
        np.array(sorted(lower), dtype=np.int64),
        np.array(sorted(lid), dtype=np.int64),
    )


# ---------------------------------------------------------------------------------------------


def voxel_names() -> list[str]:
    return sorted(
        p.name.removesuffix(".json")
        for p in VOXEL_DIR.glob("*.json")
        if not p.name.endswith(".expected.json")
    )


COMMENT = (
    "Generated by assemblyplan examples/burr/make_burr.py from examples/voxel/{src} "
    "(BurrTools move count of the first separation: see examples/voxel/{exp})."
)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE, help="output folder (default: this one)")
    ap.add_argument("--orientations", type=Path, default=ORIENTATIONS_JSON)
    args = ap.parse_args(argv)
    matrices = np.array(json.loads(args.orientations.read_text())["matrices"], dtype=np.int64)
    if matrices.shape != (48, 3, 3):
        raise ValueError(f"{args.orientations}: expected 48 3x3 matrices")
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    written = []

    def write(filename: str, data: bytes) -> None:
        (out / filename).write_bytes(data)
        written.append((filename, len(data)))

    for name in voxel_names():
        parts = load_puzzle(name)
        shapes: list[Shape] = []
        prob = add_problem(shapes, name, [plain_piece(n, c) for n, c in parts], union_of(parts))
        comment = COMMENT.format(src=f"{name}.json", exp=f"{name}.expected.json")
        write(f"{name}.xmpuzzle", puzzle_bytes(shapes, [prob], comment))

    for name, (ts, hot) in ROTATED.items():
        parts = load_puzzle(name)
        if len(ts) != len(parts) or not all(0 < t < 24 for t in ts):
            raise ValueError(f"{name}: need one rotation 1..23 per piece")
        pieces = [
            rotated_piece(n, c, matrices[t], t, k in hot)
            for k, ((n, c), t) in enumerate(zip(parts, ts, strict=True))
        ]
        shapes = []
        prob = add_problem(shapes, name, pieces, union_of(parts))
        comment = COMMENT.format(src=f"{name}.json", exp=f"{name}.expected.json")
        write(f"{name}-rotated.xmpuzzle", puzzle_bytes(shapes, [prob], comment + " Rotated."))

    shapes = []
    probs = []
    for name in TWO_PROBLEMS:
        parts = load_puzzle(name)
        probs.append(
            add_problem(shapes, name, [plain_piece(n, c) for n, c in parts], union_of(parts))
        )
    comment = COMMENT.format(
        src=" and ".join(f"{n}.json" for n in TWO_PROBLEMS),
        exp=" and ".join(f"{n}.expected.json" for n in TWO_PROBLEMS),
    )
    write("two-problems.xmpuzzle", puzzle_bytes(shapes, probs, comment))

    parts = load_puzzle(SPLIT)
    lower, lid = split_cage(parts[0][1])
    base = parts[0][0]
    split_parts = [(f"{base}-lower", lower), (f"{base}-lid", lid), *parts[1:]]
    shapes = []
    prob = add_problem(
        shapes,
        SPLIT,
        [plain_piece(n, c) for n, c in split_parts],
        union_of(parts),
        groups={0: 1, 1: 1},
    )
    comment = COMMENT.format(src=f"{SPLIT}.json", exp=f"{SPLIT}.expected.json")
    write(
        f"{SPLIT}-split.xmpuzzle",
        puzzle_bytes(shapes, [prob], comment + " The cage is cut into two pieces of group 1."),
    )

    for filename, size in written:
        print(f"{out / filename}: {size} bytes")


if __name__ == "__main__":
    main()
