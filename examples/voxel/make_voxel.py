"""Generate voxel (unit-cube) test puzzles whose first separation needs 5-25 BurrTools moves.

Run from the repository root::

    .venv/bin/python examples/voxel/make_voxel.py             # search (fixed seeds), write files
    .venv/bin/python examples/voxel/make_voxel.py --verify    # recount the files by brute force
    .venv/bin/python examples/voxel/make_voxel.py --check F   # moves of a BurrTools .xmpuzzle
    .venv/bin/python examples/voxel/make_voxel.py --only 3 --seeds 0 8 -v  # try seeds for SPECS[3]

Self-contained (numpy and the standard library only; nothing of ``assemblyplan`` is imported).

The move model is BurrTools' (see ``README.md`` beside this file): a state is the integer offset
of every piece, the base (piece 0) fixed at the origin. One move slides one nonempty set of
non-base pieces by ``k >= 1`` whole units along one of the six axis directions, every unit step
collision-free (a set holding the base is the same as its complement sliding the other way). The
first separation is the first move that slides a set away to infinity. ``burr_moves`` counts the
moves up to and including that removing move, as BurrTools' "level" does (its separation lists
``states - 1`` moves, the last state holding the removed pieces at +-20000/30000): a piece that can
be pulled out at once has 1 move. The breadth-first search finds the fewest.
"""

from __future__ import annotations

import argparse
import contextlib
import gzip
import json
import os
import random
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
INF = 1 << 30
# direction index d = 2 * axis + (0 for +, 1 for -)
DIRS = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
DIR_NAMES = ["+x", "-x", "+y", "-y", "+z", "-z"]
Voxel = tuple[int, int, int]


# ---------------------------------------------------------------------------------------------
# the move search


class PairTable:
    """Free sliding distances of piece A relative to piece B, by relative offset.

    ``A`` and ``B`` are voxel sets in their start frames; ``r = off_A - off_B``. Piece A shifted
    by ``r + t e`` meets B iff ``r + t e`` is a difference ``b - a`` of voxels, so the table keeps
    the set of differences and walks along each axis within its extent.
    """

    __slots__ = ("cache", "diff", "hi", "lo")

    def __init__(self, a: set[Voxel], b: set[Voxel]) -> None:
        self.diff = {(bx - ax, by - ay, bz - az) for ax, ay, az in a for bx, by, bz in b}
        self.lo = [min(d[k] for d in self.diff) for k in range(3)]
        self.hi = [max(d[k] for d in self.diff) for k in range(3)]
        self.cache: dict[tuple[int, int, int], tuple[int, ...] | None] = {}

    def dist(self, r: tuple[int, int, int]) -> tuple[int, ...] | None:
        """Six free distances of A (``+x, -x, +y, -y, +z, -z``), or None when A and B overlap."""
        got = self.cache.get(r, False)
        if got is not False:
            return got  # type: ignore[return-value]
        diff = self.diff
        if r in diff:
            self.cache[r] = None
            return None
        out: list[int] = []
        for axis in range(3):
            q = list(r)
            v = r[axis]
            res = INF
            for w in range(v + 1, self.hi[axis] + 1):
                q[axis] = w
                if tuple(q) in diff:
                    res = w - v - 1
                    break
            out.append(res)
            res = INF
            for w in range(v - 1, self.lo[axis] - 1, -1):
                q[axis] = w
                if tuple(q) in diff:
                    res = v - w - 1
                    break
            out.append(res)
        res_t = tuple(out)
        self.cache[r] = res_t
        return res_t


_TABLES: dict[tuple[frozenset, frozenset], PairTable] = {}


def pair_table(a: frozenset, b: frozenset) -> PairTable:
    """A :class:`PairTable`, shared between searches on the same two voxel sets."""
    key = (a, b)
    t = _TABLES.get(key)
    if t is None:
        if len(_TABLES) > 20000:
            _TABLES.clear()
        t = _TABLES[key] = PairTable(a, b)
    return t


class SearchResult:
    """The outcome of :func:`first_separation`.

    ``status``: ``"separated"`` (``moves`` is the BurrTools move count, removal included),
    ``"stuck"`` (every reachable state within the bounds explored, no separation) or ``"capped"``
    (``max_states`` reached: no answer). ``states`` is the number of distinct states at move
    distance ``<= moves - 1`` (the BFS levels searched; independent of the order of expansion)
    or, when not separated, all states seen. ``path`` is the list of states from the start to the
    state the removing move leaves from, ``steps`` the moves between them, ``split`` the removed
    set (bitmask over the pieces) and ``direction`` its direction index.
    """

    def __init__(
        self,
        status,
        moves=None,
        states=0,
        path=None,
        steps=None,
        split=None,
        direction=None,
        pruned=False,
    ):
        self.status = status
        self.moves = moves
        self.states = states
        self.path = path or []
        self.steps = steps or []
        self.split = split
        self.direction = direction
        self.pruned = pruned

    def __repr__(self) -> str:
        return f"SearchResult({self.status}, moves={self.moves}, states={self.states})"


