"""The benchmark's cell generators and tables (fast: small cells, no timing assertions)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from assemblyplan import check_result, unboundedness_test
from assemblyplan.bench.cells import (
    TABLE2_CASES,
    TABLE2_SIZES,
    Cell,
    planning_cell,
    table2_case,
    wendel_probability,
)
from assemblyplan.bench.unbounded import (
    PAPER_TABLE2,
    format_planning,
    format_table2,
    run_planning,
    run_table2,
    to_json,
)


def _verdict(cell: Cell) -> str:
    r = unboundedness_test(cell.A, A_eq=cell.A_eq)
    assert check_result(cell.A, None, cell.A_eq, None, r)
    return r.status.value


@pytest.mark.parametrize("name", TABLE2_CASES)
def test_table2_paper_sizes(name: str) -> None:
    d, n_in, n_eq, expected = TABLE2_SIZES[name]
    cell = table2_case(name, np.random.default_rng(0))
    assert (cell.d, cell.n_in, cell.n_eq, cell.expected) == (d, n_in, n_eq, expected)
    assert cell.A.shape == (n_in, d) and cell.A_eq.shape == (n_eq, d)
    assert cell.name == name and cell.description
    assert not cell.A.flags.writeable and not cell.A_eq.flags.writeable


def test_table2_sizes_are_the_papers() -> None:
    assert TABLE2_SIZES == {
        "a": (40, 0, 39, "unbounded"),
        "b": (40, 0, 40, "bounded"),
        "c": (200, 0, 199, "unbounded"),
        "d": (200, 0, 200, "bounded"),
        "e": (200, 100, 0, "unbounded"),
        "f": (200, 500, 0, "bounded"),
        "g": (500, 0, 499, "unbounded"),
        "h": (500, 200, 400, "bounded"),
    }
    assert set(PAPER_TABLE2) == set(TABLE2_CASES)


@pytest.mark.parametrize("name", TABLE2_CASES)
@pytest.mark.parametrize("scale", [0.05, 0.1, 0.2])
def test_table2_small_cells_have_the_expected_verdict(name: str, scale: float) -> None:
    for seed in range(3):
        cell = table2_case(name, np.random.default_rng([seed, 7]), d_scale=scale)
        assert _verdict(cell) == cell.expected, (name, scale, seed, cell.description)


def test_table2_full_size_f_is_bounded() -> None:
    cell = table2_case("f", np.random.default_rng(3))
    assert _verdict(cell) == "bounded"


def test_table2_constructions() -> None:
    rng = np.random.default_rng(5)
    f = table2_case("f", rng, d_scale=0.1)
    # Stiemke projection: a positive y with y^T A = 0, and full column rank.
    assert np.linalg.matrix_rank(f.A) == f.d
    h = table2_case("h", rng, d_scale=0.1)
    # A restricted to the null space of E is a bounded cell in d - n= variables.
    _, _, vt = np.linalg.svd(h.A_eq)
    N = vt[h.n_eq :].T
    assert N.shape == (h.d, h.d - h.n_eq)
    assert unboundedness_test(h.A @ N).status.value == "bounded"
    assert np.linalg.matrix_rank(np.vstack([h.A, h.A_eq])) == h.d


def test_table2_rejects_bad_arguments() -> None:
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="case must be one of"):
        table2_case("z", rng)
    with pytest.raises(ValueError, match="d_scale"):
        table2_case("a", rng, d_scale=0.0)


def test_wendel_probability() -> None:
    assert wendel_probability(5, 10) == 1.0
    assert wendel_probability(10, 10) == 1.0
    assert wendel_probability(2 * 37, 37) == pytest.approx(0.5)
    assert wendel_probability(3, 2) == pytest.approx(0.75)  # three random directions in R^2
    assert wendel_probability(500, 200) < 1e-5
    with pytest.raises(ValueError):
        wendel_probability(0, 3)


def test_cell_validation() -> None:
    with pytest.raises(ValueError, match="expected"):
        Cell("x", np.eye(2), np.zeros((0, 2)), "maybe", "")
    with pytest.raises(ValueError, match="do not match"):
        Cell("x", np.eye(2), np.zeros((0, 3)), "bounded", "")


@pytest.mark.parametrize(("k", "rows"), [(5, 20), (10, 90), (20, 380)])
@pytest.mark.parametrize("bounded", [True, False])
def test_planning_cell_shapes(k: int, rows: int, bounded: bool) -> None:
    cell = planning_cell(k, np.random.default_rng(k), bounded=bounded)
    assert cell.A.shape == (rows, 2 * k) and cell.A_eq.shape == (0, 2 * k)
    assert cell.expected == ("bounded" if bounded else "unbounded")
    nnz = np.count_nonzero(cell.A, axis=1)
    assert set(nnz.tolist()) <= {2, 4} and 2 in nnz
    blocks = cell.A.reshape(rows, k, 2)
    norms = np.linalg.norm(blocks, axis=2)
    touched = norms > 0
    assert np.allclose(norms[touched], 1.0)
    # Each row is a.(p_i - p_j): the two blocks of a 4-nonzero row are opposite.
    for r in np.flatnonzero(nnz == 4):
        i, j = np.flatnonzero(touched[r])
        assert np.allclose(blocks[r, i], -blocks[r, j])


@pytest.mark.parametrize("k", [2, 3, 4, 5, 8])
@pytest.mark.parametrize("rows_per_pair", [1, 2, 3])
@pytest.mark.parametrize("bounded", [True, False])
def test_planning_cell_verdicts_match_the_construction(
    k: int, rows_per_pair: int, bounded: bool
) -> None:
    if bounded and rows_per_pair * k * (k + 1) // 2 < 2 * k + 1:
        with pytest.raises(ValueError, match="cannot be bounded"):
            planning_cell(k, np.random.default_rng(0), rows_per_pair, bounded=bounded)
        return
    for seed in range(8):
        cell = planning_cell(k, np.random.default_rng([seed, k]), rows_per_pair, bounded=bounded)
        assert _verdict(cell) == cell.expected, (k, rows_per_pair, seed)
        if cell.n_in >= cell.d:  # then the rank step never decides these
            assert np.linalg.matrix_rank(cell.A) == cell.d
        every_part_moves = np.abs(cell.A).reshape(cell.n_in, k, 2).sum(axis=(0, 2)) > 0
        assert every_part_moves.all()


def test_planning_unbounded_variant_direction_is_found_by_the_lp() -> None:
    for seed in range(5):
        cell = planning_cell(6, np.random.default_rng(seed), bounded=False)
        r = unboundedness_test(cell.A)
        assert r.status.value == "unbounded" and r.stats.decided_by == "lp"


def test_planning_cell_rejects_bad_sizes() -> None:
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError):
        planning_cell(0, rng)
    with pytest.raises(ValueError, match="cannot be bounded"):
        planning_cell(1, rng)
    with pytest.raises(ValueError, match="n_pairs"):
        planning_cell(5, rng, n_pairs=16)
    assert planning_cell(5, rng, n_pairs=15).n_in == 30


def test_run_table2_small_and_format() -> None:
    rows = run_table2(quick=True, d_scale=0.05)
    assert [r["case"] for r in rows] == list(TABLE2_CASES)
    for r in rows:
        assert r["new_ok"], r
        assert r["simple_ok"] in (True, None)
        assert r["unb_h"] == (r["case"] in "aceg")
        assert r["paper_T"] == PAPER_TABLE2[r["case"]]["T"]
        assert all(isinstance(v, str | int | float | bool | type(None)) for v in r.values())
    text = format_table2(rows)
    lines = text.splitlines()
    assert "paper" in lines[0] and "t_h" in lines[1]
    for name in TABLE2_CASES:
        assert any(line.split()[0] == name for line in lines[3:])
    assert len({len(line) for line in lines[1:]}) <= len(lines) - 1
    json.dumps(rows, allow_nan=False)
    assert json.loads(to_json(rows, quick=True))["rows"][0]["case"] == "a"


def test_run_planning_small_and_format() -> None:
    rows = run_planning(ks=(2, 3), samples=4, seed=1)
    assert [(r["k"], r["variant"]) for r in rows] == [
        (2, "bounded"),
        (2, "unbounded"),
        (3, "bounded"),
        (3, "unbounded"),
    ]
    for r in rows:
        assert r["d"] == 2 * r["k"] and r["cells"] == 4
        assert r["new_ok"] == r["new_ff_ok"] == r["simple_ok"] == 4
        assert r["new_us"] > 0 and r["bare_us"] > 0
    text = format_planning(rows)
    body = text.splitlines()[3:]
    assert [line.split()[0] for line in body] == ["2", "2", "3", "3"]
    assert "bounded" in text and "unbounded" in text
    json.loads(json.dumps(rows, allow_nan=False))
    assert run_planning(ks=(2,), quick=True, samples=None)[0]["cells"] == 50


def test_bench_meshes_prints_its_table(tmp_path, capsys) -> None:
    pytest.importorskip("trimesh")
    from pathlib import Path

    from assemblyplan.cli import main

    example = Path(__file__).resolve().parents[1] / "examples/meshes/voxel-cage-4p-8m.json"
    out = tmp_path / "meshes.json"
    assert main(["bench", "meshes", str(example), "--time-limit", "30", "--json", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:4] == ["example", "parts", "tris", "pieces"]
    assert "load s" in lines[0] and "obst" in lines[0] and "first s" in lines[0]
    assert lines[2].split()[:3] == ["voxel-cage-4p-8m", "4", "548"]
    (row,) = json.loads(out.read_text())["meshes"]
    assert row["verdict"] == row["expected"] == "disassemblable" and row["verified"]


# -- bench burr ------------------------------------------------------------------------------

PEG = """<?xml version="1.0"?>
<puzzle version="2"><gridType type="0"/><colors/><shapes>
  <voxel x="3" y="1" z="2" name="Base" type="0">####_#</voxel>
  <voxel x="1" y="1" z="1" name="Peg" type="0">#</voxel>
