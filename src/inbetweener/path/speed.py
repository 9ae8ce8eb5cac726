"""Speed control along a path, independent of the path: time -> distance -> parameter -> position.

A distance–time curve s(t) comes from any track (every interpolator and easing applies),
from a preset (``ease-in``, ``ease-out``, ``ease-in-out``, with a sinusoidal or a
constant-acceleration-then-cruise profile), or by integrating a velocity track.  A curve that
runs backwards is allowed: the object reverses along the path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..curves.quadrature import gauss_legendre
from ..errors import InputError

PROGRESS = ("distance", "normalized", "parameter")
PRESETS = ("linear", "ease-in", "ease-out", "ease-in-out")
PROFILES = ("sine", "parabolic")


def preset(name: str, duration: float, profile: str = "sine", accel: float = 0.25):
    """Normalized progress p(t) in [0, 1] over [0, duration].

    ``sine``: the sinusoidal ease (ease-in: 1 - cos(πx/2), ease-out: sin(πx/2),
    ease-in-out: (1 - cos πx)/2).  ``parabolic``: constant acceleration for the first
    ``accel`` of the time (and deceleration for the last ``accel``), constant speed between.
    """
    if name not in PRESETS:
        raise InputError(f"unknown speed preset {name!r}; expected one of {', '.join(PRESETS)}")
    if profile not in PROFILES:
        raise InputError(f"unknown speed profile {profile!r}; expected one of {', '.join(PROFILES)}")
    if not duration > 0:
        raise InputError(f"a speed preset needs a positive duration, got {duration}")
    if not 0 < accel <= 0.5:
        raise InputError(f"accel must be in (0, 0.5], got {accel}")
    k1 = accel if name in ("ease-in", "ease-in-out") else 0.0
    k2 = 1 - accel if name in ("ease-out", "ease-in-out") else 1.0
    return Preset(name, float(duration), profile, k1, k2)


@dataclass(frozen=True)
class Preset:
    """A speed preset's normalized progress p(t) (see :func:`preset`); a value, so it pickles."""

    name: str
    duration: float
    profile: str
    k1: float  # the end of the acceleration, as a share of the duration
    k2: float  # the start of the deceleration

    def __call__(self, t):
        name, k1, k2 = self.name, self.k1, self.k2
        x = np.clip(np.asarray(t, dtype=float) / self.duration, 0.0, 1.0)
        if name == "linear":
            return x
        if self.profile == "sine":
            if name == "ease-in":
                return 1 - np.cos(np.pi * x / 2)
            if name == "ease-out":
                return np.sin(np.pi * x / 2)
            return (1 - np.cos(np.pi * x)) / 2
        # constant acceleration to speed v0 over [0, k1], cruise, deceleration over [k2, 1]; area 1
        v0 = 2 / (1 + k2 - k1)
        acc = v0 * x * x / (2 * k1) if k1 > 0 else 0 * x
        cruise = v0 * (k1 / 2 + (x - k1))
        dec = v0 * (k1 / 2 + (k2 - k1) + (x - k2) - (x - k2) ** 2 / (2 * (1 - k2))) if k2 < 1 else cruise
        return np.where(x < k1, acc, np.where(x <= k2, cruise, dec))


@dataclass(frozen=True)
class Scaled:
    """``factor * progress(t)``: a normalized preset as a distance or a parameter."""

    progress: object
    factor: float

    def __call__(self, t):
        return self.progress(t) * self.factor


def integrate_velocity(track, t0: float) -> Integral:
    """s(t) = ∫_{t0}^{t} v, for a velocity track v(t) (10-point Gauss–Legendre per key interval)."""
    knots = np.unique(np.concatenate([[t0], track.times]))
    cum = np.concatenate([[0.0], np.cumsum(gauss_legendre(track, knots[:-1], knots[1:]))])
    return Integral(track, knots, cum, float(cum[np.searchsorted(knots, t0)]))


@dataclass(frozen=True, eq=False)
class Integral:
    """The distance travelled under a velocity track: cumulative integrals at the knots plus the rest."""

    track: object
    knots: np.ndarray
    cum: np.ndarray
    base: float

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        k = np.clip(np.searchsorted(self.knots, t, side="right") - 1, 0, len(self.knots) - 1)
        return self.cum[k] + gauss_legendre(self.track, self.knots[k], t) - self.base


class PathMotion:
    """Where an object is at time t: the chapter's two-step lookup t -> s -> u -> p(u).

    ``progress``: what the speed curve's value means — ``distance`` (along the path),
    ``normalized`` (0 -> 1 of the length) or ``parameter`` (the curve's own u, so equal steps
    are not equal distances).  ``outside``: ``clamp`` distances to [0, length], or ``error``.
    """

    def __init__(self, path, speed, progress: str = "distance", outside: str = "clamp"):
        if progress not in PROGRESS:
            raise InputError(f"unknown progress {progress!r}; expected one of {', '.join(PROGRESS)}", "progress")
        if outside not in ("clamp", "error"):
            raise InputError(f"unknown outside rule {outside!r}; expected 'clamp' or 'error'", "outside")
        self.path, self.speed, self.progress, self.outside = path, speed, progress, outside

    def parameter(self, t) -> np.ndarray:
        value = np.asarray(self.speed(np.asarray(t, dtype=float)), dtype=float)
        if self.progress == "parameter":
            lo, hi = self.path.domain
            return self._check(value, lo, hi, "parameter")
        s = value * self.path.length if self.progress == "normalized" else value
        return self.path.parameter_at(self._check(s, 0.0, self.path.length, "distance"))

    def _check(self, x, lo, hi, what):
        if self.outside == "error" and (np.any(x < lo - 1e-9 * max(1, hi)) or np.any(x > hi + 1e-9 * max(1, hi))):
            raise InputError(
                f"the speed curve leaves the path: {what} {x.min():.6g}..{x.max():.6g} outside [{lo:g}, {hi:g}]"
            )
        return np.clip(x, lo, hi)

    def position(self, t) -> np.ndarray:
        return self.path.point(self.parameter(t))
