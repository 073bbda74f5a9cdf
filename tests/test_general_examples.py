"""The generated non-orthogonal set ``examples/general/`` under the translational planner.

Each ``examples/general/NAME.json`` states its verdict in ``NAME.expected.json``, argued from
its construction in ``examples/general/README.md`` (slanted faces throughout, deliberately
degenerate contacts: issue 13's benchmark set). Every file must be decided, with the expected
verdict, and every plan verified; ``assemblyplan bench translational examples/general`` times
the same files.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from assemblyplan.api import load, plan

GENERAL = Path(__file__).resolve().parent.parent / "examples" / "general"

CASES = sorted(p for p in GENERAL.glob("*.json") if not p.name.endswith(".expected.json"))


def test_the_set_is_large_enough():
    assert len(CASES) >= 20


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_decided_as_constructed(path: Path):
    expected = json.loads(path.with_name(f"{path.stem}.expected.json").read_text())
    asm = load(path)
    assert len(asm.parts) == expected["parts"]
    p = plan(asm, "translational", time_limit=60)
    assert p.verdict == expected["verdict"], (p.verdict, p.reason)
    assert p.verified is True
