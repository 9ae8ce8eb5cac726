"""The chapter's worked project: falling leaves and petals, as a generated scene model.

Each leaf (or petal) is a card in 3-D.  Its position is a keyframed path, a centripetal
Catmull-Rom through keys that swing left and right as it falls, travelled along by a speed curve
(progress by arc length, a Hermite curve through the keys) that slows at the end of each swing as a
pendulum does and hurries through the middle; its
tumbling orientation is keyed as Euler angles (YXZ, degrees) at the same times and interpolated by
a quaternion spline (squad), so there are no flips and no gimbal-lock jumps.  The artwork is drawn
from outlines made here, nothing is downloaded, and everything comes from one seeded generator,
so the same seed always gives the same scene and film.

World units: the camera is 1000 units in front of the z = 0 plane with a 40° vertical field of
view, so one unit at z = 0 is about one pixel of a 720-line frame.
"""

from __future__ import annotations

import numpy as np

from .. import model as m
from ..model import SCENE_VERSION
from ..path import Curve
from ..path.arclength import measure_all

KINDS = ("leaves", "petals")
CAMERA_Z, FOV = 1000.0, 40.0

_STYLE = {
    "leaves": {
        "background": ["#8fb0cc", "#d9c9a8", "#e9b57c"],
        "colors": ["#b8361f", "#d2571b", "#e58e1a", "#eab52b", "#9c4a1a", "#7f2a17", "#c9782f"],
        "size": (40, 70),
        "count": 60,
        "fall": (130, 230),
        "sway": (40, 110),
        "step": 0.7,
        "shade": 0.45,
    },
    "petals": {
        "background": ["#c7ddf0", "#eef1f6", "#f7e3ea"],
        "colors": ["#f7c6d9", "#f3a9c4", "#fbdde8", "#f09bb9", "#fff0f5", "#eab0c8"],
        "size": (26, 40),
        "count": 80,
        "fall": (70, 140),
        "sway": (50, 130),
        "step": 0.55,
        "shade": 0.25,
    },
}


def _round(a, digits: int = 2):
    return np.round(np.asarray(a, dtype=float), digits).tolist()


# --------------------------------------------------------------------------- artwork
def leaf_outline(kind: int, size: float, n: int = 72) -> np.ndarray:
    """Outline (n, 2) of one of four leaf forms, stem down (+y), tip up, about ``size`` long."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)  # angle from the tip, clockwise
    if kind == 0:  # elm: an ovate blade with a fine serrated edge
        r = 1 - 0.06 * np.abs(np.sin(18 * a))
        x, y = 0.36 * np.sin(a) * r, -0.5 * np.cos(a) * (1 + 0.15 * np.cos(a))
    elif kind == 1:  # maple: five pointed lobes
        lobes = 0.5 * (0.62 + 0.38 * np.abs(np.cos(2.5 * a)) ** 3)
        x, y = lobes * np.sin(a), -lobes * np.cos(a)
    elif kind == 2:  # birch: a broad heart-based blade with a drawn-out tip
        r = 0.45 * (1 - 0.35 * np.cos(a) ** 8) * (1 + 0.25 * np.cos(a))
        x, y = r * np.sin(a) * 0.9, -r * np.cos(a) - 0.06
    else:  # willow: long and narrow
        x, y = 0.14 * np.sin(a) * (1 - 0.3 * np.cos(a)), -0.5 * np.cos(a)
    return np.c_[x, y] * size


def petal_outline(size: float, n: int = 48) -> np.ndarray:
    """A cherry petal: a rounded blade narrowing to its base, with a notch at the tip."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 0.5 * (0.75 + 0.25 * np.cos(a)) * (1 - 0.3 * np.exp(-((np.angle(np.exp(1j * a)) / 0.18) ** 2)))
    x, y = 0.8 * r * np.sin(a), -r * np.cos(a)
    return np.c_[x, y] * size


def swing_speeds(points: list[np.ndarray], times: list[np.ndarray], slow: float = 0.45) -> list[list[m.Key]]:
    """For each path (its key points and times), speed-curve keys (progress 0 -> 1 by arc length)
    reaching each path key at its time, with the speed there ``slow`` times the mean of the two
    segments beside it (monotone: 0 < slow < 3); the paths measured together (measure_all)."""
    paths = [Curve.catmull_rom(p, 0.5).with_tolerance(1e-9) for p in points]  # the keys are rounded to 1e-6 anyway
    measure_all(paths)
    out = []
    for path, p, tt in zip(paths, points, times):
        s = path.arc_length(np.arange(len(p), dtype=float)) / path.length
        secant = np.gradient(s, tt)  # central differences inside, one-sided at the ends
        out.append(
            [
                m.Key(t=round(float(t), 4), v=round(float(v), 6), tangent=round(float(slow * d), 6))
                for t, v, d in zip(tt, s, secant)
            ]
        )
    return out


