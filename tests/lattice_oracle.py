"""Brute-force lattice search for small planar polyomino assemblies (test-only oracle).

Parts are unions of unit grid squares. A state is the integer offset of every part (the base
stays at 0). A move translates any nonempty subset of the free parts by one unit along one axis;
on the unit grid a unit move is collision-free exactly when the end state has no two overlapping
squares (every moving square passes only through its start and end cells). The assembly comes
apart when some state splits the parts into two nonempty sets whose bounding boxes do not overlap
(then the sets slide apart along that axis forever). Breadth-first search over states with
offsets bounded by ``reach``; exhaustive within that bound.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Sequence

Cells = frozenset[tuple[int, int]]


def _shift(cells: Cells, off: tuple[int, int]) -> Cells:
    return frozenset((x + off[0], y + off[1]) for x, y in cells)


def _separated(parts: Sequence[Cells]) -> bool:
    k = len(parts)
    boxes = []
    for p in parts:
        xs = [x for x, _ in p]
        ys = [y for _, y in p]
        boxes.append((min(xs), max(xs) + 1, min(ys), max(ys) + 1))
    for r in range(1, k):
        for subset in itertools.combinations(range(k), r):
            if 0 not in subset:
                continue
            rest = [i for i in range(k) if i not in subset]
            a = [boxes[i] for i in subset]
            b = [boxes[i] for i in rest]
            ax0, ax1 = min(t[0] for t in a), max(t[1] for t in a)
            ay0, ay1 = min(t[2] for t in a), max(t[3] for t in a)
            bx0, bx1 = min(t[0] for t in b), max(t[1] for t in b)
            by0, by1 = min(t[2] for t in b), max(t[3] for t in b)
            if ax1 <= bx0 or bx1 <= ax0 or ay1 <= by0 or by1 <= ay0:
                return True
    return False


def lattice_separable(parts: Sequence[Cells], reach: int = 6, max_states: int = 200000) -> bool:
    """Whether the polyomino assembly ``parts`` (part 0 fixed) can be taken apart.

    Raises ``RuntimeError`` when ``max_states`` is exceeded (the oracle gives no answer).
    """
    k = len(parts)
    start = ((0, 0),) * k
    seen = {start}
    queue = deque([start])
    moves = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    subsets = [s for r in range(1, k) for s in itertools.combinations(range(1, k), r)]
    while queue:
        state = queue.popleft()
        placed = [_shift(p, o) for p, o in zip(parts, state, strict=True)]
        if _separated(placed):
            return True
        for m in moves:
            for subset in subsets:
                new = list(state)
                for i in subset:
                    new[i] = (state[i][0] + m[0], state[i][1] + m[1])
                if any(abs(c) > reach for o in new for c in o):
                    continue
                t = tuple(new)
                if t in seen:
                    continue
                cells = [_shift(p, o) for p, o in zip(parts, t, strict=True)]
                total = sum(len(c) for c in cells)
                if len(frozenset().union(*cells)) != total:
                    continue
                seen.add(t)
                if len(seen) > max_states:
                    raise RuntimeError("lattice oracle: too many states")
                queue.append(t)
    return False
