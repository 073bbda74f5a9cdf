"""Connected components of the small interaction graphs the split strategies read (§5.3).

The graphs of :mod:`assemblyplan.planners.decouple` and :mod:`assemblyplan.planners.peel` have
one node per part (at most a few dozen) and are asked the same question many times: which
groups do the parts fall into when some of them are held out? A breadth-first walk answers it
in microseconds; importing a general graph library would cost a third of a second of every
command's time budget, before any answer.

Examples
--------
>>> from assemblyplan.planners.components import components
>>> graph = {"A": {"B"}, "B": {"A", "C"}, "C": {"B"}, "D": set()}
>>> components("ABCD", graph)
[['A', 'B', 'C'], ['D']]
>>> components("ABCD", graph, removed={"B"})  # B is an articulation part of A-B-C
[['A'], ['C'], ['D']]
"""

from __future__ import annotations

from collections import deque
from collections.abc import Collection, Iterable, Mapping

__all__ = ["components"]


def components(
    nodes: Iterable[str],
    graph: Mapping[str, Collection[str]],
    removed: Collection[str] = (),
) -> list[list[str]]:
    """The connected components of ``graph`` without the ``removed`` nodes.

    Parameters
    ----------
    nodes : iterable of str
        The nodes, in the order the components and their members are listed in.
    graph : mapping of str to collection of str
        Each node's neighbours (symmetric; nodes missing from it have none).
    removed : collection of str
        Nodes left out, with their edges.

    Returns
    -------
    list of list of str
        Components in the order of their first node; members in ``nodes`` order.
    """
    order = [n for n in nodes if n not in removed]
    rank = {n: i for i, n in enumerate(order)}
    seen: set[str] = set()
    out: list[list[str]] = []
    for start in order:
        if start in seen:
            continue
        seen.add(start)
        comp, queue = [start], deque([start])
        while queue:
            for nxt in graph.get(queue.popleft(), ()):
                if nxt in rank and nxt not in seen:
                    seen.add(nxt)
                    comp.append(nxt)
                    queue.append(nxt)
        out.append(sorted(comp, key=rank.__getitem__))
    return out
