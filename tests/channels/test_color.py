"""Colors: parsing, published OKLab values, colorsys as the HSL oracle, CSS Color 4 interpolation rules."""

from __future__ import annotations

import colorsys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetweener import InputError, Key
from inbetweener.channels.color import ColorChannel
from inbetweener.color import from_srgb, parse_color, to_hex, to_srgb


@pytest.mark.parametrize(
    "text, rgba",
    [
        ("#f00", [1, 0, 0, 1]),
        ("#ff000080", [1, 0, 0, 128 / 255]),
        ("#0F08", [0, 1, 0, 136 / 255]),
        ("rgb(255, 128, 0)", [1, 128 / 255, 0, 1]),
        ("rgba(255, 0, 0, 0.25)", [1, 0, 0, 0.25]),
        ("rgb(100% 0% 50% / 50%)", [1, 0, 0.5, 0.5]),
        ("hsl(120, 100%, 50%)", [0, 1, 0, 1]),
        ("hsl(0.5turn 100% 25% / .5)", [0, 0.5, 0.5, 0.5]),
        ([0.1, 0.2, 0.3], [0.1, 0.2, 0.3, 1]),
        ([0.1, 0.2, 0.3, 0.4], [0.1, 0.2, 0.3, 0.4]),
    ],
)
def test_parse_color(text, rgba):
    np.testing.assert_allclose(parse_color(text), rgba, atol=1e-12)


@pytest.mark.parametrize("bad", ["#ff0000f", "#gg0000", "rgb(1, 2)", "hsl(red, 1%, 2%)", "blue-ish", [0.1, 0.2], 7])
def test_malformed_colors(bad):
    with pytest.raises(InputError, match="malformed color"):
        parse_color(bad)


@settings(max_examples=100, deadline=None)
@given(st.floats(0, 360, exclude_max=True), st.floats(0, 1), st.floats(0, 1))
def test_hsl_matches_colorsys(h, s, lightness):
    ours = parse_color(f"hsl({h!r}, {s * 100!r}%, {lightness * 100!r}%)")[:3]
    np.testing.assert_allclose(ours, colorsys.hls_to_rgb(h / 360, lightness, s), atol=1e-9)


def test_oklab_published_values():
    # Björn Ottosson's reference values for the sRGB primaries and white (as CSS Color 4 uses)
    rgb = np.array([[1, 1, 1], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    expected = np.array(
        [
            [1.0, 0.0, 0.0],
            [0.627955, 0.224863, 0.125846],
            [0.866440, -0.233888, 0.179498],
            [0.452014, -0.032457, -0.311528],
        ]
    )
    np.testing.assert_allclose(from_srgb(rgb, "oklab"), expected, atol=2e-6)


@pytest.mark.parametrize("space", ["srgb", "linear-srgb", "oklab", "oklch", "hsl"])
def test_round_trip(space):
    rgb = np.random.default_rng(5).uniform(0.02, 0.98, (200, 3))
    np.testing.assert_allclose(to_srgb(from_srgb(rgb, space), space), rgb, atol=1e-9)


def test_chapter_rgb_formula():
    c0, c1 = np.array([0.2, 0.6, 0.1]), np.array([0.9, 0.8, 0.7])  # frog green -> prince
    tr = ColorChannel([Key(0.0, list(c0)), Key(1.0, list(c1))], space="srgb")
    for t in (0.2, 0.4, 0.6, 0.8):
        np.testing.assert_allclose(tr(t)[:3], (1 - t) * c0 + t * c1, atol=1e-12)  # R(t) = (1-t) R0 + t R1 ...


def test_hue_methods_in_oklch():
    red, blue = parse_color("#ff0000"), parse_color("#0000ff")
    h_red, h_blue = from_srgb(np.array([red[:3], blue[:3]]), "oklch")[:, 2]
    expected_mid = {
        "shorter": (h_red + h_blue + 360) / 2 % 360,  # red 29° -> blue 264° the short way passes 326°
        "longer": (h_red + h_blue) / 2,
        "increasing": (h_red + h_blue) / 2,
        "decreasing": (h_red + h_blue + 360) / 2 % 360,
    }
    for method, mid in expected_mid.items():
        tr = ColorChannel([Key(0.0, "#ff0000"), Key(1.0, "#0000ff")], space="oklch", hue=method)
        hue = tr.track(0.5)[2] % 360  # in the interpolation space: the sRGB result is gamut-clipped
        assert hue == pytest.approx(mid, abs=1e-9), method


def test_alpha_is_premultiplied():
    # opaque red to transparent blue: halfway is still red (at half alpha), not purple
    tr = ColorChannel([Key(0.0, "rgb(255 0 0 / 1)"), Key(1.0, "rgb(0 0 255 / 0)")])
    np.testing.assert_allclose(tr(0.5), [1.0, 0.0, 0.0, 0.5], atol=1e-12)


def test_achromatic_hue_is_powerless():
    # white has no hue: white -> blue in oklch keeps blue's hue all the way
    tr = ColorChannel([Key(0.0, "#ffffff"), Key(1.0, "#0000ff")], space="oklch")
    h_blue = from_srgb(parse_color("#0000ff")[None, :3], "oklch")[0, 2]
    np.testing.assert_allclose(tr.track([0.0, 0.5, 1.0])[:, 2], h_blue, atol=1e-9)


def test_to_hex():
    assert to_hex(np.array([1, 0.5, 0, 1])) == "#ff8000"
    assert to_hex(np.array([1, 0, 0, 0.5])) == "#ff000080"


def test_bad_color_track_input_names_the_key():
    with pytest.raises(InputError, match=r"keys\[1\].v: malformed color"):
        ColorChannel([Key(0.0, "#ff0000"), Key(1.0, "#12")])
    with pytest.raises(InputError, match="hue method only applies"):
        ColorChannel([Key(0.0, "#ff0000"), Key(1.0, "#00ff00")], space="oklab", hue="longer")


def test_a_value_that_is_no_color_says_which_key_made_the_track_a_color_track():
    from inbetweener import load_scene

    doc = {
        "inbetweener": 1,
        "objects": [{"id": "a", "tracks": {"p": {"keys": [{"t": 0, "v": [240, 220]}, {"t": 1, "v": "red"}]}}}],
    }
    with pytest.raises(
        InputError,
        match=r"^objects\[0\]\.tracks\.p\.keys\[0\]\.v: malformed color \[240, 220\].*"
        r"\(keys\[1\]\.v is the color 'red', which makes the track a color track\)$",
    ):
        load_scene(doc)
    doc["objects"][0]["tracks"]["p"]["space"] = "oklab"  # asked for: the color space, not a key, says so
    with pytest.raises(InputError, match=r"malformed color \[240, 220\]") as e:
        load_scene(doc)
    assert "makes the track" not in str(e.value)


def test_a_color_on_a_key_bakes_exactly_in_every_space():
    from inbetweener import Key
    from inbetweener.channels.color import ColorChannel

    for space in ("srgb", "linear-srgb", "oklab", "oklch", "hsl"):
        tr = ColorChannel([Key(0, "#ff0000"), Key(1, "#ff8800"), Key(2, "rebeccapurple")], space=space)
        out = tr(np.array([-1.0, 0.0, 1.0, 2.0, 5.0]))
        np.testing.assert_array_equal(out[[0, 1, 4]], [[1, 0, 0, 1], [1, 0, 0, 1], [0.4, 0.2, 0.6, 1]])
        np.testing.assert_array_equal(out[2], [1, 0x88 / 255, 0, 1])
