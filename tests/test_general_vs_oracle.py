"""The translational planner against the exact arrangement oracle, on slanted planar assemblies.

Hypothesis draws tiny assemblies of a base and one or two moving parts from small integer
coordinates (:func:`assemblies`): bases with notches whose walls slant, lean inwards
(dovetails) or meet in a V, and C-shaped bases with slanted jaws; moving parts are polygons
of three to five corners, many of them taken from the base's corners and from lattice points
on its edges, each lifted by whole units until it overlaps nothing, so that contacts are
exact and often degenerate (corner on edge, corner on corner, collinear edges, one part
resting on two others). Overlaps are decided exactly by the oracle. The oracle
(:mod:`arrangement_oracle`) gets its own exact triangulation of every outline; the planner
gets the outlines through :func:`assemblyplan.problem.planar_part`.

Every verdict the oracle decides must be the planner's. The planner may answer ``unknown``
only for a budget reason (``time_limit``, ``cell_budget``, ``separations``); ``undecided_lp``
is a failure. The run is derandomised: by default :data:`QUICK` examples, a few seconds;
``ASSEMBLYPLAN_FUZZ=long`` runs fifty times as many (600, about two minutes),
``ASSEMBLYPLAN_FUZZ=<N>`` runs N (the switch of ``tests/test_fuzz.py``). A failure prints the
assembly as JSON (outlines, base first).
"""

from __future__ import annotations

import json
import os
from fractions import Fraction
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from assemblyplan.api import plan
from assemblyplan.problem import make_assembly, planar_part

try:  # tests/ on sys.path (rootdir-less "prepend" import mode)
    from arrangement_oracle import convex_hull, decide, overlapping, triangulate
except ImportError:  # pragma: no cover - tests/ is a package
    from tests.arrangement_oracle import convex_hull, decide, overlapping, triangulate

Ring = list[tuple[int, int]]

QUICK = 12
"""Examples in the default run."""
TIME_LIMIT = 20.0
"""Seconds the planner gets per assembly."""
BUDGET_REASONS = {"time_limit", "cell_budget", "separations"}
"""Reasons of an ``unknown`` that are a budget, not a failure."""

_MODE = os.environ.get("ASSEMBLYPLAN_FUZZ", "")


def _examples(quick: int) -> int:
    if _MODE == "long":
        return quick * 50
    if _MODE.isdigit():
        return int(_MODE)
    return quick


# --------------------------------------------------------------------------- exact helpers
def _cross(o: tuple[int, int], a: tuple[int, int], b: tuple[int, int]) -> int:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _segments_meet(p: Any, q: Any, r: Any, s: Any) -> bool:
    """Closed segments ``pq`` and ``rs`` share a point (exact, integers)."""
    d1, d2, d3, d4 = _cross(r, s, p), _cross(r, s, q), _cross(p, q, r), _cross(p, q, s)
    if ((d1 > 0) != (d2 > 0) and d1 != 0 and d2 != 0) and (
        (d3 > 0) != (d4 > 0) and d3 != 0 and d4 != 0
    ):
        return True

    def on(a: Any, b: Any, c: Any) -> bool:
        return (
            _cross(a, b, c) == 0
            and min(a[0], b[0]) <= c[0] <= max(a[0], b[0])
            and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])
        )

    return on(r, s, p) or on(r, s, q) or on(p, q, r) or on(p, q, s)


