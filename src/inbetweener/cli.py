"""The ``inbetweener`` command line: bake, plot, inbetween, schema, demo.

Bad input prints one line, ``inbetweener: error: <file>: <json path>: <what was expected>``,
and exits with code 2; no output file is written.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from .errors import InputError

EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, not the usage block
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _times(text: str) -> np.ndarray:
    shown = text if len(text) <= 60 else text[:57] + "..."
    vals = []
    for i, item in enumerate(text.split(",")):
        try:
            vals.append(float(item))
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected comma-separated numbers, got {shown!r} (item {i + 1}: {item[:20]!r})"
            ) from None
    if not np.all(np.isfinite(vals)):
        raise argparse.ArgumentTypeError(f"expected finite comma-separated numbers, got {shown!r}")
    return np.array(vals)


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not v > 0 or not np.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return v


def _count(text: str, most: int | None = None, least: int = 1) -> int:
    try:
        n = int(text)
    except ValueError:
        n = least - 1
    if n < least:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least {least}, got {text[:40]!r}")
    if most is not None and n > most:
        raise argparse.ArgumentTypeError(f"expected at most {most:,}, got {n}")
    return n


def _counts(least: int, most: int):
    """An argument type: a whole number from ``least`` to ``most``."""
    return lambda text: _count(text, most, least)


# how much one command may be asked to draw or print, so that no typo makes it hang
MAX_MOTION_BLUR = 64  # sub-frames per frame
MAX_INBETWEENS = 1_000_000  # printed by `inbetween` (a scene's most frames)
MAX_IMAGE_INBETWEENS = 10_000  # images made by `morph`, each held until written
MAX_STRIP = 100  # in-betweens drawn side by side by `morph-shapes`
MAX_PATH_SAMPLES = 10_000  # dots per side in `path`'s figure
MAX_CARDS = 5_000  # leaves or petals in a demo film (each a path measured to 1e-9, drawn every frame)


def demo_scene_path() -> Path:
    """The scene embedded in the package, rendered by ``inbetweener demo``."""
    return Path(__file__).parent / "examples" / "demo.json"


def _cmd_bake(args) -> int:
    from .fileio import write_atomic
    from .interop.sources import load_scene
    from .scene import bake, to_csv, to_json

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
    from .figures.curves import plot_scene
    from .interop.sources import load_scene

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
    from .color import to_hex
    from .inbetween import inbetweens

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


def _orientation_keys(args):
    """(times, quaternions, keyed turns, order, label) from a scene's orientation track or a keys file."""
    from .rotation.keys import key_quaternion, keyed_spins
    from .interop.sources import load_scene
    from .scene import read_document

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
    from .figures.rotations import plot_rotations

    times, quats, spins, order, label = _orientation_keys(args)
    if len(times) < 2:
        raise InputError("comparing interpolations needs at least two keys", file=args.source)
    ratios = plot_rotations(times, quats, args.output, euler_order=order, title=label, spins=spins)
    print("worst max/min angular speed within a segment (1 = constant):")
    for m, r in ratios.items():
        print(f"  {m:8s} {r:.4g}" if not isinstance(r, str) else f"  {m:8s} not drawn: {r}")
    return 0


def _cmd_path(args) -> int:
    from .figures.path import plot_path
    from .interop.sources import load_scene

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
    from .figures.morph import plot_strip
    from .morph.sequence import read_outline
    from .morph.shape import METHODS

    methods = [m.strip() for m in args.method.split(",") if m.strip()]
    for m in methods:
        if m not in METHODS:
            raise InputError(f"--method: unknown shape blending method {m!r}; expected one of {', '.join(METHODS)}")
    a, b = read_outline(args.a, args.path), read_outline(args.b, args.path)
    report = plot_strip(a, b, args.n, methods, args.output, match=args.match)
    for m, r in report.items():
        print(
            f"{m:10s} worst area change {r['area_change']:.3%}   self-intersecting: {'yes' if r['self_intersects'] else 'no'}"
        )
    if args.report:
        from .morph.quality import shape_report
        from .morph.shape import correspond

        A, B = correspond(a, b, args.match)
        for m in methods:
            r = shape_report(A, B, m)
            print(f"{m:10s} at t = 0.5: area ratio {r['area_ratio']:.4f}, self-intersections {r['self_intersections']}")
    return 0


