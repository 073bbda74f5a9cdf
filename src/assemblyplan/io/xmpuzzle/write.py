"""Writing a plan back: a plan tree as a BurrTools separation, stored in a copy of the file.

:func:`separation_from_plan` turns a plan tree of :class:`~assemblyplan.plans.PlanNode` (for
:func:`~assemblyplan.io.xmpuzzle.assembly.solution_assembly`'s assembly) into BurrTools' binary
separation tree, snapping the plan's positions to whole voxels within ``tol.integral`` of a
:class:`~assemblyplan.tolerance.Tolerance`; :func:`separation_xml` gives its ``<separation>``
element, and :func:`write_xmpuzzle` stores it in a copy of the original file, gzip-compressed,
in the encoding the source file was read with.

Examples
--------
>>> from assemblyplan.io.xmpuzzle.model import Separation
>>> from assemblyplan.io.xmpuzzle.write import separation_xml
>>> sep = Separation((0, 1), [[[0, 0, 0], [0, 0, 1]], [[0, 0, 0], [0, 0, 20001]]])
>>> [s.find("dz").text for s in separation_xml(sep).iter("state")]
['0 1', '0 20001']
"""

from __future__ import annotations

import gzip
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.io.assembly_json import PathLike, read_source
from assemblyplan.io.xmpuzzle.assembly import get_solution, piece_names, problem_label
from assemblyplan.io.xmpuzzle.model import IntArray, Puzzle, Separation, fail
from assemblyplan.io.xmpuzzle.read import decode_text, parse_xmpuzzle
from assemblyplan.io.xmpuzzle.separation import separation_faults
from assemblyplan.plans import PlanNode
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "REMOVAL_SHIFT",
    "separation_from_plan",
    "separation_xml",
    "write_xmpuzzle",
]

REMOVAL_SHIFT = 20000
"""How far :func:`separation_from_plan` moves freed pieces along their escape axis (BurrTools'
current value; older files use 30000)."""


# ---------------------------------------------------------------------------------------------
# plan tree -> separation tree


def _not_representable(message: str) -> ValueError:
    return ValueError(f"plan not representable in BurrTools moves: {message}")


def _whole(values: NDArray[np.float64], what: str, tol: Tolerance) -> IntArray:
    """``values`` rounded to integers, each within ``tol.integral`` of its integer."""
    rounded = np.rint(values)
    if not np.all(np.isfinite(values)) or np.max(np.abs(values - rounded), initial=0.0) > (
        tol.integral
    ):
        raise _not_representable(f"{what} are not whole voxel units")
    return rounded.astype(np.int64)


class _Export:
    """The fixed data of one export: name -> piece index and placement position, tolerance."""

    def __init__(
        self, index: Mapping[str, int], positions: Mapping[int, IntArray], tol: Tolerance
    ) -> None:
        self.index = index
        self.positions = positions
        self.tol = tol

    def node(self, node: PlanNode, where: str) -> Separation:
        unknown = [n for n in node.parts if n not in self.index]
        if unknown:
            raise InputError(f"{where}: names parts {unknown} that the solution does not place")
        names = sorted(node.parts, key=lambda n: self.index[n])
        base = np.array([self.positions[self.index[n]] for n in names], dtype=np.float64)
        if not node.path:
            raise InputError(f"{where}: the path has no waypoint")
        way = []
        for k, w in enumerate(node.path):
            try:
                offsets = np.array([w[n] for n in names], dtype=np.float64)
            except KeyError as exc:
                raise InputError(f"{where}.path[{k}] has no offset for {exc}") from None
            if offsets.shape != base.shape:
                raise InputError(f"{where}.path[{k}]: offsets must be 3D vectors")
            way.append(_whole(base + offsets, f"{where}.path[{k}] positions", self.tol))
        states = [way[0]]
        for k in range(1, len(way)):
            d = way[k] - way[k - 1]
            vectors = np.unique(d, axis=0)
            if len(vectors) == 1:
                continue  # the parts move together: no relative motion
            if len(vectors) > 2:
                raise _not_representable(
                    f"{where}.path[{k - 1}] -> [{k}] moves {len(vectors)} groups at once"
                )
            zero = [v for v in vectors if not v.any()]
            anchor = zero[0] if zero else d[0]
            rel = d - anchor
            step = next(v for v in np.unique(rel, axis=0) if v.any())
            if np.count_nonzero(step) != 1:
                raise _not_representable(
                    f"{where}.path[{k - 1}] -> [{k}] moves by {step.tolist()}, not along one axis"
                )
            states.append(states[-1] + rel)
        if node.escape is None:
            raise _not_representable(f"{where}: the parts {list(node.parts)} are stuck")
        groups = node.groups()
        if len(groups) < 2:
            raise _not_representable(f"{where}: the escape separates nothing")
        velocity = {}
        for g in groups:
            v = np.array(node.escape[g[0]], dtype=np.float64)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise InputError(f"{where}.escape[{g[0]!r}] must be a finite 3D vector")
            velocity[g[0]] = v
        still = [g for g in groups if np.max(np.abs(velocity[g[0]])) <= self.tol.integral]
        first = names[0]
        anchor_group = still[0] if still else next(g for g in groups if first in g)
        others = [g for g in groups if g is not anchor_group]
        children = {frozenset(c.parts): (i, c) for i, c in enumerate(node.children)}
        for key, (i, _) in children.items():
            if not any(key == frozenset(g) for g in groups):
                raise InputError(f"{where}.children[{i}]: its parts are not one escape group")

        def sub(group: list[str]) -> Separation | None:
            if len(group) == 1:
                return None
            found = children.get(frozenset(group))
            if found is None:
                return None  # a group that stays together
            return self.node(found[1], f"{where}.children[{found[0]}]")

        def chain(members: list[str], states: list[IntArray], rest: list[list[str]]) -> Separation:
            group = rest[0]
            w = velocity[group[0]] - velocity[anchor_group[0]]
            axis = int(np.argmax(np.abs(w)))
            mask = np.array([n in group for n in members])
            final = states[-1].copy()
            final[mask, axis] += REMOVAL_SHIFT * int(np.sign(w[axis]))
            if len(rest) == 1:
                left = sub(anchor_group)
            else:
                kept = [n for n in members if n not in group]
                left = chain(kept, [states[-1][~mask]], rest[1:])
            return Separation(
                tuple(self.index[n] for n in members), np.array([*states, final]), sub(group), left
            )

        return chain(names, states, others)


