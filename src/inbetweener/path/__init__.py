"""Path animation: spline paths, exact arc length, speed curves and orientation along the path."""

from .arclength import ArcLength, ArcLengthTable
from .curve import Arc, Path

__all__ = ["Arc", "ArcLength", "ArcLengthTable", "Path"]
