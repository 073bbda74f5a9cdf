"""The limit on the convex pieces of one mesh, shared by every decomposition.

:func:`~assemblyplan.geometry.mesh_solid.mesh_pieces` and the decompositions it picks from
(:func:`~assemblyplan.geometry.orthogonal_mesh.orthogonal_boxes`,
:func:`~assemblyplan.geometry.bsp.bsp_pieces`) stop at ``max_pieces`` pieces, by default
:data:`MAX_PIECES`, with the one error :func:`too_many_pieces`.

Examples
--------
>>> from assemblyplan.geometry.mesh_limits import MAX_PIECES, too_many_pieces
>>> MAX_PIECES
10000
>>> str(too_many_pieces(3))
'the convex decomposition needs more than 3 pieces (max_pieces=3)'
"""

from __future__ import annotations

__all__ = ["MAX_PIECES", "too_many_pieces"]

MAX_PIECES = 10_000
"""Default limit on the number of convex pieces of one mesh."""


def too_many_pieces(limit: int) -> ValueError:
    """The error (to raise) for a decomposition that needs more than ``limit`` pieces."""
    return ValueError(
        f"the convex decomposition needs more than {limit} pieces (max_pieces={limit})"
    )
