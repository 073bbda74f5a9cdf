"""Groups of parts that move together: equal velocities, up to a tolerance.

A separating direction gives every part a velocity; parts whose velocities agree form a group
that comes apart from the others as one rigid body. The base's group is the one at rest.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.planners.groups import velocity_groups
>>> v = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1e-12], [0.0, 2.0]])
>>> velocity_groups(v, base=0)
[[0], [1, 2], [3]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["velocity_groups"]


def velocity_groups(
    v: NDArray[np.float64], base: int, tol: Tolerance = DEFAULT_TOLERANCE
) -> list[list[int]]:
    """Parts of equal velocity (``(k, D)`` array ``v``); the base's group (velocity 0) first.

    Parameters
    ----------
    v : (k, D) float array
        One velocity per part.
    base : int
        The fixed part; parts at rest join its group.
    tol : Tolerance
        Velocities closer than ``tol.group``, relative to the fastest part, are one group.

    Returns
    -------
    list of list of int
        Nonempty groups; within a group, parts in index order.
    """
    speed = float(np.abs(v).max(initial=0.0))
    reps: list[NDArray[np.float64]] = [np.zeros(v.shape[1])]
    members: list[list[int]] = [[]]
    for idx in range(len(v)):
        if idx == base:
            members[0].append(idx)
            continue
        for g, rep in enumerate(reps):
            if float(np.abs(v[idx] - rep).max()) <= tol.group * speed:
                members[g].append(idx)
                break
        else:
            reps.append(v[idx].copy())
            members.append([idx])
    return [m for m in members if m]
