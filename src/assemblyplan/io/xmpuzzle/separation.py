"""BurrTools disassembly trees: move counts, level strings, state counts and replay checks.

A :class:`~assemblyplan.io.xmpuzzle.model.Separation` is one node of BurrTools' binary
disassembly tree (the pieces it takes apart, their positions state by state, the subtrees of
the removed and the left pieces); a ``<separationInfo>`` stores only the tree's state counts in
prefix order (node, left, removed; 0 for none). The functions here read either:

- :func:`level_string`: BurrTools' "level", the move counts joined by ``.`` exactly as
  BurrTools' ``movesText`` does: moves of the node (states - 1), then the left subtree's
  string, then the removed subtree's, each subtree only when it contains a node with more than
  two states;
- :func:`first_separation_moves`: the moves until the first separation;
- :func:`separation_info`: the ``<separationInfo>`` values of a tree;
- :func:`separation_faults`: everything that keeps a tree from replaying as BurrTools moves.

Examples
--------
>>> from assemblyplan.io.xmpuzzle.model import Separation
>>> from assemblyplan.io.xmpuzzle.separation import level_string, separation_info
>>> leaf = Separation((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [20001, 0, 0]]])
>>> separation_info(leaf), level_string(leaf), level_string(separation_info(leaf))
((2, 0, 0), '1', '1')
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from assemblyplan.io.xmpuzzle.model import FREED, IntArray, Separation, info_tree

__all__ = [
    "first_separation_moves",
    "level_string",
    "separation_faults",
    "separation_info",
]


def _parts(sep: Any) -> tuple[int, Any, Any]:
    if isinstance(sep, Separation):
        return int(sep.states.shape[0]), sep.left, sep.removed
    return int(sep[0]), sep[1], sep[2]


def _preorder(root: Any) -> list[Any]:
    """The nodes of a tree (Separation or info tuple) in prefix order: node, left, removed
    (without recursion: a tree may have as many levels as the puzzle has pieces)."""
    out = []
    stack = [root]
    while stack:
        node = stack.pop()
        if node is None:
            continue
        out.append(node)
        _, left, removed = _parts(node)
        stack.extend((removed, left))
    return out


def _multi_nodes(root: Any) -> set[int]:
    """``id`` of every node that has, or has below it, a node with more than two states."""
    multi: set[int] = set()
    for node in reversed(_preorder(root)):  # children before their parents
        states, left, removed = _parts(node)
        if states > 2 or any(c is not None and id(c) in multi for c in (left, removed)):
            multi.add(id(node))
    return multi


def _as_tree(sep: Separation | Sequence[int]) -> Any:
    if isinstance(sep, Separation):
        return sep
    try:
        tree, end = info_tree([int(v) for v in sep])
    except ValueError:
        tree, end = None, -1
    if tree is None or end != len(sep):
        raise ValueError(f"not a separationInfo tree: {list(sep)}")
    return tree


def _level(root: Any) -> str:
    multi = _multi_nodes(root)
    out = []
    stack = [root]
    while stack:  # prefix order: the node, then its left and removed subtrees if multi
        node = stack.pop()
        states, left, removed = _parts(node)
        out.append(str(states - 1))
        stack.extend(c for c in (removed, left) if c is not None and id(c) in multi)
    return ".".join(out)


def level_string(sep: Separation | Sequence[int]) -> str:
    """BurrTools' "level" of a disassembly: the move counts joined by ``.``.

    The number of moves of the root (states - 1), then the left subtree's level, then the
    removed subtree's, each only when that subtree has a node with more than two states (as
    BurrTools' ``separation_c::movesText``).

    Parameters
    ----------
    sep : Separation or sequence of int
        A tree, or its ``<separationInfo>`` values (state counts in prefix order: node, left,
        removed; 0 for none).

    Returns
    -------
    str

    Examples
    --------
    A root of 4 moves whose left subtree has 9, then 3 (CubeInCage's tree); a removed single
    piece adds nothing, and a subtree of one-move nodes adds nothing:

    >>> level_string([5, 10, 4, 0, 0, 0, 0])
    '4.9.3'
    >>> level_string([2, 2, 0, 0, 2, 0, 0])
    '1'
    >>> level_string([2, 2, 3, 0, 0, 0, 0])
    '1.1.2'
    """
    return _level(_as_tree(sep))


def first_separation_moves(sep: Separation | Sequence[int]) -> int:
    """Moves until the first separation: the root's states - 1 (the removing move counts).

    Examples
    --------
    >>> first_separation_moves([5, 10, 4, 0, 0, 0, 0])
    4
    """
    return _parts(_as_tree(sep))[0] - 1


def separation_info(sep: Separation) -> tuple[int, ...]:
    """The ``<separationInfo>`` values of a tree: state counts in prefix order (node, left,
    removed; 0 for none).

    Examples
    --------
    >>> leaf = Separation((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [20001, 0, 0]]])
    >>> separation_info(Separation((0, 1, 2), np.zeros((3, 3, 3), int), left=leaf))
    (3, 2, 0, 0, 0)
    """
    out: list[int] = []
    stack: list[Separation | None] = [sep]
    while stack:
        node = stack.pop()
        if node is None:
            out.append(0)
            continue
        out.append(int(node.states.shape[0]))
        stack.extend((node.removed, node.left))
    return tuple(out)


def separation_faults(sep: Separation, where: str = "separation") -> tuple[str, ...]:
    """Everything that keeps a tree from replaying as BurrTools moves (empty when it does).

    Checked: at least two states per node; no piece freed (a coordinate beyond :data:`FREED`)
    before the last state; consecutive states differ by one set of pieces moving by one vector
    along one axis; the last move moves exactly the freed pieces, and frees some but not all;
    the subtrees hold the removed and the left pieces and start where the parent had them
    before the last move (up to a common translation).

    Examples
    --------
    >>> ok = Separation((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [20001, 0, 0]]])
    >>> separation_faults(ok)
    ()
    >>> bad = Separation((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [20001, 0, 0]]])
    >>> separation_faults(bad)
    ('separation: step 1 moves pieces [0, 1] by different vectors',)
    """
    faults: list[str] = []
    todo: list[tuple[Separation, str, IntArray | None]] = [(sep, where, None)]
    while todo:  # prefix order, removed before left (no recursion: trees may be deep)
        node, label, start = todo.pop()
        todo.extend(reversed(_check(node, label, start, faults)))
    return tuple(faults)


def _check(
    sep: Separation, where: str, start: IntArray | None, faults: list[str]
) -> list[tuple[Separation, str, IntArray | None]]:
    """Check one node; the subtrees to check next, with where their pieces start."""
    states = sep.states
    pieces = list(sep.pieces)
    s = states.shape[0]
    if s < 2:
        faults.append(f"{where}: has {s} state; a separation needs at least 2")
        return []
    freed = np.any(np.abs(states) > FREED, axis=2)  # (s, n)
    for k in range(s - 1):
        if freed[k].any():
            early = [pieces[i] for i in np.flatnonzero(freed[k])]
            faults.append(f"{where}: state {k} has freed pieces {early} before the last state")
    for k in range(1, s):
        d = states[k] - states[k - 1]
        moved = np.any(d != 0, axis=1)
        who = [pieces[i] for i in np.flatnonzero(moved)]
        if not moved.any():
            faults.append(f"{where}: step {k} moves nothing")
            continue
        vectors = np.unique(d[moved], axis=0)
        if len(vectors) > 1:
            faults.append(f"{where}: step {k} moves pieces {who} by different vectors")
            continue
        if np.count_nonzero(vectors[0]) != 1:
            faults.append(
                f"{where}: step {k} moves {who} by {vectors[0].tolist()}, not along one axis"
            )
        if k == s - 1 and not np.array_equal(moved, freed[-1]):
            faults.append(f"{where}: the last step moves {who}, not exactly the freed pieces")
    if not freed[-1].any() or freed[-1].all():
        faults.append(
            f"{where}: the last state frees {int(freed[-1].sum())} of {len(pieces)} pieces"
        )
    if start is not None:
        shift = states[0] - start
        if len(shift) and np.any(shift != shift[0]):
            faults.append(f"{where}: does not start where its parent had these pieces")
    nxt: list[tuple[Separation, str, IntArray | None]] = []
    for kind, child, side in (("removed", sep.removed, True), ("left", sep.left, False)):
        if child is None:
            continue
        label = f"{where}.{kind}"
        expected = {p for p, f in zip(pieces, freed[-1], strict=True) if bool(f) == side}
        if set(child.pieces) != expected:
            faults.append(f"{label}: lists {sorted(child.pieces)}; expected {sorted(expected)}")
            continue
        rows = [pieces.index(p) for p in child.pieces]
        nxt.append((child, label, states[-2][rows]))
    return nxt
