"""The group-move search against a straightforward reference, and its parts one by one.

The reference below is the move model written the plain way: every subset of the free parts
tried along every axis direction, its reach measured box against box, every whole step of a
move a configuration (BurrTools' model). On random caged polycubes (fixed seeds) the search
must give the same verdict and the same fewest number of moves, and when it proves the puzzle
interlocked its certificate must list exactly the configurations the reference reaches. The
distance table and the groups are each checked against a direct
computation.
"""

from __future__ import annotations

import itertools
import math
from collections import deque

import numpy as np
import pytest

from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners import movekernel, moves
from assemblyplan.planners.moves import contact_pairs, search_moves
from assemblyplan.problem import Assembly, make_assembly, spatial_part

Box = tuple[int, int, int, int, int, int]

# -- the reference ---------------------------------------------------------------------------


def _ahead(a: Box, pa: tuple[int, ...], b: Box, pb: tuple[int, ...], axis: int, s: int) -> float:
    """How far box ``a`` at offset ``pa`` slides along ``s e_axis`` before its interior meets
    box ``b`` at ``pb`` (``inf``: never)."""
    for c in range(3):
        if c != axis and not (a[c] + pa[c] < b[c + 3] + pb[c] and b[c] + pb[c] < a[c + 3] + pa[c]):
            return math.inf  # apart across the motion
    if s > 0:
        gap = (b[axis] + pb[axis]) - (a[axis + 3] + pa[axis])
    else:
        gap = (a[axis] + pa[axis]) - (b[axis + 3] + pb[axis])
    return gap if gap >= 0 else math.inf  # behind (they cannot overlap: the state is free)


def reference_moves(parts: list[list[Box]]) -> tuple[int | None, set[tuple[tuple[int, ...], ...]]]:
    """Fewest moves before a group escapes (``None``: interlocked) and the configurations
    reached; part 0 stays, a move is one subset of the others along one axis by whole steps."""
    k = len(parts)
    start = ((0, 0, 0),) * k
    depth = {start: 0}
    queue = deque([start])
    subsets = [g for r in range(1, k) for g in itertools.combinations(range(1, k), r)]
    while queue:
        state = queue.popleft()
        for axis, s, group in itertools.product(range(3), (1, -1), subsets):
            reach = min(
                (
                    _ahead(a, state[i], b, state[j], axis, s)
                    for i in group
                    for j in range(k)
                    if j not in group
                    for a in parts[i]
                    for b in parts[j]
                ),
                default=math.inf,
            )
            if reach == math.inf:
                return depth[state], set(depth)
            for t in range(1, int(reach) + 1):
                nxt = list(state)
                for i in group:
                    p = list(nxt[i])
                    p[axis] += s * t
                    nxt[i] = tuple(p)
                key = tuple(nxt)
                if key not in depth:
                    depth[key] = depth[state] + 1
                    queue.append(key)
    return None, set(depth)


# -- random caged polycubes ------------------------------------------------------------------


def caged_polycubes(seed: int) -> list[list[Box]]:
    """A cage (part 0) around a box of 3 x 2-3 x 1-2 cells holding 1-3 polycubes (some cells
    left empty), with one or two windows (rectangles of a face's cells) cut into the cage, all
    as unit voxels merged into runs along x."""
    rng = np.random.default_rng(seed)
    size = (3, int(rng.integers(2, 4)), int(rng.integers(1, 3)))
    inner = set(itertools.product(*(range(1, m + 1) for m in size)))
    cage = set(itertools.product(*(range(m + 2) for m in size))) - inner
    for _ in range(int(rng.integers(1, 3))):
        axis = int(rng.integers(3))
        side = 0 if rng.random() < 0.5 else size[axis] + 1
        lo = [int(rng.integers(1, m + 1)) for m in size]
        ext = [int(rng.integers(1, 3)) for _ in size]
        cage -= {
            c
            for c in cage
            if c[axis] == side
            and all(lo[a] <= c[a] < lo[a] + ext[a] for a in range(3) if a != axis)
        }
    cells = sorted(inner)
    k = int(rng.integers(1, 4))
    seeds = [cells[int(i)] for i in rng.choice(len(cells), size=k, replace=False)]
    owner = {c: i for i, c in enumerate(seeds)}
    frontier = list(seeds)
    while frontier:
        c = frontier.pop(int(rng.integers(len(frontier))))
        for a, sign in itertools.product(range(3), (1, -1)):
            n = tuple(c[b] + (sign if b == a else 0) for b in range(3))
            if n in inner and n not in owner and rng.random() < 0.4:
                owner[n] = owner[c]
                frontier.append(n)
    pieces = [[c for c, o in owner.items() if o == i] for i in range(k)]
    return [_runs(sorted(cage))] + [_runs(p) for p in pieces]