def _cmd_morph(args) -> int:
    from .fileio import read_image
    from .morph.sequence import inbetween_images, matched_pair, read_correspondences
    from .outputs.encode import write_frames

    out = Path(args.output)
    if out.suffix.lower() not in ("", ".gif", ".mp4", ".webm"):  # before any work is done
        raise InputError(f"unsupported output {out.suffix!r}: a folder of PNG frames, .gif, .mp4 or .webm")
    src, dst = matched_pair(read_image(args.src), read_image(args.dst), args.fit, args.dst)
    lines = read_correspondences(args.lines, "lines", src.shape) if args.lines else None
    points = read_correspondences(args.points, "points", src.shape) if args.points else None
    if args.show_features:
        from .figures.morph import show_features

        show_features(src, dst, args.show_features, lines=lines, points=points)
    if args.report:
        from .morph.quality import image_report

        r = image_report(src, dst, args.method, 0.5, lines=lines, points=points)
        print(
            f"at t = 0.5: edges within 1 px of the other warp's edges {r['edge_agreement']:.1%} (ghosting: 100% is none), "
            f"warp folds over on {r['fold_fraction']:.2%} of pixels"
        )
    images = inbetween_images(src, dst, args.n, args.method, lines, points, args.linear_light)
    write_frames(out, images, args.fps)
    print(f"wrote {len(images)} in-between(s) to {out}")
    return 0


def _seeds(text: str) -> range:
    """N, or A..B (both included)."""
    try:
        a, _, b = text.partition("..")
        seeds = range(int(a), int(b or a) + 1)
    except ValueError:
        seeds = range(0)
    if not seeds:
        raise argparse.ArgumentTypeError(f"expected a seed N or a range A..B with A ≤ B, got {text!r}")
    return seeds


def _frame_range(text: str):
    """A:B (B excluded), A: (to the end) or :B (from the first)."""
    try:
        a, b = text.split(":")
        return int(a) if a.strip() else 0, int(b) if b.strip() else None
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected A:B, A: or :B (frame numbers), got {text!r}") from None


def _workers(args, warm: bool = True) -> int:
    """Render worker processes: --workers, else one per core; with more than one (and ``warm``), their
    fork server starts now, in the background, while the command reads or makes the scene."""
    workers = args.workers or os.cpu_count() or 1
    if workers > 1 and warm:
        from .outputs.pool import warm_up

        warm_up()
    return workers


def _cmd_render(args) -> int:
    from .outputs.render import frame_indices, output_kind, render, require_drawable
    from .interop.sources import load_scene

    if (args.output is None) == (args.segment_out is None):
        raise InputError("give -o OUTPUT, or --segment-out PART for one chunk of a film", "output")
    chunked = args.scheduler is not None or args.chunk_frames is not None
    if args.segment_out is not None and (args.scheduler is not None or args.frame is not None):
        raise InputError(
            "--segment-out renders one chunk here: give it --frames A:B, not --frame or --scheduler", "output"
        )
    workers = _workers(args, warm=args.frame is None and args.scheduler is None)  # starts while the scene loads
    scene = load_scene(args.scene)
    require_drawable(scene, args.scene)
    settings = dict(scale=args.scale, motion_blur=args.motion_blur)
    if args.segment_out is not None:
        from .outputs.chunked import CHUNK_FRAMES, render_segment

        n = render_segment(
            scene,
            args.segment_out,
            args.frames,
            args.chunk_frames or CHUNK_FRAMES,
            profile=args.profile,
            workers=workers,
            **settings,
        )
        print(f"wrote a segment of {n} frame(s) to {args.segment_out}")
        return 0
    if chunked:
        from .outputs.chunked import CHUNK_FRAMES, render_chunked

        if args.frame is not None:
            raise InputError("a cluster renders films; render one frame without --scheduler", "frame")
        options = dict(
            chunk_frames=args.chunk_frames or CHUNK_FRAMES,
            frames=args.frames,
            resume=args.resume,
            profile=args.profile,
            transfer=args.transfer,
            **settings,
        )
        if args.scheduler is None:
            n = render_chunked(scene, args.output, workers=workers, **options)
        else:
            from .cluster import Cluster

            with Cluster(args.scheduler) as cluster:
                n = render_chunked(scene, args.output, runner=cluster.run, **options)
        print(f"wrote {n} frame(s) to {args.output}")
        return 0
    if args.profile != "crf":
        raise InputError("--profile applies to chunked renders (--chunk-frames or --scheduler)", "profile")
    n = render(
        scene, args.output, workers=workers, frames=args.frames, frame=args.frame, resume=args.resume, **settings
    )
    if output_kind(Path(args.output))[0] == "png":
        k = frame_indices(scene.frame_count(), args.frame, args.frames, single=True)[0]
        piped = args.output == "-"  # the frame is standard output: the line goes to stderr
        print(
            f"wrote frame {k} (t = {k / scene.fps:.6g} s) to {'standard output' if piped else args.output}",
            file=sys.stderr if piped else sys.stdout,
        )
    else:
        print(f"wrote {n} frame(s) to {args.output}")
    return 0


