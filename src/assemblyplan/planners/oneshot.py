"""The ``mhanded`` planner of the registry: one-shot motions, taken apart recursively (§4.2).

The one-shot planner (:mod:`assemblyplan.planners.mhanded`) answers with one simultaneous
translation, each part with its own velocity, that separates the assembly; each group of more
than one part that this motion leaves together is then planned again the same way, so the
tree takes the assembly apart as far as one-shot motions can. Groups that no one-shot motion
separates are listed as stuck: a one-shot planner proves only that no *one-shot* motion
separates them (a sequence of moves might), so the verdict is ``disassemblable`` when every
group came apart, ``interlocked`` when the whole assembly has no one-shot motion, and
``partial`` otherwise (in the one-shot sense; the plan's ``method`` says so). Every subtree
draws on the one budget.

The claims of ``interlocked`` and ``partial`` are certified: every group proved stuck brings
the search tree of its proof (:mod:`assemblyplan.planners.mhanded`, kind ``"bounded_cells"``),
and the outcome's certificate is ``{"kind": "bounded_cells", "groups": [one per proved stuck
group]}``, re-checked by :mod:`assemblyplan.checker.mhanded_certificate`. When a proof has no
certificate (its tree is too large), the outcome has none.

Examples
--------
>>> from assemblyplan.budget import Budget, Exhausted
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.planners.base import Problem
>>> from assemblyplan.planners.oneshot import MHandedOptions, solve_mhanded
>>> sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]
>>> asm = make_assembly("row", 2, [planar_part(n, sq(i)) for i, n in enumerate("ABC")])
>>> out = solve_mhanded(Problem(asm), MHandedOptions(), Budget())
>>> out.verdict.value, out.details["hands"], out.details["groups"]
('disassemblable', 1, [['A', 'B'], ['C']])
>>> [child.parts for child in out.tree.children]  # A and B are then taken apart in turn
[('A', 'B')]

A ring around a peg: no one-shot motion, and the convex cell's Stiemke multipliers prove it.

>>> ring = planar_part("ring", [[0, 0], [3, 0], [3, 3], [0, 3]], [[[1, 1], [2, 1], [2, 2], [1, 2]]])
>>> peg = planar_part("peg", [[1, 1], [2, 1], [2, 2], [1, 2]])
>>> out = solve_mhanded(Problem(make_assembly("ring", 2, [ring, peg])), MHandedOptions(), Budget())
>>> out.verdict.value, out.certificate["kind"], [g["parts"] for g in out.certificate["groups"]]
('interlocked', 'bounded_cells', [['ring', 'peg']])
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.planners.base import Outcome, Problem
from assemblyplan.plans import PlanNode, Stats, Verdict

__all__ = ["MHandedOptions", "solve_mhanded"]

SEARCHES = ("backtrack", "dnf")
UNBOUNDED_TESTS = ("new", "simple")


@dataclass(frozen=True)
class MHandedOptions:
    """Options of the ``mhanded`` planner.

    Attributes
    ----------
    heuristic : bool
        The paper's projection heuristic (§4.2.1): drop disjunctions implied by the convex
        cell.
    search : {"backtrack", "dnf"}
        Explore the normal form by pruned backtracking, or cell by cell as the paper does.
    min_hands : bool
        Also find the fewest hands of a one-shot motion of the whole assembly (proved, or an
        upper bound when the budget gives out).
    unbounded_test : {"new", "simple"}
        Paper §3.3 or §3.2.
    """

    heuristic: bool = True
    search: str = "backtrack"
    min_hands: bool = False
    unbounded_test: str = "new"

    def __post_init__(self) -> None:
        if self.search not in SEARCHES:
            raise ValueError(f"search must be one of {', '.join(SEARCHES)}; got {self.search!r}")
        if self.unbounded_test not in UNBOUNDED_TESTS:
            raise ValueError(
                f"unbounded_test must be one of {', '.join(UNBOUNDED_TESTS)}; "
                f"got {self.unbounded_test!r}"
            )


@dataclass
class _Run:
    """What the recursion collects."""

    stats: Stats = field(default_factory=Stats)
    stuck: list[tuple[str, ...]] = field(default_factory=list)
    undecided: list[tuple[str, ...]] = field(default_factory=list)
    reason: str | None = None
    top: Any = None
    certificates: dict[tuple[str, ...], Mapping[str, Any]] = field(default_factory=dict)
    """The certificate of every group proved stuck that has one."""


def _tree(problem: Problem, options: MHandedOptions, budget: Budget, run: _Run) -> PlanNode:
    from assemblyplan.planners.mhanded import plan_mhanded, to_node

    t = time.perf_counter()
    system = problem.mhanded(budget)
    compile_seconds = time.perf_counter() - t
    result = plan_mhanded(
        system,
        budget=budget,
        heuristic=options.heuristic,
        search=options.search,
        min_hands=options.min_hands,
        unbounded_test=options.unbounded_test,
    )
    s = result.stats
    seconds = {k: float(v) for k, v in s.get("seconds", {}).items() if k != "total"}
    run.stats = run.stats + Stats(
        cells=int(s.get("cells_tested", 0)),
        unboundedness_tests=int(s.get("unboundedness_tests", 0)),
        lp_calls=int(s.get("lp_calls", 0)),
        heuristic_settled=int(s.get("heuristic_settled", 0)),
        searches=1,
        seconds={"compile": compile_seconds, **seconds},
    )
    if run.top is None:
        run.top = result
    node = to_node(system, result)
    if result.verdict != "disassemblable":
        run.stuck.append(node.parts)
        if result.verdict == "interlocked" and result.certificate is not None:
            run.certificates[node.parts] = result.certificate
        if result.verdict == "unknown":
            run.undecided.append(node.parts)
            run.reason = run.reason or result.reason
        return node
    children = []
    sub_options = replace(options, min_hands=False)
    for group in result.groups:
        if len(group) > 1 and not any(set(group) <= set(a) for a in problem.assembly.groups):
            try:
                children.append(_tree(problem.sub(group), sub_options, budget, run))
            except Exhausted as exc:  # while compiling the group: it stays undecided
                run.stuck.append(tuple(group))
                run.undecided.append(tuple(group))
                run.reason = run.reason or exc.reason.value
    return replace(node, children=tuple(children))


def solve_mhanded(problem: Problem, options: MHandedOptions, budget: Budget) -> Outcome:
    """Plan one-shot motions, recursively (see the module docstring)."""
    assembly = problem.assembly
    run = _Run()
    try:
        tree = _tree(problem, options, budget, run)
    except Exhausted as exc:  # while compiling the assembly
        stopped = {"decided_by": "stopped while compiling"}
        return Outcome(Verdict.UNKNOWN, None, reason=exc.reason.value, details=stopped)
    root = run.top
    details: dict[str, Any] = {
        "hands": root.hands,
        "decided_by": root.stats.get("decided_by"),
        "first_separation": {
            k: v for k, v in root.stats.items() if k not in ("seconds", "decided_by")
        },
    }
    if options.min_hands and root.verdict == "disassemblable":
        details["min_hands"] = root.min_hands
        details["min_hands_proved"] = root.min_hands_proved
    details["velocities"] = (
        None
        if root.velocities is None
        else {
            n: [float(x) for x in v] for n, v in zip(assembly.names, root.velocities, strict=True)
        }
    )
    details["groups"] = root.groups
    stuck, undecided = tuple(run.stuck), tuple(run.undecided)
    proved = [s for s in stuck if s not in set(undecided)]
    if root.verdict == "unknown":
        verdict, reason = Verdict.UNKNOWN, root.reason
    elif root.verdict == "interlocked":
        verdict, reason = Verdict.INTERLOCKED, None
    elif proved:
        verdict, reason = Verdict.PARTIAL, None
    elif undecided:
        verdict, reason = Verdict.UNKNOWN, run.reason
    else:
        verdict, reason = Verdict.DISASSEMBLABLE, None
    shown = tree if root.verdict != "unknown" else None
    certificate = None
    if verdict in (Verdict.INTERLOCKED, Verdict.PARTIAL):
        entries = [run.certificates.get(s) for s in proved]
        if entries and all(e is not None for e in entries):
            from assemblyplan.planners.mhanded import CERTIFICATE_KIND

            certificate = {"kind": CERTIFICATE_KIND, "groups": entries}
    return Outcome(verdict, shown, stuck, undecided, run.stats, reason, certificate, details)
