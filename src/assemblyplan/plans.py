"""Plans: trees of straight-line coordinated moves and separations, with a JSON round trip.

The form is that of the plan files of ``docs/formats.md``, chosen so that anyone can re-check a plan
from the assembly file alone:
a node takes apart the subassembly ``parts``; ``path`` lists waypoints (each part's offset from
its placement in the input file; consecutive waypoints joined by straight-line simultaneous
motion); from the last waypoint every part moves on forever with its ``escape`` velocity (equal
velocities form the groups that come apart); a child continues, in the same frame, for every
group of more than one part. A node whose parts cannot be separated has no escape and is listed
in ``stuck``. The m-handed plan is a tree with a one-waypoint path and one escape.

Examples
--------
>>> from assemblyplan.plans import Plan, PlanNode
>>> node = PlanNode(("A", "B"), ({"A": (0.0, 0.0), "B": (0.0, 0.0)},),
...                 {"A": (0.0, 0.0), "B": (1.0, 0.0)})
>>> plan = Plan("disassemblable", node, verified=True)
>>> Plan.from_dict(plan.to_dict()).tree.groups()
[['A'], ['B']]
>>> plan.verdict is Verdict.DISASSEMBLABLE, plan.verdict.exit_code
(True, 0)
>>> (Stats(cells=3, lp_calls=1) + Stats(cells=2)).cells
5
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields
from enum import StrEnum
from typing import TYPE_CHECKING, Any

from assemblyplan.errors import InputError

if TYPE_CHECKING:
    from assemblyplan.limits import Limits
    from assemblyplan.steps import Step

__all__ = [
    "VERDICTS",
    "Plan",
    "PlanNode",
    "Stats",
    "Verdict",
    "recursion_limit",
    "recursion_room",
    "tree_depth",
]

Vector = tuple[float, ...]


class Verdict(StrEnum):
    """What a planner proved (``docs/design.md``, "The house as it stands", "Verdicts"); each has
    its own exit code."""

    DISASSEMBLABLE = "disassemblable"
    """Taken apart completely (or as far as the file's ``groups`` allow)."""
    INTERLOCKED = "interlocked"
    """Proved: no motion separates any part."""
    PARTIAL = "partial"
    """Some groups come apart and a remaining group is proved interlocked; since removing
    parts only removes obstacles, no complete disassembly exists."""
    UNKNOWN = "unknown"
    """Undecided: a budget or the solver gave out (see the plan's ``reason``)."""

    @property
    def exit_code(self) -> int:
        """The command line's exit code: 0, 1, 5 or 3."""
        return _EXIT[self]


_EXIT = {
    Verdict.DISASSEMBLABLE: 0,
    Verdict.INTERLOCKED: 1,
    Verdict.PARTIAL: 5,
    Verdict.UNKNOWN: 3,
}
VERDICTS = tuple(v.value for v in Verdict)


@dataclass(frozen=True, repr=False)
class Stats:
    """What a planner did, with one name per counter.

    Attributes
    ----------
    cells : int
        Cells tested: D-nodes of the D-node search, cells of the m-handed normal form,
        configurations of the group-move search.
    unboundedness_tests : int
        Unboundedness tests run (paper §3).
    lp_calls : int
        Linear programs solved.
    graph_calls : int
        Cells decided by graph algorithms on difference constraints instead of LPs.
    heuristic_settled : int
        m-handed: disjunctions the projection heuristic settled (paper §4.2.1).
    searches : int
        Searches run (one per separation tried, sub-problems included).
    utest_seconds : float
        Seconds spent in unboundedness tests.
    seconds : mapping of str to float
        Seconds per phase (``load``, ``compile``, ``first_separation``, ``search``,
        ``verify``, ``total``).

    Examples
    --------
    >>> Stats(cells=12, lp_calls=40, seconds={"search": 0.25, "total": 0.5})
    Stats(cells=12, lp_calls=40, 0.5 s)
    >>> Stats()
    Stats()
    """

    cells: int = 0
    unboundedness_tests: int = 0
    lp_calls: int = 0
    graph_calls: int = 0
    heuristic_settled: int = 0
    searches: int = 0
    utest_seconds: float = 0.0
    seconds: Mapping[str, float] = field(default_factory=dict)

    def __repr__(self) -> str:
        """The counters that are not zero, and the total seconds when known."""
        shown = [
            f"{f.name}={getattr(self, f.name):g}"
            for f in fields(self)
            if f.name not in ("seconds", "utest_seconds") and getattr(self, f.name)
        ]
        total = self.seconds.get("total")
        if total is not None:
            shown.append(f"{total:.3g} s")
        return f"Stats({', '.join(shown)})"

    def __add__(self, other: Stats) -> Stats:
        """Counters added up; seconds added per phase."""
        if not isinstance(other, Stats):
            return NotImplemented
        seconds = dict(self.seconds)
        for key, sec in other.seconds.items():
            seconds[key] = seconds.get(key, 0.0) + sec
        counts = {
            f.name: getattr(self, f.name) + getattr(other, f.name)
            for f in fields(self)
            if f.name != "seconds"
        }
        return Stats(**counts, seconds=seconds)

    def with_seconds(self, **phases: float) -> Stats:
        """The same counters, with these phases' seconds set."""
        return Stats(
            **{f.name: getattr(self, f.name) for f in fields(self) if f.name != "seconds"},
            seconds={**self.seconds, **phases},
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        d = asdict(self)
        d["seconds"] = dict(self.seconds)
        return d

    @staticmethod
    def from_dict(d: Any, where: str = "stats") -> Stats:
        """Parse the counters of a plan file (unknown keys are ignored)."""
        if not isinstance(d, Mapping):
            raise InputError(f"{where} must be an object")
        kw: dict[str, Any] = {}
        for f in fields(Stats):
            if f.name not in d:
                continue
            value = d[f.name]
            if f.name == "seconds":
                if not isinstance(value, Mapping) or not all(
                    isinstance(v, int | float) and math.isfinite(v) for v in value.values()
                ):
                    raise InputError(f"{where}.seconds must map phases to seconds")
                kw["seconds"] = {str(k): float(v) for k, v in value.items()}
            elif f.name == "utest_seconds":
                if not isinstance(value, int | float) or not math.isfinite(value):
                    raise InputError(f"{where}.{f.name} must be a number")
                kw[f.name] = float(value)
            else:
                if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                    raise InputError(f"{where}.{f.name} must be a whole number")
                kw[f.name] = value
        return Stats(**kw)


@dataclass(frozen=True, repr=False)
class PlanNode:
    """One node of a plan tree (see the module docstring).

    Examples
    --------
    >>> o = (0.0, 0.0)
    >>> PlanNode(("A", "B"), ({"A": o, "B": o},), {"A": o, "B": (1.0, 0.0)})
    PlanNode(A, B; 1 waypoint, escape: A | B)
    """

    parts: tuple[str, ...]
    path: tuple[Mapping[str, Vector], ...]
    escape: Mapping[str, Vector] | None = None
    children: tuple[PlanNode, ...] = ()

    def __repr__(self) -> str:
        """The parts, the waypoints counted, the groups the escape makes, the children."""
        out = f"PlanNode({', '.join(self.parts)}; {_count(len(self.path), 'waypoint')}"
        if self.escape is None:
            out += ", no escape"
        else:
            out += ", escape: " + " | ".join(" ".join(g) for g in self.groups())
        if self.children:
            out += f", {_count(len(self.children), 'child', 'children')}"
        return out + ")"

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

    def moves(self) -> int:
        """Moves of this node's separation in BurrTools' level convention, the removing move
        counted (:func:`assemblyplan.steps.node_moves`; its children not counted).

        >>> o = (0.0, 0.0)
        >>> PlanNode(("A", "B"), ({"A": o, "B": o},), {"A": o, "B": (1.0, 0.0)}).moves()
        1
        """
        from assemblyplan.steps import node_moves

        return node_moves(self)

    def to_dict(self, *, integral: float | None = None) -> dict[str, Any]:
        """JSON-ready dict of this node and its children (built without recursion, so a tree
        of any depth converts).

        ``integral``: when given, a coordinate within it of a whole number is written as that
        whole number (a JSON integer); the caller says when that is right
        (:func:`assemblyplan.io.plan_file.plan_json`: only for an input on the integer grid).

        >>> o = (0.0, 0.0)
        >>> node = PlanNode(("A",), ({"A": (3.9999999999999996, 0.5)},), {"A": o})
        >>> node.to_dict()["path"], node.to_dict(integral=1e-9)["path"]
        ([{'A': [3.9999999999999996, 0.5]}], [{'A': [4, 0.5]}])
        """

        def vec(v: Vector) -> list[float]:
            if integral is None:
                return list(v)
            return [round(x) if abs(x - round(x)) <= integral else x for x in v]

        done: dict[int, dict[str, Any]] = {}
        for node in reversed(_preorder(self)):  # children before their parents
            d: dict[str, Any] = {
                "parts": list(node.parts),
                "path": [{k: vec(v) for k, v in w.items()} for w in node.path],
            }
            if node.escape is not None:
                d["escape"] = {k: vec(v) for k, v in node.escape.items()}
            if node.children:
                d["children"] = [done[id(c)] for c in node.children]
            done[id(node)] = d
        return done[id(self)]

    @staticmethod
    def from_dict(d: Any, where: str = "tree", *, limits: Limits | None = None) -> PlanNode:
        """Parse a node and its children, raising :class:`InputError` naming the faulty field.

        Read without recursion; a tree deeper than ``limits.max_plan_depth`` levels (the root
        is level 1) is refused, and so are vectors that are not finite or exceed
        ``limits.max_coordinate`` in absolute value (:mod:`assemblyplan.io.limits`).

        Examples
        --------
        >>> leaf = {"parts": ["A"], "path": [{"A": [0, 0]}]}
        >>> deep = leaf
        >>> for _ in range(2500):
        ...     deep = {"parts": ["A"], "path": [{"A": [0, 0]}], "children": [deep]}
        >>> PlanNode.from_dict(deep)
        Traceback (most recent call last):
        ...
        assemblyplan.errors.InputError: tree: the plan tree has more than 2000 levels; the \
limit is 2000 (max_plan_depth)
        >>> PlanNode.from_dict({"parts": ["A"], "path": [{"A": [0, -1e308]}]})
        Traceback (most recent call last):
        ...
        assemblyplan.errors.InputError: tree.path[0]['A'] has the coordinate -1e+308, too \
large: the limit is 1e+12 in absolute value (max_coordinate)
        """
        lim = _limits(limits)
        # prefix order: (node dict, its place, its level, the index of its parent)
        todo: list[tuple[Any, _Where | str, int, int]] = [(d, where, 1, -1)]
        read: list[tuple[tuple[str, ...], tuple[dict[str, Vector], ...], Any, list[int]]] = []
        while todo:
            obj, here, level, parent = todo.pop()
            if level > lim.max_plan_depth:
                raise InputError(
                    f"{where}: the plan tree has more than {lim.max_plan_depth} levels; the "
                    f"limit is {lim.max_plan_depth} (max_plan_depth)"
                )
            parts, waypoints, esc, kids = _node_fields(obj, here, lim)
            if parent >= 0:
                read[parent][3].append(len(read))
            me = len(read)
            read.append((parts, waypoints, esc, []))
            todo.extend(
                (c, _Where(here, f".children[{i}]"), level + 1, me)
                for i, c in reversed(list(enumerate(kids)))
            )
        built: list[PlanNode | None] = [None] * len(read)
        for k in range(len(read) - 1, -1, -1):  # children after their parents in ``read``
            parts, waypoints, esc, kids = read[k]
            children = tuple(built[c] for c in kids)
            built[k] = PlanNode(parts, waypoints, esc, children)  # type: ignore[arg-type]
        out = built[0]
        assert out is not None
        return out


def _limits(limits: Limits | None) -> Limits:
    if limits is not None:
        return limits
    from assemblyplan.limits import DEFAULT_LIMITS

    return DEFAULT_LIMITS


def _preorder(root: PlanNode) -> list[PlanNode]:
    """The nodes of a tree in prefix order, without recursion."""
    out = []
    stack = [root]
    while stack:
        node = stack.pop()
        out.append(node)
        stack.extend(reversed(node.children))
    return out


class _Where:
    """A field's place in a plan (``tree.children[0].children[2]``), spelled out only when a
    message needs it: a deep tree would otherwise build a long string for every node."""

    __slots__ = ("parent", "step")

    def __init__(self, parent: _Where | str, step: str) -> None:
        self.parent = parent
        self.step = step

    def __str__(self) -> str:
        steps = []
        here: _Where | str = self
        while isinstance(here, _Where):
            steps.append(here.step)
            here = here.parent
        steps.append(here)
        return "".join(reversed(steps))

    def __format__(self, spec: str) -> str:
        return format(str(self), spec)


def _node_fields(
    d: Any, where: _Where | str, limits: Limits
) -> tuple[tuple[str, ...], tuple[dict[str, Vector], ...], dict[str, Vector] | None, list[Any]]:
    """A node's parts, waypoints, escape and (unparsed) children."""
    if not isinstance(d, Mapping):
        raise InputError(f"{where} must be an object")
    parts = d.get("parts")
    if not isinstance(parts, list) or not all(isinstance(p, str) for p in parts):
        raise InputError(f"{where}.parts must be a list of part names")
    path = d.get("path")
    if not isinstance(path, list) or not path:
        raise InputError(f"{where}.path must be a non-empty list of waypoints")
    waypoints = tuple(_offsets(w, parts, where, f".path[{i}]", limits) for i, w in enumerate(path))
    escape = d.get("escape")
    esc = None if escape is None else _offsets(escape, parts, where, ".escape", limits)
    kids = d.get("children", [])
    if not isinstance(kids, list):
        raise InputError(f"{where}.children must be a list")
    return tuple(parts), waypoints, esc, kids


def _offsets(
    w: Any, parts: Sequence[str], node: _Where | str, field: str, limits: Limits
) -> dict[str, Vector]:
    if not isinstance(w, Mapping):
        raise InputError(f"{node}{field} must map part names to vectors")
    missing = [p for p in parts if p not in w]
    if missing:
        raise InputError(f"{node}{field} has no vector for {missing}")
    out = {}
    for name in parts:
        v = w[name]
        if not isinstance(v, list) or not all(isinstance(x, int | float) for x in v):
            raise InputError(f"{node}{field}[{name!r}] must be a list of numbers")
        try:
            vector = tuple(float(x) for x in v)
        except OverflowError:
            raise InputError(
                f"{node}{field}[{name!r}] has a number too large to be finite"
            ) from None
        for x in vector:
            if not math.isfinite(x):
                raise InputError(f"{node}{field}[{name!r}] has the value {x!r}; it must be finite")
            if abs(x) > limits.max_coordinate:
                raise InputError(
                    f"{node}{field}[{name!r}] has the coordinate {x:.6g}, too large: the limit "
                    f"is {limits.max_coordinate:g} in absolute value (max_coordinate)"
                )
        out[name] = vector
    return out


@dataclass(frozen=True, repr=False)
class Plan:
    """A planner's answer.

    Attributes
    ----------
    verdict : Verdict
        ``disassemblable``, ``interlocked`` (proved), ``partial`` (some groups come apart, a
        remaining one is proved interlocked) or ``unknown`` (see ``reason``). A string is
        accepted and converted.
    tree : PlanNode or None
        The plan; ``None`` when nothing could be separated and nothing is to be shown.
    verified : bool
        Whether the independent verifier accepted the plan.
    stuck : tuple of tuple of str
        Subassemblies that could not be taken apart (proved interlocked unless listed in
        ``extra["undecided"]``).
    stats : Stats
        What the planner did (a mapping of the same keys is accepted and converted).
    extra : dict
        Planner-specific keys written beside the standard ones (hands, velocities, groups, ...).
    reason : str or None
        Why the verdict is ``unknown`` (a :class:`assemblyplan.budget.Reason` value, e.g.
        ``time_limit``); ``None`` otherwise.
    certificate : mapping or None
        For ``interlocked`` and ``partial``: evidence the verifier re-checks without the
        planners (e.g. the closed set of configurations of the group-move search).
    assembly : mapping or None
        Which assembly the plan belongs to: ``name``, ``parts`` and ``fingerprint`` (a
        digest of the geometry), checked by the verifier.

    Examples
    --------
    >>> o = (0.0, 0.0)
    >>> tree = PlanNode(("A", "B"), ({"A": o, "B": o}, {"A": o, "B": (-2.0, 0.0)}),
    ...                 {"A": o, "B": (0.0, 1.0)})
    >>> Plan("disassemblable", tree, verified=True)
    Plan(disassemblable, verified, 2 parts, 1 separation, 2 moves)
    >>> Plan("unknown", None, reason="time_limit")
    Plan(unknown (time_limit), not verified)
    """

    verdict: Verdict
    tree: PlanNode | None
    verified: bool = False
    stuck: tuple[tuple[str, ...], ...] = ()
    stats: Stats = field(default_factory=Stats)
    extra: Mapping[str, Any] = field(default_factory=dict)
    reason: str | None = None
    certificate: Mapping[str, Any] | None = None
    assembly: Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.verdict, Verdict):
            if self.verdict not in VERDICTS:
                raise ValueError(f"verdict must be one of {VERDICTS}; got {self.verdict!r}")
            object.__setattr__(self, "verdict", Verdict(self.verdict))
        if not isinstance(self.stats, Stats):
            object.__setattr__(self, "stats", Stats.from_dict(self.stats))
        if (self.verdict is Verdict.UNKNOWN) != (self.reason is not None):
            raise ValueError("an unknown verdict needs a reason, and only it has one")

    def __repr__(self) -> str:
        """The verdict, whether it is verified, and the plan's size."""
        from assemblyplan.steps import node_moves, separations

        verdict = self.verdict.value
        if self.reason is not None:
            verdict += f" ({self.reason})"
        out = [verdict, "verified" if self.verified else "not verified"]
        if self.tree is not None:
            split = [node for k, _, node in separations(self.tree) if k]
            out.append(_count(len(self.tree.parts), "part"))
            out.append(_count(len(split), "separation"))
            out.append(_count(sum(node_moves(n) for n in split), "move"))
        if self.stuck:
            out.append(f"{_count(len(self.stuck), 'group')} stuck")
        return f"Plan({', '.join(out)})"

    def steps(self, base: str | None = None) -> tuple[Step, ...]:
        """Every move of the plan, numbered per separation, in one notation
        (:func:`assemblyplan.steps.plan_steps`; ``base``: the part held still wherever it is).

        >>> o = (0.0, 0.0)
        >>> tree = PlanNode(("A", "B"), ({"A": o, "B": o}, {"A": o, "B": (-2.0, 0.0)}),
        ...                 {"A": o, "B": (0.0, 1.0)})
        >>> [s.text for s in Plan("disassemblable", tree).steps()]
        ['B -x 2', 'B out +y']
        """
        from assemblyplan.steps import plan_steps

        return plan_steps(self.tree, base)

    def to_dict(self, *, integral: float | None = None) -> dict[str, Any]:
        """The plan file's JSON object (``integral``: as for :meth:`PlanNode.to_dict`)."""
        d: dict[str, Any] = {"verdict": self.verdict.value, "verified": self.verified}
        if self.reason is not None:
            d["reason"] = self.reason
        if self.assembly is not None:
            d["assembly"] = dict(self.assembly)
        d.update(self.extra)
        d["stats"] = self.stats.to_dict()
        if self.tree is not None:
            d["tree"] = self.tree.to_dict(integral=integral)
        d["stuck"] = [list(s) for s in self.stuck]
        if self.certificate is not None:
            d["certificate"] = dict(self.certificate)
        return d

    @staticmethod
    def from_dict(d: Any, where: str = "plan", *, limits: Limits | None = None) -> Plan:
        """Parse a plan file's JSON object (unknown extra keys are kept in ``extra``); the
        tree as :meth:`PlanNode.from_dict` (``limits``: depth and coordinates)."""
        if not isinstance(d, Mapping):
            raise InputError(f"{where} must be a JSON object")
        verdict = d.get("verdict")
        if verdict not in VERDICTS:
            raise InputError(f"{where}.verdict must be one of {list(VERDICTS)}; got {verdict!r}")
        tree = (
            None
            if d.get("tree") is None
            else PlanNode.from_dict(d["tree"], f"{where}.tree", limits=limits)
        )
        stuck = d.get("stuck", [])
        if not isinstance(stuck, list) or not all(
            isinstance(s, list) and all(isinstance(n, str) for n in s) for s in stuck
        ):
            raise InputError(f"{where}.stuck must be a list of lists of part names")
        reason = d.get("reason")
        if (verdict == Verdict.UNKNOWN.value) != (reason is not None) or not (
            reason is None or isinstance(reason, str)
        ):
            raise InputError(f"{where}.reason must be given (a string) exactly when unknown")
        certificate = d.get("certificate")
        if certificate is not None and not isinstance(certificate, Mapping):
            raise InputError(f"{where}.certificate must be an object")
        assembly = d.get("assembly")
        if assembly is not None and not isinstance(assembly, Mapping):
            raise InputError(f"{where}.assembly must be an object")
        known = {"verdict", "verified", "stats", "tree", "stuck", "reason", "certificate"}
        extra = {k: v for k, v in d.items() if k not in known | {"assembly"}}
        return Plan(
            Verdict(verdict),
            tree,
            bool(d.get("verified", False)),
            tuple(tuple(s) for s in stuck),
            Stats.from_dict(d.get("stats", {}), f"{where}.stats"),
            extra,
            reason,
            certificate,
            assembly,
        )


def _count(n: int, word: str, words: str | None = None) -> str:
    """``1 move``, ``2 moves``."""
    return f"{n} {word if n == 1 else (words or word + 's')}"


def tree_depth(node: PlanNode | None) -> int:
    """Levels of a plan tree (0 for ``None``), counted without recursion.

    >>> leaf = PlanNode(("A",), ({"A": (0.0,)},))
    >>> tree_depth(PlanNode(("A",), ({"A": (0.0,)},), None, (leaf, leaf))), tree_depth(None)
    (2, 0)
    """
    deepest = 0
    stack = [] if node is None else [(node, 1)]
    while stack:
        cur, level = stack.pop()
        deepest = max(deepest, level)
        kids = getattr(cur, "children", ())
        if isinstance(kids, tuple | list):
            stack.extend((c, level + 1) for c in kids)
    return deepest


@contextmanager
def recursion_limit(frames: int) -> Iterator[None]:
    """Python's recursion limit at least ``frames`` (plus a margin) inside the block, restored
    after: for walks that recurse once per level of data whose depth the limits bound
    (:mod:`assemblyplan.limits`). Python's own frames do not use the C stack, so a raised
    limit is safe for them."""
    need = frames + 1000
    old = sys.getrecursionlimit()
    if need > old:
        sys.setrecursionlimit(need)
    try:
        yield
    finally:
        sys.setrecursionlimit(old)


def recursion_room(node: PlanNode | None, frames_per_level: int = 8) -> Any:
    """:func:`recursion_limit` for a walk that recurses once per level of a plan tree (the
    verifier's, the pictures')."""
    return recursion_limit(frames_per_level * tree_depth(node))