def _cmd_import(args) -> int:
    from .interop.gltf import SUFFIXES, import_gltf
    from .scene import save_scene
    from .scene.io import document_objects, dump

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
    suffix = Path(args.output).suffix.lower()
    if args.output.lower().endswith(".blend.json"):
        export = _export_blender
    elif suffix in (".html", ".css"):
        export = _export_web
    elif suffix == ".json":
        export = _export_lottie
    elif suffix in (".glb", ".gltf"):
        export = _export_gltf
    else:
        raise InputError(
            f"unsupported export {suffix or '(none)'!r}: .glb, .gltf, .blend.json, .html, .css or .json (Lottie)",
            "output",
        )
    try:
        return export(args)
    except InputError as e:  # what the scene cannot become (a 3-D scene for the web) names the scene's file
        raise e if e.file or e.path in _FLAGS else e.at(file=args.scene) from None


def _export_gltf(args) -> int:
    from .interop.gltf_export import export_gltf
    from .interop.sources import load_scene

    scene = load_scene(args.scene)
    report = export_gltf(scene, args.output, args.tolerance)
    _print_report(
        [
            (r.object, r.track, r.how, (r.keys_before, r.keys_after) if r.keys_after else r.keys_before, r.error)
            for r in report
        ],
        how_width=17,
    )
    print(f"wrote {args.output}")
    return 0


def _cmd_simplify(args) -> int:
    from .interop.sources import load_scene
    from .scene import save_scene
    from .capture.simplify import simplify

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


def _export_web(args) -> int:
    from .fileio import write_atomic
    from .interop.css import page, stylesheet
    from .interop.sources import load_scene

    make = page if Path(args.output).suffix.lower() == ".html" else stylesheet
    text, report = make(load_scene(args.scene), args.tolerance)
    _print_report(report)
    write_atomic(args.output, text)
    print(f"wrote {args.output}")
    return 0


def _export_lottie(args) -> int:
    import json

    from .fileio import write_atomic
    from .interop.lottie import export_lottie
    from .interop.sources import load_scene

    doc, report = export_lottie(load_scene(args.scene), args.tolerance)
    _print_report(report)
    write_atomic(args.output, json.dumps(doc, separators=(",", ":")) + "\n")
    print(f"wrote {args.output} (Lottie {doc['v']})")
    return 0


def _print_report(report, how_width: int = 12) -> None:
    """What became of each track, a line each: (object, track, how, keys — a count or (before, after) —,
    worst error or None)."""
    width = max([len(f"{o}.{t}") for o, t, *_ in report] + [5])
    for oid, name, how, keys, worst in report:
        error = "" if worst is None else f"  worst error {worst:.3g}"
        count = f"{keys[0]} -> {keys[1]} keys" if isinstance(keys, tuple) else f"{keys} keys"
        print(f"  {f'{oid}.{name}':<{width}}  {how:<{how_width}s} {count}{error}")


def _export_blender(args) -> int:
    import json

    from .fileio import write_atomic
    from .interop.blender_export import export_blender
    from .interop.sources import load_scene

    doc, report = export_blender(load_scene(args.scene), args.tolerance)
    _print_report(report)
    write_atomic(args.output, json.dumps(doc) + "\n")
    print(
        f"wrote {args.output}; in Blender: blender -b --python {Path(__file__).parent / 'interop' / 'blender_load.py'} "
        f"-- {args.output} -o scene.blend"
    )
    return 0


def _cmd_studio(args) -> int:
    import secrets

    from .studio.document import Document

    try:
        import uvicorn

        from .studio.server import create_app
    except ImportError:
        raise InputError("the studio needs FastAPI and uvicorn: pip install 'inbetweener[studio]'") from None
    if args.host not in ("127.0.0.1", "localhost"):
        print(
            f"inbetweener: warning: the studio listens on {args.host}: anyone who can reach it and has the token "
            "can write files in the scene's folder",
            file=sys.stderr,
        )
    if not Path(args.scene).resolve().parent.is_dir():
        raise InputError("its folder does not exist: the studio saves the scene there", file=args.scene)
    document = Document(args.scene)
    import socket

    try:  # bound here, so that a port in use is one line, before anything is printed or opened
        listening = socket.create_server((args.host, args.port))
    except OSError as e:
        why = os.strerror(e.errno) if e.errno else str(e)
        raise InputError(f"cannot listen on {args.host}:{args.port} ({why}): give another --port", "port") from None
    token = secrets.token_urlsafe(24)
    url = f"http://{args.host}:{args.port}/?token={token}"
    print(f"the studio edits {args.scene} at {url}  (Ctrl+C stops it)", flush=True)
    if not args.no_browser:
        import webbrowser

        webbrowser.open(url)
    # the app needs no lifespan events; without them Ctrl+C ends the server without a traceback
    config = uvicorn.Config(create_app(document, token, args.host, args.port), log_level="warning", lifespan="off")
    try:
        uvicorn.Server(config).run(sockets=[listening])
    except KeyboardInterrupt:
        pass
    finally:
        listening.close()
    print("the studio stopped" + (" (unsaved edits were not written)" if document.dirty else ""))
    return 0


