"""Configuration-space constraints of translational planning (paper §4.1, §4.3).

Every part but the base translates by an offset ``p_i`` (``D`` coordinates); the base stays at
its start offset. For convex pieces ``A`` of part ``i`` and ``B`` of part ``j`` the obstacle
``K = B (+) (-A) = {y : N y <= c}`` (:func:`assemblyplan.geometry.obstacles.obstacle_halfspaces`)
holds the relative offsets ``y = p_i - p_j`` at which their interiors overlap. Outside ``K`` is
the disjunction over its facets ``f`` of ``n_f . (p_i - p_j) >= c_f``; embedded in the compound
space that is a row with ``2 D`` nonzeros (``D`` at the base). A *cell* chooses one facet of
some obstacles; its region is the intersection of the chosen half-spaces.

Coordinates are normalised (:func:`normalisation`): centred on the assembly's bounding box and
divided by the size of its largest part (the diagonal of that part's own bounding box), so one
tolerance serves every model; :meth:`TranslationalSystem.offsets` maps a point back to the
user's units. The unit does not grow with the distances between parts: a part far away does
not shrink the others to nothing in normalised units, where the LP's absolute
tolerances would swallow their geometry.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]
>>> asm = make_assembly("two", 2, [planar_part("A", sq(0, 0)), planar_part("B", sq(1, 0))])
>>> s = compile_translational(asm)
>>> s.d, len(s.obstacles), s.obstacles[0].normals.shape
(2, 1, (4, 2))
"""

from __future__ import annotations

import bisect
import functools
import itertools
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import overload

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.constraints.local import LocalObstacles, PairTrees
from assemblyplan.geometry.bvh import BoxTree
from assemblyplan.geometry.obstacles import box_obstacle, obstacle_halfspaces
from assemblyplan.problem import Assembly, Part
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "LOCAL_PAIRS",
    "Obstacle",
    "Obstacles",
    "TranslationalSystem",
    "compile_translational",
    "normalisation",
    "restrict",
]

FloatArray = NDArray[np.float64]

BOX_BATCH = 1 << 16
"""Obstacles of pairs of box parts computed at once (bounds the memory between budget checks)."""
LOCAL_PAIRS = 1_000
"""Pairs of pieces beyond which a system that is not all boxes builds its obstacles locally."""


@dataclass(frozen=True, eq=False)
class Obstacle:
    """One convex configuration-space obstacle, with its facets as rows of the compound space.

    Attributes
    ----------
    id : int
        Position in :attr:`TranslationalSystem.obstacles`.
    i, j : int
        The parts (``p_i - p_j`` inside means overlap); ``i < j``.
    piece_i, piece_j : int
        The pieces of those parts.
    normals : (f, D) float array
        Unit outer normals of ``K``.
    offsets : (f,) float array
        ``K = {y : normals @ y <= offsets}`` (normalised units).
    rows : (f, d) float array
        Facet ``f`` outside as ``rows[f] @ x >= rhs[f]``.
    rhs : (f,) float array
        Right-hand sides (the base's fixed offset folded in).
    """

    id: int
    i: int
    j: int
    piece_i: int
    piece_j: int
    normals: FloatArray
    offsets: FloatArray
    rows: FloatArray
    rhs: FloatArray


