"""The groups of parts that can slide together along one axis (``docs/design.md``, "Orthogonal
assemblies").

At a configuration and along one direction, part ``i`` *pushes* part ``j`` when ``i`` cannot
move at all without ``j`` (face contact ahead). A set of parts can slide as one exactly when
it is closed under pushing and leaves the base behind; such sets are the unions of the
closures of single parts (the sets each part pushes, directly or through others) that do not
reach the base. BurrTools builds its moving groups the same way, from single pieces.

:func:`movable_groups` answers this for many configurations and directions at once: which
parts reach the base through pushes is a short fixed-point iteration on bit masks, one array
operation per step for all rows; a row with one free part has one group (that part), and only
rows with several free parts enumerate their unions, remembered by their pushes among the free
parts (many configurations share them).

Examples
--------
>>> import numpy as np
>>> from assemblyplan.planners.move_groups import closed_unions, movable_groups
>>> # four parts, base 0; part 1 pushes 2; part 3 pushes the base
>>> push = np.array([[0, 0b0100, 0, 0b0001]])
>>> rows, masks = movable_groups(push, base=0)
>>> rows.tolist(), [bin(m) for m in masks.tolist()]
([0, 0], ['0b100', '0b110'])
>>> closed_unions(0b0110, (0, 0b0100, 0, 0))
[4, 6]
"""

from __future__ import annotations

import functools
from itertools import chain
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["MASK_BITS", "Pushes", "closed_unions", "movable_groups"]

MASK_BITS = 52
"""Parts up to which masks are 64-bit integers, made exactly by a float product (beyond:
Python integers, slower)."""
PRODUCT_SIZE = 1 << 18
"""Most multiply-adds of one matrix product of :meth:`Pushes.masks` (products this small run
on one thread of the linear-algebra library, which is faster for them and, on a machine busy
with other work, does not wait for other threads)."""
CACHE_SIZE = 1 << 16
"""Push patterns of several free parts remembered with their groups."""

_CACHE: dict[tuple[int, ...], list[int]] = {}


