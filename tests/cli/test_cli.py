"""The command line as a user meets it: outputs, one-line errors, exit code 2, no partial files."""

from __future__ import annotations

import codecs
import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from inbetweener.cli import main

ROOT = Path(__file__).resolve().parents[2]
BALL = str(ROOT / "examples" / "ball.json")


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_bake_json_to_stdout(capsys):
    code, out, _ = run(["bake", BALL, "--times", "0,0.5,1"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["times"] == [0, 0.5, 1]
    assert set(data["objects"]["ball"]) == {"x", "y", "tint"}
    assert len(data["objects"]["ball"]["tint"][0]) == 4


def test_bake_csv_file_with_fps(tmp_path, capsys):
    out = tmp_path / "ball.csv"
    code, _, _ = run(["bake", BALL, "--fps", "10", "-o", str(out)], capsys)
    assert code == 0
    rows = list(csv.reader(io.StringIO(out.read_text())))
    assert rows[0][:3] == ["time", "ball.x", "ball.y"]
    assert len(rows) == 1 + 20  # 2 s at 10 fps: frames i/10, i < 20
    assert [p.name for p in tmp_path.iterdir()] == ["ball.csv"]  # no temp file left


def test_inbetween_values_and_colors(capsys):
    code, out, _ = run(["inbetween", "0", "315", "-n", "3"], capsys)
    assert code == 0
    assert [float(line.split("\t")[1]) for line in out.splitlines()] == pytest.approx([78.75, 157.5, 236.25])
    code, out, _ = run(["inbetween", "#000000", "#ffffff", "-n", "1"], capsys)
    assert out.split("\t")[1] == "#808080"
    code, out, _ = run(["inbetween", "1,2", "3,6", "-n", "1"], capsys)
    assert out.strip().endswith("2, 4")


def test_schema_prints_json(capsys):
    code, out, _ = run(["schema"], capsys)
    assert code == 0 and json.loads(out)["title"].startswith("inbetweener scene")


@pytest.mark.slow
def test_plot_and_demo_write_pngs(tmp_path, capsys):
    assert run(["plot", BALL, "-o", str(tmp_path / "c.png")], capsys)[0] == 0
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert run(["demo", "curves", "-o", str(tmp_path / "demo")], capsys)[0] == 0
    assert {p.name for p in (tmp_path / "demo").iterdir()} == {"demo.csv", "demo.png"}


@pytest.mark.slow
def test_console_script_and_help():
    exe = Path(sys.executable).with_name("inbetweener")
    for sub in (
        [],
        ["bake"],
        ["plot"],
        ["inbetween"],
        ["rotations"],
        ["path"],
        ["morph-shapes"],
        ["morph"],
        ["render"],
        ["schema"],
        ["demo"],
    ):
        proc = subprocess.run([str(exe), *sub, "--help"], capture_output=True, text=True)
        assert proc.returncode == 0 and "usage: inbetweener" in proc.stdout


SCENE_OK = {"inbetweener": 1, "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]}}}]}


def _with_key(key, index=1, **track):
    doc = json.loads(json.dumps(SCENE_OK))
    doc["objects"][0]["tracks"]["x"]["keys"][index].update(key)
    doc["objects"][0]["tracks"]["x"].update(track)
    return json.dumps(doc)


BAD = [
    ("dup.json", _with_key({"t": 0}), "objects[0].tracks.x.keys[1].t: key times must increase strictly"),
    ("back.json", _with_key({"t": -1}), "objects[0].tracks.x.keys[1].t: key times must increase strictly"),
    (
        "nan.json",
        _with_key({"v": "NaN"}).replace('"NaN"', "NaN"),
        "objects[0].tracks.x.keys[1].v: expected a finite number",
    ),
    (
        "inf.json",
        _with_key({"t": "I"}).replace('"I"', "-Infinity"),
        "objects[0].tracks.x.keys[1].t: expected a finite number",
    ),
    (
        "inf.yaml",
        "inbetweener: 1\nobjects: [{id: a, tracks: {x: {keys: [{t: 0, v: 0}, {t: 1, v: .inf}]}}}]\n",
        "objects[0].tracks.x.keys[1].v: expected a finite number",
    ),
    (
        "shape.json",
        _with_key({"v": [1, 2]}),
        "objects[0].tracks.x.keys[1].v: value has shape [2] but key 0 has shape []",
    ),
    (
        "mode.json",
        _with_key({"interpolation": "cubic"}),
        "objects[0].tracks.x.keys[1].interpolation: unknown interpolation 'cubic'",
    ),
    (
        "ease.json",
        _with_key({"ease": "cubic-bezier(0.1, 0.2)"}, index=0),
        "objects[0].tracks.x.keys[0].ease: malformed cubic-bezier()",
    ),
    (
        "xrange.json",
        _with_key({"ease": "cubic-bezier(1.5, 0, 0.5, 1)"}, index=0),
        "objects[0].tracks.x.keys[0].ease: cubic-bezier x1 = 1.5 is outside [0, 1]",
    ),
    (
        "htype.json",
        _with_key({"handles": {"left": {"type": "free", "dt": -0.2}}}, index=1, interpolation="bezier"),
        "objects[0].tracks.x.keys[1].handles.left: a 'free' handle needs both dt and dv",
    ),
    (
        "hname.json",
        _with_key({"handles": {"left": {"type": "smooth"}}}, index=1, interpolation="bezier"),
        "objects[0].tracks.x.keys[1].handles.left.type: unknown value 'smooth'",
    ),
    ("syntax.json", '{"inbetweener": 1,\n "objects": [}', "line 2 column 14: JSON syntax error"),
    ("syntax.yaml", "inbetweener: 1\nobjects: [\n  {id: a\n", "YAML syntax error"),
    ("missing.json", None, "no such file"),
    (
        "latin1.json",
        '{"inbetweener": 1, "name": "caf\xe9", "objects": []}'.encode("latin-1"),
        "cannot read the file: not UTF-8 text (byte 0xe9 at offset 31)",
    ),
]


@pytest.mark.parametrize(
    "encoding, suffix",
    [("utf-8-sig", ".json"), ("utf-8-sig", ".yaml"), ("utf-16", ".json"), ("utf-16-be", ".yaml"), ("utf-32", ".json")],
)
def test_scenes_with_a_byte_order_mark_are_read_as_editors_write_them(tmp_path, capsys, encoding, suffix):
    """Notepad writes UTF-8 with a BOM, PowerShell UTF-16: the mark says how to read the file."""
    text = (
        '{"inbetweener": 1, "name": "café", "objects": [{"id": "a", "tracks": {"v": {"keys": [{"t": 0, "v": 2}]}}}]}'
        if suffix == ".json"
        else "inbetweener: 1\nname: café\nobjects:\n  - id: a\n    tracks: {v: {keys: [{t: 0, v: 2}]}}\n"
    )
    data = text.encode(encoding)
    if encoding == "utf-16-be":
        data = codecs.BOM_UTF16_BE + data
    (tmp_path / f"s{suffix}").write_bytes(data)
    code, stdout, err = run(["bake", str(tmp_path / f"s{suffix}"), "--times", "0"], capsys)
    assert code == 0 and json.loads(stdout)["objects"] == {"a": {"v": [2.0]}}, err


@pytest.mark.parametrize("name, text, message", BAD, ids=[b[0] for b in BAD])
@pytest.mark.parametrize("command", ["bake", "plot"])
def test_bad_input_one_line_exit_2_no_output(tmp_path, capsys, name, text, message, command):
    scene = tmp_path / name
    if isinstance(text, bytes):
        scene.write_bytes(text)
    elif text is not None:
        scene.write_text(text)
    out = tmp_path / "out" / ("result.json" if command == "bake" else "result.png")
    code, stdout, err = run([command, str(scene), "-o", str(out)], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"inbetweener: error: {scene}: ")
    assert message in lines[0]
    assert not out.exists() and (not out.parent.exists() or not any(out.parent.iterdir()))
    assert stdout == ""


@pytest.mark.parametrize(
    "args, message",
    [
        (["bake", BALL, "--fps", "-2"], "expected a positive number"),
        (["bake", BALL, "--times", "0,a"], "expected comma-separated numbers"),
        (["bake", BALL, "--fps", "2", "--times", "1"], "not allowed with argument"),
        (["inbetween", "#ff0000", "3", "-n", "2"], "both be colors or both be numbers"),
        (["inbetween", "1,2", "3", "-n", "2"], "A has 2 components but B has 1"),
        (["inbetween", "1", "2", "-n", "2", "--ease", "wobble"], "--ease: unknown easing 'wobble'"),
        (["frobnicate"], "invalid choice"),
        (["bake", BALL, "--times", "0,,1"], "(item 2: '')"),  # a number left out is a typo, not a time fewer
        # counts that would make a command hang or fill the memory are refused before any work
        (["inbetween", "1", "2", "-n", "0"], "argument -n: expected a whole number of at least 1, got '0'"),
        (["inbetween", "1", "2", "-n", "100000000"], "argument -n: expected at most 1,000,000, got 100000000"),
        (
            ["path", str(ROOT / "examples" / "peach.json"), "-o", "p.png", "-n", "1"],
            "-n/--samples: expected a whole number of at least 2",
        ),
        (
            ["path", str(ROOT / "examples" / "peach.json"), "-o", "p.png", "-n", "100000"],
            "-n/--samples: expected at most 10,000",
        ),
        (["morph-shapes", "star", "sword", "-n", "101", "-o", "m.png"], "argument -n: expected at most 100, got 101"),
        (["morph", "a.png", "b.png", "-n", "20000", "-o", "m.gif"], "argument -n: expected at most 10,000, got 20000"),
        (["demo", "leaves", "--count", "100000"], "argument --count: expected at most 5,000, got 100000"),
    ],
)
def test_bad_arguments_are_one_line(capsys, tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)  # the outputs named are refused before they are written: none appears here
    try:
        code = main(args)
    except SystemExit as e:  # argparse's own errors
        code = e.code
    _, err = capsys.readouterr()
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and message in err
    assert list(tmp_path.iterdir()) == []


def test_bake_matches_the_library(capsys):
    code, out, _ = run(["bake", BALL, "--times", "0.1,0.7,1.9"], capsys)
    from inbetweener import load_scene

    tr = load_scene(BALL).objects[0].tracks["x"]
    np.testing.assert_allclose(json.loads(out)["objects"]["ball"]["x"], tr(np.array([0.1, 0.7, 1.9])))


@pytest.mark.slow
def test_rotations_compares_methods(tmp_path, capsys):
    out = tmp_path / "cmp.png"
    code, stdout, _ = run(["rotations", str(ROOT / "examples" / "orientation.json"), "-o", str(out)], capsys)
    assert code == 0 and out.read_bytes()[:4] == b"\x89PNG"
    ratios = {line.split()[0]: float(line.split()[1]) for line in stdout.splitlines()[1:]}
    assert set(ratios) == {"euler", "matrix", "slerp", "squad", "bspline"}
    assert ratios["slerp"] == pytest.approx(1.0) and ratios["euler"] > 1.2
    keys = tmp_path / "keys.json"
    keys.write_text(json.dumps([{"t": 0, "euler": [0, 0, 0]}, {"t": 1, "euler": [170, 85, 120]}]))
    assert run(["rotations", str(keys), "-o", str(tmp_path / "k.png")], capsys)[0] == 0


@pytest.mark.parametrize(
    "content, message",
    [
        ([{"t": 0, "euler": [0, 0, 0], "order": "XXZ"}, {"t": 1, "euler": [1, 0, 0]}], "meaningless Euler order"),
        ([{"t": 0, "quat": [0, 0, 0, 0]}, {"t": 1, "euler": [1, 0, 0]}], "zero quaternion"),
        ([{"t": 0, "euler": [0, 0, 0]}], "at least two keys"),
        ({"inbetweener": 1, "objects": []}, "no orientation track"),
    ],
)
def test_rotations_bad_input(tmp_path, capsys, content, message):
    src = tmp_path / "in.json"
    src.write_text(json.dumps(content))
    out = tmp_path / "o.png"
    code, _, err = run(["rotations", str(src), "-o", str(out)], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1 and not out.exists()


def test_path_figure_and_ratios(tmp_path, capsys):
    out = tmp_path / "path.png"
    code, stdout, _ = run(["path", str(ROOT / "examples" / "peach.json"), "-o", str(out)], capsys)
    assert code == 0 and out.read_bytes()[:4] == b"\x89PNG"
    lines = stdout.splitlines()
    assert lines[0].startswith("peach: length 814.17")
    ratios = [float(line.rsplit(" ", 1)[1]) for line in lines[1:]]
    assert ratios[0] > 1.9 and ratios[1] == pytest.approx(1.0, abs=1e-4)
    code, _, err = run(["path", BALL, "-o", str(tmp_path / "x.png")], capsys)
    assert code == 2 and "no object with a path" in err


def test_plot_draws_every_kind_of_channel_and_refuses_an_empty_scene(tmp_path, capsys):
    root = Path(__file__).resolve().parents[2]
    out = tmp_path / "fp.png"
    assert main(["plot", str(root / "examples" / "frog-prince.json"), "-o", str(out)]) == 0  # an image morph
    assert out.stat().st_size > 1000
    empty = tmp_path / "empty.json"
    empty.write_text('{"inbetweener": 1, "objects": [{"id": "a"}]}')
    code = main(["plot", str(empty), "-o", str(tmp_path / "e.png")])
    err = capsys.readouterr().err
    assert code == 2 and f"{empty}: the scene has no tracks to plot" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "e.png").exists()


def test_csv_columns_name_components(tmp_path):
    doc = {
        "inbetweener": 1,
        "objects": [
            {
                "id": "o",
                "tracks": {
                    "p": {"keys": [{"t": 0, "v": [0, 1, 2]}]},
                    "c": {"keys": [{"t": 0, "v": "#ff0000"}]},
                    "q": {"type": "orientation", "keys": [{"t": 0, "euler": [0, 0, 0]}]},
                    "m": {"keys": [{"t": 0, "v": [1, 2, 3, 4, 5]}]},
                },
            }
        ],
    }
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(doc))
    assert main(["bake", str(scene), "-o", str(tmp_path / "b.csv"), "--times", "0"]) == 0
    header = (tmp_path / "b.csv").read_text().splitlines()[0].split(",")
    assert header == [
        "time",
        "o.p.x",
        "o.p.y",
        "o.p.z",
        "o.c.r",
        "o.c.g",
        "o.c.b",
        "o.c.a",
        "o.q.w",
        "o.q.x",
        "o.q.y",
        "o.q.z",
        "o.m.0",
        "o.m.1",
        "o.m.2",
        "o.m.3",
        "o.m.4",
    ]


def test_frames_are_counted_as_editors_do(tmp_path, capsys):
    """A 2 s scene at 30 fps is 60 frames at i/30, exactly 2 s long; --include-end adds t = 2."""
    scene = tmp_path / "s.json"
    scene.write_text(
        json.dumps(
            {
                "inbetweener": 1,
                "fps": 30,
                "duration": 2,
                "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0, "v": 0}, {"t": 2, "v": 60}]}}}],
            }
        )
    )
    assert main(["bake", str(scene), "-o", str(tmp_path / "b.json")]) == 0
    baked = json.loads((tmp_path / "b.json").read_text())
    assert len(baked["times"]) == 60 and baked["times"][-1] == 59 / 30
    assert main(["bake", str(scene), "--include-end", "-o", str(tmp_path / "e.json")]) == 0
    assert json.loads((tmp_path / "e.json").read_text())["times"][-1] == 2.0


def test_an_unknown_ease_on_the_last_key_is_refused(tmp_path, capsys):
    scene = tmp_path / "s.json"
    track = {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 5, "ease": "bogus"}]}
    scene.write_text(json.dumps({"inbetweener": 1, "objects": [{"id": "a", "tracks": {"x": track}}]}))
    assert main(["bake", str(scene)]) == 2
    assert "keys[1].ease: unknown easing 'bogus'" in capsys.readouterr().err