def _cmd_join(args) -> int:
    from .outputs.segments import join_segments, read_segment

    folder = Path(args.parts)
    if not folder.is_dir():
        raise InputError("not a folder of segments", file=args.parts)
    suffix = Path(args.output).suffix.lower()
    if suffix not in (".mp4", ".webm"):
        raise InputError(f"segments join into an .mp4 or a .webm, not {suffix or 'a folder'!r}", "output")
    paths = sorted(p for p in folder.iterdir() if p.suffix.lower() == suffix and not p.name.startswith("."))
    if not paths:
        raise InputError(f"no {suffix} segments in this folder", file=args.parts)
    n = join_segments([read_segment(p) for p in paths], args.output)
    print(f"joined {len(paths)} segment(s), {n} frame(s), into {args.output}")
    return 0


def _cmd_render_many(args) -> int:
    from .outputs.many import render_many

    settings = dict(fmt=args.format, scale=args.scale, motion_blur=args.motion_blur, transfer=args.transfer)
    if args.scheduler is None:
        outs = render_many(args.scenes, args.output, workers=_workers(args), **settings)
    else:
        from .cluster import Cluster

        with Cluster(args.scheduler) as cluster:
            outs = render_many(args.scenes, args.output, runner=cluster.run_many, **settings)
    print(f"rendered {len(outs)} scene(s) into {args.output}")
    return 0


def _port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port is a whole number from 1 to 65535, got {text!r}")
    return port


def _roi(text: str):
    try:
        x, y, w, h = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected x,y,w,h (pixels), got {text!r}") from None
    return x, y, w, h


def _tracked_scene(args, position, shape, fps: float, n_frames: int):
    """The scene ``track`` writes: the video's canvas and frame rate and a marker that moves as the object
    did; or, with ``--object`` and an existing ``-o`` scene, that scene with the object's position replaced."""
    from . import model as m
    from .scene import parse_scene, read_document

    out = Path(args.output)
    if args.object_given and out.exists():
        scene = parse_scene(read_document(out), str(out))
        objects = list(scene.objects)
        for i, o in enumerate(objects):
            if o.id == args.object:
                objects[i] = o.model_copy(update={"tracks": {**o.tracks, "position": position}})
                break
        else:
            objects.append(m.SceneObject(id=args.object, tracks={"position": position}))
        return scene.model_copy(update={"objects": objects})
    h, w = shape[:2]
    marker = m.shapes.Ellipse(kind="ellipse", width=12, fill="#ff3366")
    return m.Scene(
        inbetweener=1,
        name=f"tracked from {Path(args.video).name}",
        fps=fps,
        duration=round(n_frames / fps, 6),
        canvas=m.Canvas(width=w, height=h, background="#ffffff"),
        objects=[m.SceneObject(id=args.object, shape=marker, tracks={"position": position})],
    )


def _cmd_track(args) -> int:
    from . import model as m
    from .capture import follow_color, follow_roi, read_video, reduce_keys
    from .capture.reduce import AUTO_CANDIDATES
    from .color import parse_color
    from .scene import save_scene

    if (args.roi is None) == (args.color is None):
        raise InputError(
            "give what to follow: one of --roi x,y,w,h or --color HEX" + (", not both" if args.roi is not None else "")
        )
    args.object_given, args.object = args.object is not None, args.object or "tracked"
    frames, fps = read_video(args.video)
    times = np.arange(len(frames)) / fps
    if args.color is not None:
        try:
            color = parse_color(args.color)
        except InputError as e:
            raise InputError(f"--color: {e.message}") from None
        dense = follow_color(frames, color, args.color_tolerance)
    else:
        dense = follow_roi(frames, args.roi)
    found = ~np.isnan(dense).any(axis=1)
    tolerance = args.tolerance if args.tolerance is not None or args.keys is not None else 2.0
    if args.interp == "auto":
        from .capture.reduce import reduce_keys_auto

        interp, track, chosen, key_values = reduce_keys_auto(times, dense, tolerance, args.keys)
    else:
        interp = args.interp
        track, chosen, key_values = reduce_keys(times, dense, interp, tolerance, args.keys)
    err = np.linalg.norm(track(times[found]) - dense[found], axis=1)
    keys = [m.Key(t=round(float(times[i]), 6), v=[round(float(x), 3) for x in v]) for i, v in zip(chosen, key_values)]
    position = m.ValueTrack(interpolation=interp, keys=keys)
    save_scene(_tracked_scene(args, position, frames[0].shape, fps, len(frames)), args.output)
    print(
        f"followed the object in {int(found.sum())} of {len(frames)} frames ({fps:g} fps); {len(chosen)} keys ({interp}"
        f"{', the fewest of ' + ', '.join(AUTO_CANDIDATES) if args.interp == 'auto' else ''}); "
        f"reconstruction error max {err.max():.2f} px, mean {err.mean():.2f} px; wrote {args.output} "
        f"(object {args.object!r}, track 'position')"
    )
    if args.plot:
        from .figures.track import plot_tracking

        plot_tracking(
            times[found],
            dense[found],
            track,
            times[chosen],
            key_values,
            args.plot,
            title=f"{Path(args.video).name}: {len(chosen)} {interp} keys, max error {err.max():.2f} px",
        )
    return 0