</shapes><problems><problem name="peg"><shapes>
  <shape id="0" count="1"/><shape id="1" count="1"/>
</shapes><solutions><solution><assembly>0 0 0 0 1 0 1 0</assembly></solution>
</solutions></problem></problems></puzzle>
"""


def _burr_folder(tmp_path):
    folder = tmp_path / "burr"
    folder.mkdir()
    (folder / "peg.xmpuzzle").write_text(PEG, encoding="utf-8")
    (folder / "broken.xmpuzzle").write_bytes(b"\x1f\x8b not really gzip")
    return folder


def test_bench_burr_times_and_reference_column(tmp_path) -> None:
    from assemblyplan.bench.burr import format_burr, run_burr

    folder = _burr_folder(tmp_path)
    rows = run_burr([str(folder)], reference={"peg.xmpuzzle": 0.00025}, repeat=2)
    broken, peg = rows  # a file that cannot be read is a row, and the batch goes on
    assert broken["file"] == "broken.xmpuzzle" and "gzip" in broken["error"]
    assert broken["reference_s"] is None
    assert peg["reference_s"] == 0.00025 and peg["verdicts"] == {"disassemblable": 1}
    for key in ("load", "plan", "verify"):
        assert 0 < peg[f"median_{key}_s"] <= peg[f"max_{key}_s"]
    parts = (peg["median_load_s"], peg["median_plan_s"], peg["median_verify_s"])
    assert peg["median_s"] == pytest.approx(sum(parts))
    head, rule, *body = format_burr(rows).splitlines()
    assert head.split(" | ")[7:] == [
        "load s (median, max)",
        "planning s (median, max)",
        "verification s (median, max)",
        "reference s |",
    ]
    assert rule.count("|") == head.count("|") == 12
    assert body[0].startswith("| broken.xmpuzzle | - | - | - | FAILED: ")
    assert body[0].endswith("| - | - | - | - | - |  |")  # no reference: blank
    assert body[1].startswith("| peg.xmpuzzle | 0 | 2 | 1 | disassemblable 1 | 0 / 0 | 1 | ")
    assert body[1].endswith(" | 0.0003 |")
    cells = body[1].split(" | ")[7:10]
    for cell, key in zip(cells, ("load", "plan", "verify"), strict=True):
        assert cell == f"{peg[f'median_{key}_s']:.4f}, {peg[f'max_{key}_s']:.4f}"
    with pytest.raises(ValueError, match="repeat"):
        run_burr([str(folder)], repeat=0)


def test_read_reference_and_its_faults(tmp_path) -> None:
    from assemblyplan.bench.burr import read_reference
    from assemblyplan.errors import InputError

    good = tmp_path / "ref.csv"
    good.write_text("file,seconds,note\n/data/burr/A.xmpuzzle,0.065,C++\nB.xmpuzzle, 2e-4 ,\n")
    assert read_reference(good) == {"A.xmpuzzle": 0.065, "B.xmpuzzle": 0.0002}
    cases = {
        "name,time\nA.xmpuzzle,1\n": "needs the columns file,seconds",
        "file,seconds\nA.xmpuzzle,fast\n": "line 2: seconds must be a number >= 0; got 'fast'",
        "file,seconds\nA.xmpuzzle,1\nB.xmpuzzle,-1\n": "line 3: seconds must be a number >= 0",
        "file,seconds\nA.xmpuzzle,nan\n": "line 2: seconds must be a number >= 0",
        "file,seconds\n,1\n": "line 2: no file name",
        "file,seconds\nA.xmpuzzle,1\nx/A.xmpuzzle,2\n": "line 3: A.xmpuzzle is listed twice",
    }
    for text, fault in cases.items():
        bad = tmp_path / "bad.csv"
        bad.write_text(text)
        with pytest.raises(InputError) as info:
            read_reference(bad)
        assert str(info.value).startswith(f"{bad}: ") and fault in str(info.value)
    with pytest.raises(InputError, match="cannot read the reference table"):
        read_reference(tmp_path / "missing.csv")


def test_cli_bench_burr_reference(tmp_path, capsys) -> None:
    from assemblyplan.cli import main

    folder = _burr_folder(tmp_path)
    ref = tmp_path / "burrtools.csv"
    ref.write_text("file,seconds\npeg.xmpuzzle,0.5\n")
    out = tmp_path / "burr.json"
    args = ["bench", "burr", str(folder / "peg.xmpuzzle"), "--reference", str(ref)]
    assert main([*args, "--json", str(out)]) == 0
    table = capsys.readouterr().out
    assert "| reference s |" in table and table.splitlines()[2].endswith(" | 0.5000 |")
    (row,) = json.loads(out.read_text())["burr"]
    assert row["reference_s"] == 0.5 and row["median_plan_s"] > 0
    # the table of references is an input: never written over
    assert main(["bench", "burr", str(folder), "--reference", str(ref), "--json", str(ref)]) == 2
    assert ref.read_text() == "file,seconds\npeg.xmpuzzle,0.5\n"
    capsys.readouterr()
    ref.write_text("file,seconds\npeg.xmpuzzle,soon\n")
    assert main(args) == 2
    err = capsys.readouterr().err
    assert f"{ref}: line 2: seconds must be a number >= 0" in err and "Traceback" not in err
    assert err.count("\n") == 1
    assert main([*args[:3], "--repeat", "0"]) == 2
    assert "--repeat" in capsys.readouterr().err
