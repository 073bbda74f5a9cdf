"""``assemblyplan convert``: other inputs as assembly JSON files (format 1).

``assemblyplan convert PUZZLE.xmpuzzle -o DIR``: every stored assembly of a BurrTools puzzle as
an assembly JSON file ``STEM-pN-sK.json`` in ``DIR``, with the pieces it places (a problem with
a piece range or optional pieces lists more; the ones left out are named on its line). Every
assembly is built (and checked to be writable in format 1) before any file is written; one that
cannot be built is a line ``not converted: <file>: problem 1 solution 3: <fault>`` and the
others are still written, the exit code then being 2. Each file is written to a temporary file
in ``DIR`` and renamed into place, all of them or none (an existing file is replaced only with
``--force``, and never the input).

``assemblyplan convert DIR -o OUT.json`` (a folder of mesh files) or ``assemblyplan convert
a.stl b.stl -o OUT.json``: the assembly of the meshes (one part per file, named by its stem;
a folder's sorted by name, a list's in the order given; ``--base NAME``) as one assembly file.
Its parts are ``{"name": N, "mesh": PATH}`` entries, the path relative to the folder of
``OUT.json`` (so the file can move with its meshes), or with ``--inline`` the convex pieces the
meshes were cut into (the file then stands alone). Every mesh is read and checked first; a bad
one stops the command with nothing written. The output is never one of the meshes, and an
existing file is replaced only with ``--force``.
"""

from __future__ import annotations

import argparse
import os
import sys
from contextlib import suppress
from pathlib import Path
from typing import Any

