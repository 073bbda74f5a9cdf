"""Plans: trees of straight-line coordinated moves and separations, with a JSON round trip.

The form is DESIGN.md §4, chosen so that anyone can re-check a plan from the assembly file alone:
a node takes apart the subassembly ``parts``; ``path`` lists waypoints (each part's offset from
its placement in the input file; consecutive waypoints joined by straight-line simultaneous
motion); from the last waypoint every part moves on forever with its ``escape`` velocity (equal
velocities form the groups that come apart); a child continues, in the same frame, for every
group of more than one part. A node whose parts cannot be separated has no escape and is listed
in ``stuck``. The m-handed plan is a tree with a one-waypoint path and one escape.

Examples
--------
>>> from assemblyplan.plan import Plan, PlanNode
>>> node = PlanNode(("A", "B"), ({"A": (0.0, 0.0), "B": (0.0, 0.0)},),
...                 {"A": (0.0, 0.0), "B": (1.0, 0.0)})
>>> plan = Plan("disassemblable", node, verified=True)
>>> Plan.from_dict(plan.to_dict()).tree.groups()
[['A'], ['B']]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from assemblyplan.errors import InputError

__all__ = ["VERDICTS", "Plan", "PlanNode"]

VERDICTS = ("disassemblable", "interlocked", "unknown")
Vector = tuple[float, ...]


@dataclass(frozen=True)
class PlanNode:
    """One node of a plan tree (see the module docstring)."""

    parts: tuple[str, ...]
    path: tuple[Mapping[str, Vector], ...]
    escape: Mapping[str, Vector] | None = None
    children: tuple[PlanNode, ...] = ()

    def groups(self) -> list[list[str]]:
        """Parts of equal escape velocity, in order of first appearance (``[]`` if no escape).

        Velocities are compared exactly: planners write equal velocities for parts that move
        together.
        """
        if self.escape is None:
            return []
        out: dict[Vector, list[str]] = {}
        for name in self.parts:
            out.setdefault(tuple(self.escape[name]), []).append(name)
        return list(out.values())

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of this node and its children."""
        d: dict[str, Any] = {
            "parts": list(self.parts),
            "path": [{k: list(v) for k, v in w.items()} for w in self.path],
        }
        if self.escape is not None:
            d["escape"] = {k: list(v) for k, v in self.escape.items()}
        if self.children:
            d["children"] = [c.to_dict() for c in self.children]
        return d

    @staticmethod
    def from_dict(d: Any, where: str = "tree") -> PlanNode:
        """Parse a node, raising :class:`InputError` naming the faulty field."""
        if not isinstance(d, Mapping):
            raise InputError(f"{where} must be an object")
        parts = d.get("parts")
        if not isinstance(parts, list) or not all(isinstance(p, str) for p in parts):
            raise InputError(f"{where}.parts must be a list of part names")
        path = d.get("path")
        if not isinstance(path, list) or not path:
            raise InputError(f"{where}.path must be a non-empty list of waypoints")
        waypoints = tuple(_offsets(w, parts, f"{where}.path[{i}]") for i, w in enumerate(path))
        escape = d.get("escape")
        esc = None if escape is None else _offsets(escape, parts, f"{where}.escape")
        kids = d.get("children", [])
        if not isinstance(kids, list):
            raise InputError(f"{where}.children must be a list")
        children = tuple(
            PlanNode.from_dict(c, f"{where}.children[{i}]") for i, c in enumerate(kids)
        )
        return PlanNode(tuple(parts), waypoints, esc, children)


def _offsets(w: Any, parts: Sequence[str], where: str) -> dict[str, Vector]:
    if not isinstance(w, Mapping):
        raise InputError(f"{where} must map part names to vectors")
    missing = [p for p in parts if p not in w]
    if missing:
        raise InputError(f"{where} has no vector for {missing}")
    out = {}
    for name in parts:
        v = w[name]
        if not isinstance(v, list) or not all(isinstance(x, int | float) for x in v):
            raise InputError(f"{where}[{name!r}] must be a list of numbers")
        out[name] = tuple(float(x) for x in v)
    return out


@dataclass(frozen=True)
class Plan:
    """A planner's answer.

    Attributes
    ----------
    verdict : str
        ``"disassemblable"``, ``"interlocked"`` (proved) or ``"unknown"`` (budget ran out).
    tree : PlanNode or None
        The plan; ``None`` when nothing could be separated and nothing is to be shown.
    verified : bool
        Whether the independent verifier accepted the plan.
    stuck : tuple of tuple of str
        Subassemblies that could not be taken apart.
    stats : dict
        What the planner did (cells tested, unboundedness tests, LP calls, seconds per phase).
    extra : dict
        Planner-specific keys written beside the standard ones (hands, velocities, groups, ...).
    """

    verdict: str
    tree: PlanNode | None
    verified: bool = False
    stuck: tuple[tuple[str, ...], ...] = ()
    stats: Mapping[str, Any] = field(default_factory=dict)
    extra: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {VERDICTS}; got {self.verdict!r}")

    def to_dict(self) -> dict[str, Any]:
        """The plan file's JSON object."""
        d: dict[str, Any] = {"verdict": self.verdict, "verified": self.verified}
        d.update(self.extra)
        d["stats"] = dict(self.stats)
        if self.tree is not None:
            d["tree"] = self.tree.to_dict()
        d["stuck"] = [list(s) for s in self.stuck]
        return d

    @staticmethod
    def from_dict(d: Any, where: str = "plan") -> Plan:
        """Parse a plan file's JSON object (unknown extra keys are kept in ``extra``)."""
        if not isinstance(d, Mapping):
            raise InputError(f"{where} must be a JSON object")
        verdict = d.get("verdict")
        if verdict not in VERDICTS:
            raise InputError(f"{where}.verdict must be one of {list(VERDICTS)}; got {verdict!r}")
        tree = None if d.get("tree") is None else PlanNode.from_dict(d["tree"], f"{where}.tree")
        stuck = d.get("stuck", [])
        if not isinstance(stuck, list):
            raise InputError(f"{where}.stuck must be a list of lists of part names")
        known = {"verdict", "verified", "stats", "tree", "stuck"}
        extra = {k: v for k, v in d.items() if k not in known}
        return Plan(
            verdict,
            tree,
            bool(d.get("verified", False)),
            tuple(tuple(s) for s in stuck),
            dict(d.get("stats", {})),
            extra,
        )
