"""The built-in orientation interpolation modes, each registered once with its fields and its segments.

A mode's ``build(track)`` returns its :class:`OrientationSegments`: ``segments(i, u)`` the unit quaternions
(w, x, y, z) of segments i at local parameters u (already eased), and ``segments.omega(i, u)`` the
world angular velocity per unit of u, which the channel turns into one per unit of time.  The math
lives in :mod:`inbetweener.rotation`; here each scheme is wired to it once.

* ``slerp``/``nlerp``: per segment; ``squad``: Shoemake's C1 spline through the keys;
* ``catmull-rom``: uniform, by slerp pyramids; ``kochanek-bartels``: TCB tangents (``tension``,
  ``continuity``, ``bias``) on quaternion Bézier segments; ``bspline``: the C2 cumulative B-spline
  (Kim, Kim and Shin 1995), ``approximating`` or ``interpolating``;
* ``expmap``: rotation vectors relative to the first key, interpolated as a Catmull-Rom track;
* ``euler`` (per angle, in the track's Euler ``order``) and ``matrix`` (per element, then the
  nearest rotation): the naive schemes, for comparison;
* ``step``: each key held until the next; ``cubic``: glTF's CUBICSPLINE (Appendix C), a Hermite
  cubic on the quaternion's components through the keys as given (not sign-canonicalized), with
  ``in_tangent``/``out_tangent`` per key in dq/dt, normalized after.
"""

from __future__ import annotations

import numpy as np

from ...values import BsplineFit, Number, NumberArray, Quaternion
from ..registry import Field, Interpolator, register

_H = 1e-3  # of u: the step of the fourth-order central difference for schemes with no exact rate