def _cmd_schema(args) -> int:
    from .model.schema import schema_text

    sys.stdout.write(schema_text())
    return 0


def _cmd_demo(args) -> int:
    from .fileio import write_atomic

    if args.which == "curves":
        from .figures.curves import plot_scene
        from .interop.sources import load_scene
        from .scene import bake, to_csv

        scene = load_scene(demo_scene_path())
        out = Path(args.output or "out")
        write_atomic(out / "demo.csv", to_csv(bake(scene, scene.frame_times()), scene))
        plot_scene(scene, out / "demo.png")
        print(f"wrote {out / 'demo.csv'} and {out / 'demo.png'}")
        return 0
    from .outputs.render import render
    from .outputs.sheet import contact_sheet
    from .interop.sources import load_scene
    from .scene import save_scene
    from .demos.falling import falling_scene

    if len(args.seed) > 1:  # a dataset of variations: scene files, for render-many
        if not args.save_scene or args.output or args.contact_sheet:
            raise InputError(
                "a range of seeds writes scene files: give --save-scene FOLDER (and no -o or --contact-sheet), "
                "then render them with `inbetweener render-many FOLDER/*.json -o OUT/`",
                "seed",
            )
        for seed in args.seed:
            model = falling_scene(args.which, count=args.count, seed=seed, duration=args.duration)
            save_scene(model, Path(args.save_scene) / f"{args.which}-{seed}.json")
        print(f"wrote {len(args.seed)} scenes to {args.save_scene}")
        return 0
    workers = _workers(args)  # the workers' server starts while the scene is made
    model = falling_scene(args.which, count=args.count, seed=args.seed[0], duration=args.duration)
    if args.save_scene:
        save_scene(model, args.save_scene)
        print(f"wrote the scene to {args.save_scene}")
    scene = load_scene(model)
    output = args.output or f"{args.which}.mp4"
    n = render(scene, output, workers=workers, scale=args.scale, motion_blur=args.motion_blur)
    print(f"wrote {n} frame(s) to {output}")
    if args.contact_sheet:
        contact_sheet(scene, args.contact_sheet, frames=8)
        print(f"wrote the contact sheet to {args.contact_sheet}")
    return 0


def _drawing_flags(
    p,
    workers: str = "up to N worker processes, started when drawing is what the output waits for (default: the cores)",
    scale: str = "resolution scale (default 1)",
) -> None:
    """--workers, --scale and --motion-blur, one definition for every command that draws frames."""
    p.add_argument("--workers", type=_count, default=None, help=workers)
    p.add_argument("--scale", type=_positive, default=1.0, help=scale)
    p.add_argument(
        "--motion-blur",
        type=_counts(1, MAX_MOTION_BLUR),
        default=1,
        metavar="N",
        help="average N sub-frame renders per frame (default 1: none)",
    )


def _cluster_flags(p) -> None:
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="render on a Dask cluster: tcp://HOST:8786, or local:N for N local "
        "worker processes (needs inbetweener[distributed])",
    )
    p.add_argument(
        "--transfer",
        choices=("auto", "bytes"),
        default="auto",
        help="how results reach the output: auto (workers write into its folder when they see it) or bytes",
    )


