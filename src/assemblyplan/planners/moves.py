"""Orthogonal assemblies: breadth-first search over group moves along the axes (``docs/design.md``,
"Orthogonal assemblies").

When every obstacle is an axis-aligned box (the parts are unions of axis-aligned boxes), every
constraint of the configuration space is a bound on a difference of two coordinates along one
axis, and the free space is a union of faces of the arrangement of the hyperplanes
``p_i^a - p_j^a = c``. Its one-dimensional faces are the motions in which a set of parts moves
together along one axis while the others stay (the rank condition of an edge forces all moving
coordinates to move equally, along one axis), and its vertices are the configurations where
those motions stop: where some face of a moving part aligns with a face of a part that stays.
Connectivity of a union of faces is connectivity of its one-skeleton, and an unbounded pointed
face has an unbounded edge, so this search over **vertices** (node identity: the configuration
itself, not a constraint set) and **edges** (successors: every group that can move along
``+-x, +-y, +-z``, stopped at every alignment on the way) decides the first separation of the
continuous model exactly; it is BurrTools' move model, made exact for any box coordinates.

* At a configuration, part ``i`` is *blocked* by part ``j`` in direction ``s e_a`` when some
  obstacle of the pair has the relative offset on its face ``a`` with the other coordinates
  strictly inside (face contact ahead). A group that can move must be closed under blocking
  and must not contain the base.
* A group slides until its first collision; the stops are all alignments of its parts' faces
  with the other parts' faces along the way. Sliding forever (no collision ahead) is a
  separation: the group and the rest come apart.
* Breadth first, so the first separation found uses the fewest moves (one move = one group
  along one axis, as BurrTools counts them).
* When the queue runs out the configurations visited are closed under every move and none of
  them lets a group escape: the answer ``interlocked`` comes with that set as its certificate
  (``SearchResult.certificate``, kind ``closed_moves``, see :func:`search_moves`), which
  :func:`assemblyplan.checker.moves_certificate.check_closed_moves` re-expands without the
  planners.

The search itself is compiled (``movekernel.c``, built with the package): the free distance
of every pair along every axis direction read off its obstacle boxes (cached per pair and
relative offset), the groups from the pushes of each configuration and direction (a fixed
point on bit masks, then the unions of closures), each group's reach, its stops and the
successors, deduplicated in a hash set of the configurations' identities compared in full. The
compiled frame (:func:`search_frame`, one per system) keeps the boxes and what is read off
them for every later search: the other separations of a complete disassembly, and the
searches of its subassemblies (:mod:`assemblyplan.planners.move_tree`). Python keeps the
lattice and the units, the budget (:class:`BudgetTick`: the search asks for a number of
configurations at a time), the escapes a caller may turn down, and the answer.

Every threshold comes from the system's :class:`~assemblyplan.tolerance.Tolerance`
(``system.tol``): ``length`` for alignments and for the identity of configurations,
``roundoff`` for the test that an obstacle's normals are the axes, ``integral`` for the test
that every coordinate lies on a lattice (then all arithmetic is on integers, exactly).

Examples
--------
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> from assemblyplan.planners.moves import is_orthogonal, search_moves
>>> shell = [[0, 0, 0, 4, 4, 1], [0, 0, 3, 4, 4, 4], [0, 0, 1, 1, 4, 3], [1, 0, 1, 3, 1, 3],
...          [1, 3, 1, 3, 4, 3], [3, 0, 1, 4, 1, 3], [3, 3, 1, 4, 4, 3]]
>>> asm = make_assembly("window", 3, [spatial_part("shell", boxes=shell),
...                                  spatial_part("cube", boxes=[[1, 1, 1, 3, 3, 3]])])
>>> system = compile_translational(asm)
>>> is_orthogonal(system)
True
>>> r = search_moves(system)
>>> r.verdict, len(r.path) - 1, r.direction.round(6).tolist()
('disassemblable', 0, [1.0, 0.0, 0.0])

With the window shut (a cube of side 1 in a cavity of side 2) the cube has 8 places, and the
certificate lists them, in whole steps of 1 (the lattice of the coordinates):

>>> shut = make_assembly("shut", 3, [spatial_part("shell", boxes=[*shell, [3, 1, 1, 4, 3, 3]]),
...                                  spatial_part("cube", boxes=[[1, 1, 1, 2, 2, 2]])])
>>> r = search_moves(compile_translational(shut))
>>> r.verdict, r.certificate["kind"], r.certificate["step"], len(r.certificate["configurations"])
('interlocked', 'closed_moves', 1.0, 8)
>>> r.certificate["configurations"][:2]
[[[0, 0, 0], [0, 0, 0]], [[0, 0, 0], [1, 0, 0]]]
>>> from assemblyplan.budget import Budget
>>> r = search_moves(compile_translational(shut), budget=Budget(cells=1))
>>> r.verdict, r.reason, r.certificate
('unknown', 'cell_budget', None)
"""

