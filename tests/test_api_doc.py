"""``docs/api.md`` is what ``docs/make_api.py`` makes from the package now: it never drifts."""

from __future__ import annotations

import importlib.util
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def _maker():
    spec = importlib.util.spec_from_file_location("make_api", DOCS / "make_api.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_api_md_is_up_to_date():
    text = _maker().render()
    assert (DOCS / "api.md").read_text(encoding="utf-8") == text, "run docs/make_api.py"


def test_every_public_name_is_listed():
    maker = _maker()
    text = maker.render()
    for modname in maker.MODULES:
        module = importlib.import_module(modname)
        assert f"## `{modname}`" in text
        for name in module.__all__:
            assert f"**`{name}`**" in text, (modname, name)
