"""Blender itself (bpy) as the oracle for F-curve semantics: handles, easing, extrapolation.

Blender evaluates in single precision, so values are compared to 1e-4 (Bézier) or 1e-5
(easing) plus what a float32 rounding of the time can change: |dv/dt| · |t| · 2⁻²².
"""

from __future__ import annotations

import numpy as np
import pytest

from inbetweener import Handle, Key, Track
from inbetweener.easing import PENNER_FAMILIES

pytestmark = [pytest.mark.blender, pytest.mark.slow]

TYPES = ["free", "aligned", "vector", "auto", "auto-clamped"]
F32_TIME = 2.0**-22


def _blender_type(t: str) -> str:
    return t.upper().replace("-", "_")


def _tolerance(track: Track, times: np.ndarray, base: float) -> np.ndarray:
    slope = np.abs(np.nan_to_num(track.derivative(times), posinf=1e9, neginf=1e9))
    tol = base + slope * np.maximum(1.0, np.abs(times)) * F32_TIME
    # outside the keys Blender extends a slope taken from float32 handle coordinates; a short
    # handle far from t = 0 has a direction good to only ~1e-5, and the error grows with distance
    outside = (times < track.times[0]) | (times > track.times[-1])
    return tol + np.where(outside, 5e-5 * np.abs(track(times)), 0.0)


def _random_bezier_curve(rng, mixed: bool):
    n = int(rng.integers(2, 7))
    t = np.cumsum(rng.uniform(0.5, 15, n)).round(2)
    v = rng.normal(0, 5, n).round(2)
    ours, theirs = [], []
    for a, b in zip(t, v):
        lt = TYPES[rng.integers(0, 5)] if mixed else ("auto", "auto-clamped")[rng.integers(0, 2)]
        rt = lt if rng.random() < 0.5 else TYPES[rng.integers(0, 5)]
        left = (float(-rng.uniform(0.1, 12)), float(rng.normal(0, 4)))
        right = (float(rng.uniform(0.1, 12)), float(rng.normal(0, 4)))
        mk = lambda ty, h: Handle(ty, *h) if ty in ("free", "aligned") else Handle(ty)  # noqa: E731
        ours.append(Key(float(a), float(b), left=mk(lt, left), right=mk(rt, right)))
        theirs.append(
            {"t": float(a), "v": float(b), "left": [_blender_type(lt), *left], "right": [_blender_type(rt), *right]}
        )
    return t, ours, theirs


SMOOTHING = {"none": "NONE", "continuous-acceleration": "CONT_ACCEL"}


@pytest.mark.parametrize("smoothing", list(SMOOTHING))
@pytest.mark.parametrize("extrapolation", ["constant", "linear"])
def test_bezier_handles_and_values_match_blender(blender, extrapolation, smoothing):
    rng = np.random.default_rng(7 if extrapolation == "constant" else 8)
    cases = []
    for trial in range(150):
        t, ours, theirs = _random_bezier_curve(rng, mixed=trial >= 40)
        times = np.linspace(t[0] - 8, t[-1] + 8, 257)
        cases.append((Track(ours, "bezier", extrapolation, smoothing=smoothing), times, theirs))
    results = blender(
        [
            {
                "keys": th,
                "extrapolation": extrapolation.upper(),
                "times": times.tolist(),
                "auto_smoothing": SMOOTHING[smoothing],
            }
            for _, times, th in cases
        ]
    )
    for (track, times, theirs), res in zip(cases, results):
        lx, ly, rx, ry = (h[:, 0] for h in track.handles)
        handles = np.array(res["handles"])  # (n, 2 sides, 2 coords)
        np.testing.assert_allclose(np.c_[lx, ly], handles[:, 0], atol=2e-4, rtol=1e-5, err_msg=str(theirs))
        np.testing.assert_allclose(np.c_[rx, ry], handles[:, 1], atol=2e-4, rtol=1e-5, err_msg=str(theirs))
        err = np.abs(track(times) - np.array(res["values"]))
        tol = _tolerance(track, times, 1e-4)
        assert np.all(err <= tol), f"{theirs}: worst {err.max():.3g} at t={times[err.argmax()]:.4g}"


def _easing_cases(rng):
    for fam in PENNER_FAMILIES:
        for ours_dir, blender_dir in (
            ("-in", "EASE_IN"),
            ("-out", "EASE_OUT"),
            ("-in-out", "EASE_IN_OUT"),
            ("", "AUTO"),
        ):
            for trial in range(3):
                t = np.cumsum(rng.uniform(0.5, 4, 4)).round(2)
                v = rng.normal(0, 1.5, 4).round(3) * (
                    0.2 if trial == 2 else 1.0
                )  # small changes: elastic's other branch
                prm = {}
                if trial:
                    prm = {
                        "back": float(rng.uniform(0.3, 3)),
                        "amplitude": float(rng.uniform(0, 2)),
                        "period": float(rng.uniform(0.5, 6)),
                    }
                ours = Track([Key(float(a), float(b), ease=fam + ours_dir, **prm) for a, b in zip(t, v)], "linear")
                theirs = [
                    {"t": float(a), "v": float(b), "interpolation": fam.upper(), "easing": blender_dir, **prm}
                    for a, b in zip(t, v)
                ]
                yield fam + ours_dir, ours, theirs, np.linspace(t[0] - 1, t[-1] + 1, 301)


