"""Types of the compiled group-move search (``movekernel.c``)."""

from collections.abc import Callable, Sequence
from typing import Any

Record = tuple[
    int,
    list[int],
    int,
    int,
    bytes | None,
    int,
    list[int] | None,
    int,
    int,
    int,
    bytes | None,
    float,
]
"""One subassembly of :meth:`Frame.disassemble`: ``(parent, parts, base, status, path, moves,
members, e, expanded, frontier, states, seconds)``."""

class Frame:
    def __init__(
        self,
        *,
        k: int,
        D: int,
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
    ) -> None: ...
    def search(
        self,
        base: int,
        start: Any,
        accept: Callable[[list[int], int], bool] | None,
        tick: Callable[[int, int], int],
        parts: Sequence[int] | None = ...,
        collide: bool = ...,
    ) -> dict[str, Any]: ...
    def disassemble(
        self,
        base: int,
        start: Any,
        allowed: Sequence[Sequence[int]],
        tick: Callable[[int, int], int],
        go: Callable[[], bool],
        limit: int,
    ) -> list[Record]: ...
    def distances(self, positions: Any, /) -> bytes: ...

def groups(k: int, base: int, push: Any, /) -> bytes: ...