class Mover:
    """The BurrTools moves of one puzzle: the successors of a state (``pieces[0]`` fixed).

    A state is the flat tuple of the pieces' offsets (``3 n`` integers, the base's zero).
    Offsets are kept within the puzzle's size plus ``margin`` of the start on every axis; a
    successor outside is dropped and ``pruned`` set.
    """

    def __init__(self, pieces: list[set[Voxel]], margin: int = 2) -> None:
        n = self.n = len(pieces)
        allv = np.array([v for p in pieces for v in p])
        size = (allv.max(axis=0) - allv.min(axis=0) + 1).tolist()
        self.bound = [s + margin for s in size]
        fs = [frozenset(p) for p in pieces]
        self.tables = {(j, i): pair_table(fs[j], fs[i]) for j in range(n) for i in range(j + 1, n)}
        self.pairs = sorted(self.tables)
        self.pruned = False

    def expand(self, state: tuple[int, ...]):
        """``(split, direction, [])`` if a set can leave to infinity, else ``(None, None, moves)``.

        ``moves`` lists ``(new_state, (set bitmask, direction, units))`` for every set that can
        slide, every distance it can slide.
        """
        n = self.n
        full = (1 << n) - 1
        bound = self.bound
        # free distances dd[d][j][i]: piece j sliding along d relative to piece i
        dd = [[[INF] * n for _ in range(n)] for _ in range(6)]
        for j, i in self.pairs:
            r = (
                state[3 * j] - state[3 * i],
                state[3 * j + 1] - state[3 * i + 1],
                state[3 * j + 2] - state[3 * i + 2],
            )
            t = self.tables[(j, i)].dist(r)
            if t is None:
                raise AssertionError(f"pieces {j} and {i} overlap in a reached state")
            for d in range(6):
                dd[d][j][i] = t[d]
                dd[d ^ 1][i][j] = t[d]
        out = []
        for d in range(6):
            D = dd[d]
            blk = [0] * n
            for j in range(n):
                row = D[j]
                m = 0
                for i in range(n):
                    if i != j and row[i] == 0:
                        m |= 1 << i
                blk[j] = m
            # closed sets (a moving piece takes every piece it pushes): unions of closures
            closures = []
            for j in range(1, n):
                c = 1 << j
                todo = c
                while todo:
                    low = todo & -todo
                    todo ^= low
                    k = low.bit_length() - 1
                    add = blk[k] & ~c
                    c |= add
                    todo |= add
                if not c & 1 and c not in closures:
                    closures.append(c)
            sets = {0}
            for c in closures:
                sets |= {s | c for s in sets}
            sets.discard(0)
            axis, sign = d >> 1, (1 if d % 2 == 0 else -1)
            for s in sorted(sets):
                rest = full & ~s
                kmax = INF
                members = [j for j in range(n) if s >> j & 1]
                others = [i for i in range(n) if rest >> i & 1]
                for j in members:
                    row = D[j]
                    for i in others:
                        if row[i] < kmax:
                            kmax = row[i]
                if kmax >= INF:
                    return s, d, []
                for k in range(1, kmax + 1):
                    new = list(state)
                    ok = True
                    for j in members:
                        v = new[3 * j + axis] + sign * k
                        if abs(v) > bound[axis]:
                            ok = False
                            break
                        new[3 * j + axis] = v
                    if not ok:
                        self.pruned = True
                        break
                    out.append((tuple(new), (s, d, k)))
        return None, None, out


def first_separation(
    pieces: list[set[Voxel]],
    max_states: int = 300_000,
    margin: int = 2,
    max_moves: int | None = None,
) -> SearchResult:
    """Breadth-first search for the fewest BurrTools moves to the first separation.

    ``pieces[0]`` is the base (fixed). Offsets of the other pieces are kept within the bounding
    box of the puzzle's size plus ``margin`` on every side (a state outside is pruned, and
    ``pruned`` reports that it happened); ``max_states`` caps the number of states; the search
    also stops (status ``"capped"``) past ``max_moves`` levels when that is given.
    """
    mover = Mover(pieces, margin)
    start = (0,) * (3 * mover.n)
    parent: dict = {start: None}
    frontier = [start]
    depth = 0
    while frontier:
        if max_moves is not None and depth >= max_moves:
            return SearchResult("capped", states=len(parent), pruned=mover.pruned)
        seen_before_level = len(parent)
        nxt: list[tuple[int, ...]] = []
        for state in frontier:
            split, d, moves = mover.expand(state)
            if split is not None:
                path, steps = _trace(parent, state)
                return SearchResult(
                    "separated",
                    moves=depth + 1,
                    states=seen_before_level,
                    path=path,
                    steps=steps,
                    split=split,
                    direction=d,
                    pruned=mover.pruned,
                )
            for tn, step in moves:
                if tn not in parent:
                    parent[tn] = (state, step)
                    nxt.append(tn)
                    if len(parent) >= max_states:
                        return SearchResult("capped", states=len(parent), pruned=mover.pruned)
        frontier = nxt
        depth += 1
    return SearchResult("stuck", states=len(parent), pruned=mover.pruned)


def deepest_start(
    pieces: list[set[Voxel]], max_states: int = 100_000, margin: int = 2, inside: bool = False
):
    """The state of the start's component farthest (in moves) from any separation.

    Explores every state reachable without separating (a state from which some set can leave
    is a goal and is not expanded); then a breadth-first search from all goals at once over the
    reversed (= the same: every move can be undone) edges gives each state its move count.
    With ``inside`` only states with every piece inside the base's bounding box are candidates
    (a cage puzzle then starts with nothing poking out of the cage).
    Returns ``(level, state, component size, status)``: ``level`` is the BurrTools move count of
    the first separation from ``state`` (0 when no candidate reaches a goal), status ``"ok"``,
    ``"stuck"`` or ``"capped"``.
    """
    mover = Mover(pieces, margin)
    start = (0,) * (3 * mover.n)
    index = {start: 0}
    states = [start]
    adj: list[list[int]] = [[]]
    goal: list[int] = []
    k = 0
    while k < len(states):
        split, _, moves = mover.expand(states[k])
        if split is not None:
            goal.append(k)
        else:
            for tn, _ in moves:
                m = index.get(tn)
                if m is None:
                    m = index[tn] = len(states)
                    states.append(tn)
                    adj.append([])
                    if len(states) >= max_states:
                        return 0, start, len(states), "capped"
                adj[k].append(m)
                adj[m].append(k)
        k += 1
    if not goal:
        return 0, start, len(states), "stuck"
    dist = [-1] * len(states)
    frontier = goal
    for g in goal:
        dist[g] = 0
    level = 0
    while frontier:
        nxt = []
        for u in frontier:
            for w in adj[u]:
                if dist[w] < 0:
                    dist[w] = level + 1
                    nxt.append(w)
        frontier = nxt
        level += 1
    ok = range(len(states))
    if inside:
        lo = [min(v[k] for v in pieces[0]) for k in range(3)]
        hi = [max(v[k] for v in pieces[0]) for k in range(3)]
        boxes = [
            ([min(v[k] for v in p) for k in range(3)], [max(v[k] for v in p) for k in range(3)])
            for p in pieces
        ]

        def within(st: tuple[int, ...]) -> bool:
            for j, (plo, phi) in enumerate(boxes):
                for k in range(3):
                    o = st[3 * j + k]
                    if plo[k] + o < lo[k] or phi[k] + o > hi[k]:
                        return False
            return True

        ok = [k for k in ok if dist[k] >= 0 and within(states[k])]
        if not ok:
            return 0, start, len(states), "ok"
    # deterministic: the first-found of the farthest states
    far = max(ok, key=lambda k: (dist[k], -k))
    if dist[far] < 0:
        return 0, start, len(states), "ok"
    return dist[far] + 1, states[far], len(states), "ok"


