"""The commands that exchange files with other tools: import (glTF), export (by the output's name), simplify."""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError
from .options import positive, print_report


def _cmd_import(args) -> int:
    from ..interop.gltf import SUFFIXES, import_gltf
    from ..scene import save_scene
    from ..scene.io import document_objects, dump

    if Path(args.file).suffix.lower() not in SUFFIXES:
        raise InputError(f"import reads glTF files ({', '.join(SUFFIXES)})", file=args.file)
    r = import_gltf(args.file, args.animation, args.fps)
    for w in r.warnings:
        print(f"inbetweener: warning: {args.file}: {w}", file=sys.stderr)
    save_scene(r.model, args.output)
    objects = list(document_objects(dump(r.model)))
    count, tracks = len(objects), sum(len(o.get("tracks", {})) for o in objects)
    others = f" (of {len(r.clips)}: {', '.join(repr(c) for c in r.clips)})" if len(r.clips) > 1 else ""
    print(f"imported animation {r.clip!r}{others}: {count} object(s), {tracks} track(s), into {args.output}")
    return 0


def _cmd_export(args) -> int:
    from ..interop.exporters import exporter_for
    from ..interop.sources import load_scene
    from . import FLAGS

    exporter = exporter_for(args.output)  # before the scene is read: a wrong name is said at once
    try:
        report, note = exporter.export(load_scene(args.scene), args.output, args.tolerance)
    except InputError as e:  # what the scene cannot become (a 3-D scene for the web) names the scene's file
        raise e if e.file or e.path in FLAGS else e.at(file=args.scene) from None
    print_report(report, how_width=17 if exporter.endings[0] == ".glb" else 12)
    print(note)
    return 0


def _cmd_simplify(args) -> int:
    from ..capture.simplify import simplify
    from ..interop.sources import load_scene
    from ..scene import save_scene

    model, report = simplify(load_scene(args.scene), args.tolerance)
    width = max([len(f"{r.object}.{r.track}") for r in report] + [5])
    for r in report:
        if r.interpolation is None:
            print(f"  {f'{r.object}.{r.track}':<{width}}  {r.keys_before} keys, kept")
        else:
            print(
                f"  {f'{r.object}.{r.track}':<{width}}  {r.keys_before} -> {r.keys_after} keys ({r.interpolation}), "
                f"worst error {r.error:.3g}"
            )
    before, after = sum(r.keys_before for r in report), sum(r.keys_after for r in report)
    save_scene(model, args.output)
    print(f"{before} -> {after} keys; wrote {args.output}")
    return 0


def _import_parser(sub) -> None:
    im = sub.add_parser(
        "import",
        help="a glTF animation as a scene file",
        description="Import one animation of a .gltf / .glb file: each animated node an object with "
        "translation, rotation, scale and weights tracks, the hierarchy kept.",
    )
    im.add_argument("file")
    im.add_argument("-o", "--output", required=True, help="the scene file (.json or .yaml)")
    im.add_argument("--animation", help="the animation's name or index (default: the first)")
    im.add_argument("--fps", type=positive, help="the scene's frame rate (default 30; glTF has none)")
    im.set_defaults(func=_cmd_import)


def _export_parser(sub) -> None:
    from ..interop.exporters import EXPORTERS

    formats = "; ".join(f"{' / '.join(x.endings)}: {x.name}" for x in EXPORTERS)
    ex = sub.add_parser(
        "export",
        help="a scene's animation as glTF, Blender F-curves, CSS / Web Animations or Lottie",
        description=f"Export the scene's animation by the output's name ({formats}): exact where the format "
        "holds a track, else resampled within --tolerance; prints each track's fate.",
    )
    ex.add_argument("scene", help="the scene (a scene file or a glTF file)")
    ex.add_argument("-o", "--output", required=True, help="the file to write; its ending picks the format")
    ex.add_argument(
        "--tolerance",
        type=positive,
        default=1e-4,
        help="resampling tolerance, of each track's range (rotations: radians; default 1e-4)",
    )
    ex.set_defaults(func=_cmd_export)


def _simplify_parser(sub) -> None:
    sm = sub.add_parser(
        "simplify",
        help="reduce dense keys to few, within a tolerance",
        description="Reduce every track of a scene (or a .glb / .gltf) to the fewest keys within "
        "--tolerance, choosing the interpolator (Bézier included) that needs the fewest.",
    )
    sm.add_argument("scene")
    sm.add_argument("-o", "--output", required=True, help="the scene file written (.json or .yaml)")
    sm.add_argument(
        "--tolerance",
        type=positive,
        default=1e-3,
        help="the largest error, in each track's units (rotations: radians; default 1e-3)",
    )
    sm.set_defaults(func=_cmd_simplify)


PARSERS = {"import": _import_parser, "export": _export_parser, "simplify": _simplify_parser}
