"""Geometry: polygons, convex pieces and their decomposition, Minkowski obstacles, direction cones.

Pure functions on numpy arrays; shapely for polygon predicates. Knows nothing of planners.
"""
