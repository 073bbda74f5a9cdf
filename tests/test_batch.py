"""Batches: ``plan DIR --summary results.csv`` on local processes and on a Dask cluster."""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from assemblyplan.batch import Job, Settings, find_jobs, read_summary, row_key, rows_csv, run_job
from assemblyplan.batch.local import run_local
from assemblyplan.batch.rows import WORKER_DIED, Row
from assemblyplan.batch.table import parse_rows
from assemblyplan.cli import main
from assemblyplan.errors import InputError

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SRC = Path(__file__).resolve().parents[1] / "src"


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    return subprocess.run(
        [sys.executable, "-m", "assemblyplan.cli", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        check=False,
        stdin=subprocess.DEVNULL,
    )


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    """A small batch: planar files, a voxel file, a puzzle with two problems, a folder of mesh
    files, a broken file, and files that are no assemblies (an answer, a plan)."""
    d = tmp_path / "batch"
    d.mkdir()
    for name in ("stack-3.json", "stack-3.expected.json", "ring-interlocked.json"):
        shutil.copy(EXAMPLES / name, d / name)
    (d / "voxel").mkdir()
    shutil.copy(EXAMPLES / "voxel" / "cage-3p-5m.json", d / "voxel" / "cage-3p-5m.json")
    shutil.copy(EXAMPLES / "burr" / "two-problems.xmpuzzle", d / "two-problems.xmpuzzle")
    shutil.copytree(EXAMPLES / "meshes" / "voxel-cage-3p-10m", d / "cage-meshes")
    (d / "broken.json").write_text('{"format": 1, "parts": [', encoding="utf-8")
    (d / "old-plan.json").write_text(json.dumps({"verdict": "interlocked", "tree": None}))
    return d


def _without_seconds(text: str) -> list[dict[str, str]]:
    rows = list(csv.DictReader(io.StringIO(text)))
    for row in rows:
        row.pop("seconds")
    return rows


# -- finding the jobs -----------------------------------------------------------------------


def test_jobs_are_assembly_files_puzzle_solutions_and_unused_mesh_folders(tmp_path):
    shutil.copy(EXAMPLES / "stack-3.json", tmp_path / "b.json")
    shutil.copy(EXAMPLES / "stack-3.expected.json", tmp_path / "b.expected.json")
    (tmp_path / "plan.json").write_text('{"verdict": "disassemblable", "stuck": []}')
    (tmp_path / "list.json").write_text("[1, 2]")
    (tmp_path / "bad.json").write_text("{")
    (tmp_path / "a.svg").write_text("<svg/>")
    shutil.copy(EXAMPLES / "burr" / "two-problems.xmpuzzle", tmp_path / "p.xmpuzzle")
    # a mesh assembly file and the folder of its meshes: one assembly, not two
    shutil.copy(EXAMPLES / "meshes" / "rs232.json", tmp_path / "rs232.json")
    shutil.copytree(EXAMPLES / "meshes" / "rs232", tmp_path / "rs232")
    shutil.copytree(EXAMPLES / "meshes" / "keyed-peg", tmp_path / "deep" / "peg")
    shutil.copytree(EXAMPLES / "meshes" / "keyed-peg", tmp_path / ".hidden")
    jobs, faults = find_jobs([str(tmp_path)])
    shown = [
        (Path(j.file).relative_to(tmp_path).as_posix(), j.kind, j.problem, j.solution) for j in jobs
    ]
    puzzle = [("p.xmpuzzle", "puzzle", 0, 0), ("p.xmpuzzle", "puzzle", 1, 0)]
    assert shown == [
        ("a.svg", "file", None, None),
        ("b.json", "file", None, None),
        ("bad.json", "file", None, None),
        ("deep/peg", "meshes", None, None),
        *puzzle,
        ("rs232.json", "file", None, None),
    ]
    assert jobs[3].file.endswith("/") and faults == []
    assert all(Path(j.path).is_absolute() and Path(j.path).exists() for j in jobs)


def test_a_puzzle_that_cannot_be_read_is_a_fault_and_a_mesh_file_is_refused(tmp_path):
    (tmp_path / "bad.xmpuzzle").write_text("<puzzle><shapes>")
    jobs, faults = find_jobs([str(tmp_path)])
    assert jobs == [] and len(faults) == 1
    job, error = faults[0]
    assert job.file == str(tmp_path / "bad.xmpuzzle") and error.startswith(job.file + ": ")
    shutil.copy(EXAMPLES / "meshes" / "rs232" / "plug.stl", tmp_path / "plug.stl")
    with pytest.raises(InputError, match="a mesh file is one part"):
        find_jobs([str(tmp_path / "plug.stl")])
    with pytest.raises(InputError, match="no such file or folder"):
        find_jobs([str(tmp_path / "missing")])


# -- one job, one row -----------------------------------------------------------------------


def test_a_row_holds_what_the_plan_says(tmp_path):
    from assemblyplan.api import load, plan

    path = EXAMPLES / "stack-3.json"
    row = run_job(Job("stack-3.json", str(path)), Settings(method="mhanded"))
    direct = plan(load(path), "mhanded")
    assert (row.verdict, row.parts, row.hands, row.verified) == (
        direct.verdict.value,
        3,
        direct.extra["hands"],
        direct.verified,
    )
    assert row.error == "" and row.seconds is not None and row.seconds > 0


def test_an_internal_error_is_a_row(monkeypatch):
    import assemblyplan.api

    def broken(*args, **kwargs):
        raise RuntimeError("no luck")

    monkeypatch.setattr(assemblyplan.api, "plan", broken)
    row = run_job(Job("stack-3.json", str(EXAMPLES / "stack-3.json")), Settings())
    assert row.error == "internal error: RuntimeError: no luck"
    assert row.verdict == "" and row.parts == 3


def test_errors_name_the_file_as_shown_and_a_short_budget_is_unknown(tmp_path):
    (tmp_path / "bad.json").write_text("{")
    row = run_job(Job("x/bad.json", str(tmp_path / "bad.json")), Settings())
    assert row.error.startswith("x/bad.json: ") and str(tmp_path) not in row.error
    cube = EXAMPLES / "paper" / "fig4-cube.json"
    tight = Settings(method="dnodes", options={"decoupling": False}, budget_cells=3)
    row = run_job(Job("cube.json", str(cube)), tight)
    assert (row.verdict, row.reason, row.error) == ("unknown", "cell_budget", "")


# -- the table ------------------------------------------------------------------------------


def test_summaries_that_are_not_ours_are_refused_with_the_file_and_line(tmp_path):
    with pytest.raises(InputError, match=r"^r\.csv: not a summary"):
        parse_rows("a,b\n1,2\n", "r.csv")
    good = rows_csv([Row("a.json", method="moves", verdict="interlocked", parts=2)])
    with pytest.raises(InputError, match=r"^r\.csv: line 2: parts must be blank or a whole"):
        parse_rows(good.replace(",2,", ",two,"), "r.csv")
    assert read_summary(tmp_path / "none.csv") == []


# -- executors ------------------------------------------------------------------------------


def dying_work(job: Job, settings: Settings) -> Row:
    """Plans a job, except that the worker dies with ``die.json`` (sent to spawned workers)."""
    if job.file.endswith("die.json"):
        os._exit(7)
    return run_job(job, settings)


def test_a_worker_that_dies_costs_only_its_row(tmp_path):
    names = ["a.json", "b.json", "die.json", "c.json", "d.json"]
    for name in names:
        shutil.copy(EXAMPLES / "stack-3.json", tmp_path / name)
    jobs = [Job(n, str(tmp_path / n)) for n in names]
    rows: list[Row] = []
    run_local(jobs, Settings(), 2, rows.append, work=dying_work)
    by_file = {r.file: r for r in rows}
    assert sorted(by_file) == sorted(names) and len(rows) == len(names)
    assert by_file["die.json"].error == WORKER_DIED
    for name in names:
        if name != "die.json":
            assert (by_file[name].verdict, by_file[name].error) == ("disassemblable", "")


def test_local_batches_agree_with_each_other_and_with_dask(folder):
    distributed = pytest.importorskip("distributed")
    work = folder.parent
    one = _cli("plan", "batch", "--summary", "one.csv", cwd=work)
    assert one.returncode == 2, one.stderr  # the broken file is a failed row
    assert "1 of 7 rows failed" in one.stderr and "Traceback" not in one.stderr
    assert "done" not in one.stderr  # no terminal and no --progress: no progress lines
    # two processes; a local batch imports nothing of Dask
    code = (
        "import sys\n"
        "from assemblyplan.cli import main\n"
        "code = main(['plan', 'batch', '--summary', 'two.csv', '--jobs', '2'])\n"
        "print(code, 'distributed' in sys.modules, 'dask' in sys.modules)\n"
    )
    two = subprocess.run(
        [sys.executable, "-c", code],
        cwd=work,
        env={**os.environ, "PYTHONPATH": str(SRC)},
        capture_output=True,
        text=True,
        check=False,
    )
    assert two.stdout.split()[-3:] == ["2", "False", "False"], two.stderr
    with distributed.LocalCluster(
        host="127.0.0.1",
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        dask = _cli("plan", "batch", "--summary", "dask.csv", "--scheduler", address, cwd=work)
    assert dask.returncode == 2, dask.stderr
    texts = {name: (work / f"{name}.csv").read_text() for name in ("one", "two", "dask")}
    rows = _without_seconds(texts["one"])
    assert rows == _without_seconds(texts["two"]) == _without_seconds(texts["dask"])
    keys = [(r["file"], r["problem"], r["solution"]) for r in rows]
    assert keys == [
        ("batch/broken.json", "", ""),
        ("batch/cage-meshes/", "", ""),
        ("batch/ring-interlocked.json", "", ""),
        ("batch/stack-3.json", "", ""),
        ("batch/two-problems.xmpuzzle", "0", "0"),
        ("batch/two-problems.xmpuzzle", "1", "0"),
        ("batch/voxel/cage-3p-5m.json", "", ""),
    ]
    by_file = {r["file"]: r for r in rows}
    assert by_file["batch/broken.json"]["error"].startswith("batch/broken.json: ")
    assert by_file["batch/ring-interlocked.json"]["verdict"] == "interlocked"
    assert by_file["batch/cage-meshes/"]["parts"] == "3"
    assert all(r["error"] == "" and r["verified"] == "true" for r in rows[1:])


def test_without_dask_the_scheduler_flag_is_a_one_line_hint(folder):
    code = (
        "import sys\n"
        "sys.modules['distributed'] = None\n"  # as if it were not installed
        "from assemblyplan.cli import main\n"
        "sys.exit(main(['plan', 'batch', '--summary', 's.csv', '--scheduler', 'tcp://x:1']))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code],
        cwd=folder.parent,
        env={**os.environ, "PYTHONPATH": str(SRC)},
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "assemblyplan: error: --scheduler needs Dask: pip install 'assemblyplan[batch]'"
    ]
    assert not (folder.parent / "s.csv").exists()


# -- the command line -----------------------------------------------------------------------


def test_resume_plans_only_the_missing_rows_and_keeps_the_others(folder, capsys):
    summary = folder.parent / "s.csv"
    assert main(["plan", str(folder), "--summary", str(summary)]) == 2
    first = summary.read_text()
    lines = first.splitlines()
    dropped = next(line for line in lines if "stack-3.json" in line)
    summary.write_text("\n".join(line for line in lines if line != dropped) + "\n")
    shutil.copy(EXAMPLES / "fig9b-blocked.json", folder / "fig9b-blocked.json")
    capsys.readouterr()
    # without --resume (or --force) an existing summary is refused
    assert main(["plan", str(folder), "--summary", str(summary)]) == 2
    assert "exists (use --force to overwrite)" in capsys.readouterr().err
    assert main(["plan", str(folder), "--summary", str(summary), "--resume"]) == 2
    assert "(6 resumed)" in capsys.readouterr().out
    after = summary.read_text().splitlines()
    kept = [line for line in lines if line != dropped]
    assert all(line in after for line in kept)  # seconds included: not planned again
    rows = {r.file: r for r in read_summary(summary)}
    assert rows[str(folder / "stack-3.json")].verdict == "disassemblable"
    assert rows[str(folder / "fig9b-blocked.json")].verdict == "interlocked"
    assert len(after) == len(lines) + 1
    # another method is another row of the same file
    assert (
        main(
            [
                "plan",
                str(folder / "stack-3.json"),
                "--summary",
                str(summary),
                "--resume",
                "--method",
                "mhanded",
            ]
        )
        == 0
    )
    again = read_summary(summary)
    assert {r.method for r in again if r.file == str(folder / "stack-3.json")} == {
        "translational",
        "mhanded",
    }
    assert len({row_key(r) for r in again}) == len(again)


def test_the_summary_never_overwrites_an_input(folder, capsys):
    target = folder / "stack-3.json"
    before = target.read_bytes()
    assert main(["plan", str(folder), "--summary", str(target), "--force"]) == 2
    assert "refusing to overwrite the input file" in capsys.readouterr().err
    assert target.read_bytes() == before


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--jobs", "2"], "--jobs applies to batches only"),
        (["--resume"], "--resume applies to batches only"),
        (["--summary", "s.csv", "--jobs", "0"], "--jobs must be a whole number from 1"),
        (["--summary", "s.csv", "--jobs", "2", "--scheduler", "tcp://h:1"], "give one"),
        (["--summary", "s.csv", "-o", "p.json"], "-o does not apply to --summary"),
        (["--summary", "s.csv", "--problem", "0"], "--problem does not apply to --summary"),
        (["--summary", "s.csv", "--resume", "--force"], "--resume keeps the summary's rows"),
        (["--progress", "--quiet"], "contradict each other"),
        (["--summary", "s.csv", "--method", "mhanded", "--order", "depth"], "does not apply"),
    ],
)
def test_misuse_is_one_line_exit_2(folder, capsys, argv, message):
    summary = folder.parent / "s.csv"
    argv = [str(summary) if a == "s.csv" else a for a in argv]
    assert main(["plan", str(folder), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not summary.exists()


def test_a_folder_without_assemblies_is_a_usage_error(tmp_path, capsys):
    (tmp_path / "README.md").write_text("nothing here")
    assert main(["plan", str(tmp_path), "--summary", str(tmp_path / "s.csv")]) == 2
    assert "no assemblies under" in capsys.readouterr().err


def test_progress_lines_when_stderr_is_no_terminal(folder):
    work = folder.parent
    done = _cli("plan", "batch", "--summary", "s.csv", "--progress", cwd=work)
    lines = done.stderr.splitlines()
    assert lines[0].startswith("  0/7 done, 0 failed, ")
    assert any(line.startswith("  7/7 done, 1 failed, ") for line in lines)
    # a single long plan: the search's counts
    cube = str(EXAMPLES / "paper" / "fig4-cube.json")
    one = _cli("plan", cube, "--method", "dnodes", "--no-decoupling", "--progress", cwd=work)
    assert one.returncode == 0 and one.stderr.startswith("  searched ")
    assert ", unboundedness tests " in one.stderr