def is_simple(ring: Ring) -> bool:
    """A ring of distinct corners whose edges meet only where consecutive ones share a corner,
    with nonzero area and no straight or folded-back corner."""
    n = len(ring)
    if n < 3 or len(set(ring)) != n:
        return False
    if any(_cross(ring[i - 1], ring[i], ring[(i + 1) % n]) == 0 for i in range(n)):
        return False
    edges = [(ring[i], ring[(i + 1) % n]) for i in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if _segments_meet(*edges[i], *edges[j]):
                return False
    return True


def _lattice_on(p: tuple[int, int], q: tuple[int, int]) -> list[tuple[int, int]]:
    """The lattice points of segment ``pq``, its ends included."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    steps = max(abs(dx), abs(dy))
    out = []
    for k in range(steps + 1):
        t = Fraction(k, steps) if steps else Fraction(0)
        x, y = p[0] + t * dx, p[1] + t * dy
        if x.denominator == 1 and y.denominator == 1:
            out.append((int(x), int(y)))
    return out


def _star_order(points: list[tuple[int, int]]) -> Ring:
    """The points in counter-clockwise order around their centroid (exact, by half-plane and
    cross product)."""
    n = len(points)
    cx, cy = Fraction(sum(p[0] for p in points), n), Fraction(sum(p[1] for p in points), n)

    def key(p: tuple[int, int]) -> tuple[int, Fraction]:
        x, y = p[0] - cx, p[1] - cy
        if x == 0 and y == 0:
            return (0, Fraction(0))
        upper = y > 0 or (y == 0 and x > 0)
        # within a half, order by the cotangent-like ratio (exact)
        if upper:
            return (0, -x / (abs(x) + abs(y)))
        return (1, x / (abs(x) + abs(y)))

    return sorted(points, key=key)


# --------------------------------------------------------------------------- the generator
def _base_notch(draw: Any) -> tuple[Ring, Ring]:
    """A block with a notch from the top: walls that slant outwards, meet in a V, or lean
    inwards on one side or both (dovetails). Returns the outline and the notch's corners from
    its right top corner down and round to its left top corner."""
    w = draw(st.integers(4, 7))
    h = draw(st.integers(2, 4))
    d = draw(st.integers(1, h - 1))
    style = draw(st.sampled_from(["dovetail", "half", "slanted", "v"]))
    if style == "v":
        x0 = draw(st.integers(1, w - 2))
        x3 = draw(st.integers(x0 + 1, w - 1))
        x1 = x2 = draw(st.integers(1, w - 1))
    elif style == "slanted":
        x0 = draw(st.integers(1, w - 3))
        x3 = draw(st.integers(x0 + 2, w - 1))
        x1 = draw(st.integers(x0, x3 - 1))
        x2 = draw(st.integers(x1 + 1, x3))
    else:
        x1 = draw(st.integers(1, w - 3))
        x2 = draw(st.integers(x1 + 2, w - 1))
        x0 = draw(st.integers(x1 + 1, x2 - 1))
        x3 = draw(st.integers(x0 + 1, x2)) if style == "dovetail" else x2
        if style == "half" and draw(st.booleans()):  # the overhang on the right instead
            x0, x3 = x1, draw(st.integers(x1 + 1, x2 - 1))
    right_y = h + draw(st.integers(-1, 1))
    left_y = h + draw(st.integers(-1, 1))
    floor = [(x2, d)] if x1 == x2 else [(x2, d), (x1, d)]
    ring = _clean([(0, 0), (w, 0), (w, right_y), (x3, h), *floor, (x0, h), (0, left_y)])
    notch = [(x3, h), *floor, (x0, h)]
    return ring, notch


def _base_jaws(draw: Any) -> tuple[Ring, list[tuple[int, int]]]:
    """A C open to the right whose jaws slant."""
    w = draw(st.integers(4, 6))
    h = draw(st.integers(4, 5))
    y_lo = draw(st.integers(1, 2))
    y_hi = draw(st.integers(y_lo + 1, h - 1))
    a = draw(st.integers(1, w - 2))  # the back of the mouth
    tip_lo = draw(st.integers(0, y_lo))
    tip_hi = draw(st.integers(y_hi, h))
    ring = [
        (0, 0),
        (w, 0),
        (w, tip_lo),
        (a, y_lo),
        (a, y_hi),
        (w, tip_hi),
        (w, h),
        (0, h),
    ]
    if tip_lo == 0:
        ring.remove((w, 0))
    if tip_hi == h:
        ring.remove((w, h))
    mouth = [(w, tip_lo), (a, y_lo), (a, y_hi), (w, tip_hi)]
    return ring, mouth


def _point(draw: Any, special: list[tuple[int, int]], box: tuple[int, int, int, int]) -> Any:
    if draw(st.booleans()):
        return draw(st.sampled_from(special))
    x0, x1, y0, y1 = box
    return (draw(st.integers(x0, x1)), draw(st.integers(y0, y1)))


def _moving(
    draw: Any, special: list[tuple[int, int]], box: tuple[int, int, int, int], placed: list[Any]
) -> Ring | None:
    """A moving part of 3 to 5 corners, lifted by whole units until it overlaps nothing."""
    k = draw(st.integers(3, 5))
    pts = list(dict.fromkeys(_point(draw, special, box) for _ in range(k)))
    if len(pts) < 3:
        return None
    ring = _star_order(pts)
    if not is_simple(ring):
        try:
            ring = _hull(pts)
        except ValueError:
            return None
    for _ in range(12):
        mine = triangulate(ring)
        if not any(overlapping([other, mine]) for other in placed):
            return ring
        ring = [(x, y + 1) for x, y in ring]
    return None  # pragma: no cover - twelve units lift any part clear


def _hull(pts: list[tuple[int, int]]) -> list[tuple[int, int]]:
    return [(int(p[0]), int(p[1])) for p in convex_hull(pts)]


def _clean(ring: Ring) -> Ring:
    """The ring without repeated or straight corners."""
    out = [p for i, p in enumerate(ring) if p != ring[i - 1]]
    changed = True
    while changed and len(out) > 3:
        changed = False
        for i in range(len(out)):
            if _cross(out[i - 1], out[i], out[(i + 1) % len(out)]) == 0:
                del out[i]
                changed = True
                break
    return out


def _dense(ring: Ring) -> Ring:
    """The ring with every lattice point of its edges as a corner."""
    out: Ring = []
    for i in range(len(ring)):
        out += _lattice_on(ring[i], ring[(i + 1) % len(ring)])[:-1]
    return out


def _plug(draw: Any, opening: Ring, upward: bool) -> Ring | None:
    """The opening of the base filled exactly, sticking out by 0 to 2 units (up for a notch,
    right for a mouth)."""
    e = draw(st.integers(0, 2))
    first, last = opening[0], opening[-1]
    if upward:  # opening runs from the notch's right top corner to its left one
        ring = [*opening] + ([(last[0], last[1] + e), (first[0], first[1] + e)] if e else [])
    else:  # the mouth runs from the lower tip to the upper one, ccw seen from inside
        ring = [*opening] + ([(last[0] + e, last[1]), (first[0] + e, first[1])] if e else [])
        ring.reverse()
    ring = _clean(ring)
    area2 = sum(
        ring[i][0] * ring[(i + 1) % len(ring)][1] - ring[(i + 1) % len(ring)][0] * ring[i][1]
        for i in range(len(ring))
    )
    if area2 < 0:
        ring.reverse()
    return ring if len(ring) >= 3 and is_simple(ring) else None


def _cut(draw: Any, ring: Ring) -> tuple[Ring, Ring] | None:
    """The ring cut in two along a chord between two lattice points of its boundary."""
    dense = _dense(ring)
    n = len(dense)
    if n < 4:
        return None
    i = draw(st.integers(0, n - 1))
    j = (i + draw(st.integers(2, max(2, n - 2)))) % n
    i, j = min(i, j), max(i, j)
    one = _clean(dense[i : j + 1])
    two = _clean(dense[j:] + dense[: i + 1])
    if len(one) < 3 or len(two) < 3 or not (is_simple(one) and is_simple(two)):
        return None
    return one, two


@st.composite
def assemblies(draw: Any) -> list[Ring]:
    """Outlines, base first, of a base and one or two moving parts that do not overlap."""
    notch = draw(st.booleans())
    ring, opening = (_base_notch if notch else _base_jaws)(draw)
    special = sorted(
        {p for i in range(len(opening) - 1) for p in _lattice_on(opening[i], opening[i + 1])}
        | set(ring)
    )
    xs = [p[0] for p in opening]
    ys = [p[1] for p in opening]
    box = (min(xs) - 1, max(xs) + 1, min(ys), max(ys) + 1)
    rings = [ring]
    placed = [triangulate(ring)]
    wanted = draw(st.integers(1, 2))
    if draw(st.booleans()):  # a plug: whole, or cut with one or both halves kept
        plug = _plug(draw, opening, notch)
        halves = _cut(draw, plug) if plug is not None and draw(st.booleans()) else None
        candidates = [plug] if halves is None else list(halves)[: wanted if wanted else 1]
        for part in candidates:
            if part is None:
                continue
            mine = triangulate(part)
            if not any(overlapping([other, mine]) for other in placed):
                rings.append(part)
                placed.append(mine)
    while len(rings) < 1 + wanted:
        part = _moving(draw, special, box, placed)
        if part is None:  # the corners drawn span no area: a small triangle at a contact point
            x, y = draw(st.sampled_from(special))
            part = [(x, y), (x + 1, y), (x, y + 1)]
            while any(overlapping([other, triangulate(part)]) for other in placed):
                part = [(px, py + 1) for px, py in part]
        rings.append(part)
        placed.append(triangulate(part))
    return rings


# --------------------------------------------------------------------------- the comparison
def compare(rings: list[Ring]) -> tuple[str | None, str, str | None]:
    """The oracle's verdict, the planner's verdict and its reason, for outlines base first."""
    oracle = decide([triangulate(r) for r in rings]).verdict
    parts = [planar_part(f"P{i}", r) for i, r in enumerate(rings)]
    result = plan(make_assembly("drawn", 2, parts), "translational", time_limit=TIME_LIMIT)
    return oracle, result.verdict.value, result.reason


@settings(
    derandomize=True,
    database=None,
    max_examples=_examples(QUICK),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(assemblies())
def test_planner_matches_the_oracle(rings: list[Ring]) -> None:
    oracle, verdict, reason = compare(rings)
    where = json.dumps({"parts": rings})
    if oracle is None:
        return  # the oracle's search ran out: nothing to compare
    if verdict == "unknown":
        assert reason in BUDGET_REASONS, f"unknown for {reason} (oracle: {oracle}): {where}"
        return
    assert verdict == oracle, f"planner {verdict}, oracle {oracle}: {where}"


def test_generator_draws_degenerate_contacts() -> None:
    """The drawn assemblies are valid and touch: examples of each kind occur."""
    seen: set[str] = set()

    @settings(derandomize=True, database=None, max_examples=40, deadline=None)
    @given(assemblies())
    def check(rings: list[Ring]) -> None:
        for r in rings:
            assert is_simple(r), r
        assert not overlapping([triangulate(r) for r in rings])
        seen.add(f"{len(rings)} parts")
        corners = [set(r) for r in rings]
        if any(corners[0] & c for c in corners[1:]):
            seen.add("shared corner")

    check()
    assert {"2 parts", "3 parts", "shared corner"} <= seen, seen