def build_parser() -> argparse.ArgumentParser:
    from .channels import registry

    MODES = registry.names()
    from . import __version__
    from .outputs.encode import PROFILES
    from .outputs.many import FORMATS

    p = _Parser(prog="inbetweener", description="Keyframes in, in-between frames out.")
    p.add_argument("--version", action="version", version=f"inbetweener {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    b = sub.add_parser(
        "bake",
        help="evaluate every track of a scene",
        description="Evaluate every track of a scene at frame times or given times.",
    )
    b.add_argument("scene", help="scene file (.json, .yaml)")
    g = b.add_mutually_exclusive_group()
    g.add_argument(
        "--fps", type=_positive, help="sample frames i/fps, i < round(duration·fps) (default: the scene's fps)"
    )
    g.add_argument("--times", type=_times, help="comma-separated times, e.g. 0,0.5,1")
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

    pl = sub.add_parser(
        "plot", help="draw the curves of a scene", description="Draw one panel per track: curve, keys, Bézier handles."
    )
    pl.add_argument("scene")
    pl.add_argument("-o", "--output", required=True, help="the figure to write: .png, .svg, .pdf or .jpg")
    pl.set_defaults(func=_cmd_plot)

    ib = sub.add_parser(
        "inbetween",
        help="the chapter's n in-betweens of two values or colors",
        description="Print the n in-betweens P(t) of A and B at t = i/(n+1). A, B: numbers, comma-separated vectors or colors.",
    )
    ib.add_argument("a", metavar="A")
    ib.add_argument("b", metavar="B")
    ib.add_argument("-n", type=_counts(1, MAX_INBETWEENS), required=True, help="number of in-betweens")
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
    r.add_argument(
        "source",
        metavar="SCENE|KEYS",
        help="a scene with an orientation track, or a JSON/YAML list of orientation keys",
    )
    r.add_argument("-o", "--output", required=True, help="the figure to write: .png, .svg, .pdf or .jpg")
    r.add_argument("--track", help="OBJECT.TRACK, when the scene has several orientation tracks")
    r.add_argument("--order", default="YXZ", help="Euler order for the euler method and for euler keys (default YXZ)")
    r.set_defaults(func=_cmd_rotations)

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
        "-n", "--samples", type=_counts(2, MAX_PATH_SAMPLES), default=24, help="samples per side (default 24)"
    )
    pa.set_defaults(func=_cmd_path)

    ms = sub.add_parser(
        "morph-shapes",
        help="in-betweens of two outlines, method by method",
        description="Draw the in-betweens of outlines A and B (files of points or SVG, or 'star' / 'sword', the chapter's) "
        "for each method, and print each one's worst area change and whether any in-between crosses itself.",
    )
    ms.add_argument("a", metavar="A")
    ms.add_argument("b", metavar="B")
    ms.add_argument("-n", type=_counts(1, MAX_STRIP), default=4, help="number of in-betweens (default 4)")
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

    mo = sub.add_parser(
        "morph", help="in-between images of two images", description="Morph image SRC into DST: n in-betweens."
    )
    mo.add_argument("src", metavar="SRC")
    mo.add_argument("dst", metavar="DST")
    mo.add_argument("--method", choices=("dissolve", "field", "mesh"), default="dissolve")
    mo.add_argument("--lines", help="JSON/YAML file: {'lines': [[[[x1,y1],[x2,y2]], [[x1',y1'],[x2',y2']]], ...]}")
    mo.add_argument("--points", help="JSON/YAML file: {'points': [[[x,y],[x',y']], ...]}")
    mo.add_argument("-n", type=_counts(1, MAX_IMAGE_INBETWEENS), default=4, help="number of in-betweens (default 4)")
    mo.add_argument("--fit", action="store_true", help="resize DST to SRC's size")
    mo.add_argument("--linear-light", action="store_true", help="dissolve in linear light instead of sRGB")
    mo.add_argument("--show-features", metavar="PNG", help="also draw the line or point pairs over both images")
    mo.add_argument("-o", "--output", required=True, help="a folder for PNG frames, .gif, .mp4 or .webm")
    mo.add_argument("--fps", type=_positive, default=10.0, help="frame rate of .gif/.mp4/.webm output (default 10)")
    mo.add_argument(
        "--report",
        action="store_true",
        help="print ghosting (edge agreement of the two warps) and fold-over fraction at t = 0.5",
    )
    mo.set_defaults(func=_cmd_morph)

    rd = sub.add_parser(
        "render",
        help="render a scene to images or video",
        description="Render a scene's shapes: .png (with --frame), a folder or name_%%04d.png, .gif, .mp4 or .webm.",
    )
    rd.add_argument("scene")
    rd.add_argument("-o", "--output", help="the frame or film to write ('-': one PNG frame to standard output)")
    _drawing_flags(rd)
    rd.add_argument("--frames", type=_frame_range, help="A:B, the frames to render (B excluded; A: to the end)")
    rd.add_argument("--frame", type=int, help="render only frame K (a .png output without it is frame 0)")
    rd.add_argument(
        "--resume", action="store_true", help="skip the frames a sequence, or the chunks a chunked video, already has"
    )
    _cluster_flags(rd)
    rd.add_argument(
        "--chunk-frames",
        type=_count,
        metavar="N",
        help="render in chunks of N frames (default with --scheduler: 240); "
        "a video is encoded as segments joined by stream copy",
    )
    rd.add_argument(
        "--segment-out",
        metavar="PART",
        help="render --frames A:B as one segment PART.mp4/.webm of the film "
        "(for render farms; `inbetweener join` makes the film)",
    )
    rd.add_argument(
        "--profile", choices=PROFILES, default="crf", help="a chunked video's rate control (default crf: x264's CRF 23)"
    )
    rd.set_defaults(func=_cmd_render)

    im = sub.add_parser(
        "import",
        help="a glTF animation as a scene file",
        description="Import one animation of a .gltf / .glb file: each animated node an object with "
        "translation, rotation, scale and weights tracks, the hierarchy kept.",
    )
    im.add_argument("file")
    im.add_argument("-o", "--output", required=True, help="the scene file (.json or .yaml)")
    im.add_argument("--animation", help="the animation's name or index (default: the first)")
    im.add_argument("--fps", type=_positive, help="the scene's frame rate (default 30; glTF has none)")
    im.set_defaults(func=_cmd_import)

    ex = sub.add_parser(
        "export",
        help="a scene's animation as glTF, Blender F-curves, CSS / Web Animations or Lottie",
        description="Export the scene's animation by the output's extension: .glb / .gltf (glTF 2.0 nodes), "
        ".blend.json (Blender F-curves, for interop/blender_load.py), .html (a page with Web Animations), "
        ".css (@keyframes) or .json (Lottie): exact where the format holds a track, else resampled within "
        "--tolerance; prints each track's fate.",
    )
    ex.add_argument("scene")
    ex.add_argument("-o", "--output", required=True)
    ex.add_argument(
        "--tolerance",
        type=_positive,
        default=1e-4,
        help="resampling tolerance, of each track's range (rotations: radians; default 1e-4)",
    )
    ex.set_defaults(func=_cmd_export)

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
        type=_positive,
        default=1e-3,
        help="the largest error, in each track's units (rotations: radians; default 1e-3)",
    )
    sm.set_defaults(func=_cmd_simplify)

    st = sub.add_parser(
        "studio",
        help="edit a scene in the browser: viewport, dope sheet, graph editor, inspector",
        description="Serve SCENE to a browser page: frames by the renderer, edits as operations on the "
        "document Python owns (needs inbetweener[studio]).",
    )
    st.add_argument("scene")
    st.add_argument("--port", type=_port, default=8765, help="the port to listen on (default 8765)")
    st.add_argument(
        "--host", default="127.0.0.1", help="the address to listen on (default 127.0.0.1: this machine only)"
    )
    st.add_argument("--no-browser", action="store_true", help="do not open the page")
    st.set_defaults(func=_cmd_studio)

    jn = sub.add_parser(
        "join",
        help="join the segments of a chunked render into the film",
        description="Join the segments (--segment-out) in PARTS into one video, by stream copy.",
    )
    jn.add_argument("parts", help="the folder of segments")
    jn.add_argument("-o", "--output", required=True, help="the film: .mp4 or .webm, as the segments")
    jn.set_defaults(func=_cmd_join)

    rm = sub.add_parser(
        "render-many",
        help="render many scenes, one task per scene",
        description="Render each scene file to OUT/STEM.FORMAT, here or on a Dask cluster (--scheduler).",
    )
    rm.add_argument("scenes", nargs="+")
    rm.add_argument("-o", "--output", required=True, help="the output folder")
    rm.add_argument("--format", choices=FORMATS, default="mp4", help="the outputs' format (default mp4)")
    _drawing_flags(rm, workers="without --scheduler: up to N worker processes (default: the cores)")
    _cluster_flags(rm)
    rm.set_defaults(func=_cmd_render_many)

    s = sub.add_parser(
        "schema", help="print the scene-file JSON Schema", description="Print the scene-file JSON Schema."
    )
    s.set_defaults(func=_cmd_schema)

    tk = sub.add_parser(
        "track",
        help="keyframes from a video: follow an object, reduce to a few keys",
        description="Follow one object through VIDEO (OpenCV CamShift from the --roi box, or color segmentation with "
        "--color), reduce its dense track to few keys, and write them as a scene-file position track.",
    )
    tk.add_argument("video", metavar="VIDEO")
    tk.add_argument(
        "-o",
        "--output",
        required=True,
        help="the scene file to write (JSON or YAML): the video's canvas "
        "and a marker moving along the keyed path; with --object, an existing scene gets the track",
    )
    tk.add_argument("--roi", type=_roi, help="x,y,w,h: the object's box in the first frame (CamShift on its colors)")
    tk.add_argument("--color", help="the object's color (#hex, rgb(), ...): follow the largest blob of it")
    tk.add_argument(
        "--color-tolerance", type=_positive, default=40.0, help="CIELAB distance counted as the color (default 40)"
    )
    tk.add_argument("--keys", type=_count, help="use at most N keys")
    tk.add_argument("--tolerance", type=_positive, help="add keys until every frame is within PX pixels (default 2)")
    tk.add_argument(
        "--object",
        default=None,
        help="the object's id (default 'tracked'); with an existing -o scene, "
        "its position track is replaced (or the object added)",
    )
    tk.add_argument(
        "--interp",
        choices=["auto"] + [m for m in MODES if m not in ("step", "bezier", "hermite", "quadratic-bezier")],
        default="auto",
        help="interpolation of the keys (default auto: of natural, monotone, catmull-rom and linear, "
        "the one that needs the fewest keys within the tolerance)",
    )
    tk.add_argument("--plot", metavar="PNG", help="draw the dense track, the keys and the curve")
    tk.set_defaults(func=_cmd_track)

    d = sub.add_parser(
        "demo",
        help="the falling-leaves or petals film, or the curves demo",
        description="leaves / petals: build the falling-leaves (or petals) scene, seeded, and render it to OUT "
        "(.mp4, .webm, .gif or a folder). curves: bake the built-in curves scene to OUT/demo.csv and plot OUT/demo.png.",
    )
    d.add_argument("which", nargs="?", choices=("leaves", "petals", "curves"), default="leaves")
    d.add_argument(
        "-o", "--output", help="output file (default: leaves.mp4 / petals.mp4; for curves a folder, default out)"
    )
    d.add_argument(
        "--save-scene",
        metavar="JSON",
        help="also write the generated scene, which `inbetweener render` turns into "
        "the same film (with a range of seeds: a folder)",
    )
    d.add_argument("--contact-sheet", metavar="PNG", help="also write a contact sheet of 8 frames")
    d.add_argument(
        "--count", type=_counts(1, MAX_CARDS), default=None, help="how many leaves or petals (default 60 / 80)"
    )
    d.add_argument(
        "--seed",
        type=_seeds,
        default=range(7, 8),
        help="the random seed (default 7), or A..B: with "
        "--save-scene FOLDER, the scenes of seeds A to B (for render-many)",
    )
    d.add_argument("--duration", type=_positive, default=6.0, help="seconds (default 6)")
    _drawing_flags(d, scale="resolution scale of the 1280x720 film (default 1)")
    d.set_defaults(func=_cmd_demo)
    return p


