"""Fuzzing the command line: hostile and random input gets a clean answer, in bounded time and
memory.

Malformed and valid inputs for the three loaders (assembly JSON, SVG, BurrTools ``.xmpuzzle``)
and forged plan files for ``verify`` are run through the CLI in-process
(:func:`assemblyplan.cli.main`). Every case must end with an exit code in {0, 1, 2, 3, 5}
(never 4, an internal error, never a traceback), exactly one line on stderr for exit 2, within
:data:`SECONDS` seconds and without the peak memory of the process growing by more than
:data:`MEMORY` bytes (each case also runs under an address-space limit, so a runaway
allocation fails fast instead of taking the machine down).

Hypothesis runs derandomised (fixed seeds, no example database): ``make test`` runs a few
examples per test, a few seconds in all; ``ASSEMBLYPLAN_FUZZ=long`` raises the number of
examples (``ASSEMBLYPLAN_FUZZ=<N>``: N per test).

An internal error the fuzz found in code outside the CLI is kept below as an exact input (a
regression test once fixed; ``xfail(strict=True)`` with the reason until then). The two it found
so far (tiny assemblies in the move search, small parts far out refused as "zero area") are
fixed.
"""

from __future__ import annotations

import contextlib
import gzip
import io
import itertools
import json
import math
import os
import resource
import signal
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from assemblyplan.cli import main

SECONDS = 5.0
"""Most seconds one case may take."""
MEMORY = 1 << 30
"""Most bytes the process's peak memory may grow by, over the whole suite."""
TIME_LIMIT = "1"
"""``--time-limit`` of every ``plan`` (well below :data:`SECONDS`)."""
ALLOWED = {0, 1, 2, 3, 5}

_MODE = os.environ.get("ASSEMBLYPLAN_FUZZ", "")


def _examples(quick: int) -> int:
    if _MODE == "long":
        return quick * 20
    if _MODE.isdigit():
        return int(_MODE)
    return quick


def fuzz(quick: int) -> Any:
    """The settings of one fuzz test: ``quick`` examples in ``make test``."""
    return settings(
        derandomize=True,
        database=None,
        max_examples=_examples(quick),
        deadline=None,
        suppress_health_check=[
            HealthCheck.too_slow,
            HealthCheck.data_too_large,
            HealthCheck.filter_too_much,
            HealthCheck.large_base_example,
        ],
    )


def _peak_rss() -> int:
    """The process's peak resident memory in bytes (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _statm(field: int) -> int | None:
    """A field of /proc/self/statm in bytes (0: address space, 1: resident), None elsewhere."""
    try:
        with open("/proc/self/statm") as fh:
            return int(fh.read().split()[field]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return None


_START = {"peak": _peak_rss(), "resident": _statm(1) or 0}


@pytest.fixture(scope="module", autouse=True)
def _memory_baseline() -> None:
    """The memory before this module's first test (earlier modules' growth does not count)."""
    _START.update(peak=_peak_rss(), resident=_statm(1) or 0)


def _memory_growth() -> int:
    """Bytes the peak memory grew by since the baseline (or the resident memory, when it grew
    more: a peak set by an earlier module can hide growth under it)."""
    resident = _statm(1)
    now = 0 if resident is None else resident - _START["resident"]
    return max(_peak_rss() - _START["peak"], now)


class CaseTimeout(BaseException):
    """One case ran far past :data:`SECONDS` (raised by an alarm; not an ``Exception``, so
    the CLI's catch-all does not turn it into an internal error)."""


@contextlib.contextmanager
def _bounded() -> Any:
    """A case's limits: an address-space limit of the current size plus 2 * :data:`MEMORY`
    (an allocation beyond fails at once with MemoryError) and an alarm at 4 * :data:`SECONDS`
    (a hang is reported instead of hanging the suite)."""
    old_limit = resource.getrlimit(resource.RLIMIT_AS)
    size = _statm(0)
    limit = old_limit[0] if size is None else size + 2 * MEMORY
    if old_limit[1] != resource.RLIM_INFINITY:
        limit = min(limit, old_limit[1])

    def alarm(signum: int, frame: Any) -> None:
        raise CaseTimeout(f"more than {4 * SECONDS} s")

    old_handler = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, 4 * SECONDS)
    resource.setrlimit(resource.RLIMIT_AS, (limit, old_limit[1]))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, old_limit)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old_handler)


def _show_warning(
    message: Any, category: Any, filename: str, lineno: int, file: Any = None, line: Any = None
) -> None:
    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def run_cli(*argv: str) -> tuple[int, str, str]:
    """Run ``assemblyplan ARGV`` in-process under the bounds; the exit code, stdout, stderr.

    Asserts what every case must satisfy (see the module docstring)."""
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    redirected = (contextlib.redirect_stdout(out), contextlib.redirect_stderr(err))
    with redirected[0], redirected[1], _bounded(), warnings.catch_warnings():
        warnings.simplefilter("default")  # warnings reach stderr, as outside pytest
        warnings.showwarning = _show_warning
        code = main(list(argv))
    seconds = time.perf_counter() - t0
    stdout, stderr = out.getvalue(), err.getvalue()
    shown = f"assemblyplan {' '.join(argv)}\nexit {code}\nstderr: {stderr[-2000:]}"
    assert code in ALLOWED, shown
    assert "Traceback" not in stderr and "internal error" not in stderr, shown
    if code == 2:
        lines = stderr.strip().splitlines()
        assert len(lines) == 1, shown
        assert lines[0].startswith("assemblyplan: error: "), shown
    assert seconds < SECONDS, f"{seconds:.1f} s\n{shown}"
    assert _memory_growth() < MEMORY, f"memory grew by > 1 GB\n{shown}"
    return code, stdout, stderr