class Obstacles(Sequence[Obstacle]):
    """The obstacles of a system in order; those of a pair of box unions are kept as arrays
    and made into :class:`Obstacle` values when first read (a large orthogonal assembly has
    thousands, and the group-move search needs only their boxes and parts).

    Examples
    --------
    >>> obs = Obstacles()
    >>> N = np.array([[1.0], [-1.0]])
    >>> cf = np.array([[[2.0, -1.0], [5.0, -4.0]]])  # one piece against two: two intervals
    >>> obs.add_boxes(0, 1, N, cf, np.zeros((2, 1)), cf)
    >>> len(obs), obs[1].offsets.tolist(), obs.pairs()[1].tolist()
    (2, [5.0, -4.0], [1, 1])
    """

    def __init__(self) -> None:
        self._items: list[Obstacle | None] = []
        self._blocks: list[
            tuple[
                int,
                int,
                int,
                FloatArray,
                FloatArray,
                FloatArray | Callable[[], FloatArray],
                FloatArray,
            ]
        ] = []
        self._starts: list[int] = []  # where each block begins
        self._runs: list[tuple[int, int, int]] = []  # (i, j, count): the parts, in order

    def add(self, ob: Obstacle) -> None:
        """Append one obstacle (its ``id`` must be its position)."""
        assert ob.id == len(self._items)
        self._items.append(ob)
        self._run(ob.i, ob.j, 1)

    def _run(self, i: int, j: int, count: int) -> None:
        if self._runs and self._runs[-1][:2] == (i, j):
            self._runs[-1] = (i, j, self._runs[-1][2] + count)
        else:
            self._runs.append((i, j, count))

    def add_boxes(
        self,
        i: int,
        j: int,
        normals: FloatArray,
        offsets: FloatArray,
        rows: FloatArray | Callable[[], FloatArray],
        rhs: FloatArray,
    ) -> None:
        """Append the obstacles of pieces ``a`` of ``i`` against pieces ``b`` of ``j``
        (``offsets[a, b]``, ``rhs[a, b]``), all with the facets ``normals`` and ``rows``
        (or a function making them, called when an obstacle of the block is first read)."""
        n0, count = len(self._items), offsets.shape[0] * offsets.shape[1]
        self._starts.append(n0)
        self._blocks.append((n0, i, j, normals, offsets, rows, rhs))
        self._items.extend([None] * count)
        self._run(i, j, count)

    def __len__(self) -> int:
        return len(self._items)

    @overload
    def __getitem__(self, index: int) -> Obstacle: ...

    @overload
    def __getitem__(self, index: slice) -> list[Obstacle]: ...

    def __getitem__(self, index: int | slice) -> Obstacle | list[Obstacle]:
        if isinstance(index, slice):
            return [self[t] for t in range(*index.indices(len(self)))]
        if index < 0:
            index += len(self._items)
        ob = self._items[index]
        if ob is None:
            at = bisect.bisect_right(self._starts, index) - 1
            n0, i, j, N, cf, rows, rhs = self._blocks[at]
            if callable(rows):
                rows = rows()
                self._blocks[at] = (n0, i, j, N, cf, rows, rhs)
            a, b = divmod(index - n0, cf.shape[1])
            ob = self._items[index] = Obstacle(index, i, j, a, b, N, cf[a, b], rows, rhs[a, b])
        return ob

    def __iter__(self) -> Iterator[Obstacle]:
        for t, ob in enumerate(self._items):
            yield self[t] if ob is None else ob

    def box_blocks(self) -> Iterator[tuple[int, int, int, FloatArray, FloatArray]]:
        """The blocks of pairs of box unions, in order: first obstacle, parts ``i, j``, facet
        normals and offsets ``(na, nb, f)`` (obstacles added one by one are not in them, see
        :meth:`all_boxes`)."""
        for n0, i, j, N, cf, _, _ in self._blocks:
            yield n0, i, j, N, cf

    def all_boxes(self) -> bool:
        """Whether every obstacle is in a block of a pair of box unions."""
        return sum(cf.shape[0] * cf.shape[1] for _, _, _, _, cf, _, _ in self._blocks) == len(self)

    def pairs(self) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """The parts ``i`` and ``j`` of every obstacle, as two arrays (no obstacle is made)."""
        if not self._runs:
            return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
        i, j, count = np.array(self._runs, dtype=np.intp).T
        return np.repeat(i, count), np.repeat(j, count)


