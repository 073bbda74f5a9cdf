"""The group-move search's ``closed_moves`` certificate and its independent checker.

The search answers ``interlocked`` with the closed set of configurations it reached;
:func:`assemblyplan.checker.moves_certificate.check_closed_moves` re-expands every one of them
from the assembly's boxes alone. The cases: sets that hold (3D cage, planar frame, floats,
a decimal lattice), sets with a configuration taken away (not closed), sets checked against an
assembly with a wall removed (escape), forged sets (overlap, base moved, start missing, too
many groups), and the budget of the search.
"""

from __future__ import annotations

import ast
import json
import math
from pathlib import Path
from typing import Any

import pytest

from assemblyplan.budget import Budget
from assemblyplan.checker.moves_certificate import check_closed_moves
from assemblyplan.constraints.translational import compile_translational
from assemblyplan.planners import moves
from assemblyplan.planners.moves import search_moves
from assemblyplan.problem import Assembly, make_assembly, planar_part, spatial_part

CHECKER = Path(moves.__file__).parents[1] / "checker" / "moves_certificate.py"

# a shell of side 4 around a cavity [1, 3]^3, open (the window) on the +x side
SHELL = [
    [0, 0, 0, 4, 4, 1],
    [0, 0, 3, 4, 4, 4],
    [0, 0, 1, 1, 4, 3],
    [1, 0, 1, 3, 1, 3],
    [1, 3, 1, 3, 4, 3],
    [3, 0, 1, 4, 1, 3],
    [3, 3, 1, 4, 4, 3],
]
WINDOW = [3, 1, 1, 4, 3, 3]


def _cage(closed: bool = True, scale: float = 1.0, shift: float = 0.0) -> Assembly:
    """A unit cube in the shell's cavity of side 2 (8 places), the window shut or open."""

    def tr(boxes: list[list[int]]) -> list[list[float]]:
        return [[v * scale + shift for v in b] for b in boxes]

    shell = [*SHELL, WINDOW] if closed else SHELL
    return make_assembly(
        "cage",
        3,
        [
            spatial_part("shell", boxes=tr(shell)),
            spatial_part("cube", boxes=tr([[1, 1, 1, 2, 2, 2]])),
        ],
    )


def _frame(closed: bool = True) -> Assembly:
    """Planar: a square of side 1 in a frame's hole of side 2 (closed), or in a slot open
    on the right (not closed)."""
    if closed:
        frame = planar_part(
            "frame", [[0, 0], [4, 0], [4, 4], [0, 4]], [[[1, 1], [1, 3], [3, 3], [3, 1]]]
        )
    else:
        frame = planar_part(
            "frame", [[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4], [0, 4]]
        )
    square = planar_part("square", [[1, 1], [2, 1], [2, 2], [1, 2]])
    return make_assembly("frame", 2, [frame, square])


def _certificate(asm: Assembly) -> dict[str, Any]:
    r = search_moves(compile_translational(asm))
    assert r.verdict == "interlocked"
    assert r.certificate is not None
    return r.certificate


def _without(cert: dict[str, Any], index: int) -> dict[str, Any]:
    configs = list(cert["configurations"])
    del configs[index]
    return {**cert, "configurations": configs}


