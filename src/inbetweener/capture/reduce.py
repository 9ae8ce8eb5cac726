"""From a dense track to a few keyframes: add a key where the fitted curve strays most.

Greedy refinement, measured in time against the chosen interpolator: start with keys at the first
and last samples; give the keys the values that fit all the samples best (least squares — every
interpolator here but ``monotone`` is linear in the key values, so its curve is B(t) @ values for
a basis B got by interpolating unit keys); put the next key at the sample farthest from the curve;
after each insertion, slide the new key and its neighbours to the sample times (within a few
frames) that fit best; stop when every sample lies within the tolerance or the key budget is
spent.  Fitting rather than copying the samples at the keys averages the tracker's jitter away.
"""

from __future__ import annotations

import numpy as np

from ..channels.value import ValueChannel
from ..curves.piecewise import HERMITE_POWER
from ..errors import InputError


def _track(times, values, interpolation: str) -> ValueChannel:
    if interpolation == "bezier":  # values and slopes side by side, (K, 2D)
        return _bezier_track(times, values)
    return ValueChannel([(float(t), v) for t, v in zip(times, values)], interpolation=interpolation)


def _bezier_track(times, values_slopes) -> ValueChannel:
    """Blender-style Bézier keys with free handles a third of the way to each neighbour, along the
    key's slope: the C1 cubic through the keys with those slopes (x(u) is linear, so y(t) is cubic)."""
    d = values_slopes.shape[1] // 2
    v, m = values_slopes[:, :d], values_slopes[:, d:]
    t = np.asarray(times, dtype=float)
    keys = []
    for k in range(len(t)):
        handles = {}
        for side, near in (("left", k - 1), ("right", k + 1)):
            if 0 <= near < len(t):
                dt = (t[near] - t[k]) / 3
                handles[side] = {"type": "free", "dt": dt, "dv": (m[k] * dt).tolist() if d > 1 else float(m[k, 0] * dt)}
        keys.append({"t": float(t[k]), "v": v[k].tolist() if d > 1 else float(v[k, 0]), "handles": handles})
    return ValueChannel(keys, interpolation="bezier")


def _hermite_fit(times, values, key_times) -> tuple[np.ndarray, np.ndarray]:
    """Key values and slopes (K, 2D) of the C1 cubic (Hermite, per segment) that fits the samples best."""
    K = len(key_times)
    i = np.clip(np.searchsorted(key_times, times, side="right") - 1, 0, K - 2)
    h = key_times[i + 1] - key_times[i]
    u = (times - key_times[i]) / h
    # the Hermite basis functions of (p0, p1, m0, m1) at each sample: powers of u times the power matrix
    h00, h01, h10, h11 = (np.stack([np.ones_like(u), u, u**2, u**3], axis=-1) @ HERMITE_POWER).T
    basis = np.zeros((len(times), 2 * K))
    rows = np.arange(len(times))
    basis[rows, i] = h00
    basis[rows, i + 1] = h01
    basis[rows, K + i] = h * h10
    basis[rows, K + i + 1] = h * h11
    x = np.linalg.lstsq(basis, values, rcond=None)[0]
    return np.hstack([x[:K], x[K:]]), basis @ x


def fit_values(times, values, key_times, interpolation: str) -> tuple[np.ndarray, np.ndarray]:
    """Key values (K, D) at ``key_times`` whose interpolation best fits the samples (least squares),
    and that curve at the sample times (N, D); for ``bezier``, values and slopes (K, 2D)."""
    if interpolation == "bezier":
        return _hermite_fit(np.asarray(times, float), values, np.asarray(key_times, float))
    K = len(key_times)
    basis = _track(key_times, np.eye(K), interpolation)(times)  # (N, K): the curve of each unit key
    fitted = np.linalg.lstsq(basis, values, rcond=None)[0]
    curve = _track(key_times, fitted, interpolation)(times)
    if not np.allclose(curve, basis @ fitted, atol=1e-6 * (1 + np.abs(values).max())):
        # a nonlinear interpolator (monotone): the samples' own values at the keys
        fitted = values[np.searchsorted(times, key_times)]
        curve = _track(key_times, fitted, interpolation)(times)
    return fitted, curve


def _cost(times, values, chosen, interpolation) -> float:
    return float(((fit_values(times, values, times[chosen], interpolation)[1] - values) ** 2).sum())


