"""Mesh files as spatial parts: STL (ascii and binary), OBJ, PLY, OFF (``docs/formats.md``, "Mesh
parts").

A mesh file is the boundary of one solid part. Reading it (:func:`mesh_part`) takes five steps:

1. **Read** the file (at most ``max_bytes``; a path that is not a regular file is refused) and
   parse it with trimesh (``pip install 'assemblyplan[mesh]'``) without any of its processing:
   polygons with more than three corners (quads of CAD exports) are split into triangles, and
   nothing else is changed. Triangles are numbered as read, after that split.
2. **Clean**: vertices with exactly the same coordinates are merged (STL stores three per
   triangle); vertices no triangle uses are dropped. Nothing else is merged, moved or removed.
3. **Place**: an optional 4x4 row-major ``transform`` (:func:`check_transform`: finite, last row
   ``0 0 0 1``, an invertible 3x3 part) maps each vertex ``v`` to ``M @ [v, 1]``; a mirror
   (negative determinant) reverses every triangle, so the surface still faces outward.
4. **Validate** (:func:`validate_mesh`), each fault a one-line message: non-finite vertices,
   coordinates beyond ``max_coordinate``, more than ``max_triangles`` triangles, zero-area
   triangles, the same triangle twice, a surface that is not closed (a directed edge without
   its reverse, named by its two endpoints), inconsistent winding (two triangles running along
   an edge in the same direction), and a surface that faces inward (negative volume). Each
   edge must be used as often in one direction as in the other, so edges where a solid meets
   itself (two cubes of one part sharing an edge, as in voxel-style pieces: trimesh's
   ``is_watertight`` is false there) are valid.
5. **Decompose** the solid into exact convex pieces
   (:func:`assemblyplan.geometry.mesh_solid.mesh_pieces`) and build the part with
   :func:`assemblyplan.problem.spatial_part`.

Every fault is an :class:`~assemblyplan.errors.InputError` naming the file, the part and the
fault: ``"cube.stl: part 'cube': not closed: the edge from (1, 0, 0) to (1, 1, 0) of triangle
7 has no reverse (no triangle on its other side)"``; inside an assembly file the assembly file
comes first (``"asm.json: part 'A': meshes/a.stl: ..."``).

A folder of mesh files, or a list of them, is an assembly too (:func:`load_mesh_folder`,
:func:`load_mesh_files`): one part per file, named by the file's stem.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.io.mesh import check_transform, validate_mesh
>>> tet = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
>>> faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
>>> v, f = validate_mesh(tet, faces)
>>> v.shape, f.shape
((4, 3), (4, 3))
>>> validate_mesh(tet, faces[:, ::-1])
Traceback (most recent call last):
...
ValueError: the surface faces inward (volume -0.166667): its triangles are wound clockwise \
seen from outside
>>> validate_mesh(tet, faces[:3])  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ValueError: not closed: the edge from (0, 1, 0) to (1, 0, 0) of triangle 0 has no reverse ...
>>> mirror = check_transform([[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
>>> v, f = validate_mesh(tet, faces, mirror)  # reflected, and still facing outward
>>> float(v[:, 0].min())
-1.0
>>> check_transform([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]])
Traceback (most recent call last):
...
ValueError: 'transform' is singular (the determinant of its 3x3 part is 0)
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.errors import InputError
from assemblyplan.limits import DEFAULT_LIMITS, Limits, check_coordinate, check_count
from assemblyplan.overlap import NO_OVERLAP, Overlap
from assemblyplan.problem import Assembly, Part, Surface, make_assembly, spatial_part
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "INSTALL_HINT",
    "MESH_SUFFIXES",
    "check_transform",
    "is_mesh",
    "load_mesh_files",
    "load_mesh_folder",
    "mesh_files",
    "mesh_part",
    "read_mesh",
    "validate_mesh",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
PathLike = str | os.PathLike[str]

MESH_SUFFIXES = (".stl", ".obj", ".ply", ".off")
"""The suffixes read as mesh files (compared in lower case)."""

INSTALL_HINT = "reading mesh files needs trimesh: pip install 'assemblyplan[mesh]'"
"""The message of the :class:`ImportError` raised when trimesh is missing."""


def is_mesh(path: PathLike) -> bool:
    """Whether ``path`` names a mesh file by its suffix (``.stl``, ``.obj``, ``.ply``, ``.off``).

    >>> is_mesh("a/B.STL"), is_mesh("a.json")
    (True, False)
    """
    return Path(path).suffix.lower() in MESH_SUFFIXES


def _point(p: Any) -> str:
    """``(x, y, z)`` with short numbers, for messages."""
    return "(" + ", ".join(f"{float(x):.6g}" for x in p) + ")"


# ---------------------------------------------------------------------------------------------
# reading


def read_mesh(
    path: PathLike, *, limits: Limits = DEFAULT_LIMITS, budget: Budget | None = None
) -> tuple[FloatArray, IntArray]:
    """The vertices and triangles of a mesh file, as the file has them.

    Parameters
    ----------
    path : str or os.PathLike
        A regular file (``.stl`` ascii or binary, ``.obj``, ``.ply``, ``.off``); at most
        ``limits.max_bytes``.
    limits : Limits
    budget : Budget or None
        Checked before parsing.

    Returns
    -------
    vertices : (n, 3) float
    faces : (m, 3) int
        Polygons with more than three corners split into triangles; nothing merged or removed
        (an STL file has three vertices per triangle).

    Raises
    ------
    ValueError
        The fault, without the file: no such file, not a regular file, too large, or not
        readable as its format.
    ImportError
        trimesh is not installed (:data:`INSTALL_HINT`).
    """
    p = Path(path)
    kind = p.suffix.lower().lstrip(".")
    if "." + kind not in MESH_SUFFIXES:
        raise ValueError(
            f"not a mesh file: unsupported suffix {p.suffix!r} (read: {', '.join(MESH_SUFFIXES)})"
        )
    data = _read_file(p, limits)
    if kind == "stl" and len(data) >= 84:
        count = int.from_bytes(data[80:84], "little")
        if len(data) == 84 + 50 * count:  # binary: the count is known before parsing
            _check_triangle_count(count, limits)
    if budget is not None:
        budget.check()
    try:
        import trimesh
    except ImportError:
        raise ImportError(INSTALL_HINT) from None
    try:
        mesh = trimesh.load_mesh(io.BytesIO(data), file_type=kind, process=False)
        vertices = np.asarray(mesh.vertices, dtype=np.float64).reshape(-1, 3)
        faces = np.asarray(mesh.faces, dtype=np.int64).reshape(-1, 3)
    except Exception as exc:  # trimesh's parsers raise many kinds for malformed files
        reason = " ".join(str(exc).split()) or type(exc).__name__
        if len(reason) > 120:
            reason = reason[:117] + "..."
        raise ValueError(f"cannot read it as {kind.upper()} ({reason})") from None
    return vertices, faces


def _read_file(p: Path, limits: Limits) -> bytes:
    """The bytes of the regular file ``p`` (``ValueError`` without the file name)."""
    try:
        if not p.exists():
            raise ValueError("no such file")
        if not p.is_file():  # a folder, a device, a pipe: never followed
            what = "a folder" if p.is_dir() else "not a regular file"
            raise ValueError(f"{what}, not a mesh file")
        with p.open("rb") as fh:
            data = fh.read(limits.max_bytes + 1)
    except OSError as exc:
        raise ValueError(f"cannot read ({exc.strerror or exc})") from None
    if len(data) > limits.max_bytes:
        raise ValueError(
            f"the file is larger than the limit of {limits.max_bytes} bytes (max_bytes)"
        )
    return data


# ---------------------------------------------------------------------------------------------
# the transform


def check_transform(matrix: Any, tol: Tolerance = DEFAULT_TOLERANCE) -> FloatArray:
    """A validated 4x4 row-major placement: ``v -> M @ [v, 1]``.

    Parameters
    ----------
    matrix : array_like of shape (4, 4)
        Finite numbers; the last row ``[0, 0, 0, 1]``; the 3x3 part invertible (its
        determinant larger than ``tol.roundoff`` times the cube of its largest entry).
    tol : Tolerance

    Returns
    -------
    (4, 4) float, read-only

    Raises
    ------
    ValueError
        The fault, naming ``'transform'``.

    Examples
    --------
    >>> check_transform([[2, 0, 0, 1], [0, 2, 0, 0], [0, 0, 2, 0], [0, 0, 0, 1]])[0].tolist()
    [2.0, 0.0, 0.0, 1.0]
    >>> check_transform([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    Traceback (most recent call last):
    ...
    ValueError: 'transform' must be 4 rows of 4 numbers (row-major); got shape (3, 3)
    >>> check_transform([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]])
    Traceback (most recent call last):
    ...
    ValueError: 'transform' must end with the row [0, 0, 0, 1]; got [0, 0, 1, 1]
    """
    try:
        m = np.array(matrix, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("'transform' must be 4 rows of 4 numbers (row-major)") from None
    if m.shape != (4, 4):
        raise ValueError(
            f"'transform' must be 4 rows of 4 numbers (row-major); got shape {m.shape}"
        )
    if not np.isfinite(m).all():
        i, j = np.argwhere(~np.isfinite(m))[0]
        raise ValueError(f"'transform' row {i} column {j} is not finite ({m[i, j]!r})")
    if not np.array_equal(m[3], [0.0, 0.0, 0.0, 1.0]):
        row = ", ".join(f"{x:g}" for x in m[3])
        raise ValueError(f"'transform' must end with the row [0, 0, 0, 1]; got [{row}]")
    det = float(np.linalg.det(m[:3, :3]))
    size = float(np.abs(m[:3, :3]).max())
    if not abs(det) > tol.roundoff * size**3:
        raise ValueError(f"'transform' is singular (the determinant of its 3x3 part is {det:.6g})")
    m.setflags(write=False)
    return m


# ---------------------------------------------------------------------------------------------
# validation


def validate_mesh(
    vertices: Any,
    faces: Any,
    transform: Any = None,
    *,
    limits: Limits = DEFAULT_LIMITS,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> tuple[FloatArray, IntArray]:
    """Merge, place and check the surface of one solid (module docstring, steps 2-4).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Indices into ``vertices``; each triangle counter-clockwise seen from outside.
    transform : (4, 4) array_like or None
        Checked by :func:`check_transform`.
    limits : Limits
        ``max_triangles``, ``max_vertices`` (after merging), ``max_coordinate`` (after the
        transform).
    tol : Tolerance
        ``roundoff``: a triangle whose doubled area is at most ``roundoff`` times its longest
        edge squared has zero area (its corners lie on one line), whatever its size; a
        volume at most ``roundoff`` times the cube of the mesh's size is zero.

    Returns
    -------
    vertices : (p, 3) float
        Distinct, each used by a triangle, placed.
    faces : (m, 3) int
        Outward (reversed when the transform mirrors).

    Raises
    ------
    ValueError
        The first fault found, without file or part (they are the caller's).
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces)
    if f.size == 0:
        raise ValueError("no triangles (an empty mesh)")
    if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
        raise ValueError(f"expected (n, 3) vertices and (m, 3) triangles; got {v.shape}, {f.shape}")
    f = f.astype(np.int64)
    _check_triangle_count(len(f), limits)
    if f.min() < 0 or f.max() >= len(v):
        k = int(np.flatnonzero((f < 0).any(axis=1) | (f >= len(v)).any(axis=1))[0])
        raise ValueError(f"triangle {k} refers to a vertex that does not exist ({f[k].tolist()})")
    bad = np.asarray(~np.isfinite(v).all(axis=1), dtype=bool)
    if bad.any():
        used = bad[f].any(axis=1)
        if used.any():
            k = int(np.flatnonzero(used)[0])
            corner = next(c for c in f[k] if bad[c])
            raise ValueError(f"triangle {k} has a vertex that is not finite: {_point(v[corner])}")
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"vertex {i} is not finite: {_point(v[i])}")
    m = None if transform is None else check_transform(transform, tol)
    # 2. exact duplicates merged, unused vertices dropped
    used_ids, f = np.unique(f, return_inverse=True)
    f = f.reshape(-1, 3)
    unique, inverse = np.unique(v[used_ids], axis=0, return_inverse=True)
    f = inverse.reshape(-1)[f]
    if len(unique) > limits.max_vertices:
        raise ValueError(
            f"{len(unique)} distinct vertices; the limit is {limits.max_vertices} (max_vertices)"
        )
    for x in (unique.min(axis=0), unique.max(axis=0)):
        for c in x:  # the file's own coordinates, before the transform
            check_coordinate(float(c), limits, "the mesh")
    # 3. placed
    if m is not None:
        with np.errstate(over="ignore", invalid="ignore"):
            unique = unique @ m[:3, :3].T + m[:3, 3]
        lo, hi = unique.min(axis=0), unique.max(axis=0)
        for c in (*lo, *hi):
            check_coordinate(float(c), limits, "the mesh after its transform")
        if np.linalg.det(m[:3, :3]) < 0:  # a mirror: keep the surface facing outward
            f = f[:, [0, 2, 1]]
    unique.setflags(write=False)
    _check_triangles(unique, f, tol)
    _check_closed(unique, f)
    _check_volume(unique, f, tol)
    f.setflags(write=False)
    return unique, f