# -- the files of a case -----------------------------------------------------------------------

_serial = itertools.count()


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One folder for the module's files (each case writes new names)."""
    return tmp_path_factory.mktemp("fuzz")


def _file(folder: Path, suffix: str, data: str | bytes) -> str:
    path = folder / f"case{next(_serial)}{suffix}"
    if isinstance(data, str):
        data = data.encode("utf-8", errors="surrogatepass")
    path.write_bytes(data)
    return str(path)


def plan_file(path: str, *extra: str) -> tuple[int, str, str]:
    """``plan PATH --time-limit 1 --quiet EXTRA`` (:data:`TIME_LIMIT`)."""
    return run_cli("plan", path, "--time-limit", TIME_LIMIT, "--quiet", *extra)


# -- strategies: numbers and JSON values ---------------------------------------------------------

NASTY_FLOATS = [
    math.nan,
    math.inf,
    -math.inf,
    1e308,
    -1e308,
    1.7976931348623157e308,
    1e200,
    -1e200,
    1e-320,
    5e-324,
    1e16,
    -0.0,
    0.1,
]
NASTY_INTS = [2**53 + 1, 2**63, -(2**63) - 1, 10**19, 10**30]

numbers = st.one_of(
    st.integers(-4, 4),
    st.floats(-10, 10, allow_nan=False),
    st.sampled_from(NASTY_FLOATS),
    st.sampled_from(NASTY_INTS),
)
"""Coordinates: mostly small, sometimes non-finite, huge, tiny or beyond int64."""

scalars = st.one_of(
    st.none(),
    st.booleans(),
    numbers,
    st.text(max_size=6),
    st.sampled_from(["1", "0", "NaN", "", "A", "polygon"]),
)
KEYS = [
    "format",
    "name",
    "dimension",
    "base",
    "parts",
    "polygon",
    "holes",
    "boxes",
    "convex_pieces",
    "groups",
]
json_values = st.recursive(
    scalars,
    lambda kids: (
        st.lists(kids, max_size=4)
        | st.dictionaries(st.sampled_from(KEYS) | st.text(max_size=4), kids, max_size=4)
    ),
    max_leaves=12,
)
"""Any JSON value (with NaN and Infinity), keys often those of assembly files."""


def dumps(value: Any) -> str:
    """JSON text (NaN and Infinity as python writes them)."""
    return json.dumps(value, allow_nan=True)


# -- strategies: assembly files ------------------------------------------------------------------

names = st.sampled_from(["A", "B", "C", "A", "", "base", "ü", "x" * 40])
point2 = st.lists(numbers, min_size=2, max_size=2)


@st.composite
def polygons(draw: Any) -> list[Any]:
    """Rings of 3-6 points: squares, triangles, bow ties (self-intersecting), repeats."""
    kind = draw(st.sampled_from(["square", "triangle", "bowtie", "random", "repeat"]))
    x, y = draw(st.integers(-3, 3)), draw(st.integers(-3, 3))
    s = draw(st.sampled_from([1, 2, 0.5, 1e-9, 1e6]))
    if kind == "square":
        return [[x, y], [x + s, y], [x + s, y + s], [x, y + s]]
    if kind == "triangle":
        return [[x, y], [x + s, y], [x, y + s]]
    if kind == "bowtie":
        return [[x, y], [x + s, y + s], [x + s, y], [x, y + s]]
    if kind == "repeat":
        return [[x, y], [x, y], [x + s, y], [x + s, y]]
    return draw(st.lists(point2, min_size=0, max_size=6))


boxes = st.lists(numbers, min_size=6, max_size=6) | st.builds(
    lambda x, y, z, s: [x, y, z, x + s, y + s, z + s],
    st.integers(-3, 3),
    st.integers(-3, 3),
    st.integers(-3, 3),
    st.sampled_from([1, 2, -1, 0]),
)


@st.composite
def parts(draw: Any, dimension: int) -> dict[str, Any]:
    part: dict[str, Any] = {"name": draw(names)}
    if dimension == 2:
        part["polygon"] = draw(polygons())
        if draw(st.booleans()):
            part["holes"] = draw(st.lists(polygons(), max_size=2))
    elif draw(st.booleans()):
        part["boxes"] = draw(st.lists(boxes, min_size=1, max_size=3))
    else:
        part["convex_pieces"] = draw(
            st.lists(st.lists(st.lists(numbers, min_size=3, max_size=3), max_size=5), max_size=2)
        )
    return part


@st.composite
def assembly_docs(draw: Any) -> dict[str, Any]:
    """Assembly files, nearly right: each field sometimes wrong."""
    dimension = draw(st.sampled_from([2, 2, 3, 3, 1, 4, "2", 2.5, None]))
    dim = dimension if dimension in (2, 3) else 2
    doc: dict[str, Any] = {
        "format": draw(st.sampled_from([1, 1, 1, 2, "1", 0, None])),
        "name": draw(names),
        "dimension": dimension,
        "parts": draw(st.lists(parts(dim), min_size=0, max_size=4)),
    }
    if draw(st.booleans()):
        doc["base"] = draw(names)
    if draw(st.booleans()):
        doc["groups"] = draw(st.lists(st.lists(names, max_size=3), max_size=2))
    # one field replaced by any JSON value
    if draw(st.booleans()):
        where: Any = doc
        key: Any = draw(st.sampled_from(sorted(doc)))
        if key == "parts" and doc["parts"] and draw(st.booleans()):
            where = draw(st.sampled_from(doc["parts"]))
            key = draw(st.sampled_from(sorted(where)))
        where[key] = draw(json_values)
    return doc


