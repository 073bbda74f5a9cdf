"""Constraints: geometry compiled into labelled half-space rows (DESIGN.md §2, §3).

The planners see only what this layer produces: rows over the assembly's velocity or
configuration coordinates, each remembering the pair of parts it came from.
"""