def _check_triangle_count(n: int, limits: Limits) -> None:
    if n > limits.max_triangles:
        raise ValueError(f"{n} triangles; the limit is {limits.max_triangles} (max_triangles)")


def _check_triangles(v: FloatArray, f: IntArray, tol: Tolerance) -> None:
    """Zero-area triangles and triangles given twice."""
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    twice_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    longest = np.max([np.sum((b - a) ** 2, 1), np.sum((c - b) ** 2, 1), np.sum((a - c) ** 2, 1)], 0)
    flat = (twice_area <= tol.roundoff * longest) | (longest == 0)
    if flat.any():
        k = int(np.flatnonzero(flat)[0])
        corners = ", ".join(_point(v[i]) for i in f[k])
        raise ValueError(f"triangle {k} has zero area (its corners {corners} lie on one line)")
    key = np.sort(f, axis=1)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    earliest = first[inverse.reshape(-1)]
    repeats = np.flatnonzero(earliest != np.arange(len(f)))
    if len(repeats):  # the first triangle (in file order) that repeats an earlier one
        j = int(repeats[0])
        i = int(earliest[j])
        how = "the same way round" if _cyclic_equal(f[i], f[j]) else "facing opposite ways"
        corners = ", ".join(_point(v[x]) for x in f[i])
        raise ValueError(f"triangles {i} and {j} are the same triangle ({how}; corners {corners})")


