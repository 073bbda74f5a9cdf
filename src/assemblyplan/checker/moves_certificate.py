"""Re-check a ``closed_moves`` certificate: a set of configurations no group move leaves.

The group-move search (``assemblyplan.planners.moves``) answers ``interlocked`` when the
configurations it reached are closed under every move of its model and none of them lets a
group escape. It hands that set over as a certificate; this module expands every configuration
again with its own implementation of the model, from the parts' boxes in the assembly file and
nothing else (no planner, no compiled constraints):

* a configuration gives every part an offset from its placement in the file; it must be free
  of collisions (no two parts' box interiors overlap);
* along each axis direction ``+-e``, part ``i`` *blocks* part ``j`` when a box of ``i`` touches a
  box of ``j`` face to face ahead of it with overlapping open cross-sections; a group of parts
  that may move is closed under blocking and does not hold the base (the closures of single
  parts and their unions);
* such a group slides until its first collision. If nothing stops it, it escapes: the set does
  not prove anything. Otherwise every *stop* on the way (a face of a moving part aligned with
  an opposite face of a standing part, where the two could touch; a slide of 0 excluded) is a
  configuration that must be in the set. The planner stops at all of these (on a lattice it
  also stops at whole steps, which this check does not need).

If the start configuration is in the set and every configuration passes, no sequence of such
moves, and hence (see the planner's module) no motion at all, separates the parts: each
configuration reachable from the start is in the set, and none is a separation.

On a lattice (``step`` given) the box coordinates are read as whole numbers of steps from the
lowest box face (each within ``tol.integral`` steps of a whole number, else the check fails)
and the offsets are whole numbers of steps, so everything after is exact int64 arithmetic.
Without a lattice the coordinates are floats and lengths closer than ``tol.length * size`` are
equal (``size`` the diagonal of the parts' bounding box: relative to the pieces involved).

Examples
--------
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> frame = [[0, 0, 0, 3, 1, 1], [0, 2, 0, 3, 3, 1], [0, 1, 0, 1, 2, 1], [2, 1, 0, 3, 2, 1]]
>>> asm = make_assembly("ring", 3, [spatial_part("ring", boxes=frame),
...                                 spatial_part("peg", boxes=[[1, 1, 0, 2, 2, 1]])])
>>> one = {"kind": "closed_moves", "parts": ["ring", "peg"], "base": "ring", "step": 1,
...        "configurations": [[[0, 0, 0], [0, 0, 0]]]}
>>> check_closed_moves(asm, one)
['configuration 0: parts (peg) escape along +z']
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeGuard

import numpy as np
from numpy.typing import NDArray

from assemblyplan.checker.clock import check_time
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["MAX_GROUPS", "check_closed_moves"]

MAX_GROUPS = 4096
"""Most movable groups checked in one direction of one configuration."""
MAX_FAILURES = 10
"""The check stops after this many failures."""
MAX_STEPS = 2**40
"""Largest coordinate, in lattice steps, accepted (sums of a few stay exact in int64)."""
AXES = "xyz"

Array = NDArray[Any]
Number = Any  # int (whole steps) or float (user units)
Config = tuple[Number, ...]  # the offsets of all parts, flat: part i axis a at i * D + a


@dataclass(frozen=True)
class _Pair:
    """Two parts ``p < q`` (indices into the certificate's parts) and the boxes of relative
    offsets ``y = o_p - o_q`` at which their boxes' interiors meet, ``lo < y < hi`` (a row per
    pair of boxes: ``lo = lo_q - hi_p``, ``hi = hi_q - lo_p``). ``faces[a]``: the sorted values
    of ``y_a`` at which a face of ``p`` is aligned with an opposite face of ``q`` (where they
    could touch)."""

    p: int
    q: int
    lo: Array
    hi: Array
    faces: tuple[Array, ...]


@dataclass(frozen=True)
class _Contact:
    """A pair at one relative offset. Directions ``e = 2 a`` (``p`` moving along ``+e_a``
    relative to ``q``) and ``e = 2 a + 1`` (along ``-e_a``).

    ``collide``: the interiors meet. ``dist[e]``: how far ``p`` slides along ``e`` before its
    interior meets ``q``'s (``inf``: never). ``pushes``: the directions ``e`` with face contact
    ahead (distance 0: ``p`` moving along ``e`` pushes ``q``).
    ``stops[e]``: ascending slide lengths (more than 0) at which a face of ``p`` aligns with an
    opposite face of ``q``."""

    collide: bool
    dist: tuple[float, ...]
    pushes: tuple[int, ...]
    stops: tuple[list[Number], ...]


class _Model:
    """The move model on one certificate's parts, in working units (whole steps, or the user's
    units with the length tolerance ``eps``)."""

    def __init__(self, pairs: list[_Pair], k: int, D: int, base: int, eps: Number) -> None:
        self.pairs, self.k, self.D, self.base, self.eps = pairs, k, D, base, eps
        self._contacts: dict[tuple[int, Config], _Contact] = {}
        self._groups: dict[tuple[int, ...], list[int] | None] = {}
        self._splits: dict[int, tuple[list[int], list[tuple[int, int]]]] = {}

    def contact(self, idx: int, y: Config) -> _Contact:
        """Pair ``idx`` at relative offset ``y`` (remembered: configurations share them)."""
        out = self._contacts.get((idx, y))
        if out is not None:
            return out
        pair, eps, D = self.pairs[idx], self.eps, self.D
        yy = np.array(y)
        inside = (yy > pair.lo + eps) & (yy < pair.hi - eps)  # per box pair and axis
        count = inside.sum(axis=1)
        dist: list[float] = []
        stops: list[list[Number]] = []
        for a in range(D):
            across = (count - inside[:, a]) == D - 1  # open cross-sections overlap
            f = pair.faces[a]
            # + : entering q's box through its low face; - : through its high face
            for ahead, t in (
                (pair.lo[:, a] - yy[a], f[np.searchsorted(f, yy[a] + eps, side="right") :] - yy[a]),
                (yy[a] - pair.hi[:, a], (yy[a] - f[: np.searchsorted(f, yy[a] - eps)])[::-1]),
            ):
                sel = across & (ahead >= -eps)
                dist.append(float(np.maximum(ahead[sel], 0).min()) if sel.any() else math.inf)
                stops.append(t.tolist())
        out = _Contact(
            bool((count == D).any()),
            tuple(dist),
            tuple(e for e, d in enumerate(dist) if d <= eps),
            tuple(stops),
        )
        self._contacts[idx, y] = out
        return out

    def split(self, g: int) -> tuple[list[int], list[tuple[int, int]]]:
        """The parts of group ``g`` and its crossing pairs ``(pair, r)``: ``r = 0`` when ``p``
        moves (``y`` along the motion), ``r = 1`` when ``q`` does (``y`` against it)."""
        out = self._splits.get(g)
        if out is None:
            moving = [i for i in range(self.k) if g >> i & 1]
            cross = [
                (idx, 0 if g >> pair.p & 1 else 1)
                for idx, pair in enumerate(self.pairs)
                if (g >> pair.p & 1) != (g >> pair.q & 1)
            ]
            out = self._splits[g] = (moving, cross)
        return out

    def groups(self, adj: tuple[int, ...]) -> list[int] | None:
        """Bitmasks of the sets closed under ``adj`` (``i`` in it: the parts ``adj[i]`` too)
        without the base: the closures of single parts and their unions. ``None`` beyond
        :data:`MAX_GROUPS`."""
        if adj in self._groups:
            return self._groups[adj]
        closures = []
        for i in range(self.k):
            if i == self.base:
                continue
            mask, todo = 1 << i, [i]
            while todo:
                new = adj[todo.pop()] & ~mask
                mask |= new
                todo.extend(b for b in range(self.k) if new >> b & 1)
            if not mask >> self.base & 1:
                closures.append(mask)
        found = set(closures)
        todo_masks = list(found)
        while todo_masks and len(found) <= MAX_GROUPS:
            g = todo_masks.pop()
            for c in closures:
                u = g | c
                if u not in found:
                    found.add(u)
                    todo_masks.append(u)
        out = sorted(found) if len(found) <= MAX_GROUPS else None
        self._groups[adj] = out
        return out


def _label(names: Sequence[str]) -> str:
    return "(" + ", ".join(names) + ")"


def _is_names(value: Any) -> TypeGuard[Sequence[str]]:
    return (
        isinstance(value, Sequence)
        and not isinstance(value, str)
        and len(value) > 0
        and all(isinstance(n, str) for n in value)
    )


def check_closed_moves(
    assembly: Assembly,
    group: Mapping[str, Any],
    tol: Tolerance = DEFAULT_TOLERANCE,
    *,
    deadline: float | None = None,
) -> list[str]:
    """Check one ``closed_moves`` certificate entry against the assembly.

    Parameters
    ----------
    assembly : Assembly
        The assembly the plan belongs to; the entry's parts are among its parts.
    group : mapping
        ``{"kind": "closed_moves", "parts": [names], "base": name, "step": s or None,
        "configurations": [[offset per part] per configuration], "start": [offset per part]
        (optional, default all zeros)}``. Offsets follow ``parts``; they are in the user's
        units, or whole numbers of steps when ``step`` is a number (offset ``step * n``).
        The caller makes sure ``start`` is where the plan leaves these parts.
    tol : Tolerance
        ``integral`` reads box coordinates as whole steps; ``length`` (relative to the parts'
        size) equates lengths without a lattice.
    deadline : float or None
        A ``time.perf_counter`` reading; past it the check stops with
        :class:`~assemblyplan.checker.clock.OutOfTime` (the claim is then not re-checked).

    Returns
    -------
    list of str
        One message per faulty configuration (at most :data:`MAX_FAILURES`), or one for a
        malformed entry; empty when the set is collision-free, holds the start, keeps the base
        in place, lets no group escape and is closed under every move of the model: then the
        parts cannot be taken apart.
    """
    if not isinstance(group, Mapping) or group.get("kind") != "closed_moves":
        return ["certificate: kind must be 'closed_moves'"]
    listed = group.get("parts")
    if not _is_names(listed):
        return ["certificate: parts must be a non-empty list of part names"]
    names: list[str] = list(listed)
    missing = [n for n in names if n not in assembly.names]
    if missing:
        return [f"certificate: parts {missing} are not in the assembly"]
    if len(set(names)) != len(names):
        return ["certificate: a part is listed twice"]
    if group.get("base") not in names:
        return [f"certificate: base {group.get('base')!r} is not one of its parts"]
    base = names.index(group["base"])
    k, D = len(names), assembly.dimension
    step = group.get("step")
    lattice = step is not None
    if lattice and (
        isinstance(step, bool) or not isinstance(step, int | float) or not 0 < step < math.inf
    ):
        return [f"certificate: step must be a positive number or null; got {step!r}"]

    # the parts' boxes in the user's units, and their owners
    lo_list, hi_list, owner = [], [], []
    for idx, name in enumerate(names):
        for box in assembly.part(name).boxes:
            if box is None:
                return [f"part {name} is not a union of axis-aligned boxes"]
            lo_list.append(box[0])
            hi_list.append(box[1])
            owner.append(idx)
    lo_u = np.array(lo_list, dtype=np.float64).reshape(-1, D)
    hi_u = np.array(hi_list, dtype=np.float64).reshape(-1, D)
    own = np.array(owner)
    size = float(np.linalg.norm(hi_u.max(axis=0) - lo_u.min(axis=0))) or 1.0

    def offsets(value: Any, what: str, many: bool) -> Array | str:
        shape_error = f"certificate: {what} must give {D} numbers for each of the {k} parts"
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            return shape_error
        if arr.ndim != 2 + many or arr.shape[many:] != (k, D):
            return shape_error
        if not np.isfinite(arr).all():
            return f"certificate: {what} has a number that is not finite"
        if lattice:
            if (arr != np.round(arr)).any() or (np.abs(arr) >= MAX_STEPS).any():
                return f"certificate: {what} must be whole numbers of steps (step {step:g})"
            return arr.astype(np.int64)
        return arr

    configs = group.get("configurations")
    if not isinstance(configs, Sequence) or isinstance(configs, str) or not configs:
        return ["certificate: configurations must be a non-empty list"]
    C = offsets(configs, "configurations", True)
    if isinstance(C, str):
        return [C]
    S = offsets(group.get("start", [[0] * D] * k), "start", False)
    if isinstance(S, str):
        return [S]

    # working units: whole steps from the lowest face (exact), or the user's units
    eps: Number
    if lattice:
        origin = lo_u.min(axis=0)
        v_lo, v_hi = (lo_u - origin) / step, (hi_u - origin) / step
        for v in (v_lo, v_hi):
            bad = (np.abs(v - np.round(v)) > tol.integral) | (np.abs(v) >= MAX_STEPS)
            if bad.any():
                part = names[own[int(np.nonzero(bad.any(axis=1))[0][0])]]
                return [f"part {part}: a box face is not a whole number of steps ({step:g})"]
        lo, hi = np.round(v_lo).astype(np.int64), np.round(v_hi).astype(np.int64)
        eps = 0
    else:
        lo, hi = lo_u, hi_u
        eps = tol.length * size
    pairs = []
    for p in range(k):
        for q in range(p + 1, k):
            bp, bq = own == p, own == q
            plo = (lo[bq][None, :, :] - hi[bp][:, None, :]).reshape(-1, D)
            phi = (hi[bq][None, :, :] - lo[bp][:, None, :]).reshape(-1, D)
            faces = tuple(np.unique(np.concatenate([plo[:, a], phi[:, a]])) for a in range(D))
            pairs.append(_Pair(p, q, plo, phi, faces))
    model = _Model(pairs, k, D, base, eps)
    configurations: list[Config] = [tuple(c) for c in C.reshape(len(C), -1).tolist()]
    start: Config = tuple(S.ravel().tolist())

    # membership: whole steps exactly; floats on a grid of eps (the planner's identity of
    # configurations), the other rounding also tried for coordinates near a half
    def grid(c: Config) -> tuple[int, ...]:
        return tuple(round(v / eps) for v in c)

    members = set(configurations) if lattice else {grid(c) for c in configurations}

    def known(c: Config) -> bool:
        key = c if lattice else grid(c)
        if key in members:
            return True
        if lattice:
            return False
        near = [i for i, v in enumerate(c) if abs(v / eps - math.floor(v / eps) - 0.5) < 0.25]
        for m in range(1, 1 << min(len(near), 8)):
            alt = list(key)
            for b, i in enumerate(near[:8]):
                if m >> b & 1:
                    alt[i] += 1 if c[i] / eps > key[i] else -1
            if tuple(alt) in members:
                return True
        return False

    if not known(start):
        return ["the start configuration is not in the set"]

    def length(t: Number) -> str:
        return f"{t * step:.12g}" if lattice else f"{t:.12g}"

    ndir = 2 * D
    base_at = start[base * D : base * D + D]

    # per pair, the contact at each configuration (configurations share relative offsets)
    per_pair: list[list[_Contact]] = []
    for idx, pair in enumerate(pairs):
        rel, inverse = np.unique(C[:, pair.p] - C[:, pair.q], axis=0, return_inverse=True)
        found = [model.contact(idx, tuple(y)) for y in rel.tolist()]
        per_pair.append([found[i] for i in inverse.ravel().tolist()])
    contacts_at = list(zip(*per_pair, strict=True)) if pairs else [()] * len(configurations)

    def first_fault(n: int, conf: Config) -> str | None:
        """The first fault of configuration ``n``, or ``None``."""
        moved = zip(conf[base * D : base * D + D], base_at, strict=True)
        if any(abs(u - v) > eps for u, v in moved):
            return f"configuration {n} moves the base {names[base]}"
        contacts = contacts_at[n]
        adj = [[0] * k for _ in range(ndir)]
        for pair, c in zip(pairs, contacts, strict=True):
            if c.collide:
                return f"configuration {n}: parts {names[pair.p]} and {names[pair.q]} overlap"
            for e in c.pushes:
                adj[e][pair.p] |= 1 << pair.q  # p moving along e pushes q
                adj[e ^ 1][pair.q] |= 1 << pair.p  # q moving against e pushes p
        for e in range(ndir):
            a, s = e // 2, 1 if e % 2 == 0 else -1
            masks = model.groups(tuple(adj[e]))
            if masks is None:
                return f"configuration {n}: too many groups to check (more than {MAX_GROUPS})"
            for g in masks:
                moving, cross = model.split(g)
                t_max = math.inf
                for idx, r in cross:
                    d = contacts[idx].dist[e ^ r]
                    if d < t_max:
                        t_max = d
                if t_max == math.inf:
                    return (
                        f"configuration {n}: parts {_label([names[i] for i in moving])} "
                        f"escape along {'+-'[e % 2]}{AXES[a]}"
                    )
                limit = t_max + eps
                found: set[Number] = set()
                for idx, r in cross:
                    lst = contacts[idx].stops[e ^ r]
                    if lst and lst[0] <= limit:
                        found.update(lst[: bisect_right(lst, limit)])
                stops = sorted(found)
                if not lattice:  # one stop per alignment (within eps)
                    stops = [t for i, t in enumerate(stops) if i == 0 or t - stops[i - 1] > eps]
                cols = [i * D + a for i in moving]
                for t in stops:
                    nxt = list(conf)
                    for col in cols:
                        nxt[col] += s * t
                    if not known(tuple(nxt)):
                        return (
                            f"configuration {n} is not closed: moving "
                            f"{_label([names[i] for i in moving])} by {'+-'[e % 2]}{length(t)} "
                            f"along {AXES[a]} leaves the set"
                        )
        return None

    failures: list[str] = []
    for n, conf in enumerate(configurations):
        if n % 64 == 0:
            check_time(deadline)
        fault = first_fault(n, conf)
        if fault is not None:
            failures.append(fault)
            if len(failures) >= MAX_FAILURES:
                break
    return failures
