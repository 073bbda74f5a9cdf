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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["MAX_GROUPS", "check_closed_moves"]

MAX_GROUPS = 4096
"""Most movable groups checked in one direction of one configuration."""
MAX_FAILURES = 10
"""The check stops after this many failures."""
MAX_STEPS = 2**40
"""Largest coordinate, in lattice steps, accepted (int64 sums stay exact)."""
AXES = "xyz"

Array = NDArray[Any]


@dataclass
class _Pair:
    """Two parts ``p < q`` (indices into the certificate's parts) and the boxes of offsets
    ``y = o_p - o_q`` at which their boxes' interiors meet: ``lo < y < hi`` (one row per pair
    of boxes, ``lo = lo_q - hi_p``, ``hi = hi_q - lo_p``). Its faces along axis ``a`` are the
    offsets at which a face of ``p`` aligns with an opposite face of ``q``."""

    p: int
    q: int
    lo: Array
    hi: Array
    faces: list[Array]


class _Model:
    """The move model on one certificate's parts, in working units (steps or user units)."""

    def __init__(self, pairs: list[_Pair], k: int, D: int, base: int, eps: Any) -> None:
        self.pairs, self.k, self.D, self.base, self.eps = pairs, k, D, base, eps
        self.cache: dict[tuple[int, bytes], tuple[bool, list[float], list[bool]]] = {}
        self.group_cache: dict[tuple[int, ...], list[int] | None] = {}
        self.split_cache: dict[int, tuple[list[int], list[tuple[int, int]]]] = {}

    def contact(self, idx: int, y: Array) -> tuple[bool, list[float], list[bool]]:
        """For pair ``idx`` at relative offset ``y``: whether the interiors meet; the free
        distance of ``p`` relative to ``q`` along ``+e_0, -e_0, +e_1, ...``; whether each is
        blocked (face contact ahead, distance 0)."""
        ck = (idx, y.tobytes())
        out = self.cache.get(ck)
        if out is not None:
            return out
        pair, eps = self.pairs[idx], self.eps
        inside = (y > pair.lo + eps) & (y < pair.hi - eps)  # per box and axis
        count = inside.sum(axis=1)
        collide = bool((count == self.D).any())
        dist: list[float] = []
        blocked: list[bool] = []
        for a in range(self.D):
            # the cross-sections overlap (open): every other axis strictly inside
            across = (count - inside[:, a]) == self.D - 1
            ahead_p = pair.lo[:, a] - y[a]  # p moving + reaches q's box through its low face
            ahead_m = y[a] - pair.hi[:, a]  # p moving - reaches it through its high face
            for ahead in (ahead_p, ahead_m):
                sel = across & (ahead >= -eps)
                d = float(np.maximum(ahead[sel], 0).min()) if sel.any() else math.inf
                dist.append(d)
                blocked.append(d <= eps)
        out = (collide, dist, blocked)
        self.cache[ck] = out
        return out

    def split(self, g: int) -> tuple[list[int], list[tuple[int, int]]]:
        """The parts of group ``g`` and its crossing pairs: ``(pair, +1)`` when ``p`` moves
        (``y`` along the motion), ``(pair, -1)`` when ``q`` does."""
        out = self.split_cache.get(g)
        if out is None:
            moving = [i for i in range(self.k) if g >> i & 1]
            cross = [
                (idx, 1 if g >> pair.p & 1 else -1)
                for idx, pair in enumerate(self.pairs)
                if (g >> pair.p & 1) != (g >> pair.q & 1)
            ]
            out = self.split_cache[g] = (moving, cross)
        return out

    def groups(self, adj: list[int]) -> list[int] | None:
        """Bitmasks of the sets closed under ``adj`` without the base (``None``: too many)."""
        ak = tuple(adj)
        if ak in self.group_cache:
            return self.group_cache[ak]
        closures = []
        for i in range(self.k):
            if i == self.base:
                continue
            mask, todo = 1 << i, [i]
            while todo:
                j = todo.pop()
                new = adj[j] & ~mask
                mask |= new
                todo.extend(b for b in range(self.k) if new >> b & 1)
            if not mask >> self.base & 1:
                closures.append(mask)
        found: set[int] = set(closures)
        todo_masks = list(found)
        out: list[int] | None = None
        while todo_masks and len(found) <= MAX_GROUPS:
            g = todo_masks.pop()
            for c in closures:
                u = g | c
                if u not in found:
                    found.add(u)
                    todo_masks.append(u)
        if len(found) <= MAX_GROUPS:
            out = sorted(found)
        self.group_cache[ak] = out
        return out


