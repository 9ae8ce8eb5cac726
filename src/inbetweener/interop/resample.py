"""Resampling a track as straight pieces (or slerps) within a tolerance, for formats that cannot hold
its curve: keys at the frame rate and the track's keys, each piece halved while it strays more than
the tolerance from the track (checked at its quarter points), a hold's jump kept as a ramp of
``JUMP`` seconds before its key, rotations turning at most ``MAX_TURN`` per piece."""

from __future__ import annotations

import math

import numpy as np

MAX_TURN = math.pi / 2  # per key interval: players (three.js) slerp the short way
_JUMP = 1e-4  # s: a hold's jump, when resampled, becomes a ramp this short before its key


def frame_knots(t0: float, t1: float, fps: float, keys: np.ndarray) -> np.ndarray:
    k = np.arange(0, int(math.floor((t1 - t0) * fps + 1e-9)) + 1) / fps + t0
    return np.unique(np.concatenate([k, [t1], keys[(keys > t0) & (keys < t1)]]))


def resample(f, t0: float, t1: float, fps: float, tol: float, keys: np.ndarray, rotation: bool = False):
    """``(times, values, worst error)`` of straight (or slerp) pieces following ``f`` on [t0, t1]
    within ``tol``: frame times and keys, halved where a piece strays, holds' jumps kept."""
    from ..rotation import quaternion as qt

    knots = frame_knots(t0, t1, fps, keys)
    if rotation:
        err = qt.angle_between

        def between(a, b, u):
            from ..rotation.interpolate import slerp

            return slerp(a, b, u)
    else:

        def err(a, b):
            return np.abs(a - b).max(axis=-1)

        def between(a, b, u):
            return a + (b - a) * u[:, None]

    # a jump (a hold's end): the left limit as a key just before
    inner = keys[(keys > t0) & (keys <= t1)]
    if inner.size:
        left = f(inner - _JUMP)
        jumps = inner[err(left, f(inner)) > tol]
        knots = np.unique(np.concatenate([knots, jumps - _JUMP]))
    worst = 0.0
    for _ in range(30):
        v = f(knots)
        a, b = v[:-1], v[1:]
        bad = np.zeros(len(knots) - 1, bool)
        worst = 0.0
        for u in (0.25, 0.5, 0.75):
            mid = knots[:-1] + u * np.diff(knots)
            e = err(f(mid), between(a, b, np.full(len(mid), u)))
            bad |= e > tol
            worst = max(worst, float(e.max(initial=0.0)))
        if rotation:
            bad |= err(a, b) > MAX_TURN
        bad &= np.diff(knots) > 4e-6  # float32 times: no finer
        if not bad.any():
            break
        knots = np.unique(np.concatenate([knots, knots[:-1][bad] + np.diff(knots)[bad] / 2]))
    values = f(knots)
    if rotation:  # one hemisphere, key to key, so that players take the short way as we do
        values = qt.canonicalize(values)
    return knots, values, worst


def resample_track(tr, duration: float, fps: float, tolerance: float, m=None, offset=None):
    """``resample`` of a track's values (mapped v -> m v + offset) over the scene's [0, duration],
    the tolerance relative to the track's range over the film's frames: (times, values, worst)."""

    def f(t):
        v = np.asarray(tr(t), dtype=float).reshape(len(t), -1)
        return v if m is None else v @ np.asarray(m).T + (0 if offset is None else offset)

    keys = np.asarray(tr.times, dtype=float)
    span = max(float(np.ptp(f(frame_knots(0.0, duration, fps, keys)), axis=0).max()), 1e-12)
    return resample(f, 0.0, duration, fps, tolerance * span, keys)
