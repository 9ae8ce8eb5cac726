"""The ``inbetweener`` command line: bake, plot, inbetween, schema, demo.

Bad input prints one line, ``inbetweener: error: <file>: <json path>: <what was expected>``,
and exits with code 2; no output file is written.
"""

from __future__ import annotations

import argparse
import json
import sys
from importlib import resources
from pathlib import Path

import numpy as np

from .errors import InputError

EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, not the usage block
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _times(text: str) -> np.ndarray:
    try:
        vals = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None
    if not vals or not np.all(np.isfinite(vals)):
        raise argparse.ArgumentTypeError(f"expected finite comma-separated numbers, got {text!r}")
    return np.array(vals)


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not v > 0 or not np.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return v


def demo_scene_path() -> Path:
    """The scene embedded in the package, rendered by ``inbetweener demo``."""
    return Path(str(resources.files("inbetweener").joinpath("examples/demo.json")))


def _cmd_bake(args) -> int:
    from .fileio import write_atomic
    from .scene import bake, load_scene, to_csv, to_json

    scene = load_scene(args.scene)
    times = args.times if args.times is not None else scene.frame_times(args.fps)
    fmt = args.format or ("csv" if args.output and args.output.lower().endswith(".csv") else "json")
    baked = bake(scene, times)
    text = to_csv(baked, scene) if fmt == "csv" else to_json(baked)
    if args.output:
        write_atomic(args.output, text)
    else:
        sys.stdout.write(text)
    return 0


def _cmd_plot(args) -> int:
    from .render.plot import plot_scene
    from .scene import load_scene

    plot_scene(load_scene(args.scene), args.output)
    return 0


def _parse_value(text: str):
    from .color import is_color, parse_color

    if is_color(text):
        return parse_color(text), True
    try:
        vals = [float(x) for x in text.split(",")]
    except ValueError:
        raise InputError(f"expected a number, comma-separated numbers or a color, got {text!r}") from None
    if not np.all(np.isfinite(vals)):
        raise InputError(f"expected finite numbers, got {text!r}")
    return (np.array(vals[0]) if len(vals) == 1 else np.array(vals)), False


def _cmd_inbetween(args) -> int:
    from .color import ColorTrack, to_hex
    from .track import Key, Track

    from .easing import easing

    if args.n < 0:
        raise InputError(f"-n must be >= 0, got {args.n}")
    if args.ease is not None:
        try:
            easing(args.ease)
        except InputError as e:
            raise e.at("--ease") from None
    a, a_color = _parse_value(args.a)
    b, b_color = _parse_value(args.b)
    if a_color != b_color:
        raise InputError("A and B must both be colors or both be numbers")
    if a.shape != b.shape:
        raise InputError(f"A has {a.size} components but B has {b.size}")
    t = np.arange(1, args.n + 1) / (args.n + 1)
    keys = [Key(0.0, args.a if a_color else a, ease=args.ease), Key(1.0, args.b if b_color else b)]
    if a_color:
        tr = ColorTrack(keys, space=args.space, interpolation=args.interp)
    else:
        tr = Track(keys, interpolation=args.interp)
    vals = tr(t)
    for ti, v in zip(t, vals):
        v = np.atleast_1d(v)
        text = ", ".join(f"{x:.6g}" for x in v)
        print(f"t={ti:.6g}\t{to_hex(v)}\t[{text}]" if a_color else f"t={ti:.6g}\t{text}")
    return 0


def _orientation_keys(args):
    """(times, quaternions, order, label) from a scene's orientation track or a keys file."""
    from .rotation.keys import key_quaternion
    from .rotation.track import OrientationTrack
    from .scene import load_scene, read_document

    doc = read_document(args.source)
    if isinstance(doc, list):  # a bare list of orientation keys
        order = args.order
        try:
            times = [float(k["t"]) for k in doc]
            quats = [key_quaternion(k, order, True, f"[{i}]")[0] for i, k in enumerate(doc)]
        except (TypeError, KeyError):
            raise InputError("expected a list of keys with 't' and one of euler, quat, matrix, axis", file=args.source) from None
        except InputError as e:
            raise e.at(file=args.source) from None
        return np.array(times), np.array(quats), order, Path(args.source).name
    scene = load_scene(args.source)
    for obj in scene.objects:
        for name, tr in obj.tracks.items():
            if isinstance(tr, OrientationTrack) and (args.track in (None, f"{obj.id}.{name}")):
                return tr.times, tr.keys, args.order, f"{obj.id}.{name}"
    raise InputError(f"no orientation track{' ' + args.track if args.track else ''} in the scene", file=args.source)


def _cmd_rotations(args) -> int:
    from .render.rotations import plot_rotations

    times, quats, order, label = _orientation_keys(args)
    if len(times) < 2:
        raise InputError("comparing interpolations needs at least two keys", file=args.source)
    ratios = plot_rotations(times, quats, args.output, euler_order=order, title=label)
    print("worst max/min angular speed within a segment (1 = constant):")
    for m, r in ratios.items():
        print(f"  {m:8s} {r:.4g}")
    return 0


