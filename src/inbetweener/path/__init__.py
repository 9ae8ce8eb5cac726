"""Path animation: spline paths, exact arc length, speed curves and orientation along the path."""

from .arclength import ArcLength, ArcLengthTable
from .curve import Curve
from .segments import Arc, Segments

__all__ = ["Arc", "ArcLength", "ArcLengthTable", "Curve", "Segments"]