from __future__ import annotations

import contextlib
import time
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.planners import movekernel
from assemblyplan.planners.search_result import SearchResult

__all__ = [
    "BudgetTick",
    "SearchFrame",
    "closed_moves_certificate",
    "contact_pairs",
    "is_orthogonal",
    "search_frame",
    "search_moves",
    "start_steps",
]

FloatArray = NDArray[np.float64]
LATTICE_DIVISIONS = (1, 2, 4, 5, 8, 10, 16, 20, 32, 64, 100, 1000)
"""Lattices tried: steps of ``1 / m`` user units for these ``m``, coarsest first."""
LATTICE_RANGE = 2**40
"""Largest coordinate in lattice steps (beyond it a float search is kept)."""
CERTIFICATE_LIMIT = 200_000
"""Most configurations written into an ``interlocked`` certificate."""
SMALL_STEPS = 8
"""On a lattice, a move of at most this many steps stops at every step (as BurrTools moves);
a longer one stops at the alignments of faces only."""
CHUNK = 256
"""Configurations the compiled search may expand before it asks the budget again."""
ONE_HASH = False
"""Give every configuration the same hash (a test that they are still told apart in full)."""
PROGRESS_EVERY = 200
"""Configurations between two progress reports."""


@dataclass(frozen=True)
class _Boxes:
    """Obstacles as boxes: ``lo, hi`` of shape ``(n, D)``, and their parts ``i, j``."""

    lo: FloatArray
    hi: FloatArray
    i: NDArray[np.intp]
    j: NDArray[np.intp]


_BOXES: weakref.WeakKeyDictionary[TranslationalSystem, _Boxes | None] = weakref.WeakKeyDictionary()
_FRAMES: weakref.WeakKeyDictionary[TranslationalSystem, SearchFrame] = weakref.WeakKeyDictionary()


def _as_boxes(system: TranslationalSystem) -> _Boxes | None:
    """The system's obstacles as boxes (``None`` when some is not one), made once per system."""
    if system not in _BOXES:
        _BOXES[system] = _boxes_of(system)
    return _BOXES[system]


def _boxes_of(system: TranslationalSystem) -> _Boxes | None:
    if system.local is not None:  # obstacles built as reached (paper §5.4): not all known
        return None
    D = system.dimension
    n = len(system.obstacles)
    if system.boxes is not None and n:
        ii, jj = system.obstacles.pairs()
        return _Boxes(system.boxes[0], system.boxes[1], ii, jj)
    if n == 0:
        D0 = np.zeros((0, D))
        return _Boxes(D0, D0, np.zeros(0, np.intp), np.zeros(0, np.intp))
    if any(len(ob.offsets) != 2 * D for ob in system.obstacles):
        return None
    N = np.stack([ob.normals for ob in system.obstacles])  # (n, 2D, D)
    c = np.stack([ob.offsets for ob in system.obstacles])  # (n, 2D)
    mag = np.abs(N)
    axis = mag.argmax(axis=2)  # (n, 2D)
    top = np.take_along_axis(N, axis[:, :, None], axis=2)[:, :, 0]
    rtol = system.tol.roundoff
    if (np.abs(np.abs(top) - 1.0) > rtol).any() or (mag.sum(axis=2) - 1.0 > rtol).any():
        return None
    lo = np.full((n, D), np.nan)
    hi = np.full((n, D), np.nan)
    rows = np.repeat(np.arange(n), 2 * D).reshape(n, 2 * D)
    up = top > 0
    hi[rows[up], axis[up]] = c[up]
    lo[rows[~up], axis[~up]] = -c[~up]
    if np.isnan(lo).any() or np.isnan(hi).any():
        return None
    ii = np.array([ob.i for ob in system.obstacles], dtype=np.intp)
    jj = np.array([ob.j for ob in system.obstacles], dtype=np.intp)
    return _Boxes(lo, hi, ii, jj)


