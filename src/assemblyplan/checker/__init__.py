"""Independent verification of disassembly plans in 2D and 3D.

The verifier re-checks a plan (``docs/formats.md``, "Plan files") from the input geometry alone: it
never uses the
constraint or planner code (``docs/design.md``, "The house as it stands": it imports only geometry,
problem, plan, tolerance
and errors). It checks that

- the plan belongs to the assembly: ``plan.assembly``'s :func:`fingerprint`, the root's parts,
  the names in ``plan.stuck`` (:mod:`~assemblyplan.checker.walk`);
- the tree is well formed and every straight-line step of every node, escapes included, is
  free of collisions: the swept region of each moving piece overlaps no other part by more
  than the contact tolerance (:mod:`~assemblyplan.checker.walk`, with the kernels
  :mod:`~assemblyplan.checker.planar`, triangles and shapely, and
  :mod:`~assemblyplan.checker.spatial`, convex polytopes and separating axes); for 3D parts
  that keep the triangle surface they were read from (mesh parts), every step is swept
  against the two surfaces as well, a cross-check that does not trust their convex pieces
  (:mod:`~assemblyplan.checker.surface`: surfaces alone miss flush coincident overlaps,
  coincident faces defeat one of them alone, so both must pass);
- the verdict agrees with the tree, and every negative claim (parts claimed interlocked) is
  re-checked by the plan's certificate when it has one (:mod:`~assemblyplan.checker.claims`).

Its thresholds come from the one :class:`~assemblyplan.tolerance.Tolerance`
(:class:`VerifyTolerance`).

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plans import Plan, PlanNode
>>> from assemblyplan.checker import fingerprint, verify
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> start = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
>>> tree = PlanNode(("A", "B"), (start,), {"A": (0.0, 0.0), "B": (1.0, 0.0)})
>>> record = {"name": "two", "parts": ["A", "B"], "fingerprint": fingerprint(asm)}
>>> verify(asm, Plan("disassemblable", tree, assembly=record)).summary()
'the plan holds (2 steps checked)'
>>> other = make_assembly("other", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                    planar_part("B", [[1, 0], [3, 0], [3, 1], [1, 1]])])
>>> report = verify(other, Plan("disassemblable", tree, assembly=record))
>>> report.ok, report.failures[0].startswith("the plan was made for another assembly")
(False, True)
"""

from __future__ import annotations

from assemblyplan.checker.fingerprint import fingerprint
from assemblyplan.checker.planar import part_triangles
from assemblyplan.checker.spatial import swept_depth
from assemblyplan.checker.surface import surface_depth, swept_triangle_depths
from assemblyplan.checker.thresholds import VerifyTolerance
from assemblyplan.checker.walk import VerifyReport, clear_time, verify

__all__ = [
    "VerifyReport",
    "VerifyTolerance",
    "clear_time",
    "fingerprint",
    "part_triangles",
    "surface_depth",
    "swept_depth",
    "swept_triangle_depths",
    "verify",
]