def _trace(parent, state):
    path = [state]
    steps = []
    while parent[path[-1]] is not None:
        prev, step = parent[path[-1]]
        steps.append(step)
        path.append(prev)
    path.reverse()
    steps.reverse()
    return path, steps


def place(pieces: list[set[Voxel]], state: tuple[int, ...]) -> list[set[Voxel]]:
    """The pieces moved by the offsets of ``state``."""
    out = []
    for j, p in enumerate(pieces):
        ox, oy, oz = state[3 * j : 3 * j + 3]
        out.append({(x + ox, y + oy, z + oz) for x, y, z in p})
    return out


def full_disassembly(pieces: list[set[Voxel]], max_states: int = 300_000, first=None):
    """BurrTools-style complete disassembly (first separation, then each side, no backtracking).

    Returns ``(ok, levels, states)``: ``ok`` is True when every subassembly comes apart, ``levels``
    the move counts of the separations in prefix order (the side holding the base first), and
    ``states`` the states searched in all. ``ok`` is None when a search was capped.
    """
    if len(pieces) < 2:
        return True, [], 0
    res = first or first_separation(pieces, max_states=max_states)
    if res.status != "separated":
        return (None if res.status == "capped" else False), [], res.states
    placed = place(pieces, res.path[-1])
    moved = [p for j, p in enumerate(placed) if res.split >> j & 1]
    kept = [p for j, p in enumerate(placed) if not res.split >> j & 1]
    levels = [res.moves]
    total = res.states
    for side in (kept, moved):
        ok, lv, st = full_disassembly(side, max_states)
        total += st
        if ok is not True:
            return ok, levels + lv, total
        levels += lv
    return True, levels, total


# ---------------------------------------------------------------------------------------------
# boxes


def merge_boxes(vox: set[Voxel]) -> list[list[int]]:
    """Cover a voxel set by disjoint boxes ``[x0, y0, z0, x1, y1, z1]`` (greedy maximal boxes).

    Voxels are taken in (z, y, x) order; from the first uncovered one a box is grown along x as
    far as possible, then along y while whole rows are free, then along z while whole layers are.
    """
    left = set(vox)
    boxes = []
    for v in sorted(vox, key=lambda p: (p[2], p[1], p[0])):
        if v not in left:
            continue
        x0, y0, z0 = v
        x1 = x0 + 1
        while (x1, y0, z0) in left:
            x1 += 1
        y1 = y0 + 1
        while all((x, y1, z0) in left for x in range(x0, x1)):
            y1 += 1
        z1 = z0 + 1
        while all((x, y, z1) in left for x in range(x0, x1) for y in range(y0, y1)):
            z1 += 1
        for x in range(x0, x1):
            for y in range(y0, y1):
                for z in range(z0, z1):
                    left.discard((x, y, z))
        boxes.append([x0, y0, z0, x1, y1, z1])
    return boxes


# ---------------------------------------------------------------------------------------------
# BurrTools files (for checking the move count against BurrTools' stored disassemblies)


ORIENTATIONS = Path(
    os.environ.get("ASSEMBLYPLAN_BURR_ORIENTATIONS", "burrtools-orientations.json")
)