def is_orthogonal(system: TranslationalSystem) -> bool:
    """Whether every obstacle is an axis-aligned box (all constraints bound one difference)
    of the parts' own lattice: not shrunk by an overlap allowance (paper §6), and all built
    (a system that builds its obstacles locally, paper §5.4, is not known to be)."""
    return not system.overlap and _as_boxes(system) is not None


def _positions(system: TranslationalSystem, x: FloatArray) -> FloatArray:
    D = system.dimension
    P = np.zeros((len(system.names), D))
    P[system.base] = system.fixed
    for part, c in system.columns.items():
        P[part] = x[c : c + D]
    return P


def _lattice(system: TranslationalSystem, boxes: _Boxes) -> int | None:
    """``m`` such that every box face (from the assembly's centre) and start offset is a whole
    multiple of ``1 / m`` user units, if one of :data:`LATTICE_DIVISIONS` fits and the step is
    no longer than the smallest obstacle (parts of 1e-9 units are not on the unit lattice)."""
    values = np.concatenate([boxes.lo.ravel(), boxes.hi.ravel(), system.start, system.fixed])
    extent = float((boxes.hi - boxes.lo).min(initial=np.inf))
    for m in LATTICE_DIVISIONS:
        unit = _unit(system, m)
        v = values / unit
        if (
            np.abs(v - np.round(v)).max(initial=0.0) <= system.tol.integral
            and np.abs(v).max(initial=0) < LATTICE_RANGE
            and extent / unit >= 1 - system.tol.integral  # the step resolves every obstacle
        ):
            return m
    return None


def _unit(system: TranslationalSystem, lattice: int | None) -> float:
    """The search's unit of length (normalised): the lattice step, or 1 without a lattice."""
    return 1.0 if lattice is None else 1.0 / system.scale / lattice


@dataclass(frozen=True)
class SearchFrame:
    """How a system is searched: the lattice (``None``: floats), the unit of the search (the
    lattice step, normalised), the tolerance of contacts and of the identity of configurations,
    the pairs of parts with obstacles (``pi``, ``pj``, sorted) and the compiled frame
    (``kernel``: the obstacle boxes in the search's units by pair, and what is read off them,
    shared by every search of the system and of its subassemblies)."""

    lattice: int | None
    unit: float
    eps: float
    key_step: float
    pi: NDArray[np.int64]
    pj: NDArray[np.int64]
    kernel: movekernel.Frame

    @property
    def exact(self) -> bool:
        return self.lattice is not None

    @property
    def pairs(self) -> list[tuple[int, int]]:
        """The pairs of parts with obstacles, sorted."""
        return list(zip(self.pi.tolist(), self.pj.tolist(), strict=True))


def search_frame(system: TranslationalSystem, what: str = "the move search") -> SearchFrame:
    """The search frame of an orthogonal system, made once per system (a complete disassembly
    searches a system and its subassemblies in it); ``ValueError`` naming ``what`` when the
    system is not orthogonal."""
    frame = _FRAMES.get(system)
    if frame is None:
        boxes = _as_boxes(system)
        if boxes is None:
            raise ValueError(f"{what} needs an orthogonal assembly (axis-aligned boxes)")
        lattice = _lattice(system, boxes)
        unit = _unit(system, lattice)
        eps = 0.0 if lattice is not None else system.tol.length / unit
        key = boxes.i.astype(np.int64) * len(system.names) + boxes.j
        if (np.diff(key) >= 0).all():  # in pair order already (as compiled)
            lo, hi, i, j = boxes.lo / unit, boxes.hi / unit, boxes.i, boxes.j
        else:
            order = np.argsort(key, kind="stable")
            lo, hi = boxes.lo[order] / unit, boxes.hi[order] / unit
            i, j = boxes.i[order], boxes.j[order]
        if lattice is not None:
            lo, hi = np.round(lo), np.round(hi)
        i, j = i.astype(np.int64), j.astype(np.int64)
        new = np.ones(len(i), dtype=bool)
        new[1:] = (i[1:] != i[:-1]) | (j[1:] != j[:-1])
        pstart = new.nonzero()[0].astype(np.int64)
        pcount = np.diff(np.append(pstart, len(i))).astype(np.int64)
        pi, pj = i[pstart].copy(), j[pstart].copy()
        kernel = movekernel.Frame(
            k=len(system.names), D=system.dimension, exact=lattice is not None, eps=eps,
            key_step=system.tol.length / unit, small_steps=SMALL_STEPS,
            lo=np.ascontiguousarray(lo), hi=np.ascontiguousarray(hi), pi=pi, pj=pj,
            pstart=pstart, pcount=pcount,
        )  # fmt: skip
        frame = SearchFrame(lattice, unit, eps, system.tol.length / unit, pi, pj, kernel)
        _FRAMES[system] = frame
    return frame