@pytest.mark.parametrize(
    "last",
    [
        {"ease": "ease-in"},
        {"interpolation": "bezier"},
        {"interpolation": "linear", "ease": "elastic-out", "back": 2.0, "amplitude": 1.5, "period": 0.3},
        {"handles": {"left": {"type": "auto-clamped"}, "right": {"type": "free", "dt": 0.4, "dv": 3}}},
    ],
)
def test_what_blender_stores_on_the_last_key_loads_inert(tmp_path, last):
    """Blender keeps interpolation, easing (and its parameters) and both handles on every key, the last
    one included: they load, and shape nothing, since no segment leaves the last key."""
    plain = {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 5}]}
    stored = {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 5, **last}]}
    out = {}
    for name, track in (("plain", plain), ("stored", stored)):
        scene = tmp_path / f"{name}.json"
        scene.write_text(json.dumps({"inbetweener": 1, "objects": [{"id": "a", "tracks": {"x": track}}]}))
        assert main(["bake", str(scene), "--include-end", "-o", str(tmp_path / f"{name}.out.json")]) == 0
        out[name] = json.loads((tmp_path / f"{name}.out.json").read_text())
    assert out["stored"] == out["plain"]


def test_what_blender_stores_on_the_last_orientation_key_loads_inert(tmp_path):
    keys = [{"t": 0, "euler": [0, 0, 0]}, {"t": 1, "euler": [0, 90, 0]}]
    scene = {"inbetweener": 1, "objects": [{"id": "a", "tracks": {"x": {"type": "orientation", "keys": keys}}}]}
    baked = []
    for ease in (None, "ease-in"):
        if ease:
            keys[-1]["ease"] = ease
        (tmp_path / "s.json").write_text(json.dumps(scene))
        assert main(["bake", str(tmp_path / "s.json"), "-o", str(tmp_path / "b.json")]) == 0
        baked.append(json.loads((tmp_path / "b.json").read_text()))
    assert baked[0] == baked[1]


