"""The 48 orientations of BurrTools' cube grid, in BurrTools' numbering.

A placement ``x y z t`` in a ``.xmpuzzle`` solution (``docs/formats.md``, section
"Solutions") puts voxel ``v`` of a piece's shape at ``R[t] @ (v - hotspot) + (x, y, z)``. Entries
0-23 are the rotations (determinant +1), 24-47 the mirrored orientations (determinant -1).

Examples
--------
>>> from assemblyplan.io.burr_orientations import ORIENTATIONS, orientation
>>> len(ORIENTATIONS)
48
>>> orientation(1).tolist()
[[1, 0, 0], [0, 0, -1], [0, 1, 0]]
>>> orientation(1) @ [0, 1, 0]
array([0, 0, 1])
>>> orientation(48)
Traceback (most recent call last):
...
ValueError: orientation 48 is out of range (BurrTools' cube grid has orientations 0..47)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["ORIENTATIONS", "orientation"]

Matrix = tuple[tuple[int, int, int], tuple[int, int, int], tuple[int, int, int]]

# BurrTools' cube-grid orientation numbering: entry t is the row-major 3x3 matrix R[t].
# Generated once from BurrTools' published orientation table and embedded as data
# (tests/test_xmpuzzle.py compares it with a copy of that table when one is present).
ORIENTATIONS: tuple[Matrix, ...] = (
    ((1, 0, 0), (0, 1, 0), (0, 0, 1)),  # 0
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),  # 1
    ((1, 0, 0), (0, -1, 0), (0, 0, -1)),  # 2
    ((1, 0, 0), (0, 0, 1), (0, -1, 0)),  # 3
    ((0, 0, -1), (0, 1, 0), (1, 0, 0)),  # 4
    ((0, -1, 0), (0, 0, -1), (1, 0, 0)),  # 5
    ((0, 0, 1), (0, -1, 0), (1, 0, 0)),  # 6
    ((0, 1, 0), (0, 0, 1), (1, 0, 0)),  # 7
    ((-1, 0, 0), (0, 1, 0), (0, 0, -1)),  # 8
    ((-1, 0, 0), (0, 0, -1), (0, -1, 0)),  # 9
    ((-1, 0, 0), (0, -1, 0), (0, 0, 1)),  # 10
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),  # 11
    ((0, 0, 1), (0, 1, 0), (-1, 0, 0)),  # 12
    ((0, 1, 0), (0, 0, -1), (-1, 0, 0)),  # 13
    ((0, 0, -1), (0, -1, 0), (-1, 0, 0)),  # 14
    ((0, -1, 0), (0, 0, 1), (-1, 0, 0)),  # 15
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),  # 16
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),  # 17
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)),  # 18
    ((0, 0, -1), (1, 0, 0), (0, -1, 0)),  # 19
    ((0, 1, 0), (-1, 0, 0), (0, 0, 1)),  # 20
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),  # 21
    ((0, -1, 0), (-1, 0, 0), (0, 0, -1)),  # 22
    ((0, 0, 1), (-1, 0, 0), (0, -1, 0)),  # 23
    ((-1, 0, 0), (0, 1, 0), (0, 0, 1)),  # 24
    ((-1, 0, 0), (0, 0, -1), (0, 1, 0)),  # 25
    ((-1, 0, 0), (0, -1, 0), (0, 0, -1)),  # 26
    ((-1, 0, 0), (0, 0, 1), (0, -1, 0)),  # 27
    ((0, 0, -1), (0, 1, 0), (-1, 0, 0)),  # 28
    ((0, -1, 0), (0, 0, -1), (-1, 0, 0)),  # 29
    ((0, 0, 1), (0, -1, 0), (-1, 0, 0)),  # 30
    ((0, 1, 0), (0, 0, 1), (-1, 0, 0)),  # 31
    ((1, 0, 0), (0, 1, 0), (0, 0, -1)),  # 32
    ((1, 0, 0), (0, 0, -1), (0, -1, 0)),  # 33
    ((1, 0, 0), (0, -1, 0), (0, 0, 1)),  # 34
    ((1, 0, 0), (0, 0, 1), (0, 1, 0)),  # 35
    ((0, 0, 1), (0, 1, 0), (1, 0, 0)),  # 36
    ((0, 1, 0), (0, 0, -1), (1, 0, 0)),  # 37
    ((0, 0, -1), (0, -1, 0), (1, 0, 0)),  # 38
    ((0, -1, 0), (0, 0, 1), (1, 0, 0)),  # 39
    ((0, -1, 0), (-1, 0, 0), (0, 0, 1)),  # 40
    ((0, 0, 1), (-1, 0, 0), (0, 1, 0)),  # 41
    ((0, 1, 0), (-1, 0, 0), (0, 0, -1)),  # 42
    ((0, 0, -1), (-1, 0, 0), (0, -1, 0)),  # 43
    ((0, 1, 0), (1, 0, 0), (0, 0, 1)),  # 44
    ((0, 0, -1), (1, 0, 0), (0, 1, 0)),  # 45
    ((0, -1, 0), (1, 0, 0), (0, 0, -1)),  # 46
    ((0, 0, 1), (1, 0, 0), (0, -1, 0)),  # 47
)
"""The 48 matrices ``R[t]``, each a tuple of three rows (0-23 rotations, 24-47 mirrors)."""

_MATRICES = np.array(ORIENTATIONS, dtype=np.int64)
_MATRICES.flags.writeable = False


def orientation(t: int) -> NDArray[np.int64]:
    """The matrix ``R[t]`` of BurrTools' orientation number ``t``.

    Parameters
    ----------
    t : int
        0..47 (0-23 rotations, 24-47 mirrored).

    Returns
    -------
    (3, 3) int ndarray
        Read-only; ``R[t] @ v`` turns a voxel offset ``v``.

    Raises
    ------
    ValueError
        ``t`` is not an integer in 0..47.

    Examples
    --------
    >>> orientation(0).tolist()
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> round(float(np.linalg.det(orientation(24))))
    -1
    """
    if isinstance(t, bool) or not isinstance(t, int | np.integer) or not 0 <= t < len(_MATRICES):
        raise ValueError(
            f"orientation {t!r} is out of range (BurrTools' cube grid has orientations 0..47)"
        )
    return _MATRICES[int(t)]
