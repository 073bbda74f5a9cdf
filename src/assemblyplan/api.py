"""The Python front door: ``load``, ``plan``, ``verify`` (DESIGN.md §4).

:func:`plan` compiles an assembly's constraints, runs the chosen planner, turns the answer into
a :class:`~assemblyplan.plan.Plan` and has the independent verifier check it before it is
returned: a plan that fails verification is never returned as found
(:class:`~assemblyplan.errors.VerificationError`).

The m-handed method (paper §4.2) answers with one simultaneous one-shot motion; each group of
more than one part that this motion leaves together is then planned again the same way, so the
tree takes the assembly apart as far as one-shot motions can (parts that no one-shot motion
separates are listed in ``stuck``).

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.api import plan
>>> sq = lambda x, y: [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]
>>> asm = make_assembly("row", 2, [planar_part("A", sq(0, 0)), planar_part("B", sq(1, 0)),
...                                planar_part("C", sq(2, 0))])
>>> p = plan(asm, method="mhanded")
>>> p.verdict, p.verified, p.extra["hands"], p.extra["groups"]
('disassemblable', True, 1, [['A', 'B'], ['C']])
>>> [child.parts for child in p.tree.children]  # A and B are then taken apart in turn
[('A', 'B')]
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

from assemblyplan.errors import InputError, VerificationError
from assemblyplan.plan import Plan, PlanNode
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["METHODS", "load", "plan", "verify"]

METHODS = ("translational", "mhanded")


def load(path: str) -> Assembly:
    """Read an assembly file (``.json`` or ``.svg``); see :mod:`assemblyplan.io`."""
    from assemblyplan.io import load as _load

    return _load(path)


def verify(assembly: Assembly, plan: Plan) -> Any:
    """Check a plan with the independent verifier (:func:`assemblyplan.verify.verify`)."""
    from assemblyplan.verify import verify as _verify

    return _verify(assembly, plan)


def _mhanded_tree(
    assembly: Assembly,
    options: dict[str, Any],
    totals: dict[str, Any],
    stuck: list[tuple[str, ...]],
    top: dict[str, Any],
) -> PlanNode:
    from assemblyplan.constraints.mhanded import compile_mhanded
    from assemblyplan.planners.mhanded import plan_mhanded, to_node

    t = time.perf_counter()
    system = compile_mhanded(assembly)
    totals["seconds"]["compile"] += time.perf_counter() - t
    result = plan_mhanded(system, **options)
    for key in ("cells_tested", "heuristic_settled", "unboundedness_tests", "lp_calls"):
        totals[key] += result.stats.get(key, 0)
    for key, sec in result.stats["seconds"].items():
        totals["seconds"][key] = totals["seconds"].get(key, 0.0) + sec
    if not top:
        top.update(result=result, stats=dict(result.stats))
    node = to_node(system, result)
    if result.verdict != "disassemblable":
        if result.verdict == "unknown":
            totals["unknown"] = True
        stuck.append(node.parts)
        return node
    children = []
    sub_options = {k: v for k, v in options.items() if k != "min_hands"}
    for group in result.groups:
        if len(group) > 1:
            children.append(
                _mhanded_tree(assembly.subassembly(group), sub_options, totals, stuck, top)
            )
    return replace(node, children=tuple(children))


def _translational(
    assembly: Assembly,
    options: dict[str, Any],
    decoupling: bool,
    outermost: bool = True,
    peeling: bool = True,
) -> Plan:
    """``outermost``: a peeled plan is verified here (inside a decoupling or a peeling, the
    plan that contains it is)."""
    left = _time_left(options)
    if decoupling:
        decoupled = _decoupled(assembly, left(), peeling)
        if decoupled is not None:
            return decoupled
        if peeling:
            peeled = _peeled(assembly, left(), outermost)
            if peeled is not None:
                return peeled
    return _coupled(assembly, left())


def _split_system(assembly: Assembly, options: dict[str, Any]) -> tuple[Any, str]:
    """The compiled assembly and the graph a split reads: face contacts for the move search,
    the reduced start D-node otherwise."""
    from assemblyplan.constraints.translational import compile_translational
    from assemblyplan.planners.moves import is_orthogonal

    system = compile_translational(assembly)
    engine = options.get("engine", "auto")
    if engine == "auto":
        engine = "moves" if is_orthogonal(system) else "dnodes"
    return system, "moves" if engine == "moves" else "dnodes"


def _time_left(options: dict[str, Any]) -> Callable[[], dict[str, Any]]:
    """``options`` with the time limit cut to what is left of it since now (one budget for
    all the searches of a split problem and its fallback)."""
    limit = options.get("time_limit")
    if limit is None:
        return lambda: options
    deadline = time.perf_counter() + float(limit)
    return lambda: {**options, "time_limit": max(deadline - time.perf_counter(), 0.0)}


def _peeled(assembly: Assembly, options: dict[str, Any], check: bool = True) -> Plan | None:
    """Plan the groups that the base and a few parts held still separate, one by one, then
    those parts (:mod:`assemblyplan.planners.peel`); ``None`` when there is no such split, a
    group does not come apart completely, or (``check``) the chained plan fails verification.
    Every group is planned among all the parts that stay, so the chain is collision-free by
    construction; the verification is the safety net."""
    from assemblyplan.planners.decouple import interaction_graph, merge_plans, tree_stuck
    from assemblyplan.planners.peel import (
        expand_frame,
        frame_name,
        separator_split,
    )

    t0 = time.perf_counter()
    left = _time_left(options)
    system, kind = _split_system(assembly, options)
    graph = interaction_graph(system, kind)
    if graph is None:
        return None
    split = separator_split(assembly.names, assembly.base, graph)
    if split is None:
        return None
    frame, groups = split
    # the largest group stays with the frame; the others come off one by one, everything not
    # yet off held still (as one fixed part)
    largest = max(groups, key=len)
    peeled = [g for g in groups if g is not largest]
    stay = [n for n in assembly.names if n in set(frame) | set(largest)]
    name = frame_name(assembly, assembly.names)
    subs = []
    for t, group in enumerate(peeled):
        later = {n for g in peeled[t + 1 :] for n in g}
        held = [n for n in assembly.names if n in later or n in stay]
        sub = _translational(assembly.held_still(held, group, name), left(), True, False)
        if sub.verdict != "disassemblable" or sub.tree is None or sub.stuck:
            return None  # held still, the frame proves nothing: plan everything together
        subs.append(sub)
    rest = _translational(assembly.subassembly(stay), left(), True, False)
    if rest.tree is None or rest.verdict == "unknown" or rest.stuck:
        return None
    merged = merge_plans([p.tree for p in subs if p.tree is not None], name, assembly.names)
    try:
        tree = expand_frame(merged, name, stay, rest.tree)
    except ValueError:
        return None
    if tree is None or tree_stuck(tree, assembly.groups):
        return None
    order = {n: i for i, n in enumerate(assembly.names)}
    tree = _reordered(tree, order)
    stats: dict[str, Any] = {
        "decided_by": f"{len(peeled)} groups peeled off {', '.join(frame)}: "
        + str(subs[0].stats.get("decided_by")),
        "engine": subs[0].stats.get("engine"),
        "peeled": {"frame": list(frame), "groups": [list(g) for g in peeled], "rest": stay},
        **_summed([*subs, rest]),
        "seconds": {
            "first_separation": subs[0].stats["seconds"].get("first_separation", 0.0),
            "complete": time.perf_counter() - t0,
        },
    }
    extra: dict[str, Any] = {
        "method": "translational",
        "groups": tree.groups(),
        "moves": len(tree.path) - 1,
        "undecided": [],
    }
    candidate = Plan("disassemblable", tree, False, (), stats, extra)
    if not check:
        return candidate
    if not verify(assembly, candidate).ok:
        return None  # not expected (see above): plan them together
    return replace(candidate, verified=True)


def _summed(plans: list[Plan]) -> dict[str, Any]:
    """The search counters of several plans added up, with their ``total`` statistics."""
    totals: dict[str, Any] = {}
    for p in plans:
        for key, value in p.stats.get("total", {}).items():
            if isinstance(value, int | float) and not isinstance(value, bool):
                totals[key] = totals.get(key, 0) + value
    out: dict[str, Any] = {
        key: sum(p.stats.get(key, 0) for p in plans)
        for key in ("cells_visited", "unboundedness_tests", "lp_calls", "graph_calls")
    }
    out["utest_seconds"] = sum(p.stats.get("utest_seconds", 0.0) for p in plans)
    out["total"] = totals
    return out


def _reordered(node: PlanNode, order: Mapping[str, int]) -> PlanNode:
    parts = tuple(sorted(node.parts, key=lambda n: order.get(n, len(order))))
    return PlanNode(
        parts, node.path, node.escape, tuple(_reordered(c, order) for c in node.children)
    )


def _decoupled(assembly: Assembly, options: dict[str, Any], peeling: bool = True) -> Plan | None:
    """Plan the groups of a decoupling split one by one (paper §5.3); ``None`` when there is
    no split, a group is undecided, or the combined plan fails verification."""
    from assemblyplan.planners.decouple import decoupling_split, merge_plans, tree_stuck

    t0 = time.perf_counter()
    left = _time_left(options)
    system, kind = _split_system(assembly, options)
    split = decoupling_split(assembly, system, kind)
    if split is None:
        return None
    shared, groups = split
    subs = []
    skipped = False
    for group in groups:
        sub = replace(assembly.subassembly(group), base=shared)
        if any(set(group) <= set(allowed) for allowed in assembly.groups):
            # the file lets these parts stay together: nothing to plan, they stay at rest
            rest = PlanNode(tuple(group), (dict.fromkeys(group, (0.0,) * assembly.dimension),))
            subs.append(Plan("disassemblable", rest, stats={"seconds": {}}))
            skipped = True
            continue
        subs.append(_translational(sub, left(), True, False, peeling))
    if any(p.verdict == "unknown" or p.tree is None for p in subs):
        return None
    tree = merge_plans([p.tree for p in subs if p.tree is not None], shared, assembly.names)
    verdict = "disassemblable" if tree.escape is not None else "interlocked"
    if verdict == "interlocked" and skipped:
        return None  # a group left unsearched may still come apart: no proof, plan together
    first = sum(p.stats["seconds"].get("first_separation", 0.0) for p in subs)
    stats: dict[str, Any] = {
        "decided_by": f"decoupled at {shared!r} into {len(groups)} problems: "
        + "; ".join(str(p.stats.get("decided_by")) for p in subs[:1]),
        "engine": subs[0].stats.get("engine"),
        "decoupled": {"shared": shared, "groups": [list(g) for g in groups]},
        **_summed(subs),
        "seconds": {"first_separation": first, "complete": time.perf_counter() - t0},
    }
    extra: dict[str, Any] = {"method": "translational"}
    stuck = tuple(tree_stuck(tree, assembly.groups))
    if verdict == "disassemblable":
        extra["groups"] = tree.groups()
        extra["moves"] = len(tree.path) - 1
        extra["undecided"] = []
    candidate = Plan(verdict, tree, False, stuck, stats, extra)
    if verdict == "disassemblable":
        if not verify(assembly, candidate).ok:
            return None  # the groups met on the way: plan them together
        candidate = replace(candidate, verified=True)
    return candidate


def _coupled(assembly: Assembly, options: dict[str, Any]) -> Plan:
    from assemblyplan.planners.complete import disassemble

    out = disassemble(assembly, **options)
    reduction = options.get("reduction", True)
    root = out.root
    verdict = root.verdict
    moves = out.stats.get("engine") == "moves"
    kind = {"floorgraph": "D-node search over floorgraph cells", "dnodes": "D-node search"}
    stats: dict[str, Any] = {
        "decided_by": "group moves along the axes (orthogonal)"
        if moves
        else kind.get(str(out.stats.get("engine")), "D-node search")
        + ("" if reduction else " without reduction"),
        "engine": out.stats.get("engine"),
        "cells_visited": root.stats.get("nodes", 0),
        "unboundedness_tests": root.stats.get("utests", 0),
        "lp_calls": root.stats.get("lp_calls", 0),
        "graph_calls": root.stats.get("graph_calls", 0),
        "utest_seconds": root.stats.get("utest_seconds", 0.0),
        "cells": root.stats.get("cells"),
        "frontier": root.stats.get("frontier", 0),
        "start_active_obstacles": root.stats.get("start_active"),
        "start_active_pairs": root.stats.get("start_pairs"),
        "obstacles": root.stats.get("obstacles"),
        "total": {k: v for k, v in out.stats.items() if k != "seconds"},
        "seconds": {
            "first_separation": root.stats.get("seconds", 0.0),
            "complete": out.stats.get("seconds", 0.0),
        },
    }
    extra: dict[str, Any] = {"method": "translational"}
    if verdict == "disassemblable":
        extra["groups"] = out.node.groups()
        extra["moves"] = len(out.node.path) - 1
        # stuck parts whose search ran out of budget: "stuck" here means not taken apart,
        # not proved interlocked
        extra["undecided"] = [list(u) for u in out.undecided]
    tree = out.node if verdict != "unknown" or out.node.escape is not None else None
    stuck = tuple(out.stuck)
    if verdict == "unknown":
        stuck = ()
    return Plan(verdict, tree, False, stuck, stats, extra)


def plan(
    assembly: Assembly,
    method: str = "translational",
    *,
    heuristic: bool = True,
    search: str = "backtrack",
    reduction: bool = True,
    time_limit: float | None = None,
    budget_cells: int | None = None,
    min_hands: bool = False,
    unbounded_test: str = "new",
    progress: Any = None,
    convex_first: bool = True,
    engine: str = "auto",
    order: str = "breadth",
    cells: str = "auto",
    decoupling: bool = True,
    peeling: bool = True,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> Plan:
    """Plan the disassembly of an assembly and verify the plan.

    Parameters
    ----------
    assembly : Assembly
    method : {"translational", "mhanded"}
        The planner: sequences of coordinated straight-line moves found by the D-node search
        (§4.3, complete disassembly as in §5.3), or one-shot m-handed motions (§4.2).
    heuristic : bool
        m-handed: the paper's projection heuristic.
    search : {"backtrack", "dnf"}
        m-handed: how the disjunctive normal form is explored.
    reduction : bool
        translational: D-node reduction (§4.3.5).
    time_limit : float or None
        Seconds for the whole plan; running out gives verdict "unknown".
    budget_cells : int or None
        Most cells tested at the root; running out gives verdict "unknown".
    min_hands : bool
        m-handed: also find the fewest hands of a one-shot motion of the whole assembly.
    unbounded_test : {"new", "simple"}
    progress : callable or None
        translational: called with search statistics now and then.
    convex_first : bool
        m-handed: test the convex cell first (off: the paper's order, for comparisons).
    engine : {"auto", "dnodes", "facets", "moves"}
        translational: the D-node search (§4.3; over per-pair floorgraph cells when the
        assembly is orthogonal), the D-node search over one facet per obstacle, group moves
        along the axes (exact for orthogonal assemblies), or the moves whenever the assembly
        is orthogonal (default).
    order : {"breadth", "depth", "best"}
        translational: breadth-first D-node search (fewest cell changes), depth first
        (successors built as they are taken, the parts that moved last first) or best first.
    cells : {"auto", "lp", "graph", "mixed"}
        translational D-node search: how cells are decided (LPs, or graph algorithms on
        difference constraints for orthogonal assemblies; auto picks graph when it applies).
    decoupling : bool
        translational: split the assembly at a part that separates its reduced D-node graph
        (paper §5.3), plan the groups one by one, and verify the combined plan (falling back to
        planning them together when it fails); where no part does, peel off the groups that
        the base and up to two parts separate, each among all the parts held still
        (:mod:`assemblyplan.planners.peel`; assemblies of 8 parts or more).
    peeling : bool
        translational, with ``decoupling``: whether to peel (off: every split is the paper's;
        puzzles keep BurrTools' fewest moves per separation that way).
    tol : Tolerance

    Returns
    -------
    Plan
        ``verified`` is True for every plan returned with a motion.

    Raises
    ------
    InputError
        Unknown method or options.
    VerificationError
        The planner produced a plan the verifier rejects (an internal error, never a result).
    """
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}; got {method!r}")
    t0 = time.perf_counter()
    if method == "translational":
        options = {
            "reduction": reduction,
            "time_limit": time_limit,
            "budget_cells": budget_cells,
            "progress": progress,
            "unbounded_test": unbounded_test,
            "engine": engine,
            "order": order,
            "cells": cells,
        }
        result = _translational(assembly, options, decoupling, True, peeling)
        return _checked(assembly, result, t0)
    totals: dict[str, Any] = {
        "cells_tested": 0,
        "heuristic_settled": 0,
        "unboundedness_tests": 0,
        "lp_calls": 0,
        "seconds": {"compile": 0.0},
        "unknown": False,
    }
    stuck: list[tuple[str, ...]] = []
    top: dict[str, Any] = {}
    options = {
        "heuristic": heuristic,
        "search": search,
        "time_limit": time_limit,
        "budget_cells": budget_cells,
        "min_hands": min_hands,
        "unbounded_test": unbounded_test,
        "convex_first": convex_first,
        "tol": tol,
    }
    tree = _mhanded_tree(assembly, options, totals, stuck, top)
    root = top["result"]
    verdict = root.verdict
    stats: dict[str, Any] = {k: v for k, v in top["stats"].items() if k != "seconds"}
    stats["total"] = {k: v for k, v in totals.items() if k not in ("seconds", "unknown")}
    seconds = dict(totals["seconds"])
    extra: dict[str, Any] = {"method": method, "hands": root.hands}
    if min_hands and root.verdict == "disassemblable":
        extra["min_hands"] = root.min_hands
        extra["min_hands_proved"] = root.min_hands_proved
    if root.velocities is not None:
        extra["velocities"] = {
            n: [float(x) for x in v] for n, v in zip(assembly.names, root.velocities, strict=True)
        }
    else:
        extra["velocities"] = None
    extra["groups"] = root.groups
    stats["seconds"] = seconds
    return _checked(assembly, Plan(verdict, tree, False, tuple(stuck), stats, extra), t0)


def _checked(assembly: Assembly, result: Plan, t0: float) -> Plan:
    """Run the independent verifier on a plan with a motion; raise if it fails."""
    seconds = dict(result.stats.get("seconds", {}))
    if result.verdict == "disassemblable" and not result.verified:
        t = time.perf_counter()
        report = verify(assembly, result)
        seconds["verify"] = time.perf_counter() - t
        if not report.ok:
            raise VerificationError(
                "the planner produced a plan that fails verification: "
                + "; ".join(report.failures[:5])
            )
        result = replace(result, verified=True)
    seconds["total"] = time.perf_counter() - t0
    return replace(result, stats={**result.stats, "seconds": seconds})