def _cyclic_equal(s: IntArray, t: IntArray) -> bool:
    """Whether two triangles list the same corners in the same cyclic order."""
    return any(np.array_equal(np.roll(s, r), t) for r in range(3))


def _check_closed(v: FloatArray, f: IntArray) -> None:
    """Every directed edge must be used as often as its reverse (no hole, one winding)."""
    starts = f.reshape(-1)
    ends = f[:, [1, 2, 0]].reshape(-1)
    owner = np.repeat(np.arange(len(f)), 3)
    lo, hi = np.minimum(starts, ends), np.maximum(starts, ends)
    n = np.int64(len(v))
    keys, inverse = np.unique(lo * n + hi, return_inverse=True)
    sign = np.where(starts < ends, 1, -1)
    balance = np.bincount(inverse, weights=sign, minlength=len(keys))
    uses = np.bincount(inverse, minlength=len(keys))
    unbalanced = balance[inverse] != 0
    if not unbalanced.any():
        return
    odd = unbalanced & (uses[inverse] % 2 == 1)
    if odd.any():  # an edge on one side only: a hole (or a stray triangle)
        e = int(np.flatnonzero(odd)[0])
        raise ValueError(
            f"not closed: the edge from {_point(v[starts[e]])} to {_point(v[ends[e]])} of "
            f"triangle {owner[e]} has no reverse (no triangle on its other side)"
        )
    e = int(np.flatnonzero(unbalanced)[0])  # more uses one way than the other
    same = np.flatnonzero((starts == starts[e]) & (ends == ends[e]))
    other = [int(owner[x]) for x in same if owner[x] != owner[e]]
    also = f" and triangle {other[0]}" if other else ""
    raise ValueError(
        f"inconsistent winding: triangle {owner[e]}{also} both run from "
        f"{_point(v[starts[e]])} to {_point(v[ends[e]])} (one of them is flipped)"
    )


