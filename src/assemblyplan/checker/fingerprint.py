"""Which assembly a plan belongs to: a digest of the geometry (``docs/formats.md``, "Plan files").

A plan is only meaningful for the assembly it was made for. Plans record the assembly's
``name``, ``parts`` and :func:`fingerprint` (``plan.assembly``), and the verifier rejects a
plan whose fingerprint is not the assembly's. The digest covers what the verifier checks the
plan against: the dimension, the part names in order, the base, and each part's geometry (the
planar outline a 2D part was given as, its polygon rings, which the verifier triangulates
itself; the convex pieces of a 3D part), not the assembly's name or source file. Coordinates
enter rounded to 12 significant digits, so float noise (a JSON round trip through another
program, a different summation order) does not change the digest.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> def two(y):
...     return make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                     planar_part("B", [[1, 0], [2, 0], [2, y], [1, y]])])
>>> fp = fingerprint(two(0.3))
>>> fp.startswith("sha256:"), len(fp)
(True, 71)
>>> 0.1 + 0.2 == 0.3, fingerprint(two(0.1 + 0.2)) == fp, fingerprint(two(0.4)) == fp
(False, True, False)
"""

from __future__ import annotations

import hashlib
import json
import weakref
from typing import Any

import numpy as np

from assemblyplan.problem import Assembly, Part

__all__ = ["fingerprint"]

_DIGITS = 12  # significant digits of every coordinate in the digest
_DIGESTS: weakref.WeakKeyDictionary[Assembly, str] = weakref.WeakKeyDictionary()
"""Each assembly's digest, made once (an assembly is immutable)."""


def _numbers(a: Any) -> list[Any]:
    """An array's rows as nested lists of coordinates written to ``_DIGITS`` digits."""
    arr = np.asarray(a, dtype=np.float64)
    flat = [format(float(x) + 0.0, f".{_DIGITS}g") for x in arr.ravel().tolist()]  # -0 is 0
    return np.array(flat, dtype=object).reshape(arr.shape).tolist()


def _geometry(part: Part) -> dict[str, Any]:
    if part.polygons:
        return {
            "polygons": [
                {"exterior": _numbers(poly.exterior), "holes": [_numbers(h) for h in poly.holes]}
                for poly in part.polygons
            ]
        }
    return {"pieces": [_numbers(piece) for piece in part.pieces]}


def fingerprint(assembly: Assembly) -> str:
    """A stable digest of an assembly's geometry: ``"sha256:"`` and 64 hex digits.

    Parameters
    ----------
    assembly : Assembly

    Returns
    -------
    str
        The SHA-256 of a canonical JSON text of the dimension, the part names in order, the
        base and every part's geometry (2D: its polygon rings; 3D: its convex pieces'
        vertices), coordinates rounded to 12 significant digits. Equal for assemblies that
        differ only by float noise, in name or in source; different when a vertex moves.
    """
    digest = _DIGESTS.get(assembly)
    if digest is None:
        digest = _DIGESTS[assembly] = _digest(assembly)
    return digest


def _digest(assembly: Assembly) -> str:
    doc = {
        "dimension": assembly.dimension,
        "names": list(assembly.names),
        "base": assembly.base,
        "parts": [{"name": p.name, **_geometry(p)} for p in assembly.parts],
    }
    text = json.dumps(doc, separators=(",", ":"), sort_keys=True, ensure_ascii=True)
    return "sha256:" + hashlib.sha256(text.encode("ascii")).hexdigest()