def _damage(draw: Any, text: str) -> str:
    """The text as it is, truncated, or with a stray character inserted."""
    how = draw(st.sampled_from(["keep", "keep", "truncate", "insert"]))
    if how == "keep" or not text:
        return text
    at = draw(st.integers(0, len(text) - 1))
    if how == "truncate":
        return text[:at]
    return (
        text[:at] + draw(st.sampled_from(["{", "]", ",", '"', "\x00", "\ud800", "é"])) + text[at:]
    )


@st.composite
def assembly_texts(draw: Any) -> str:
    """The text of a malformed (or valid) assembly JSON file."""
    kind = draw(st.sampled_from(["doc", "doc", "doc", "value", "nested", "bytes"]))
    if kind == "value":
        return _damage(draw, dumps(draw(json_values)))
    if kind == "nested":
        depth = draw(st.sampled_from([10, 500, 999, 1001, 5000, 50000]))
        open_, close = draw(st.sampled_from([("[", "]"), ('{"a":', "}")]))
        inner = open_ * depth + "1" + close * depth
        return '{"format": 1, "dimension": 2, "parts": ' + inner + "}"
    if kind == "bytes":
        return draw(st.text(max_size=40))
    return _damage(draw, dumps(draw(assembly_docs())))


# -- strategies: valid assemblies ----------------------------------------------------------------


@st.composite
def valid_assemblies(draw: Any) -> dict[str, Any]:
    """Assemblies that load: 2-5 unit squares (2D) or cubes (3D) on distinct cells of a 3 x 3
    grid, some with a frame around them, scaled and translated."""
    dimension = draw(st.sampled_from([2, 3]))
    cells = draw(
        st.lists(
            st.tuples(st.integers(0, 2), st.integers(0, 2), st.integers(0, dimension - 2)),
            min_size=2,
            max_size=5,
            unique=True,
        )
    )
    # scaled or translated (both at once: see test_small_parts_far_out_are_planned below)
    scale, shift = draw(
        st.sampled_from([(1.0, 0.0), (0.5, 0.0), (3.0, 0.0), (1e-3, 0.0), (1e3, 0.0)])
        | st.sampled_from([(1.0, 7.0), (1.0, -2.5), (1.0, 1e6)])
    )

    def c(v: float) -> float:
        return v * scale + shift

    out = []
    for k, (x, y, z) in enumerate(cells):
        name = f"P{k}"
        if dimension == 2:
            ring = [[c(x), c(y)], [c(x + 1), c(y)], [c(x + 1), c(y + 1)], [c(x), c(y + 1)]]
            out.append({"name": name, "polygon": ring})
        else:
            out.append({"name": name, "boxes": [[c(x), c(y), c(z), c(x + 1), c(y + 1), c(z + 1)]]})
    if dimension == 2 and draw(st.booleans()):  # a frame around the grid: some are caught
        ring = [[c(-1), c(-1)], [c(4), c(-1)], [c(4), c(4)], [c(-1), c(4)]]
        hole = [[c(0), c(0)], [c(3), c(0)], [c(3), c(3)], [c(0), c(3)]]
        out.append({"name": "frame", "polygon": ring, "holes": [hole]})
    return {"format": 1, "name": "grid", "dimension": dimension, "parts": out}


FAR = [1e6, 1e12, 1e100, 1e200, 1e300, 1.7976931348623157e308]


@st.composite
def perturbed_assemblies(draw: Any) -> dict[str, Any]:
    """Valid assemblies with one thing made hostile: a coordinate replaced by a nasty number,
    a part added far away, a part duplicated (overlap), everything scaled to the edge of the
    floats, or many parts."""
    doc = draw(valid_assemblies())
    parts = doc["parts"]
    how = draw(st.sampled_from(["coordinate", "far", "duplicate", "scale", "many"]))
    if how == "coordinate":
        part = draw(st.sampled_from(parts))
        geometry = part.get("polygon") or part["boxes"][0]
        row = geometry[draw(st.integers(0, len(geometry) - 1))]
        if isinstance(row, list):
            row[draw(st.integers(0, len(row) - 1))] = draw(
                st.sampled_from(NASTY_FLOATS + NASTY_INTS)
            )
        else:
            geometry[draw(st.integers(0, len(geometry) - 1))] = draw(st.sampled_from(NASTY_FLOATS))
    elif how == "far":
        d = draw(st.sampled_from(FAR)) * draw(st.sampled_from([1, -1]))
        if doc["dimension"] == 2:
            parts.append({"name": "far", "polygon": [[d, 0], [d + 1, 0], [d + 1, 1], [d, 1]]})
        else:
            parts.append({"name": "far", "boxes": [[d, 0, 0, d + 1, 1, 1]]})
    elif how == "duplicate":
        twin = json.loads(json.dumps(draw(st.sampled_from(parts))))
        twin["name"] = "twin"
        parts.append(twin)
    elif how == "scale":
        # (not 1e-160 .. 1e-7: test_tiny_assemblies_are_planned below)
        k = draw(st.sampled_from([1e-300, 1e150, 1e300]))

        def scaled(v: Any) -> Any:
            return [scaled(x) for x in v] if isinstance(v, list) else v * k

        for part in parts:
            for key in ("polygon", "holes", "boxes"):
                if key in part:
                    part[key] = scaled(part[key])
    else:
        n = draw(st.sampled_from([30, 100]))
        if doc["dimension"] == 2:
            doc["parts"] = [
                {"name": f"S{i}", "polygon": [[i, 0], [i + 1, 0], [i + 1, 1], [i, 1]]}
                for i in range(n)
            ]
        else:
            doc["parts"] = [{"name": f"S{i}", "boxes": [[i, 0, 0, i + 1, 1, 1]]} for i in range(n)]
    return doc