class Pushes:
    """Who pushes whom, as bit masks, from the blocked directions of pairs of parts.

    Parameters
    ----------
    pi, pj : (P,) int arrays
        The pairs' first and second parts.
    k : int
        The number of parts.

    Examples
    --------
    >>> b = np.zeros((1, 2, 1), dtype=bool); b[0, 0, 0] = True  # 0 pushes 1 along +x
    >>> Pushes(np.array([0]), np.array([1]), 2).masks(b).tolist()
    [[2, 0], [0, 1]]
    """

    def __init__(self, pi: NDArray[np.intp], pj: NDArray[np.intp], k: int) -> None:
        P = len(pi)
        self.k = k
        if k <= MASK_BITS:  # sums of distinct powers of two below 2**53: exact in floats
            self.weights: NDArray[Any] = np.zeros((2 * P, k))
            self.weights[np.arange(P), pi] = np.exp2(pj)
            self.weights[P + np.arange(P), pj] = np.exp2(pi)
        else:
            self.weights = np.zeros((2 * P, k), dtype=object)
            for p in range(P):
                self.weights[p, pi[p]] = 1 << int(pj[p])
                self.weights[P + p, pj[p]] = 1 << int(pi[p])
        self.step = max(1, PRODUCT_SIZE // max(2 * P * k, 1))

    def masks(self, blocked: NDArray[np.bool_]) -> NDArray[Any]:
        """The push masks of many configurations.

        Parameters
        ----------
        blocked : (r, 2 D, P) bool array
            ``blocked[r, e, p]``: pair ``p``'s first part ``pi[p]`` cannot move along ``e``
            without its second part ``pj[p]`` (so neither can ``pj[p]`` along the opposite
            direction ``e ^ 1`` without ``pi[p]``).

        Returns
        -------
        (r * 2 D, k) int array
            Row ``r * 2 D + e``, entry ``i``: the parts ``i`` pushes moving along ``e``
            (64-bit integers up to :data:`MASK_BITS` parts, Python integers beyond).
        """
        r, ndir, P = blocked.shape
        flip = np.arange(ndir) ^ 1
        both = np.concatenate([blocked, blocked[:, flip]], axis=2).reshape(r * ndir, 2 * P)
        if self.k > MASK_BITS:
            return np.array(both.astype(object) @ self.weights, dtype=object)
        out = np.empty((r * ndir, self.k), dtype=np.int64)
        for at in range(0, r * ndir, self.step):  # small products: one thread, no waiting
            out[at : at + self.step] = both[at : at + self.step] @ self.weights
        return out


def closed_unions(free: int, push: tuple[int, ...]) -> list[int]:
    """All unions of closures of the parts of ``free`` under ``push`` (``push[i]``: the parts
    ``i`` pushes, inside ``free``), smallest first (by size, then mask).

    >>> closed_unions(0b111, (0b010, 0, 0))  # part 0 pushes part 1
    [2, 4, 3, 6, 7]
    """
    closures = []
    f = free
    while f:
        low = f & -f
        f ^= low
        mask = frontier = low
        while frontier:
            nxt = 0
            g = frontier
            while g:
                b = g & -g
                nxt |= push[b.bit_length() - 1]
                g ^= b
            frontier = nxt & ~mask
            mask |= nxt
        closures.append(mask)
    groups = set(closures)
    todo = list(groups)
    while todo:  # unions of closed sets are closed
        g = todo.pop()
        for c in closures:
            u = g | c
            if u not in groups:
                groups.add(u)
                todo.append(u)
    return sorted(groups, key=lambda m: (m.bit_count(), m))


@functools.lru_cache(maxsize=64)
def _bits(k: int, dtype: Any) -> NDArray[Any]:
    """``1 << i`` for the parts ``i < k`` (read-only)."""
    out = np.array([1 << i for i in range(k)], dtype=dtype)
    out.setflags(write=False)
    return out


def movable_groups(push: NDArray[Any], base: int) -> tuple[NDArray[np.intp], NDArray[Any]]:
    """Every group that can move, per row of push masks.

    Parameters
    ----------
    push : (r, k) int array
        ``push[r, i]``: bit mask of the parts that part ``i`` pushes in row ``r`` (one row per
        configuration and direction): 64-bit integers, or Python integers (``object``) for
        more than :data:`MASK_BITS` parts.
    base : int
        The part that stays.

    Returns
    -------
    rows : (g,) int array
        The row of each group, ascending.
    masks : (g,) int array
        The groups as bit masks: per row, every union of closures of parts that do not
        reach the base, smallest first (by size, then mask).
    """
    r, k = push.shape
    dtype = push.dtype
    weights = _bits(k, dtype)
    exact_floats = dtype.kind != "O"  # masks below 2**53: a float product is exact
    fweights = weights.astype(np.float64) if exact_floats else weights
    reach = np.full(r, 1 << base, dtype=dtype)
    active = np.arange(r)
    while len(active):  # the parts that push the base, directly or through others
        now = reach[active]
        hit = (push[active] & now[:, None]) != 0
        more = now | (
            (hit @ fweights).astype(np.int64) if exact_floats else (hit * weights).sum(axis=1)
        )
        grew = more != now
        active = active[grew]
        reach[active] = more[grew]
    free = ((1 << k) - 1) & ~reach
    some = free != 0
    one = some & ((free & (free - 1)) == 0)
    count = one.astype(np.intp)  # groups per row
    several = (some & ~one).nonzero()[0]
    found: list[Any] = []
    if len(several):
        f = free[several]
        inside = ((f[:, None] >> np.arange(k)) & 1) != 0
        keys = np.empty((len(several), k + 1), dtype=dtype)
        keys[:, 0] = f
        keys[:, 1:] = np.where(inside, push[several], 0)
        patterns = list(map(tuple, keys.tolist()))
        found = list(map(_CACHE.get, patterns))
        for at, groups in enumerate(found):  # the groups of each pattern, once
            if groups is None:
                if len(_CACHE) >= CACHE_SIZE:
                    _CACHE.clear()
                key = patterns[at]
                groups = found[at] = _CACHE[key] = closed_unions(key[0], key[1:])
        count[several] = np.fromiter(map(len, found), np.intp, len(found))
    start = count.cumsum() - count
    rows = np.repeat(np.arange(r), count)
    masks = np.empty(len(rows), dtype=dtype)
    masks[start[one]] = free[one]
    if len(several):
        n = count[several]
        at = np.repeat(start[several] - (n.cumsum() - n), n) + np.arange(int(n.sum()))
        masks[at] = np.array(list(chain.from_iterable(found)), dtype=dtype)
    return rows.astype(np.intp), masks