def start_steps(system: TranslationalSystem, frame: SearchFrame) -> FloatArray:
    """The start configuration ``(k, D)`` in the search's units (whole steps on a lattice)."""
    P0 = _positions(system, system.start) / frame.unit
    return np.round(P0) if frame.exact else P0


class BudgetTick:
    """The budget protocol of the compiled searches: called as ``tick(done, frontier)`` with
    the configurations expanded since the last call and those queued, it spends the ones done,
    counts them in ``stats["nodes"]``, reports progress every :data:`PROGRESS_EVERY`
    configurations, and answers how many more may be expanded (at most :data:`CHUNK`, and no
    more than a cell budget has left; 0 stops the search, and :attr:`stopped` then holds why).
    A search that ends by itself calls it once more with ``frontier`` -1, to spend its last
    configurations (the answer stands even if the time ran out meanwhile)."""

    def __init__(self, budget: Budget, stats: dict[str, Any]) -> None:
        self.budget = budget
        self.stats = stats
        self.stopped: list[Exhausted] = []

    def __call__(self, done: int, frontier: int) -> int:
        budget, stats = self.budget, self.stats
        before = stats["nodes"]
        stats["nodes"] += done
        if frontier < 0:  # the search is over
            with contextlib.suppress(Exhausted):
                budget.spend(done)
            return 0
        if stats["nodes"] // PROGRESS_EVERY > before // PROGRESS_EVERY:
            budget.report({**stats, "frontier": frontier})
        try:
            budget.spend(done)
            room = None if budget.cells is None else budget.cells - budget.spent
            n = min(CHUNK, frontier) if room is None else min(CHUNK, frontier, room)
            if n <= 0:
                budget.spend()  # the next configuration is one too many
            return n
        except Exhausted as exc:
            self.stopped.append(exc)
            return 0


def _path(parents: NDArray[np.int64], node: int) -> list[int]:
    """The configurations from the start to ``node``."""
    out = []
    while node >= 0:
        out.append(node)
        node = int(parents[node])
    return out[::-1]


