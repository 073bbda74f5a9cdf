"""Generate the spatial examples (run from the repository root: python examples/make_spatial.py).

All parts are unions of axis-aligned boxes ``[xmin, ymin, zmin, xmax, ymax, zmax]``.
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).resolve().parent


def write(name: str, parts: list[dict], base: str, expected: dict) -> None:
    doc = {"format": 1, "name": name, "dimension": 3, "base": base, "parts": parts}
    (HERE / f"{name}.json").write_text(json.dumps(doc, indent=1) + "\n")
    (HERE / f"{name}.expected.json").write_text(json.dumps(expected, indent=2) + "\n")


def shell(window: bool) -> list[list[int]]:
    """A 4 x 4 x 4 box with walls 1 thick around a 2 x 2 x 2 cavity; optionally a window."""
    slabs = [
        [0, 0, 0, 4, 4, 1],  # floor
        [0, 0, 3, 4, 4, 4],  # roof
        [0, 0, 1, 1, 4, 3],  # wall x = 0
        [1, 0, 1, 3, 1, 3],  # wall y = 0
        [1, 3, 1, 3, 4, 3],  # wall y = 4
    ]
    if window:  # the wall x = 4 keeps only two posts: a 2 x 2 window onto the cavity
        slabs += [[3, 0, 1, 4, 1, 3], [3, 3, 1, 4, 4, 3]]
    else:
        slabs += [[3, 0, 1, 4, 4, 3]]
    return slabs


def main() -> None:
    cube = [[1, 1, 1, 3, 3, 3]]
    write(
        "shell-closed",
        [{"name": "shell", "boxes": shell(False)}, {"name": "cube", "boxes": cube}],
        "shell",
        {
            "method": "translational",
            "parts": 2,
            "verdict": "interlocked",
            "max_cells_visited": 1,
            "notes": "A cube in the closed cavity of a box: the reduced start D-node is bounded "
            "and has no successor.",
        },
    )
    write(
        "shell-window",
        [{"name": "shell", "boxes": shell(True)}, {"name": "cube", "boxes": cube}],
        "shell",
        {
            "method": "translational",
            "parts": 2,
            "verdict": "disassemblable",
            "moves": 0,
            "notes": "The same box with a 2 x 2 window in one wall: the cube leaves through it.",
        },
    )
    # Fig. 7: a container with four separate slots, open at the top, one box in each
    boxes = [[0, 0, 0, 9, 4, 1], [0, 0, 1, 9, 1, 3], [0, 3, 1, 9, 4, 3]]
    boxes += [[x, 1, 1, x + 1, 3, 3] for x in (0, 2, 4, 6, 8)]
    parts = [{"name": "container", "boxes": boxes}] + [
        {"name": f"box{i + 1}", "boxes": [[x, 1, 1, x + 1, 3, 3]]}
        for i, x in enumerate((1, 3, 5, 7))
    ]
    write(
        "fig7-container",
        parts,
        "container",
        {
            "method": "translational",
            "engine": "dnodes",
            "parts": 5,
            "verdict": "disassemblable",
            "max_cells_visited": 1,
            "max_unboundedness_tests": 4,
            "start_active_pairs": [
                ["container", "box1"],
                ["container", "box2"],
                ["container", "box3"],
                ["container", "box4"],
            ],
            "notes": "The paper's Fig. 7: four boxes in four separate slots of a container. The "
            "reduced initial D-node holds only the four container-box pairs and needs no "
            "successor: its cell is unbounded (a box lifts out); complete disassembly takes one "
            "unboundedness test per box. Without reduction every box-box pair stays in every "
            "D-node.",
        },
    )
    # peg in hole: a block with a square hole along z, a peg sticking out of it
    block = [[0, 0, 0, 1, 3, 2], [2, 0, 0, 3, 3, 2], [1, 0, 0, 2, 1, 2], [1, 2, 0, 2, 3, 2]]
    write(
        "peg-in-hole",
        [{"name": "block", "boxes": block}, {"name": "peg", "boxes": [[1, 1, 0, 2, 2, 3]]}],
        "block",
        {
            "method": "translational",
            "parts": 2,
            "verdict": "disassemblable",
            "moves": 0,
            "notes": "A square peg in a square hole: it can only be pulled out along the hole.",
        },
    )


if __name__ == "__main__":
    main()
