"""Generate voxel (unit-cube) test puzzles whose first separation needs 5-25 BurrTools moves.

Run from the repository root::

    .venv/bin/python examples/voxel/make_voxel.py            # search with fixed seeds, write files
    .venv/bin/python examples/voxel/make_voxel.py --check F  # moves of a BurrTools .xmpuzzle file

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
import bisect
import gzip
import json
import random
import sys
import time
import xml.etree.ElementTree as ET
from collections import deque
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

    __slots__ = ("diff", "lo", "hi", "cache")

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

    def __init__(self, status, moves=None, states=0, path=None, steps=None, split=None,
                 direction=None, pruned=False):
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
        """``(split, direction, [])`` when a set can leave to infinity, else ``(None, None, moves)``.

        ``moves`` lists ``(new_state, (set bitmask, direction, units))`` for every set that can
        slide, every distance it can slide.
        """
        n = self.n
        full = (1 << n) - 1
        bound = self.bound
        # free distances dd[d][j][i]: piece j sliding along d relative to piece i
        dd = [[[INF] * n for _ in range(n)] for _ in range(6)]
        for (j, i) in self.pairs:
            r = (state[3 * j] - state[3 * i], state[3 * j + 1] - state[3 * i + 1],
                 state[3 * j + 2] - state[3 * i + 2])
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


def first_separation(pieces: list[set[Voxel]], max_states: int = 300_000, margin: int = 2,
                     max_moves: int | None = None) -> SearchResult:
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
                return SearchResult("separated", moves=depth + 1, states=seen_before_level,
                                    path=path, steps=steps, split=split, direction=d,
                                    pruned=mover.pruned)
            for tn, step in moves:
                if tn not in parent:
                    parent[tn] = (state, step)
                    nxt.append(tn)
                    if len(parent) >= max_states:
                        return SearchResult("capped", states=len(parent), pruned=mover.pruned)
        frontier = nxt
        depth += 1
    return SearchResult("stuck", states=len(parent), pruned=mover.pruned)


def deepest_start(pieces: list[set[Voxel]], max_states: int = 100_000, margin: int = 2):
    """The state of the start's component farthest (in moves) from any separation.

    Explores every state reachable without separating (a state from which some set can leave
    is a goal and is not expanded); then a breadth-first search from all goals at once over the
    reversed (= the same: every move can be undone) edges gives each state its move count.
    Returns ``(level, state, component size, status)``: ``level`` is the BurrTools move count of
    the first separation from ``state`` (0 when no goal is reachable), status ``"ok"``,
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
        if not nxt:
            break
        frontier = nxt
        level += 1
    far = min(frontier)  # deterministic: the first-found of the farthest states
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
        ox, oy, oz = state[3 * j: 3 * j + 3]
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


def read_xmpuzzle(path: str | Path):
    """Pieces (voxel sets, placed as in the first stored assembly) and the stored root moves."""
    raw = Path(path).read_bytes()
    try:
        raw = gzip.decompress(raw)
    except OSError:
        pass
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    root = ET.fromstring(text)
    orient = json.loads((Path("/work/shared/formats/burrtools-orientations.json")).read_text())
    mats = [np.array(m) for m in orient["matrices"]]
    shapes = []
    for v in root.find("shapes").findall("voxel"):
        X, Y, Z = int(v.get("x")), int(v.get("y")), int(v.get("z"))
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
        x, y, z, t = nums[4 * k: 4 * k + 4]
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

    def __init__(self, base: set[Voxel], cells: list[Voxel], labels: dict[Voxel, int], p: int,
                 min_size: int = 2, max_empty: int = 999, min_empty: int = 0,
                 fixed: dict[Voxel, int] | None = None,
                 allowed: dict[Voxel, tuple[int, ...]] | None = None,
                 grow_base: bool = False, max_base_cells: int = 0) -> None:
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
        empty = sum(1 for v in self.cells if self.labels[v] == 0)
        if not self.min_empty <= empty <= self.max_empty:
            return False
        if self.grow_base:
            grown = sum(1 for v in self.cells if self.labels[v] == BASE)
            return grown <= self.max_base_cells and connected(ps[0])
        return True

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


def climb(design: Design, rng: random.Random, lo: int, hi: int, iters: int,
          max_states: int, log=None):
    """Hill climbing on the deepest start's move count (see :func:`deepest_start`).

    The score of a design is the move count of the first separation from the state of its
    component farthest from any separation (0 when none is reachable or the component has more
    than ``max_states`` states), ties broken by fewer states (a tighter puzzle). A mutation
    that lowers the score is undone (but kept with probability 0.02, to leave plateaus).
    Stops at the first design whose score is in ``lo..hi`` and whose deepest start comes apart
    completely (BurrTools style); returns ``(pieces, iterations)`` with the pieces placed at
    that start, or None after ``iters`` mutations.
    """

    def score(d: Design):
        level, state, size, status = deepest_start(d.pieces(), max_states)
        return (level, -size), state

    key, state = score(design)
    best = key[0]
    for it in range(iters):
        if lo <= key[0] <= hi:
            placed = place(design.pieces(), state)
            ok, _, _ = full_disassembly(placed)
            if ok:
                return placed, it
            key = (0, 0)  # not completely disassemblable: take any mutation
        rec = design.mutate(rng)
        if rec is None:
            return None
        k2, s2 = score(design)
        if k2[0] > hi or (k2 < key and rng.random() >= 0.02):
            design.undo(rec)
            continue
        key, state = k2, s2
        if key[0] > best:
            best = key[0]
            if log:
                log(f"    it {it}: {key[0]} moves, {-key[1]} states")
    return None


def grow(cells: list[Voxel], p: int, filled: int, rng: random.Random) -> dict[Voxel, int]:
    """Random connected polycubes: p seeds grown one neighbouring cell at a time."""
    cellset = set(cells)
    labels = {v: 0 for v in cells}
    for lab, v in enumerate(rng.sample(cells, p), start=1):
        labels[v] = lab
    count = p
    while count < filled:
        lab = rng.randint(1, p)
        front = sorted({(x + dx, y + dy, z + dz)
                        for (x, y, z), l2 in labels.items() if l2 == lab
                        for dx, dy, dz in NEIGH} & cellset)
        front = [w for w in front if labels[w] == 0]
        if not front:
            continue
        labels[rng.choice(front)] = lab
        count += 1
    return labels


def cage(cavity: tuple[int, int, int], openings: list[set[Voxel]]):
    """A box with walls 1 thick around a cavity at (1..cx, 1..cy, 1..cz), minus the openings."""
    cx, cy, cz = cavity
    shell = box_voxels(0, 0, 0, cx + 2, cy + 2, cz + 2) - box_voxels(1, 1, 1, cx + 1, cy + 1, cz + 1)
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