from assemblyplan.cli.common import (
    EXIT_OK,
    EXIT_USAGE,
    Output,
    UsageError,
    add_force,
    add_inputs,
    add_limit_flags,
    discard,
    is_puzzle,
    limits_from,
    load_inputs,
    plural,
    refuse_overwrite,
    resolve_inputs,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``convert`` subcommand."""
    cv: argparse.ArgumentParser = subparsers.add_parser(
        "convert",
        help="write a BurrTools puzzle's stored assemblies, or mesh files, as assembly JSON",
        description="Write every stored solution of every problem of a .xmpuzzle file as an "
        "assembly file (format 1) named STEM-pN-sK.json in DIR, with the pieces it places; a "
        "solution that cannot be built is reported on a line of its own, the others are still "
        "written, and the exit code is then 2. Or write the assembly of a folder of mesh "
        "files, or of a list of them, as one "
        "assembly file OUT.json whose parts name the mesh files (paths relative to OUT.json) "
        "or, with --inline, hold their convex pieces.",
    )
    add_inputs(cv, "BurrTools puzzle (.xmpuzzle), or one mesh file")
    cv.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT",
        help="folder to write (puzzles), or the assembly file to write (meshes)",
    )
    cv.add_argument(
        "--inline",
        action="store_true",
        help="meshes: write each part's convex pieces instead of the path of its mesh file",
    )
    add_force(cv)
    add_limit_flags(cv)
    cv.set_defaults(func=run)
    return cv


def _fault(exc: Exception, prefixes: tuple[str, ...]) -> str:
    """The message of ``exc`` without the file and solution it starts with."""
    text = str(exc)
    for prefix in prefixes:
        if text.startswith(prefix + ": "):
            return text[len(prefix) + 2 :]
    return text


def run(args: argparse.Namespace) -> int:
    """Convert ``args.inputs`` into ``args.output``."""
    from assemblyplan.errors import InputError
    from assemblyplan.io.mesh import is_mesh

    read = resolve_inputs(args)
    if len(args.inputs) > 1 or Path(args.file).is_dir() or is_mesh(args.file):
        return _run_meshes(args, read)
    if args.inline:
        raise UsageError("--inline applies to mesh files (a folder or a list of them)")
    if not is_puzzle(args.file):
        raise InputError(
            f"{args.file}: convert reads BurrTools .xmpuzzle files, folders of mesh files and "
            "mesh files"
        )
    return _run_puzzle(args)


def _run_meshes(args: argparse.Namespace, read: list[str]) -> int:
    """Mesh files into one assembly file (module docstring)."""
    from assemblyplan.errors import InputError
    from assemblyplan.io import save_json

    target = Output(args.output, inputs=read, force=args.force)
    asm = load_inputs(args)  # every mesh read and checked before anything is written
    meshes = None
    if not args.inline:
        folder = os.path.abspath(target.path.parent)
        # the parts are in the order the files were read, each named by its file's stem
        meshes = {
            part.name: Path(os.path.relpath(os.path.abspath(path), folder)).as_posix()
            for part, path in zip(asm.parts, read, strict=True)
        }
    with target.staged(".json") as tmp:
        try:
            save_json(asm, tmp, meshes)
        except InputError as exc:  # names the temporary file
            raise UsageError(str(exc).replace(str(tmp), str(target))) from None
    how = "convex pieces inline" if args.inline else "parts name their mesh files"
    print(f"wrote {target} ({plural(len(asm.parts), 'part')}; {how})")
    return EXIT_OK


def _run_puzzle(args: argparse.Namespace) -> int:
    """Every stored assembly of a puzzle into a folder (module docstring)."""
    from assemblyplan.errors import InputError
    from assemblyplan.io import dump_json, save_json
    from assemblyplan.io.xmpuzzle import read_xmpuzzle, solution_assembly, unplaced_pieces
    from assemblyplan.io.xmpuzzle.assembly import problem_label

    refuse_overwrite(args.output, args.file)
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UsageError(f"cannot write into {out}: not a folder")
    puzzle = read_xmpuzzle(args.file, limits=limits_from(args))
    stem = Path(args.file).name[: -len(".xmpuzzle")]
    # 1. every assembly, in memory, before any file; one that fails is reported, not written
    built = []
    left_out: list[tuple[str, ...]] = []
    faults: list[str] = []
    for prob in puzzle.problems:
        for sol in prob.solutions:
            where = f"{problem_label(puzzle, prob)}: solution {sol.index}"
            try:
                asm = solution_assembly(puzzle, prob.index, sol.index, skip_unplaced=True)
                dump_json(asm)  # representable in format 1
            except InputError as exc:
                fault = _fault(exc, (where, str(puzzle.source), str(args.file)))
                faults.append(f"{args.file}: problem {prob.index} solution {sol.index}: {fault}")
                continue
            built.append((out / f"{stem}-p{prob.index}-s{sol.index}.json", asm))
            left_out.append(unplaced_pieces(puzzle, prob.index, sol.index))
    for fault in faults:
        print(f"not converted: {fault}")
    if not built:
        if faults:
            raise InputError(
                f"{args.file}: no stored solution could be converted (nothing written)"
            )
        raise InputError(f"{args.file}: no stored solutions to convert")
    made = not out.exists()
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create {out}: {exc.strerror or exc}") from None
    # 2. every target checked (no input, no existing file without --force), then written
    try:
        targets = [Output(path, inputs=[args.file], force=args.force) for path, _ in built]
        _write_all(targets, [asm for _, asm in built], save_json)
    except BaseException:
        if made:  # nothing written: not even the folder
            with suppress(OSError):
                out.rmdir()
        raise
    for target, (_, asm), unplaced in zip(targets, built, left_out, strict=True):
        note = f"; not placed: {', '.join(unplaced)}" if unplaced else ""
        print(f"wrote {target} ({plural(len(asm.parts), 'part')}{note})")
    if faults:
        print(
            f"assemblyplan: {len(faults)} of {len(faults) + len(built)} stored assemblies not "
            "converted; exit code 2",
            file=sys.stderr,
        )
        return EXIT_USAGE
    return EXIT_OK


def _write_all(targets: list[Output], assemblies: list[Any], save: Any) -> None:
    """Write each assembly to its target: every one to a temporary file first, then each
    renamed into place; on a failure the temporary files, and the files this call had
    already created, are removed."""
    from assemblyplan.errors import InputError

    staged: list[Path] = []
    created: list[Path] = []
    try:
        for target, asm in zip(targets, assemblies, strict=True):
            tmp = target.temporary(".json")
            staged.append(tmp)
            try:
                save(asm, tmp)
            except InputError as exc:  # names the temporary file
                raise UsageError(str(exc).replace(str(tmp), str(target))) from None
        for target, tmp in zip(targets, staged, strict=True):
            existed = os.path.lexists(target.path)
            target.commit(tmp)
            if not existed:
                created.append(target.path)
    except BaseException:
        for path in created:
            discard(path)
        raise
    finally:
        for tmp in staged:
            discard(tmp)
