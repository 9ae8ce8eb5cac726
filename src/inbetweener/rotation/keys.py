"""Orientation keys as animators write them (Euler angles, quaternions, matrices, axis–angle),
turned into quaternions and the keyed turns that must not vanish.

The rule for turns: a segment between two Euler keys (same order) that differ in one angle
only, or between two axis–angle keys about the same axis, turns by the keyed difference —
0° -> 720° spins twice.  Every other segment takes the shorter way.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import InputError
from . import convert
from . import quaternion as qt

KEY_FORMS = ("euler", "quat", "matrix", "axis")


def key_quaternion(k: Mapping[str, Any], order: str, degrees: bool, path: str) -> tuple[np.ndarray, tuple | None]:
    """(quaternion, turn description) of one key; the description feeds :func:`keyed_turn`."""
    forms = [f for f in KEY_FORMS if f in k]
    if len(forms) != 1:
        raise InputError(f"an orientation key needs exactly one of {', '.join(KEY_FORMS)}, got {forms or 'none'}", path)
    form = forms[0]
    deg = k.get("degrees", degrees)
    try:
        if form == "euler":
            seq = k.get("order", order)
            angles = np.asarray(k["euler"], dtype=float)
            return convert.from_euler(angles, seq, degrees=deg), ("euler", seq, np.radians(angles) if deg else angles)
        if form == "quat":
            return qt.normalize(k["quat"]), None
        if form == "matrix":
            return convert.from_matrix(k["matrix"]), None
        if "angle" not in k:
            raise InputError("an axis key needs 'angle' too")
        angle = float(k["angle"])
        axis = np.asarray(k["axis"], dtype=float)
        q = convert.from_axis_angle(axis, angle, degrees=deg)
        return q, ("axis", axis / np.linalg.norm(axis), np.radians(angle) if deg else angle)
    except InputError as e:
        raise e.at(f"{path}.{form}") from None
    except (TypeError, ValueError):
        raise InputError(f"expected numbers, got {k[form]!r}", f"{path}.{form}") from None


def euler_keys(angles, order: str, degrees: bool) -> tuple[np.ndarray, list]:
    """:func:`key_quaternion` of many Euler keys of one order at once, (N, 3) angles: their
    quaternions (N, 4) and turn descriptions, converted in one call (a track's keys are usually all
    Euler angles)."""
    a = np.asarray(angles, dtype=float)
    rad = np.radians(a) if degrees else a
    return convert.from_euler(a, order, degrees=degrees), [("euler", order, r) for r in rad]


def keyed_spins(turns: list) -> np.ndarray:
    """Per segment, the rotation vector the keys turn by as keyed (NaN where they do not say): the
    ``spins`` of an OrientationTrack, from the turn descriptions :func:`key_quaternion` returns."""
    spins = np.full((max(len(turns) - 1, 0), 3), np.nan)
    for i in range(len(turns) - 1):
        v = keyed_turn(turns[i], turns[i + 1])
        if v is not None:
            spins[i] = v
    return spins


def keyed_turn(a: tuple | None, b: tuple | None) -> np.ndarray | None:
    """World rotation vector taking key a to key b as keyed, or None where the keys do not say."""
    if a is None or b is None or a[0] != b[0]:
        return None
    if a[0] == "axis":
        if np.allclose(a[1], b[1], atol=1e-12):
            return a[1] * (b[2] - a[2])
        return None
    _, seq, e0 = a
    _, seq1, e1 = b
    if seq != seq1:
        return None
    changed = np.flatnonzero(np.abs(e1 - e0) > 1e-12)
    if len(changed) != 1:
        return None
    j = int(changed[0])
    axes, intrinsic = convert.parse_sequence(seq)
    elem = [convert.elementary(ax, e0[m]) for m, ax in enumerate(axes)]
    unit = np.eye(3)[axes[j]]
    # the world axis of a change in angle j: the elementary axis carried by the rotations applied after it
    if intrinsic:  # q = q1 q2 q3: rotations before j (in the product) carry the axis
        carrier = qt.IDENTITY
        for m in range(j):
            carrier = qt.mul(carrier, elem[m])
    else:  # q = q3 q2 q1: rotations after j carry it
        carrier = qt.IDENTITY
        for m in range(len(axes) - 1, j, -1):
            carrier = qt.mul(carrier, elem[m])
    return qt.rotate(carrier, unit) * (e1[j] - e0[j])