def _cmd_path(args) -> int:
    from .render.pathplot import plot_path
    from .scene import load_scene

    scene = load_scene(args.scene)
    for obj in scene.objects:
        ch = obj.tracks.get("position")
        if getattr(ch, "path", None) is not None and args.object in (None, obj.id):
            ratios = plot_path(ch.path, args.output, n=args.samples, title=f"{obj.id}: length {ch.path.length:.6g}")
            print(f"{obj.id}: length {ch.path.length:.10g}")
            for name, r in ratios.items():
                print(f"  {name}: speed max/min {r:.6g}")
            return 0
    raise InputError(f"no object{' ' + args.object if args.object else ''} with a path in the scene", file=args.scene)


def _cmd_schema(args) -> int:
    from .scene import schema

    print(json.dumps(schema(), indent=2))
    return 0


def _cmd_demo(args) -> int:
    from .fileio import write_atomic
    from .render.plot import plot_scene
    from .scene import bake, load_scene, to_csv

    scene = load_scene(demo_scene_path())
    out = Path(args.output)
    write_atomic(out / "demo.csv", to_csv(bake(scene, scene.frame_times()), scene))
    plot_scene(scene, out / "demo.png")
    print(f"wrote {out / 'demo.csv'} and {out / 'demo.png'}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from .track import MODES

    p = _Parser(prog="inbetweener", description="Keyframes in, in-between frames out.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    b = sub.add_parser("bake", help="evaluate every track of a scene", description="Evaluate every track of a scene at frame times or given times.")
    b.add_argument("scene", help="scene file (.json, .yaml)")
    g = b.add_mutually_exclusive_group()
    g.add_argument("--fps", type=_positive, help="sample at this frame rate over [0, duration] (default: the scene's fps)")
    g.add_argument("--times", type=_times, help="comma-separated times, e.g. 0,0.5,1")
    b.add_argument("--format", choices=("json", "csv"), help="output format (default: from -o's extension, else json)")
    b.add_argument("-o", "--output", help="output file (default: standard output)")
    b.set_defaults(func=_cmd_bake)

    pl = sub.add_parser("plot", help="draw the curves of a scene", description="Draw one panel per track: curve, keys, Bézier handles.")
    pl.add_argument("scene")
    pl.add_argument("-o", "--output", required=True, help="PNG file to write")
    pl.set_defaults(func=_cmd_plot)

    ib = sub.add_parser(
        "inbetween",
        help="the chapter's n in-betweens of two values or colors",
        description="Print the n in-betweens P(t) of A and B at t = i/(n+1). A, B: numbers, comma-separated vectors or colors.",
    )
    ib.add_argument("a", metavar="A")
    ib.add_argument("b", metavar="B")
    ib.add_argument("-n", type=int, required=True, help="number of in-betweens")
    ib.add_argument("--interp", default="linear", choices=MODES, help="interpolation (default: linear)")
    ib.add_argument("--ease", default=None, help="easing of the parameter, e.g. ease-in-out or back-out")
    ib.add_argument("--space", default="srgb", help="color space for colors (default: srgb)")
    ib.set_defaults(func=_cmd_inbetween)

    r = sub.add_parser(
        "rotations",
        help="compare orientation interpolations",
        description="For the same orientation keys, plot angular speed and a body axis on the unit sphere under "
        "euler, matrix, slerp, squad and bspline interpolation, and print each one's max/min angular-speed ratio.",
    )
    r.add_argument("source", metavar="SCENE|KEYS", help="a scene with an orientation track, or a JSON/YAML list of orientation keys")
    r.add_argument("-o", "--output", required=True, help="PNG file to write")
    r.add_argument("--track", help="OBJECT.TRACK, when the scene has several orientation tracks")
    r.add_argument("--order", default="YXZ", help="Euler order for the euler method and for euler keys (default YXZ)")
    r.set_defaults(func=_cmd_rotations)

    pa = sub.add_parser(
        "path",
        help="equal parameter steps vs equal distances on a scene's path",
        description="Draw an object's path with samples at equal parameter steps and at equal distances, "
        "and print how unevenly each is spaced.",
    )
    pa.add_argument("scene")
    pa.add_argument("-o", "--output", required=True, help="PNG file to write")
    pa.add_argument("--object", help="the object whose path to draw (default: the first with one)")
    pa.add_argument("-n", "--samples", type=int, default=24, help="samples per side (default 24)")
    pa.set_defaults(func=_cmd_path)

    s = sub.add_parser("schema", help="print the scene-file JSON Schema", description="Print the scene-file JSON Schema.")
    s.set_defaults(func=_cmd_schema)

    d = sub.add_parser("demo", help="bake and plot the built-in demo scene", description="Bake the built-in demo scene to OUT/demo.csv and plot it to OUT/demo.png.")
    d.add_argument("-o", "--output", default="out", help="output folder (default: out)")
    d.set_defaults(func=_cmd_demo)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except InputError as e:
        print(f"inbetweener: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
