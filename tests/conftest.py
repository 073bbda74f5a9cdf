"""Shared test settings: hypothesis runs derandomised (fixed seeds), so CI is reproducible; and
every plan the tests produce (``Plan.to_dict``) is checked against ``plan.schema.json``."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import HealthCheck, settings

sys.path.insert(0, os.path.dirname(__file__))

settings.register_profile(
    "assemblyplan",
    derandomize=True,
    deadline=None,
    max_examples=150,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("assemblyplan")

SCHEMA_MAX_DEPTH = 100
"""Plan trees deeper than this are not checked against the schema (the deep trees of the
limit tests: jsonschema recurses per level)."""

SCHEMA_MAX_CONFIGURATIONS = 1000
"""Certificates listing more configurations than this are not checked against the schema
(jsonschema takes seconds over the 15,000 of a fuzzed grid, inside the fuzz tests' timings)."""

_PLAN_FAULTS: list[str] = []


def _configurations(d: dict[str, Any]) -> int:
    """How many configurations the plan dict's certificate lists."""
    cert = d.get("certificate")
    groups = cert.get("groups") if isinstance(cert, dict) else None
    if not isinstance(groups, list):
        return 0
    return sum(len(g.get("configurations") or ()) for g in groups if isinstance(g, dict))


@pytest.fixture(scope="session", autouse=True)
def _plans_checked_against_schema() -> Iterator[None]:
    """Wrap ``Plan.to_dict`` for the whole run: a plan dict that does not conform to the plan
    schema is recorded, and the test that made it fails (``_plan_schema_faults``)."""
    from assemblyplan.errors import InputError
    from assemblyplan.plans import Plan, recursion_limit, tree_depth
    from assemblyplan.schemas import FRAMES_PER_LEVEL, validator

    try:
        checker = validator("plan")
    except InputError:  # jsonschema not installed: nothing to check with
        yield
        return
    from jsonschema.exceptions import best_match

    original = Plan.to_dict

    def to_dict(self: Plan, *, integral: float | None = None) -> dict[str, Any]:
        d = original(self, integral=integral)
        depth = tree_depth(self.tree)
        if depth <= SCHEMA_MAX_DEPTH and _configurations(d) <= SCHEMA_MAX_CONFIGURATIONS:
            with recursion_limit(FRAMES_PER_LEVEL * (2 * depth + 16)):
                if not checker.is_valid(d):
                    error = best_match(checker.iter_errors(d))
                    _PLAN_FAULTS.append(f"{error.json_path}: {error.message[:300]}")
        return d

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(Plan, "to_dict", to_dict)
        yield


@pytest.fixture(autouse=True)
def _plan_schema_faults(_plans_checked_against_schema: None) -> Iterator[None]:
    """Fail the test that produced a plan off the schema (at its teardown)."""
    start = len(_PLAN_FAULTS)
    yield
    faults = _PLAN_FAULTS[start:]
    del _PLAN_FAULTS[start:]
    assert not faults, "plan(s) not matching plan.schema.json:\n" + "\n".join(faults[:5])


@pytest.fixture
def figures(monkeypatch):
    """Every figure that :func:`assemblyplan.viz.animate` makes, in order (the picture tests)."""
    import importlib

    module = importlib.import_module("assemblyplan.viz.animate")  # the package names a function
    made = []
    real = module.new_figure

    def recording(*args):
        fig = real(*args)
        made.append(fig)
        return fig

    monkeypatch.setattr(module, "new_figure", recording)
    return made