def test_the_last_keys_interpolation_acts_with_linear_extrapolation():
    """In Blender the end key's mode picks the linear extrapolation (step: flat), so it is kept there."""
    from inbetweener import load_scene

    doc = {
        "inbetweener": 1,
        "objects": [
            {
                "id": "a",
                "tracks": {
                    "x": {
                        "extrapolation": "linear",
                        "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1, "interpolation": "step"}],
                    }
                },
            }
        ],
    }
    assert load_scene(doc).objects[0].tracks["x"](2.0) == 1.0


def test_no_command_prints_the_help_and_version_is_known(capsys):
    assert main([]) == 0
    assert "bake" in capsys.readouterr().out
    assert main(["--version"]) == 0 and capsys.readouterr().out.startswith("inbetweener ")


@pytest.mark.slow
@pytest.mark.parametrize("suffix", [".svg", ".pdf", ".jpg"])
def test_plot_writes_the_format_its_name_asks_for(tmp_path, suffix):
    out = tmp_path / f"a{suffix}"
    assert main(["plot", str(BALL), "-o", str(out)]) == 0
    head = out.read_bytes()[:8]
    assert {".svg": b"<?xml", ".pdf": b"%PDF", ".jpg": b"\xff\xd8"}[suffix] in head


def test_plot_refuses_a_format_it_cannot_write(tmp_path, capsys):
    assert main(["plot", str(BALL), "-o", str(tmp_path / "a.gif")]) == 2
    err = capsys.readouterr().err
    assert "-o: unsupported figure format '.gif'" in err and not (tmp_path / "a.gif").exists()


