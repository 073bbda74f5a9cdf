"""``assemblyplan convert PUZZLE.xmpuzzle -o DIR``: every stored assembly of a BurrTools puzzle
as an assembly JSON file ``STEM-pN-sK.json`` in ``DIR``.

All or nothing: every assembly is built (and checked to be writable in format 1) before any
file is written; when one fails, nothing is written and the error names the problem and the
solution (``problem 1 solution 3: <fault>``). Then each file is written to a temporary file in
``DIR`` and renamed into place; an existing file is replaced only with ``--force``, and never
the input.
"""

from __future__ import annotations

import argparse
import os
from contextlib import suppress
from pathlib import Path
from typing import Any

from assemblyplan.cli.common import (
    EXIT_OK,
    Output,
    UsageError,
    add_force,
    add_limit_flags,
    discard,
    is_puzzle,
    limits_from,
    plural,
    refuse_overwrite,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``convert`` subcommand."""
    cv: argparse.ArgumentParser = subparsers.add_parser(
        "convert",
        help="write the stored assemblies of a BurrTools puzzle as assembly JSON files",
        description="Write every stored solution of every problem of a .xmpuzzle file as an "
        "assembly file (format 1) named STEM-pN-sK.json in DIR: all of them, or none when one "
        "fails.",
    )
    cv.add_argument("file", help="BurrTools puzzle (.xmpuzzle)")
    cv.add_argument("-o", "--output", required=True, metavar="DIR", help="folder to write")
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
    """Convert ``args.file`` into ``args.output``."""
    from assemblyplan.errors import InputError
    from assemblyplan.io import dump_json, save_json
    from assemblyplan.io.xmpuzzle import read_xmpuzzle, solution_assembly
    from assemblyplan.io.xmpuzzle.assembly import problem_label

    if not is_puzzle(args.file):
        raise InputError(f"{args.file}: convert reads BurrTools .xmpuzzle files")
    refuse_overwrite(args.output, args.file)
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UsageError(f"cannot write into {out}: not a folder")
    puzzle = read_xmpuzzle(args.file, limits=limits_from(args))
    stem = Path(args.file).name[: -len(".xmpuzzle")]
    # 1. every assembly, in memory: the first fault stops the command before any file
    built = []
    for prob in puzzle.problems:
        for sol in prob.solutions:
            where = f"{problem_label(puzzle, prob)}: solution {sol.index}"
            try:
                asm = solution_assembly(puzzle, prob.index, sol.index)
                dump_json(asm)  # representable in format 1
            except InputError as exc:
                fault = _fault(exc, (where, str(puzzle.source), str(args.file)))
                raise InputError(
                    f"{args.file}: problem {prob.index} solution {sol.index}: {fault} "
                    "(nothing written)"
                ) from None
            built.append((out / f"{stem}-p{prob.index}-s{sol.index}.json", asm))
    if not built:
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
    for target, (_, asm) in zip(targets, built, strict=True):
        print(f"wrote {target} ({plural(len(asm.parts), 'part')})")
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
