"""What a complete disassembly (paper §5.3) found: the plan tree, the groups left stuck, and
why (:class:`Disassembly`), and how the findings of a separation's groups join.

Examples
--------
>>> from assemblyplan.planners.disassembly import Disassembly, joined
>>> from assemblyplan.planners.search_result import SearchResult
>>> from assemblyplan.plans import PlanNode
>>> o = (0.0, 0.0)
>>> stuck = Disassembly(PlanNode(("A", "B"), ({"A": o, "B": o},)), [("A", "B")],
...                     SearchResult("interlocked"))
>>> top = joined(PlanNode(("A", "B", "C"), ({"A": o, "B": o, "C": o},)), [stuck],
...              SearchResult("disassemblable"))
>>> top.stuck, top.proved
([('A', 'B')], [('A', 'B')])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from assemblyplan.planners.search_result import SearchResult
from assemblyplan.plans import PlanNode

__all__ = ["Disassembly", "joined", "rank"]


@dataclass
class Disassembly:
    """A plan tree with what it cost and what it proved."""

    node: PlanNode
    stuck: list[tuple[str, ...]]
    root: SearchResult
    stats: dict[str, Any] = field(default_factory=dict)
    undecided: list[tuple[str, ...]] = field(default_factory=list)
    """Stuck subassemblies whose search gave out (not proved interlocked)."""
    reason: str | None = None
    """Why the first undecided search gave out."""
    certificates: list[dict[str, Any]] = field(default_factory=list)
    """The certificates of the groups proved interlocked, where their search gives one."""
    uncertified: list[tuple[str, ...]] = field(default_factory=list)
    """Groups proved interlocked by a search that gives no certificate."""

    @property
    def proved(self) -> list[tuple[str, ...]]:
        """The stuck groups proved interlocked."""
        return [s for s in self.stuck if s not in set(self.undecided)]


def rank(d: Disassembly) -> tuple[int, int]:
    """How much a disassembly left: its stuck groups, then its undecided ones (fewer is better)."""
    return (len(d.stuck), len(d.undecided))


def joined(node: PlanNode, subs: list[Disassembly], root: SearchResult) -> Disassembly:
    """One separation's node with what its groups' disassemblies found."""
    out = Disassembly(node, [], root)
    for sub in subs:
        out.stuck.extend(sub.stuck)
        out.undecided.extend(sub.undecided)
        out.certificates.extend(sub.certificates)
        out.uncertified.extend(sub.uncertified)
        out.reason = out.reason or sub.reason
    return out