def read_xmpuzzle(path: str | Path, orientations: Path = ORIENTATIONS):
    """Pieces (voxel sets, placed as in the first stored assembly) and the stored root moves.

    Only the first problem and its first solution are read; groups are ignored. ``orientations``
    is the table of BurrTools' 48 orientation matrices (``burrtools-orientations.json``).
    """
    raw = Path(path).read_bytes()
    with contextlib.suppress(OSError):
        raw = gzip.decompress(raw)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    root = ET.fromstring(text)
    orient = json.loads(Path(orientations).read_text())
    mats = [np.array(m) for m in orient["matrices"]]
    shapes = []
    for v in root.find("shapes").findall("voxel"):
        X, Y = int(v.get("x")), int(v.get("y"))
        hot = np.array([int(v.get(k, 0)) for k in ("hx", "hy", "hz")])
        cells = []
        i = 0
        for ch in v.text or "":
            if ch in "#+_":
                if ch == "#":
                    cells.append((i % X, (i // X) % Y, i // (X * Y)))
                i += 1
        shapes.append((np.array(cells).reshape(-1, 3), hot))
    prob = root.find("problems").find("problem")
    ids = []
    for s in prob.find("shapes").findall("shape"):
        cnt = int(s.get("count") or s.get("max"))
        ids += [int(s.get("id"))] * cnt
    sol = prob.find("solutions").find("solution")
    nums = [int(t) for t in sol.find("assembly").text.split()]
    pieces = []
    for k, sid in enumerate(ids):
        x, y, z, t = nums[4 * k : 4 * k + 4]
        cells, hot = shapes[sid]
        placed = (mats[t] @ (cells - hot).T).T + np.array([x, y, z])
        pieces.append({tuple(int(c) for c in row) for row in placed})
    sep = sol.find("separation")
    stored = None
    if sep is not None:
        stored = len(sep.findall("state")) - 1
    return pieces, stored


# ---------------------------------------------------------------------------------------------
# generation

NEIGH = DIRS
BASE = 99  # the label of a free cell given to the base


def connected(vox: set[Voxel]) -> bool:
    """Whether the voxel set is face-connected (the empty set is not)."""
    if not vox:
        return False
    start = next(iter(vox))
    seen = {start}
    todo = [start]
    while todo:
        x, y, z = todo.pop()
        for dx, dy, dz in NEIGH:
            w = (x + dx, y + dy, z + dz)
            if w in vox and w not in seen:
                seen.add(w)
                todo.append(w)
    return len(seen) == len(vox)


def box_voxels(x0, y0, z0, x1, y1, z1) -> set[Voxel]:
    return {(x, y, z) for x in range(x0, x1) for y in range(y0, y1) for z in range(z0, z1)}


class Design:
    """A puzzle being searched: labels (0 empty, 1..p a piece) on the free cells.

    ``base`` is a fixed piece put first (a cage), or empty when piece 1 is the base (a burr).
    ``fixed`` maps cells that always belong to a piece (burr stick ends) to its label. A free
    cell takes any label of ``allowed[cell]`` when given (0 included), otherwise 0 or the label
    of a face neighbour; with ``grow_base`` the base's label :data:`BASE` is one of them (the
    cage grows into the cavity, making a maze).
    """

    def __init__(
        self,
        base: set[Voxel],
        cells: list[Voxel],
        labels: dict[Voxel, int],
        p: int,
        min_size: int = 2,
        max_empty: int = 999,
        min_empty: int = 0,
        fixed: dict[Voxel, int] | None = None,
        allowed: dict[Voxel, tuple[int, ...]] | None = None,
        grow_base: bool = False,
        max_base_cells: int = 0,
        windows: list[tuple[int, set[tuple[int, int]]]] | None = None,
    ) -> None:
        self.windows = windows or []
        self.grow_base = grow_base
        self.max_base_cells = max_base_cells
        self.base = base
        self.cells = cells
        self.labels = labels
        self.p = p
        self.min_size = min_size
        self.max_empty = max_empty
        self.min_empty = min_empty
        self.fixed = fixed or {}
        self.allowed = allowed

    def pieces(self) -> list[set[Voxel]]:
        out: list[set[Voxel]] = [set() for _ in range(self.p + 1)]
        for v, lab in self.fixed.items():
            out[lab].add(v)
        base = set(self.base)
        for v, lab in self.labels.items():
            if lab == BASE:
                base.add(v)
            elif lab:
                out[lab].add(v)
        if self.base:
            out[0] = base
            return out
        return out[1:]

    def valid(self) -> bool:
        ps = self.pieces()
        movable = ps[1:] if self.base else ps
        if not all(len(q) >= self.min_size and connected(q) for q in movable):
            return False
        if self.windows and not all(self.passable(q) for q in movable):
            return False
        empty = sum(1 for v in self.cells if self.labels[v] == 0)
        if not self.min_empty <= empty <= self.max_empty:
            return False
        if self.grow_base:
            grown = sum(1 for v in self.cells if self.labels[v] == BASE)
            return grown <= self.max_base_cells and connected(ps[0])
        return True

    def passable(self, q: set[Voxel]) -> bool:
        """Whether the piece's shadow along some window's axis fits in that window."""
        for axis, cells in self.windows:
            o1, o2 = [k for k in range(3) if k != axis]
            shadow = {(v[o1], v[o2]) for v in q}
            a0 = min(c[0] for c in shadow)
            b0 = min(c[1] for c in shadow)
            for wa, wb in cells:
                if all((wa + a - a0, wb + b - b0) in cells for a, b in shadow):
                    return True
        return False

    def options(self, v: Voxel) -> list[int]:
        old = self.labels[v]
        if self.allowed is not None:
            return [lab for lab in self.allowed[v] if lab != old]
        x, y, z = v
        opts = {0}
        for dx, dy, dz in NEIGH:
            w = (x + dx, y + dy, z + dz)
            lab = self.labels.get(w, self.fixed.get(w))
            if lab and lab != BASE:
                opts.add(lab)
            elif self.grow_base and (lab == BASE or w in self.base):
                opts.add(BASE)
        opts.discard(old)
        return sorted(opts)

    def mutate(self, rng: random.Random):
        """Relabel one free cell (keeping every piece connected); returns an undo record."""
        for _ in range(200):
            v = rng.choice(self.cells)
            opts = self.options(v)
            if not opts:
                continue
            old = self.labels[v]
            self.labels[v] = rng.choice(opts)
            if self.valid():
                return (v, old)
            self.labels[v] = old
        return None

    def undo(self, rec) -> None:
        v, old = rec
        self.labels[v] = old


def climb(
    design: Design,
    rng: random.Random,
    lo: int,
    hi: int,
    iters: int,
    max_states: int,
    deepest: bool = True,
    check_each: bool = True,
    inside: bool = True,
    log=None,
):
    """Hill climbing on the move count of the first separation.

    With ``deepest`` the score of a design is the move count from the state of its component
    farthest from any separation (:func:`deepest_start`; with ``inside`` only states with every
    piece inside the base's bounding box count), otherwise from the design's own placement
    (:func:`first_separation`); it is 0 when no separation is reachable or more than
    ``max_states`` states were needed. A score in ``lo..hi`` (and, with ``check_each``, any
    score above the current one) counts only when the puzzle also comes apart completely from
    that start (:func:`full_disassembly`), else it is 0. A mutation that lowers the score is
    undone (but kept with probability 0.02, to leave plateaus); equal scores are kept (neutral
    drift); scores above ``hi`` are undone. Stops at the first design whose score is in
    ``lo..hi``; returns ``(pieces, iterations)`` with the pieces placed at that start, or None
    after ``iters`` mutations.
    """

    def score(d: Design):
        pieces = d.pieces()
        if deepest:
            level, state, size, _ = deepest_start(pieces, max_states, inside=inside)
        else:
            res = first_separation(pieces, max_states=max_states)
            level = res.moves if res.status == "separated" else 0
            state, size = (0,) * (3 * len(pieces)), res.states
        if (level and lo <= level <= hi) or (check_each and level > key[0]):
            ok, _, _ = full_disassembly(place(pieces, state), max_states)
            if ok is not True:
                level = 0
        return (level, -size), state

    key = (0, 0)
    key, state = score(design)
    best = key[0]
    for it in range(iters):
        if lo <= key[0] <= hi:
            return place(design.pieces(), state), it
        rec = design.mutate(rng)
        if rec is None:
            return None
        k2, s2 = score(design)
        if k2[0] > hi or (k2[0] < key[0] and rng.random() >= 0.02):
            design.undo(rec)
            continue
        key, state = k2, s2
        if key[0] > best:
            best = key[0]
            if log:
                log(f"    it {it}: {key[0]} moves, {-key[1]} states")
    return None


def grow(cells: list[Voxel], p: int, filled: int, rng: random.Random, ok=None) -> dict[Voxel, int]:
    """Random connected polycubes: p seeds grown one neighbouring cell at a time.

    ``ok(voxels)``, when given, must hold for every grown piece; growth stops early when no
    piece can grow (after 50 fruitless tries in a row).
    """
    cellset = set(cells)
    labels = dict.fromkeys(cells, 0)
    for lab, v in enumerate(rng.sample(cells, p), start=1):
        labels[v] = lab
    count = p
    fails = 0
    while count < filled and fails < 50:
        lab = rng.randint(1, p)
        piece = {v for v, l2 in labels.items() if l2 == lab}
        front = sorted(
            {(x + dx, y + dy, z + dz) for (x, y, z) in piece for dx, dy, dz in NEIGH} & cellset
        )
        front = [w for w in front if labels[w] == 0]
        if not front:
            fails += 1
            continue
        w = rng.choice(front)
        if ok is not None and not ok(piece | {w}):
            fails += 1
            continue
        labels[w] = lab
        count += 1
        fails = 0
    return labels


def cage(cavity: tuple[int, int, int], openings: list[set[Voxel]]):
    """A box with walls 1 thick around a cavity at (1..cx, 1..cy, 1..cz), minus the openings."""
    cx, cy, cz = cavity
    shell = box_voxels(0, 0, 0, cx + 2, cy + 2, cz + 2)
    shell -= box_voxels(1, 1, 1, cx + 1, cy + 1, cz + 1)
    for o in openings:
        shell -= o
    cells = sorted(box_voxels(1, 1, 1, cx + 1, cy + 1, cz + 1))
    return shell, cells


def burr_regions(length: int = 6) -> list[set[Voxel]]:
    """The six stick regions of a 6-piece burr (2 x 2 x length sticks, three parallel pairs)."""
    L = length
    c = L // 2 - 1  # the pairs meet around the centre
    regs = []
    for axis in range(3):
        a1, a2 = (axis + 1) % 3, (axis + 2) % 3
        for half in (0, 1):
            lo = [0, 0, 0]
            hi = [0, 0, 0]
            lo[axis], hi[axis] = 0, L
            lo[a1], hi[a1] = c, c + 2
            lo[a2], hi[a2] = c - 1 + 2 * half, c + 1 + 2 * half
            regs.append(box_voxels(*lo, *hi))
    return regs


def burr_design(rng: random.Random, length: int = 6, keep: float = 0.6) -> Design:
    """A random 6-piece burr: each contested cell goes to one of its sticks or stays empty."""
    regs = burr_regions(length)
    owners: dict[Voxel, list[int]] = {}
    for lab, r in enumerate(regs, start=1):
        for v in r:
            owners.setdefault(v, []).append(lab)
    fixed = {v: o[0] for v, o in owners.items() if len(o) == 1}
    cells = sorted(v for v, o in owners.items() if len(o) > 1)
    allowed = {v: tuple([0] + owners[v]) for v in cells}
    while True:
        labels = {v: (rng.choice(owners[v]) if rng.random() < keep else 0) for v in cells}
        d = Design(set(), cells, labels, 6, min_size=1, fixed=fixed, allowed=allowed)
        if d.valid():
            return d


def window(axis: int, at: int, lo: tuple[int, int], hi: tuple[int, int]) -> set[Voxel]:
    """Wall cells to cut out: coordinate ``axis`` = ``at``, the other two in ``[lo, hi)``."""
    o1, o2 = [k for k in range(3) if k != axis]
    out = set()
    for a in range(lo[0], hi[0]):
        for b in range(lo[1], hi[1]):
            v = [0, 0, 0]
            v[axis], v[o1], v[o2] = at, a, b
            out.add((v[0], v[1], v[2]))
    return out


# The puzzles: each is one hill climb with a fixed seed (see README.md). ``moves`` is the range
# of BurrTools move counts accepted; the climb stops at the first design in it.
W_PX3 = [(0, 4, (1, 1), (3, 3))]  # 2 x 2 windows in the walls of a 3 x 3 x 3 cavity
W_MX3 = [(0, 0, (1, 1), (3, 3))]
W_MY3 = [(1, 0, (1, 1), (3, 3))]
W_PZ3 = [(2, 4, (1, 1), (3, 3))]
W_PX4 = [(0, 5, (1, 1), (3, 3))]  # in the +x wall of a cavity 4 long in x
W_PZ4 = [(2, 4, (2, 2), (4, 4))]  # in the top of a 4 x 4 x 3 cavity

# ``empty``: (cells left empty by the growth, fewest and most empty cells a mutation may leave);
# ``strict``: regrow until at most that many are empty (else growth may stop earlier).
# fmt: off
SPECS = [
    # cage + 2 pieces; the cage may grow up to ``base`` cells into the cavity (a maze)
    {"kind": "cage", "cavity": (3, 3, 3), "p": 2, "windows": W_PX3, "empty": (8, 2, 9),
     "base": 6, "seed": 2, "moves": (5, 6), "iters": 20000},
    {"kind": "cage", "cavity": (3, 3, 3), "p": 2, "windows": W_PZ3, "empty": (10, 2, 12),
     "base": 6, "seed": 2, "moves": (10, 13), "iters": 20000, "strict": False},
    # cage + 3 pieces
    {"kind": "cage", "cavity": (3, 3, 3), "p": 3, "windows": W_MY3, "empty": (8, 2, 9),
     "seed": 0, "moves": (8, 8), "iters": 20000},
    {"kind": "cage", "cavity": (3, 3, 3), "p": 3, "windows": W_PX3, "empty": (8, 2, 9),
     "seed": 0, "moves": (14, 18), "iters": 20000, "check_each": False, "strict": False},
    # cage + 4 pieces
    {"kind": "cage", "cavity": (3, 3, 3), "p": 4, "windows": W_MX3, "empty": (8, 2, 9),
     "seed": 0, "moves": (12, 12), "iters": 20000},
    {"kind": "cage", "cavity": (3, 3, 3), "p": 4, "windows": W_PX3, "empty": (8, 2, 9),
     "seed": 1, "moves": (13, 16), "iters": 20000},
    # 6-piece burrs, scored from the neat assembly
    {"kind": "burr", "length": 6, "seed": 0, "moves": (6, 7), "iters": 10000,
     "deepest": False, "check_each": False},
    {"kind": "burr", "length": 8, "seed": 2, "moves": (7, 10), "iters": 10000,
     "deepest": False, "check_each": False},
    # cage + 5 pieces
    {"kind": "cage", "cavity": (4, 3, 3), "p": 5, "windows": W_PX4, "empty": (9, 2, 10),
     "seed": 1, "moves": (10, 10), "iters": 15000},
    {"kind": "cage", "cavity": (4, 3, 3), "p": 5, "windows": W_PX4, "empty": (9, 2, 10),
     "seed": 2, "moves": (22, 25), "iters": 15000, "strict": False},
    # cage + 6 pieces
    {"kind": "cage", "cavity": (4, 4, 3), "p": 6, "windows": W_PX4, "empty": (10, 3, 11),
     "seed": 1, "moves": (7, 7), "iters": 6000, "max_states": 10000},
    {"kind": "cage", "cavity": (4, 4, 3), "p": 6, "windows": W_PX4, "empty": (10, 3, 11),
     "seed": 5, "moves": (14, 20), "iters": 15000, "max_states": 10000},
    # cage + 7 pieces
    {"kind": "cage", "cavity": (4, 4, 3), "p": 7, "windows": W_PZ4, "empty": (9, 3, 10),
     "seed": 0, "moves": (6, 8), "iters": 6000, "max_states": 10000},
    {"kind": "cage", "cavity": (4, 4, 3), "p": 7, "windows": W_PX4, "empty": (9, 3, 10),
     "seed": 3, "moves": (16, 20), "iters": 15000, "max_states": 10000},
]
# fmt: on

BURR_NAMES = ["x1", "x2", "y1", "y2", "z1", "z2"]


def build(spec: dict, rng: random.Random) -> tuple[Design, list[str], str]:
    """The start design of a spec, the piece names and a description."""
    if spec["kind"] == "burr":
        L = spec["length"]
        d = burr_design(rng, length=L, keep=spec.get("keep", 0.7))
        return (
            d,
            BURR_NAMES,
            (
                f"a 6-piece burr of 2 x 2 x {L} sticks (three parallel pairs "
                "along x, y and z) with random notches"
            ),
        )
    cav = spec["cavity"]
    wins = [window(*w) for w in spec["windows"]]
    shell, cells = cage(cav, wins)
    p = spec["p"]
    empty0, emin, emax = spec["empty"]
    base = spec.get("base", 0)
    shadows = []
    for w, (axis, _, _, _) in zip(wins, spec["windows"], strict=True):
        o1, o2 = [k for k in range(3) if k != axis]
        shadows.append((axis, {(v[o1], v[o2]) for v in w}))
    d = Design(
        shell,
        cells,
        {},
        p,
        min_size=spec.get("min_size", 3),
        min_empty=emin,
        max_empty=emax,
        grow_base=base > 0,
        max_base_cells=base,
        windows=shadows,
    )
    for _ in range(1000):  # grow until the cavity is as full as asked
        d.labels = grow(cells, p, len(cells) - empty0, rng, ok=d.passable)
        if sum(1 for v in cells if d.labels[v] == 0) <= emax or not spec.get("strict", True):
            break
    else:
        raise RuntimeError("cannot fill the cavity with passable pieces")
    d.max_empty = max(emax, sum(1 for v in cells if d.labels[v] == 0))
    cx, cy, cz = cav
    wtxt = []
    for axis, at, lo, hi in spec["windows"]:
        side = "+-"[at == 0] + "xyz"[axis]
        wtxt.append(f"a {hi[0] - lo[0]} x {hi[1] - lo[1]} window in the {side} wall")
    text = (
        f"a cage {cx + 2} x {cy + 2} x {cz + 2} around a {cx} x {cy} x {cz} cavity with "
        + " and ".join(wtxt)
        + f", {p} polycubes inside"
    )
    if base:
        text += f" (the cage may grow up to {base} cells into the cavity)"
    names = ["cage"] + [chr(ord("A") + k) for k in range(p)]
    return d, names, text


def describe_moves(res: SearchResult, names: list[str]) -> str:
    """``A+x1 BC-z2 ... A+x out``: the move sequence of a first separation.

    Groups of pieces with longer names are written ``(x2,y1)``."""

    def group(s: int) -> str:
        members = [names[j] for j in range(len(names)) if s >> j & 1]
        if all(len(m) == 1 for m in members):
            return "".join(members)
        return members[0] if len(members) == 1 else "(" + ",".join(members) + ")"

    parts = [f"{group(s)}{DIR_NAMES[d]}{k}" for s, d, k in res.steps]
    parts.append(f"{group(res.split)}{DIR_NAMES[res.direction]} out")
    return " ".join(parts)


def json_text(name: str, names: list[str], pieces: list[set[Voxel]]) -> str:
    """The assembly file, one box a line."""
    lines = [
        "{",
        ' "format": 1,',
        f' "name": {json.dumps(name)},',
        ' "dimension": 3,',
        f' "base": {json.dumps(names[0])},',
        ' "parts": [',
    ]
    for k, (nm, p) in enumerate(zip(names, pieces, strict=True)):
        boxes = merge_boxes(p)
        lines.append(f'  {{"name": {json.dumps(nm)}, "boxes": [')
        lines += [
            "   " + json.dumps(b) + ("," if i < len(boxes) - 1 else "") for i, b in enumerate(boxes)
        ]
        lines.append("  ]}" + ("," if k < len(pieces) - 1 else ""))
    lines += [" ]", "}"]
    return "\n".join(lines) + "\n"


def make(spec: dict, log=None):
    """Run one spec's climb; returns a record of the puzzle found, or None."""
    rng = random.Random(spec["seed"])
    design, names, text = build(spec, rng)
    lo, hi = spec["moves"]
    got = climb(
        design,
        rng,
        lo,
        hi,
        spec["iters"],
        spec.get("max_states", 5000),
        deepest=spec.get("deepest", True),
        check_each=spec.get("check_each", True),
        inside=spec.get("inside", True),
        log=log,
    )
    if got is None:
        return None
    placed, iters = got
    res = first_separation(placed, max_states=500_000)
    ok, levels, _ = full_disassembly(placed, max_states=500_000)
    if res.status != "separated" or not lo <= res.moves <= hi or ok is not True or res.pruned:
        raise AssertionError(f"re-check failed: {res}, complete disassembly {ok}")
    return {
        "names": names,
        "pieces": placed,
        "res": res,
        "levels": levels,
        "iters": iters,
        "text": text,
    }


def load_voxels(path: Path) -> tuple[list[str], list[set[Voxel]]]:
    """Names and voxel sets of an assembly file written here (base first)."""
    doc = json.loads(path.read_text())
    names, pieces = [], []
    for part in doc["parts"]:
        vox: set[Voxel] = set()
        for x0, y0, z0, x1, y1, z1 in part["boxes"]:
            vox |= box_voxels(x0, y0, z0, x1, y1, z1)
        names.append(part["name"])
        pieces.append(vox)
    base = names.index(doc["base"])
    order = [base] + [k for k in range(len(names)) if k != base]
    return [names[k] for k in order], [pieces[k] for k in order]


def brute_force(pieces: list[set[Voxel]], max_states: int = 20000) -> tuple[int, int]:
    """The same count by plain means: ``(moves, states)``, for checking :func:`first_separation`.

    Every subset of the non-base pieces, every direction, slid one unit at a time with a
    set intersection of the moved voxels against the rest; a set that gets past the rest's
    bounding box along the direction without meeting it leaves to infinity.
    """
    import itertools

    n = len(pieces)
    subsets = [c for r in range(1, n) for c in itertools.combinations(range(1, n), r)]

    def moved(j: int, off) -> set[Voxel]:
        ox, oy, oz = off
        return {(x + ox, y + oy, z + oz) for x, y, z in pieces[j]}

    start = ((0, 0, 0),) * n
    seen = {start}
    level = [start]
    depth = 0
    while level:
        seen_before = len(seen)
        nxt = []
        for st in level:
            for sub in subsets:
                rest = [i for i in range(n) if i not in sub]
                fixed: set[Voxel] = set().union(*(moved(i, st[i]) for i in rest))
                for axis in range(3):
                    flo = min(v[axis] for v in fixed)
                    fhi = max(v[axis] for v in fixed)
                    for sign in (1, -1):
                        t = 0
                        while True:
                            t += 1
                            offs = list(st)
                            for j in sub:
                                o = list(st[j])
                                o[axis] += sign * t
                                offs[j] = tuple(o)
                            mv = set().union(*(moved(j, offs[j]) for j in sub))
                            if mv & fixed:
                                break
                            coords = [v[axis] for v in mv]
                            if (sign > 0 and min(coords) > fhi) or (sign < 0 and max(coords) < flo):
                                return depth + 1, seen_before
                            tn = tuple(offs)
                            if tn not in seen:
                                seen.add(tn)
                                nxt.append(tn)
                                if len(seen) > max_states:
                                    raise RuntimeError("brute force: too many states")
        level = nxt
        depth += 1
    raise RuntimeError("brute force: no separation")


def verify_files() -> int:
    """Re-read every puzzle written here and recount its moves by brute force."""
    bad = 0
    for path in sorted(HERE.glob("*.expected.json")):
        exp = json.loads(path.read_text())
        puzzle = path.with_name(path.name.replace(".expected", ""))
        _, pieces = load_voxels(puzzle)
        t0 = time.time()
        moves, states = brute_force(pieces)
        res = first_separation(pieces)
        ok = (
            moves == exp["burr_moves"] == res.moves
            and states == exp["states_explored"] == res.states
            and len(pieces) == exp["parts"]
        )
        bad += not ok
        print(
            f"{puzzle.name}: brute force {moves} moves, {states} states; expected "
            f"{exp['burr_moves']}, {exp['states_explored']} ({time.time() - t0:.1f} s) "
            f"{'ok' if ok else 'MISMATCH'}",
            flush=True,
        )
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", metavar="XMPUZZLE", help="report the BurrTools moves of a file")
    ap.add_argument("--orientations", type=Path, default=ORIENTATIONS, help="for --check")
    ap.add_argument("--only", type=int, nargs="*", help="run only these spec indices (no files)")
    ap.add_argument("--seeds", type=int, nargs=2, help="with --only: try these seeds [a, b)")
    ap.add_argument(
        "--verify", action="store_true", help="recount the written puzzles' moves by brute force"
    )
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args(argv)
    if args.verify:
        return verify_files()
    if args.check:
        pieces, stored = read_xmpuzzle(args.check, args.orientations)
        t0 = time.time()
        res = first_separation(pieces)
        print(
            f"{args.check}: {len(pieces)} pieces, {res.status}, moves {res.moves} "
            f"(stored separation: {stored}), {res.states} states, {time.time() - t0:.2f} s"
        )
        return 0
    log = print if args.verbose else None
    if args.only is not None:
        for k in args.only:
            seeds = range(*args.seeds) if args.seeds else [SPECS[k]["seed"]]
            for seed in seeds:
                spec = {**SPECS[k], "seed": seed}
                t0 = time.time()
                rec = make(spec, log)
                msg = "none" if rec is None else f"{rec['res'].moves} moves after {rec['iters']}"
                print(f"spec {k} seed {seed}: {msg} ({time.time() - t0:.1f} s)", flush=True)
        return 0
    return write_all(log)


README_HEAD = """\
# Voxel puzzles (BurrTools moves)

Unit-cube puzzles of 3-8 pieces whose first separation needs 5-25 moves counted as BurrTools
counts them. Generated by `make_voxel.py` (numpy and the standard library only; it does not use
the project's planners); regenerate with

```sh
.venv/bin/python examples/voxel/make_voxel.py        # about {minutes} on the project's machine
```

Each `NAME.json` is an assembly file (format 1, every part a union of axis-aligned boxes, the
voxels of a piece merged greedily into maximal boxes: runs along x, then rows along y, then
layers along z). `NAME.expected.json` gives `burr_moves` (the BurrTools move count of the first
separation), `states_explored` and, in `notes`, how the puzzle was made, the move counts of the
separations of a complete disassembly and one shortest move sequence (`AB+x2`: pieces A and B
slide 2 units along +x, `(x2,y1)-z1` likewise for burr sticks; the cage, or the burr's stick
`x1`, stays fixed; `out`: to infinity).

`tests/test_examples.py` reads `examples/*.json` only (not this folder), and its list of allowed
expected-file keys has neither `burr_moves` nor `states_explored`: a test for these puzzles
needs its own loop (or both keys added there).

## How moves are counted

A state is the integer offset of every piece, the base fixed. One move slides one nonempty set
of pieces by k >= 1 whole units along one of +x, -x, +y, -y, +z, -z, every unit step free of
overlaps (sliding a set that holds the base is the same as sliding the rest the other way, so
only sets without the base are tried). The first separation is a move that slides a set away
forever; `burr_moves` counts the moves up to and including it, as BurrTools' level does (its
stored separation has `states - 1` moves, the last state holding the removed pieces at
+-20000): a piece that can be pulled out at once counts 1. The number is the length of a
shortest sequence, from a breadth-first search over states (offsets kept within the puzzle's
size plus 2 on every side, at most 500000 states; no search here came near either bound).
`states_explored` is the number of distinct states at most `burr_moves - 1` moves from the
start (all the BFS levels searched, so it does not depend on the order of expansion).

The counting was checked on three BurrTools sample files (not in the repository)
(`make_voxel.py --check FILE`): AlPackino 1 move, CubeInCage 4, PelikanBurr 98 (the comment in
that file says "It takes 98 moves to get the first piece out of the box"), each equal to the
stored separation's `states - 1`.

## How the puzzles were made

* **Cages**: a box with walls one voxel thick around a cavity of 3 x 3 x 3, 4 x 3 x 3 or
  4 x 4 x 3 cells, with a 2 x 2 window cut in one wall (+x, -x, -y or +z). p = 2-7 seeds are
  grown at random into connected polycubes of at least 3 voxels, each able to pass the window
  (its shadow along the window's axis fits in it), until 8-11 cavity cells are left empty (for the
  specs marked `strict=False` it may stop earlier, when no piece can grow: see the fill
  column). In the
  3-piece puzzles the cage may also grow up to 6 cells into the cavity (a small maze).
* **Burrs**: six 2 x 2 x L sticks (L = 6 or 8) in three parallel pairs; every cell where two or
  three sticks' regions cross goes to one of them or stays empty (notches), each stick connected.
* **Search**: hill climbing with a fixed seed, one spec per puzzle (`SPECS` in the script). A
  mutation relabels one cell (empty, or a neighbouring piece; in burrs one of the sticks
  crossing there), keeping every piece connected (and able to pass the window). The score is
  the move count of the first separation; a mutation lowering it is undone (kept with
  probability 0.02), equal scores are kept. For the cages the score is taken from the *deepest
  start*: every state reachable without separating is explored, a breadth-first search from
  all states that allow a separation gives each state its distance, and the farthest state with
  every piece inside the cage's bounding box becomes the puzzle's assembled position (as
  BurrTools users pick the assembly of highest level); so pieces need not sit where they were
  grown, and may sit in the window. The burrs are scored from their neat assembled position.
  The climb stops at the first design whose count is in the spec's range and that also comes
  apart completely BurrTools-style (after each separation both sides are taken apart again, no
  backtracking); that complete disassembly is what makes the verdict `disassemblable` safe for
  a planner that does backtrack.
* **Checks**: every puzzle is searched again from its file's start, and
  `make_voxel.py --verify` recounts every written file (read back from its boxes) with a plain
  brute-force search (every subset, every direction, one unit at a time with set
  intersections); both agree with `burr_moves` and `states_explored` on all of them.

## The puzzles

| name | pieces | voxels | cavity fill | moves | states | complete disassembly |
|---|---|---|---|---|---|---|
"""


def write_all(log=None) -> int:
    t0 = time.time()
    for old in HERE.glob("*.json"):
        old.unlink()
    rows = []
    used: set[str] = set()
    for k, spec in enumerate(SPECS):
        t1 = time.time()
        rec = make(spec, log)
        if rec is None:
            print(f"spec {k}: nothing found within {spec['iters']} mutations", flush=True)
            continue
        res, names, pieces = rec["res"], rec["names"], rec["pieces"]
        n = len(pieces)
        name = f"{spec['kind']}-{n}p-{res.moves}m"
        while name in used:
            name += "b"
        used.add(name)
        start = (
            "started from the state of its component farthest from any separation"
            if spec.get("deepest", True)
            else "started from its neat assembled position"
        )
        last = describe_moves(res, names).split()[-2]
        notes = (
            f"{rec['text'][0].upper() + rec['text'][1:]}. Found by hill climbing (seed "
            f"{spec['seed']}, {rec['iters']} mutations), {start}. BurrTools-style: "
            f"{res.moves} moves to the first separation (the last slides {last} away); "
            f"a complete disassembly without backtracking has the separations "
            f"{'.'.join(map(str, rec['levels']))}. One shortest sequence: "
            f"{describe_moves(res, names)}."
        )
        (HERE / f"{name}.json").write_text(json_text(name, names, pieces))
        expected = {
            "method": "translational",
            "parts": n,
            "verdict": "disassemblable",
            "burr_moves": res.moves,
            "states_explored": res.states,
            "notes": notes,
        }
        (HERE / f"{name}.expected.json").write_text(json.dumps(expected, indent=2) + "\n")
        sizes = "+".join(str(len(p)) for p in pieces)
        fill = "-"
        if spec["kind"] == "cage":
            cav = box_voxels(1, 1, 1, *(c + 1 for c in spec["cavity"]))
            occupied = sum(len(cav & p) for p in pieces)
            fill = f"{occupied}/{len(cav)}"
        rows.append(
            f"| {name} | {n} | {sizes} | {fill} | {res.moves} | {res.states} | "
            f"{'.'.join(map(str, rec['levels']))} |"
        )
        print(
            f"{name}: {n} pieces ({sizes} voxels), {res.moves} moves, {res.states} states, "
            f"{rec['iters']} mutations, {time.time() - t1:.1f} s",
            flush=True,
        )
    total = time.time() - t0
    minutes = f"{max(1, round(total / 60))} min" if total > 90 else f"{round(total)} s"
    text = README_HEAD.replace("{minutes}", minutes) + "\n".join(rows) + "\n"
    text += (
        "\n`voxels` lists the pieces' sizes, the base (cage, or the burr's stick `x1`) "
        "first; `cavity fill` counts the cavity cells taken by pieces or by the cage's "
        "growth; `moves` is `burr_moves`, `states` is `states_explored`.\n"
    )
    (HERE / "README.md").write_text(text)
    print(f"{len(rows)} puzzles in {total:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
