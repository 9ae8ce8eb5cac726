"""Objects moving along paths: the position and orientation channels a scene bakes, computed from
time (the speed curve's progress along the curve), not keyed."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..path import frames
from ..path.speed import PathMotion
from .orientation import OrientationChannel
from .protocol import Description, check_order

ORIENTS = ("tangent", "frenet", "rmf")


@dataclass(frozen=True)
class PathChannel:
    """A quantity computed from time along a path (not keyed): ``channel(t)`` -> (..., *value_shape)."""

    fn: Callable
    value_shape: tuple
    kind: str = "value"  # "value" (a position or a heading in degrees) or "orientation"
    path: object = None  # the Curve it moves along
    path_motion: PathMotion | None = None
    discrete: bool = False
    sampled: bool = True

    @property
    def times(self) -> np.ndarray:
        """The times of the speed curve's keys (none for a preset: its start)."""
        return (
            np.asarray(getattr(self.path_motion.speed, "times", [0.0]), dtype=float)
            if self.path_motion
            else np.zeros(1)
        )

    def __call__(self, t, order: int = 0):
        check_order(self, order)
        return self.fn(np.asarray(t, dtype=float))

    def describe(self) -> Description:
        """Not keyed: the path's ``curve`` and ``motion`` (its speed curve), for exporters that move an
        element along a path themselves (CSS's ``offset-path``)."""
        return Description(
            kind=self.kind,
            times=self.times,
            values=None,
            value_shape=tuple(self.value_shape),
            params={"curve": self.path, "motion": self.path_motion},
        )


def path_channels(
    path, motion: PathMotion, orient: str | None, offset_angle: float = 0.0, up=(0.0, 0.0, 1.0), bank_gain: float = 0.0
) -> dict[str, PathChannel]:
    """``position`` and, with ``orient``, ``rotation`` (2-D, degrees) or ``orientation`` (3-D, quaternions)."""
    out = {"position": PathChannel(motion.position, (path.dim,), path=path, path_motion=motion)}
    if orient is None:
        return out
    if orient not in ORIENTS:
        raise InputError(f"unknown orient {orient!r}; expected one of {', '.join(ORIENTS)}", "orient")
    if path.dim == 2:
        if orient != "tangent":
            raise InputError(f"a 2-D path orients by 'tangent' (its heading), not {orient!r}", "orient")

        if bank_gain:
            raise InputError("banking needs a 3-D path", "bank")
        out["rotation"] = PathChannel(Heading(path, motion, offset_angle), (), path=path, path_motion=motion)
        return out
    # 3-D: frames on a dense grid of the path parameter, then slerped at u(t)
    grid = np.linspace(*path.domain, 64 * path.n_segments + 1)
    if orient == "rmf":
        q = frames.rmf(path, grid, up)
    elif orient == "frenet":
        t, n, b = frames.frenet(path, grid)
        q = frames.frame_quaternion(t, n)
    else:  # tangent: body x along the path, body y kept towards 'up'
        q = frames.along_tangent(path, grid, up)
    if bank_gain:
        q = frames.bank(q, frames.signed_curvature(path, grid, up), bank_gain)
    along = OrientationChannel(grid, q, "slerp")
    out["orientation"] = PathChannel(Along(along, motion), (4,), kind="orientation", path=path, path_motion=motion)
    return out


@dataclass(frozen=True)
class Heading:
    """The 2-D heading (degrees) of an object moving along ``path`` under ``motion``."""

    path: object
    motion: PathMotion
    offset_angle: float

    def __call__(self, t):
        return frames.heading(self.path, self.motion.parameter(t), self.offset_angle)


@dataclass(frozen=True)
class Along:
    """An orientation track over the path parameter, followed at the parameter the motion reaches."""

    frames: OrientationChannel
    motion: PathMotion

    def __call__(self, t):
        return self.frames(self.motion.parameter(t))
