"""Decoupling (paper §5.3): split an assembly at an articulation part of its reduced D-node graph.

The reduced start D-node (§4.3.5) keeps a constraint only for the pairs of parts that need one;
read as a graph on the parts (the paper's Fig. 10b, 11b), a part whose removal disconnects it
separates the others into groups that cannot interact while it stays: the desk's container
between its left and right cabinets. Each group with the shared part is then a smaller problem;
their plans, run one after the other with the shared part fixed, make a plan of the whole. That
combined plan is only as good as the assumption that the groups do not meet on the way (the
reduced D-node says nothing about configurations outside its cell), so the caller verifies it
and falls back to the coupled search when it fails.

* :func:`decoupling_split` finds the split: the articulation points of the graph (a walk
  without each part in turn, O(k^2) like the paper's DFS from every part), preferring the
  base, then the most balanced.
* :func:`merge_plans` chains the sub-plans: every node of the first keeps the other groups'
  parts still (moving with the shared part's group); where the first plan leaves the shared
  part, the next sub-plan continues.

The split only decides whether decoupling pays; soundness does not depend on it. A combined
plan is verified, and when every group is proved interlocked on its own, so is the whole: a
separating motion of the whole moves some part away from the shared part, and restricted to that
part's group it is a collision-free separating motion of the group (fewer parts, fewer
obstacles).

Examples
--------
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> frame = [[0, 0, 0, 5, 1, 1], [0, 0, 1, 1, 1, 3], [2, 0, 1, 3, 1, 3], [4, 0, 1, 5, 1, 3]]
>>> parts = [spatial_part("frame", boxes=frame),  # a floor with three walls: two slots
...          spatial_part("left", boxes=[[1, 0, 1, 2, 1, 2]]),
...          spatial_part("right", boxes=[[3, 0, 1, 4, 1, 2]])]
>>> asm = make_assembly("slots", 3, parts)
>>> decoupling_split(asm, compile_translational(asm))
('frame', (('frame', 'left'), ('frame', 'right')))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.planners.components import components
from assemblyplan.planners.moves import contact_pairs
from assemblyplan.plans import PlanNode, Vector
from assemblyplan.problem import Assembly

__all__ = ["decoupling_split", "interaction_graph", "merge_plans", "touching_pairs", "tree_stuck"]


def interaction_graph(
    system: TranslationalSystem, engine: str = "dnodes", budget: Budget | None = None
) -> dict[str, set[str]] | None:
    """The reduced start D-node as a graph: part name to the parts it has a constraint with.

    The paper's reduced D-node keeps a pair whenever the cell's projection meets the pair's
    (closed) obstacle, so pairs in contact stay: its Fig. 11b joins the drawers of one cabinet,
    which touch but do not need a constraint at the start. Ours keeps only the pairs whose
    obstacle interiors the cell reaches into (:func:`reduced_start_pairs`), so the graph adds
    the pairs in contact at the start (:func:`touching_pairs`). With ``engine="moves"``
    (orthogonal assemblies, the group-move search) it is the graph of face contacts alone,
    which costs no cell computation. ``None`` when an LP of the reduction was undecided or
    the ``budget`` gave out.
    """
    budget = Budget() if budget is None else budget
    if engine == "moves":
        pairs: list[tuple[int, int]] | None = contact_pairs(system)
    else:
        from assemblyplan.planners.translational import reduced_start_pairs  # LPs: when needed

        pairs = _floorgraph_start(system, budget) if system.boxes is not None else None
        if pairs is None:
            pairs = reduced_start_pairs(system, budget=budget)
        if pairs is not None:
            pairs = sorted(set(pairs) | set(touching_pairs(system, budget)))
    if pairs is None:
        return None
    graph: dict[str, set[str]] = {n: set() for n in system.names}
    for i, j in pairs:
        a, b = system.names[i], system.names[j]
        graph[a].add(b)
        graph[b].add(a)
    return graph


def _floorgraph_start(system: TranslationalSystem, budget: Budget) -> list[tuple[int, int]] | None:
    """The pairs of the floorgraph search's reduced start D-node (orthogonal assemblies; its
    pair cells are computed once and kept for the search that follows)."""
    from assemblyplan.planners.floorgraph import search_pairs

    r = search_pairs(system, budget=budget.child(cells=0))
    names = r.stats.get("start_pairs")
    if names is None or r.stats.get("undecided"):
        return None
    index = {n: i for i, n in enumerate(system.names)}
    return sorted((index[a], index[b]) for a, b in names)


def touching_pairs(
    system: TranslationalSystem, budget: Budget | None = None
) -> list[tuple[int, int]]:
    """The pairs of parts in contact at the start: the start lies on one of their obstacles
    (within ``tol.feasibility``; box obstacles all at once, others one by one with the
    ``budget`` checked).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> from assemblyplan.constraints.translational import compile_translational
    >>> row = [spatial_part(n, boxes=[[2 * i, 0, 0, 2 * i + 1, 1, 1]]) for i, n in enumerate("AB")]
    >>> touching_pairs(compile_translational(make_assembly("apart", 3, row)))
    []
    >>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("AB")]
    >>> touching_pairs(compile_translational(make_assembly("touching", 3, row)))
    [(0, 1)]
    """
    feas = system.tol.feasibility
    if system.boxes is not None and len(system.obstacles):
        D = system.dimension
        P = np.zeros((len(system.names), D))
        P[system.base] = system.fixed
        for part, c in system.columns.items():
            P[part] = system.start[c : c + D]
        ii, jj = system.obstacles.pairs()
        y = P[ii] - P[jj]  # p_i - p_j against the obstacle B (+) (-A) of each pair
        lo, hi = system.boxes
        on = ((y >= lo - feas) & (y <= hi + feas)).all(axis=1)
        return sorted({(int(i), int(j)) for i, j in zip(ii[on], jj[on], strict=True)})
    out = set()
    local = system.local
    if local is not None:  # paper §5.4: one touching pair of pieces per pair of parts is enough
        lo, hi = system.start - feas, system.start + feas
        boxes = local.pair_boxes(lo, hi)
        for n, key in enumerate(local.candidates(lo, hi)):
            if budget is not None and n % 256 == 0:
                budget.check()
            if key[:2] in out or local.separated(key, *boxes[key[:2]], -feas):
                continue  # known already, or apart by more than feas along an axis
            ob = system.obstacles[local.obstacle(key)]
            if len(ob.rhs) and float((ob.rows @ system.start - ob.rhs).max()) <= feas:
                out.add((ob.i, ob.j))
        return sorted(out)
    for n, ob in enumerate(system.obstacles):
        if budget is not None and n % 256 == 0:
            budget.check()
        if len(ob.rhs) and float((ob.rows @ system.start - ob.rhs).max()) <= feas:
            out.add((ob.i, ob.j))
    return sorted(out)


def decoupling_split(
    assembly: Assembly,
    system: TranslationalSystem,
    engine: str = "dnodes",
    budget: Budget | None = None,
) -> tuple[str, tuple[tuple[str, ...], ...]] | None:
    """``(shared part, groups)``: the groups (each with the shared part, in input order) that
    a part splits the :func:`interaction_graph` into, or ``None`` when no part does."""
    if len(assembly.parts) < 3:
        return None
    graph = interaction_graph(system, engine, budget)
    if graph is None:
        return None
    names = assembly.names
    if len(components(names, graph)) > 1:
        return None  # a part with no constraint is free: the search finds it at once
    order = {n: i for i, n in enumerate(names)}
    best: tuple[tuple[int, int, int], str, list[list[str]]] | None = None
    for a in names:  # the articulation parts: those whose removal disconnects the graph
        comps = components(names, graph, removed={a})
        if len(comps) < 2:
            continue
        score = (0 if a == assembly.base else 1, max(len(c) for c in comps), order[a])
        if best is None or score < best[0]:
            best = (score, a, comps)
    if best is None:
        return None
    assert best is not None
    _, shared, comps = best
    groups = [tuple(n for n in names if n in set(c) or n == shared) for c in comps]
    groups.sort(key=lambda g: min(order[n] for n in g if n != shared))
    return shared, tuple(groups)


def merge_plans(trees: Sequence[PlanNode], shared: str, order: Sequence[str] = ()) -> PlanNode:
    """One plan tree from sub-plans that share the part ``shared`` (fixed in each of them).

    The parts of the later sub-plans stay where they start until the earlier ones are done.
    ``order``: the assembly's part names, to list each node's parts in that order.

    Examples
    --------
    >>> one = PlanNode(("C", "L"), ({"C": (0.0,), "L": (0.0,)},), {"C": (0.0,), "L": (1.0,)})
    >>> two = PlanNode(("C", "R"), ({"C": (0.0,), "R": (0.0,)},), {"C": (0.0,), "R": (-1.0,)})
    >>> both = merge_plans([one, two], "C")
    >>> both.groups(), both.children[0].groups()
    ([['C', 'R'], ['L']], [['C'], ['R']])
    """
    if not trees:
        raise ValueError("merge_plans needs at least one plan")
    rank = {n: i for i, n in enumerate(order)}
    return _sorted(_merge(trees[0], list(trees[1:]), {}, shared), rank)


def _sorted(node: PlanNode, rank: Mapping[str, int]) -> PlanNode:
    parts = tuple(sorted(node.parts, key=lambda n: rank.get(n, len(rank))))
    children = tuple(_sorted(c, rank) for c in node.children)
    return PlanNode(parts, node.path, node.escape, children)


def _merge(
    node: PlanNode, pending: list[PlanNode], carried: Mapping[str, Vector], shared: str
) -> PlanNode:
    static: dict[str, Vector] = dict(carried)
    for t in pending:
        for name in t.parts:
            if name != shared:
                static[name] = tuple(t.path[0][name])
    parts = node.parts + tuple(n for n in static if n not in node.parts)
    if node.escape is None:  # this group is stuck: the next sub-plan goes on, carrying it
        if pending:
            kept = {**carried, **{n: tuple(node.path[-1][n]) for n in node.parts if n != shared}}
            return _merge(pending[0], pending[1:], kept, shared)
        path = tuple({**w, **static} for w in node.path)
        return PlanNode(parts, path, None, ())
    path = tuple({**w, **static} for w in node.path)
    v = tuple(node.escape[shared])
    escape = {**node.escape, **dict.fromkeys(static, v)}
    children = []
    continued = False
    for child in node.children:
        if shared in child.parts:
            children.append(_merge(child, pending, carried, shared))
            continued = True
        else:
            children.append(child)
    if not continued and pending:
        group = [n for n in node.parts if n != shared and tuple(node.escape[n]) == v]
        kept = {**carried, **{n: tuple(node.path[-1][n]) for n in group}}
        children.append(_merge(pending[0], pending[1:], kept, shared))
    return PlanNode(parts, path, escape, tuple(children))


def tree_stuck(node: PlanNode, allowed: Sequence[Sequence[str]]) -> list[tuple[str, ...]]:
    """Groups a plan tree leaves together: stuck nodes, and escape groups of several parts
    without a child that no allowed group covers."""
    if node.escape is None:
        if any(set(node.parts) <= set(a) for a in allowed):
            return []
        return [tuple(node.parts)]
    out: list[tuple[str, ...]] = []
    covered = [set(c.parts) for c in node.children]
    for group in node.groups():
        if len(group) < 2 or any(set(group) <= set(a) for a in allowed):
            continue
        if set(group) not in covered:
            out.append(tuple(group))
    for child in node.children:
        out.extend(tree_stuck(child, allowed))
    return out