def test_interlocked_cage_gives_a_certificate_that_checks() -> None:
    asm = _cage()
    cert = _certificate(asm)
    assert cert["kind"] == "closed_moves"
    assert cert["parts"] == ["shell", "cube"]
    assert cert["base"] == "shell"
    assert cert["step"] == 1.0
    assert cert["start"] == [[0, 0, 0], [0, 0, 0]]
    assert cert["start"] in cert["configurations"]
    places = sorted(tuple(c[1]) for c in cert["configurations"])
    assert places == [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    assert all(c[0] == [0, 0, 0] for c in cert["configurations"])  # the base never moves
    assert all(isinstance(v, int) for c in cert["configurations"] for p in c for v in p)
    json.dumps(cert)  # plain JSON
    assert check_closed_moves(asm, cert) == []


def test_a_missing_configuration_is_not_closed() -> None:
    asm = _cage()
    cert = _certificate(asm)
    last = cert["configurations"][-1]
    failures = check_closed_moves(asm, _without(cert, -1))
    assert failures
    assert all(" is not closed: moving (cube) by " in f for f in failures)
    assert all(f.endswith(" leaves the set") for f in failures)
    # the configurations that reach the missing one by a unit move are named
    assert len(failures) == 3 == sum(1 for c in cert["configurations"] if _adjacent(c[1], last[1]))


def _adjacent(a: list[int], b: list[int]) -> bool:
    return sum(abs(u - v) for u, v in zip(a, b, strict=True)) == 1


def test_the_start_must_be_in_the_set() -> None:
    asm = _cage()
    cert = _certificate(asm)
    i = cert["configurations"].index(cert["start"])
    assert (
        check_closed_moves(asm, _without(cert, i))[0] == "the start configuration is not in the set"
    )
    moved = {**cert, "start": [[0, 0, 0], [1, 1, 1]]}
    assert check_closed_moves(asm, moved) == []  # any member may be the start


def test_a_wall_removed_lets_the_cube_escape() -> None:
    """The closed cage's certificate against the cage with its window open."""
    cert = _certificate(_cage())
    failures = check_closed_moves(_cage(closed=False), cert)
    assert failures
    assert failures[0] == "configuration 0: parts (cube) escape along +x"
    assert all("escape along +x" in f for f in failures)


def test_a_forged_certificate_of_a_disassemblable_assembly_fails() -> None:
    asm = _cage(closed=False)
    r = search_moves(compile_translational(asm))
    assert r.verdict == "disassemblable" and r.certificate is None
    forged = {
        "kind": "closed_moves",
        "parts": ["shell", "cube"],
        "base": "shell",
        "step": 1,
        "configurations": [[[0, 0, 0], [x, y, z]] for x in (0, 1) for y in (0, 1) for z in (0, 1)],
    }
    assert check_closed_moves(asm, forged)[0].endswith("escape along +x")


def test_planar_frame() -> None:
    asm = _frame()
    assert all(b is not None for p in asm.parts for b in p.boxes)  # rectangles
    cert = _certificate(asm)
    assert cert["step"] == 1.0 and len(cert["configurations"]) == 4
    assert all(len(p) == 2 for c in cert["configurations"] for p in c)
    assert check_closed_moves(asm, cert) == []
    assert "is not closed" in check_closed_moves(asm, _without(cert, 1))[0]
    assert check_closed_moves(_frame(closed=False), cert)[0].endswith("escape along +x")


def test_float_coordinates_without_a_lattice() -> None:
    asm = _cage(scale=math.pi, shift=math.e)
    cert = _certificate(asm)
    assert cert["step"] is None
    assert len(cert["configurations"]) == 8
    cube = sorted(tuple(round(v / math.pi, 9) for v in c[1]) for c in cert["configurations"])
    assert cube == [(x, y, z) for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)]
    assert check_closed_moves(asm, cert) == []
    assert "is not closed" in check_closed_moves(asm, _without(cert, 3))[0]
    assert check_closed_moves(_cage(False, math.pi, math.e), cert)[0].endswith("escape along +x")


def test_a_decimal_lattice_is_checked_in_whole_steps() -> None:
    asm = _cage(scale=0.1, shift=0.05)
    cert = _certificate(asm)
    assert cert["step"] == pytest.approx(0.1)
    assert check_closed_moves(asm, cert) == []
    failures = check_closed_moves(asm, _without(cert, -1))
    assert failures and "by +0.1 along" in failures[0]


