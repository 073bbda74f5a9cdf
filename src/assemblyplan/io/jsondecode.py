"""JSON text decoded under :class:`~assemblyplan.io.limits.Limits`: nesting and digits.

Python's :mod:`json` recurses once per nesting level (``RecursionError`` past about 1,000) and
parses integers of up to 4,300 digits. :func:`decode_json` measures the nesting first (strings
blanked, brackets counted with numpy) and refuses a document nested deeper than the limit;
documents up to :data:`C_NESTING` levels go to :mod:`json`'s C scanner, deeper ones to an
iterative parser with the same grammar and hooks (:func:`loads_iterative`), so no document
reaches python's recursion limit. A number with more than ``max_digits`` digits is either
refused (``numbers="refuse"``) or handed to the caller as a :class:`LongNumber`, so that the
caller can say where it was (the assembly loader names the part and the point).

Examples
--------
>>> from assemblyplan.io.jsondecode import decode_json, loads_iterative
>>> decode_json('{"a": [1, 2.5, null]}', "f")
{'a': [1, 2.5, None]}
>>> deep = "[" * 3000 + "]" * 3000
>>> value = decode_json(deep, "f")
>>> depth = 0
>>> while value:
...     value, depth = value[0], depth + 1
>>> depth
2999
>>> decode_json("[" * 20000 + "]" * 20000, "f")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: f: JSON nested 20000 levels deep; the limit is 10000 (max_nesting)
>>> decode_json("[1" + "0" * 40 + "]", "f", numbers="refuse")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: f: a number too large to read: 10000000000000000000... has 41 \
digits; the limit is 30 (max_digits)
>>> loads_iterative('{"k": [true, false, "s\\\\n"], "n": -1e2}')
{'k': [True, False, 's\\n'], 'n': -100.0}
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from json.decoder import scanstring  # type: ignore[attr-defined]
from typing import Any, Literal

import numpy as np

from assemblyplan.errors import InputError
from assemblyplan.io.limits import DEFAULT_LIMITS, Limits, check_digits

__all__ = ["C_NESTING", "LongNumber", "decode_json", "loads_iterative", "nesting_depth"]

C_NESTING = 400
"""Documents nested at most this deep are parsed by :mod:`json`'s C scanner (it recurses)."""

_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"', re.DOTALL)
_WS = re.compile(r"[ \t\n\r]*")
_NUMBER = re.compile(r"(-?(?:0|[1-9]\d*))(\.\d+)?([eE][-+]?\d+)?")