# -- strategies: SVG -----------------------------------------------------------------------------

svg_numbers = st.one_of(
    st.integers(-5, 5).map(str),
    st.sampled_from(["nan", "inf", "-inf", "1e400", "1e308", "-1e308", "1e-400", "0", "-0"]),
    st.sampled_from(["10px", "abc", "", " ", "1,2", "--1", "1e", ".", "5%", "9" * 400]),
)
svg_points = st.lists(svg_numbers, max_size=10).map(" ".join)
svg_path = st.lists(st.sampled_from(list("MLHVZCQAmlhvzcqa")) | svg_numbers, max_size=14).map(
    " ".join
)
svg_transform = st.lists(
    st.builds(
        lambda f, args: f"{f}({','.join(args)})",
        st.sampled_from(["translate", "scale", "rotate", "matrix", "skewX", "skewY", "foo"]),
        st.lists(svg_numbers, max_size=7),
    ),
    max_size=3,
).map(" ".join)
SVG_TAGS = ["polygon", "rect", "path", "g", "polyline", "circle", "line", "text", "svg", "defs"]
svg_attrs = st.dictionaries(
    st.sampled_from(
        ["id", "points", "x", "y", "width", "height", "d", "transform", "class", "data-base"]
    ),
    st.one_of(svg_numbers, svg_points, svg_path, svg_transform, names),
    max_size=5,
)


def _xml_attr(value: str) -> str:
    return (
        value.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace("\x00", "")
    )


def _element(tag: str, attrs: dict[str, str], inner: str = "") -> str:
    text = "".join(f' {k}="{_xml_attr(v)}"' for k, v in attrs.items())
    return f"<{tag}{text}>{inner}</{tag}>"


@st.composite
def svg_elements(draw: Any, depth: int = 0) -> str:
    tag = draw(st.sampled_from(SVG_TAGS))
    attrs = draw(svg_attrs)
    inner = ""
    if tag in ("g", "svg", "defs") and depth < 3:
        inner = "".join(draw(st.lists(svg_elements(depth + 1), max_size=3)))
    return _element(tag, attrs, inner)


@st.composite
def svg_texts(draw: Any) -> str:
    """An SVG drawing: random tags and attributes, sometimes good parts, sometimes damaged."""
    good = [
        _element("rect", {"id": "A", "x": "0", "y": "0", "width": "1", "height": "1"}),
        _element("polygon", {"id": "B", "points": "1,0 2,0 2,1 1,1"}),
    ]
    body = draw(st.lists(svg_elements(), max_size=4))
    if draw(st.booleans()):
        body = good + body
    root = draw(
        st.sampled_from(
            [
                '<svg xmlns="http://www.w3.org/2000/svg">',
                "<svg>",
                '<svg viewBox="0 0 10 10" height="10">',
                "<html>",
            ]
        )
    )
    close = "</html>" if root == "<html>" else "</svg>"
    text = root + "".join(body) + close
    if draw(st.booleans()):
        text = '<?xml version="1.0" encoding="UTF-8"?>\n' + text
    return _damage(draw, text)


# -- strategies: BurrTools puzzles ---------------------------------------------------------------

burr_ints = st.one_of(
    st.integers(0, 3).map(str),
    st.sampled_from(["-1", "255", "24", "23", "1.5", "abc", "", " 2 ", "x", "9" * 30, "9" * 5000]),
    st.sampled_from([str(2**63), str(-(2**63) - 1), "1000"]),
)
"""Numbers of a puzzle file: small, negative, beyond int64, not numbers, thousands of digits.
(Counts and sizes stay at most 1000: larger ones are the exact cases below.)"""


@st.composite
def voxels(draw: Any) -> str:
    size = [draw(st.integers(0, 3)) for _ in range(3)]
    attrs = {axis: str(n) for axis, n in zip("xyz", size, strict=True)}
    if draw(st.booleans()):
        attrs[draw(st.sampled_from(["x", "y", "z", "hx", "type", "name"]))] = draw(burr_ints)
    cells = size[0] * size[1] * size[2]
    if draw(st.booleans()):
        text = "".join(
            draw(
                st.lists(
                    st.sampled_from(["#", "_", "+", "#1", "#"]), min_size=cells, max_size=cells
                )
            )
        )
    else:
        text = draw(st.text(alphabet="#_+0123x ", max_size=12))
    return _element("voxel", attrs, text)


