"""The chapter's comparisons as figures: rotations, path, morph-shapes, and the image morph itself (morph)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from .options import MAX_IMAGE_INBETWEENS, MAX_PATH_SAMPLES, MAX_STRIP, counts, positive


def _orientation_keys(args):
    """(times, quaternions, keyed turns, order, label) from a scene's orientation track or a keys file."""
    from ..interop.sources import load_scene
    from ..rotation.keys import key_quaternion, keyed_spins
    from ..scene import read_document

    doc = read_document(args.source)
    if isinstance(doc, list):  # a bare list of orientation keys
        order = args.order
        try:
            times = [float(k["t"]) for k in doc]
            forms = [key_quaternion(k, order, True, f"[{i}]") for i, k in enumerate(doc)]
        except (TypeError, KeyError):
            raise InputError(
                "expected a list of keys with 't' and one of euler, quat, matrix, axis", file=args.source
            ) from None
        except InputError as e:
            raise e.at(file=args.source) from None
        return (
            np.array(times),
            np.array([q for q, _ in forms]),
            keyed_spins([turn for _, turn in forms]),
            order,
            Path(args.source).name,
        )
    scene = load_scene(args.source)
    for obj in scene.objects:
        for name, tr in obj.tracks.items():
            d = tr.describe()
            if tr.kind == "orientation" and d.values is not None and (args.track in (None, f"{obj.id}.{name}")):
                return d.times, d.values, tr.spins, args.order, f"{obj.id}.{name}"
    raise InputError(f"no orientation track{' ' + args.track if args.track else ''} in the scene", file=args.source)


def _cmd_rotations(args) -> int:
    from ..figures.rotations import plot_rotations

    times, quats, spins, order, label = _orientation_keys(args)
    if len(times) < 2:
        raise InputError("comparing interpolations needs at least two keys", file=args.source)
    ratios = plot_rotations(times, quats, args.output, euler_order=order, title=label, spins=spins)
    print("worst max/min angular speed within a segment (1 = constant):")
    for m, r in ratios.items():
        print(f"  {m:8s} {r:.4g}" if not isinstance(r, str) else f"  {m:8s} not drawn: {r}")
    return 0


def _cmd_path(args) -> int:
    from ..figures.path import plot_path
    from ..interop.sources import load_scene

    scene = load_scene(args.scene)
    for obj in scene.objects:
        ch = obj.tracks.get("position")
        curve = ch.describe().params.get("curve") if ch is not None else None
        if curve is not None and args.object in (None, obj.id):
            ratios = plot_path(
                curve,
                args.output,
                n=args.samples,
                title=f"{obj.id}: length {curve.length:.6g}",
                position=ch,
                duration=scene.duration,
            )
            print(f"{obj.id}: length {curve.length:.10g}")
            for name, r in ratios.items():
                print(f"  {name}: speed max/min {r:.6g}")
            return 0
    raise InputError(f"no object{' ' + args.object if args.object else ''} with a path in the scene", file=args.scene)


def _cmd_morph_shapes(args) -> int:
    from ..figures.morph import plot_strip
    from ..morph.sequence import read_outline
    from ..morph.shape import METHODS

    methods = [m.strip() for m in args.method.split(",") if m.strip()]
    for m in methods:
        if m not in METHODS:
            raise InputError(f"--method: unknown shape blending method {m!r}; expected one of {', '.join(METHODS)}")
    a, b = read_outline(args.a, args.path), read_outline(args.b, args.path)
    report = plot_strip(a, b, args.n, methods, args.output, match=args.match)
    for m, r in report.items():
        print(
            f"{m:10s} worst area change {r['area_change']:.3%}   "
            f"self-intersecting: {'yes' if r['self_intersects'] else 'no'}"
        )
    if args.report:
        from ..morph.quality import shape_report
        from ..morph.shape import correspond

        A, B = correspond(a, b, args.match)
        for m in methods:
            r = shape_report(A, B, m)
            print(f"{m:10s} at t = 0.5: area ratio {r['area_ratio']:.4f}, self-intersections {r['self_intersections']}")
    return 0


def _cmd_morph(args) -> int:
    from ..fileio import read_image
    from ..morph.sequence import inbetween_images, matched_pair, read_correspondences
    from ..outputs.writers import write_frames

    out = Path(args.output)
    from ..outputs.writers import writer_for

    if writer_for(out)[0].kind == "png":  # before any work is done; a bad suffix is refused there too
        raise InputError(f"unsupported output {out.suffix!r}: a folder of PNG frames, .gif, .mp4 or .webm")
    src, dst = matched_pair(read_image(args.src), read_image(args.dst), args.fit, args.dst)
    lines = read_correspondences(args.lines, "lines", src.shape) if args.lines else None
    points = read_correspondences(args.points, "points", src.shape) if args.points else None
    if args.show_features:
        from ..figures.morph import show_features

        show_features(src, dst, args.show_features, lines=lines, points=points)
    if args.report:
        from ..morph.quality import image_report

        r = image_report(src, dst, args.method, 0.5, lines=lines, points=points)
        print(
            f"at t = 0.5: edges within 1 px of the other warp's edges {r['edge_agreement']:.1%} (ghosting: "
            "100% is none), "
            f"warp folds over on {r['fold_fraction']:.2%} of pixels"
        )
    images = inbetween_images(src, dst, args.n, args.method, lines, points, args.linear_light)
    write_frames(out, images, args.fps)
    print(f"wrote {len(images)} in-between(s) to {out}")
    return 0


