"""A plan's verdict and negative claims, and the certificates that re-check them
(``docs/formats.md``, "Plan files").

The motions of a plan prove what they show: the parts they take apart come apart. The verdicts
``interlocked`` and ``partial`` also claim something no motion can show: that some set of parts
cannot be separated at all (for ``interlocked`` the whole assembly; for ``partial`` every group
listed in ``plan.stuck`` and not in ``plan.extra["undecided"]``). This module checks that the
verdict agrees with the tree, lists each such claim (one line saying how it was treated), and
re-checks it when the plan carries a certificate, without the planners:

- ``disassemblable`` needs a tree whose root has an escape;
- ``interlocked`` needs a root without escape;
- ``partial`` needs a root with an escape and at least one proved stuck group;
- ``unknown`` makes no claim (its motions are checked, nothing else).

``plan.certificate`` is ``{"kind": ..., "groups": [...]}``; every group names its ``parts`` and
carries the evidence of its kind (a group's own ``kind``, if given, must be the certificate's).
Kind ``"closed_moves"`` (the closed set of configurations of the group-move search) is checked
by :func:`assemblyplan.checker.moves_certificate.check_closed_moves`, kind ``"bounded_cells"``
(the search tree of the m-handed one-shot planner, whose leaves are cells without a direction)
by :func:`assemblyplan.checker.mhanded_certificate.check_bounded_cells`. A claim is re-checked when
a group with exactly its parts holds; a group that does not hold, or a certificate of an
unknown kind, is a failure.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plans import Plan
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> checked = check_claims(asm, Plan("interlocked", None))
>>> checked.failures, checked.claims, checked.certified
((), ('interlocked claim for (A, B) not re-checked: the planner gives no certificate',), False)
>>> check_claims(asm, Plan("interlocked", None, certificate={"kind": "x", "groups": []})).failures
("certificate kind 'x' is not known (known: closed_moves, bounded_cells)",)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from assemblyplan.checker.clock import OutOfTime
from assemblyplan.plans import Plan, Verdict
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["ClaimCheck", "check_claims", "claimed_groups", "verdict_failures"]

Checker = Callable[[Assembly, Mapping[str, Any], Tolerance, float | None], list[str]]


def _closed_moves(
    assembly: Assembly, group: Mapping[str, Any], tol: Tolerance, deadline: float | None
) -> list[str]:
    """Kind ``"closed_moves"``: the group-move search's closed set of configurations."""
    from assemblyplan.checker.moves_certificate import check_closed_moves

    return list(check_closed_moves(assembly, group, tol, deadline=deadline))


def _bounded_cells(
    assembly: Assembly, group: Mapping[str, Any], tol: Tolerance, deadline: float | None
) -> list[str]:
    """Kind ``"bounded_cells"``: the m-handed search tree, every leaf a cell without direction."""
    from assemblyplan.checker.mhanded_certificate import check_bounded_cells

    return list(check_bounded_cells(assembly, group, tol, deadline=deadline))


CHECKERS: dict[str, Checker] = {"closed_moves": _closed_moves, "bounded_cells": _bounded_cells}
"""Certificate kinds and their checkers: ``checker(assembly, group, tol, deadline)`` returns one
failure message per fault of the group's evidence (empty when the group is proved interlocked),
or raises :class:`~assemblyplan.checker.clock.OutOfTime` once ``deadline`` has passed."""


@dataclass(frozen=True)
class ClaimCheck:
    """What :func:`check_claims` found.

    Attributes
    ----------
    failures : tuple of str
        Faults of the certificate (the verdict's own rules are :func:`verdict_failures`).
    claims : tuple of str
        One line per negative claim, saying how it was treated.
    certified : bool or None
        ``True`` when every claim was re-checked by a certificate, ``False`` when the plan
        makes such claims (verdict ``interlocked`` or ``partial``) and some are not, ``None``
        when it makes none.
    """

    failures: tuple[str, ...] = ()
    claims: tuple[str, ...] = ()
    certified: bool | None = None


def _names(entry: Any) -> tuple[str, ...] | None:
    """``entry`` as a tuple of part names, or ``None`` when it is not a list of strings."""
    if not isinstance(entry, Sequence) or isinstance(entry, str):
        return None
    names = tuple(entry)
    return names if names and all(isinstance(n, str) for n in names) else None


def _label(parts: Sequence[str]) -> str:
    return "(" + ", ".join(parts) + ")"


def claimed_groups(assembly: Assembly, plan: Plan) -> list[tuple[str, ...]]:
    """The sets of parts the plan claims cannot be separated, in order, without repeats.

    ``interlocked``: the whole assembly, then ``partial`` and ``interlocked``: every entry of
    ``plan.stuck`` (naming parts of the assembly) that ``plan.extra["undecided"]`` does not list.
    Other verdicts claim nothing.
    """
    if plan.verdict not in (Verdict.INTERLOCKED, Verdict.PARTIAL):
        return []
    raw = plan.extra.get("undecided", []) if isinstance(plan.extra, Mapping) else []
    entries = raw if isinstance(raw, Sequence) and not isinstance(raw, str) else []
    undecided = {frozenset(names) for e in entries if (names := _names(e)) is not None}
    known = set(assembly.names)
    out: dict[frozenset[str], tuple[str, ...]] = {}
    if plan.verdict is Verdict.INTERLOCKED:
        out[frozenset(assembly.names)] = assembly.names
    for entry in plan.stuck:
        names = _names(entry)
        if names is None or not set(names) <= known or frozenset(names) in undecided:
            continue
        out.setdefault(frozenset(names), names)
    return list(out.values())