@st.composite
def solutions(draw: Any) -> str:
    tokens = draw(st.lists(burr_ints, max_size=12))
    inner = _element("assembly", {}, " ".join(tokens))
    if draw(st.booleans()):
        inner += _element("separationInfo", {}, " ".join(draw(st.lists(burr_ints, max_size=8))))
    if draw(st.booleans()):
        count = draw(burr_ints)
        pieces = " ".join(draw(st.lists(burr_ints, max_size=4)))
        states = "".join(
            _element(
                "state",
                {},
                "".join(
                    _element(axis, {}, " ".join(draw(st.lists(burr_ints, max_size=4))))
                    for axis in ("dx", "dy", "dz")
                ),
            )
            for _ in range(draw(st.integers(0, 2)))
        )
        inner += _element("separation", {}, _element("pieces", {"count": count}, pieces) + states)
    return _element("solution", {}, inner)


@st.composite
def problems(draw: Any) -> str:
    entries = []
    for _ in range(draw(st.integers(0, 3))):
        attrs = {"id": draw(burr_ints)}
        for key in draw(st.lists(st.sampled_from(["count", "group", "max", "min"]), max_size=2)):
            attrs[key] = draw(burr_ints)
        inner = ""
        if draw(st.booleans()):
            inner = _element("group", {"group": draw(burr_ints), "count": draw(burr_ints)})
        entries.append(_element("shape", attrs, inner))
    sols = "".join(draw(st.lists(solutions(), max_size=2)))
    body = _element("shapes", {}, "".join(entries)) + _element("solutions", {}, sols)
    if draw(st.booleans()):
        body += _element("result", {"id": draw(burr_ints)})
    return _element("problem", {"name": draw(names)}, body)


GOOD_PUZZLE = (
    '<puzzle version="2"><gridType type="0"/><shapes>'
    '<voxel x="1" y="1" z="1" name="Cube">#</voxel></shapes><problems><problem><shapes>'
    '<shape id="0" count="2"/></shapes><solutions><solution><assembly>0 0 0 0 1 0 0 0'
    "</assembly></solution></solutions></problem></problems></puzzle>"
)


PUZZLE_TEMPLATE = (
    '<puzzle version="2"><gridType type="0"/><shapes>'
    '<voxel x="{0}" y="{1}" z="{2}" hx="{3}" name="Bar">{text}</voxel>'
    '<voxel x="1" y="1" z="1" name="Cube">#</voxel></shapes><problems><problem><shapes>'
    '<shape id="{4}" count="{5}"/><shape id="1" count="{6}" group="{7}"/></shapes><solutions>'
    "<solution><assembly>{8} {9} {10} {11} {12} {13} {14} {15}</assembly>{sep}</solution>"
    "</solutions></problem></problems></puzzle>"
)
PUZZLE_VALUES = ["2", "1", "1", "0", "0", "1", "1", "0", "0", "0", "0", "0", "2", "0", "0", "0"]
"""A bar of two cubes and a cube beside it, each number a slot of the template."""


@st.composite
def puzzle_variants(draw: Any) -> bytes:
    """The two-piece puzzle with one or two of its numbers replaced (by huge, negative,
    beyond int64, thousands of digits, not a number), maybe a stored separation."""
    values = list(PUZZLE_VALUES)
    for _ in range(draw(st.integers(1, 2))):
        values[draw(st.integers(0, len(values) - 1))] = draw(burr_ints)
    sep = ""
    if draw(st.booleans()):
        dz = " ".join(draw(st.lists(burr_ints, min_size=2, max_size=2)))
        sep = (
            '<separation><pieces count="2">0 1</pieces>'
            "<state><dx>0 0</dx><dy>0 0</dy><dz>0 0</dz></state>"
            f"<state><dx>0 0</dx><dy>0 0</dy><dz>{dz}</dz></state></separation>"
        )
    text = PUZZLE_TEMPLATE.format(*values, text="##", sep=sep)
    return _damage(draw, text).encode("utf-8", errors="surrogatepass")


@st.composite
def puzzle_bytes(draw: Any) -> bytes:
    """A ``.xmpuzzle`` file: random XML in BurrTools' shape, plain or gzip, maybe damaged."""
    kind = draw(st.sampled_from(["random", "random", "random", "good", "garbage"]))
    if kind == "good":
        text = GOOD_PUZZLE
    elif kind == "garbage":
        text = draw(st.text(max_size=40))
    else:
        grid = draw(st.sampled_from(["", '<gridType type="0"/>', '<gridType type="3"/>']))
        shapes = "".join(draw(st.lists(voxels(), max_size=3)))
        probs = "".join(draw(st.lists(problems(), max_size=2)))
        text = (
            '<puzzle version="2">'
            + grid
            + _element("shapes", {}, shapes)
            + _element("problems", {}, probs)
            + "</puzzle>"
        )
    data = _damage(draw, text).encode("utf-8", errors="surrogatepass")
    if draw(st.booleans()):
        data = gzip.compress(data, mtime=0)
        how = draw(st.sampled_from(["keep", "truncate", "flip"]))
        at = draw(st.integers(0, len(data) - 1))
        if how == "truncate":
            data = data[:at]
        elif how == "flip":
            data = data[:at] + bytes([data[at] ^ 0xFF]) + data[at + 1 :]
    return data


# -- strategies: forged plans ------------------------------------------------------------------

