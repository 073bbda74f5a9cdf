"""Constraints: geometry compiled into labelled half-space rows.

The planners see only what this layer produces: rows over the assembly's velocity or
configuration coordinates, each remembering the pair of parts it came from.
"""