def _runs(cells: list[tuple[int, ...]]) -> list[Box]:
    out: list[Box] = []
    todo = set(cells)
    for c in sorted(cells):
        if c not in todo:
            continue
        x1 = c[0]
        while (x1 + 1, c[1], c[2]) in todo:
            x1 += 1
        todo -= {(x, c[1], c[2]) for x in range(c[0], x1 + 1)}
        out.append((c[0], c[1], c[2], x1 + 1, c[1] + 1, c[2] + 1))
    return out


def _assembly(parts: list[list[Box]], scale: float = 1.0, shift: float = 0.0) -> Assembly:
    built = [
        spatial_part(f"P{i}", boxes=[[v * scale + shift for v in b] for b in boxes])
        for i, boxes in enumerate(parts)
    ]
    return make_assembly("caged", 3, built)


SEEDS = range(60)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_search_agrees_with_the_reference(seed: int) -> None:
    parts = caged_polycubes(seed)
    fewest, reached = reference_moves(parts)
    r = search_moves(compile_translational(_assembly(parts)), budget=Budget(60))
    if fewest is None:
        assert r.verdict == "interlocked"
        assert r.certificate is not None and r.certificate["step"] == 1.0
        found = {tuple(map(tuple, c)) for c in r.certificate["configurations"]}
        assert found == reached
    else:
        assert r.verdict == "disassemblable"
        assert r.stats["moves"] == fewest == len(r.path) - 1


