"""``assemblyplan convert PUZZLE.xmpuzzle -o DIR``: every stored assembly of a BurrTools puzzle
as an assembly JSON file ``STEM-pN-sK.json`` in ``DIR``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from assemblyplan.cli.common import EXIT_OK, EXIT_USAGE, is_puzzle, plural, refuse_overwrite


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """The ``convert`` subcommand."""
    cv: argparse.ArgumentParser = subparsers.add_parser(
        "convert",
        help="write the stored assemblies of a BurrTools puzzle as assembly JSON files",
        description="Write every stored solution of every problem of a .xmpuzzle file as an "
        "assembly file (format 1) named STEM-pN-sK.json in DIR.",
    )
    cv.add_argument("file", help="BurrTools puzzle (.xmpuzzle)")
    cv.add_argument("-o", "--output", required=True, metavar="DIR", help="folder to write")
    cv.set_defaults(func=run)
    return cv


def run(args: argparse.Namespace) -> int:
    """Convert ``args.file`` into ``args.output``."""
    from assemblyplan.errors import InputError
    from assemblyplan.io import save_json
    from assemblyplan.io.xmpuzzle import read_xmpuzzle, solution_assembly

    if not is_puzzle(args.file):
        raise InputError(f"{args.file}: convert reads BurrTools .xmpuzzle files")
    refuse_overwrite(args.output, args.file)
    puzzle = read_xmpuzzle(args.file)
    out = Path(args.output)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"assemblyplan: cannot create {out}: {exc.strerror}", file=sys.stderr)
        return EXIT_USAGE
    stem = Path(args.file).name[: -len(".xmpuzzle")]
    written = 0
    for prob in puzzle.problems:
        for sol in prob.solutions:
            path = out / f"{stem}-p{prob.index}-s{sol.index}.json"
            refuse_overwrite(path, args.file)
            asm = solution_assembly(puzzle, prob.index, sol.index)
            try:
                save_json(asm, path)
            except OSError as exc:
                print(f"assemblyplan: cannot write {path}: {exc.strerror}", file=sys.stderr)
                return EXIT_USAGE
            print(f"wrote {path} ({plural(len(asm.parts), 'part')})")
            written += 1
    if not written:
        raise InputError(f"{args.file}: no stored solutions to convert")
    return EXIT_OK