def _slide(times, values, chosen, movable, interpolation, window: int = 6) -> np.ndarray:
    """Move each of the ``movable`` interior keys to the sample, within ``window`` of where it is and
    between its neighbours, that gives the least squared error."""
    chosen = chosen.copy()
    for j in movable:
        if not 0 < j < len(chosen) - 1:
            continue
        lo, hi = max(chosen[j - 1] + 1, chosen[j] - window), min(chosen[j + 1] - 1, chosen[j] + window)
        best, best_at = _cost(times, values, chosen, interpolation), chosen[j]
        for c in range(lo, hi + 1):
            if c == best_at:
                continue
            trial = chosen.copy()
            trial[j] = c
            cost = _cost(times, values, trial, interpolation)
            if cost < best:
                best, best_at = cost, c
        chosen[j] = best_at
    return chosen


AUTO_CANDIDATES = ("natural", "monotone", "catmull-rom", "linear")  # C2, no overshoot, local, straight
WITH_BEZIER = ("bezier",) + AUTO_CANDIDATES  # and free slopes first: the C1 cubic, as Blender Bézier keys


def reduce_keys_auto(
    times, values, tolerance: float | None = 1.0, max_keys: int | None = None, candidates=AUTO_CANDIDATES
) -> tuple[str, ValueChannel, np.ndarray, np.ndarray]:
    """:func:`reduce_keys` under each candidate interpolator; the one that needs the fewest keys (then the
    smallest worst error) wins: (its name, track, key sample indices, key values)."""
    best = None
    for mode in candidates:
        # a candidate that needs more keys than the best so far cannot win: stop it there
        budget = max_keys if best is None else min(max_keys or best[0][0], best[0][0])
        track, chosen, key_values = reduce_keys(times, values, mode, tolerance, budget)
        v = np.asarray(values, dtype=float).reshape(len(times), -1)
        good = ~np.isnan(v).any(axis=1)
        err = float(np.linalg.norm(track(np.asarray(times)[good]).reshape(good.sum(), -1) - v[good], axis=1).max())
        score = (len(chosen), err)
        if best is None or score < best[0]:
            best = (score, mode, track, chosen, key_values)
    return best[1:]


def reduce_keys(
    times, values, interpolation: str = "catmull-rom", tolerance: float | None = 1.0, max_keys: int | None = None
) -> tuple[ValueChannel, np.ndarray, np.ndarray]:
    """The fitted track through a few of the sample times (times (N,), values (N, D); NaN rows are
    skipped), the indices of the samples whose times became keys, and the keys' values (K, D)."""
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    if values.ndim == 1:
        values = values[:, None]
    good = ~np.isnan(values).any(axis=1)
    if good.sum() < 2:
        raise InputError("the object was found in fewer than two frames; nothing to key")
    if tolerance is None and max_keys is None:
        raise InputError("give a tolerance or a number of keys")
    times, values = times[good], values[good]
    budget = len(times) if max_keys is None else max(2, int(max_keys))
    chosen = np.array([0, len(times) - 1])
    while True:
        key_values, curve = fit_values(times, values, times[chosen], interpolation)
        err = np.linalg.norm(curve - values, axis=1)
        worst = int(np.argmax(err))
        if (tolerance is not None and err[worst] <= tolerance) or len(chosen) >= min(budget, len(times)):
            break
        if worst in chosen:  # the fit strays at a key: split the worse interval beside it at its middle
            k = int(np.searchsorted(chosen, worst))
            sides = [(chosen[j], chosen[j + 1]) for j in (k - 1, k) if 0 <= j < len(chosen) - 1]
            sides = [(a, b) for a, b in sides if b - a > 1] or [
                (chosen[j], chosen[j + 1]) for j in range(len(chosen) - 1) if chosen[j + 1] - chosen[j] > 1
            ]
            if not sides:
                break
            a, b = max(sides, key=lambda ab: err[ab[0] : ab[1] + 1].sum())
            worst = (a + b) // 2
        chosen = np.sort(np.append(chosen, worst))
        j = int(np.searchsorted(chosen, worst))
        chosen = _slide(times, values, chosen, (j - 1, j, j + 1), interpolation)
    return _track(times[chosen], key_values, interpolation), np.flatnonzero(good)[chosen], key_values