def separation_from_plan(
    puzzle: Puzzle,
    problem: int,
    solution: int,
    tree: PlanNode,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> Separation:
    """BurrTools' separation tree of a plan for :func:`solution_assembly`'s assembly.

    A state holds every listed piece's placement position plus its offset on the plan's path.
    Each path segment must move one group of parts by a whole number of voxels along one axis
    relative to the rest (a segment in which all parts move together adds no state). At the end
    of a node's path the escape groups leave one at a time: the group of zero velocity (else the
    one holding the node's first piece) is what is "left"; every other group, in the order of
    :meth:`~assemblyplan.plans.PlanNode.groups`, is "removed" in turn by shifting it
    :data:`REMOVAL_SHIFT` along the dominant axis of its velocity relative to the left group (the
    lowest axis on a tie; a voxel plan escapes along one axis anyway),
    the remaining groups nesting as "left" nodes of two states. A child of the plan node becomes
    the subtree of its group; single pieces and groups without a child get no subtree.

    Parameters
    ----------
    puzzle : Puzzle
    problem, solution : int
    tree : PlanNode
        Its root lists every placed piece by its :func:`piece_names` name; offsets are in voxel
        units.
    tol : Tolerance
        ``tol.integral``: a position within it of a whole number of voxels is that number, and
        a group whose escape velocity components are all within it of 0 stands still.

    Returns
    -------
    Separation
        Checked with :func:`separation_faults`.

    Raises
    ------
    InputError
        The plan names parts the solution does not place, or leaves placed ones out.
    ValueError
        ``"plan not representable in BurrTools moves: ..."``: a segment that moves several
        groups, or one group not along an axis or by a fraction of a voxel, or a stuck node.

    Examples
    --------
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes>'
    ...     '<problems><problem><shapes><shape id="0" count="2"/></shapes><solutions>'
    ...     '<solution><assembly>0 0 0 0 1 0 0 0</assembly></solution></solutions></problem>'
    ...     '</problems></puzzle>')
    >>> node = PlanNode(("S1-1", "S1-2"), ({"S1-1": (0, 0, 0), "S1-2": (0, 0, 0)},),
    ...                 {"S1-1": (0, 0, 0), "S1-2": (1, 0, 0)})
    >>> sep = separation_from_plan(p, 0, 0, node)
    >>> sep.pieces, sep.states.tolist()
    ((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [20001, 0, 0]]])
    >>> diagonal = PlanNode(node.parts, ({"S1-1": (0, 0, 0), "S1-2": (0, 0, 0)},
    ...                                  {"S1-1": (0, 0, 0), "S1-2": (0.5, 0, 0)}), node.escape)
    >>> separation_from_plan(p, 0, 0, diagonal)
    Traceback (most recent call last):
    ...
    ValueError: plan not representable in BurrTools moves: tree.path[1] positions are not whole \
voxel units

    A coarser ``tol.integral`` snaps that half voxel (to the even neighbour, 2):

    >>> coarse = separation_from_plan(p, 0, 0, diagonal, tol=Tolerance(integral=0.5))
    >>> coarse.states[:, 1, 0].tolist()
    [1, 2, 20002]
    """
    _, sol = get_solution(puzzle, problem, solution)
    names = piece_names(puzzle, problem)
    index = {names[i]: i for i, p in enumerate(sol.placements) if p is not None}
    positions = {
        i: np.array(p.position, dtype=np.int64)
        for i, p in enumerate(sol.placements)
        if p is not None
    }
    missing = [n for n in index if n not in tree.parts]
    if missing:
        raise InputError(f"tree: leaves out the placed parts {missing}")
    sep = _Export(index, positions, tol).node(tree, "tree")
    faults = separation_faults(sep, "tree")
    if faults:
        raise _not_representable("; ".join(faults))
    return sep


# ---------------------------------------------------------------------------------------------
# separation tree -> XML, file


def _ints_text(values: Any) -> str:
    return " ".join(str(int(v)) for v in values)


def _element(sep: Separation, kind: str | None) -> ET.Element:
    elem = ET.Element("separation", {} if kind is None else {"type": kind})
    listed = ET.SubElement(elem, "pieces", {"count": str(len(sep.pieces))})
    listed.text = _ints_text(sep.pieces)
    for state in sep.states:
        s = ET.SubElement(elem, "state")
        for axis, tag in enumerate(("dx", "dy", "dz")):
            ET.SubElement(s, tag).text = _ints_text(state[:, axis])
    if sep.removed is not None:
        elem.append(_element(sep.removed, "removed"))
    if sep.left is not None:
        elem.append(_element(sep.left, "left"))
    return elem


def separation_xml(sep: Separation) -> ET.Element:
    """The ``<separation>`` element of a tree, as BurrTools writes it (removed before left).

    Examples
    --------
    >>> sep = Separation((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [20001, 0, 0]]])
    >>> ET.tostring(separation_xml(sep), encoding="unicode")  # doctest: +NORMALIZE_WHITESPACE
    '<separation><pieces count="2">0 1</pieces><state><dx>0 1</dx><dy>0 0</dy><dz>0 0</dz>\
</state><state><dx>0 20001</dx><dy>0 0</dy><dz>0 0</dz></state></separation>'
    """
    return _element(sep, None)


def write_xmpuzzle(
    src_path: PathLike, dst_path: PathLike, problem: int, solution: int, sep: Separation
) -> None:
    """Copy a puzzle file with ``sep`` stored as the disassembly of one solution.

    The original XML is kept; in ``<solution>`` number ``solution`` of ``<problem>`` number
    ``problem``, a stored ``<separation>`` or ``<separationInfo>`` is replaced by ``sep``
    (placed after ``<assembly>``). The copy is gzip-compressed, in the encoding the source was
    read with (UTF-8, else latin-1). ``dst_path`` may be ``src_path``.

    Raises
    ------
    InputError
        The source cannot be read or parsed, has no such problem or solution, ``sep`` does not
        list exactly the solution's placed pieces or does not replay
        (:func:`separation_faults`), or the copy cannot be written.
    """
    source = str(src_path)
    data = read_source(src_path)
    puzzle = parse_xmpuzzle(data, source)
    prob, sol = get_solution(puzzle, problem, solution)
    where = f"{problem_label(puzzle, prob)}: solution {solution}"
    placed = {i for i, p in enumerate(sol.placements) if p is not None}
    if set(sep.pieces) != placed:
        raise fail(
            where,
            f"the separation lists pieces {sorted(sep.pieces)}; the placed pieces are "
            f"{sorted(placed)}",
        )
    faults = separation_faults(sep)
    if faults:
        raise fail(where, f"the separation does not replay: {'; '.join(faults)}")
    root, encoding = decode_text(data, source)
    problems = root.find("problems")
    assert problems is not None  # get_solution found the problem
    prob_elem = problems.findall("problem")[problem]
    solutions = prob_elem.find("solutions")
    assert solutions is not None
    sol_elem = solutions.findall("solution")[solution]
    for tag in ("separation", "separationInfo"):
        for old in sol_elem.findall(tag):
            sol_elem.remove(old)
    elem = separation_xml(sep)
    children = list(sol_elem)
    assembly = sol_elem.find("assembly")
    at = children.index(assembly) + 1 if assembly is not None else len(children)
    ET.indent(elem, space="  ", level=5)
    elem.tail = assembly.tail if assembly is not None else None
    sol_elem.insert(at, elem)
    text = '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    data = gzip.compress(text.encode(encoding, errors="xmlcharrefreplace"), mtime=0)
    try:
        Path(dst_path).write_bytes(data)
    except OSError as exc:
        raise InputError(f"{dst_path}: cannot write ({exc.strerror or exc})") from None
