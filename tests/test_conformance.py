"""One conformance suite for every planner of the registry (as OMPL's planner tests and
networkx's ``flow_funcs``): the same problems, the same status semantics, every plan through
the independent verifier, verdicts compared between planners where both apply.

Problems: every example with an expected answer in ``examples/`` (planar and spatial, boxes,
polygons with slanted edges, interlocked, partial), plus generated rows of squares. For each
planner that applies (``moves``: orthogonal assemblies; ``mhanded``: planar ones):

* the verdict is a :class:`~assemblyplan.plans.Verdict`; ``unknown`` carries a reason and only
  it does; every plan with a tree is verified, and the verifier accepts it again from its JSON;
* the assembly is not changed (its fingerprint), and a second run gives the same verdict;
* ``interlocked`` / ``partial`` name their stuck groups, and a certificate, when given, is
  re-checked by the verifier;
* a budget of no cells gives ``unknown`` (reason ``cell_budget``) or the same verdict without
  a cell;
* the planners agree: the translational ones (group moves, D-nodes, the default) give the same
  decided verdict; a complete one-shot disassembly is a translational one, and an assembly
  interlocked under translations has no one-shot motion.
"""

from __future__ import annotations

import dataclasses
import json
from functools import cache
from pathlib import Path
from typing import Any

import pytest

from assemblyplan import planners
from assemblyplan.api import load, plan, verify
from assemblyplan.checker import fingerprint
from assemblyplan.errors import InputError
from assemblyplan.planners.moves import is_orthogonal
from assemblyplan.plans import Plan, Verdict
from assemblyplan.problem import Assembly, make_assembly, planar_part

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TIME_LIMIT = 60.0


def _examples() -> list[Path]:
    return sorted(
        p
        for p in EXAMPLES.glob("*.json")
        if not p.name.endswith(".expected.json")
        and p.with_name(p.name.removesuffix(".json") + ".expected.json").exists()
    )


def _row(n: int) -> Assembly:
    sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    return make_assembly(
        f"row-{n}", 2, [planar_part(f"P{i}", [[x + i, y] for x, y in sq]) for i in range(n)]
    )


CASES: dict[str, Any] = {p.name.removesuffix(".json"): p for p in _examples()}
CASES.update({f"row-{n}": n for n in (2, 4)})


@cache
def _assembly(name: str) -> Assembly:
    case = CASES[name]
    return _row(case) if isinstance(case, int) else load(str(case))


SLOW = {"fig8-16-parts", "scatter-20", "fig8-four-hands"}
"""m-handed examples of many slanted parts that the D-node search takes long on (over 60 s,
21 s and 7 s measured): not in this suite's D-node runs (the paper's planner for them is the
one-shot one; speed off the grid is issue 13's)."""


def _applies(method: str, asm: Assembly) -> bool:
    if method in ("translational", "dnodes") and asm.name in SLOW:
        return False
    if method == "moves":
        from assemblyplan.constraints.translational import compile_translational

        return is_orthogonal(compile_translational(asm))
    return True


@cache
def _plan(method: str, name: str) -> Plan:
    return plan(_assembly(name), method, time_limit=TIME_LIMIT)


PAIRS = [(m, n) for m in planners.names() for n in CASES]


@pytest.mark.parametrize(("method", "name"), PAIRS)
def test_status_semantics_and_every_plan_verified(method: str, name: str) -> None:
    asm = _assembly(name)
    if not _applies(method, asm):
        if method in ("mhanded", "moves"):  # does not apply: a clear error, not an answer
            with pytest.raises(InputError):
                plan(asm, method)
        return
    before = fingerprint(asm)
    p = _plan(method, name)
    assert fingerprint(asm) == before  # the input is not changed
    assert isinstance(p.verdict, Verdict)
    assert (p.verdict is Verdict.UNKNOWN) == (p.reason is not None)
    assert p.assembly is not None and p.assembly["fingerprint"] == before
    assert p.extra["method"] == method
    if len(asm.parts) > 1:  # the constraints were compiled, and that time is reported
        assert p.stats.seconds.get("compile", 0.0) > 0.0, p.stats.seconds
    if p.tree is not None:
        assert p.verified
        again = Plan.from_dict(json.loads(json.dumps(p.to_dict())))
        report = verify(asm, again)
        assert report.ok, report.failures
    if p.verdict is Verdict.DISASSEMBLABLE:
        assert p.tree is not None and p.tree.escape is not None and not p.stuck
    if p.verdict is Verdict.INTERLOCKED:
        assert p.stuck == (tuple(asm.names),)
        assert p.tree is None or p.tree.escape is None
    if p.verdict is Verdict.PARTIAL:
        undecided = {tuple(u) for u in p.extra.get("undecided", [])}
        assert p.tree is not None and p.tree.escape is not None
        assert [s for s in p.stuck if s not in undecided]  # a group proved stuck
    if p.certificate is not None:
        assert p.verdict in (Verdict.INTERLOCKED, Verdict.PARTIAL)
        assert verify(asm, p).certified is True


@pytest.mark.parametrize(("method", "name"), PAIRS)
def test_deterministic_and_honest_under_no_budget(method: str, name: str) -> None:
    asm = _assembly(name)
    if not _applies(method, asm):
        return
    p = _plan(method, name)
    assert plan(asm, method, time_limit=TIME_LIMIT).verdict is p.verdict
    cut = plan(asm, method, budget_cells=0)
    if p.verdict is Verdict.UNKNOWN:  # undecided anyway (e.g. an LP HiGHS leaves open)
        assert cut.verdict is Verdict.UNKNOWN
    elif cut.verdict is Verdict.UNKNOWN:
        assert cut.reason == "cell_budget"
    else:  # decided without testing a cell (a single part, Dawson's radial motion)
        assert cut.verdict is p.verdict and cut.stats.cells == 0


TRANSLATIONAL = ("translational", "dnodes", "moves")


@pytest.mark.parametrize("name", list(CASES))
def test_planners_agree(name: str) -> None:
    asm = _assembly(name)
    decided = {
        m: _plan(m, name).verdict
        for m in TRANSLATIONAL
        if _applies(m, asm) and _plan(m, name).verdict is not Verdict.UNKNOWN
    }
    assert len(set(decided.values())) <= 1, decided
    if not _applies("mhanded", asm) or not decided:
        return
    one_shot = _plan("mhanded", name)
    translational = next(iter(decided.values()))
    if one_shot.verdict is Verdict.DISASSEMBLABLE:
        assert translational is Verdict.DISASSEMBLABLE
    if translational is Verdict.INTERLOCKED:
        assert one_shot.verdict in (Verdict.INTERLOCKED, Verdict.UNKNOWN)


@pytest.mark.parametrize("method", planners.names())
def test_options_are_frozen_and_owned(method: str) -> None:
    opts = planners.make_options(method)
    assert dataclasses.is_dataclass(opts)
    field = dataclasses.fields(opts)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(opts, field, getattr(opts, field))
    with pytest.raises(InputError, match=f"does not apply to planner '{method}'"):
        planners.make_options(method, no_such_option=1)
    others = {o for m in planners.names() for o in planners.option_names(m)}
    for option in sorted(others - set(planners.option_names(method))):
        with pytest.raises(InputError, match=option):
            plan(_assembly("row-2"), method, **{option: True})