def test_forged_sets_with_overlaps_or_a_moving_base_fail() -> None:
    asm = _cage()
    base = {"kind": "closed_moves", "parts": ["shell", "cube"], "base": "shell", "step": 1}
    overlap = {**base, "configurations": [[[0, 0, 0], [0, 0, 0]], [[0, 0, 0], [2, 0, 0]]]}
    assert check_closed_moves(asm, overlap)[-1] == "configuration 1: parts shell and cube overlap"
    shifted = {**base, "configurations": [[[0, 0, 0], [0, 0, 0]], [[1, 0, 0], [1, 0, 0]]]}
    assert "configuration 1 moves the base shell" in check_closed_moves(asm, shifted)
    halves = {**base, "configurations": [[[0, 0, 0], [0.5, 0, 0]]]}
    assert "whole numbers of steps" in check_closed_moves(asm, halves)[0]
    assert check_closed_moves(asm, {**base, "step": -1, "configurations": []}) == [
        "certificate: step must be a positive number or null; got -1"
    ]
    fine = {**base, "step": 0.3, "configurations": [[[0, 0, 0], [0, 0, 0]]]}
    assert (
        check_closed_moves(asm, fine)[0]
        == "part shell: a box face is not a whole number of steps (0.3)"
    )
    assert check_closed_moves(asm, {**base, "kind": "x"}) == [
        "certificate: kind must be 'closed_moves'"
    ]
    wrong = {**base, "parts": ["shell", "lid"], "configurations": [[[0, 0, 0], [0, 0, 0]]]}
    assert check_closed_moves(asm, wrong) == ["certificate: parts ['lid'] are not in the assembly"]
    ragged = {**base, "configurations": [[[0, 0, 0], [0, 0]]]}
    assert "3 numbers for each of the 2 parts" in check_closed_moves(asm, ragged)[0]


def test_parts_that_are_not_boxes_are_refused() -> None:
    tet = spatial_part("tet", convex_pieces=[[[5, 0, 0], [6, 0, 0], [5, 1, 0], [5, 0, 1]]])
    asm = make_assembly("mixed", 3, [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]), tet])
    cert = {
        "kind": "closed_moves",
        "parts": ["A", "tet"],
        "base": "A",
        "step": None,
        "configurations": [[[0, 0, 0], [0, 0, 0]]],
    }
    assert check_closed_moves(asm, cert) == ["part tet is not a union of axis-aligned boxes"]


def test_too_many_groups_to_check() -> None:
    """Thirteen loose cubes in a closed box: 2^13 - 1 groups may move up at the start."""
    cubes = [spatial_part(f"c{i}", boxes=[[2 * i + 2, 1, 1, 2 * i + 3, 2, 2]]) for i in range(13)]
    w = 29
    box = [[0, 0, 0, w, 4, 1], [0, 0, 3, w, 4, 4], [0, 0, 1, 1, 4, 3], [w - 1, 0, 1, w, 4, 3]]
    box += [[1, 0, 1, w - 1, 1, 3], [1, 3, 1, w - 1, 4, 3]]
    asm = make_assembly("loose", 3, [spatial_part("box", boxes=box), *cubes])
    cert = {
        "kind": "closed_moves",
        "parts": list(asm.names),
        "base": "box",
        "step": 1,
        "configurations": [[[0, 0, 0]] * 14],
    }
    assert check_closed_moves(asm, cert) == [
        "configuration 0: too many groups to check (more than 4096)"
    ]


def test_a_subassembly_with_a_start() -> None:
    """A certificate for some of the parts, starting away from the input placement."""
    asm = make_assembly(
        "three",
        3,
        [
            spatial_part("shell", boxes=[*SHELL, WINDOW]),
            spatial_part("cube", boxes=[[1, 1, 1, 2, 2, 2]]),
            spatial_part("far", boxes=[[10, 10, 10, 11, 11, 11]]),
        ],
    )
    sub = asm.subassembly(["shell", "cube"])
    r = search_moves(compile_translational(sub, offsets={"cube": [1, 0, 1]}))
    assert r.verdict == "interlocked" and r.certificate is not None
    assert r.certificate["start"] == [[0, 0, 0], [1, 0, 1]]
    assert check_closed_moves(asm, r.certificate) == []