def test_penner_easing_matches_blender(blender):
    cases = list(_easing_cases(np.random.default_rng(3)))
    results = blender([{"keys": th, "times": times.tolist()} for _, _, th, times in cases])
    assert len(cases) == 10 * 4 * 3
    for (name, track, theirs, times), res in zip(cases, results):
        err = np.abs(track(times) - np.array(res["values"]))
        tol = _tolerance(track, times, 1e-5)
        assert np.all(err <= tol), f"{name} {theirs}: worst {err.max():.3g} at t={times[err.argmax()]:.4g}"


@pytest.mark.parametrize("end_mode", ["CONSTANT", "LINEAR", "BEZIER", "BACK"])
def test_linear_extrapolation_follows_the_end_key_mode(blender, end_mode):
    ours_mode = {"CONSTANT": "step", "LINEAR": "linear", "BEZIER": "bezier", "BACK": "linear"}[end_mode]
    ease = "back" if end_mode == "BACK" else None
    t, v = [1.0, 4.0, 6.5, 9.0], [2.0, -1.0, 3.0, 0.5]
    outer = {0: ("free", -1.5, 2.0), 3: ("free", 2.0, 1.5)}
    ours, theirs = [], []
    for i, (a, b) in enumerate(zip(t, v)):
        left = Handle(*outer[i]) if i == 0 and end_mode == "BEZIER" else None
        right = Handle(*outer[i]) if i == 3 and end_mode == "BEZIER" else None
        ours.append(Key(a, b, interpolation=ours_mode, ease=ease, left=left, right=right))
        th = {"t": a, "v": b, "interpolation": end_mode}
        if i in outer and end_mode == "BEZIER":
            th["left" if i == 0 else "right"] = ["FREE", outer[i][1], outer[i][2]]
        theirs.append(th)
    times = np.linspace(-5, 15, 201)
    track = Track(ours, ours_mode, "linear")
    (res,) = blender([{"keys": theirs, "extrapolation": "LINEAR", "times": times.tolist()}])
    np.testing.assert_allclose(track(times), res["values"], atol=1e-4)


@pytest.mark.parametrize(
    "ours, theirs", [("cycle", "REPEAT"), ("cycle-offset", "REPEAT_OFFSET"), ("ping-pong", "MIRROR")]
)
@pytest.mark.parametrize("mode", ["linear", "bezier"])
def test_cyclic_extrapolation_matches_the_cycles_modifier(blender, ours, theirs, mode):
    t, v = [0.0, 3.0, 5.0, 8.0], [0.0, 2.0, -1.0, 1.5]
    times = np.linspace(-20, 30, 401)
    track = Track([Key(a, b) for a, b in zip(t, v)], mode, ours)
    spec = {
        "keys": [{"t": a, "v": b, "interpolation": mode.upper()} for a, b in zip(t, v)],
        "cycles": [theirs, theirs],
        "times": times.tolist(),
    }
    (res,) = blender([spec])
    err = np.abs(track(times) - np.array(res["values"]))
    assert np.all(err <= _tolerance(track, times, 1e-4)), f"worst {err.max():.3g} at t={times[err.argmax()]:.4g}"


@pytest.mark.parametrize("smoothing", list(SMOOTHING))
@pytest.mark.parametrize("ours, theirs", [("cycle", "REPEAT"), ("cycle-offset", "REPEAT_OFFSET")])
def test_cyclic_handles_with_every_handle_type(blender, smoothing, ours, theirs):
    rng = np.random.default_rng(21)
    cases = []
    while len(cases) < 60:
        t, keys, spec_keys = _random_bezier_curve(rng, mixed=len(cases) >= 25)
        ends = {spec_keys[k][side][0] for k in (0, -1) for side in ("left", "right")}
        if smoothing != "none" and "AUTO_CLAMPED" in ends:
            continue  # a known gap: cyclic smoothing with auto-clamped end keys (see README)
        times = np.linspace(t[0] - 20, t[-1] + 20, 301)
        cases.append((Track(keys, "bezier", ours, smoothing=smoothing), times, spec_keys))
    results = blender(
        [
            {"keys": th, "cycles": [theirs, theirs], "times": times.tolist(), "auto_smoothing": SMOOTHING[smoothing]}
            for _, times, th in cases
        ]
    )
    for (track, times, theirs_keys), res in zip(cases, results):
        err = np.abs(track(times) - np.array(res["values"]))
        # Blender maps the time into the cycle in float32: its rounding grows with |t|, not the mapped time
        slope = np.abs(np.nan_to_num(track.derivative(times), posinf=1e9, neginf=1e9))
        tol = 1e-4 + slope * np.maximum(1.0, np.abs(times)) * 4 * F32_TIME + 1e-5 * np.abs(track(times))
        assert np.all(err <= tol), f"{theirs_keys}: worst {err.max():.3g} at t={times[err.argmax()]:.4g}"
