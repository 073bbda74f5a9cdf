"""Complete disassembly of orthogonal assemblies in one frame (paper §5.3, in the move model of
:mod:`assemblyplan.planners.moves`).

The recursion of :mod:`assemblyplan.planners.complete`, for an assembly whose obstacles are
boxes on a lattice: search, split off the group that escapes, and take apart each group of more
than one part where the search left it. A subassembly's obstacles are its pairs' obstacles in
the whole assembly, unchanged (offsets are measured from the input placement, so a group that
moved is a start configuration, not new geometry), so every search runs in the frame of the whole
assembly (:func:`~assemblyplan.planners.moves.search_frame`): nothing is compiled again, the
free distances and faces read off the boxes are shared, and the whole tree is one call into
the compiled search (``movekernel.Frame.disassemble``). Each subassembly is searched on the
lattice of the whole, which holds all its coordinates: the answers are those of the move model,
exactly.

What it finds means what :func:`assemblyplan.planners.complete.disassemble` says: the search
stops at the first group proved interlocked (a proof that no complete disassembly exists; the
groups not yet searched are listed as undecided) or when the budget is gone (the group being
searched and those after it undecided, with the budget's reason). The move search gives out only
with the budget, so there is never another separation to try.

Examples
--------
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> from assemblyplan.planners.move_tree import disassemble_moves
>>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABC")]
>>> out = disassemble_moves(compile_translational(make_assembly("row", 3, row)))
>>> out.node.groups(), [c.parts for c in out.node.children], out.stuck
([['A', 'B'], ['C']], [('A', 'B')], [])
>>> out.node.children[0].escape["B"]
(1.0, 0.0, 0.0)
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.planners import moves
from assemblyplan.planners.disassembly import Disassembly, joined
from assemblyplan.planners.moves import (
    BudgetTick,
    closed_moves_certificate,
    search_frame,
    start_steps,
)
from assemblyplan.planners.search_result import SearchResult
from assemblyplan.plans import PlanNode

if TYPE_CHECKING:
    from assemblyplan.planners.movekernel import Record

__all__ = ["disassemble_moves", "in_one_frame"]

FloatArray = NDArray[np.float64]
SEPARATED, INTERLOCKED, STOPPED, LEFT = 1, 0, 2, 3
"""A record's status: the kernel's search outcomes, and a group not searched."""


def in_one_frame(system: TranslationalSystem) -> bool:
    """Whether :func:`disassemble_moves` takes this orthogonal system apart: its boxes lie on a
    lattice (every subassembly's search is then exact in the frame of the whole)."""
    return search_frame(system).exact


def disassemble_moves(
    system: TranslationalSystem,
    groups: Sequence[Sequence[str]] = (),
    budget: Budget | None = None,
) -> Disassembly:
    """Take an orthogonal assembly on a lattice apart completely, as far as group moves along
    the axes allow.

    Parameters
    ----------
    system : TranslationalSystem
        Orthogonal, on a lattice (:func:`in_one_frame`); its start is where the parts are now.
    groups : sequence of sequence of str
        Parts that may stay together (the assembly's ``groups``): a group inside one of them
        is not taken apart.
    budget : Budget or None
        Bounds the whole tree (``None``: no limit).

    Returns
    -------
    Disassembly
        As :func:`assemblyplan.planners.complete.disassemble`: the plan tree, the groups left
        stuck (proved, or ``undecided`` with the ``reason``), the certificates of the proved
        ones (``closed_moves``), ``root`` the first search and ``stats`` the totals.
    """
    frame = search_frame(system, "disassemble_moves")
    lattice = frame.lattice
    if lattice is None:
        raise ValueError("disassemble_moves needs an orthogonal assembly on a lattice")
    budget = Budget() if budget is None else budget
    t0 = time.perf_counter()
    names = system.names
    index = {n: i for i, n in enumerate(names)}
    allowed = [[index[n] for n in g if n in index] for g in groups]
    stats: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles), "utests": 0}
    tick = BudgetTick(budget, stats)
    start = start_steps(system, frame)
    records = frame.kernel.disassemble(
        system.base, np.ascontiguousarray(start.ravel()), allowed, tick,
        lambda: budget.expired() is None, moves.CERTIFICATE_LIMIT,
    )  # fmt: skip
    expired = budget.expired()
    reason = tick.stopped[0].reason.value if tick.stopped else None
    searched = [r for r in records if r[3] != LEFT]
    totals: dict[str, Any] = {
        "nodes": sum(r[8] for r in searched),
        "utests": 0,
        "lp_calls": 0,
        "graph_calls": 0,
        "utest_seconds": 0.0,
        "searches": len(searched),
        "engine": "moves",
    }
    build = _Builder(system, lattice, records, start)
    first = build.result(0, reason)
    out = build.disassembly(0, reason, expired.value if expired is not None else None)
    out.root = first
    totals["seconds"] = time.perf_counter() - t0
    out.stats = totals
    return out