SHAPES = Path(__file__).resolve().parents[2] / "examples" / "shapes.json"


@pytest.mark.parametrize(
    "args, message",
    [
        (["-o", "{tmp}/shot.%04d.exr"], "-o: unsupported image format '.exr': frame sequences are .png"),
        (["-o", "{tmp}/r/shot_%d_%d.png"], "-o: 'shot_%d_%d.png' is not a frame-number pattern"),
        (["-o", "{tmp}/seq", "--frames", "10:5"], "--frames: 10:5 is not a range of the scene's 60 frames"),
        (["-o", "{tmp}/seq", "--frames", "50:70"], "--frames: 50:70 is not a range"),
        (["-o", "{tmp}/x.png", "--frames", "0:5"], "--frames: a .png holds one frame, not 5"),
        (["-o", "{tmp}/seq", "--workers", "0"], "--workers: expected a whole number of at least 1"),
    ],
)
def test_render_outputs_and_ranges_are_checked(tmp_path, capsys, args, message):
    code = main(["render", str(SHAPES), *[a.format(tmp=tmp_path) for a in args]])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("command", [["demo", "leaves", "--duration", "0.2"], ["render-many", str(SHAPES)]])
def test_every_command_that_draws_refuses_zero_workers(tmp_path, capsys, command):
    code = main([*command, "-o", str(tmp_path / "out"), "--workers", "0"])  # demo took it, and ran
    err = capsys.readouterr().err
    assert (
        code == 2 and "--workers: expected a whole number of at least 1, got '0'" in err and not any(tmp_path.iterdir())
    )


