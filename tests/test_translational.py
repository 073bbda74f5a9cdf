"""The translational planner (paper §4.3): verdicts against a brute-force lattice search,
reduced against unreduced search, invariances, complete disassembly, verified plans."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from assemblyplan.api import load, plan
from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.errors import InputError
from assemblyplan.planners.moves import is_orthogonal, search_moves
from assemblyplan.planners.translational import search
from assemblyplan.problem import make_assembly, planar_part, spatial_part
from lattice_oracle import lattice_separable


def sq(x, y, w=1.0, h=1.0):
    return [[x, y], [x + w, y], [x + w, y + h], [x, y + h]]


def polyomino_part(name, cells, shift=(0, 0), scale=1.0):
    shape = shapely.union_all([shapely.box(x, y, x + 1, y + 1) for x, y in cells])
    shape = shapely.simplify(shape, 0)
    if shape.geom_type != "Polygon":
        raise InputError("not one polygon")

    def tr(ring):
        return [[(px + shift[0]) * scale, (py + shift[1]) * scale] for px, py in ring[:-1]]

    return planar_part(
        name, tr(list(shape.exterior.coords)), [tr(list(h.coords)) for h in shape.interiors]
    )


def _grow(cells, seeds, rnd, p):
    """Polyominoes grown from ``seeds`` over ``cells`` (edge neighbours, each with chance p)."""
    owner = {c: i for i, c in enumerate(seeds)}
    frontier = list(seeds)
    while frontier:
        c = frontier.pop(rnd.randrange(len(frontier)))
        for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            n = (c[0] + dx, c[1] + dy)
            if n in cells and n not in owner and rnd.random() < p:
                owner[n] = owner[c]
                frontier.append(n)
    return [frozenset(c for c, o in owner.items() if o == i) for i in range(len(seeds))]


@st.composite
def framed_assembly(draw):
    """A frame (the base, part 0) around a small rectangle cut into 1-3 polyominoes, with 0-2
    openings in the frame: interlocked and separable cases both occur, some needing several
    moves through an opening."""
    w, h = draw(st.integers(1, 3)), draw(st.integers(1, 3))
    inner = [(x, y) for x in range(1, w + 1) for y in range(1, h + 1)]
    border = [(x, y) for x in range(w + 2) for y in range(h + 2) if (x, y) not in inner]
    corners = {(0, 0), (w + 1, 0), (0, h + 1), (w + 1, h + 1)}
    sides = [c for c in border if c not in corners]
    opens = draw(st.lists(st.sampled_from(sides), max_size=2, unique=True))
    frame = frozenset(c for c in border if c not in opens)
    k = min(draw(st.integers(1, 3)), len(inner))
    seeds = draw(st.lists(st.sampled_from(inner), min_size=k, max_size=k, unique=True))
    rnd = draw(st.randoms(use_true_random=False))
    return [frame, *_grow(inner, seeds, rnd, 0.7)]


@st.composite
def polyomino_assembly(draw):
    w = draw(st.integers(2, 4))
    h = draw(st.integers(2, 3))
    k = draw(st.integers(2, 3))
    cells = [(x, y) for x in range(w) for y in range(h)]
    seeds = draw(st.lists(st.sampled_from(cells), min_size=k, max_size=k, unique=True))
    rnd = draw(st.randoms(use_true_random=False))
    return _grow(cells, seeds, rnd, 0.8)


def _assembly(parts, **kw):
    try:
        built = [polyomino_part(f"P{i}", p, **kw) for i, p in enumerate(parts)]
        return make_assembly("poly", 2, built)
    except InputError:
        return None


@settings(max_examples=60)
@given(st.one_of(framed_assembly(), polyomino_assembly()))
def test_first_separation_agrees_with_lattice_search(parts):
    asm = _assembly(parts)
    assume(asm is not None)
    try:
        expected = lattice_separable(parts, reach=7)
    except RuntimeError:  # the oracle itself gave up
        assume(False)
    system = compile_translational(asm)
    r = search(system, budget=Budget(60))
    assert r.verdict != "unknown"
    assert (r.verdict == "disassemblable") == expected
    assert is_orthogonal(system)  # polyominoes are cut into rectangles
    m = search_moves(system, budget=Budget(60))
    assert m.verdict == r.verdict


@settings(max_examples=10)
@given(st.one_of(framed_assembly(), polyomino_assembly()))
def test_breadth_best_and_depth_first_agree(parts):
    asm = _assembly(parts)
    assume(asm is not None)
    a = search(compile_translational(asm), order="breadth", budget=Budget(30))
    for order in ("best", "depth"):
        b = search(compile_translational(asm), order=order, budget=Budget(30))
        if "unknown" not in (a.verdict, b.verdict):
            assert a.verdict == b.verdict


@settings(max_examples=15)
@given(st.one_of(framed_assembly(), polyomino_assembly()))
def test_reduced_and_unreduced_search_agree(parts):
    asm = _assembly(parts)
    assume(asm is not None)
    a = search(compile_translational(asm), reduction=True, budget=Budget(30))
    b = search(compile_translational(asm), reduction=False, budget=Budget(30))
    if "unknown" not in (a.verdict, b.verdict):
        assert a.verdict == b.verdict


@settings(max_examples=10)
@given(
    polyomino_assembly(), st.integers(-7, 7), st.integers(-7, 7), st.sampled_from([1.0, 0.25, 40.0])
)
def test_translation_scaling_and_relabelling_keep_the_verdict(parts, dx, dy, scale):
    asm = _assembly(parts)
    assume(asm is not None)
    base = search(compile_translational(asm), budget=Budget(30)).verdict
    moved = _assembly(parts, shift=(dx, dy), scale=scale)
    assert search(compile_translational(moved), budget=Budget(30)).verdict == base
    flipped = _assembly(list(reversed(parts)))
    if flipped is not None:
        assert search(compile_translational(flipped), budget=Budget(30)).verdict == base


L_FRAME = [[0, 0], [4, 0], [4, 4], [3, 4], [3, 1], [1, 1], [1, 2], [2, 2], [2, 4], [0, 4]]


def test_l_pocket_needs_two_moves_and_the_plan_verifies():
    asm = make_assembly("l", 2, [planar_part("F", L_FRAME), planar_part("B", sq(1, 1))])
    p = plan(asm)
    assert p.verdict == "disassemblable" and p.verified
    assert p.extra["moves"] == 2  # one waypoint move (right), then the move out (up)
    last = p.tree.path[-1]["B"]
    assert last[0] == pytest.approx(1.0) and abs(last[1]) < 1e-9
    assert p.tree.escape["B"][1] > 0


def test_closed_pocket_is_interlocked_exhaustively():
    hole = [[1, 1], [4, 1], [4, 4], [3, 4], [3, 2], [1, 2]]
    asm = make_assembly(
        "closed", 2, [planar_part("F", sq(0, 0, 5, 5), [hole]), planar_part("B", sq(1, 1, 2, 1))]
    )
    p = plan(asm)
    assert p.verdict == "interlocked" and p.stuck == (("F", "B"),)
    assert p.extra["first_separation"]["frontier"] == 0


def test_complete_disassembly_of_a_row():
    asm = make_assembly("row", 2, [planar_part(n, sq(i, 0)) for i, n in enumerate("ABCD")])
    p = plan(asm)
    assert p.verdict == "disassemblable" and p.verified and not p.stuck

    def leaves(node):
        if not node.children:
            return sum(len(g) == 1 for g in node.groups())
        return sum(len(g) == 1 for g in node.groups()) + sum(leaves(c) for c in node.children)

    assert leaves(p.tree) == 4


MAZE = Path(__file__).resolve().parents[1] / "examples" / "maze-three-turns.json"


@pytest.mark.parametrize("engine", ["dnodes", "moves"])
def test_budget_gives_unknown(engine):
    asm = load(str(MAZE))
    p = plan(asm, engine, budget_cells=1)
    assert p.verdict == "unknown" and p.reason == "cell_budget" and not p.stuck
    assert plan(asm, engine).verdict == "disassemblable"


def test_engines_agree_on_the_examples():
    """The group-move search (orthogonal) and the D-node search give the same verdicts."""
    for name in ("maze-three-turns", "shell-closed", "shell-window", "peg-in-hole"):
        asm = load(str(MAZE.with_name(f"{name}.json")))
        a = plan(asm, "dnodes")
        b = plan(asm, "moves")
        assert a.verdict == b.verdict, name
        assert a.verified == b.verified
    # the moves are the fewest: three turns in the maze, then the move out
    assert plan(load(str(MAZE)), "moves").extra["moves"] == 4


def test_offsets_map_back_to_user_units():
    asm = make_assembly("l", 2, [planar_part("F", L_FRAME), planar_part("B", sq(1, 1))])
    s = compile_translational(asm, {"B": (0.5, 0.0)})
    assert np.allclose(s.offsets(s.start)[asm.index("B")], [0.5, 0.0])


def test_groups_of_the_file_may_stay_together():
    parts = [planar_part(n, sq(i, 0)) for i, n in enumerate("ABCD")]
    free = plan(make_assembly("row", 2, parts))
    kept = plan(make_assembly("row", 2, parts, groups=[["A", "B", "C"]]))
    assert free.verified and kept.verified and not kept.stuck

    def count(node):
        return 1 + sum(count(c) for c in node.children)

    assert count(kept.tree) < count(free.tree)


@st.composite
def framed_polycubes(draw):
    """A cage (the base) around a small cavity with 0-2 openings, 1-3 polycubes inside."""
    w, h, t = draw(st.integers(1, 2)), draw(st.integers(1, 2)), draw(st.integers(1, 2))
    inner = [(x, y, z) for x in range(1, w + 1) for y in range(1, h + 1) for z in range(1, t + 1)]
    cage = [
        (x, y, z)
        for x in range(w + 2)
        for y in range(h + 2)
        for z in range(t + 2)
        if (x, y, z) not in inner
    ]
    faces = [
        c for c in cage if sum(v in (0, m + 1) for v, m in zip(c, (w, h, t), strict=True)) == 1
    ]
    opens = draw(st.lists(st.sampled_from(faces), max_size=2, unique=True))
    cage = [c for c in cage if c not in opens]
    k = min(draw(st.integers(1, 3)), len(inner))
    seeds = draw(st.lists(st.sampled_from(inner), min_size=k, max_size=k, unique=True))
    owner = {c: i for i, c in enumerate(seeds)}
    rnd = draw(st.randoms(use_true_random=False))
    frontier = list(seeds)
    while frontier:
        c = frontier.pop(rnd.randrange(len(frontier)))
        for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            n = (c[0] + d[0], c[1] + d[1], c[2] + d[2])
            if n in inner and n not in owner and rnd.random() < 0.7:
                owner[n] = owner[c]
                frontier.append(n)
    pieces = [cage] + [[c for c, o in owner.items() if o == i] for i in range(k)]

    def boxes(cells):
        """Voxels merged into runs along x (fewer pieces, fewer obstacles)."""
        out, todo = [], set(cells)
        for c in sorted(cells):
            if c not in todo:
                continue
            x1 = c[0]
            while (x1 + 1, c[1], c[2]) in todo:
                x1 += 1
            for x in range(c[0], x1 + 1):
                todo.discard((x, c[1], c[2]))
            out.append([c[0], c[1], c[2], x1 + 1, c[1] + 1, c[2] + 1])
        return out

    parts = [spatial_part(f"P{i}", boxes=boxes(p)) for i, p in enumerate(pieces)]
    return make_assembly("cage", 3, parts)


@settings(max_examples=25)
@given(framed_polycubes())
def test_3d_moves_plans_verify(asm):
    """Caged polycube puzzles in 3D: the moves engine decides, and every plan verifies."""
    system = compile_translational(asm)
    assert is_orthogonal(system)
    m = search_moves(system, budget=Budget(30))
    assert m.verdict != "unknown"
    if m.verdict == "disassemblable":
        assert plan(asm, "moves").verified


@settings(max_examples=5)
@given(framed_polycubes())
def test_3d_engines_agree(asm):
    """Both complete engines agree in 3D (the D-node search is slow here: few, small cases)."""
    system = compile_translational(asm)
    assume(len(system.obstacles) <= 30)
    m = search_moves(system, budget=Budget(5))
    d = search(system, budget=Budget(5))
    if "unknown" not in (m.verdict, d.verdict):
        assert m.verdict == d.verdict


VOXEL = sorted(
    p for p in (MAZE.parent / "voxel").glob("*.json") if not p.name.endswith(".expected.json")
)


@pytest.mark.parametrize("path", VOXEL, ids=[p.stem for p in VOXEL])
def test_voxel_puzzles_first_separation_with_burrtools_move_count(path):
    """Every voxel puzzle comes apart, in exactly as many moves as BurrTools counts (its count
    includes the move that removes the pieces, ours ends before that escape)."""
    import json

    expected = json.loads(path.with_name(path.stem + ".expected.json").read_text())
    system = compile_translational(load(str(path)))
    r = search_moves(system, budget=Budget(30))
    assert r.verdict == "disassemblable"
    assert r.stats["moves"] + 1 == expected["burr_moves"]


def test_a_certificate_of_the_cell_alone_is_no_proof_that_it_misses_an_obstacle(
    monkeypatch: pytest.MonkeyPatch,
):
    """Multipliers that prove a cell's own rows empty (in exact arithmetic, rows of different
    obstacles a round-off apart) say nothing of the obstacle: the answer is "meets" (the cell is
    then branched over the obstacle's facets), and nothing is kept for later cells. Kept, such a
    certificate once left a tab out of every later cell of fig8-16-parts, and the verifier
    refused the plan."""
    from assemblyplan.constraints.cells import LPCells, make_oracle

    sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]  # noqa: E731
    asm = make_assembly("two", 2, [planar_part("A", sq(0, 0)), planar_part("B", sq(1, 0))])
    system = compile_translational(asm)
    oracle = make_oracle(system, "lp")
    assert isinstance(oracle, LPCells)
    ob = system.obstacles[0]
    A, b = np.eye(system.d)[:1], np.zeros(1)
    cell_only = np.concatenate([[1.0], np.zeros(len(ob.rhs))])  # nothing on the obstacle
    monkeypatch.setattr(oracle, "_certified", lambda A2, b2: (None, cell_only))
    assert oracle.meets_interior(A, b, ob) is True
    assert not oracle.memo._supports.get(ob.id)
    with_obstacle = np.concatenate([[1.0], np.ones(len(ob.rhs))])
    monkeypatch.setattr(oracle, "_certified", lambda A2, b2: (None, with_obstacle))
    assert oracle.meets_interior(A, b, ob) is False
    assert oracle.memo._supports.get(ob.id)


@pytest.mark.parametrize("seed", range(4))
def test_box_obstacles_compiled_at_once_agree_with_the_general_compile(seed):
    """The obstacles of box parts, computed for all pairs at once, are those the general path
    builds piece by piece (the parts' boxes hidden from it): same pairs and pieces, in the
    same order, and the same configurations inside each."""
    rng = np.random.default_rng(seed)
    cells = rng.permutation(27)[:10]
    owner = rng.integers(0, 4, size=10)
    owner[:4] = np.arange(4)  # every part has a box
    parts = []
    for p in range(4):
        mine = [c for c, o in zip(cells.tolist(), owner.tolist(), strict=True) if o == p]
        boxes = [[c % 3, c // 3 % 3, c // 9, c % 3 + 1, c // 3 % 3 + 1, c // 9 + 1] for c in mine]
        parts.append(spatial_part(f"P{p}", boxes=boxes))
    asm = make_assembly("boxes", 3, parts, base="P2")
    offsets = {"P0": (0.5, 0.0, -1.0), "P2": (1.0, 2.0, 0.0)}
    fast = compile_translational(asm, offsets)
    assert fast.boxes is not None
    general = make_assembly("boxes", 3, parts, base="P2")
    for part in general.parts:
        part.__dict__["boxes"] = (None,) * len(part.pieces)  # the general path for every pair
    slow = compile_translational(general, offsets)
    assert slow.boxes is None and len(fast.obstacles) == len(slow.obstacles)
    X = rng.uniform(-3, 3, size=(300, fast.d)) / fast.scale

    def inside(ob):  # the configurations strictly inside every facet (rows @ x < rhs)
        return np.all(ob.rhs - 1e-9 > X @ ob.rows.T, axis=1)

    for a, b in zip(fast.obstacles, slow.obstacles, strict=True):
        assert (a.i, a.j, a.piece_i, a.piece_j) == (b.i, b.j, b.piece_i, b.piece_j)
        assert np.array_equal(inside(a), inside(b))
