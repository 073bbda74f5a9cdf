"""BurrTools puzzle files (``.xmpuzzle``, cube grid): reading them, and writing a plan back.

The format is BurrTools' XML puzzle file, version 2 (BurrTools by Andreas Röver,
https://burrtools.sourceforge.net), as ``docs/formats.md`` describes it:
gzip-compressed (or plain) XML, decoded as UTF-8 with a latin-1 fallback; ``<shapes>`` holds one
``<voxel>`` per shape (ids from 0 in file order; text of ``X*Y*Z`` cells in the order
``i = x + X*(y + Y*z)``, ``_`` empty, ``#`` filled, ``+`` optional, a filled cell optionally
followed by a colour number); a ``<problem>`` lists shapes with copy counts (the pieces, numbered
from 0 in file order) and groups; a ``<solution>`` places every piece with ``x y z t`` (voxel
``v`` of the shape lands at ``R[t] @ (v - hotspot) + (x, y, z)``, ``R`` in
:mod:`assemblyplan.io.burr_orientations`) and may store the disassembly as a ``<separation>``
tree (or only its state counts, ``<separationInfo>``).

Reading gives plain frozen values (:class:`Puzzle`, :class:`Shape`, :class:`Problem`,
:class:`Piece`, :class:`Solution`, :class:`Placement`, :class:`Separation`); every fault of a file
is an :class:`~assemblyplan.errors.InputError` whose message starts with the file and names the
shape, problem, solution or piece and the fault. :func:`solution_assembly` turns a stored solution
into a 3D :class:`~assemblyplan.problem.Assembly` of unit-voxel boxes (merged by
:func:`voxel_boxes`); :func:`separation_from_plan` turns a plan tree of
:class:`~assemblyplan.plans.PlanNode` into BurrTools' binary separation tree, and
:func:`write_xmpuzzle` stores it in a copy of the original file.

The package's modules, each importing only those before it:

- :mod:`~assemblyplan.io.xmpuzzle.model`: the frozen values;
- :mod:`~assemblyplan.io.xmpuzzle.read`: parsing a file into them, and its faults;
- :mod:`~assemblyplan.io.xmpuzzle.separation`: disassembly trees (move counts, level strings,
  ``<separationInfo>``, replay checks);
- :mod:`~assemblyplan.io.xmpuzzle.assembly`: the 3D assembly of a stored solution, part names;
- :mod:`~assemblyplan.io.xmpuzzle.write`: a plan as a separation tree, written into a copy.

Every name is importable from :mod:`assemblyplan.io.xmpuzzle` itself.

Conventions chosen here:

- Indices of problems, solutions, shapes and pieces are 0-based, in file order.
- Part names (:func:`piece_names`) follow BurrTools' display: a shape without a name is called
  ``S<id + 1>`` (BurrTools shows shape 0 as "S1"); a shape with one copy in the problem gives its
  name to the part, otherwise copies are ``<name>-1``, ``<name>-2``, ...
- An old-style unplaced piece (orientation 255) reads as unplaced, like the newer ``x``.
- A piece range ``min``..``max`` gives ``max`` pieces, and a solution may leave some unplaced
  (:func:`unplaced_pieces`; ``solution_assembly(..., skip_unplaced=True)`` leaves them out). A
  solution without ``<assembly>`` (only ``<separationInfo>``) is read but cannot be assembled:
  neither tree says where the pieces are.
- Nested ``<group group count/>`` entries give the first ``count`` copies of the shape to the
  first group, the next ones to the next group; the remaining copies are in group 0 (none).
- :func:`level_string` joins the numbers with ``.`` exactly as BurrTools' ``movesText`` does:
  moves of the node (states - 1), then the left subtree's string, then the removed subtree's,
  each subtree only when it contains a node with more than two states.
- :func:`write_xmpuzzle` writes gzip, in the encoding the source file was read with.

Examples
--------
>>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle, solution_assembly
>>> text = '''<?xml version="1.0"?>
... <puzzle version="2"><gridType type="0"/><shapes>
...   <voxel x="2" y="1" z="1" name="Base" type="0">##</voxel>
...   <voxel x="1" y="1" z="1" type="0">#2</voxel>
...   <voxel x="3" y="1" z="1" name="Result" type="0">###</voxel>
... </shapes><problems><problem name="P"><shapes>
...   <shape id="0" count="1"/><shape id="1" count="1"/>
... </shapes><result id="2"/><solutions><solution>
...   <assembly>0 0 0 0 2 0 0 0</assembly>
...   <separation><pieces count="2">0 1</pieces>
...     <state><dx>0 2</dx><dy>0 0</dy><dz>0 0</dz></state>
...     <state><dx>0 20002</dx><dy>0 0</dy><dz>0 0</dz></state></separation>
... </solution></solutions></problem></problems></puzzle>'''
>>> puzzle = parse_xmpuzzle(text, "two.xmpuzzle")
>>> [(s.id, s.name, s.cells.tolist()) for s in puzzle.shapes[:2]]
[(0, 'Base', [[0, 0, 0], [1, 0, 0]]), (1, '', [[0, 0, 0]])]
>>> puzzle.problems[0].solutions[0].placements
(Placement(x=0, y=0, z=0, t=0), Placement(x=2, y=0, z=0, t=0))
>>> asm = solution_assembly(puzzle)
>>> asm.name, asm.names, asm.base
('two problem 0 solution 0', ('Base', 'S2'), 'Base')
>>> level_string(puzzle.problems[0].solutions[0].separation)
'1'

A grid other than cubes is refused:

>>> parse_xmpuzzle(text.replace('type="0"/>', 'type="3"/>'), "r.xmpuzzle")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: r.xmpuzzle: unsupported grid: gridType 3 (rhombic dodecahedra); \
only the cube grid (type 0) is read
"""

from __future__ import annotations

from assemblyplan.io.xmpuzzle.assembly import (
    part_positions,
    piece_names,
    placed_cells,
    puzzle_assemblies,
    solution_assembly,
    unplaced_pieces,
    voxel_boxes,
)
from assemblyplan.io.xmpuzzle.model import (
    FREED,
    Piece,
    Placement,
    Problem,
    Puzzle,
    Separation,
    Shape,
    Solution,
)
from assemblyplan.io.xmpuzzle.model import IntArray as IntArray
from assemblyplan.io.xmpuzzle.read import UNPLACED_OLD as UNPLACED_OLD
from assemblyplan.io.xmpuzzle.read import parse_xmpuzzle, read_xmpuzzle
from assemblyplan.io.xmpuzzle.separation import (
    first_separation_moves,
    level_string,
    separation_faults,
    separation_info,
)
from assemblyplan.io.xmpuzzle.write import (
    REMOVAL_SHIFT,
    separation_from_plan,
    separation_xml,
    write_xmpuzzle,
)

__all__ = [
    "FREED",
    "REMOVAL_SHIFT",
    "Piece",
    "Placement",
    "Problem",
    "Puzzle",
    "Separation",
    "Shape",
    "Solution",
    "first_separation_moves",
    "level_string",
    "parse_xmpuzzle",
    "part_positions",
    "piece_names",
    "placed_cells",
    "puzzle_assemblies",
    "read_xmpuzzle",
    "separation_faults",
    "separation_from_plan",
    "separation_info",
    "separation_xml",
    "solution_assembly",
    "unplaced_pieces",
    "voxel_boxes",
    "write_xmpuzzle",
]