def test_render_to_a_png_draws_one_frame_and_says_which(tmp_path, capsys):
    assert main(["render", str(SHAPES), "-o", str(tmp_path / "x.png")]) == 0
    assert "wrote frame 0 (t = 0 s)" in capsys.readouterr().out and (tmp_path / "x.png").exists()
    assert main(["render", str(SHAPES), "-o", str(tmp_path / "100%.png"), "--frame", "30"]) == 0
    assert "wrote frame 30 (t = 1 s)" in capsys.readouterr().out and (tmp_path / "100%.png").exists()
    assert main(["render", str(SHAPES), "-o", str(tmp_path / "tail"), "--frames", "57:"]) == 0
    assert sorted(p.name for p in (tmp_path / "tail").glob("frame_*")) == [
        "frame_0057.png",
        "frame_0058.png",
        "frame_0059.png",
    ]


def test_bake_writes_the_camera_and_rotations_in_the_form_asked(tmp_path, capsys):
    from inbetweener import rotation as rot

    doc = {
        "inbetweener": 1,
        "camera": {"position": {"keys": [{"t": 0, "v": [0, 0, 1000]}, {"t": 1, "v": [0, 100, 900]}]}, "fov": 35},
        "objects": [{"id": "o", "tracks": {"q": {"type": "orientation", "keys": [{"t": 0, "euler": [10, 20, 30]}]}}}],
    }
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(doc))
    assert main(["bake", str(scene), "--times", "0,0.5", "-o", str(tmp_path / "b.json")]) == 0
    baked = json.loads((tmp_path / "b.json").read_text())
    assert baked["camera"]["position"] == [[0, 0, 1000], [0, 50, 950]] and baked["camera"]["fov"] == [35, 35]
    assert main(["bake", str(scene), "--times", "0", "--rotation", "euler:YXZ", "-o", str(tmp_path / "e.json")]) == 0
    np.testing.assert_allclose(
        json.loads((tmp_path / "e.json").read_text())["objects"]["o"]["q"], [[10, 20, 30]], atol=1e-9
    )
    assert main(["bake", str(scene), "--times", "0", "--rotation", "matrix", "-o", str(tmp_path / "m.csv")]) == 0
    header, row = (tmp_path / "m.csv").read_text().splitlines()[:2]
    assert "o.q.m00" in header and "camera.position.y" in header and "camera.fov" in header
    m = rot.to_matrix(rot.from_euler(np.array([10, 20, 30]), "YXZ", degrees=True))
    cols = header.split(",")
    np.testing.assert_allclose(
        [float(row.split(",")[cols.index(f"o.q.m{i}{j}")]) for i in range(3) for j in range(3)], m.ravel(), atol=1e-12
    )
    assert main(["bake", str(scene), "--rotation", "euler:XXY"]) == 2
    assert "--rotation: " in capsys.readouterr().err