@pytest.mark.parametrize("seed", range(0, 60, 6))
def test_configurations_of_equal_hash_are_told_apart(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With a hash that is the same for every configuration, every lookup is a clash: the
    search must still tell configurations apart exactly."""
    parts = caged_polycubes(seed)
    expected = search_moves(compile_translational(_assembly(parts)))
    monkeypatch.setattr(moves, "ONE_HASH", True)
    r = search_moves(compile_translational(_assembly(parts)))
    assert (r.verdict, r.stats["nodes"], r.stats.get("moves")) == (
        expected.verdict,
        expected.stats["nodes"],
        expected.stats.get("moves"),
    )
    assert r.certificate == expected.certificate


def test_the_random_puzzles_have_both_answers() -> None:
    """The seeds give interlocked and separable puzzles, some needing several moves."""
    answers = [reference_moves(caged_polycubes(seed))[0] for seed in SEEDS]
    assert None in answers and 0 in answers
    assert max(a for a in answers if a is not None) >= 3


@pytest.mark.parametrize("seed", range(0, 60, 4))
def test_off_the_lattice_the_search_agrees_with_itself_on_it(seed: int) -> None:
    """Scaled by an irrational factor the boxes lie on no lattice: the float search (with its
    tolerance) gives the same verdict, moves and (when interlocked) number of configurations."""
    parts = caged_polycubes(seed)
    on = search_moves(compile_translational(_assembly(parts)))
    off = search_moves(compile_translational(_assembly(parts, math.sqrt(2), math.pi)))
    assert off.stats["exact"] is False and on.stats["exact"] is True
    assert (off.verdict, off.stats.get("moves")) == (on.verdict, on.stats.get("moves"))
    if on.verdict == "interlocked":
        assert off.certificate is not None and on.certificate is not None
        assert len(off.certificate["configurations"]) == len(on.certificate["configurations"])


def test_a_cell_budget_stops_at_its_count_inside_a_batch() -> None:
    stuck = [p for p in map(caged_polycubes, SEEDS) if reference_moves(p)[0] is None]
    parts = max(stuck, key=lambda p: len(reference_moves(p)[1]))
    full = search_moves(compile_translational(_assembly(parts)))
    assert full.verdict == "interlocked" and full.stats["nodes"] > 3
    budget = Budget(cells=3)
    cut = search_moves(compile_translational(_assembly(parts)), budget=budget)
    assert (cut.verdict, cut.reason, cut.stats["nodes"]) == ("unknown", "cell_budget", 3)


def test_many_parts_use_masks_of_several_words() -> None:
    """Beyond 64 parts a bit mask takes several words: a stack of 70 plates in a tube open at
    the top comes apart (the top plate lifts off), and every plate rests on the next."""
    tube = [[0, 0, 0, 3, 3, 1], [0, 0, 1, 1, 3, 72], [2, 0, 1, 3, 3, 72], [1, 0, 1, 2, 1, 72]]
    tube.append([1, 2, 1, 2, 3, 72])
    plates = [spatial_part(f"L{i}", boxes=[[1, 1, 1 + i, 2, 2, 2 + i]]) for i in range(70)]
    system = compile_translational(
        make_assembly("tube", 3, [spatial_part("T", boxes=tube), *plates])
    )
    r = search_moves(system)
    assert r.verdict == "disassemblable" and r.stats["moves"] == 0
    assert r.direction is not None and r.direction[-1] > 0  # the top plate, upwards
    assert len(contact_pairs(system)) == 70 + 69


# -- the distance table ----------------------------------------------------------------------


def _direct(lo: np.ndarray, hi: np.ndarray, y: np.ndarray, eps: float) -> np.ndarray:
    """Free distances of one offset ``y`` against boxes ``lo, hi``, box by box."""
    D = len(y)
    out = np.full(2 * D, np.inf)
    for a in range(D):
        for b in range(len(lo)):
            across = all(lo[b, c] + eps < y[c] < hi[b, c] - eps for c in range(D) if c != a)
            if not across:
                continue
            if y[a] <= lo[b, a] + eps:
                out[2 * a] = min(out[2 * a], max(lo[b, a] - y[a], 0.0))
            if y[a] >= hi[b, a] - eps:
                out[2 * a + 1] = min(out[2 * a + 1], max(y[a] - hi[b, a], 0.0))
    return out


def _by_pair(lo, hi, i, j):
    """The boxes sorted by pair, as the compiled search takes them."""
    order = np.lexsort((j, i))
    lo, hi, i, j = lo[order], hi[order], i[order].astype(np.int64), j[order].astype(np.int64)
    new = np.ones(len(i), dtype=bool)
    new[1:] = (i[1:] != i[:-1]) | (j[1:] != j[:-1])
    pstart = new.nonzero()[0].astype(np.int64)
    pcount = np.diff(np.append(pstart, len(i))).astype(np.int64)
    return lo, hi, i[pstart].copy(), j[pstart].copy(), pstart, pcount


@pytest.mark.parametrize("integral", [True, False])
def test_the_free_distances_agree_with_the_boxes(integral: bool) -> None:
    rng = np.random.default_rng(7)
    k, n, D = 4, 30, 3
    lo = rng.integers(-4, 3, size=(n, D)).astype(float)
    hi = lo + rng.integers(1, 4, size=(n, D))
    i = rng.integers(0, k - 1, size=n)
    j = i + rng.integers(1, k - i)
    eps = 0.0
    if not integral:
        lo, hi, eps = lo * 0.7 + 0.01, hi * 0.7 + 0.01, 1e-9
    lo, hi, pi, pj, pstart, pcount = _by_pair(lo, hi, i, j)
    # one frame for every configuration: its table of distances (dense on a lattice, a hash
    # otherwise) is filled by the earlier ones and read by the later
    frame = movekernel.Frame(
        k=k, D=D, exact=integral, eps=eps, key_step=1e-9, small_steps=8,
        lo=lo, hi=hi, pi=pi, pj=pj, pstart=pstart, pcount=pcount,
    )  # fmt: skip
    for _ in range(50):
        P = rng.integers(-4, 4, size=(k, D)).astype(float)
        if not integral:
            P = P * 0.7 + rng.choice([0.0, 0.01], size=P.shape)  # on the faces and off them
        raw = frame.distances(P.ravel())
        got = np.frombuffer(raw).reshape(len(pi), 2 * D)
        for p in range(len(pi)):
            sel = slice(pstart[p], pstart[p] + pcount[p])
            y = P[pi[p]] - P[pj[p]]
            assert np.array_equal(got[p], _direct(lo[sel], hi[sel], y, eps))


# -- groups ----------------------------------------------------------------------------------


def _closed_by_brute_force(push: list[int], base: int) -> list[int]:
    k = len(push)
    out = []
    for g in range(1, 1 << k):
        if g >> base & 1:
            continue
        if all(push[i] & ~g == 0 for i in range(k) if g >> i & 1):
            out.append(g)
    return sorted(out, key=lambda m: (m.bit_count(), m))


def _groups(push: list[int], base: int) -> list[int]:
    """The compiled search's groups for the push masks ``push`` (Python integers)."""
    k = len(push)
    W = (k + 63) // 64
    words = np.array([(m >> (64 * w)) & (2**64 - 1) for m in push for w in range(W)], np.uint64)
    raw = np.frombuffer(movekernel.groups(k, base, words), dtype=np.uint64).reshape(-1, W)
    return [sum(int(x) << (64 * w) for w, x in enumerate(row)) for row in raw]


def test_the_groups_are_every_closed_set() -> None:
    rng = np.random.default_rng(3)
    k = 6
    for _ in range(300):
        bits = rng.random((k, k)) < rng.choice([0.05, 0.2, 0.4])
        np.fill_diagonal(bits, False)
        push = [int(sum(1 << j for j in range(k) if bits[i, j])) for i in range(k)]
        for base in (0, 3):
            assert _groups(push, base) == _closed_by_brute_force(push, base)


def test_the_groups_of_a_chain_across_words() -> None:
    # 1 pushes 2, 2 pushes 3: the closed sets are {3}, {2, 3}, {1, 2, 3}
    assert _groups([0, 0b0100, 0b1000, 0], 0) == [0b1000, 0b1100, 0b1110]
    # the same chain among 70 parts, shifted past the first word; the others push the base
    k, at = 70, 64
    push = [1] * k
    push[0] = 0
    push[at + 1], push[at + 2], push[at + 3] = 1 << (at + 2), 1 << (at + 3), 0
    want = [1 << (at + 3), (1 << (at + 3)) | (1 << (at + 2)), 0b111 << (at + 1)]
    assert _groups(push, 0) == want
