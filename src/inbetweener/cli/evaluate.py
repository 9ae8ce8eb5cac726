"""The commands that evaluate a scene or two values: bake, plot, inbetween, schema."""

from __future__ import annotations

import sys

import numpy as np

from ..errors import InputError
from .options import MAX_INBETWEENS, counts, positive, times_list


def _cmd_bake(args) -> int:
    from ..fileio import write_atomic
    from ..interop.sources import load_scene
    from ..scene import bake, to_csv, to_json

    scene = load_scene(args.scene)
    times = args.times if args.times is not None else scene.frame_times(args.fps, include_end=args.include_end)
    fmt = args.format or ("csv" if args.output and args.output.lower().endswith(".csv") else "json")
    baked = bake(scene, times, args.rotation)
    text = to_csv(baked, scene, args.rotation) if fmt == "csv" else to_json(baked)
    if args.output and args.output != "-":
        write_atomic(args.output, text)
    else:  # standard output: no -o, or "-o -"
        sys.stdout.write(text)
    return 0


def _cmd_plot(args) -> int:
    from ..figures.curves import plot_scene
    from ..interop.sources import load_scene

    plot_scene(load_scene(args.scene), args.output)
    return 0


def _parse_value(text: str):
    from ..color import is_color, parse_color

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
    from ..color import to_hex
    from ..inbetween import inbetweens

    a, a_color = _parse_value(args.a)
    b, b_color = _parse_value(args.b)
    if a_color != b_color:
        raise InputError("A and B must both be colors or both be numbers")
    if a.shape != b.shape:
        raise InputError(f"A has {a.size} components but B has {b.size}")
    vals = inbetweens(args.a if a_color else a, args.b if b_color else b, args.n, args.interp, args.ease, args.space)
    t = np.arange(1, args.n + 1) / (args.n + 1)
    for ti, v in zip(t, vals):
        v = np.atleast_1d(v)
        text = ", ".join(f"{x:.6g}" for x in v)
        print(f"t={ti:.6g}\t{to_hex(v)}\t[{text}]" if a_color else f"t={ti:.6g}\t{text}")
    return 0


def _cmd_schema(args) -> int:
    from ..model.schema import schema_text

    sys.stdout.write(schema_text())
    return 0


def _bake_parser(sub) -> None:
    b = sub.add_parser(
        "bake",
        help="evaluate every track of a scene",
        description="Evaluate every track of a scene at frame times or given times.",
    )
    b.add_argument("scene", help="scene file (.json, .yaml)")
    g = b.add_mutually_exclusive_group()
    g.add_argument(
        "--fps", type=positive, help="sample frames i/fps, i < round(duration·fps) (default: the scene's fps)"
    )
    g.add_argument("--times", type=times_list, help="comma-separated times, e.g. 0,0.5,1")
    b.add_argument("--include-end", action="store_true", help="add the time 'duration' itself (the last key's value)")
    b.add_argument(
        "--rotation",
        default="quat",
        metavar="FORM",
        help="orientations as quat (w, x, y, z; default), euler:ORDER (degrees, e.g. euler:YXZ) or matrix",
    )
    b.add_argument("--format", choices=("json", "csv"), help="output format (default: from -o's extension, else json)")
    b.add_argument("-o", "--output", help="output file (default, or '-': standard output)")
    b.set_defaults(func=_cmd_bake)


def _plot_parser(sub) -> None:
    pl = sub.add_parser(
        "plot", help="draw the curves of a scene", description="Draw one panel per track: curve, keys, Bézier handles."
    )
    pl.add_argument("scene")
    pl.add_argument("-o", "--output", required=True, help="the figure to write: .png, .svg, .pdf or .jpg")
    pl.set_defaults(func=_cmd_plot)


def _inbetween_parser(sub) -> None:
    from ..channels import registry

    MODES = registry.names()
    ib = sub.add_parser(
        "inbetween",
        help="the chapter's n in-betweens of two values or colors",
        description="Print the n in-betweens P(t) of A and B at t = i/(n+1). A, B: numbers, comma-separated vectors "
        "or colors.",
    )
    ib.add_argument("a", metavar="A")
    ib.add_argument("b", metavar="B")
    ib.add_argument("-n", type=counts(1, MAX_INBETWEENS), required=True, help="number of in-betweens")
    ib.add_argument("--interp", default="linear", choices=MODES, help="interpolation (default: linear)")
    ib.add_argument("--ease", default=None, help="easing of the parameter, e.g. ease-in-out or back-out")
    ib.add_argument("--space", default="srgb", help="color space for colors (default: srgb)")
    ib.set_defaults(func=_cmd_inbetween)


def _schema_parser(sub) -> None:
    s = sub.add_parser(
        "schema", help="print the scene-file JSON Schema", description="Print the scene-file JSON Schema."
    )
    s.set_defaults(func=_cmd_schema)


PARSERS = {"bake": _bake_parser, "plot": _plot_parser, "inbetween": _inbetween_parser, "schema": _schema_parser}