PLAN_NAMES = ["A", "B", "C", "D", "", "a"]
vectors = st.one_of(
    st.lists(numbers, min_size=2, max_size=2),
    st.lists(numbers, min_size=0, max_size=4),
    json_values,
)


@st.composite
def offsets(draw: Any, parts: list[str]) -> Any:
    if draw(st.integers(0, 9)) == 0:
        return draw(json_values)
    out = {p: draw(vectors) if draw(st.integers(0, 3)) == 0 else [0, 0] for p in parts}
    if draw(st.booleans()):
        out[draw(st.sampled_from(PLAN_NAMES))] = draw(vectors)
    return out


@st.composite
def plan_nodes(draw: Any, depth: int = 0) -> dict[str, Any]:
    parts = draw(
        st.sampled_from([["A", "B", "C"], ["A", "B"], ["B", "C"], ["A"], []])
        | st.lists(st.sampled_from(PLAN_NAMES), max_size=4)
    )
    node: dict[str, Any] = {
        "parts": parts,
        "path": draw(st.lists(offsets(parts), min_size=1, max_size=3)),
    }
    if draw(st.integers(0, 3)):
        node["escape"] = draw(offsets(parts))
    if depth < 3 and draw(st.booleans()):
        node["children"] = draw(st.lists(plan_nodes(depth + 1), max_size=2))
    if draw(st.integers(0, 9)) == 0:
        node[draw(st.sampled_from(sorted(node)))] = draw(json_values)
    return node


@st.composite
def forged_plans(draw: Any) -> Any:
    verdict = draw(
        st.sampled_from(["disassemblable", "interlocked", "partial", "unknown", "nope", None])
    )
    plan: dict[str, Any] = {"verdict": verdict, "verified": draw(st.booleans())}
    if verdict == "unknown" or draw(st.integers(0, 5)) == 0:
        plan["reason"] = draw(st.sampled_from(["time_limit", "cell_budget", 3]))
    if draw(st.integers(0, 4)):
        plan["tree"] = draw(plan_nodes())
    plan["stuck"] = draw(
        st.lists(st.lists(st.sampled_from(PLAN_NAMES), max_size=3), max_size=2) | json_values
    )
    if draw(st.booleans()):
        plan["certificate"] = draw(json_values)
    if draw(st.booleans()):
        plan["assembly"] = {
            "name": "stack",
            "parts": draw(st.lists(st.sampled_from(PLAN_NAMES), max_size=3)),
            "fingerprint": draw(st.sampled_from(["sha256:0", "", None])),
        }
    if draw(st.booleans()):
        plan["stats"] = draw(json_values)
    if draw(st.integers(0, 9)) == 0:
        return draw(json_values)
    return plan


STACK = {
    "format": 1,
    "name": "stack",
    "dimension": 2,
    "parts": [
        {"name": n, "polygon": [[0, i], [3, i], [3, i + 1], [0, i + 1]]}
        for i, n in enumerate("ABC")
    ],
}
CUBES = {
    "format": 1,
    "name": "cubes",
    "dimension": 3,
    "parts": [{"name": n, "boxes": [[i, 0, 0, i + 1, 1, 1]]} for i, n in enumerate("ABC")],
}


@pytest.fixture(scope="module")
def assemblies(folder: Path) -> dict[str, str]:
    """The assemblies forged plans are checked against."""
    return {
        "stack": _file(folder, ".json", json.dumps(STACK)),
        "cubes": _file(folder, ".json", json.dumps(CUBES)),
    }


@pytest.fixture(scope="module")
def real_plans(folder: Path, assemblies: dict[str, str]) -> list[tuple[str, Any]]:
    """Plans the planners made (with certificates), to be damaged: (assembly, plan)."""
    ring = {
        "format": 1,
        "name": "ring",
        "dimension": 2,
        "base": "R",
        "parts": [
            {
                "name": "R",
                "polygon": [[0, 0], [3, 0], [3, 3], [0, 3]],
                "holes": [[[1, 1], [2, 1], [2, 2], [1, 2]]],
            },
            {"name": "B", "polygon": [[1, 1], [2, 1], [2, 2], [1, 2]]},
        ],
    }
    ring_path = _file(folder, ".json", json.dumps(ring))
    out = []
    for asm, method in (
        (assemblies["stack"], "translational"),
        (assemblies["stack"], "mhanded"),
        (assemblies["cubes"], "moves"),
        (ring_path, "translational"),
        (ring_path, "mhanded"),
    ):
        target = str(folder / f"plan{next(_serial)}.json")
        code, _, _ = run_cli("plan", asm, "--method", method, "--quiet", "-o", target)
        assert code in (0, 1)
        out.append((asm, json.loads(Path(target).read_text())))
    return out