def _check_volume(v: FloatArray, f: IntArray, tol: Tolerance) -> None:
    """The enclosed volume must be positive, and so must each separate surface's unless it
    can be a cavity (inside the bounding box of a surface that faces outward)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    lo, hi = v.min(axis=0), v.max(axis=0)
    size = float(np.linalg.norm(hi - lo))
    centred = v - (lo + hi) / 2  # signed volumes about the middle: less round-off
    a, b, c = centred[f[:, 0]], centred[f[:, 1]], centred[f[:, 2]]
    tet = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    zero = tol.roundoff * size**3
    # separate surfaces: components of the graph of vertices joined by triangle edges
    starts, ends = f.reshape(-1), f[:, [1, 2, 0]].reshape(-1)
    graph = coo_matrix((np.ones(len(starts)), (starts, ends)), shape=(len(v), len(v)))
    count, vertex_label = connected_components(graph.tocsr(), directed=False)
    label = vertex_label[f[:, 0]]
    if count > 1:  # each separate surface: outward, or a cavity
        volume = np.bincount(label, weights=tet, minlength=count)
        corners = [v[f[label == k].reshape(-1)] for k in range(count)]
        boxes = [(c.min(axis=0), c.max(axis=0)) for c in corners]
        for k in range(count):
            if volume[k] > zero:
                continue
            first = int(np.flatnonzero(label == k)[0])
            if volume[k] >= -zero:
                raise ValueError(
                    f"the surface of triangle {first} encloses no volume (volume {volume[k]:.6g})"
                )
            lo_k, hi_k = boxes[k]
            if not any(
                volume[j] > zero and (boxes[j][0] <= lo_k).all() and (hi_k <= boxes[j][1]).all()
                for j in range(count)
                if j != k
            ):
                raise ValueError(
                    f"the surface of triangle {first} faces inward (volume {volume[k]:.6g}) and "
                    "is no cavity (it is inside no outward surface)"
                )
    total = float(tet.sum())
    if total < -zero:
        raise ValueError(
            f"the surface faces inward (volume {total:.6g}): its triangles are wound clockwise "
            "seen from outside"
        )
    if total <= zero:
        raise ValueError(f"the surface encloses no volume (volume {total:.6g})")


# ---------------------------------------------------------------------------------------------
# parts and assemblies


def mesh_part(
    path: PathLike,
    name: str,
    *,
    transform: Any = None,
    where: str | None = None,
    limits: Limits = DEFAULT_LIMITS,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
) -> Part:
    """The spatial part bounded by the mesh in ``path`` (module docstring, steps 1-5).

    Parameters
    ----------
    path : str or os.PathLike
        The mesh file.
    name : str
        The part's name.
    transform : (4, 4) array_like or None
        Its placement (:func:`check_transform`).
    where : str or None
        What every message starts with; default ``"<path>: part '<name>'"``.
    limits : Limits
    tol : Tolerance
        For validation (:func:`validate_mesh`), the decomposition and the pieces.
    budget : Budget or None
        Checked while reading and decomposing (:class:`~assemblyplan.budget.Exhausted`
        propagates).

    Returns
    -------
    Part
        ``dimension`` 3, one convex piece per piece of the decomposition.

    Raises
    ------
    InputError
        Any fault, in one line: ``"<where>: <fault>"``.
    ImportError
        trimesh is not installed.
    """
    prefix = f"{path}: part {name!r}" if where is None else where
    try:
        vertices, faces = read_mesh(path, limits=limits, budget=budget)
        vertices, faces = validate_mesh(vertices, faces, transform, limits=limits, tol=tol)
    except ValueError as exc:
        raise InputError(f"{prefix}: {exc}") from None
    if budget is not None:
        budget.check()
    from assemblyplan.geometry import mesh_solid

    try:
        pieces = mesh_solid.mesh_pieces(vertices, faces, tol=tol, budget=budget)
    except ValueError as exc:
        raise InputError(f"{prefix}: cannot cut the solid into convex pieces: {exc}") from None
    try:
        part = spatial_part(name, convex_pieces=pieces, tol=tol, budget=budget)
    except InputError as exc:  # "part 'A': piece 2: ..."
        fault = str(exc).removeprefix(f"part {name!r}: ")
        raise InputError(f"{prefix}: {fault}") from None
    return replace(part, surface=Surface.of(vertices, faces))


def mesh_files(folder: PathLike) -> list[Path]:
    """The mesh files of a folder (not its subfolders), sorted by part name (the stem).

    Raises
    ------
    InputError
        The folder cannot be listed, holds no mesh file, or an entry with a mesh suffix is
        not a regular file.
    """
    d = Path(folder)
    try:
        entries = sorted(d.iterdir(), key=lambda p: (p.stem, p.name))
    except OSError as exc:
        raise InputError(f"{d}: cannot list the folder ({exc.strerror or exc})") from None
    found = [p for p in entries if is_mesh(p)]
    for p in found:
        if not p.is_file():
            raise InputError(f"{p}: not a regular file (a folder of meshes holds mesh files)")
    if not found:
        raise InputError(f"{d}: no mesh files in the folder (read: {', '.join(MESH_SUFFIXES)})")
    return found


def load_mesh_files(
    paths: Sequence[PathLike],
    *,
    name: str | None = None,
    base: str | None = None,
    source: str | None = None,
    limits: Limits = DEFAULT_LIMITS,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    overlap: float | None = None,
) -> Assembly:
    """The assembly of mesh files, one part per file, named by its stem, in the order given.

    Parameters
    ----------
    paths : sequence of str or os.PathLike
        Mesh files (:data:`MESH_SUFFIXES`); two files with the same stem are refused.
    name : str or None
        The assembly's name; default the stem of a single file, else the name of the folder
        holding the files when they share one, else ``"assembly"``.
    base : str or None
        The part held fixed; default the first.
    source : str or None
        ``Assembly.source`` and the start of assembly-wide messages (overlaps); default the
        folder of several files when they share one, else the first file.
    limits, tol, budget
        As for :func:`mesh_part`; ``max_parts`` bounds the number of files.
    overlap : float or None
        The interpenetration depth every pair may have (paper §6, file units; none when
        ``None``).

    Raises
    ------
    InputError
        The first bad file, in one line naming it (:func:`mesh_part`), a file that is no mesh
        file, a repeated name, a base that is not a part, or parts that overlap.
    """
    files = [Path(p) for p in paths]
    if not files:
        raise InputError("no mesh files given")
    folders = {p.parent for p in files}
    shared = folders.pop() if len(folders) == 1 else None
    if source is not None:
        where = source
    elif len(files) > 1 and shared is not None and str(shared) != ".":
        where = str(shared)
    else:
        where = str(files[0])
    check_count(len(files), limits, "max_parts", where, "mesh files (parts)")
    seen: dict[str, Path] = {}
    for p in files:
        if not is_mesh(p):
            raise InputError(
                f"{p}: not a mesh file (a list of files is read as meshes: "
                f"{', '.join(MESH_SUFFIXES)})"
            )
        if p.stem in seen:
            first = seen[p.stem]
            taken = "is given twice" if first == p else f"is taken by {first}"
            raise InputError(
                f"{p}: the part name {p.stem!r} {taken} (parts are named by the file's stem)"
            )
        seen[p.stem] = p
    if base is not None and base not in seen:
        raise InputError(f"{where}: the base {base!r} is not a part (parts: {', '.join(seen)})")
    parts = []
    for p in files:
        if budget is not None:
            budget.check()
        parts.append(mesh_part(p, p.stem, limits=limits, tol=tol, budget=budget))
    if name is None and len(files) == 1:
        name = files[0].stem
    elif name is None:
        name = (shared if shared is not None else Path()).resolve().name or "assembly"
    allowance = NO_OVERLAP if overlap is None else Overlap(overlap)
    return make_assembly(
        name, 3, parts, base, source=where, overlap=allowance, tol=tol, budget=budget
    )


def load_mesh_folder(
    folder: PathLike,
    *,
    base: str | None = None,
    limits: Limits = DEFAULT_LIMITS,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    overlap: float | None = None,
) -> Assembly:
    """The assembly of every mesh file in ``folder`` (:func:`mesh_files`): one part per
    file, named by its stem, sorted by name; named after the folder; the base is the first
    part unless ``base`` names another. See :func:`load_mesh_files`."""
    d = Path(folder)
    return load_mesh_files(
        mesh_files(d),
        name=d.resolve().name or "assembly",
        base=base,
        source=str(d),
        limits=limits,
        tol=tol,
        budget=budget,
        overlap=overlap,
    )
