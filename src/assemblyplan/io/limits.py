"""Limits on what a loader reads: sizes, counts, digits, nesting (``docs/formats.md``).

Every loader (:func:`assemblyplan.io.load_json`, :func:`~assemblyplan.io.load_svg`,
:func:`~assemblyplan.io.xmpuzzle.read_xmpuzzle`, :func:`assemblyplan.io.plan_file.load_plan`) takes
``limits: Limits = DEFAULT_LIMITS``; a file beyond a limit is refused before the work it would
cause, with a one-line :class:`~assemblyplan.errors.InputError` naming the file, the part or
field, what was too large and the limit (by its field name, so that it can be raised with
:func:`dataclasses.replace`). Beyond the limits float geometry is meaningless (coordinates), the
reader would have to inflate or allocate without bound (bytes, cells, counts), or python would
recurse (nesting); within them, loading takes seconds and well under a gigabyte.

The helpers here do the reading under the limits: :func:`read_capped` (a file, never more than
``max_bytes``), :func:`gunzip_capped` (streamed, stops at ``max_bytes``) and :func:`parse_xml`
(incremental, counting depth and elements); the limits themselves and the checks
:func:`check_count`, :func:`check_coordinate`, :func:`check_digits` are the shared module
:mod:`assemblyplan.limits`, re-exported here.

Examples
--------
>>> from assemblyplan import limits
>>> from assemblyplan.io import limits as io_limits
>>> io_limits.Limits is limits.Limits, io_limits.DEFAULT_LIMITS.max_cells
(True, 10000000)
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import zlib
from pathlib import Path
from typing import TYPE_CHECKING

from assemblyplan.errors import InputError
from assemblyplan.limits import (
    DEFAULT_LIMITS,
    Limits,
    check_coordinate,
    check_count,
    check_digits,
    digit_count,
)

if TYPE_CHECKING:
    from assemblyplan.budget import Budget

__all__ = [
    "DEFAULT_LIMITS",
    "INT64_MAX",
    "INT64_MIN",
    "Limits",
    "check_coordinate",
    "check_count",
    "check_digits",
    "digit_count",
    "gunzip_capped",
    "parse_xml",
    "read_capped",
]

INT64_MIN = -(2**63)
"""Smallest integer a ``.xmpuzzle`` file may hold (numpy's ``int64``; not a field: fixed)."""
INT64_MAX = 2**63 - 1
"""Largest integer a ``.xmpuzzle`` file may hold."""

_INFLATE_CHUNK = 1 << 22  # bytes inflated between two budget checks
_XML_CHUNK = 1 << 18  # characters fed to the XML parser between two counts of its elements


# ---------------------------------------------------------------------------------------------
# reading under the limits


def read_capped(path: str | os.PathLike[str], limits: Limits = DEFAULT_LIMITS) -> bytes:
    """The bytes of ``path`` (never more than ``max_bytes`` are read), or an
    :class:`InputError` saying why they cannot be read.

    Examples
    --------
    >>> read_capped("/nonexistent/x.json")
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: /nonexistent/x.json: no such file
    """
    p = Path(path)
    try:
        with p.open("rb") as fh:
            data = fh.read(limits.max_bytes + 1)
    except FileNotFoundError:
        raise InputError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{p}: is a directory, not a file") from None
    except OSError as exc:
        raise InputError(f"{p}: cannot read ({exc.strerror or exc})") from None
    if len(data) > limits.max_bytes:
        raise InputError(
            f"{p}: the file is larger than the limit of {limits.max_bytes} bytes (max_bytes)"
        )
    return data


def gunzip_capped(
    data: bytes, source: str, limits: Limits = DEFAULT_LIMITS, budget: Budget | None = None
) -> bytes:
    """Inflate gzip ``data`` in chunks, refusing it once it passes ``max_bytes``.

    Examples
    --------
    >>> import gzip
    >>> from dataclasses import replace
    >>> gunzip_capped(gzip.compress(b"abc"), "f")
    b'abc'
    >>> gunzip_capped(gzip.compress(b"x" * 100), "f", replace(DEFAULT_LIMITS, max_bytes=50))
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: f: inflates to more than the limit of 50 bytes (max_bytes)
    """
    out = bytearray()
    pending = data
    try:
        while pending and len(out) <= limits.max_bytes:  # one gzip member per round
            member = zlib.decompressobj(31)
            buf = pending
            while len(out) <= limits.max_bytes:
                if budget is not None:
                    budget.check()
                piece = member.decompress(buf, min(_INFLATE_CHUNK, limits.max_bytes + 1 - len(out)))
                out += piece
                if member.eof:
                    pending = member.unused_data
                    break
                buf = member.unconsumed_tail
                if not buf and not piece:
                    raise EOFError("the file ends inside the compressed data")
    except (EOFError, zlib.error) as exc:
        raise InputError(f"{source}: not a valid gzip file ({exc})") from None
    if len(out) > limits.max_bytes:
        raise InputError(
            f"{source}: inflates to more than the limit of {limits.max_bytes} bytes (max_bytes)"
        )
    return bytes(out)


def parse_xml(
    text: str | bytes,
    source: str,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
    *,
    nesting: int | None = None,
) -> ET.Element:
    """The root element of an XML document, parsed incrementally: refused once it nests deeper
    than ``nesting`` (default ``max_nesting``) or holds more than ``max_elements`` elements.

    Raises :class:`xml.etree.ElementTree.ParseError` for malformed XML (the caller words it)
    and :class:`InputError` for a limit.

    Examples
    --------
    >>> parse_xml("<a><b/><b/></a>", "f").tag
    'a'
    >>> parse_xml("<a>" * 5 + "</a>" * 5, "f", nesting=3)
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: f: XML elements nested more than 3 deep; the limit is 3 \
(max_nesting)
    """
    depth_limit = limits.max_nesting if nesting is None else nesting
    parser: ET.XMLPullParser[ET.Element] = ET.XMLPullParser(events=("start", "end"))
    root: ET.Element | None = None
    depth = count = 0
    for start in range(0, max(len(text), 1), _XML_CHUNK):
        if budget is not None:
            budget.check()
        parser.feed(text[start : start + _XML_CHUNK])
        for event in parser.read_events():
            if event[0] == "end":
                depth -= 1
                continue
            if root is None:
                root = event[1]  # type: ignore[assignment, misc]
            depth += 1
            count += 1
            if depth > depth_limit:
                raise InputError(
                    f"{source}: XML elements nested more than {depth_limit} deep; "
                    f"the limit is {depth_limit} (max_nesting)"
                )
            if count > limits.max_elements:
                raise InputError(
                    f"{source}: more than {limits.max_elements} XML elements; the limit is "
                    f"{limits.max_elements} (max_elements)"
                )
    parser.close()
    if root is None:  # pragma: no cover - close() raises "no element found" first
        raise ET.ParseError("no element found")
    return root