@pytest.mark.slow
def test_the_command_skips_the_interpreters_teardown_but_flushes_its_output_and_runs_its_exit_handlers(tmp_path):
    """The console script ends with os._exit after the exit handlers: all of a long output still
    arrives through a pipe, the exit codes are main's, and a render's fork-server folder (removed by
    an exit handler) is gone."""
    import os

    exe = str(Path(sys.executable).parent / "inbetweener")
    baked = subprocess.run([exe, "bake", BALL], capture_output=True, text=True)
    assert baked.returncode == 0 and len(json.loads(baked.stdout)["times"]) == 60
    missing = subprocess.run([exe, "bake", str(tmp_path / "none.json")], capture_output=True, text=True)
    assert missing.returncode == 2 and missing.stderr.count("\n") == 1 and "none.json" in missing.stderr
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    shapes = str(ROOT / "examples" / "shapes.json")
    drawn = subprocess.run(
        [exe, "render", shapes, "-o", str(tmp_path / "f.gif"), "--frames", "0:12", "--scale", "0.25", "--workers", "2"],
        env=env,
        capture_output=True,
        text=True,
    )
    assert drawn.returncode == 0 and (tmp_path / "f.gif").stat().st_size > 0, drawn.stderr
    assert not list(tmp_path.glob("inbetweener-mp-*")) and not list(tmp_path.glob("pymp-*"))
