"""Interpolating and approximating curves over keys: pure functions on arrays.

Every scheme except Blender-style Bézier segments reduces to power coefficients of a
cubic per segment (:mod:`.piecewise`), evaluated by one kernel.
"""
