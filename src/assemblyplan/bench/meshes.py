"""The mesh benchmark: mesh assemblies read, cut into convex pieces and planned.

For every example (an assembly file whose parts are mesh files, as in ``examples/meshes``; a
folder of mesh files; or one mesh file), measured in one run with the translational planner:
the parts, the triangles of all its mesh files (as read, quads split), the convex pieces
after decomposition, the seconds of loading (reading, validating and decomposing every mesh,
and the overlap check of the given placement), the obstacles compiled for the first search,
the verdict against the expected file's (``NAME.expected.json`` beside ``NAME.json``, when
there is one), whether the plan was verified, the seconds to the first separation and the
seconds of the whole (loading, the complete disassembly and its verification). One time limit
covers loading and planning; when it runs out the verdict is ``unknown``.

Examples
--------
>>> from assemblyplan.bench.meshes import format_meshes
>>> row = {"name": "pin", "parts": 2, "triangles": 1024, "pieces": 65, "load_seconds": 0.5,
...        "obstacles": 64, "verdict": "disassemblable", "expected": "disassemblable",
...        "verified": True, "engine": "dnodes", "first_seconds": 0.2, "total_seconds": 1.5,
...        "bv_tests": 1397, "piece_pairs": 400, "pair_product": 64}
>>> print(format_meshes([row]).splitlines()[2].split())
['pin', '2', '1024', '65', '0.500', '64', 'dnodes', 'disassemblable', 'disassemblable', 'yes', \
'0.200', '1.500', '1397', '400', '64']
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from assemblyplan.bench.cells_text import cell
from assemblyplan.budget import Budget, Exhausted
from assemblyplan.errors import InputError

__all__ = ["example_files", "format_meshes", "mesh_triangles", "run_meshes", "run_scale"]


def _expected(path: Path) -> Path:
    return path.with_name(path.name.removesuffix(".json") + ".expected.json")


def example_files(paths: Sequence[str | Path]) -> list[Path]:
    """The examples named: assembly files as given; in a folder, its ``*.json`` files that
    have an expected file beside them, or, when it has none, the folder itself as a folder of
    mesh files; a mesh file as given.

    Raises
    ------
    InputError
        A path that does not exist.
    """
    from assemblyplan.io.mesh import is_mesh

    found: list[Path] = []
    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            cases = sorted(
                q
                for q in p.glob("*.json")
                if not q.name.endswith(".expected.json") and _expected(q).exists()
            )
            if cases:
                found += cases
            elif any(is_mesh(q) for q in p.iterdir()):
                found.append(p)
        elif p.exists():
            found.append(p)
        else:
            raise InputError(f"{p}: no such file or folder")
    return found


def mesh_triangles(path: str | Path) -> int | None:
    """Triangles of the mesh files of an example (``None`` when it has none): the ``mesh``
    parts of an assembly file (relative to its folder), a folder's mesh files, or a mesh file."""
    from assemblyplan.io.mesh import is_mesh, mesh_files, read_mesh

    p = Path(path)
    if p.is_dir():
        files = mesh_files(p)
    elif is_mesh(p):
        files = [p]
    else:
        try:
            doc = json.loads(p.read_text(encoding="utf-8-sig"))
        except (OSError, ValueError):
            return None
        parts = doc.get("parts") if isinstance(doc, dict) else None
        files = [
            p.parent / part["mesh"]
            for part in parts or []
            if isinstance(part, dict) and isinstance(part.get("mesh"), str)
        ]
    if not files:
        return None
    return sum(len(read_mesh(f)[1]) for f in files)


def _name(path: Path) -> str:
    return path.name.removesuffix(".json") if path.suffix == ".json" else path.name