def test_a_five_part_puzzle_in_a_closed_case() -> None:
    """A voxel cage puzzle boxed in with a gap of one cell: the pieces shuffle about inside."""
    from assemblyplan.io import load

    puzzle = load(str(Path(__file__).parents[1] / "examples" / "voxel" / "cage-5p-12m.json"))
    (x0, y0, z0), (x1, y1, z1) = (puzzle.bounds + [[-1.0], [1.0]]).tolist()  # noqa: RUF005
    t = 1
    case = [
        [x0 - t, y0 - t, z0 - t, x1 + t, y1 + t, z0],
        [x0 - t, y0 - t, z1, x1 + t, y1 + t, z1 + t],
        [x0 - t, y0 - t, z0, x0, y1 + t, z1],
        [x1, y0 - t, z0, x1 + t, y1 + t, z1],
        [x0, y0 - t, z0, x1, y0, z1],
        [x0, y1, z0, x1, y1 + t, z1],
    ]
    parts = [
        spatial_part(p.name, boxes=[[*lo, *hi] for lo, hi in p.boxes] + (case if i == 0 else []))  # type: ignore[misc]
        for i, p in enumerate(puzzle.parts)
    ]
    asm = make_assembly("cased", 3, parts)
    cert = _certificate(asm)
    assert len(cert["parts"]) == 5 and len(cert["configurations"]) > 20
    assert check_closed_moves(asm, cert) == []
    assert "is not closed" in check_closed_moves(asm, _without(cert, -1))[0]


def test_a_rejected_escape_gives_no_certificate() -> None:
    r = search_moves(compile_translational(_cage(closed=False)), accept=lambda u: False)
    assert r.verdict == "interlocked"
    assert r.certificate is None
    assert r.stats["certificate"] == "escapes rejected"


def test_a_set_too_large_gives_no_certificate(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(moves, "CERTIFICATE_LIMIT", 7)
    r = search_moves(compile_translational(_cage()))
    assert r.verdict == "interlocked"
    assert r.certificate is None
    assert r.stats["certificate"] == "too large"


def test_cell_budget() -> None:
    budget = Budget(cells=1)
    r = search_moves(compile_translational(_cage()), budget=budget)
    assert (r.verdict, r.reason, r.certificate) == ("unknown", "cell_budget", None)
    assert r.stats["nodes"] == 1 and r.stats["frontier"] > 0


def test_time_limit() -> None:
    ticks = iter(range(1000))
    budget = Budget(time_limit=3.5, clock=lambda: float(next(ticks)))
    r = search_moves(compile_translational(_cage()), budget=budget)
    assert (r.verdict, r.reason, r.certificate) == ("unknown", "time_limit", None)
    full = Budget()
    assert search_moves(compile_translational(_cage()), budget=full).verdict == "interlocked"
    assert full.spent == 8  # one cell per configuration expanded


def test_the_checker_imports_no_planner() -> None:
    """The checker may import numpy, fractions and the problem, plan, tolerance and errors
    modules, nothing else of the package (the verifier's layer rule, stricter)."""
    tree = ast.parse(CHECKER.read_text(encoding="utf-8"))
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
    allowed_own = {
        "assemblyplan.problem",
        "assemblyplan.plans",
        "assemblyplan.tolerance",
        "assemblyplan.errors",
        "assemblyplan.checker.clock",  # the deadline of the re-check, nothing of the planners
    }
    stdlib = {
        "__future__",
        "math",
        "bisect",
        "fractions",
        "collections.abc",
        "dataclasses",
        "typing",
    }
    numpy = {"numpy", "numpy.typing"}
    assert found <= allowed_own | stdlib | numpy, found - (allowed_own | stdlib | numpy)