@dataclass(frozen=True, eq=False)
class TranslationalSystem:
    """Compiled translational constraints of an assembly in a given placement.

    Attributes
    ----------
    names : tuple of str
    base : int
        The fixed part.
    dimension : int
        ``D``, 2 or 3.
    columns : dict of int to int
        First column of each free part's offset.
    d : int
        ``D (k - 1)``.
    obstacles : Obstacles
        A sequence of :class:`Obstacle` (those of box pairs made when first read).
    start : (d,) float array
        The start configuration (normalised units).
    fixed : (D,) float array
        The base's offset (normalised units).
    scale : float
        User units per normalised unit: the size of the largest part (:func:`normalisation`).
    boxes : tuple of two (n, D) float arrays, or None
        When every obstacle is an axis-aligned box (all parts unions of boxes): the boxes'
        ``lo`` and ``hi`` corners, in the order of ``obstacles``.
    tol : Tolerance
        The thresholds every search on this system decides with.
    overlap : bool
        Whether the obstacles are shrunk by an overlap allowance (paper §6): the stops of the
        group-move search are then off the parts' lattice, and it is not used.
    """

    names: tuple[str, ...]
    base: int
    dimension: int
    columns: dict[int, int]
    d: int
    obstacles: Obstacles
    start: FloatArray
    fixed: FloatArray
    scale: float
    boxes: tuple[FloatArray, FloatArray] | None = None
    tol: Tolerance = DEFAULT_TOLERANCE
    overlap: bool = False
    local: LocalObstacles | None = None

    def offsets(self, x: FloatArray) -> FloatArray:
        """``(k, D)`` offsets of all parts in the user's units at configuration ``x``."""
        D = self.dimension
        out = np.zeros((len(self.names), D))
        out[self.base] = self.fixed
        for part, c in self.columns.items():
            out[part] = x[c : c + D]
        return out * self.scale

    def velocities(self, u: FloatArray) -> FloatArray:
        """``(k, D)`` velocities of all parts for a direction ``u`` (the base's is 0)."""
        D = self.dimension
        out = np.zeros((len(self.names), D))
        for part, c in self.columns.items():
            out[part] = u[c : c + D]
        return out


def normalisation(assembly: Assembly) -> tuple[FloatArray, float]:
    """The frame compiled systems work in: a centre and a unit of length (user units).

    The centre is that of the assembly's bounding box; the unit the largest size of a part,
    each part's size the diagonal of its own bounding box (1.0 for an assembly of points). The
    unit depends on the parts, not on where they lie: moving a part far away, or adding one,
    does not change it, and normalised coordinates of each part stay of order 1 or less.

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> sq = lambda x, y, s: [[x, y], [x + s, y], [x + s, y + s], [x, y + s]]
    >>> asm = make_assembly("far", 2, [planar_part("A", sq(0, 0, 3)),
    ...                                planar_part("B", sq(1e6, 0, 4))])
    >>> centre, unit = normalisation(asm)
    >>> centre.tolist(), unit, round(asm.scale)
    ([500002.0, 2.0], 5.656854249492381, 1000004)
    """
    lo, hi = assembly.bounds
    unit = 0.0
    for part in assembly.parts:
        b = part.bounds
        unit = max(unit, float(np.linalg.norm(b[1] - b[0])))
    return (lo + hi) / 2, unit or 1.0


