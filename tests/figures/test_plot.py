"""Curve plots: the demo scene's figure against the golden image in docs/ (a tolerance, not bytes)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from inbetweener import load_scene
from inbetweener.cli import demo_scene_path
from inbetweener.figures.curves import plot_scene

ROOT = Path(__file__).resolve().parents[2]
FIGURES = {
    "demo.png": demo_scene_path(),
    "interpolators.png": ROOT / "examples" / "interpolators.json",
    "easing.png": ROOT / "examples" / "easing.json",
    "orientation.png": ROOT / "examples" / "orientation.json",
}


@pytest.mark.slow
@pytest.mark.parametrize("figure", list(FIGURES))
def test_docs_figures_match_the_code(tmp_path, figure):
    out = tmp_path / figure
    plot_scene(load_scene(FIGURES[figure]), out)
    ours = np.asarray(Image.open(out).convert("RGB"), dtype=float)
    golden = np.asarray(Image.open(ROOT / "docs" / figure).convert("RGB"), dtype=float)
    assert ours.shape == golden.shape
    diff = np.abs(ours - golden)
    # anti-aliasing and font hinting may move a little; a wrong curve moves a lot
    assert diff.mean() < 1.0, f"mean difference {diff.mean():.2f}"
    assert (diff.max(axis=2) > 64).mean() < 0.002


def test_plot_draws_the_curve_where_the_track_is(tmp_path):
    # a one-track scene: the dark curve pixels must follow v = t on a square-ish panel
    scene = load_scene(
        {
            "inbetweener": 1,
            "duration": 1.0,
            "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]}}}],
        }
    )
    out = tmp_path / "line.png"
    plot_scene(scene, out)
    img = np.asarray(Image.open(out).convert("RGB"), dtype=float)
    blue = (img[:, :, 2] > 150) & (img[:, :, 0] < 80)  # matplotlib's default first color (#1f77b4)
    ys, xs = np.nonzero(blue)
    assert len(xs) > 200
    slope = np.polyfit(xs, -ys, 1)[0]
    assert slope > 0  # rising from left to right
    assert np.corrcoef(xs, ys)[0, 1] < -0.98  # a straight line


def test_rotations_figure_matches_the_code(tmp_path):
    from inbetweener.figures.rotations import plot_rotations

    tr = load_scene(ROOT / "examples" / "orientation.json").objects[0].tracks["orientation"]
    out = tmp_path / "rotations.png"
    plot_rotations(tr.times, tr.keys, out, title="leaf.orientation")
    ours = np.asarray(Image.open(out).convert("RGB"), dtype=float)
    golden = np.asarray(Image.open(ROOT / "docs" / "rotations.png").convert("RGB"), dtype=float)
    assert ours.shape == golden.shape and np.abs(ours - golden).mean() < 1.0


def test_path_figure_matches_the_code(tmp_path):
    from inbetweener.figures.path import plot_path

    ch = load_scene(ROOT / "examples" / "peach.json").objects[0].tracks["position"]
    out = tmp_path / "path.png"
    plot_path(ch.path, out, title=f"peach: length {ch.path.length:.6g}", position=ch, duration=1.0)
    ours = np.asarray(Image.open(out).convert("RGB"), dtype=float)
    golden = np.asarray(Image.open(ROOT / "docs" / "path.png").convert("RGB"), dtype=float)
    assert ours.shape == golden.shape and np.abs(ours - golden).mean() < 1.0


def test_rotations_keep_keyed_turns(tmp_path, capsys):
    """A 0 -> 720° spin: slerp turns 720° per time unit as bake does; the methods that cannot follow
    turns over half a revolution say so instead of plotting a shortened turn."""
    from inbetweener.cli import main

    keys = tmp_path / "spin.json"
    keys.write_text('[{"t": 0, "euler": [0, 0, 0]}, {"t": 1, "euler": [720, 0, 0]}]')
    assert main(["rotations", str(keys), "-o", str(tmp_path / "r.png")]) == 0
    out = capsys.readouterr().out
    assert "slerp    1\n" in out and "squad    not drawn: keys turn 720°" in out
    from inbetweener.figures.rotations import tracks
    from inbetweener.rotation.keys import key_quaternion, keyed_spins

    forms = [key_quaternion(k, "YXZ", True, "") for k in ({"euler": [0, 0, 0]}, {"euler": [720, 0, 0]})]
    slerp = tracks([0.0, 1.0], [q for q, _ in forms], spins=keyed_spins([f for _, f in forms]))["slerp"]
    np.testing.assert_allclose(np.degrees(np.linalg.norm(slerp(np.linspace(0.1, 0.9, 5), 1), axis=-1)), 720, rtol=1e-9)


def test_the_path_figure_shows_the_motion_that_bakes(tmp_path, capsys):
    """peach.json's ball eases in and out along its path: the figure's third panel is its own motion."""
    from inbetweener import load_scene
    from inbetweener.cli import main

    peach = ROOT / "examples" / "peach.json"
    assert main(["path", str(peach), "-o", str(tmp_path / "p.png"), "--object", "ball"]) == 0
    out = capsys.readouterr().out
    ratio = float(out.split("its speed curve: speed max/min ")[1].split()[0])
    ch = load_scene(peach).objects[1].tracks["position"]
    t = np.linspace(0, 1, 2001)
    v = np.linalg.norm(np.diff(ch(t), axis=0), axis=-1)
    assert ratio > 100 and v.max() / v.min() > 100  # slow at both ends, as its ease-in-out says


def test_shape_figures_use_the_renderers_y_down(tmp_path, monkeypatch):
    """The sword's tip is at y = +2.6 in its outline: down in the render, so down in the figures too."""
    import inbetweener.figures.curves as curves
    import inbetweener.figures.morph as morph
    from inbetweener import load_scene
    from inbetweener.morph.shape import EXAMPLES

    seen = []
    for module in (curves, morph):
        monkeypatch.setattr(module, "save_figure", lambda fig, *a, **k: seen.append(fig))
    curves.plot_scene(load_scene(ROOT / "examples" / "morph.json"), tmp_path / "a.png")
    morph.plot_strip(EXAMPLES["star"](), EXAMPLES["sword"](), 2, ["linear"], tmp_path / "b.png")
    axes = [ax for fig in seen for ax in fig.axes if ax.get_aspect() == 1.0]
    assert axes and all(ax.yaxis_inverted() for ax in axes)


@pytest.mark.slow
def test_components_are_named_as_bake_names_them_and_shape_times_sit_inside_their_panel(tmp_path, monkeypatch):
    """A 2-D value's legend reads x, y (bake's CSV columns), not [0], [1]; the times over a shape
    track's outlines are inside its panel (they overlapped the panel's title above it)."""
    import inbetweener.figures.curves as curves

    seen = []
    monkeypatch.setattr(curves, "save_figure", lambda fig, *a, **k: seen.append(fig))
    plot_scene(load_scene(ROOT / "examples" / "shapes.json"), tmp_path / "a.png")
    fig = seen[0]
    by_title = {ax.get_title(loc="left"): ax for ax in fig.axes}
    assert by_title["ball.position"].get_legend_handles_labels()[1] == ["x", "y"]
    shape = by_title["blade.outline"]
    fig.canvas.draw()
    box = shape.get_window_extent()
    times = [t for t in shape.texts if t.get_text().startswith("t=")]
    assert len(times) == 7
    for t in times:
        e = t.get_window_extent()
        assert box.x0 <= e.x0 and e.x1 <= box.x1 and box.y0 <= e.y0 and e.y1 <= box.y1, (t.get_text(), e, box)