# the library names what was wrong by its parameter; the command line by the flag that set it
_FLAGS = {
    "frame": "--frame",
    "frames": "--frames",
    "lines": "--lines",
    "points": "--points",
    "roi": "--roi",
    "ease": "--ease",
    "method": "--method",
    "scale": "--scale",
    "workers": "--workers",
    "fit": "--fit",
    "n": "-n",
    "output": "-o",
    "match": "--match",
    "rotation": "--rotation",
    "resume": "--resume",
    "scheduler": "--scheduler",
    "chunk_frames": "--chunk-frames",
    "segment_out": "--segment-out",
    "profile": "--profile",
    "transfer": "--transfer",
    "format": "--format",
    "seed": "--seed",
    "animation": "--animation",
    "tolerance": "--tolerance",
}


def _as_flags(e: InputError) -> InputError:
    if e.path in _FLAGS:
        return InputError(e.message, _FLAGS[e.path], e.file)
    return e


STANDARD_OUTPUT = {"bake": "JSON or CSV", "render": "one PNG frame"}  # what '-o -' writes, where a format allows it


def _check_standard_output(args) -> None:
    """``-o -`` is standard output where the command has a form for it, never a file or folder named '-';
    binary data is not written to a terminal."""
    if getattr(args, "output", None) != "-":
        return
    if args.command not in STANDARD_OUTPUT:
        raise InputError(
            f"'-' (standard output) is not an output of {args.command}: name a file; standard output takes "
            + ", ".join(f"{what} from {cmd}" for cmd, what in STANDARD_OUTPUT.items()),
            "output",
        )
    if args.command == "render" and sys.stdout.isatty():
        raise InputError(
            "standard output is a terminal: send the PNG to a file or a pipe (> frame.png, | display)", "output"
        )