def _escape(system: TranslationalSystem, member: NDArray[np.bool_], e: int) -> FloatArray:
    """The unit direction of the group ``member`` sliding along ``e``."""
    u = np.zeros(system.d)
    for part in member.nonzero()[0].tolist():
        u[system.columns[part] + e // 2] = 1.0 if e % 2 == 0 else -1.0
    return u / np.linalg.norm(u)


def search_moves(
    system: TranslationalSystem,
    *,
    budget: Budget | None = None,
    accept: Callable[[FloatArray], bool] | None = None,
) -> SearchResult:
    """Fewest group moves along the axes to the first separation of an orthogonal assembly.

    Parameters
    ----------
    system : TranslationalSystem
        Must be orthogonal (:func:`is_orthogonal`). Its ``tol`` gives every threshold.
    budget : Budget or None
        Spent once per configuration expanded (a cell budget stops at exactly its count) and
        checked for the time every :data:`CHUNK` configurations at most; running out gives "unknown"
        with the budget's reason. Its progress callback gets the statistics every few hundred
        configurations. ``None``: no limit.
    accept : callable or None
        Called with each separating direction found; the search ends at the first one
        accepted (default: the first one) and goes on past the others.

    Returns
    -------
    SearchResult
        ``path``: the configurations after each move (normalised); ``direction``: the escape
        (the moving group along one axis); ``stats["nodes"]`` counts configurations expanded,
        ``stats["moves"]`` the moves of the path; ``reason`` for "unknown".

        For "interlocked" (and only when ``accept`` rejected no separation: otherwise the
        set is not escape-free) ``certificate`` is the closed set of configurations::

            {"kind": "closed_moves", "parts": [names in system order], "base": name,
             "step": s or None, "start": [offset per part],
             "configurations": [[offset per part] per configuration]}

        Offsets are each part's offset from its placement in the input, in the user's units;
        on a lattice (``step`` a number) they are whole numbers of steps (offset ``step * n``,
        so a checker can be exact). ``start`` is where the search began (one of the
        configurations). Without a certificate ``stats["certificate"]`` says why:
        ``"too large"`` (more than :data:`CERTIFICATE_LIMIT` configurations) or
        ``"escapes rejected"``.
    """
    frame = search_frame(system, "search_moves")
    budget = Budget() if budget is None else budget
    t0 = time.perf_counter()
    D, k, base = system.dimension, len(system.names), system.base
    stats: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles), "utests": 0}
    stats["exact"] = frame.exact
    tick = BudgetTick(budget, stats)

    def finish(verdict: str, **kw: Any) -> SearchResult:
        stats.update(lp_calls=0, seconds=time.perf_counter() - t0)
        return SearchResult(verdict, stats=stats, **kw)

    def escapes(members: list[int], e: int) -> bool:
        assert accept is not None
        member = np.zeros(k, dtype=bool)
        member[members] = True
        return accept(_escape(system, member, e))

    try:
        budget.check()
    except Exhausted as exc:
        return finish("unknown", reason=exc.reason.value)
    r = frame.kernel.search(
        base, np.ascontiguousarray(start_steps(system, frame).ravel()),
        None if accept is None else escapes, tick, collide=ONE_HASH,
    )  # fmt: skip
    states = np.frombuffer(r["positions"], dtype=np.float64).reshape(-1, k, D)
    parents = np.frombuffer(r["parents"], dtype=np.int64)
    stats["nodes"] = int(r["expanded"])
    if r["status"] == 2:  # the budget stopped it (and said why)
        assert tick.stopped, "the search stopped with budget to spare"
        stats["frontier"] = int(r["seen"]) - int(r["expanded"])
        return finish("unknown", reason=tick.stopped[0].reason.value)
    if r["status"] == 1:
        node = int(r["node"])
        stats["frontier"] = int(r["seen"]) - node - 1
        path = [_config(system, states[q] * frame.unit) for q in _path(parents, node)]
        stats["moves"] = len(path) - 1
        member = np.zeros(k, dtype=bool)
        member[r["members"]] = True
        return finish("disassemblable", path=path, direction=_escape(system, member, r["e"]))
    stats["frontier"] = 0
    certificate = None
    if r["rejected"]:
        stats["certificate"] = "escapes rejected"
    elif len(states) > CERTIFICATE_LIMIT:
        stats["certificate"] = "too large"
    else:
        certificate = _certificate(system, states, frame.lattice)
    return finish("interlocked", certificate=certificate)


def _certificate(
    system: TranslationalSystem, states: FloatArray, lattice: int | None
) -> dict[str, Any]:
    return closed_moves_certificate(
        system.names, system.names[system.base], states, lattice, system.scale
    )


def closed_moves_certificate(
    names: Sequence[str], base: str, states: FloatArray, lattice: int | None, scale: float
) -> dict[str, Any]:
    """The ``closed_moves`` certificate of the configurations ``states`` (``(n, k, D)``, in the
    search's units, the first one the start) of the parts ``names``: their offsets in the
    user's units, in whole steps of ``1 / lattice`` on a lattice (see :func:`search_moves`)."""
    if lattice is not None:  # positions are already whole numbers of steps
        configurations: list[Any] = states.astype(np.int64).tolist()
        step: float | None = 1.0 / lattice
    else:
        configurations = (states * scale).tolist()
        step = None
    return {
        "kind": "closed_moves",
        "parts": list(names),
        "base": base,
        "step": step,
        "start": configurations[0],
        "configurations": configurations,
    }


def contact_pairs(system: TranslationalSystem) -> list[tuple[int, int]]:
    """The pairs of parts in face contact at the start (one blocks the other along an axis).

    The move search's analogue of the reduced D-node graph: parts that touch nowhere cannot
    block each other's first moves.

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> from assemblyplan.constraints.translational import compile_translational
    >>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABC")]
    >>> contact_pairs(compile_translational(make_assembly("row", 3, row)))
    [(0, 1), (1, 2)]
    """
    frame = search_frame(system, "contact_pairs")
    raw = frame.kernel.distances(np.ascontiguousarray(start_steps(system, frame).ravel()))
    dist: FloatArray = np.frombuffer(raw, dtype=np.float64).reshape(len(frame.pi), -1)
    touching = np.any(dist <= frame.eps, axis=1).tolist()
    return [pair for pair, hit in zip(frame.pairs, touching, strict=True) if hit]


def _config(system: TranslationalSystem, P: FloatArray) -> FloatArray:
    x = np.zeros(system.d)
    for part, c in system.columns.items():
        x[c : c + system.dimension] = P[part]
    return x