def verdict_failures(plan: Plan) -> list[str]:
    """Faults of the verdict against the tree (see the module docstring)."""
    root_escape = None if plan.tree is None else getattr(plan.tree, "escape", None)
    out = []
    if plan.verdict is Verdict.DISASSEMBLABLE:
        if plan.tree is None:
            out.append("the verdict is disassemblable but the plan has no tree")
        elif root_escape is None:
            out.append("the verdict is disassemblable but the root has no escape")
    elif plan.verdict is Verdict.INTERLOCKED:
        if root_escape is not None:
            out.append("the verdict is interlocked but the root has an escape")
    elif plan.verdict is Verdict.PARTIAL:
        if plan.tree is None:
            out.append("the verdict is partial but the plan has no tree (no group comes apart)")
        elif root_escape is None:
            out.append("the verdict is partial but the root has no escape (no group comes apart)")
    return out


def _group_parts(assembly: Assembly, i: int, group: Any) -> tuple[str, ...] | str:
    """The parts of certificate group ``i``, or what is wrong with them."""
    where = f"certificate.groups[{i}]"
    if not isinstance(group, Mapping):
        return f"{where} must be an object with the group's parts"
    names = _names(group.get("parts"))
    if names is None:
        return f"{where}.parts must be a non-empty list of part names"
    unknown = [n for n in names if n not in set(assembly.names)]
    if unknown:
        return f"{where}.parts names unknown parts {unknown} (not in assembly {assembly.name!r})"
    if len(set(names)) < len(names):
        return f"{where}.parts lists a part twice"
    return names


def check_claims(
    assembly: Assembly,
    plan: Plan,
    tol: Tolerance = DEFAULT_TOLERANCE,
    deadline: float | None = None,
) -> ClaimCheck:
    """List the plan's negative claims and re-check them with its certificate.

    Parameters
    ----------
    assembly : Assembly
    plan : Plan
    tol : Tolerance
        Passed on to the certificate's checker.
    deadline : float or None
        A ``time.perf_counter`` reading: a group whose re-check has not ended by then is
        reported as not re-checked (:mod:`~assemblyplan.checker.clock`), not as failed.

    Returns
    -------
    ClaimCheck
        Faults of the certificate (a group that does not hold, an unknown kind, malformed
        groups), one line per claim, and whether every claim was re-checked.
    """
    if plan.verdict not in (Verdict.INTERLOCKED, Verdict.PARTIAL):
        return ClaimCheck()
    claims = claimed_groups(assembly, plan)
    failures: list[str] = []
    if plan.verdict is Verdict.PARTIAL and not claims:
        failures.append(
            "the verdict is partial but no stuck group is proved (plan.stuck lists none outside "
            "plan.extra['undecided'])"
        )
    holds: dict[frozenset[str], bool] = {}
    missing = "the certificate has no group of these parts"
    cert = plan.certificate
    if cert is None:
        missing = "the planner gives no certificate"
    elif not isinstance(cert, Mapping):
        failures.append("plan.certificate must be an object")
        missing = "the certificate is malformed"
    else:
        kind = cert.get("kind")
        checker = CHECKERS.get(kind) if isinstance(kind, str) else None
        groups = cert.get("groups")
        if checker is None:
            failures.append(
                f"certificate kind {kind!r} is not known (known: {', '.join(CHECKERS)})"
            )
            missing = f"certificate kind {kind!r} is not known"
        elif not isinstance(groups, Sequence) or isinstance(groups, str):
            failures.append("certificate.groups must be a list of groups")
            missing = "the certificate is malformed"
        else:
            for i, group in enumerate(groups):
                parts = _group_parts(assembly, i, group)
                if isinstance(parts, str):
                    failures.append(parts)
                    continue
                own = group.get("kind", kind)
                if own != kind:
                    failures.append(
                        f"certificate.groups[{i}] is of kind {own!r}, not the certificate's "
                        f"{kind!r}"
                    )
                    continue
                try:
                    faults = checker(assembly, {**group, "kind": kind}, tol, deadline)
                except OutOfTime:
                    missing = "the time limit ran out before its certificate was re-checked"
                    continue
                except (TypeError, ValueError, KeyError, IndexError) as exc:
                    faults = [f"is malformed ({type(exc).__name__}: {exc})"]
                failures.extend(f"certificate for {_label(parts)}: {f}" for f in faults)
                key = frozenset(parts)
                holds[key] = holds.get(key, True) and not faults
    lines = []
    for names in claims:
        key = frozenset(names)
        if key not in holds:
            lines.append(f"interlocked claim for {_label(names)} not re-checked: {missing}")
        elif holds[key]:
            lines.append(f"interlocked claim for {_label(names)} re-checked by its certificate")
        else:
            lines.append(
                f"interlocked claim for {_label(names)} not re-checked: its certificate "
                f"does not hold"
            )
    certified = bool(claims) and all(holds.get(frozenset(n), False) for n in claims)
    return ClaimCheck(tuple(failures), tuple(lines), certified)
