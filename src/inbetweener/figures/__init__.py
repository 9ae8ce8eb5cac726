"""Figures drawn with matplotlib (the only place it is imported): curves, rotations, paths, morphs
and tracked keys, each written as a PNG file."""
