"""Split strategies of the translational planners: decoupling, peeling, and the fallback.

The paper's decoupling (§5.3, :mod:`assemblyplan.planners.decouple`) splits an assembly at a
part that separates its interaction graph; peeling (:mod:`assemblyplan.planners.peel`, beyond
the paper) holds the base and up to two parts still and takes the groups off them one by one.
Both are heuristics: the combined plan is accepted only when the problem's check (the
independent verifier) passes, and otherwise, or when a sub-problem is undecided, the parts are
planned together by the complete disassembly (:mod:`assemblyplan.planners.complete`). All the
searches of a split and of its fallback draw on the one budget they are given.

Soundness of the negative answers of a decoupling: every group planned with the shared part
is a subassembly at its start placement, so a group proved interlocked (or only partly taken
apart) on its own stays so among the others, and the whole cannot come apart completely
(verdict ``partial``, or ``interlocked`` when no group separates anything). A group planned
among parts held still proves nothing (the held parts could move in the real assembly), so a
peeling never answers no: it falls back.

Examples
--------
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.planners.base import Problem
>>> from assemblyplan.planners.split import plan_split
>>> frame = [[0, 0, 0, 5, 1, 1], [0, 0, 1, 1, 1, 3], [2, 0, 1, 3, 1, 3], [4, 0, 1, 5, 1, 3]]
>>> parts = [spatial_part("frame", boxes=frame),
...          spatial_part("left", boxes=[[1, 0, 1, 2, 1, 2]]),
...          spatial_part("right", boxes=[[3, 0, 1, 4, 1, 2]])]
>>> ok = lambda asm, plan: True  # the front door passes the verifier here
>>> out = plan_split(Problem(make_assembly("slots", 3, parts), check=ok))
>>> out.verdict.value, out.details["decoupled"]["shared"]
('disassemblable', 'frame')
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from assemblyplan.budget import Budget, Exhausted, Reason
from assemblyplan.planners.base import Outcome, Problem
from assemblyplan.plans import PlanNode, Stats, Verdict

__all__ = ["SplitOptions", "plan_split"]


@dataclass(frozen=True)
class SplitOptions:
    """What the translational planners share: the engine and the D-node search's settings.

    Attributes
    ----------
    engine : {"auto", "dnodes", "moves", "facets"}
        The search of every (sub)assembly (see :func:`assemblyplan.planners.complete.disassemble`).
    order, reduction, unbounded_test, cells
        The D-node search's settings.
    decoupling : bool
        Split at a part that separates the interaction graph (paper §5.3).
    peeling : bool
        With ``decoupling``: peel groups off the base and up to two parts held still.
    """

    engine: str = "auto"
    order: str = "breadth"
    reduction: bool = True
    unbounded_test: str = "new"
    cells: str = "auto"
    decoupling: bool = True
    peeling: bool = True

    def search_options(self) -> dict[str, Any]:
        """The keyword arguments of :func:`~assemblyplan.planners.complete.disassemble`."""
        return {
            "engine": self.engine,
            "order": self.order,
            "reduction": self.reduction,
            "unbounded_test": self.unbounded_test,
            "cells": self.cells,
        }


def plan_split(
    problem: Problem,
    options: SplitOptions = SplitOptions(),
    budget: Budget | None = None,
    outermost: bool = True,
) -> Outcome:
    """Plan a complete disassembly: decoupled, peeled or coupled (see the module docstring).

    ``outermost``: a peeled plan is checked here (inside a decoupling or a peeling, the plan
    that contains it is).
    """
    budget = Budget() if budget is None else budget
    if options.decoupling:
        try:
            decoupled = _decoupled(problem, options, budget)
            if decoupled is not None:
                return decoupled
            if options.peeling:
                peeled = _peeled(problem, options, budget, outermost)
                if peeled is not None:
                    return peeled
        except Exhausted:
            pass  # spent while looking for a split: the coupled search says so, with its reason
    return coupled(problem, options, budget)


def _graph_kind(problem: Problem, options: SplitOptions, budget: Budget) -> str:
    """The graph a split reads: face contacts for the move search, the reduced start D-node
    otherwise."""
    from assemblyplan.planners.moves import is_orthogonal

    engine = options.engine
    if engine == "auto":
        engine = "moves" if is_orthogonal(problem.translational(budget)) else "dnodes"
    return "moves" if engine == "moves" else "dnodes"


def _peeled(
    problem: Problem, options: SplitOptions, budget: Budget, check: bool = True
) -> Outcome | None:
    """Plan the groups that the base and a few parts held still separate, one by one, then
    those parts; ``None`` when there is no such split, a group does not come apart completely,
    or (``check``) the chained plan fails the check. Every group is planned among all the
    parts that stay, so the chain is collision-free by construction; the check is the safety
    net."""
    from assemblyplan.planners.decouple import interaction_graph, merge_plans, tree_stuck
    from assemblyplan.planners.peel import expand_frame, frame_name, separator_split

    t0 = time.perf_counter()
    assembly = problem.assembly
    system = problem.translational(budget)
    graph = interaction_graph(system, _graph_kind(problem, options, budget), budget)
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
    inner = replace(options, peeling=True)
    subs = []
    for t, group in enumerate(peeled):
        later = {n for g in peeled[t + 1 :] for n in g}
        held = [n for n in assembly.names if n in later or n in stay]
        sub = plan_split(
            problem.with_assembly(assembly.held_still(held, group, name)), inner, budget, False
        )
        if sub.verdict is not Verdict.DISASSEMBLABLE or sub.tree is None or sub.stuck:
            return None  # held still, the frame proves nothing: plan everything together
        subs.append(sub)
    rest = plan_split(problem.sub(stay), inner, budget, False)
    if rest.verdict is not Verdict.DISASSEMBLABLE or rest.tree is None or rest.stuck:
        return None
    merged = merge_plans([p.tree for p in subs if p.tree is not None], name, assembly.names)
    try:
        tree = expand_frame(merged, name, stay, rest.tree, problem.tol)
    except ValueError:
        return None
    if tree is None or tree_stuck(tree, assembly.groups):
        return None
    order = {n: i for i, n in enumerate(assembly.names)}
    tree = _reordered(tree, order)
    details: dict[str, Any] = {
        "decided_by": f"{len(peeled)} groups peeled off {', '.join(frame)}: "
        + str(subs[0].details.get("decided_by")),
        "engine": subs[0].details.get("engine"),
        "peeled": {"frame": list(frame), "groups": [list(g) for g in peeled], "rest": stay},
        "first_separation": _first_summed([*subs, rest]),
        "groups": tree.groups(),
        "moves": tree.moves(),
    }
    stats = _summed([*subs, rest]).with_seconds(complete=time.perf_counter() - t0)
    candidate = Outcome(Verdict.DISASSEMBLABLE, tree, stats=stats, details=details)
    if not check:
        return candidate
    if not problem.check(assembly, candidate.plan()):
        return None  # not expected (see above): plan them together
    return replace(candidate, verified=True)


_FIRST_COUNTS = (
    "cells",
    "unboundedness_tests",
    "lp_calls",
    "graph_calls",
    "utest_seconds",
    "obstacles",
    "seconds",
)


def _first_summed(outcomes: list[Outcome]) -> dict[str, Any] | None:
    """The first searches of split problems added up (the other facts of the first one)."""
    firsts = [o.details.get("first_separation") for o in outcomes]
    found = [f for f in firsts if isinstance(f, dict)]
    if not found:
        return None
    out = dict(found[0])
    for key in _FIRST_COUNTS:
        if all(isinstance(f.get(key), int | float) for f in found):
            out[key] = sum(f[key] for f in found)
    locals_ = [f["local"] for f in found if isinstance(f.get("local"), dict)]
    if locals_:
        out["local"] = {k: sum(c.get(k, 0) for c in locals_) for k in locals_[0]}
    return out


def _summed(outcomes: list[Outcome]) -> Stats:
    """The counters of several outcomes added up."""
    total = Stats()
    for out in outcomes:
        total = total + out.stats
    return total


def _reordered(node: PlanNode, order: Mapping[str, int]) -> PlanNode:
    parts = tuple(sorted(node.parts, key=lambda n: order.get(n, len(order))))
    return PlanNode(
        parts, node.path, node.escape, tuple(_reordered(c, order) for c in node.children)
    )


def _decoupled(problem: Problem, options: SplitOptions, budget: Budget) -> Outcome | None:
    """Plan the groups of a decoupling split one by one (paper §5.3); ``None`` when there is
    no split, a group is undecided, or the combined plan fails the check."""
    from assemblyplan.planners.decouple import decoupling_split, merge_plans, tree_stuck

    t0 = time.perf_counter()
    assembly = problem.assembly
    kind = _graph_kind(problem, options, budget)
    split = decoupling_split(assembly, problem.translational(budget), kind, budget)
    if split is None:
        return None
    shared, groups = split
    subs: list[Outcome] = []
    skipped = False
    for group in groups:
        if any(set(group) <= set(allowed) for allowed in assembly.groups):
            # the file lets these parts stay together: nothing to plan, they stay at rest
            rest = PlanNode(tuple(group), (dict.fromkeys(group, (0.0,) * assembly.dimension),))
            subs.append(Outcome(Verdict.DISASSEMBLABLE, rest))
            skipped = True
            continue
        sub = plan_split(problem.sub(group, base=shared), options, budget, False)
        if sub.verdict is Verdict.UNKNOWN or sub.tree is None:
            return None  # undecided (or nothing to show): plan together
        subs.append(sub)
    tree = merge_plans([p.tree for p in subs if p.tree is not None], shared, assembly.names)
    stuck = tuple(tree_stuck(tree, assembly.groups))
    undecided = tuple(u for p in subs for u in p.undecided)
    proved = [s for s in stuck if s not in set(undecided)]
    if tree.escape is None:
        verdict = Verdict.INTERLOCKED
    elif proved:
        verdict = Verdict.PARTIAL
    elif stuck:
        return None  # a group left undecided: plan together
    else:
        verdict = Verdict.DISASSEMBLABLE
    if verdict is Verdict.INTERLOCKED and skipped:
        return None  # a group left unsearched may still come apart: no proof, plan together
    first = _first_summed(subs)
    details: dict[str, Any] = {
        "decided_by": f"decoupled at {shared!r} into {len(groups)} problems: "
        + "; ".join(str(p.details.get("decided_by")) for p in subs[:1]),
        "engine": subs[0].details.get("engine"),
        "decoupled": {"shared": shared, "groups": [list(g) for g in groups]},
        "first_separation": first,
    }
    if tree.escape is not None:
        details["groups"] = tree.groups()
        details["moves"] = tree.moves()
    certificate = _certificate(subs)
    stats = _summed(subs).with_seconds(complete=time.perf_counter() - t0)
    candidate = Outcome(
        verdict,
        tree,
        stuck,
        undecided,
        stats,
        certificate=certificate if verdict is not Verdict.DISASSEMBLABLE else None,
        details=details,
    )
    if tree.escape is not None:
        if not problem.check(assembly, candidate.plan()):
            return None  # the groups met on the way: plan them together
        candidate = replace(candidate, verified=True)
    return candidate


def _certificate(subs: list[Outcome]) -> dict[str, Any] | None:
    """The certificate groups of sub-outcomes joined, or ``None`` when some proof lacks one."""
    entries: list[Any] = []
    kinds = set()
    for sub in subs:
        proved = [s for s in sub.stuck if s not in set(sub.undecided)]
        if not proved:
            continue
        if sub.certificate is None:
            return None
        kinds.add(sub.certificate.get("kind"))
        entries.extend(sub.certificate.get("groups", []))
    if not entries or len(kinds) != 1:
        return None  # nothing to show, or evidence of two kinds (not produced today)
    return {"kind": kinds.pop(), "groups": entries}


def coupled(problem: Problem, options: SplitOptions, budget: Budget) -> Outcome:
    """All parts planned together by the complete disassembly (paper §5.3)."""
    from assemblyplan.planners.complete import disassemble

    try:
        out = disassemble(problem, budget=budget, **options.search_options())
    except Exhausted as exc:  # while compiling the assembly
        stopped = {"decided_by": "stopped while compiling", "engine": options.engine}
        return Outcome(Verdict.UNKNOWN, None, reason=exc.reason.value, details=stopped)
    root, totals = out.root, out.stats
    engine = str(totals.get("engine"))
    kind = {"floorgraph": "D-node search over floorgraph cells", "dnodes": "D-node search"}
    decided_by = (
        "group moves along the axes (orthogonal)"
        if engine == "moves"
        else kind.get(engine, "D-node search") + ("" if options.reduction else " without reduction")
    )
    first_seconds = float(root.stats.get("seconds", 0.0))
    stats = Stats(
        cells=int(totals["nodes"]),
        unboundedness_tests=int(totals["utests"]),
        lp_calls=int(totals["lp_calls"]),
        graph_calls=int(totals["graph_calls"]),
        searches=int(totals["searches"]),
        utest_seconds=float(totals["utest_seconds"]),
        seconds={"first_separation": first_seconds, "complete": float(totals["seconds"])},
    )
    first = {
        "cells": int(root.stats.get("nodes", 0)),
        "unboundedness_tests": int(root.stats.get("utests", 0)),
        "lp_calls": int(root.stats.get("lp_calls", 0)),
        "graph_calls": int(root.stats.get("graph_calls", 0)),
        "utest_seconds": float(root.stats.get("utest_seconds", 0.0)),
        "seconds": first_seconds,
        "frontier": root.stats.get("frontier", 0),
        "start_active_obstacles": root.stats.get("start_active"),
        "start_active_pairs": root.stats.get("start_pairs"),
        "obstacles": root.stats.get("obstacles"),
        "cell_kind": root.stats.get("cells"),
    }
    if root.stats.get("local") is not None:  # paper §5.4: what the local computation did
        first["local"] = dict(root.stats["local"])
    details: dict[str, Any] = {
        "decided_by": decided_by,
        "engine": engine,
        "first_separation": first,
    }
    if root.verdict == "unknown":
        why = root.reason or Reason.TIME_LIMIT.value
        return Outcome(Verdict.UNKNOWN, None, stats=stats, reason=why, details=details)
    stuck = tuple(out.stuck)
    undecided = tuple(out.undecided)
    certificate = None
    if out.proved and not out.uncertified and out.certificates:
        certificate = {"kind": "closed_moves", "groups": out.certificates}
    if root.verdict == "interlocked":
        return Outcome(
            Verdict.INTERLOCKED,
            out.node,
            stuck,
            stats=stats,
            certificate=certificate,
            details=details,
        )
    details["groups"] = out.node.groups()
    details["moves"] = out.node.moves()
    reason: str | None = None
    if out.proved:
        verdict, reason = Verdict.PARTIAL, None
    elif stuck:
        verdict = Verdict.UNKNOWN
        expired = budget.expired()
        reason = out.reason or (expired.value if expired else Reason.SEPARATIONS.value)
    else:
        verdict, reason = Verdict.DISASSEMBLABLE, None
    return Outcome(
        verdict,
        out.node,
        stuck,
        undecided,
        stats,
        reason=reason,
        certificate=certificate if verdict is Verdict.PARTIAL else None,
        details=details,
    )
