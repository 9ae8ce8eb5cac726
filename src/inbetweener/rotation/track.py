"""Orientation tracks: quaternion keys at times, interpolated without flips.

``OrientationTrack(times, quats, interpolation="slerp")(t) -> (..., 4)`` unit quaternions
(w, x, y, z), canonical (w >= 0).  Keys are canonicalized into one hemisphere first, so no
segment takes the long way round.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..easing import easing as _easing
from ..errors import InputError
from ..track import Key, Track
from . import convert
from . import interpolate as it
from . import kernels
from . import quaternion as qt

MODES = ("slerp", "nlerp", "squad", "catmull-rom", "bspline", "expmap", "euler", "matrix")


class OrientationTrack:
    """Quaternion keys and an interpolation mode (see :data:`MODES`).

    * ``slerp``/``nlerp``: per segment; ``squad``: Shoemake's C1 spline through the keys;
    * ``catmull-rom``: uniform, by slerp pyramids; ``bspline``: the C2 cumulative B-spline
      (Kim, Kim and Shin 1995), ``bspline_fit`` ``"approximating"`` or ``"interpolating"``;
    * ``expmap``: rotation vectors relative to the first key, interpolated as a Catmull-Rom
      track (or ``rotvecs`` given by the caller, for keys that spin more than half a turn);
    * ``euler`` (per-angle, order ``euler_order``) and ``matrix`` (per-element, then the nearest
      rotation): the naive schemes, for comparison.
    ``eases`` optionally gives one easing string (or None) per segment.
    """

    def __init__(
        self,
        times: Sequence[float],
        quats,
        interpolation: str = "slerp",
        *,
        eases: Sequence[str | None] | None = None,
        bspline_fit: str = "approximating",
        euler_order: str = "YXZ",
        rotvecs=None,
    ):
        if interpolation not in MODES:
            raise InputError(f"unknown orientation interpolation {interpolation!r}; expected one of {', '.join(MODES)}", "interpolation")
        t = np.asarray(times, dtype=float)
        if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
            raise InputError("orientation key times must be a non-empty list of finite numbers", "keys")
        if np.any(np.diff(t) <= 0):
            i = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1
            raise InputError(f"key times must increase strictly, but {t[i]:g} follows {t[i - 1]:g}", f"keys[{i}].t")
        q = qt.as_quat(quats, "key quaternion")
        if q.shape != (t.size, 4):
            raise InputError(f"expected {t.size} quaternions, got shape {list(q.shape)}", "keys")
        self.times = t
        self.keys = qt.canonicalize(q / qt.norm(q)[:, None])
        self.interpolation = interpolation
        self.bspline_fit = bspline_fit
        n = t.size
        if eases is not None and len(eases) != max(n - 1, 0):
            raise InputError(f"expected one ease per segment ({n - 1}), got {len(eases)}", "eases")
        self._eases = [None if e in (None, "linear") else _easing(e, duration=float(t[i + 1] - t[i])) for i, e in enumerate(eases or [])]
        if n == 1:
            return
        q = self.keys
        if interpolation == "slerp":
            self._slerp = kernels.SlerpSegments(q[:-1], q[1:])
        if interpolation == "squad":
            self._controls = it.squad_controls(self.keys)
            self._slerp = kernels.SlerpSegments(q[:-1], q[1:])
            c = self._controls
            self._slerp_controls = kernels.SlerpSegments(c[:-1], c[1:])
        elif interpolation == "catmull-rom":
            self._ext = it.reflect_ends(self.keys)
        elif interpolation == "bspline":
            if bspline_fit not in ("approximating", "interpolating"):
                raise InputError(f"unknown bspline fit {bspline_fit!r}; expected 'approximating' or 'interpolating'", "bspline")
            ctrl = it.bspline_control_points(self.keys) if bspline_fit == "interpolating" else self.keys
            self._ext = it.reflect_ends(ctrl)
            self._bspline = kernels.BsplineSegments(self._ext)
        elif interpolation == "expmap":
            self._ref = self.keys[0]
            v = np.asarray(rotvecs, dtype=float) if rotvecs is not None else _continuous_rotvecs(qt.mul(qt.conjugate(self._ref), self.keys))
            self._rotvec_track = Track([Key(float(a), b) for a, b in zip(t, v)], "catmull-rom")
        elif interpolation == "euler":
            convert.parse_sequence(euler_order)
            self._order = euler_order
            e = convert.to_euler(self.keys, euler_order)
            self._euler = e[:1] + np.concatenate([np.zeros((1, 3)), np.cumsum(_wrap(np.diff(e, axis=0)), axis=0)])
        elif interpolation == "matrix":
            self._matrices = convert.to_matrix(self.keys)

    def __call__(self, times) -> np.ndarray:
        t = np.asarray(times, dtype=float)
        shape = t.shape
        out = self._evaluate(t.reshape(-1))
        if isinstance(out, list):  # component arrays from a kernel
            sign = np.where(out[0] < 0, -1.0, 1.0)
            out = np.stack([c * sign for c in out], axis=-1)
        else:
            out = np.where(out[..., :1] < 0, -out, out)
        return out.reshape(shape + (4,))

    def _segments(self, t: np.ndarray):
        x = self.times
        s = np.interp(t, x, np.arange(x.size, dtype=float))
        i = np.minimum(s.astype(np.intp), x.size - 2)
        u = s - i
        if self._eases and any(e is not None for e in self._eases):
            u = u.copy()
            for k, e in enumerate(self._eases):
                if e is not None:
                    m = i == k
                    u[m] = e(u[m])
        return i, u

    def _evaluate(self, t: np.ndarray) -> np.ndarray:
        if self.times.size == 1:
            return np.broadcast_to(self.keys[0], t.shape + (4,)).copy()
        i, u = self._segments(t)
        q, mode = self.keys, self.interpolation
        if mode == "slerp":
            return self._slerp(i, u)
        if mode == "nlerp":
            return it.nlerp(q[i], q[i + 1], u)
        if mode == "squad":
            return kernels.slerp4(self._slerp(i, u), self._slerp_controls(i, u), 2 * u * (1 - u))
        if mode == "catmull-rom":
            e = self._ext
            return it.catmull_rom(e[i], e[i + 1], e[i + 2], e[i + 3], u)
        if mode == "bspline":
            return self._bspline(i, u)
        if mode == "expmap":
            tt = self.times[i] + u * (self.times[i + 1] - self.times[i])
            return qt.mul(self._ref, convert.from_rotvec(self._rotvec_track(tt)))
        if mode == "euler":
            e = self._euler
            return convert.from_euler(it.euler_lerp(e[i], e[i + 1], u), self._order)
        m = self._matrices
        return convert.from_matrix(it.matrix_lerp(m[i], m[i + 1], u, orthonormalize=True))

    def angular_velocity(self, times) -> np.ndarray:
        """World-frame angular velocity ω = 2 (dq/dt) q* (rad per time unit), (..., 3).

        Slerp is differentiated analytically (constant ω per segment times the ease's slope);
        the other schemes by a fourth-order central difference inside each segment.
        """
        t = np.asarray(times, dtype=float)
        shape = t.shape
        t = t.reshape(-1)
        x = self.times
        if x.size == 1:
            return np.zeros(shape + (3,))
        if self.interpolation == "slerp" and not any(e is not None for e in self._eases):
            s = np.interp(t, x, np.arange(x.size, dtype=float))
            i = np.minimum(s.astype(np.intp), x.size - 2)
            rel = it._shorter(self.keys[:-1], self.keys[1:])
            w = 2 * qt.log(qt.mul(rel, qt.conjugate(self.keys[:-1]))) / np.diff(x)[:, None]
            out = w[i]
            out[(t < x[0]) | (t > x[-1])] = 0.0
            return out.reshape(shape + (3,))
        i = np.clip(np.searchsorted(x, t, side="right") - 1, 0, x.size - 2)
        lo, hi = x[i], x[i + 1]
        h = 1e-3 * (hi - lo)
        tc = np.clip(t, lo + 2 * h, hi - 2 * h)  # stay inside the segment: one-sided at keys
        q = [self(tc + k * h) for k in (-2, -1, 1, 2)]
        q0 = self(tc)
        q = [np.where((qt.dot(a, q0) < 0)[..., None], -a, a) for a in q]
        dq = (q[0] - 8 * q[1] + 8 * q[2] - q[3]) / (12 * h[:, None])
        out = 2 * qt.mul(dq, qt.conjugate(q0))[..., 1:]
        out[(t < x[0]) | (t > x[-1])] = 0.0
        return out.reshape(shape + (3,))


def _wrap(a):
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def _continuous_rotvecs(q: np.ndarray) -> np.ndarray:
    """Rotation vectors of a sequence, each the equivalent (v + 2πk·axis) nearest its predecessor."""
    v = convert.to_rotvec(q)
    out = v.copy()
    for k in range(1, len(v)):  # over keys, not samples
        a = np.linalg.norm(v[k])
        if a < 1e-12:
            continue
        axis = v[k] / a
        cands = [(a + 2 * np.pi * m) * axis for m in range(-2, 3)] + [(a - 2 * np.pi) * axis]
        out[k] = min(cands, key=lambda c: np.linalg.norm(c - out[k - 1]))
    return out
