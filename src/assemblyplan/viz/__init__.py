"""Pictures of assemblies and plans: snapshots, animations and storyboards (planar for now).

* :func:`animate` writes a plan as ``.gif``, ``.mp4`` or a ``.png`` storyboard
  (:mod:`assemblyplan.viz.animate`);
* :func:`draw_assembly` draws one snapshot on a matplotlib Axes (:mod:`assemblyplan.viz.draw`);
* :mod:`assemblyplan.viz.timeline` turns a plan tree into the segments and frames shown, and
  :mod:`assemblyplan.viz.shapes` a part into the outline drawn (both without matplotlib).

This is a leaf layer (DESIGN.md §3): it imports only ``geometry``, ``problem``, ``plan`` and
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
