"""Peeling: decoupling at a small set of parts held still (beyond the paper's §5.3).

The paper decouples at one part whose removal disconnects the reduced D-node graph. Furniture
is often held together by a frame instead: the bookcase's shelves each touch a side panel and
the back panel, no single part separates them, but the base with those two panels does, into
six one-shelf groups and the rest. Peeling takes the groups off one by one, each planned with
everything not yet off held still (as one rigid part, fixed), then plans the frame with the
largest group, which stays, and chains the plans: a plan for the whole, found by many small
searches instead of one large one.

Unlike the one-part split, this proves nothing when a group is stuck (the frame's parts might
have to move relative to each other first), so the caller uses a peeling only when every group
comes apart completely, verifies the chained plan, and otherwise plans the parts together.

* :func:`separator_split`: the base and up to ``max_size`` more parts whose removal leaves the
  most groups (then the smallest largest group) in the interaction graph.
* :meth:`assemblyplan.problem.Assembly.held_still`: a group with the parts held still as one
  fixed part.
* :func:`expand_frame`: the chained plan with the held part replaced by its parts and their
  own plan attached where the groups are done.

Examples
--------
>>> names = ["F", "G", "a", "b", "c", "x", "y", "z"]  # a frame F, G and six parts on them
>>> graph = {n: {"F", "G"} for n in "abcxy"} | {"z": {"F"}}
>>> graph["F"] = set("Gabcxyz"); graph["G"] = set("Fabcxy")
>>> separator_split(names, "F", graph)  # G with the base F holds them all
(('F', 'G'), (('a',), ('b',), ('c',), ('x',), ('y',), ('z',)))
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

import numpy as np

from assemblyplan.planners.components import components
from assemblyplan.plans import PlanNode, Vector
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import Tolerance

__all__ = ["expand_frame", "frame_name", "separator_split"]

MAX_PARTS = 60
"""Assemblies of more parts are not searched for a separator (pairs of parts are tried)."""
MIN_PARTS = 8
"""Smaller assemblies are planned whole: their searches are short, and a peeling costs a
compilation and a search per group."""


def separator_split(
    names: Sequence[str],
    base: str,
    graph: Mapping[str, set[str]],
    max_size: int = 2,
) -> tuple[tuple[str, ...], tuple[tuple[str, ...], ...]] | None:
    """``(frame, groups)``: the base and at most ``max_size`` more parts (in input order) whose
    removal splits the graph into at least two groups, the most groups first, then the
    smallest largest group, then the smallest frame; ``None`` when no such set exists."""
    if not MIN_PARTS <= len(names) <= MAX_PARTS:
        return None
    order = {n: i for i, n in enumerate(names)}
    others = [n for n in names if n != base]
    best: tuple[tuple[int, int, int], tuple[str, ...], list[list[str]]] | None = None
    for size in range(1, max_size + 1):
        for extra in itertools.combinations(others, size):
            held = {base, *extra}
            comps = components(names, graph, held)
            if len(comps) < 2:
                continue
            score = (-len(comps), max(len(c) for c in comps), len(held))
            if best is None or score < best[0]:
                best = (score, tuple(sorted(held, key=order.__getitem__)), comps)
    if best is None:
        return None
    _, frame, comps = best
    groups = [tuple(sorted(c, key=order.__getitem__)) for c in comps]
    groups.sort(key=lambda g: order[g[0]])
    return frame, tuple(groups)


def frame_name(assembly: Assembly, parts: Sequence[str]) -> str:
    """A name for parts held still as one part that no part of the assembly has."""
    name = "+".join(parts[:3]) + ("+..." if len(parts) > 3 else "")
    while name in assembly.names:
        name += "'"
    return name


def expand_frame(
    tree: PlanNode, name: str, frame: Sequence[str], tail: PlanNode, tol: Tolerance
) -> PlanNode | None:
    """The plan ``tree`` (with the frame as the one part ``name``) for the real parts: the
    frame part's offsets and velocities given to each of ``frame``, and the node where the
    frame part is left alone (a child of its own, or the group it escapes alone in) replaced
    by ``tail``, the frame's own plan (which must start where the groups leave the frame, up
    to ``tol.roundoff``). ``None`` when the frame part is never left alone (some group did not
    come off it)."""
    done = [False]

    def walk(node: PlanNode) -> PlanNode:
        if node.parts == (name,):
            done[0] = True
            start = node.path[-1][name]
            if any(
                float(np.max(np.abs(np.subtract(tail.path[0][n], start)))) > tol.roundoff
                for n in frame
            ):
                raise ValueError("the frame's plan does not start where the groups leave it")
            return tail
        parts = tuple(p for n in node.parts for p in (frame if n == name else (n,)))
        path = tuple(_spread(w, name, frame) for w in node.path)
        escape = None if node.escape is None else _spread(node.escape, name, frame)
        children = [walk(c) for c in node.children]
        if (
            node.escape is not None
            and name in node.parts
            and not any(name in c.parts for c in node.children)
            and all(node.escape[n] != node.escape[name] for n in node.parts if n != name)
        ):  # the held part leaves alone (no node of its own): its parts' plan goes on
            children.append(walk(PlanNode((name,), (node.path[-1],))))
        return PlanNode(parts, path, escape, tuple(children))

    out = walk(tree)
    return out if done[0] else None


def _spread(values: Mapping[str, Vector], name: str, frame: Sequence[str]) -> dict[str, Vector]:
    out: dict[str, Vector] = {}
    for n, v in values.items():
        if n == name:
            out.update(dict.fromkeys(frame, tuple(v)))
        else:
            out[n] = tuple(v)
    return out
