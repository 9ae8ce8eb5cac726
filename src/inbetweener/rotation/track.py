"""Orientation tracks: quaternion keys at times, interpolated without flips.

``OrientationTrack(times, quats, interpolation="slerp")(t) -> (..., 4)`` unit quaternions
(w, x, y, z).  Keys are canonicalized into one hemisphere first (each key's sign chosen
nearest its predecessor), so no segment takes the long way round, and the result's sign
follows the curve continuously in time — baked samples have no sign jumps.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..channels.protocol import check_order
from ..channels.segments import SegmentEasing, finite_times, segment_coordinates, with_nan
from ..curves.piecewise import hermite_coeffs, horner, horner_du
from ..errors import InputError
from ..track import CYCLIC, Key, Track, extrapolation_pair, map_cyclic_time
from . import convert, kernels
from . import interpolate as it
from . import quaternion as qt

MODES = (
    "slerp",
    "nlerp",
    "squad",
    "catmull-rom",
    "kochanek-bartels",
    "bspline",
    "expmap",
    "euler",
    "matrix",
    "step",
    "cubic",
)


class OrientationTrack:
    """Quaternion keys and an interpolation mode (see :data:`MODES`).

    * ``slerp``/``nlerp``: per segment; ``squad``: Shoemake's C1 spline through the keys;
    * ``catmull-rom``: uniform, by slerp pyramids; ``kochanek-bartels``: TCB tangents
      (``tension``, ``continuity``, ``bias``, one value or one per key) on quaternion Bézier
      segments; ``bspline``: the C2 cumulative B-spline
      (Kim, Kim and Shin 1995), ``bspline_fit`` ``"approximating"`` or ``"interpolating"``;
    * ``expmap``: rotation vectors relative to the first key, interpolated as a Catmull-Rom
      track (or ``rotvecs`` given by the caller, for keys that spin more than half a turn);
    * ``euler`` (per-angle, order ``euler_order``) and ``matrix`` (per-element, then the nearest
      rotation): the naive schemes, for comparison;
    * ``step``: each key held until the next; ``cubic``: glTF's CUBICSPLINE (Appendix C), a Hermite
      cubic on the quaternion's components through the keys as given (not sign-canonicalized), with
      ``tangents`` (in, out) per key in dq/dt, normalized after.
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
        extrapolation="constant",
        spins=None,
        tangents=None,
        tension=0.0,
        continuity=0.0,
        bias=0.0,
    ):
        if interpolation not in MODES:
            raise InputError(
                f"unknown orientation interpolation {interpolation!r}; expected one of {', '.join(MODES)}",
                "interpolation",
            )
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
        self.raw = q / qt.norm(q)[:, None]  # the keys' signs as given: a cubic's tangents refer to them
        self.keys = qt.canonicalize(self.raw)
        self.value_shape = (4,)  # baked as (w, x, y, z)
        self.discrete = False
        self.extrapolation = extrapolation_pair(extrapolation)
        self.spins = None if spins is None else np.asarray(spins, dtype=float)  # the keyed turns, as given
        self._spins = None
        if spins is not None and t.size > 1:
            v = np.asarray(spins, dtype=float)
            if v.shape != (t.size - 1, 3):
                raise InputError(
                    f"expected one spin (rotation vector or NaNs) per segment, got shape {list(v.shape)}", "spins"
                )
            keyed = ~np.isnan(v).any(axis=1)
            if keyed.any():
                turns = np.linalg.norm(np.nan_to_num(v), axis=1)
                if interpolation != "slerp" and np.any(turns[keyed] > np.pi + 1e-9):
                    raise InputError(
                        f"keys turn {np.degrees(turns.max()):.4g}° in one segment; only 'slerp' follows turns of more "
                        "than half a revolution as keyed",
                        "interpolation",
                    )
                if interpolation == "slerp":
                    self._spins = (keyed, np.nan_to_num(v))
        self.interpolation = interpolation
        self.tangents = None
        if interpolation == "cubic":
            d = np.zeros((2, t.size, 4)) if tangents is None else np.asarray(tangents, dtype=float)
            if d.shape != (2, t.size, 4) or not np.all(np.isfinite(d)):
                raise InputError(f"expected (in, out) tangents of 4 numbers per key, got shape {list(d.shape)}", "keys")
            self.tangents = d
            dt = np.diff(t)[:, None]  # each segment's Hermite cubic, built once: (in, out) tangents are per time
            self._cubic_coeffs = hermite_coeffs(self.raw[:-1], self.raw[1:], dt * d[1][:-1], dt * d[0][1:])
        elif tangents is not None:
            raise InputError("tangents apply to the 'cubic' interpolation", "interpolation")
        self.bspline_fit = bspline_fit
        n = t.size
        if eases is not None and len(eases) != max(n - 1, 0):
            raise InputError(f"expected one ease per segment ({n - 1}), got {len(eases)}", "eases")
        self._easing = SegmentEasing(
            list(eases or []), np.diff(t), paths=[f"keys[{i}].ease" for i in range(max(n - 1, 0))]
        )
        self._cyclic = False
        if n == 1:
            return
        q = self.keys
        if interpolation == "slerp":
            self._slerp = kernels.SlerpSegments(q[:-1], q[1:])
        elif interpolation == "squad":
            self._controls = it.squad_controls(self.keys)
            self._slerp = kernels.SlerpSegments(q[:-1], q[1:])
            c = self._controls
            self._slerp_controls = kernels.SlerpSegments(c[:-1], c[1:])
        elif interpolation == "catmull-rom":
            self._ext = it.reflect_ends(self.keys)
        elif interpolation == "kochanek-bartels":
            self._kb = it.kochanek_bartels_controls(self.keys, tension, continuity, bias)
        elif interpolation == "bspline":
            if bspline_fit not in ("approximating", "interpolating"):
                raise InputError(
                    f"unknown bspline fit {bspline_fit!r}; expected 'approximating' or 'interpolating'", "bspline"
                )
            ctrl = it.bspline_control_points(self.keys) if bspline_fit == "interpolating" else self.keys
            self._ext = it.reflect_ends(ctrl)
            self._bspline = kernels.BsplineSegments(self._ext)
        elif interpolation == "expmap":
            self._ref = self.keys[0]
            v = (
                np.asarray(rotvecs, dtype=float)
                if rotvecs is not None
                else _continuous_rotvecs(qt.mul(qt.conjugate(self._ref), self.keys))
            )
            self._rotvec_track = Track([Key(float(a), b) for a, b in zip(t, v)], "catmull-rom")
        elif interpolation == "euler":
            convert.parse_sequence(euler_order)
            self._order = euler_order
            e = convert.to_euler(self.keys, euler_order)
            self._euler = e[:1] + np.concatenate(
                [np.zeros((1, 3)), np.cumsum(convert.wrap_angle(np.diff(e, axis=0)), axis=0)]
            )
        elif interpolation == "matrix":
            self._matrices = convert.to_matrix(self.keys)
        self._cyclic = any(m in CYCLIC for m in self.extrapolation)
        self._lap = qt.mul(self.keys[-1], qt.conjugate(self.keys[0]))  # the turn of one whole lap
        self._end_omega = (np.zeros(3), np.zeros(3))
        if "linear" in self.extrapolation:
            self._end_omega = tuple(self._omega_inside(np.array([end]))[0] for end in (t[0], t[-1]))

    kind = "orientation"

    def __call__(self, times, order: int = 0) -> np.ndarray:
        """Unit quaternions (w, x, y, z) at ``times``, (..., 4); ``order=1``: the angular velocity, (..., 3)."""
        check_order(self, order, 1)
        times, bad = finite_times(times, self.times[0], self.times[-1], self.extrapolation)
        if order == 1:
            return with_nan(self.angular_velocity(times), bad)
        return with_nan(self._orientations(times), bad)

    def _orientations(self, times) -> np.ndarray:
        t = np.asarray(times, dtype=float)
        shape = t.shape
        t = t.reshape(-1)
        x = self.times
        tm, cycles, _ = map_cyclic_time(t, x[0], x[-1], self.extrapolation) if self._cyclic else (t, None, None)
        out = self._evaluate(np.clip(tm, x[0], x[-1]))
        if isinstance(out, list):  # component arrays from a kernel
            out = np.stack(out, axis=-1)
        if cycles is not None:  # each lap on, turned once more by the whole curve's turn
            out = qt.mul(qt.power(self._lap, cycles), out)
        for side, mask in ((0, t < x[0]), (1, t > x[-1])):
            if self.extrapolation[side] == "linear" and mask.any():
                end = x[0] if side == 0 else x[-1]
                w = self._end_omega[side]
                out[mask] = qt.mul(qt.exp(np.outer(t[mask] - end, w) / 2), self.keys[0 if side == 0 else -1])
        return out.reshape(shape + (4,))

    def _segments(self, t: np.ndarray):
        """Segment index and (eased) local parameter of each time inside the keys."""
        i, u = segment_coordinates(self.times, t)
        return i, self._easing.eased(i, u)[0]

    def _evaluate(self, t: np.ndarray) -> np.ndarray:
        if self.times.size == 1:
            return np.broadcast_to(self.keys[0], t.shape + (4,)).copy()
        i, u = self._segments(t)
        q, mode = self.keys, self.interpolation
        if mode == "slerp":
            out = self._slerp(i, u)
            if self._spins is not None:  # keyed multi-turn segments: exp(u v / 2) q_i, unreduced
                keyed, v = self._spins
                m = keyed[i]
                if m.any():
                    out = np.stack(out, axis=-1)
                    out[m] = qt.mul(qt.exp(u[m, None] * v[i[m]] / 2), q[i[m]])
            return out
        if mode == "nlerp":
            return it.nlerp(q[i], q[i + 1], u)
        if mode == "step":
            return np.where((u >= 1)[:, None], q[np.minimum(i + 1, len(q) - 1)], q[i])
        if mode == "cubic":
            return self._cubic(i, u)
        if mode == "squad":
            return kernels.slerp4(self._slerp(i, u), self._slerp_controls(i, u), 2 * u * (1 - u))
        if mode == "catmull-rom":
            e = self._ext
            return it.catmull_rom(e[i], e[i + 1], e[i + 2], e[i + 3], u)
        if mode == "bspline":
            return self._bspline(i, u)
        if mode == "kochanek-bartels":
            after, before = self._kb
            return it.bezier(np.stack([q[i], after[i], before[i + 1], q[i + 1]]), u)
        if mode == "expmap":
            tt = self.times[i] + u * (self.times[i + 1] - self.times[i])
            out = qt.mul(self._ref, convert.from_rotvec(self._rotvec_track(tt)))
        elif mode == "euler":
            e = self._euler
            out = convert.from_euler(it.euler_lerp(e[i], e[i + 1], u), self._order)
        else:
            m = self._matrices
            out = convert.from_matrix(it.matrix_lerp(m[i], m[i + 1], u, orthonormalize=True))
        # these schemes leave the quaternion's sign free: keep it on the keys' side, continuous
        return np.where((qt.dot(out, q[i]) < 0)[..., None], -out, out)

    def _cubic(self, i: np.ndarray, u: np.ndarray, slope: bool = False):
        """glTF's cubic spline: p(u) = h00 v_k + h10 Δt b_k + h01 v_k+1 + h11 Δt a_k+1, then p / |p|;
        ``slope``: also dp/du."""
        p = horner(self._cubic_coeffs, i, u)
        size = np.linalg.norm(p, axis=-1, keepdims=True)
        if not slope:
            return p / size
        dp = horner_du(self._cubic_coeffs, i, u)
        return p / size, dp / size - p * (np.einsum("ij,ij->i", p, dp)[:, None] / size**3)

    def angular_velocity(self, times) -> np.ndarray:
        """World-frame angular velocity ω = 2 (dq/dt) q* (rad per time unit), (..., 3).

        Exact for every scheme but one: analytic for slerp (constant per segment), nlerp, the
        B-spline (product rule over its three exponential factors), expmap (the left Jacobian
        of the exponential map) and euler; a complex step (exact to rounding) through the slerp
        pyramids of squad, catmull-rom and kochanek-bartels; the naive matrix scheme, whose SVD
        projection is not analytic, by a fourth-order central difference.  Easing enters by the
        chain rule (its slope by central differences).
        """
        t = np.asarray(times, dtype=float)
        shape = t.shape
        t = t.reshape(-1)
        x = self.times
        if x.size == 1:
            return np.zeros(shape + (3,))
        tm, cycles, sign = map_cyclic_time(t, x[0], x[-1], self.extrapolation) if self._cyclic else (t, None, None)
        out = self._omega_inside(np.clip(tm, x[0], x[-1]))
        if sign is not None:
            out *= sign[:, None]
        if cycles is not None:
            out = qt.rotate(qt.power(self._lap, cycles), out)
        for side, mask in ((0, t < x[0]), (1, t > x[-1])):
            if mask.any() and self.extrapolation[side] not in CYCLIC:
                out[mask] = self._end_omega[side] if self.extrapolation[side] == "linear" else 0.0
        return out.reshape(shape + (3,))

    def _omega_inside(self, t: np.ndarray) -> np.ndarray:
        """Angular velocity inside the key range, differentiated exactly (see the scheme list)."""
        x = self.times
        i, u = segment_coordinates(x, t)
        u, du = self._easing.eased(i, u, slope=True)
        rate = (du / np.diff(x)[i])[:, None]  # d(eased u)/dt
        q, mode = self.keys, self.interpolation
        if mode == "slerp":  # constant turn per segment
            w = 2 * qt.log(qt.mul(q[1:], qt.conjugate(q[:-1])))
            if self._spins is not None:
                keyed, v = self._spins
                w = np.where(keyed[:, None], v, w)
            return w[i] * rate
        if mode == "bspline":
            return self._bspline.omega(i, u) * rate
        if mode == "nlerp":
            n = (1 - u)[:, None] * q[i] + u[:, None] * q[i + 1]
            dn = q[i + 1] - q[i]
            size = np.linalg.norm(n, axis=-1, keepdims=True)
            dq = dn / size - n * (np.einsum("ij,ij->i", n, dn)[:, None] / size**3)
            return 2 * qt.mul(dq, qt.conjugate(n / size))[:, 1:] * rate
        if mode == "expmap":
            tt = x[i] + u * (x[i + 1] - x[i])
            v = self._rotvec_track(tt)
            dv = self._rotvec_track.derivative(tt) * du[:, None]
            return qt.rotate(self._ref, _left_jacobian(v, dv))
        if mode == "euler":
            return self._euler_omega(i, u) * rate
        if mode == "step":
            return np.zeros((t.size, 3))
        if mode == "cubic":
            q, dq = self._cubic(i, u, slope=True)
            return 2 * qt.mul(dq, qt.conjugate(q))[:, 1:] * rate
        if mode in ("squad", "catmull-rom", "kochanek-bartels"):  # complex step: exact to rounding
            h = 1e-20
            qc = self._generic(i, u + 1j * h)
            dq, qr = qc.imag / h, qc.real
            return 2 * qt.mul(dq, qt.conjugate(qr))[:, 1:] * rate
        # matrix: the SVD projection is not analytic; a fourth-order central difference
        lo, hi = x[i], x[i + 1]
        hh = 1e-3 * (hi - lo)
        tc = np.clip(t, lo + 2 * hh, hi - 2 * hh)
        q0 = self._inside(tc)
        qs = [self._inside(tc + k * hh) for k in (-2, -1, 1, 2)]
        qs = [np.where((qt.dot(a, q0) < 0)[..., None], -a, a) for a in qs]
        dq = (qs[0] - 8 * qs[1] + 8 * qs[2] - qs[3]) / (12 * hh[:, None])
        return 2 * qt.mul(dq, qt.conjugate(q0))[..., 1:]

    def _generic(self, i: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The segment schemes built from slerps, on possibly complex u (for complex steps)."""
        q, mode = self.keys, self.interpolation
        if mode == "squad":
            c = self._controls
            return it.squad(q[i], q[i + 1], c[i], c[i + 1], u)
        if mode == "catmull-rom":
            e = self._ext
            return it.catmull_rom(e[i], e[i + 1], e[i + 2], e[i + 3], u)
        after, before = self._kb
        return it.bezier(np.stack([q[i], after[i], before[i + 1], q[i + 1]]), u)

    def _euler_omega(self, i: np.ndarray, u: np.ndarray) -> np.ndarray:
        """ω per unit u of per-angle interpolation: each angle's rate about its axis, carried
        by the rotations composed after it (intrinsic: before it in the product)."""
        axes, intrinsic = convert.parse_sequence(self._order)
        e = self._euler[i] + u[:, None] * (self._euler[i + 1] - self._euler[i])
        rates = self._euler[i + 1] - self._euler[i]
        elem = [convert.elementary(ax, e[:, k]) for k, ax in enumerate(axes)]
        out = np.zeros((u.size, 3))
        order = range(3) if intrinsic else range(2, -1, -1)
        carrier = np.broadcast_to(qt.IDENTITY, (u.size, 4))
        for k in order:
            out += rates[:, k, None] * qt.rotate(carrier, np.eye(3)[axes[k]])
            carrier = qt.mul(carrier, elem[k])
        return out

    def _inside(self, t: np.ndarray) -> np.ndarray:
        out = self._evaluate(t)
        return np.stack(out, axis=-1) if isinstance(out, list) else out


def _left_jacobian(v: np.ndarray, dv: np.ndarray) -> np.ndarray:
    """J_l(v) dv: the world angular velocity of exp([v]×) as v moves at dv (exact, stable at 0)."""
    a = np.linalg.norm(v, axis=-1, keepdims=True)
    small = a < 1e-5
    safe = np.where(small, 1.0, a)
    c1 = np.where(small, 0.5 - a * a / 24, (1 - np.cos(a)) / safe**2)
    c2 = np.where(small, 1 / 6 - a * a / 120, (a - np.sin(a)) / safe**3)
    vx = np.cross(v, dv)
    return dv + c1 * vx + c2 * np.cross(v, vx)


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
