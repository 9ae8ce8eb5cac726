"""Orientation: quaternion algebra, conversions between every representation, interpolation.

Quaternions are (w, x, y, z); see :mod:`.quaternion` and :mod:`.convert` for the conventions.
"""

from .convert import (
    GimbalLockWarning,
    from_axis_angle,
    from_euler,
    from_heading_pitch_bank,
    from_matrix,
    from_rotvec,
    from_two_vectors,
    look_at,
    parse_sequence,
    reparameterize,
    to_axis_angle,
    to_euler,
    to_heading_pitch_bank,
    to_matrix,
    to_matrix4,
    to_rotvec,
)
from .interpolate import bezier, bspline_segment, catmull_rom, euler_lerp, matrix_lerp, nlerp, slerp, squad_controls
from .interpolate import squad as squad_segment
from .quaternion import (
    IDENTITY,
    add,
    angle_between,
    canonicalize,
    conjugate,
    dot,
    exp,
    from_xyzw,
    inverse,
    log,
    mean,
    mul,
    norm,
    normalize,
    power,
    rotate,
    scale,
    to_xyzw,
)
from .track import OrientationTrack


def squad(times, quats) -> OrientationTrack:
    """``squad(times, quats)(t)``: Shoemake's spline through the keys, as an OrientationTrack."""
    return OrientationTrack(times, quats, "squad")


__all__ = [
    "GimbalLockWarning",
    "IDENTITY",
    "OrientationTrack",
    "add",
    "angle_between",
    "bezier",
    "bspline_segment",
    "canonicalize",
    "catmull_rom",
    "conjugate",
    "dot",
    "euler_lerp",
    "exp",
    "from_axis_angle",
    "from_euler",
    "from_heading_pitch_bank",
    "from_matrix",
    "from_rotvec",
    "from_two_vectors",
    "from_xyzw",
    "inverse",
    "log",
    "look_at",
    "matrix_lerp",
    "mean",
    "mul",
    "nlerp",
    "norm",
    "normalize",
    "parse_sequence",
    "power",
    "reparameterize",
    "rotate",
    "scale",
    "slerp",
    "squad",
    "squad_controls",
    "squad_segment",
    "to_axis_angle",
    "to_euler",
    "to_heading_pitch_bank",
    "to_matrix",
    "to_matrix4",
    "to_rotvec",
    "to_xyzw",
]