def run_meshes(
    paths: Sequence[str | Path],
    *,
    time_limit: float = 60.0,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Measure every mesh example (module docstring); one row per example.

    Parameters
    ----------
    paths : sequence of paths
        Example files or folders (:func:`example_files`).
    time_limit : float
        Seconds for loading and planning one example.
    progress : callable or None
        Called with one line per example.
    """
    from assemblyplan.api import load, plan

    files = example_files(paths)
    if files:  # warm-up: imports (trimesh, scipy, HiGHS, shapely)
        plan(load(str(files[0])), "translational", time_limit=time_limit)
    rows = []
    for path in files:
        exp = _expected(path)
        expected = json.loads(exp.read_text(encoding="utf-8")) if exp.exists() else {}
        rows.append(_measure(path, _name(path), expected.get("verdict"), time_limit, {}))
        if progress is not None:
            r = rows[-1]
            progress(f"{r['name']}: {r['verdict']} in {r['total_seconds']:.3f} s")
    return rows


def run_scale(
    sides: Sequence[int],
    *,
    time_limit: float = 60.0,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Measure the bolted plate (:func:`~assemblyplan.bench.mesh_family.bolted_plate`) with
    every number of ``sides``: its five meshes are written as STL files into a temporary
    folder and planned as a folder of mesh files (base: the plate), as :func:`run_meshes`
    does; every bolt comes out (the expected verdict is ``disassemblable``)."""
    import tempfile

    import trimesh

    from assemblyplan.bench.mesh_family import bolted_plate

    rows = []
    for n in sides:
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(tmp) / f"bolted-plate-{n}"
            folder.mkdir()
            for name, V, F in bolted_plate(n):
                mesh = trimesh.Trimesh(V, F, process=False)
                (folder / f"{name}.stl").write_bytes(trimesh.exchange.stl.export_stl(mesh))
            rows.append(
                _measure(folder, folder.name, "disassemblable", time_limit, {"base": "plate"})
            )
        if progress is not None:
            r = rows[-1]
            progress(f"{r['name']}: {r['verdict']} in {r['total_seconds']:.3f} s")
    return rows


def _measure(
    path: Path, name: str, expected: str | None, time_limit: float, options: dict[str, Any]
) -> dict[str, Any]:
    """One row: ``path`` loaded (with loader ``options``) and planned under one budget."""
    from assemblyplan.api import load, plan

    row: dict[str, Any] = {
        "name": name,
        "parts": None,
        "triangles": mesh_triangles(path),
        "pieces": None,
        "load_seconds": None,
        "obstacles": None,
        "verdict": "unknown",
        "reason": None,
        "expected": expected,
        "verified": False,
        "engine": None,
        "first_seconds": None,
        "total_seconds": None,
        "bv_tests": None,
        "piece_pairs": None,
        "pair_product": None,
    }
    budget = Budget(time_limit)
    t0 = time.perf_counter()
    try:
        asm = load(str(path), budget=budget, **options)
    except Exhausted as exc:
        row["reason"] = exc.reason.value
        row["load_seconds"] = row["total_seconds"] = time.perf_counter() - t0
    else:
        row["load_seconds"] = time.perf_counter() - t0
        p = plan(asm, "translational", budget=budget)
        first = p.extra.get("first_separation") or {}
        local = first.get("local") or {}
        counts = [len(part.pieces) for part in asm.parts]
        row.update(
            bv_tests=local.get("bv_tests"),
            piece_pairs=local.get("piece_pairs"),
            pair_product=sum(a * b for k, a in enumerate(counts) for b in counts[k + 1 :]),
            parts=len(asm.parts),
            pieces=sum(len(part.pieces) for part in asm.parts),
            obstacles=first.get("obstacles"),
            verdict=p.verdict.value,
            reason=p.reason,
            verified=bool(p.verified),
            engine=p.extra.get("engine"),
            first_seconds=p.stats.seconds.get("first_separation"),
            total_seconds=time.perf_counter() - t0,
        )
    return row


def format_meshes(rows: Sequence[dict[str, Any]]) -> str:
    """The benchmark as a plain-text table."""

    head = (
        f"{'example':<24} {'parts':>5} {'tris':>7} {'pieces':>6} {'load s':>7} "
        f"{'obst':>7} {'engine':<6} {'verdict':<15} {'expected':<15} {'ok':<3} "
        f"{'first s':>7} {'total s':>7} {'bv tests':>9} {'pairs':>7} {'all pairs':>10}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        if r["expected"] is None:
            ok = "-"
        elif r["verdict"] == "unknown":
            ok = "?"
        elif r["verdict"] != r["expected"]:
            ok = "NO"
        else:  # a plan with a motion must have been verified
            ok = "yes" if r["verified"] or r["verdict"] == "interlocked" else "NO"
        lines.append(
            f"{r['name']:<24} {cell(r['parts']):>5} {cell(r['triangles']):>7} "
            f"{cell(r['pieces']):>6} {cell(r['load_seconds'], '.3f'):>7} "
            f"{cell(r['obstacles']):>7} {cell(r['engine']):<6} {r['verdict']:<15} "
            f"{cell(r['expected']):<15} {ok:<3} "
            f"{cell(r['first_seconds'], '.3f'):>7} {cell(r['total_seconds'], '.3f'):>7} "
            f"{cell(r.get('bv_tests')):>9} {cell(r.get('piece_pairs')):>7} "
            f"{cell(r.get('pair_product')):>10}"
        )
    lines += [
        "tris: triangles of the mesh files; pieces: convex pieces after decomposition; load s: "
        "reading, validation and decomposition;",
        "obst: obstacles compiled (or built locally) for the first search; engine: moves (group "
        "moves along the axes) or dnodes (the D-node search);",
        "ok: the expected verdict, and verified ('?': the time limit ran out); first s: search "
        "to the first separation; total s: loading, planning and verification;",
        "bv tests, pairs: bounding-volume pair tests and pairs of pieces reported by the first "
        "search when it built obstacles locally (paper §5.4; '-': all were built at once); all "
        "pairs: pairs of pieces in all.",
    ]
    return "\n".join(lines)
