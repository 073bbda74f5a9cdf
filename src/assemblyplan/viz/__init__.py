"""Pictures of assemblies and plans: snapshots, animations and storyboards, planar and 3D.

* :func:`animate` writes a plan as ``.gif``, ``.mp4`` or a ``.png`` storyboard
  (:mod:`assemblyplan.viz.animate`);
* :func:`draw_assembly` draws one snapshot on a matplotlib Axes (:mod:`assemblyplan.viz.draw`
  for planar assemblies, :mod:`assemblyplan.viz.draw3d` for 3D ones on an mplot3d Axes);
* :mod:`assemblyplan.viz.timeline` turns a plan tree (of any dimension) into the segments and
  frames shown, the base held fixed and removed parts put aside at the places of
  :func:`assemblyplan.viz.layout.layout` (a pure function of the plan and the parts' bounds,
  for any view), :mod:`assemblyplan.viz.shapes` a planar part into the outline drawn and
  :mod:`assemblyplan.viz.solids` a 3D part into its boundary faces (a mesh part's from its
  surface, simplified for large meshes by :mod:`assemblyplan.viz.mesh_faces`; all without
  matplotlib).

This is a leaf layer (``docs/design.md``, "The house as it stands"): it imports only ``geometry``,
``problem``, ``plan`` and
``errors``. matplotlib and Pillow are optional (``pip install 'assemblyplan[viz]'``) and are
imported only when a picture is made, so importing this package is cheap.

Examples
--------
>>> from assemblyplan import viz
>>> sorted(viz.__all__)
['animate', 'draw_assembly']
"""

from __future__ import annotations

from assemblyplan.viz.animate import animate
from assemblyplan.viz.draw import draw_assembly

__all__ = ["animate", "draw_assembly"]
