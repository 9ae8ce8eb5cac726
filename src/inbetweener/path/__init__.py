"""Path animation: spline paths, exact arc length, speed curves and orientation along the path."""

from .arclength import ArcLength, ArcLengthTable
from .chain import Arc, SegmentChain
from .curve import Curve

__all__ = ["Arc", "ArcLength", "ArcLengthTable", "Curve", "SegmentChain"]
