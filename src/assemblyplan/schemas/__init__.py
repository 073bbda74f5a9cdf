"""JSON Schemas (draft 2020-12) of the two file formats: assembly files and plan files.

``assembly.schema.json`` describes a format-1 assembly file (:mod:`assemblyplan.io.assembly_json`),
``plan.schema.json`` a plan file (:meth:`assemblyplan.plans.Plan.to_dict`,
:mod:`assemblyplan.io.plan_file`); both ship with the package and are described in
``docs/formats.md``. A schema says what JSON Schema can say (keys, types, required fields,
enumerations, array shapes); the loaders check the rest (geometry, names that must refer to
parts, limits). :func:`schema` reads one; :func:`validate` checks a decoded document against
one with the optional ``jsonschema`` package (``pip install jsonschema``).

Examples
--------
>>> from assemblyplan.schemas import schema, validate
>>> schema("assembly")["required"]
['format', 'dimension', 'parts']
>>> doc = {"format": 1, "dimension": 2,
...        "parts": [{"name": "A", "polygon": [[0, 0], [1, 0], [0, 1]]}]}
>>> validate(doc, "assembly")
>>> validate({**doc, "dimension": 4}, "assembly", source="a.json")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: a.json: $.dimension: 4 is not one of [2, 3]
>>> validate({"verdict": "maybe"}, "plan", source="p.json")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: p.json: $.verdict: 'maybe' is not one of ['disassemblable', \
'interlocked', 'partial', 'unknown']
"""

from __future__ import annotations

import json
from functools import lru_cache
from importlib import resources
from typing import Any

from assemblyplan.errors import InputError
from assemblyplan.plans import recursion_limit

__all__ = ["INSTALL_HINT", "NAMES", "schema", "validate", "validator"]

NAMES = ("assembly", "plan")
"""The schemas shipped: ``<name>.schema.json`` in this package."""

INSTALL_HINT = "validating against a schema needs jsonschema: pip install jsonschema"
"""What to install when ``jsonschema`` is missing."""

FRAMES_PER_LEVEL = 10
"""Python frames allowed per nesting level of a document while it is validated (jsonschema
recurses about four times per level; a plan tree of 2,000 levels nests 4,000 deep)."""

_MESSAGE = 200
"""The longest message of a failure, in characters (a failing value can be large)."""


def _check_name(name: str) -> None:
    if name not in NAMES:
        raise InputError(f"no schema named {name!r} (known: {', '.join(NAMES)})")


def schema(name: str) -> dict[str, Any]:
    """The JSON Schema of a file format, as plain python data (a new copy on every call).

    Parameters
    ----------
    name : str
        ``"assembly"`` or ``"plan"``.

    Returns
    -------
    dict
        The schema document (draft 2020-12).

    Raises
    ------
    InputError
        An unknown name.

    Examples
    --------
    >>> schema("plan")["properties"]["verdict"]["enum"]
    ['disassemblable', 'interlocked', 'partial', 'unknown']
    >>> schema("plans")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: no schema named 'plans' (known: assembly, plan)
    """
    _check_name(name)
    text = resources.files(__package__).joinpath(f"{name}.schema.json").read_text("utf-8")
    out: dict[str, Any] = json.loads(text)
    return out


@lru_cache(maxsize=len(NAMES))
def validator(name: str) -> Any:
    """The compiled ``jsonschema`` validator of a schema, made once per name.

    Parameters
    ----------
    name : str
        ``"assembly"`` or ``"plan"``.

    Returns
    -------
    jsonschema.protocols.Validator
        A ``Draft202012Validator`` (its ``is_valid`` and ``iter_errors`` are the quick checks).

    Raises
    ------
    InputError
        An unknown name, or ``jsonschema`` is not installed (the message says how to install it).

    Examples
    --------
    >>> validator("plan").is_valid({"verdict": "unknown", "reason": "time_limit"})
    True
    >>> validator("plan").is_valid({"verdict": "interlocked", "reason": "time_limit"})
    False
    """
    _check_name(name)
    try:
        from jsonschema import Draft202012Validator
    except ImportError:
        raise InputError(INSTALL_HINT) from None
    document = schema(name)
    Draft202012Validator.check_schema(document)
    return Draft202012Validator(document)


def _nesting(document: Any) -> int:
    """How deep lists and objects nest in ``document`` (without recursion)."""
    deepest = 0
    stack = [(document, 1)]
    while stack:
        value, level = stack.pop()
        if isinstance(value, dict):
            deepest = max(deepest, level)
            stack.extend((v, level + 1) for v in value.values())
        elif isinstance(value, list):
            deepest = max(deepest, level)
            stack.extend((v, level + 1) for v in value)
    return deepest


def validate(document: Any, name: str, *, source: str = "<document>") -> None:
    """Check a decoded JSON document against a schema; nothing happens when it conforms.

    Parameters
    ----------
    document : any
        The decoded JSON (``json.load`` of an assembly file or a plan file).
    name : str
        ``"assembly"`` or ``"plan"``.
    source : str
        Where the document came from; it starts the error message.

    Raises
    ------
    InputError
        One line: ``source``, the JSON path of the failing field (``$.parts[0].polygon``) and
        what is wrong; or ``jsonschema`` is not installed.

    Examples
    --------
    >>> validate({"format": 1, "dimension": 3}, "assembly", source="a.json")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: a.json: $: 'parts' is a required property
    >>> part = {"name": "A", "boxes": [[0, 0, 0, 1, 1]]}
    >>> validate({"format": 1, "dimension": 3, "parts": [part]}, "assembly", source="a.json")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: a.json: $.parts[0].boxes[0]: [0, 0, 0, 1, 1] is too short
    """
    checker = validator(name)
    from jsonschema.exceptions import best_match

    with recursion_limit(FRAMES_PER_LEVEL * _nesting(document)):
        error = best_match(checker.iter_errors(document))
    if error is None:
        return
    message = " ".join(error.message.split())
    if len(message) > _MESSAGE:
        message = message[: _MESSAGE - 3] + "..."
    raise InputError(f"{source}: {error.json_path}: {message}")