def compile_translational(
    assembly: Assembly,
    offsets: Mapping[str, Sequence[float]] | None = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    local: bool | None = None,
) -> TranslationalSystem:
    """Compile the obstacles of every pair of pieces of an assembly, or prepare to build them
    as the search reaches them (paper §5.4, :mod:`~assemblyplan.constraints.local`).

    The assembly's overlap allowance (paper §6, :class:`~assemblyplan.overlap.Overlap`)
    shrinks each obstacle by its pair of pieces' ``eps`` along every facet normal: its rows
    become ``a.x >= b - eps``.

    Parameters
    ----------
    assembly : Assembly
    offsets : mapping of part name to offset, or None
        Where the parts are now (user units; missing parts at 0). The start configuration.
    tol : Tolerance
        Kept on the system: the searches on it decide with these thresholds.
    budget : Budget or None
        Checked once per pair of parts: compiling a large assembly is part of the command's
        time (raises :class:`~assemblyplan.budget.Exhausted` when it is gone).
    local : bool or None
        Build obstacles locally (``system.local``; ``system.obstacles`` then holds those built
        so far): ``True``, ``False``, or ``None`` for when some part is not a union of boxes
        and some part is a mesh (``Part.surface``) or the pairs of pieces number more than
        :data:`LOCAL_PAIRS`.

    Returns
    -------
    TranslationalSystem
    """
    D = assembly.dimension
    k = len(assembly.parts)
    base = assembly.index(assembly.base)
    centre, scale = normalisation(assembly)
    pieces = _Normalised(assembly.parts, centre, scale)
    columns, d, start, fixed = _placement(k, D, base, assembly.index, offsets, scale)
    boxes = [part.boxes for part in assembly.parts]  # user units: only read for None here
    overlap = assembly.overlap.nonzero
    obstacles = Obstacles()
    box_lo: list[FloatArray] = []
    box_hi: list[FloatArray] = []
    all_boxes = all(bx is not None for p in boxes for bx in p)
    if local is None:  # meshes, or many pairs of pieces, that are not all boxes
        counts = np.array([len(p.pieces) for p in assembly.parts], dtype=np.int64)
        many = int((counts.sum() ** 2 - (counts**2).sum()) // 2)  # pairs of pieces of two parts
        meshes = any(part.surface is not None for part in assembly.parts)
        local = not all_boxes and (meshes or many > LOCAL_PAIRS)

    def shift_of(i: int, j: int) -> FloatArray:
        return _base_shift(i, j, columns, fixed)

    def normals_of(i: int, a: int) -> FloatArray:
        if D != 3:
            return np.zeros((0, D))
        if boxes[i][a] is not None:
            return np.vstack([np.eye(3), -np.eye(3)])
        return assembly.parts[i].normals(a)

    def eps_of(i: int, a: int, j: int, b: int) -> float:
        return assembly.eps(i, a, j, b) / scale if overlap else 0.0

    def build(i: int, j: int, a: int, b: int) -> int:
        if D == 3 and boxes[i][a] is None and boxes[j][b] is None:  # facets from Gauss maps
            pi, pj = assembly.parts[i], assembly.parts[j]
            N, c = pi.facets(a, pj, b, tol)  # about the parts' centres, kept on the parts
            cf = (c + N @ (pj.centre - pi.centre)) / scale
        else:
            N, cf = obstacle_halfspaces(pieces[i][a], pieces[j][b], tol=tol)
        eps = eps_of(i, a, j, b)
        if eps:  # paper §6: a.x >= b - eps
            cf = cf - eps
        rhs = np.array(cf, dtype=np.float64) + N @ shift_of(i, j)
        rhs.setflags(write=False)
        rows = _pair_rows(N, i, j, columns, d, D)
        ob = Obstacle(len(obstacles), i, j, a, b, np.asarray(N), np.asarray(cf), rows, rhs)
        obstacles.add(ob)
        return ob.id

    lazy = None
    if local:
        trees = [BoxTree.of(*_piece_boxes(p)) for p in pieces.all()]
        lazy = LocalObstacles(
            [
                PairTrees(i, j, trees[i], trees[j], columns.get(i), columns.get(j))
                for i in range(k)
                for j in range(i + 1, k)
            ],
            fixed,
            build,
            pieces.all(),
            eps_of,
            normals_of,
        )
    eager = () if lazy is not None else ((i, j) for i in range(k) for j in range(i + 1, k))
    boxed = [all(bx is not None for bx in p) for p in boxes]
    table = _BoxTable.of(boxes, boxed, D, centre, scale) if lazy is None and any(boxed) else None
    N_box, _ = box_obstacle((np.zeros(D), np.ones(D)), (np.zeros(D), np.ones(D)))
    # the pairs of box parts, in the order of the loop below, many at a time
    blocks = iter(()) if table is None else table.all_pairs(k, boxed, budget)
    for i, j in eager:
        if budget is not None:
            budget.check()
        shift = shift_of(i, j)
        if boxed[i] and boxed[j]:  # boxes: every obstacle [lo_B - hi_A, hi_B - lo_A], +-e_a
            klo, khi, cf_all = next(blocks)
            if overlap:  # paper §6: every facet moves in by the pair's eps
                eps = _eps(assembly, i, j, klo.shape[0], klo.shape[1], scale)[:, :, None]
                klo, khi = klo + eps, khi - eps
                cf_all = np.empty((*klo.shape[:2], 2 * D))
                cf_all[..., 0::2] = khi
                cf_all[..., 1::2] = -klo
                cf_all.setflags(write=False)
            rhs_all = cf_all + (N_box @ shift) if shift.any() else cf_all
            rhs_all.setflags(write=False)
            rows = functools.partial(_pair_rows, N_box, i, j, columns, d, D)
            obstacles.add_boxes(i, j, N_box, cf_all, rows, rhs_all)
            box_lo.append(klo.reshape(-1, D))
            box_hi.append(khi.reshape(-1, D))
            continue
        for a in range(len(assembly.parts[i].pieces)):
            for b in range(len(assembly.parts[j].pieces)):
                build(i, j, a, b)
    box_table = None
    if all_boxes and lazy is None:
        shape = (len(obstacles), D)
        lo_arr = np.concatenate(box_lo).reshape(shape) if box_lo else np.zeros(shape)
        hi_arr = np.concatenate(box_hi).reshape(shape) if box_hi else np.zeros(shape)
        lo_arr.setflags(write=False)
        hi_arr.setflags(write=False)
        box_table = (lo_arr, hi_arr)
    return TranslationalSystem(
        assembly.names,
        base,
        D,
        columns,
        d,
        obstacles,
        start,
        fixed,
        scale,
        box_table,
        tol,
        overlap,
        lazy,
    )


def _placement(
    k: int,
    D: int,
    base: int,
    index: Callable[[str], int],
    offsets: Mapping[str, Sequence[float]] | None,
    scale: float,
) -> tuple[dict[int, int], int, FloatArray, FloatArray]:
    """The compound space of ``k`` parts with ``base`` fixed: each free part's first column,
    the dimension, the start configuration (read-only) and the base's fixed offset, from the
    parts' ``offsets`` in user units (``index`` maps a name to its part; missing parts at 0)."""
    columns = {t: D * c for c, t in enumerate(t for t in range(k) if t != base)}
    off = np.zeros((k, D))
    for name, v in (offsets or {}).items():
        off[index(name)] = np.asarray(v, dtype=np.float64) / scale
    start = np.zeros(D * (k - 1))
    for t, c in columns.items():
        start[c : c + D] = off[t]
    start.setflags(write=False)
    return columns, D * (k - 1), start, off[base].copy()


def _base_shift(i: int, j: int, columns: Mapping[int, int], fixed: FloatArray) -> FloatArray:
    """The base's fixed offset folded into the right-hand sides of pair ``i, j``."""
    shift = np.zeros(len(fixed))
    if i not in columns:
        shift -= fixed
    if j not in columns:
        shift += fixed
    return shift


def restrict(
    system: TranslationalSystem,
    parts: Sequence[int],
    base: int,
    offsets: Mapping[str, Sequence[float]] | None = None,
) -> TranslationalSystem | None:
    """The system of the subassembly of some parts, derived from the system of the whole
    without compiling, when every obstacle is a box (``None`` otherwise).

    A pair's obstacles do not depend on the other parts, and offsets are measured from the
    input placement, so the subassembly's obstacles are its pairs' obstacles in the whole, in
    the same order as its own compilation makes them; only the columns of the compound space,
    the base's fixed offset folded into the right-hand sides, and the start change. The
    derived system keeps the frame of the whole (its centre and unit of length,
    :func:`normalisation`), so its coordinates are those of the whole; an overlap allowance
    or obstacles built locally are not derived (the allowance is per pair of pieces; a local
    system has not built them all).

    Parameters
    ----------
    system : TranslationalSystem
    parts : sequence of int
        The subassembly's parts, ascending (the input order, as
        :meth:`~assemblyplan.problem.Assembly.subassembly` keeps it).
    base : int
        Its fixed part (one of ``parts``).
    offsets : mapping of part name to offset, or None
        Where its parts are now (user units; missing parts at 0).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABCD")]
    >>> whole = compile_translational(make_assembly("row", 3, row))
    >>> sub = restrict(whole, [1, 3], 1, {"B": (0, 0, 2)})
    >>> sub.names, sub.base, len(sub.obstacles), sub.offsets(sub.start).tolist()
    (('B', 'D'), 0, 1, [[0.0, 0.0, 2.0], [0.0, 0.0, 0.0]])
    """
    obs = system.obstacles
    if system.boxes is None or system.overlap or system.local is not None or not obs.all_boxes():
        return None
    D, scale = system.dimension, system.scale
    new = {old: t for t, old in enumerate(parts)}
    b = new[base]
    index = {system.names[old]: t for old, t in new.items()}
    columns, d, start, fixed = _placement(len(parts), D, b, index.__getitem__, offsets, scale)
    out = Obstacles()
    keep: list[NDArray[np.intp]] = []
    lo_all, hi_all = system.boxes
    for n0, i, j, N, cf in obs.box_blocks():
        if i not in new or j not in new:
            continue
        ni, nj = new[i], new[j]
        shift = _base_shift(ni, nj, columns, fixed)
        rhs = cf + (N @ shift) if shift.any() else cf
        rhs.setflags(write=False)
        rows = functools.partial(_pair_rows, N, ni, nj, columns, d, D)
        out.add_boxes(ni, nj, N, cf, rows, rhs)
        keep.append(np.arange(n0, n0 + cf.shape[0] * cf.shape[1], dtype=np.intp))
    at = np.concatenate(keep) if keep else np.zeros(0, dtype=np.intp)
    lo, hi = lo_all[at], hi_all[at]
    lo.setflags(write=False)
    hi.setflags(write=False)
    return TranslationalSystem(
        tuple(system.names[i] for i in parts), b, D, columns, d, out, start, fixed, scale,
        (lo, hi), system.tol, False, None,
    )  # fmt: skip


@dataclass(frozen=True)
class _BoxTable:
    """The boxes of every part that is a union of boxes, stacked: ``lo``, ``hi`` of shape
    ``(P, D)`` and each part's slice, so a pair's obstacles are two broadcasts."""

    lo: FloatArray
    hi: FloatArray
    start: tuple[int, ...]

    @staticmethod
    def of(
        boxes: Sequence[Sequence[tuple[FloatArray, FloatArray] | None]],
        boxed: Sequence[bool],
        D: int,
        centre: FloatArray,
        scale: float,
    ) -> _BoxTable:
        """The boxes (user units) of the parts ``boxed``, normalised: ``(x - centre) / scale``."""
        corners = [bx for p, ok in zip(boxes, boxed, strict=True) if ok for bx in p]
        counts = [len(p) if ok else 0 for p, ok in zip(boxes, boxed, strict=True)]
        lo = np.array([c[0] for c in corners], dtype=np.float64).reshape(-1, D)  # type: ignore[index]
        hi = np.array([c[1] for c in corners], dtype=np.float64).reshape(-1, D)  # type: ignore[index]
        return _BoxTable(
            (lo - centre) / scale, (hi - centre) / scale, (0, *itertools.accumulate(counts))
        )

    def all_pairs(
        self, k: int, boxed: Sequence[bool], budget: Budget | None
    ) -> Iterator[tuple[FloatArray, FloatArray, FloatArray]]:
        """For every pair ``i < j`` of the ``k`` parts that are both unions of boxes, in order:
        the lower and upper corners ``(na, nb, D)`` of its obstacles, ``[lo_B - hi_A, hi_B -
        lo_A]``, and their facet offsets ``(na, nb, 2 D)`` along ``+e_0, -e_0, ...``
        (read-only), computed many pairs at a time (at most :data:`BOX_BATCH` obstacles, the
        ``budget`` checked between batches)."""
        D = self.lo.shape[1]
        first: NDArray[np.int64] = np.asarray(self.start[:-1], dtype=np.int64)
        counts: NDArray[np.int64] = np.asarray(self.start[1:], dtype=np.int64) - first
        both = np.asarray(boxed, dtype=bool)
        for i in range(k):  # the pairs of part i with the later ones, in batches
            if not both[i]:
                continue
            later = np.flatnonzero(both[i + 1 :]) + i + 1
            done = 0
            while done < len(later):
                if budget is not None:
                    budget.check()
                sizes = counts[i] * counts[later[done:]]
                upto = done + max(1, int(np.searchsorted(np.cumsum(sizes), BOX_BATCH, "right")))
                pj = later[done:upto]
                sizes = counts[i] * counts[pj]
                ends = np.cumsum(sizes)
                total = int(ends[-1])
                of = np.repeat(np.arange(len(pj)), sizes)  # the pair of every obstacle
                local = np.arange(total, dtype=np.int64) - (ends - sizes)[of]
                nb = counts[pj][of]
                a = (first[i] + np.floor_divide(local, nb)).astype(np.intp)
                b = (first[pj][of] + np.remainder(local, nb)).astype(np.intp)
                klo = self.lo[b] - self.hi[a]
                khi = self.hi[b] - self.lo[a]
                cf = np.empty((total, 2 * D))
                cf[:, 0::2] = khi
                cf[:, 1::2] = -klo
                for arr in (klo, khi, cf):
                    arr.setflags(write=False)
                for p, j in enumerate(pj.tolist()):
                    block = slice(int(ends[p] - sizes[p]), int(ends[p]))
                    shape = (int(counts[i]), int(counts[j]))
                    yield (
                        klo[block].reshape(*shape, D),
                        khi[block].reshape(*shape, D),
                        cf[block].reshape(*shape, 2 * D),
                    )
                done = upto


class _Normalised(Sequence[list[FloatArray]]):
    """Each part's pieces in normalised coordinates, ``(p - centre) / scale``, made when first
    read (a pair of box parts never reads them)."""

    def __init__(self, parts: Sequence[Part], centre: FloatArray, scale: float) -> None:
        self._parts, self._centre, self._scale = parts, centre, scale
        self._made: dict[int, list[FloatArray]] = {}

    def __len__(self) -> int:
        return len(self._parts)

    @overload
    def __getitem__(self, index: int) -> list[FloatArray]: ...

    @overload
    def __getitem__(self, index: slice) -> list[list[FloatArray]]: ...

    def __getitem__(self, index: int | slice) -> list[FloatArray] | list[list[FloatArray]]:
        if isinstance(index, slice):
            return [self[t] for t in range(*index.indices(len(self)))]
        made = self._made.get(index)
        if made is None:
            part = self._parts[index]
            made = self._made[index] = [(p - self._centre) / self._scale for p in part.pieces]
        return made

    def all(self) -> list[list[FloatArray]]:
        """Every part's pieces."""
        return [self[t] for t in range(len(self))]


def _piece_boxes(pieces: Sequence[FloatArray]) -> tuple[FloatArray, FloatArray]:
    """``(lo, hi)``: the corners of every piece's bounding box."""
    return np.array([p.min(axis=0) for p in pieces]), np.array([p.max(axis=0) for p in pieces])


def _eps(assembly: Assembly, i: int, j: int, na: int, nb: int, scale: float) -> FloatArray:
    """The overlap allowance of every pair of pieces of parts ``i`` and ``j`` (normalised)."""
    if not assembly.overlap.nonzero:
        return np.zeros((na, nb))
    return np.array([[assembly.eps(i, a, j, b) / scale for b in range(nb)] for a in range(na)])


def _pair_rows(
    N: FloatArray, i: int, j: int, columns: Mapping[int, int], d: int, D: int
) -> FloatArray:
    """Facet rows ``N (p_i - p_j)`` in the compound space (read-only)."""
    rows = np.zeros((len(N), d))
    if i in columns:
        rows[:, columns[i] : columns[i] + D] += N
    if j in columns:
        rows[:, columns[j] : columns[j] + D] -= N
    rows.setflags(write=False)
    return rows