def _fail(message: str) -> list[str]:
    return [message]


def _label(names: Sequence[str]) -> str:
    return "(" + ", ".join(names) + ")"


def check_closed_moves(
    assembly: Assembly, group: Mapping[str, Any], tol: Tolerance = DEFAULT_TOLERANCE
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
    tol : Tolerance
        ``integral`` reads box coordinates as whole steps; ``length`` (relative to the parts'
        size) equates lengths without a lattice.

    Returns
    -------
    list of str
        One message per fault found (at most :data:`MAX_FAILURES`); empty when the set is
        collision-free, contains the start, lets no group escape and is closed under every
        move of the model: then the parts cannot be taken apart.
    """
    if not isinstance(group, Mapping) or group.get("kind") != "closed_moves":
        return _fail("certificate: kind must be 'closed_moves'")
    names = group.get("parts")
    if (
        not isinstance(names, Sequence)
        or isinstance(names, str)
        or not names
        or not all(isinstance(n, str) for n in names)
    ):
        return _fail("certificate: parts must be a non-empty list of part names")
    names = list(names)
    missing = [n for n in names if n not in assembly.names]
    if missing:
        return _fail(f"certificate: parts {missing} are not in the assembly")
    if len(set(names)) != len(names):
        return _fail("certificate: parts are listed twice")
    base_name = group.get("base")
    if base_name not in names:
        return _fail(f"certificate: base {base_name!r} is not one of its parts")
    base = names.index(base_name)
    k, D = len(names), assembly.dimension
    step = group.get("step")
    lattice = step is not None
    if lattice and (
        isinstance(step, bool)
        or not isinstance(step, int | float)
        or not math.isfinite(step)
        or step <= 0
    ):
        return _fail(f"certificate: step must be a positive number or null; got {step!r}")

    # the parts' boxes: lo, hi (user units) and owner
    lo_list, hi_list, owner = [], [], []
    for idx, name in enumerate(names):
        for box in assembly.part(name).boxes:
            if box is None:
                return _fail(f"part {name} is not a union of axis-aligned boxes")
            lo_list.append(np.asarray(box[0], dtype=np.float64))
            hi_list.append(np.asarray(box[1], dtype=np.float64))
            owner.append(idx)
    lo_f, hi_f = np.array(lo_list), np.array(hi_list)
    own = np.array(owner)
    size = float(np.linalg.norm(hi_f.max(axis=0) - lo_f.min(axis=0))) or 1.0

    def offsets(value: Any, what: str, many: bool) -> Array | str:
        shape_error = f"certificate: {what} must give {D} numbers for each of the {k} parts"
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            return shape_error
        if arr.shape[int(many) :] != (k, D) or arr.ndim != 2 + int(many):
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
        return _fail("certificate: configurations must be a non-empty list")
    C = offsets(configs, "configurations", True)
    if isinstance(C, str):
        return _fail(C)
    start = offsets(group.get("start", [[0] * D] * k), "start", False)
    if isinstance(start, str):
        return _fail(start)

    # working units: whole steps from the lowest face, or user units
    eps: Any
    if lattice:
        origin = lo_f.min(axis=0)
        steps = [(lo_f - origin) / step, (hi_f - origin) / step]
        for v in steps:
            bad = np.abs(v - np.round(v)) > tol.integral
            if bad.any() or (np.abs(v) >= MAX_STEPS).any():
                row = int(np.nonzero(bad.any(axis=1) | (np.abs(v) >= MAX_STEPS).any(axis=1))[0][0])
                return _fail(
                    f"part {names[own[row]]}: a box face is not a whole number of steps "
                    f"(step {step:g})"
                )
        lo, hi = (np.round(v).astype(np.int64) for v in steps)
        eps = 0
    else:
        lo, hi = lo_f, hi_f
        eps = tol.length * size
    pairs = []
    for p in range(k):
        for q in range(p + 1, k):
            bp, bq = own == p, own == q
            plo = (lo[bq][None, :, :] - hi[bp][:, None, :]).reshape(-1, D)
            phi = (hi[bq][None, :, :] - lo[bp][:, None, :]).reshape(-1, D)
            faces = [np.unique(np.concatenate([plo[:, a], phi[:, a]])) for a in range(D)]
            pairs.append(_Pair(p, q, plo, phi, faces))
    model = _Model(pairs, k, D, base, eps)

    # membership: whole steps exactly, floats on a grid of eps (neighbours tried near halves)
    def key(c: Array) -> bytes:
        if lattice:
            return np.ascontiguousarray(c, dtype=np.int64).tobytes()
        return np.round(c / eps).astype(np.int64).tobytes()

    members = {key(c) for c in C}

    def known(c: Array) -> bool:
        if key(c) in members:
            return True
        if lattice:
            return False
        v = (c / eps).ravel()
        near = np.nonzero(np.abs(v - np.floor(v) - 0.5) < 0.25)[0][:8]
        r = np.round(v).astype(np.int64)
        for m in range(1, 1 << len(near)):  # the other rounding of coordinates near a half
            alt = r.copy()
            for b, pos in enumerate(near):
                if m >> b & 1:
                    alt[pos] = np.floor(v[pos]) if r[pos] > v[pos] else np.ceil(v[pos])
            if alt.tobytes() in members:
                return True
        return False

    if not known(start):
        return _fail("the start configuration is not in the set")

    def fmt(t: Any) -> str:
        return f"{float(t) * step:.12g}" if lattice else f"{float(t):.12g}"

    def first_fault(n: int, conf: Array) -> str | None:
        """The first fault of configuration ``n``, or ``None``."""
        if not (np.abs(conf[base] - start[base]) <= eps).all():
            return f"configuration {n} moves the base {names[base]}"
        info = []
        adj = [[0] * k for _ in range(ndir)]
        for idx, pair in enumerate(pairs):
            collide, dist, blocked = model.contact(idx, conf[pair.p] - conf[pair.q])
            if collide:
                return f"configuration {n}: parts {names[pair.p]} and {names[pair.q]} overlap"
            info.append(dist)
            for e in range(ndir):
                if blocked[e]:
                    adj[e][pair.p] |= 1 << pair.q  # p moving along e pushes q
                    adj[e ^ 1][pair.q] |= 1 << pair.p  # q moving against e pushes p
        for e in range(ndir):
            a, s = e // 2, 1 if e % 2 == 0 else -1
            along = ("+" if s > 0 else "-") + AXES[a]
            masks = model.groups(adj[e])
            if masks is None:
                return f"configuration {n}: too many groups to check (more than {MAX_GROUPS})"
            for g in masks:
                moving, cross = model.split(g)
                label = _label([names[i] for i in moving])
                t_max = min(info[idx][e if r > 0 else e ^ 1] for idx, r in cross)
                if t_max == math.inf:
                    return f"configuration {n}: parts {label} escape along {along}"
                stops: list[Array] = []
                for idx, r in cross:
                    pair = pairs[idx]
                    ya = conf[pair.p][a] - conf[pair.q][a]
                    f = pair.faces[a]
                    if r * s > 0:  # y_a grows: the faces above it
                        t = f[np.searchsorted(f, ya + eps, side="right") :] - ya
                    else:  # y_a shrinks: the faces below it
                        t = ya - f[: np.searchsorted(f, ya - eps, side="left")]
                    stops.append(t[t <= t_max + eps])
                ts = np.sort(np.concatenate(stops))
                if len(ts) > 1:  # one stop per alignment (within eps)
                    ts = ts[np.concatenate([[True], np.diff(ts) > eps])]
                for t in ts:
                    nxt = conf.copy()
                    nxt[moving, a] += s * t
                    if not known(nxt):
                        return (
                            f"configuration {n} is not closed: moving {label} by "
                            f"{along[0]}{fmt(t)} along {AXES[a]} leaves the set"
                        )
        return None

    failures: list[str] = []
    ndir = 2 * D
    for n, conf in enumerate(C):
        fault = first_fault(n, conf)
        if fault is not None:
            failures.append(fault)
            if len(failures) >= MAX_FAILURES:
                break
    return failures