def _paths(value: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path to a value inside nested lists and dicts (breadth first, at most 400)."""
    found: list[tuple[Any, ...]] = []
    todo = [(prefix, value)]
    while todo and len(found) < 400:
        where, v = todo.pop(0)
        found.append(where)
        if isinstance(v, dict):
            todo += [((*where, k), x) for k, x in v.items()]
        elif isinstance(v, list):
            todo += [((*where, i), x) for i, x in enumerate(v)]
    return found


def _replace(value: Any, where: tuple[Any, ...], new: Any) -> Any:
    if not where:
        return new
    copy = json.loads(json.dumps(value))
    at = copy
    for key in where[:-1]:
        at = at[key]
    at[where[-1]] = new
    return copy


# -- the tests -----------------------------------------------------------------------------------


@fuzz(20)
@given(text=assembly_texts())
def test_assembly_json_files(folder, text):
    plan_file(_file(folder, ".json", text))


@fuzz(6)
@given(doc=valid_assemblies())
def test_valid_assemblies_plan_and_their_plans_verify(folder, doc):
    path = _file(folder, ".json", dumps(doc))
    target = str(folder / f"plan{next(_serial)}.json")
    code, _, _ = run_cli("plan", path, "--time-limit", "0.5", "--quiet", "-o", target)
    assert code != 2, "a valid assembly was refused"
    code, out, _ = run_cli("verify", path, target)
    assert code == 0, out


@fuzz(8)
@given(doc=perturbed_assemblies())
def test_hostile_numbers_and_sizes_in_valid_assemblies(folder, doc):
    plan_file(_file(folder, ".json", dumps(doc)))


@fuzz(12)
@given(text=svg_texts())
def test_svg_files(folder, text):
    plan_file(_file(folder, ".svg", text))


@fuzz(15)
@given(data=puzzle_bytes())
def test_xmpuzzle_files(folder, data):
    path = _file(folder, ".xmpuzzle", data)
    plan_file(path)
    run_cli("plan", path, "--all", "--time-limit", TIME_LIMIT, "--quiet")


@fuzz(12)
@given(data=puzzle_variants())
def test_xmpuzzle_numbers(folder, data):
    path = _file(folder, ".xmpuzzle", data)
    plan_file(path, "--fewest")
    out = folder / f"convert{next(_serial)}"
    run_cli("convert", path, "-o", str(out))


@fuzz(20)
@given(plan=forged_plans(), which=st.sampled_from(["stack", "cubes"]))
def test_forged_plans(folder, assemblies, plan, which):
    run_cli("verify", assemblies[which], _file(folder, ".json", dumps(plan)))


@fuzz(20)
@given(data=st.data())
def test_damaged_real_plans(folder, real_plans, data):
    asm, plan = data.draw(st.sampled_from(real_plans))
    where = data.draw(st.sampled_from(_paths(plan)))
    forged = _replace(plan, where, data.draw(json_values))
    run_cli("verify", asm, _file(folder, ".json", dumps(forged)))


def _chain(depth: int, names: list[str]) -> dict[str, Any]:
    """A plan tree ``depth`` nodes deep (built without recursion)."""
    zero = {n: [0, 0] for n in names}
    leaf: dict[str, Any] = {"parts": names, "path": [zero]}
    for _ in range(depth - 1):
        leaf = {"parts": names, "path": [zero], "escape": zero, "children": [leaf]}
    return leaf


def _dumps_deep(value: Any) -> str:
    """JSON text of a deeply nested value (json.dumps recurses)."""
    import sys

    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 100_000))
    try:
        return json.dumps(value)
    finally:
        sys.setrecursionlimit(old)


@pytest.mark.parametrize("depth", [1, 10, 100, 200, 5000])
def test_deep_plan_trees(folder, assemblies, depth):
    tree = _chain(depth, ["A", "B", "C"])
    text = _dumps_deep({"verdict": "disassemblable", "tree": tree})
    run_cli("verify", assemblies["stack"], _file(folder, ".json", text))


ONE_POINT = (
    '{"format": 1, "dimension": 2, "parts": [{"name": "A", "polygon": [[0, 0], [X, 0], [1, 1]]}]}'
)


@pytest.mark.parametrize(
    "text",
    [
        "[" * 100_000 + "]" * 100_000,
        ONE_POINT.replace("X", "1" + "0" * 5000),
        ONE_POINT.replace("X", "1e999"),
    ],
    ids=["deep", "digits", "overflow"],
)
def test_known_hostile_assembly_files(folder, text):
    code, _, _ = plan_file(_file(folder, ".json", text))
    assert code == 2


def _entity_bomb(levels: int = 9) -> str:
    """The DOCTYPE of a "billion laughs" document: 10**levels copies of "lol"."""
    ents = '<!ENTITY lol0 "lol">' + "".join(
        f'<!ENTITY lol{i} "{f"&lol{i - 1};" * 10}">' for i in range(1, levels + 1)
    )
    return f'<?xml version="1.0"?><!DOCTYPE root [{ents}]>'


def _grid_bomb() -> bytes:
    """About 1 MB of gzip that inflates to a 1000^3 voxel grid (1 GB of text): gzip members
    one after another, each a megabyte of ``#``."""
    block = gzip.compress(b"#" * (1 << 20), mtime=0)
    head = gzip.compress(b'<puzzle><shapes><voxel x="1000" y="1000" z="1000">', mtime=0)
    tail = gzip.compress(b"</voxel></shapes></puzzle>", mtime=0)
    return head + block * 1000 + tail


def _puzzle_with(
    shape: str = '<shape id="0" count="2"/>', assembly: str = "0 0 0 0 1 0 0 0"
) -> str:
    return (
        '<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes><problems><problem>'
        f"<shapes>{shape}</shapes><solutions><solution><assembly>{assembly}</assembly>"
        "</solution></solutions></problem></problems></puzzle>"
    )


@pytest.mark.parametrize(
    ("suffix", "make"),
    [
        (".xmpuzzle", lambda: _puzzle_with('<shape id="0" count="200000000"/>')),
        (
            ".xmpuzzle",
            lambda: _puzzle_with('<shape id="0" count="2"><group group="1" count="-5"/></shape>'),
        ),
        (".xmpuzzle", lambda: _puzzle_with(assembly=f"0 0 0 0 {2**63} 0 0 0")),
        (".xmpuzzle", lambda: _puzzle_with(assembly="0 0 0 0 1" + "0" * 4300 + " 0 0 0")),
        (".xmpuzzle", _grid_bomb),
        (".json", lambda: ONE_POINT.replace("X", "1e200")),
        (
            ".json",
            lambda: dumps(
                {
                    "format": 1,
                    "dimension": 2,
                    "parts": [
                        {"name": f"S{i}", "polygon": [[i, 0], [i + 1, 0], [i + 1, 1], [i, 1]]}
                        for i in range(3000)
                    ],
                }
            ),
        ),
    ],
    ids=["pieces-2e8", "negative-group", "int64", "digits", "gzip-grid", "1e200", "3000-parts"],
)
def test_the_issues_hostile_inputs(folder, suffix, make):
    """The inputs of issue 12 that took gigabytes or ended in exit 4: now exit 2, or 3 when
    the time limit cuts them short, within the bounds."""
    code, _, _ = plan_file(_file(folder, suffix, make()))
    assert code in (2, 3)


def test_entity_expansion_and_external_entities_are_refused(folder):
    svg = _entity_bomb() + '<svg><rect id="&lol9;" width="1" height="1"/></svg>'
    assert plan_file(_file(folder, ".svg", svg))[0] == 2
    puzzle = _entity_bomb() + "<puzzle><comment>&lol9;</comment></puzzle>"
    assert plan_file(_file(folder, ".xmpuzzle", puzzle))[0] == 2
    xxe = '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
    svg = xxe + '<svg><rect id="&x;" width="1" height="1"/></svg>'
    assert plan_file(_file(folder, ".svg", svg))[0] == 2


# -- what the fuzz found outside the CLI (exact inputs, fixed since; kept as regressions) ---------


def _two_squares(k: float, dimension: int) -> dict[str, Any]:
    """Two squares (cubes) of side ``k`` side by side: P1 at the origin, P0 to its right."""
    if dimension == 2:
        parts = [
            {"name": "P0", "polygon": [[k, 0], [2 * k, 0], [2 * k, k], [k, k]]},
            {"name": "P1", "polygon": [[0, 0], [k, 0], [k, k], [0, k]]},
        ]
    else:
        parts = [
            {"name": "P0", "boxes": [[k, 0, 0, 2 * k, k, k]]},
            {"name": "P1", "boxes": [[0, 0, 0, k, k, k]]},
        ]
    return {"format": 1, "name": "tiny", "dimension": dimension, "parts": parts}


@pytest.mark.parametrize("method", ["translational", "moves"])
@pytest.mark.parametrize(
    ("k", "dimension"), [(1e-9, 2), (1e-9, 3), (1e-50, 2), (1e-160, 2)], ids=str
)
def test_tiny_assemblies_are_planned(folder, k, dimension, method):
    """Found by the fuzz: the move search took parts of 1e-9 units for the unit lattice (every
    coordinate rounds to 0) and let P1 escape through P0."""
    path = _file(folder, ".json", dumps(_two_squares(k, dimension)))
    assert plan_file(path, "--method", method)[0] == 0


def test_small_parts_far_out_are_planned(folder):
    """Found by the fuzz: a square of side 1e-3 at 1e6 was refused as having zero area (the
    shoelace sum was taken from the origin)."""
    t, k = 1e6, 1e-3
    doc = {
        "format": 1,
        "dimension": 2,
        "parts": [
            {"name": "P0", "polygon": [[t, t], [t + k, t], [t + k, t + k], [t, t + k]]},
            {
                "name": "P1",
                "polygon": [[t, t + k], [t + k, t + k], [t + k, t + 2 * k], [t, t + 2 * k]],
            },
        ],
    }
    code, _, _ = plan_file(_file(folder, ".json", dumps(doc)))
    assert code == 0


def test_memory_stayed_bounded():
    """The whole module (run in file order) grew the memory by less than 1 GB."""
    assert _memory_growth() < MEMORY


def test_a_deep_plan_is_verified_without_recursion_errors(folder):
    """A plan file 1500 levels deep (within the depth limit) is verified: it fails (each
    child repeats its parent), with exit 1, not an internal error."""
    from assemblyplan.cli.common import dumps_json

    doc = {
        "format": 1,
        "name": "ab",
        "dimension": 2,
        "parts": [
            {"name": "A", "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]},
            {"name": "B", "polygon": [[1, 0], [2, 0], [2, 1], [1, 1]]},
        ],
    }
    node: dict[str, Any] = {}
    root = node
    for _ in range(1500):
        node.update(
            parts=["A", "B"], path=[{"A": [0, 0], "B": [0, 0]}], escape={"A": [0, 0], "B": [1, 0]}
        )
        node["children"] = [{}]
        node = node["children"][0]
    node.update(parts=["A", "B"], path=[{"A": [0, 0], "B": [0, 0]}])
    plan = {"verdict": "disassemblable", "verified": True, "tree": root, "stuck": []}
    asm_path = _file(folder, ".json", dumps(doc))
    plan_path = _file(folder, ".json", dumps_json(plan))
    code = main(["verify", str(asm_path), str(plan_path)])
    assert code == 1