class OrientationSegments:
    """The segments of an orientation track: ``self(i, u) -> (N, 4)`` and ``omega(i, u) -> (N, 3)``
    (world angular velocity per unit of u; by default a fourth-order central difference in u)."""

    def __call__(self, i: np.ndarray, u: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def omega(self, i: np.ndarray, u: np.ndarray) -> np.ndarray:
        from ...rotation import quaternion as qt

        uc = np.clip(u, 2 * _H, 1 - 2 * _H)
        q0 = self(i, uc)
        qs = [self(i, uc + k * _H) for k in (-2, -1, 1, 2)]
        qs = [np.where((qt.dot(a, q0) < 0)[..., None], -a, a) for a in qs]
        dq = (qs[0] - 8 * qs[1] + 8 * qs[2] - qs[3]) / (12 * _H)
        return 2 * qt.mul(dq, qt.conjugate(q0))[..., 1:]


class _ComplexStep(OrientationSegments):
    """Schemes built from slerps, which take complex u: their rate by a complex step, exact to rounding."""

    def omega(self, i, u):
        from ...rotation import quaternion as qt

        h = 1e-20
        qc = self._complex(i, u + 1j * h)
        dq, qr = qc.imag / h, qc.real
        return 2 * qt.mul(dq, qt.conjugate(qr))[:, 1:]


def _stacked(out) -> np.ndarray:
    return np.stack(out, axis=-1) if isinstance(out, list) else out


class _Slerp(OrientationSegments):
    def __init__(self, tr):
        from ...rotation import kernels
        from ...rotation import quaternion as qt

        q = tr.keys
        self.q = q
        self.kernel = kernels.SlerpSegments(q[:-1], q[1:])
        self.turn = 2 * qt.log(qt.mul(q[1:], qt.conjugate(q[:-1])))  # each segment's constant turn
        self.spins = None
        if tr.spins is not None:  # keyed multi-turn segments: exp(u v / 2) q_i, unreduced
            keyed = ~np.isnan(tr.spins).any(axis=1)
            if keyed.any():
                self.spins = (keyed, np.nan_to_num(tr.spins))
                self.turn = np.where(keyed[:, None], self.spins[1], self.turn)

    def __call__(self, i, u):
        out = self.kernel(i, u)
        if self.spins is not None:
            from ...rotation import quaternion as qt

            keyed, v = self.spins
            m = keyed[i]
            if m.any():
                out = np.stack(out, axis=-1)
                out[m] = qt.mul(qt.exp(u[m, None] * v[i[m]] / 2), self.q[i[m]])
        return _stacked(out)

    def omega(self, i, u):
        return self.turn[i]


class _Nlerp(OrientationSegments):
    def __init__(self, tr):
        self.q = tr.keys

    def __call__(self, i, u):
        from ...rotation import interpolate as it

        return it.nlerp(self.q[i], self.q[i + 1], u)

    def omega(self, i, u):
        from ...rotation import quaternion as qt

        q = self.q
        n = (1 - u)[:, None] * q[i] + u[:, None] * q[i + 1]
        dn = q[i + 1] - q[i]
        size = np.linalg.norm(n, axis=-1, keepdims=True)
        dq = dn / size - n * (np.einsum("ij,ij->i", n, dn)[:, None] / size**3)
        return 2 * qt.mul(dq, qt.conjugate(n / size))[:, 1:]


class _Step(OrientationSegments):
    def __init__(self, tr):
        self.q = tr.keys

    def __call__(self, i, u):
        q = self.q
        return np.where((u >= 1)[:, None], q[np.minimum(i + 1, len(q) - 1)], q[i])

    def omega(self, i, u):
        return np.zeros((len(u), 3))


class _Cubic(OrientationSegments):
    """glTF's cubic spline: p(u) = h00 v_k + h10 Δt b_k + h01 v_k+1 + h11 Δt a_k+1, then p / |p|."""

    def __init__(self, tr):
        from ...curves.piecewise import hermite_coeffs
        from ...errors import InputError

        n = len(tr.times)
        d = np.zeros((2, n, 4))
        for j, name in enumerate(("in_tangent", "out_tangent")):
            for k in range(n):
                given = tr.key_field(k, name)
                if given is not None:
                    d[j, k] = given
        if not np.all(np.isfinite(d)):
            raise InputError("the cubic's tangents must be finite", "keys")
        self.tangents = d
        dt = np.diff(tr.times)[:, None]  # each segment's Hermite cubic, built once: tangents are per time
        self.coeffs = hermite_coeffs(tr.raw[:-1], tr.raw[1:], dt * d[1][:-1], dt * d[0][1:])

    def _with_slope(self, i, u):
        from ...curves.piecewise import horner, horner_du

        p = horner(self.coeffs, i, u)
        size = np.linalg.norm(p, axis=-1, keepdims=True)
        dp = horner_du(self.coeffs, i, u)
        return p / size, dp / size - p * (np.einsum("ij,ij->i", p, dp)[:, None] / size**3)

    def __call__(self, i, u):
        from ...curves.piecewise import horner

        p = horner(self.coeffs, i, u)
        return p / np.linalg.norm(p, axis=-1, keepdims=True)

    def omega(self, i, u):
        from ...rotation import quaternion as qt

        q, dq = self._with_slope(i, u)
        return 2 * qt.mul(dq, qt.conjugate(q))[:, 1:]


class _Squad(_ComplexStep):
    def __init__(self, tr):
        from ...rotation import interpolate as it
        from ...rotation import kernels

        q = tr.keys
        self.q, self.controls = q, it.squad_controls(q)
        c = self.controls
        self.keys_slerp = kernels.SlerpSegments(q[:-1], q[1:])
        self.controls_slerp = kernels.SlerpSegments(c[:-1], c[1:])

    def __call__(self, i, u):
        from ...rotation import kernels

        return _stacked(kernels.slerp4(self.keys_slerp(i, u), self.controls_slerp(i, u), 2 * u * (1 - u)))

    def _complex(self, i, u):
        from ...rotation import interpolate as it

        q, c = self.q, self.controls
        return it.squad(q[i], q[i + 1], c[i], c[i + 1], u)


class _CatmullRom(_ComplexStep):
    def __init__(self, tr):
        from ...rotation import interpolate as it

        self.ext = it.reflect_ends(tr.keys)

    def __call__(self, i, u):
        return self._complex(i, u)

    def _complex(self, i, u):
        from ...rotation import interpolate as it

        e = self.ext
        return it.catmull_rom(e[i], e[i + 1], e[i + 2], e[i + 3], u)


class _KochanekBartels(_ComplexStep):
    def __init__(self, tr):
        from ...rotation import interpolate as it

        self.q = tr.keys
        tcb = (float(tr.param(name)) for name in ("tension", "continuity", "bias"))
        self.after, self.before = it.kochanek_bartels_controls(tr.keys, *tcb)

    def __call__(self, i, u):
        return self._complex(i, u)

    def _complex(self, i, u):
        from ...rotation import interpolate as it

        q = self.q
        return it.bezier(np.stack([q[i], self.after[i], self.before[i + 1], q[i + 1]]), u)


class _Bspline(OrientationSegments):
    def __init__(self, tr):
        from ...rotation import interpolate as it
        from ...rotation import kernels

        ctrl = it.bspline_control_points(tr.keys) if tr.param("bspline") == "interpolating" else tr.keys
        self.kernel = kernels.BsplineSegments(it.reflect_ends(ctrl))

    def __call__(self, i, u):
        return _stacked(self.kernel(i, u))

    def omega(self, i, u):
        return self.kernel.omega(i, u)


class _SignFixed(OrientationSegments):
    """Schemes that leave the quaternion's sign free: it is kept on the keys' side, continuous."""

    def __call__(self, i, u):
        from ...rotation import quaternion as qt

        out = self._free(i, u)
        return np.where((qt.dot(out, self.q[i]) < 0)[..., None], -out, out)


class _Expmap(_SignFixed):
    def __init__(self, tr):
        from ...rotation import quaternion as qt
        from ..value import ValueChannel

        self.q, self.times, self.ref = tr.keys, tr.times, tr.keys[0]
        given = tr.param("rotvecs")
        v = (
            np.asarray(given, dtype=float)
            if given is not None
            else _continuous_rotvecs(qt.mul(qt.conjugate(self.ref), tr.keys))
        )
        self.rotvecs = ValueChannel([{"t": float(a), "v": b} for a, b in zip(tr.times, v)], "catmull-rom")

    def _at(self, i, u):
        return self.times[i] + u * (self.times[i + 1] - self.times[i])

    def _free(self, i, u):
        from ...rotation import convert
        from ...rotation import quaternion as qt

        return qt.mul(self.ref, convert.from_rotvec(self.rotvecs(self._at(i, u))))

    def omega(self, i, u):
        from ...rotation import quaternion as qt

        tt = self._at(i, u)
        dv = self.rotvecs(tt, 1) * (self.times[i + 1] - self.times[i])[:, None]  # per unit of u
        return qt.rotate(self.ref, _left_jacobian(self.rotvecs(tt), dv))


class _Euler(_SignFixed):
    def __init__(self, tr):
        from ...rotation import convert

        order = tr.euler_order
        convert.parse_sequence(order)
        self.q, self.order = tr.keys, order
        e = convert.to_euler(tr.keys, order)
        self.euler = e[:1] + np.concatenate(
            [np.zeros((1, 3)), np.cumsum(convert.wrap_angle(np.diff(e, axis=0)), axis=0)]
        )

    def _free(self, i, u):
        from ...rotation import convert
        from ...rotation import interpolate as it

        return convert.from_euler(it.euler_lerp(self.euler[i], self.euler[i + 1], u), self.order)

    def omega(self, i, u):
        """Each angle's rate about its axis, carried by the rotations composed after it (intrinsic:
        before it in the product)."""
        from ...rotation import convert
        from ...rotation import quaternion as qt

        axes, intrinsic = convert.parse_sequence(self.order)
        e = self.euler[i] + u[:, None] * (self.euler[i + 1] - self.euler[i])
        rates = self.euler[i + 1] - self.euler[i]
        elem = [convert.elementary(ax, e[:, k]) for k, ax in enumerate(axes)]
        out = np.zeros((u.size, 3))
        carrier = np.broadcast_to(qt.IDENTITY, (u.size, 4))
        for k in range(3) if intrinsic else range(2, -1, -1):
            out += rates[:, k, None] * qt.rotate(carrier, np.eye(3)[axes[k]])
            carrier = qt.mul(carrier, elem[k])
        return out


class _Matrix(_SignFixed):
    """Per element, then the nearest rotation; its SVD projection is not analytic: its rate by the
    default central difference."""

    def __init__(self, tr):
        from ...rotation import convert

        self.q, self.matrices = tr.keys, convert.to_matrix(tr.keys)

    def _free(self, i, u):
        from ...rotation import convert
        from ...rotation import interpolate as it

        m = self.matrices
        return convert.from_matrix(it.matrix_lerp(m[i], m[i + 1], u, orthonormalize=True))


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
    from ...rotation import convert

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


_TCB = {name: Field(Number, 0.0) for name in ("tension", "continuity", "bias")}
_TANGENTS = {
    "in_tangent": Field(Quaternion, None, doc="dq/dt arriving at the key, on the quaternion (w, x, y, z) as given"),
    "out_tangent": Field(Quaternion, None, doc="dq/dt leaving the key, on the quaternion (w, x, y, z) as given"),
}

for _mode in (
    Interpolator("slerp", kind="orientation", build=_Slerp, spins=True, doc="spherical linear, constant speed"),
    Interpolator("nlerp", kind="orientation", build=_Nlerp, doc="normalized linear"),
    Interpolator("squad", kind="orientation", build=_Squad, doc="Shoemake's spherical spline (C1)"),
    Interpolator("catmull-rom", kind="orientation", build=_CatmullRom, doc="uniform Catmull-Rom by slerp pyramids"),
    Interpolator(
        "kochanek-bartels", kind="orientation", build=_KochanekBartels, track_fields=_TCB, doc="TCB quaternion spline"
    ),
    Interpolator(
        "bspline",
        kind="orientation",
        build=_Bspline,
        track_fields={"bspline": Field(BsplineFit, "approximating")},
        doc="cumulative cubic B-spline (C2), approximating or interpolating",
    ),
    Interpolator(
        "expmap",
        kind="orientation",
        build=_Expmap,
        track_fields={"rotvecs": Field(NumberArray, None, doc="the keys' rotation vectors from the first key (n, 3)")},
        doc="rotation vectors, interpolated as Catmull-Rom",
    ),
    Interpolator("euler", kind="orientation", build=_Euler, doc="per Euler angle (naive: for comparison)"),
    Interpolator("matrix", kind="orientation", build=_Matrix, doc="per matrix element (naive: for comparison)"),
    Interpolator("step", kind="orientation", build=_Step, doc="each key held until the next"),
    Interpolator(
        "cubic", kind="orientation", build=_Cubic, key_fields=_TANGENTS, doc="glTF's CUBICSPLINE on the quaternion"
    ),
):
    register(_mode)
