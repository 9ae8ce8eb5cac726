"""A fuzzer over the scene loader, bake and a one-frame render: mutated examples must load, bake and
draw, or be refused with one located line — never a traceback, a hang or a NaN."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from inbetweener import InputError, load_scene
from inbetweener.errors import MAX_MESSAGE
from inbetweener.render.raster import draw_frame
from inbetweener.scene import bake
from scenes import document_paths

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = {p.name: json.loads(p.read_text()) for p in sorted((ROOT / "examples").glob("*.json"))}


NEW_VALUES = [
    1e300,
    -1e300,
    1e-300,
    -1.0,
    0,
    -0.0,
    math.nan,
    math.inf,
    3.5,
    10**20,
    "x" * 100_000,
    "",
    True,
    None,
    [],
    {},
    [[[[[[[[[[1]]]]]]]]]],
    [1, "2"],
    "#zz",
    "cubic-bezier(2,0,1,1)",
    "M 0 0 L",
    1e8,
    1e12,
    -1e12,
    1e11,
    "M 0 0 A 1e11 1e11 0 1 1 1 1",
    [1e12, 1e12],
    [0, 0],
    [[0, 0], [0, 0], [0, 0]],
    "steps(1000000000)",
    1e-9,
]


@st.composite
def mutated(draw):
    name = draw(st.sampled_from(sorted(EXAMPLES)))
    doc = copy.deepcopy(EXAMPLES[name])
    for _ in range(draw(st.integers(1, 3))):
        spots = [p for p, _ in document_paths(doc) if p]
        where = draw(st.sampled_from(spots))
        parent = doc
        for p in where[:-1]:
            parent = parent[p]
        how = draw(st.sampled_from(["set", "delete", "add", "nest"]))
        if how == "delete" and isinstance(parent, dict):
            del parent[where[-1]]
        elif how == "add" and isinstance(parent, dict):
            parent[draw(st.sampled_from(["zzz", "ease", "interpolation", "kind", "v", "t"]))] = copy.deepcopy(
                draw(st.sampled_from(NEW_VALUES))
            )
        elif how == "nest":
            parent[where[-1]] = [[[parent[where[-1]]]]]
        else:
            parent[where[-1]] = copy.deepcopy(draw(st.sampled_from(NEW_VALUES)))
    return name, doc


def _run(name: str, doc: dict) -> None:
    try:
        scene = load_scene(doc, base=ROOT / "examples")
        times = np.linspace(0, scene.duration, 5)
        baked = bake(scene, times)
        json.dumps(baked, allow_nan=False)
        if any(o.shape is not None for o in scene.objects):
            draw_frame(scene, 0.0, scale=0.05)
    except InputError as e:
        text = str(e)
        assert "\n" not in text and len(text) <= 2 * MAX_MESSAGE + 40, text[:500]


@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck), database=None)
@given(mutated())
def test_mutated_examples_load_or_are_refused_in_one_line(case):
    _run(*case)


# crashes the fuzzer found, kept
FOUND = [
    # an ARAP morph of a self-intersecting outline: scipy's "Factor is exactly singular" while drawing
    (
        "morph.json",
        {
            "inbetweener": 1,
            "name": "Shape keyframes: the chapter's star becomes a sword",
            "fps": 4,
            "duration": 2.0,
            "objects": [
                {
                    "id": "blade",
                    "tracks": {
                        "outline": {
                            "type": "shape",
                            "method": "arap",
                            "ease": "ease-in-out",
                            "keys": [
                                {
                                    "t": 0,
                                    "points": [
                                        [0.0, 2.0],
                                        [-0.306, 0.739],
                                        [-1.414, 1.414],
                                        [-0.739, 0.306],
                                        [-2.0, 0.0],
                                        [-1.0, -0.306],
                                        [-1.414, -1.414],
                                        [-0.306, -0.739],
                                        [0.0, -2.0],
                                        [0.306, -0.739],
                                        [1.414, -1.414],
                                        [-1.0, -0.306],
                                        [2.0, 0.0],
                                        [0.739, 0.306],
                                        [1.414, 1.414],
                                        [0.306, 0.739],
                                    ],
                                },
                                {
                                    "t": 2,
                                    "points": [
                                        [0, 2.6],
                                        [-0.25, 2.2],
                                        [-0.25, 0.2],
                                        [-1.0, 0.2],
                                        [-1.0, -0.1],
                                        [-0.25, -0.1],
                                        [-0.25, -1.1],
                                        [-0.15, -1.3],
                                        [0, -1.6],
                                        [0.15, -1.3],
                                        [0.25, -1.1],
                                        [0.25, -0.1],
                                        [1.0, -0.1],
                                        [1.0, 0.2],
                                        [0.25, 0.2],
                                        [0.25, 2.2],
                                    ],
                                },
                            ],
                        }
                    },
                }
            ],
        },
    ),
]


FOUND.append(  # a color track's key of three lists of two numbers: a ValueError from np.concatenate
    (
        "ball.json",
        {
            "inbetweener": 1,
            "objects": [
                {
                    "id": "ball",
                    "tracks": {
                        "tint": {
                            "space": "oklch",
                            "hue": "shorter",
                            "keys": [{"t": 0, "v": "#ff0000"}, {"t": 2, "v": [[0, 0], [0, 0], [0, 0]]}],
                        }
                    },
                }
            ],
        },
    )
)


@pytest.mark.parametrize("name, doc", FOUND)
def test_what_the_fuzzer_found(name, doc):
    _run(name, doc)