class LongNumber:
    """A number literal with more digits than the limit (its text), in place of the number."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text if len(self.text) <= 24 else self.text[:20] + "..."


def nesting_depth(text: str) -> int:
    """Deepest nesting of ``[`` and ``{`` in JSON text, strings left out.

    Exact for valid JSON; for broken text an estimate (the parser then reports the fault).

    >>> nesting_depth('{"a": [[1], "]]]"], "b": {}}')
    3
    """
    return _depth(_STRING.sub('""', text).encode("utf-8"))


_NOT_BRACKETS = bytes(c for c in range(256) if c not in b"[]{}")
_NUMBER_FLAGS = bytes(1 if c in b"0123456789.eE+-" else 0 for c in range(256))


def _depth(stripped: bytes) -> int:
    brackets = np.frombuffer(stripped.translate(None, _NOT_BRACKETS), dtype=np.uint8)
    if len(brackets) == 0:
        return 0
    step = np.where((brackets == 0x5B) | (brackets == 0x7B), 1, -1)
    return int(np.cumsum(step).max())


def _long_number(stripped: bytes, limits: Limits) -> str | None:
    """The first number literal (strings blanked) with more than ``max_digits`` digits: a run
    of number characters longer than that, found by a byte search."""
    most = limits.max_digits
    flags = stripped.translate(_NUMBER_FLAGS)
    needle = b"\1" * (most + 1)
    at = flags.find(needle)
    while at >= 0:
        first = flags.rfind(b"\0", 0, at) + 1
        last = flags.find(b"\0", at)
        last = len(flags) if last < 0 else last
        text = stripped[first:last].decode("ascii")
        if sum(ch.isdigit() for ch in text) > most:
            return text
        at = flags.find(needle, last)
    return None


def decode_json(
    text: str,
    source: str,
    limits: Limits = DEFAULT_LIMITS,
    *,
    nesting: int | None = None,
    nesting_field: str = "max_nesting",
    numbers: Literal["mark", "refuse"] = "mark",
    object_pairs_hook: Callable[[list[tuple[str, Any]]], Any] | None = None,
    parse_constant: Callable[[str], Any] | None = None,
) -> Any:
    """Decode JSON text under the limits.

    Parameters
    ----------
    text : str
    source : str
        Starts every error message.
    limits : Limits
        ``max_nesting`` (unless ``nesting`` is given) and ``max_digits``.
    nesting : int or None
        The nesting limit to use instead of ``limits.max_nesting``.
    nesting_field : str
        How the message names that limit.
    numbers : "mark" or "refuse"
        A number of more than ``max_digits`` digits becomes a :class:`LongNumber` (``"mark"``)
        or is refused here (``"refuse"``).
    object_pairs_hook, parse_constant
        As for :func:`json.loads`.

    Raises
    ------
    InputError
        Nested too deeply, a refused long number, or invalid JSON (with line and column).
    """
    limit = limits.max_nesting if nesting is None else nesting
    stripped = _STRING.sub('""', text).encode("utf-8")
    depth = _depth(stripped)
    if depth > limit:
        raise InputError(
            f"{source}: JSON nested {depth} levels deep; the limit is {limit} ({nesting_field})"
        )
    hooks: dict[str, Any] = {}
    long = _long_number(stripped, limits)
    del stripped
    if long is not None:
        if numbers == "refuse":
            try:
                check_digits(long, limits, "a number")
            except ValueError as exc:
                raise InputError(f"{source}: {str(exc).removeprefix('a number has ')}") from None

        def parse_int(s: str) -> Any:
            return LongNumber(s) if len(s.lstrip("-")) > limits.max_digits else int(s)

        def parse_float(s: str) -> Any:
            if len(s) > limits.max_digits and sum(c.isdigit() for c in s) > limits.max_digits:
                return LongNumber(s)
            return float(s)

        hooks = {"parse_int": parse_int, "parse_float": parse_float}
    try:
        if depth <= C_NESTING:
            try:
                return json.loads(
                    text,
                    object_pairs_hook=object_pairs_hook,
                    parse_constant=parse_constant,
                    **hooks,
                )
            except RecursionError:  # pragma: no cover - the nesting was measured
                pass
        return loads_iterative(
            text,
            object_pairs_hook=object_pairs_hook,
            parse_constant=parse_constant,
            **hooks,
        )
    except json.JSONDecodeError as exc:
        raise InputError(
            f"{source}: invalid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    except ValueError as exc:  # pragma: no cover - digits are checked above
        raise InputError(f"{source}: invalid JSON: {exc}") from None


_CONSTANTS = {"NaN": "NaN", "Infinity": "Infinity", "-Infinity": "-Infinity"}


def loads_iterative(
    s: str,
    *,
    object_pairs_hook: Callable[[list[tuple[str, Any]]], Any] | None = None,
    parse_constant: Callable[[str], Any] | None = None,
    parse_int: Callable[[str], Any] | None = None,
    parse_float: Callable[[str], Any] | None = None,
) -> Any:
    """:func:`json.loads` without recursion: an explicit stack of open arrays and objects.

    The grammar, the hooks and the error messages (:class:`json.JSONDecodeError`) are those of
    :mod:`json` (strings are read by its own ``scanstring``).
    """
    pairs_hook: Callable[[list[tuple[str, Any]]], Any] = object_pairs_hook or dict
    constant: Callable[[str], Any] = parse_constant or (lambda c: float(c))
    as_int: Callable[[str], Any] = parse_int or int
    as_float: Callable[[str], Any] = parse_float or float
    ws = _WS.match
    n = len(s)
    stack: list[list[Any]] = []  # ["[", items] or ["{", pairs, key]

    def fail(msg: str, pos: int) -> json.JSONDecodeError:
        return json.JSONDecodeError(msg, s, pos)

    def key_at(pos: int) -> tuple[str, int]:
        if s[pos : pos + 1] != '"':
            raise fail("Expecting property name enclosed in double quotes", pos)
        key, pos = scanstring(s, pos + 1)
        pos = ws(s, pos).end()  # type: ignore[union-attr]
        if s[pos : pos + 1] != ":":
            raise fail("Expecting ':' delimiter", pos)
        return key, ws(s, pos + 1).end()  # type: ignore[union-attr]

    idx = ws(s, 0).end()  # type: ignore[union-attr]
    while True:
        # a value starts at idx
        if idx >= n:
            raise fail("Expecting value", idx)
        c = s[idx]
        value: Any
        if c == "{":
            idx = ws(s, idx + 1).end()  # type: ignore[union-attr]
            if s[idx : idx + 1] == "}":
                value, idx = pairs_hook([]), idx + 1
            else:
                key, idx = key_at(idx)
                stack.append(["{", [], key])
                continue
        elif c == "[":
            idx = ws(s, idx + 1).end()  # type: ignore[union-attr]
            if s[idx : idx + 1] == "]":
                value, idx = [], idx + 1
            else:
                stack.append(["[", []])
                continue
        elif c == '"':
            value, idx = scanstring(s, idx + 1)
        elif c == "n" and s.startswith("null", idx):
            value, idx = None, idx + 4
        elif c == "t" and s.startswith("true", idx):
            value, idx = True, idx + 4
        elif c == "f" and s.startswith("false", idx):
            value, idx = False, idx + 5
        else:
            m = _NUMBER.match(s, idx)
            if m is not None:
                integer, frac, exp = m.groups()
                if frac or exp:
                    value = as_float(integer + (frac or "") + (exp or ""))
                else:
                    value = as_int(integer)
                idx = m.end()
            else:
                for literal in _CONSTANTS:
                    if s.startswith(literal, idx):
                        value, idx = constant(literal), idx + len(literal)
                        break
                else:
                    raise fail("Expecting value", idx)
        # hand the value to the open containers, closing those that end here
        while True:
            idx = ws(s, idx).end()  # type: ignore[union-attr]
            if not stack:
                if idx != n:
                    raise fail("Extra data", idx)
                return value
            top = stack[-1]
            ch = s[idx : idx + 1]
            if top[0] == "[":
                top[1].append(value)
                if ch == ",":
                    idx = ws(s, idx + 1).end()  # type: ignore[union-attr]
                    break
                if ch == "]":
                    stack.pop()
                    value, idx = top[1], idx + 1
                    continue
                raise fail("Expecting ',' delimiter", idx)
            top[1].append((top[2], value))
            if ch == ",":
                top[2], idx = key_at(ws(s, idx + 1).end())  # type: ignore[union-attr]
                break
            if ch == "}":
                stack.pop()
                value, idx = pairs_hook(top[1]), idx + 1
                continue
            raise fail("Expecting ',' delimiter", idx)
