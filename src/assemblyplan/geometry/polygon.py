"""Planar polygons with holes: validation and orientation (input boundary of 2D parts).

A :class:`PolygonWithHoles` holds an exterior ring (counter-clockwise) and hole rings
(clockwise), as read-only ``(m, 2)`` arrays without the closing vertex. :func:`make_polygon`
validates raw rings and returns one, or raises :class:`ValueError` with the fault named
(the caller adds the file and part).

Examples
--------
>>> from assemblyplan.geometry.polygon import make_polygon
>>> p = make_polygon([[0, 0], [0, 1], [1, 1], [1, 0]])
>>> p.exterior.tolist()
[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
>>> p.area
1.0
>>> make_polygon([[0, 0], [1, 1], [1, 0], [0, 1]])
Traceback (most recent call last):
...
ValueError: the polygon is self-intersecting (Self-intersection[0.5 0.5])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.native import interruptible

__all__ = ["PolygonWithHoles", "make_polygon", "ring_area"]

FloatArray = NDArray[np.float64]


def ring_area(ring: FloatArray) -> float:
    """Signed area of a closed ring given without its closing vertex (positive: ccw).

    Examples
    --------
    >>> import numpy as np
    >>> ring_area(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    0.5
    >>> ring_area(np.array([[1e6, 1e6], [1e6 + 1e-3, 1e6], [1e6, 1e6 + 1e-3]])) > 0  # far out
    True

    The shoelace sum is taken from the ring's first vertex, so the round-off is relative to
    the ring's own size, not to its distance from the origin.
    """
    d = ring - ring[0]
    x, y = d[:, 0], d[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


@dataclass(frozen=True, eq=False)
class PolygonWithHoles:
    """A valid planar polygon: ccw exterior, cw holes, read-only ``(m, 2)`` float arrays."""

    exterior: FloatArray
    holes: tuple[FloatArray, ...] = ()

    @property
    def area(self) -> float:
        """Area (exterior minus holes)."""
        return ring_area(self.exterior) + sum(ring_area(h) for h in self.holes)

    def to_shapely(self) -> Any:
        """The same polygon as a ``shapely.Polygon``."""
        import shapely

        return shapely.Polygon(self.exterior, list(self.holes))

    def translated(self, offset: Sequence[float]) -> PolygonWithHoles:
        """The polygon moved by ``offset``."""
        o = np.asarray(offset, dtype=np.float64)
        return PolygonWithHoles(_ro(self.exterior + o), tuple(_ro(h + o) for h in self.holes))


def _ro(a: FloatArray) -> FloatArray:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def _clean_ring(raw: Any, what: str) -> FloatArray:
    try:
        ring = np.array(raw, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a list of [x, y] points") from None
    if ring.ndim != 2 or ring.shape[1] != 2:
        raise ValueError(f"{what} must be a list of [x, y] points; got shape {ring.shape}")
    if not np.all(np.isfinite(ring)):
        raise ValueError(f"{what} has a coordinate that is NaN or infinite")
    if len(ring) > 1 and np.array_equal(ring[0], ring[-1]):
        ring = ring[:-1]
    # drop consecutive duplicates
    keep = np.ones(len(ring), dtype=bool)
    keep[1:] = np.any(ring[1:] != ring[:-1], axis=1)
    ring = ring[keep]
    if len(ring) > 1 and np.array_equal(ring[0], ring[-1]):
        ring = ring[:-1]
    if len({tuple(v) for v in ring.tolist()}) < 3:  # (np.unique by rows imports numpy.ma)
        raise ValueError(f"{what} has fewer than three distinct vertices")
    return ring


def make_polygon(
    exterior: Any, holes: Sequence[Any] = (), *, budget: Budget | None = None
) -> PolygonWithHoles:
    """Validate rings and build a :class:`PolygonWithHoles`.

    Parameters
    ----------
    exterior : array_like of shape (m, 2)
        Outer ring, either orientation, closing vertex optional.
    holes : sequence of array_like
        Hole rings.
    budget : Budget or None
        Checked while GEOS validates the rings: from
        :data:`~assemblyplan.geometry.native.THREAD_SIZE` vertices on, GEOS runs in a worker
        thread that the budget and Ctrl-C can abandon (its validity check is quadratic on spiky
        rings: about 30 s for 10^5 vertices), raising :class:`~assemblyplan.budget.Exhausted`.

    Returns
    -------
    PolygonWithHoles

    Raises
    ------
    ValueError
        Fewer than three distinct vertices, NaN or inf, zero area, a self-intersecting ring,
        or a hole not inside the exterior (or touching it or another hole along a line).
    """
    if budget is not None:
        budget.check()
    ext = _clean_ring(exterior, "the polygon")
    hs = [_clean_ring(h, f"hole {i}") for i, h in enumerate(holes)]
    size = len(ext) + sum(len(h) for h in hs)
    fault = interruptible(_fault, ext, hs, budget=budget, size=size)
    if fault is not None:
        raise ValueError(fault)
    if ring_area(ext) < 0:
        ext = ext[::-1]
    hs = [h[::-1] if ring_area(h) > 0 else h for h in hs]
    # start the exterior at its lexicographically smallest vertex (canonical form)
    start = int(np.lexsort((ext[:, 1], ext[:, 0]))[0])
    ext = np.roll(ext, -start, axis=0)
    return PolygonWithHoles(_ro(ext), tuple(_ro(h) for h in hs))


def _fault(ext: FloatArray, hs: Sequence[FloatArray]) -> str | None:
    """What is wrong with the rings (either orientation), or ``None``: the checks of
    :func:`make_polygon`, in its order. Shapely's functions, not the geometry properties: the
    properties hold the GIL while GEOS works (measured), the functions release it."""
    import shapely

    if np.linalg.matrix_rank(ext - ext.mean(axis=0)) < 2:
        return "the polygon has zero area (its vertices are collinear)"
    outer = shapely.Polygon(ext)
    if not shapely.is_valid(outer):
        return f"the polygon is self-intersecting ({shapely.is_valid_reason(outer)})"
    if abs(ring_area(ext)) <= 0.0:
        return "the polygon has zero area"
    if not hs:
        return None  # the polygon is ``outer``, valid, of nonzero area
    for i, h in enumerate(hs):
        hp = shapely.Polygon(h)
        if np.linalg.matrix_rank(h - h.mean(axis=0)) < 2:
            return f"hole {i} has zero area (its vertices are collinear)"
        if not shapely.is_valid(hp):
            return f"hole {i} is self-intersecting ({shapely.is_valid_reason(hp)})"
        if not shapely.contains(outer, hp):
            return f"hole {i} is not inside the polygon"
    ccw = ext[::-1] if ring_area(ext) < 0 else ext
    full = shapely.Polygon(ccw, [h[::-1] if ring_area(h) > 0 else h for h in hs])
    if not shapely.is_valid(full):
        return f"the holes overlap or cut the polygon ({shapely.is_valid_reason(full)})"
    if shapely.area(full) <= 0:
        return "the polygon has zero area"
    return None
