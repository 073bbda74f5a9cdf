"""Types of the compiled group-move search (``movekernel.c``)."""

from collections.abc import Callable
from typing import Any

def search(
    *,
    k: int,
    D: int,
    base: int,
    exact: bool,
    eps: float,
    key_step: float,
    small_steps: int,
    lo: Any,
    hi: Any,
    pi: Any,
    pj: Any,
    pstart: Any,
    pcount: Any,
    start: Any,
    accept: Callable[[list[int], int], bool] | None,
    tick: Callable[[int, int], int],
    collide: bool = ...,
) -> dict[str, Any]: ...
def distances(
    k: int,
    D: int,
    eps: float,
    lo: Any,
    hi: Any,
    pi: Any,
    pj: Any,
    pstart: Any,
    pcount: Any,
    positions: Any,
    /,
) -> bytes: ...
def groups(k: int, base: int, push: Any, /) -> bytes: ...
