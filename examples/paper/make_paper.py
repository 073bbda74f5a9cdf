"""Generate the paper's spatial assemblies: cube puzzle, bookcase, two desks (paper §5.3).

Run from the repository root (the standard library only; nothing of ``assemblyplan`` is
imported)::

    .venv/bin/python examples/paper/make_paper.py                   # write the JSON files
    .venv/bin/python examples/paper/make_paper.py --check-monotone  # the cube needs back and forth
    .venv/bin/python examples/paper/make_paper.py --check-desks     # the drawers' order

Schwarzer, Schweikard and Joskowicz (IJRR 2000) plan three "realistic spatial examples" with the
general translational planner of §4.3 (Tables 3-5): a 12-part wooden cube puzzle (Fig. 4), a
17-part bookcase (Fig. 1b, Fig. 10) and a desk with eight drawers in two versions (Fig. 11). The
paper gives no coordinates, only what the parts are and how they have to move; the models below
are built from that text, every part a union of axis-aligned boxes with integer coordinates (1
unit = one grid step; plates are 1 thick), parts touching along faces and never overlapping. z
is up; where the front is is said for each model. Each file is assembly JSON format 1
(``src/assemblyplan/io/assembly_json.py``), with an expected-answer file beside it.

fig4-cube (12 parts, 5 x 5 x 5)
    "Wooden cube puzzle with 12 parts requiring a nonmonotone assembly sequence"; "several parts
    must be shifted back and forth to remove other parts". The paper does not describe the
    pieces, so this is a cube of our own: 5 x 5 x 5 cells cut into twelve polycube pieces of 3
    to 14 cells, each a union of 2 to 5 boxes (38 in all; listed layer by layer in ``CUBE``), 9
    cells empty: the room the moving pieces need. Piece ``K`` (the key, a bent bar with two
    teeth) can slide one unit along x in its channel; piece ``A`` (a short stick along y with a
    tooth under its front end) can only leave along +y, through a 1 x 1 tunnel that ends in the
    cube's back face (y = 4). With ``K`` home its first tooth stands right in front of ``A``'s
    tooth (``A`` cannot move); with ``K`` shifted its second tooth stands in ``A``'s tunnel 3
    ahead of ``A`` (``A`` can move 2). So the way out is ``K`` +x 1, ``A`` +y 2, ``K`` -x 1
    (back home: a move along x and later one in the opposite direction), ``A`` out along +y. The
    other ten pieces (``a`` to ``j``, ``a`` the base) are mutually locked around them: until
    ``A`` is out the only other motion is one unit of play of ``e`` along -x (into ``A``'s
    tunnel), 7 configurations in all, and ``A`` is the only thing that can leave. Then ``d``,
    ``K`` and ``b`` come out and the rest comes apart. ``--check-monotone`` checks this with a
    self-contained search (below).

fig1b-bookcase (17 parts, 15 x 9 x 16)
    A double-sided bookcase (a room divider), read from the text: "one half of the book case (11
    parts instead of 17)" shown "front side only" fits 5 shared parts plus 6 shelves on each
    side. Shared: the plinth (``bottom``, the base), the ``left`` and ``right`` side panels, the
    ``back`` panel (with a vertical divider on both faces, which splits each face into two bays)
    and the ``top``. Each side panel has an L-shaped foot under a lip of the plinth and an
    L-shaped head over a lip of the top: plinth, sides and top can only slide along y against
    each other. The back panel stands between the sides, with tenons in a mortise of the plinth
    and a blind mortise of the top (1 unit of room above it, and 1 between the panel and the
    top), which hold plinth and top to it in y. Every shelf (``F``: front face, ``B``: back
    face; then bay and level; the front face's shelves come out along +y, the back face's along
    -y) rests on two cleats, one on a side panel and one on the divider; a short hold-down on
    each cleat covers an ear at the shelf's rear corner, and a stop on each cleat sits in a
    notch of the shelf's end. A shelf therefore slides forward 1 (ears out from under the
    hold-downs, notches against the stops), lifts 1 (over the stops) and slides out: two
    direction changes, "several sequential motion direction changes to remove the shelves". No
    part or group of parts can leave in fewer than three moves; the planner takes the twelve
    shelves out first, each that way, then lifts the back panel 1 (tenon out of the plinth),
    slides sides, back panel and top together off the plinth, and takes them apart.

fig11-desk1, fig11-desk2 (9 parts, 22 x 4 x 16)
    "A desk with eight drawers. The container of the drawers is a single part. Each of the
    drawers slides along two splints, secured against falling out. The drawers must be pulled
    out, lifted, and then pulled further out to be removed. Before a single drawer can be lifted
    enough for removal, the one above it must have been removed." The container (``desk``, the
    base, first in the file) is the desk body: two cabinets (``L``, ``R``) of four drawer levels
    (walls, floor, back) under one desk top, the knee space between them. Here y = 0 is the
    front and the drawers are pulled out along -y. Along each side wall of a cabinet, per
    level: a splint (rail) the drawer's heel slides on, a stop at the front of the splint and a
    hold-down above the heel's place at the back. A drawer (front panel, bottom, two sides, back
    panel, two heels; 3 deep, numbered 1 to 4 from the bottom) pulled out 1 has its heels against
    the stops; it must then be lifted 1 (only there: at the back the hold-downs cover the heels)
    and pulled out further. The back panel of a drawer reaches up to the bottom of the drawer
    above, and the front panel of the drawer above hangs 1 below its bottom, in front of the
    lower back panel. ``--check-desks`` checks, for one cabinet: a drawer is never lifted higher
    than the drawer above it (so it is lifted only together with it), and a drawer only leaves
    after the drawer above it or together with it. desk1: the top drawers have 1 unit of room
    under the desk top; the desk comes apart from the top drawers down, each pulled out, lifted
    and pulled out. desk2: "the back panels of the topmost drawers were heightened so that these
    drawers could no longer be lifted enough for removal": here they reach the desk top, so no
    drawer can ever be lifted, "although they can all be moved back and forth independently"
    (all 2^8 = 256 in/out combinations are reachable, as the paper's 256 cells).

The checks (``--check-monotone``, ``--check-desks``)
    A plain search over voxels, independent of the planner: a state is the integer offset of
    every piece (one piece held fixed); a move slides a set of pieces by whole units along one of
    +-x, +-y, +-z (BurrTools' move model, which for integer boxes loses no way apart, see
    ``src/assemblyplan/planners/moves.py``); a separation slides a set away for good. For the
    cube, unrestricted and breadth first, it finds the first separation and then takes both
    sides apart again, down to single pieces. Restricted to monotone sequences (no piece ever
    moves along an axis in the direction opposite to an earlier move of it along that axis; the
    state then also records the directions used), it runs out of states without any separation,
    for each of the twelve choices of the piece held fixed: no monotone sequence of moves takes
    even one piece out, so no monotone complete disassembly exists. (Also in continuous terms:
    ``K`` has to be at its far end while ``A`` moves from 0 to 2 and home while ``A`` moves on
    from 2, and the ten other pieces keep ``K``'s channel where it is.) For the desks it walks all
    configurations of one cabinet with the drawers in it.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from collections import deque
from pathlib import Path

HERE = Path(__file__).resolve().parent

Box = list[int]
Voxel = tuple[int, int, int]


# ---------------------------------------------------------------------------------------------
# writing


def write(name: str, parts: list[dict], base: str, expected: dict) -> None:
    """Write ``NAME.json`` (assembly format 1) and ``NAME.expected.json`` beside this script."""
    doc = {"format": 1, "name": name, "dimension": 3, "base": base, "parts": parts}
    (HERE / f"{name}.json").write_text(json.dumps(doc, indent=1) + "\n")
    (HERE / f"{name}.expected.json").write_text(json.dumps(expected, indent=2) + "\n")


def box_voxels(b: Box) -> set[Voxel]:
    x0, y0, z0, x1, y1, z1 = b
    return {(x, y, z) for x in range(x0, x1) for y in range(y0, y1) for z in range(z0, z1)}


def merge_boxes(vox: set[Voxel]) -> list[Box]:
    """Cover a voxel set by disjoint boxes, greedily (longest run, then rows, then layers);
    the axis order giving the fewest boxes wins."""
    best: list[Box] | None = None
    for order in itertools.permutations(range(3)):
        rem = set(vox)
        out: list[Box] = []
        while rem:
            c = min(rem, key=lambda v: (v[order[2]], v[order[1]], v[order[0]]))
            lo, hi = list(c), [t + 1 for t in c]
            for ax in order:
                while True:
                    trial = list(hi)
                    trial[ax] += 1
                    if not box_voxels([*lo, *trial]) <= rem:
                        break
                    hi = trial
            out.append([*lo, *hi])
            rem -= box_voxels([*lo, *hi])
        if best is None or len(out) < len(best):
            best = out
    assert best is not None
    return sorted(best, key=lambda b: (b[2], b[1], b[0]))


def carve(boxes: list[Box], hole: Box) -> list[Box]:
    """The boxes minus a box-shaped hole (each cut box split into at most six)."""
    out: list[Box] = []
    for b in boxes:
        if not all(max(b[k], hole[k]) < min(b[k + 3], hole[k + 3]) for k in range(3)):
            out.append(b)
            continue
        x0, y0, z0, x1, y1, z1 = b
        hx0, hy0, hz0, hx1, hy1, hz1 = hole
        if x0 < hx0:
            out.append([x0, y0, z0, hx0, y1, z1])
        if hx1 < x1:
            out.append([hx1, y0, z0, x1, y1, z1])
        ax0, ax1 = max(x0, hx0), min(x1, hx1)
        if y0 < hy0:
            out.append([ax0, y0, z0, ax1, hy0, z1])
        if hy1 < y1:
            out.append([ax0, hy1, z0, ax1, y1, z1])
        ay0, ay1 = max(y0, hy0), min(y1, hy1)
        if z0 < hz0:
            out.append([ax0, ay0, z0, ax1, ay1, hz0])
        if hz1 < z1:
            out.append([ax0, ay0, hz1, ax1, ay1, z1])
    return out


# ---------------------------------------------------------------------------------------------
# Fig. 11: the desk with eight drawers

DESK_CABINETS = (1, 15)
"""x of the inner face of each cabinet's left wall; a cabinet's inside is 6 wide."""
DESK_LEVELS = (2, 5, 8, 11)
"""z of the bottom of the drawers, from the lowest up (3 apart)."""
DESK_TOP = 15
"""z of the underside of the desk top."""


def desk_drawer(x0: int, b: int, back_top: int) -> list[Box]:
    """A drawer of the cabinet whose inside starts at ``x0``, with its bottom at height ``b``.

    3 deep (y 0..3), 4 wide between its heels, back panel up to ``back_top``.
    """

    def box(xa: int, xb: int, y0: int, y1: int, z0: int, z1: int) -> Box:
        return [x0 + xa, y0, z0, x0 + xb, y1, z1]

    return [
        box(1, 5, 0, 1, b - 1, b + 2),  # front panel, hanging 1 below the bottom
        box(1, 5, 1, 2, b, b + 1),  # bottom
        box(1, 2, 1, 2, b + 1, b + 2),  # left side
        box(4, 5, 1, 2, b + 1, b + 2),  # right side
        box(1, 5, 2, 3, b, back_top),  # back panel (with the rear strip of the bottom)
        box(0, 1, 2, 3, b, b + 1),  # left heel, on the left splint
        box(5, 6, 2, 3, b, b + 1),  # right heel, on the right splint
    ]


def desk_container() -> list[Box]:
    """The desk body: two cabinets (walls, floor, back; splints, stops, hold-downs) and the top."""
    out: list[Box] = []
    for x0 in DESK_CABINETS:
        out += [
            [x0 - 1, 0, 0, x0, 4, DESK_TOP],  # left wall
            [x0 + 6, 0, 0, x0 + 7, 4, DESK_TOP],  # right wall
            [x0, 0, 0, x0 + 6, 4, 1],  # floor
            [x0, 3, 1, x0 + 6, 4, DESK_TOP],  # back
        ]
        for b in DESK_LEVELS:
            for xa in (x0, x0 + 5):  # the strip along each wall
                out += [
                    [xa, 0, b - 1, xa + 1, 3, b],  # splint under the heel
                    [xa, 0, b, xa + 1, 1, b + 1],  # stop at its front
                    [xa, 2, b + 1, xa + 1, 3, b + 2],  # hold-down over the heel at the back
                ]
    out.append([0, 0, DESK_TOP, 22, 4, DESK_TOP + 1])  # desk top over both cabinets
    return out


def desk_parts(heightened: bool) -> list[dict]:
    parts = [{"name": "desk", "boxes": desk_container()}]
    for side, x0 in zip("LR", DESK_CABINETS, strict=True):
        for k, b in enumerate(DESK_LEVELS):
            top = b + 3
            if heightened and k == len(DESK_LEVELS) - 1:
                top = DESK_TOP  # desk2: the top drawers' back panels reach the desk top
            parts.append({"name": f"{side}{k + 1}", "boxes": desk_drawer(x0, b, top)})
    return parts


# ---------------------------------------------------------------------------------------------
# Fig. 1b: the bookcase

BOOK_LEVELS = (4, 7, 10)
"""z of the shelves (bottom faces), on each face and in each bay."""
BOOK_BAYS = (2, 8)
"""x of the left cleat column of each bay (a bay is 5 wide: cleat, 3 of board, cleat)."""


def _face(front: bool):
    """A box maker for one face: the front face is y 5..9 as written, the back face mirrored
    (y -> 9 - y, so 'forward' is -y there)."""

    def box(x0: int, x1: int, y0: int, y1: int, z0: int, z1: int) -> Box:
        if not front:
            y0, y1 = 9 - y1, 9 - y0
        return [x0, y0, z0, x1, y1, z1]

    return box


def book_shelf(xl: int, h: int, front: bool) -> list[Box]:
    """A shelf of the bay whose left cleat column is ``xl``, at height ``h``.

    Board 3 wide and 4 deep; its two ends (over the cleats) are notched around the stops: an ear
    at the rear (under the hold-down) and a front end (ahead of the stop).
    """
    box = _face(front)
    out = [box(xl + 1, xl + 4, 5, 9, h, h + 1)]  # board
    for xa in (xl, xl + 4):
        out += [box(xa, xa + 1, 5, 6, h, h + 1), box(xa, xa + 1, 8, 9, h, h + 1)]
    return out


def book_cleat(xa: int, h: int, front: bool) -> list[Box]:
    """Cleat, stop and hold-down carrying one end of the shelf at height ``h``."""
    box = _face(front)
    return [
        box(xa, xa + 1, 5, 9, h - 1, h),  # cleat under the shelf's end
        box(xa, xa + 1, 7, 8, h, h + 1),  # stop, in the notch of the shelf's end
        box(xa, xa + 1, 5, 6, h + 1, h + 2),  # hold-down over the shelf's rear ear
    ]


def book_parts() -> list[dict]:
    bottom = [
        [0, 0, 0, 15, 9, 1],
        [0, 0, 1, 1, 9, 2],  # outer lips beside the side panels' feet
        [14, 0, 1, 15, 9, 2],
        [3, 0, 1, 12, 9, 2],
        *carve([[2, 0, 2, 13, 9, 3]], [7, 4, 2, 8, 5, 3]),  # lip over the feet; mortise
    ]
    left = [
        [1, 0, 1, 2, 9, 15],  # panel
        [2, 0, 1, 3, 9, 2],  # foot, under the plinth's lip
        [2, 0, 14, 3, 9, 15],  # head, over the top's lip
    ]
    right = [[15 - b[3], b[1], b[2], 15 - b[0], b[4], b[5]] for b in left]
    back = [
        [2, 4, 3, 7, 5, 12],  # back panel, left bay
        [8, 4, 3, 13, 5, 12],  # back panel, right bay
        [7, 0, 3, 8, 9, 12],  # divider (both faces)
        [7, 4, 2, 8, 5, 3],  # tenon into the plinth
        [7, 4, 12, 8, 5, 14],  # tenon into the top
    ]
    top = carve(
        [[0, 0, 15, 15, 9, 16], [3, 0, 14, 12, 9, 15], [2, 0, 13, 13, 9, 14]], [7, 4, 13, 8, 5, 15]
    )
    for h in BOOK_LEVELS:
        for front in (True, False):
            left += book_cleat(2, h, front)
            right += book_cleat(12, h, front)
            back += book_cleat(6, h, front) + book_cleat(8, h, front)
    parts = [
        {"name": "bottom", "boxes": bottom},
        {"name": "left", "boxes": left},
        {"name": "right", "boxes": right},
        {"name": "back", "boxes": back},
        {"name": "top", "boxes": top},
    ]
    for front, face in ((True, "F"), (False, "B")):
        for bay, xl in enumerate(BOOK_BAYS):
            for level, h in enumerate(BOOK_LEVELS):
                name = f"{face}{bay + 1}{level + 1}"
                parts.append({"name": name, "boxes": book_shelf(xl, h, front)})
    return parts


# ---------------------------------------------------------------------------------------------
# the check: a self-contained search over voxels (BurrTools' move model)

DIRS = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))
DIR_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z")
_B = 1 << 10
"""Offsets are packed into one int, ``(dx * B + dy) * B + dz`` (linear, so differences of packed
offsets are packed differences; |components| < B / 2)."""


def _pack(v: Voxel) -> int:
    return (v[0] * _B + v[1]) * _B + v[2]


def _unpack(p: int) -> Voxel:
    dz = (p + _B // 2) % _B - _B // 2
    r = (p - dz) // _B
    dy = (r + _B // 2) % _B - _B // 2
    return ((r - dy) // _B, dy, dz)


_STEP = tuple(_pack(d) for d in DIRS)


class Search:
    """Pieces as voxel sets; moves of sets of pieces by whole units along the axes.

    Piece ``i`` at offset ``r_i`` meets piece ``j`` at ``r_j`` iff ``r_i - r_j`` is a difference
    ``b - a`` of a voxel ``a`` of ``i`` and ``b`` of ``j``; those differences are kept per
    ordered pair. A set of pieces can move one unit along ``e`` iff it holds, with every piece
    it holds, every piece that piece would hit (a closure); it slides until the first hit, or
    away for good when there is none within the assembly's size.
    """

    def __init__(self, pieces: list[set[Voxel]]) -> None:
        self.pieces = [frozenset(p) for p in pieces]
        self.n = len(pieces)
        cells = [c for p in pieces for c in p]
        self.reach = 2 + max(max(c[a] for c in cells) - min(c[a] for c in cells) for a in range(3))
        self.diff = {
            (i, j): {_pack((b[0] - a[0], b[1] - a[1], b[2] - a[2])) for a in pa for b in pb}
            for i, pa in enumerate(self.pieces)
            for j, pb in enumerate(self.pieces)
            if i != j
        }

    def _groups(self, adj: list[int], fixed: int) -> list[int]:
        """Every set closed under ``adj`` (bitmasks) without the fixed piece, smallest first."""
        closures = []
        for s in range(self.n):
            if s == fixed:
                continue
            mask = frontier = 1 << s
            while frontier:
                nxt = 0
                for i in range(self.n):
                    if frontier >> i & 1:
                        nxt |= adj[i]
                frontier = nxt & ~mask
                mask |= nxt
            if not mask >> fixed & 1:
                closures.append(mask)
        groups = set(closures)
        todo = list(groups)
        while todo:
            g = todo.pop()
            for c in closures:
                if g | c not in groups:
                    groups.add(g | c)
                    todo.append(g | c)
        return sorted(groups, key=lambda m: (bin(m).count("1"), m))

    def moves(self, state: tuple[int, ...], fixed: int):
        """``(group, direction, steps, new state)``; ``steps`` None for a separation."""
        n, diff = self.n, self.diff
        for e, step in enumerate(_STEP):
            adj = [0] * n
            for i in range(n):
                for j in range(n):
                    if i != j and state[i] - state[j] + step in diff[i, j]:
                        adj[i] |= 1 << j
            for g in self._groups(adj, fixed):
                inside = [i for i in range(n) if g >> i & 1]
                outside = [j for j in range(n) if not g >> j & 1]
                t = 1
                while t <= self.reach and not any(
                    state[i] - state[j] + t * step in diff[i, j] for i in inside for j in outside
                ):
                    t += 1
                if t > self.reach:
                    yield g, e, None, None
                    continue
                for s in range(1, t):
                    new = list(state)
                    for i in inside:
                        new[i] += s * step
                    yield g, e, s, tuple(new)

    def first_separation(self, fixed: int = 0, monotone: bool = False, limit: int = 10**6):
        """Breadth first from the start; ``(path of (group, dir, steps), group, dir, states)``
        for the first separation (fewest moves), or ``(None, None, None, states)`` when the
        reachable states run out. ``monotone``: no piece may move along an axis in the direction
        opposite to one it moved in before (the state then includes the directions used)."""
        start = (tuple(0 for _ in range(self.n)), 0)
        parent: dict = {start: None}
        queue = deque([start])
        while queue:
            node = queue.popleft()
            state, used = node
            for g, e, t, new in self.moves(state, fixed):
                now = used
                if monotone:
                    if any(g >> i & 1 and used >> (6 * i + (e ^ 1)) & 1 for i in range(self.n)):
                        continue
                    for i in range(self.n):
                        if g >> i & 1:
                            now |= 1 << (6 * i + e)
                if t is None:
                    path = []
                    k = node
                    while parent[k] is not None:
                        k, mv = parent[k]
                        path.append(mv)
                    return path[::-1], g, e, len(parent)
                key = (new, now)
                if key not in parent:
                    parent[key] = (node, (g, e, t))
                    if len(parent) > limit:
                        raise RuntimeError(f"more than {limit} states")
                    queue.append(key)
        return None, None, None, len(parent)

    def placed(self, state: tuple[int, ...]) -> list[set[Voxel]]:
        out = []
        for p, off in zip(self.pieces, state, strict=True):
            d = _unpack(off)
            out.append({(c[0] + d[0], c[1] + d[1], c[2] + d[2]) for c in p})
        return out


def complete_disassembly(
    pieces: list[set[Voxel]], names: list[str], log: list[str], depth: int = 0
) -> bool:
    """Take the pieces apart completely: first separation (breadth first), then both sides
    again, trying the next separation when a side gets stuck. Appends one line per separation
    to ``log``; True when every piece comes out."""
    if len(pieces) < 2:
        return True
    search = Search(pieces)
    n = search.n
    start = tuple(0 for _ in range(n))
    parent: dict = {start: None}
    queue = deque([start])
    tried: set[int] = set()
    while queue:
        state = queue.popleft()
        for g, e, t, new in search.moves(state, 0):
            if t is not None:
                if new not in parent:
                    parent[new] = (state, (g, e, t))
                    queue.append(new)
                continue
            if g in tried:
                continue
            tried.add(g)
            path = []
            k = state
            while parent[k] is not None:
                k, mv = parent[k]
                path.append(mv)
            path.reverse()
            moved = search.placed(state)
            out = [i for i in range(n) if g >> i & 1]
            stay = [i for i in range(n) if not g >> i & 1]
            mark = len(log)
            words = [_move_text(mg, me, mt, names) for mg, me, mt in path]
            words.append(_move_text(g, e, None, names))
            count = len(path) + 1
            log.append("  " * depth + f"{count} move{'s' * (count > 1)}: " + " ".join(words))
            if complete_disassembly(
                [moved[i] for i in stay], [names[i] for i in stay], log, depth + 1
            ) and complete_disassembly(
                [moved[i] for i in out], [names[i] for i in out], log, depth + 1
            ):
                return True
            del log[mark:]
            if len(tried) >= 8:
                return False
    return False


def _move_text(g: int, e: int, t: int | None, names: list[str]) -> str:
    who = "".join(names[i] for i in range(len(names)) if g >> i & 1)
    return f"{who}{DIR_NAMES[e]}{'out' if t is None else t}"


def explore(search: Search, within=None, limit: int = 10**6):
    """Every state reachable without a separation (the fixed piece is piece 0) and, when given,
    without leaving the states where ``within(state)`` holds; every separation seen from them as
    ``(state, group, direction)``."""
    start = tuple(0 for _ in range(search.n))
    seen = {start}
    queue = deque([start])
    separations = []
    while queue:
        state = queue.popleft()
        for g, e, t, new in search.moves(state, 0):
            if t is None:
                separations.append((state, g, e))
            elif new not in seen and (within is None or within(new)):
                seen.add(new)
                if len(seen) > limit:
                    raise RuntimeError(f"more than {limit} states")
                queue.append(new)
    return seen, separations


# ---------------------------------------------------------------------------------------------
# Fig. 4: the cube puzzle

CUBE = (
    ("aahhj", "aahhj", "aahhj", "aahhj", "hhhhj"),  # z = 0
    ("K.jjj", "K.dhh", "KKK.c", "aagcc", "aaicj"),  # z = 1
    ("K.ddd", "b.did", "bK.id", "bAgid", "baiij"),  # z = 2
    ("K.dbb", "b.ebb", "f.eii", "fAggg", "fAijj"),  # z = 3
    ("ddddd", "bbbbb", "eeeef", "fffff", "fffjf"),  # z = 4
)
"""The 5 x 5 x 5 cube by layers, bottom (z = 0) first; in a layer the rows run from y = 4 (the
back face, where ``A``'s tunnel ends) to y = 0, x from 0 to 4; ``.`` is an empty cell. ``K`` is
the key that has to go back and forth, ``A`` the first piece out, ``a`` the base."""
CUBE_NAMES = "abcdefghijKA"


def cube_voxels() -> dict[str, set[Voxel]]:
    pieces: dict[str, set[Voxel]] = {name: set() for name in CUBE_NAMES}
    for z, layer in enumerate(CUBE):
        for row, line in enumerate(layer):
            y = len(layer) - 1 - row
            for x, ch in enumerate(line):
                if ch != ".":
                    pieces[ch].add((x, y, z))
    return pieces


def cube_parts() -> list[dict]:
    return [{"name": n, "boxes": merge_boxes(v)} for n, v in cube_voxels().items()]


def file_voxels(path: Path) -> tuple[list[str], list[set[Voxel]]]:
    """Names and voxel sets of the parts of an assembly file (integer boxes only)."""
    doc = json.loads(path.read_text())
    names = [p["name"] for p in doc["parts"]]
    pieces = [set().union(*(box_voxels(b) for b in p["boxes"])) for p in doc["parts"]]
    return names, pieces


# ---------------------------------------------------------------------------------------------
# the files

CUBE_NOTES = (
    "The paper's Fig. 4, a 12-part wooden cube puzzle whose disassembly is non-monotone "
    "('several parts must be shifted back and forth to remove other parts'). A 5 x 5 x 5 cube "
    "of twelve polycube pieces (9 cells empty). The key K slides 1 along x in its channel; A "
    "leaves only along +y, through a 1 x 1 tunnel to the back face; with K home, K's first "
    "tooth stands right in front of A's tooth, with K shifted its second tooth stands in A's "
    "tunnel 3 ahead of A. The only way out is K +x 1, A +y 2, K -x 1, A out (the planner: 4 "
    "moves, the last taking A out; until then only K, A and 1 unit of play of e move, 7 "
    "configurations);"
    " then d, K and b come out and the other pieces come apart one by one. 'make_paper.py "
    "--check-monotone' checks with its own voxel search that, for each of the 12 pieces held "
    "fixed, no monotone move sequence (no piece moving along an axis opposite to an earlier "
    "move of it) separates anything, while the unrestricted search takes the cube apart "
    "completely."
)
BOOK_NOTES = (
    "The paper's Fig. 1b bookcase, 17 parts, read as double-sided (the text's 'one half ... 11 "
    "parts instead of 17', 'front side only': 5 shared parts and 6 shelves a side): plinth (the "
    "base), two side panels in sliding joints of plinth and top, a back panel with a divider on "
    "both faces, a top, and 12 shelves (2 faces x 2 bays x 3 levels). Each shelf rests on two "
    "cleats, its rear ears under hold-downs and its notched ends around stops: it slides forward "
    "1, lifts 1 and slides out. Nothing leaves in fewer than 3 moves; the planner takes the 12 "
    "shelves out first, each that way, then lifts the back panel 1, slides the sides, back panel "
    "and top off the plinth together and takes them apart."
)
DESK_NOTES = (
    "The paper's Fig. 11 desk: one container part (desk body with two cabinets under one top, "
    "the base) and eight drawers, four per cabinet, each sliding on two splints with stops at "
    "the front and hold-downs over its heels at the back; a drawer's back panel reaches the "
    "bottom of the drawer above, whose front panel hangs down in front of it. "
)
DESK1_NOTES = DESK_NOTES + (
    "desk1 comes apart: every drawer is pulled out 1 (-y), lifted 1 (+z) and pulled out, the top "
    "drawers first ('make_paper.py --check-desks': a drawer is never lifted higher than the "
    "drawer above it and leaves only after it or with it). The reduced start D-node has only the "
    "8 container-drawer edges; with the pairs in contact (the drawers of a cabinet touch, as in "
    "the paper's Fig. 11b) its graph has 14, and the planner decouples at the container into the "
    "two cabinets of five parts."
)
DESK2_NOTES = DESK_NOTES + (
    "desk2 is desk1 with the back panels of the two top drawers heightened to the desk top: no "
    "drawer can ever be lifted, so none comes out, although each can be pulled out to its stops "
    "and pushed back (all 2^8 = 256 in/out combinations are reachable, the paper's 256 cells). "
    "Interlocked, proved by the exhaustive move search."
)


def write_all() -> None:
    write(
        "fig4-cube",
        cube_parts(),
        "a",
        {
            "method": "translational",
            "parts": 12,
            "verdict": "disassemblable",
            "notes": CUBE_NOTES,
        },
    )
    write(
        "fig1b-bookcase",
        book_parts(),
        "bottom",
        {
            "method": "translational",
            "parts": 17,
            "verdict": "disassemblable",
            "notes": BOOK_NOTES,
        },
    )
    for name, heightened, verdict, notes in (
        ("fig11-desk1", False, "disassemblable", DESK1_NOTES),
        ("fig11-desk2", True, "interlocked", DESK2_NOTES),
    ):
        write(
            name,
            desk_parts(heightened),
            "desk",
            {"method": "translational", "parts": 9, "verdict": verdict, "notes": notes},
        )


# ---------------------------------------------------------------------------------------------
# the checks


def check_monotone() -> bool:
    """The cube: a complete disassembly exists; no monotone sequence separates anything."""
    t0 = time.perf_counter()
    names, pieces = file_voxels(HERE / "fig4-cube.json")
    search = Search(pieces)
    path, g, e, states = search.first_separation(fixed=0)
    ok = path is not None
    if path is not None:
        words = [_move_text(mg, me, mt, names) for mg, me, mt in path]
        words.append(_move_text(g, e, None, names))
        print(
            f"unrestricted, {names[0]} fixed: first separation after {len(path) + 1} moves "
            f"({states} states): {' '.join(words)}"
        )
    log: list[str] = []
    whole = complete_disassembly(pieces, names, log)
    print(f"complete disassembly (unrestricted): {'found' if whole else 'NOT found'}")
    for line in log:
        print("  " + line)
    ok = ok and whole
    for fixed in range(len(pieces)):
        path, g, e, states = search.first_separation(fixed=fixed, monotone=True)
        if path is None:
            print(
                f"monotone, {names[fixed]} fixed: no separation; the search ends after "
                f"{states} states"
            )
        else:
            ok = False
            print(f"monotone, {names[fixed]} fixed: a separation after {len(path) + 1} moves")
    print(
        "=> no monotone complete disassembly exists (not even a first separation), whichever "
        "piece is held fixed"
        if ok
        else "=> CHECK FAILED"
    )
    print(f"({time.perf_counter() - t0:.2f} s)")
    return ok


def check_desks() -> bool:
    """One cabinet of each desk (the container cut to it, its four drawers): every state
    reachable with all four drawers in the cabinet (pulled out at most 1, to the stops).

    desk2: the 2^4 in/out combinations and nothing else (no drawer is ever lifted), no separation.
    desk1: a drawer is never lifted higher than the drawer above it, and a group of drawers that
    can leave holds, with each drawer, the drawer above it.
    """
    ok = True
    for name in ("fig11-desk1", "fig11-desk2"):
        t0 = time.perf_counter()
        names, pieces = file_voxels(HERE / f"{name}.json")
        keep = [0] + [i for i, n in enumerate(names) if n.startswith("L")]
        cut = [{c for c in pieces[0] if c[0] < 8}] + [pieces[i] for i in keep[1:]]
        search = Search(cut)

        def in_cabinet(state: tuple[int, ...]) -> bool:
            return all(_unpack(v)[1] >= -1 for v in state)

        seen, seps = explore(search, in_cabinet)
        lifts = [[_unpack(s[i])[2] for i in range(1, 5)] for s in seen]
        monotone_lifts = all(h[k] <= h[k + 1] for h in lifts for k in range(3))
        ever = sorted({k + 1 for h in lifts for k in range(4) if h[k] > 0})
        leaving = sorted(
            {tuple(names[keep[i]] for i in range(5) if g >> i & 1) for _, g, _ in seps}
        )
        print(
            f"{name}, left cabinet: {len(seen)} states with the drawers in the cabinet "
            f"({time.perf_counter() - t0:.1f} s); drawers ever lifted: {ever or 'none'}; "
            f"lift below <= lift above everywhere: {monotone_lifts}; "
            f"groups that can leave: {leaving or 'none'}"
        )
        if name.endswith("desk2"):
            ok = ok and not seps and not ever and len(seen) == 16
        else:
            ok = ok and monotone_lifts and bool(seps)
            ok = ok and all(
                all(f"L{k + 1}" in grp for k in range(4) if f"L{k}" in grp) for grp in leaving
            )
    print("=> desk checks hold" if ok else "=> CHECK FAILED")
    return ok


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--check-monotone", action="store_true", help="check the cube's non-monotonicity"
    )
    parser.add_argument("--check-desks", action="store_true", help="check the desks' drawers")
    args = parser.parse_args(argv)
    if not (args.check_monotone or args.check_desks):
        write_all()
        print(f"wrote {', '.join(sorted(p.name for p in HERE.glob('fig*.json')))}")
        return 0
    ok = True
    if args.check_monotone:
        ok = check_monotone() and ok
    if args.check_desks:
        ok = check_desks() and ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