def _mix(hex_color: str, toward: float, amount: float) -> str:
    """The color moved ``amount`` of the way toward white (toward = 255) or black (0)."""
    rgb = np.array([int(hex_color[i : i + 2], 16) for i in (1, 3, 5)], dtype=float)
    out = rgb + (toward - rgb) * amount
    return "#" + "".join(f"{int(round(c)):02x}" for c in out)


# --------------------------------------------------------------------------- the scene
def falling_scene(
    kind: str = "leaves",
    count: int | None = None,
    seed: int = 7,
    width: int = 1280,
    height: int = 720,
    fps: float = 30.0,
    duration: float = 6.0,
) -> m.Scene:
    """A scene of ``count`` leaves or petals drifting down (``inbetweener.dump`` gives its file)."""
    if kind not in KINDS:
        raise ValueError(f"unknown demo {kind!r}; expected one of {', '.join(KINDS)}")
    style = _STYLE[kind]
    count = style["count"] if count is None else int(count)
    rng = np.random.default_rng(seed)
    tan = np.tan(np.radians(FOV / 2))
    aspect = width / height
    leaves = []
    for i in range(count):
        z = float(rng.uniform(-700, 350))
        half_h = (CAMERA_Z - z) * tan  # the visible half-height at this depth
        half_w = half_h * aspect
        size = float(rng.uniform(*style["size"]))
        speed = float(rng.uniform(*style["fall"]))  # units per second, downward
        sway = float(rng.uniform(*style["sway"]))
        step = style["step"] * float(rng.uniform(0.8, 1.25))
        # spread the starts from low in the frame to a whole fall above it: full from the first frame to the last
        y0 = float(rng.uniform(-0.8 * half_h, half_h + size + 0.85 * speed * duration))
        x0 = float(rng.uniform(-half_w, half_w))
        n_keys = int(np.ceil(duration / step)) + 2
        times = np.arange(n_keys) * step
        side = rng.choice([-1.0, 1.0])
        xs = (
            x0
            + side * sway * (-1.0) ** np.arange(n_keys) * rng.uniform(0.6, 1.0, n_keys)
            + rng.normal(0, 8, n_keys).cumsum()
        )
        ys = y0 - speed * times - rng.normal(0, 6, n_keys) * np.arange(n_keys) ** 0.5
        zs = z + rng.normal(0, 15, n_keys).cumsum()
        points = np.c_[xs, ys, zs]
        # tumbling: heading and roll wander, the pitch flutters with each swing (< 180° per key: one way round)
        yaw = float(rng.uniform(-180, 180)) + rng.uniform(-70, 70, n_keys).cumsum()
        pitch = side * (-1.0) ** np.arange(n_keys) * rng.uniform(20, 65, n_keys)
        roll = float(rng.uniform(-180, 180)) + rng.uniform(-40, 110, n_keys).cumsum()
        color = style["colors"][int(rng.integers(len(style["colors"])))]
        if kind == "leaves":
            outline = leaf_outline(int(rng.integers(4)), size)
            vein = m.SceneObject(
                id=f"vein{i}",
                shape=m.shapes.PathShape(
                    kind="path",
                    svg=f"M0,{0.5 * size:.2f} L0,{-0.42 * size:.2f}",
                    fill=None,
                    stroke=_mix(color, 0, 0.45),
                    stroke_width=max(1.0, size / 40),
                ),
            )
            children = [vein]
        else:
            outline = petal_outline(size)
            children = []
        leaves.append((i, outline, color, points, times, yaw, pitch, roll, children))
    speeds = swing_speeds([np.round(leaf[3], 2) for leaf in leaves], [leaf[4] for leaf in leaves])
    objects = [
        m.SceneObject(
            id=f"{kind[:-1] if kind == 'petals' else 'leaf'}{i}",
            shape=m.shapes.Polygon(
                kind="polygon", points=_round(outline, 2), fill=color, back=_mix(color, 255, 0.35), shade=style["shade"]
            ),
            path=m.PathSpec(
                points=_round(points, 2),
                curve="catmull-rom",
                alpha=0.5,
                progress="normalized",
                speed=m.ValueTrack(interpolation="hermite", keys=speed),
            ),
            tracks={
                "orientation": m.OrientationTrack(
                    interpolation="squad",
                    order="YXZ",
                    keys=[
                        m.OrientationKey(t=round(float(t), 4), euler=_round([yw, pt, rl], 1))
                        for t, yw, pt, rl in zip(times, yaw, pitch, roll)
                    ],
                )
            },
            **({"children": children} if children else {}),
        )
        for (i, outline, color, points, times, yaw, pitch, roll, children), speed in zip(leaves, speeds)
    ]
    return m.Scene(
        inbetweener=SCENE_VERSION,
        name=f"falling {kind} (seed {seed})",
        canvas=m.Canvas(width=width, height=height, background=style["background"]),
        fps=fps,
        duration=duration,
        camera=m.Camera(position=[0, 0, CAMERA_Z], look_at=[0, 0, 0], fov=FOV),
        objects=objects,
    )
