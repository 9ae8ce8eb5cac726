"""Shape channels: outlines as keys, with the one extrapolation layer every keyed channel shares."""

import numpy as np
import pytest

from inbetweener import load_scene

SQUARE = [[-10, -10], [10, -10], [10, 10], [-10, 10]]
WIDE = [[-30, -5], [30, -5], [30, 5], [-30, 5]]


def _track(extrapolation):
    scene = load_scene(
        {
            "inbetweener": 1,
            "duration": 5,
            "objects": [
                {
                    "id": "s",
                    "shape": {"kind": "polygon", "points": SQUARE},
                    "tracks": {
                        "outline": {
                            "type": "shape",
                            "extrapolation": extrapolation,
                            "keys": [{"t": 0, "points": SQUARE}, {"t": 2, "points": WIDE}],
                        }
                    },
                }
            ],
        }
    )
    return scene.objects[0].tracks["outline"]


@pytest.mark.parametrize("extrapolation", ["cycle", "ping-pong", "cycle-offset", "constant", "linear"])
def test_an_outline_track_cycles_like_every_other_track(extrapolation):
    tr = _track(extrapolation)
    a, b = np.array(SQUARE, float), np.array(WIDE, float)
    inside = tr(np.array([0.5]))[0]
    np.testing.assert_allclose(inside, 0.75 * a + 0.25 * b)
    later = tr(np.array([2.5]))[0]
    expected = {
        "cycle": inside,  # the next lap starts over
        "ping-pong": 0.25 * a + 0.75 * b,  # and comes back
        "cycle-offset": inside + (b - a),  # a lap further on
        "constant": b,
        "linear": b + 0.25 * (b - a),  # on at the end's rate
    }[extrapolation]
    np.testing.assert_allclose(later, expected, atol=1e-6)