class _Builder:
    """The plan tree of the kernel's records (in the order searched, each naming the record it
    came from)."""

    def __init__(
        self, system: TranslationalSystem, lattice: int, records: list[Record], start: FloatArray
    ) -> None:
        self.system, self.lattice, self.records = system, lattice, records
        k, D = len(system.names), system.dimension
        self.children: list[list[int]] = [[] for _ in records]
        self.paths: list[FloatArray | None] = []
        for at, r in enumerate(records):
            if r[0] >= 0:
                self.children[r[0]].append(at)
            path = None if r[4] is None else np.frombuffer(r[4], dtype=np.float64)
            self.paths.append(None if path is None else path.reshape(-1, k, D))
        self.start = start

    def names(self, at: int) -> tuple[str, ...]:
        return tuple(self.system.names[i] for i in self.records[at][1])

    def begins(self, at: int) -> FloatArray:
        """Where the search of record ``at`` began (steps): where its parent's path ends."""
        parent = self.records[at][0]
        if parent < 0:
            return self.start
        path = self.paths[parent]
        assert path is not None
        return path[-1]

    def offsets(self, at: int, P: FloatArray) -> dict[str, tuple[float, ...]]:
        """The offsets (user units) of record ``at``'s parts at configuration ``P`` (steps)."""
        rows = (P / self.lattice).tolist()
        return {self.system.names[i]: tuple(rows[i]) for i in self.records[at][1]}

    def certificate(self, at: int) -> dict[str, Any] | None:
        r = self.records[at]
        if r[10] is None:
            return None
        k, D = len(self.system.names), self.system.dimension
        states = np.frombuffer(r[10], dtype=np.float64).reshape(-1, k, D)[:, r[1], :]
        names = self.names(at)
        return closed_moves_certificate(
            names, self.system.names[r[2]], states, self.lattice, self.system.scale
        )

    def result(self, at: int, reason: str | None) -> SearchResult:
        """The first search, as :func:`~assemblyplan.planners.moves.search_moves` reports it."""
        r = self.records[at]
        system = self.system
        stats: dict[str, Any] = {
            "nodes": r[8],
            "obstacles": len(system.obstacles),
            "utests": 0,
            "exact": True,
            "frontier": r[9],
            "lp_calls": 0,
            "seconds": r[11],
        }
        if r[3] == STOPPED:
            return SearchResult("unknown", stats=stats, reason=reason)
        if r[3] == INTERLOCKED:
            cert = self.certificate(at)
            if cert is None:
                stats["certificate"] = "too large"
            return SearchResult("interlocked", stats=stats, certificate=cert)
        stats["moves"] = r[5]
        path = self.paths[at]
        assert path is not None and r[6] is not None
        unit = search_frame(system).unit
        free = [i for i in range(len(system.names)) if i != system.base]
        points = [P[free].ravel() * unit for P in path]
        u = np.zeros((len(system.names), system.dimension))
        u[r[6], r[7] // 2] = 1.0 if r[7] % 2 == 0 else -1.0
        direction = u[free].ravel()
        return SearchResult(
            "disassemblable",
            path=points,
            direction=direction / np.linalg.norm(direction),
            stats=stats,
        )

    def disassembly(self, at: int, reason: str | None, expired: str | None) -> Disassembly:
        """What record ``at`` and the records below it found."""
        r = self.records[at]
        names = self.names(at)
        if r[3] != SEPARATED:  # stuck (proved, or stopped by the budget) where it began
            node = PlanNode(names, (self.offsets(at, self.begins(at)),))
            out = Disassembly(node, [names], SearchResult("unknown" if r[3] else "interlocked"))
            if r[3] == STOPPED:
                out.undecided, out.reason = [names], reason
            else:
                cert = self.certificate(at)
                if cert is None:
                    out.uncertified = [names]
                else:
                    out.certificates = [cert]
            return out
        path = self.paths[at]
        assert path is not None and r[6] is not None
        a, sign = r[7] // 2, 1.0 if r[7] % 2 == 0 else -1.0
        still = (0.0,) * self.system.dimension
        away = tuple(sign if c == a else 0.0 for c in range(self.system.dimension))
        moving = set(r[6])
        escape = {self.system.names[i]: away if i in moving else still for i in r[1]}
        subs = [
            self.disassembly(c, reason, expired)
            for c in self.children[at]
            if self.records[c][3] != LEFT
        ]
        left = [self.names(c) for c in self.children[at] if self.records[c][3] == LEFT]
        waypoints = tuple(self.offsets(at, P) for P in path)
        node = PlanNode(names, waypoints, escape, tuple(s.node for s in subs))
        out = joined(node, subs, SearchResult("disassemblable"))
        out.stuck.extend(left)
        out.undecided.extend(left)
        if left and out.reason is None and expired is not None:
            out.reason = expired
        return out