def _rotations_parser(sub) -> None:
    r = sub.add_parser(
        "rotations",
        help="compare orientation interpolations",
        description="For the same orientation keys, plot angular speed and a body axis on the unit sphere under "
        "euler, matrix, slerp, squad and bspline interpolation, and print each one's max/min angular-speed ratio.",
    )
    r.add_argument(
        "source",
        metavar="SCENE|KEYS",
        help="a scene with an orientation track, or a JSON/YAML list of orientation keys",
    )
    r.add_argument("-o", "--output", required=True, help="the figure to write: .png, .svg, .pdf or .jpg")
    r.add_argument("--track", help="OBJECT.TRACK, when the scene has several orientation tracks")
    r.add_argument("--order", default="YXZ", help="Euler order for the euler method and for euler keys (default YXZ)")
    r.set_defaults(func=_cmd_rotations)


def _path_parser(sub) -> None:
    pa = sub.add_parser(
        "path",
        help="equal parameter steps vs equal distances on a scene's path",
        description="Draw an object's path with samples at equal parameter steps and at equal distances, "
        "and print the max/min speed of the motion under each.",
    )
    pa.add_argument("scene")
    pa.add_argument("-o", "--output", required=True, help="the figure to write: .png, .svg, .pdf or .jpg")
    pa.add_argument("--object", help="the object whose path to draw (default: the first with one)")
    pa.add_argument(
        "-n", "--samples", type=counts(2, MAX_PATH_SAMPLES), default=24, help="samples per side (default 24)"
    )
    pa.set_defaults(func=_cmd_path)


def _morph_shapes_parser(sub) -> None:
    ms = sub.add_parser(
        "morph-shapes",
        help="in-betweens of two outlines, method by method",
        description="Draw the in-betweens of outlines A and B (files of points or SVG, or 'star' / 'sword', "
        "the chapter's) "
        "for each method, and print each one's worst area change and whether any in-between crosses itself.",
    )
    ms.add_argument("a", metavar="A")
    ms.add_argument("b", metavar="B")
    ms.add_argument("-n", type=counts(1, MAX_STRIP), default=4, help="number of in-betweens (default 4)")
    ms.add_argument("-o", "--output", required=True, help="the figure to write: .png, .svg, .pdf or .jpg")
    ms.add_argument("--method", default="linear,intrinsic,arap", help="comma-separated: linear, intrinsic, arap")
    ms.add_argument(
        "--match",
        choices=("index", "auto"),
        default=None,
        help="vertex correspondence (default: by index when counts agree)",
    )
    ms.add_argument("--path", metavar="ID", help="in an .svg file, the <path> with this id (default: the first)")
    ms.add_argument(
        "--report",
        action="store_true",
        help="also print each method's area ratio and self-intersection count at t = 0.5",
    )
    ms.set_defaults(func=_cmd_morph_shapes)


def _morph_parser(sub) -> None:
    mo = sub.add_parser(
        "morph", help="in-between images of two images", description="Morph image SRC into DST: n in-betweens."
    )
    mo.add_argument("src", metavar="SRC")
    mo.add_argument("dst", metavar="DST")
    mo.add_argument("--method", choices=("dissolve", "field", "mesh"), default="dissolve")
    mo.add_argument("--lines", help="JSON/YAML file: {'lines': [[[[x1,y1],[x2,y2]], [[x1',y1'],[x2',y2']]], ...]}")
    mo.add_argument("--points", help="JSON/YAML file: {'points': [[[x,y],[x',y']], ...]}")
    mo.add_argument("-n", type=counts(1, MAX_IMAGE_INBETWEENS), default=4, help="number of in-betweens (default 4)")
    mo.add_argument("--fit", action="store_true", help="resize DST to SRC's size")
    mo.add_argument("--linear-light", action="store_true", help="dissolve in linear light instead of sRGB")
    mo.add_argument("--show-features", metavar="PNG", help="also draw the line or point pairs over both images")
    mo.add_argument("-o", "--output", required=True, help="a folder for PNG frames, .gif, .mp4 or .webm")
    mo.add_argument("--fps", type=positive, default=10.0, help="frame rate of .gif/.mp4/.webm output (default 10)")
    mo.add_argument(
        "--report",
        action="store_true",
        help="print ghosting (edge agreement of the two warps) and fold-over fraction at t = 0.5",
    )
    mo.set_defaults(func=_cmd_morph)


PARSERS = {
    "rotations": _rotations_parser,
    "path": _path_parser,
    "morph-shapes": _morph_shapes_parser,
    "morph": _morph_parser,
}