def main(argv: list[str] | None = None) -> int:
    # this process uses no pydantic plugins: skip their discovery (a scan of every installed
    # package's metadata, ~15 ms of each command's start-up)
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    import signal
    import threading

    if threading.current_thread() is threading.main_thread():
        # SIGTERM unwinds like Ctrl+C: temporary files and shared memory are removed on the way out
        signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else argv
    if not argv:  # no command: say what there is
        parser.print_help()
        return 0
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # a bad argument (one line already printed), --help or --version
        return int(e.code or 0)
    try:
        _check_standard_output(args)
        return args.func(args)
    except InputError as e:
        print(f"inbetweener: error: {_as_flags(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:
        return 0


def entry() -> None:
    """The ``inbetweener`` command: :func:`main`, then its exit without the interpreter's teardown.
    That teardown frees every module and object one by one (numpy, pydantic, skia, PyAV, OpenCV:
    ~0.1 s of every command), where the system frees a process at once.  The exit handlers run
    (temporary folders, multiprocessing), output is flushed; a thread still at work gets the usual
    exit, which waits for it."""
    import atexit
    import threading

    code = main()
    if any(not t.daemon for t in threading.enumerate() if t is not threading.main_thread()):
        sys.exit(code)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe (| head) or stream: nothing more to say
            pass
    atexit._run_exitfuncs()
    os._exit(code)


if __name__ == "__main__":
    entry()
