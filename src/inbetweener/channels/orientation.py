"""Orientation channels: quaternion keys at times, interpolated without flips by a registered mode.

``OrientationChannel(times, quats, "slerp")(t) -> (..., 4)`` unit quaternions (w, x, y, z);
``order=1`` gives the world angular velocity (rad per time unit, (..., 3)).  Keys are canonicalized
into one hemisphere first (each key's sign chosen nearest its predecessor), so no segment takes the
long way round, and the result's sign follows the curve continuously in time — baked samples have
no sign jumps.  The schemes themselves are registered modes (:mod:`.modes.orientation`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..errors import InputError
from ..rotation import quaternion as qt
from . import registry
from .protocol import Description
from .segments import Keyed, SegmentEasing, check_key_times, extrapolation_pair, segment_coordinates


class OrientationChannel(Keyed):
    """Quaternion keys and an orientation mode (any registered one; see :mod:`.modes.orientation`).

    ``eases``: one easing string (or None) per segment; ``spins``: per segment, the rotation vector the
    keys turn by as keyed (NaN rows where they do not say: the shorter way), which modes that follow
    turns (slerp) honour; ``key_fields``: per-key fields of the mode by name (a list, one value or None
    per key: the cubic's ``in_tangent``/``out_tangent``); ``euler_order``: the ``euler`` scheme's
    order; ``params``: the mode's track fields (``tension``, ``bspline`` ...).
    """

    kind = "orientation"
    orders = 1
    value_shape = (4,)
    discrete = False

    def __init__(
        self,
        times: Sequence[float],
        quats,
        interpolation: str = "slerp",
        *,
        eases: Sequence[str | None] | None = None,
        extrapolation="constant",
        spins=None,
        key_fields: Mapping[str, Sequence] | None = None,
        euler_order: str = "YXZ",
        **params,
    ):
        mode = registry.get(interpolation, "orientation")
        t = check_key_times(times)
        q = qt.as_quat(quats, "key quaternion")
        if q.shape != (t.size, 4):
            raise InputError(f"expected {t.size} quaternions, got shape {list(q.shape)}", "keys")
        self.times = t
        self.raw = q / qt.norm(q)[:, None]  # the keys' signs as given: a cubic's tangents refer to them
        self.keys = qt.canonicalize(self.raw)
        self.interpolation = interpolation
        self.extrapolation = extrapolation_pair(extrapolation)
        self.euler_order = euler_order
        self._params = dict(params)
        self._key_fields = {k: list(v) for k, v in (key_fields or {}).items()}
        self._check_fields()
        self.spins = None if spins is None else np.asarray(spins, dtype=float)  # the keyed turns, as given
        n = t.size
        if self.spins is not None and n > 1:
            if self.spins.shape != (n - 1, 3):
                raise InputError(
                    f"expected one spin (rotation vector or NaNs) per segment, got shape {list(self.spins.shape)}",
                    "spins",
                )
            keyed = ~np.isnan(self.spins).any(axis=1)
            turns = np.linalg.norm(np.nan_to_num(self.spins), axis=1)
            if keyed.any() and not mode.spins and np.any(turns[keyed] > np.pi + 1e-9):
                followers = [m for m in registry.names("orientation") if registry.get(m, "orientation").spins]
                raise InputError(
                    f"keys turn {np.degrees(turns.max()):.4g}° in one segment; only {registry.one_of(followers)} "
                    "follow turns of more than half a revolution as keyed",
                    "interpolation",
                )
        if eases is not None and len(eases) != max(n - 1, 0):
            raise InputError(f"expected one ease per segment ({n - 1}), got {len(eases)}", "eases")
        self.eases = list(eases or [None] * max(n - 1, 0))
        self._easing = SegmentEasing(self.eases, np.diff(t), paths=[f"keys[{i}].ease" for i in range(max(n - 1, 0))])
        if n == 1:
            return
        self.segments = mode.build(self)
        self._turn = qt.mul(self.keys[-1], qt.conjugate(self.keys[0]))  # the turn of one whole lap

    def _check_fields(self) -> None:
        known = {**registry.fields("key", "orientation"), **registry.fields("track", "orientation")}
        for name in self._params:
            if name not in known:
                raise InputError(f"unknown track field {name!r}; expected one of {', '.join(sorted(known))}", name)
            why = registry.misplaced(name, "track", "orientation", {self.interpolation})
            if why:
                raise InputError(why, name)
        for name, per_key in self._key_fields.items():
            if len(per_key) != self.times.size:
                raise InputError(f"expected one {name} per key ({self.times.size}), got {len(per_key)}", name)
            for i, value in enumerate(per_key):
                why = (
                    registry.misplaced(name, "key", "orientation", {self.interpolation}) if value is not None else None
                )
                if why:
                    raise InputError(why, f"keys[{i}].{name}")

    def param(self, name: str):
        """A track field of the orientation modes: the track's, else its default."""
        if name in self._params:
            return self._params[name]
        fields = {**registry.fields("key", "orientation"), **registry.fields("track", "orientation")}
        return fields[name].default if name in fields else None

    def key_field(self, i: int, name: str):
        """Key i's field ``name`` (the mode's per-key field), or None."""
        values = self._key_fields.get(name)
        return None if values is None else values[i]

    # ------------------------------------------------------------------ evaluation
    def angular_velocity(self, times) -> np.ndarray:
        """World-frame angular velocity ω = 2 (dq/dt) q* (rad per time unit), (..., 3)."""
        return self(times, 1)

    def _inside(self, t: np.ndarray, order: int) -> np.ndarray:
        if self.times.size == 1:
            return np.zeros((t.size, 3)) if order else np.broadcast_to(self.keys[0], t.shape + (4,)).copy()
        i, u = segment_coordinates(self.times, t)
        if not order:
            return self.segments(i, self._easing.eased(i, u)[0])
        u, du = self._easing.eased(i, u, slope=True)
        rate = (du / np.diff(self.times)[i])[:, None]  # d(eased u)/dt
        return self.segments.omega(i, u) * rate

    def _lap(self, values: np.ndarray, cycles: np.ndarray, order: int) -> np.ndarray:
        """Each lap on turned once more by the whole curve's turn."""
        turn = qt.power(self._turn, cycles)
        return qt.rotate(turn, values) if order else qt.mul(turn, values)

    def _linear(self, side: int, dt: np.ndarray, order: int) -> np.ndarray:
        """Turning on at the end's angular velocity."""
        end = self.times[0] if side == 0 else self.times[-1]
        w = self._inside(np.array([end]), 1)[0] if self.times.size > 1 else np.zeros(3)
        if order:
            return np.broadcast_to(w, (len(dt), 3)).copy()
        return qt.mul(qt.exp(np.outer(dt, w) / 2), self.keys[0 if side == 0 else -1])

    # ------------------------------------------------------------------ what it is, for exporters
    def describe(self) -> Description:
        n = self.times.size
        return Description(
            kind=self.kind,
            times=self.times,
            values=self.keys,
            value_shape=(4,),
            modes=(self.interpolation,) * max(n - 1, 0),
            eases=tuple(self.eases),
            easing=self._easing,
            extrapolation=self.extrapolation,
            params={
                "interpolation": self.interpolation,
                "raw": self.raw,
                "spins": self._followed_spins(),
                "tangents": getattr(getattr(self, "segments", None), "tangents", None),
                "euler_order": self.euler_order,
                **self._params,
            },
        )

    def _followed_spins(self):
        """The keyed turns the mode follows (None: the mode takes each segment the shorter way)."""
        spins = self.spins
        if spins is None or np.isnan(spins).all() or not registry.get(self.interpolation, "orientation").spins:
            return None
        return spins

    def __repr__(self) -> str:
        return f"OrientationChannel({self.times.size} keys, interpolation={self.interpolation!r})"
