"""The commands that render films: render, join, render-many and the demo film."""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError
from .options import (
    MAX_CARDS,
    cluster_flags,
    count,
    counts,
    demo_scene_path,
    drawing_flags,
    frame_range,
    positive,
    seeds,
    workers_for,
)


def _cmd_render(args) -> int:
    from ..interop.sources import load_scene
    from ..outputs.render import frame_indices, output_kind, render, require_drawable

    if (args.output is None) == (args.segment_out is None):
        raise InputError("give -o OUTPUT, or --segment-out PART for one chunk of a film", "output")
    chunked = args.scheduler is not None or args.chunk_frames is not None
    if args.segment_out is not None and (args.scheduler is not None or args.frame is not None):
        raise InputError(
            "--segment-out renders one chunk here: give it --frames A:B, not --frame or --scheduler", "output"
        )
    workers = workers_for(args, warm=args.frame is None and args.scheduler is None)  # starts while the scene loads
    scene = load_scene(args.scene)
    require_drawable(scene, args.scene)
    settings = dict(scale=args.scale, motion_blur=args.motion_blur)
    if args.segment_out is not None:
        from ..outputs.chunked import CHUNK_FRAMES, render_segment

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
        from ..outputs.chunked import CHUNK_FRAMES, render_chunked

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
            from ..outputs.cluster import Cluster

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


def _cmd_join(args) -> int:
    from ..outputs.video_segments import join_segments, read_segment

    folder = Path(args.parts)
    if not folder.is_dir():
        raise InputError("not a folder of segments", file=args.parts)
    from ..outputs.writers import segment_suffixes

    suffix = Path(args.output).suffix.lower()
    if suffix not in segment_suffixes():
        raise InputError(f"segments join into an .mp4 or a .webm, not {suffix or 'a folder'!r}", "output")
    paths = sorted(p for p in folder.iterdir() if p.suffix.lower() == suffix and not p.name.startswith("."))
    if not paths:
        raise InputError(f"no {suffix} segments in this folder", file=args.parts)
    n = join_segments([read_segment(p) for p in paths], args.output)
    print(f"joined {len(paths)} segment(s), {n} frame(s), into {args.output}")
    return 0


def _cmd_render_many(args) -> int:
    from ..outputs.many import render_many

    settings = dict(fmt=args.format, scale=args.scale, motion_blur=args.motion_blur, transfer=args.transfer)
    if args.scheduler is None:
        outs = render_many(args.scenes, args.output, workers=workers_for(args), **settings)
    else:
        from ..outputs.cluster import Cluster

        with Cluster(args.scheduler) as cluster:
            outs = render_many(args.scenes, args.output, runner=cluster.run_many, **settings)
    print(f"rendered {len(outs)} scene(s) into {args.output}")
    return 0


def _cmd_demo(args) -> int:
    from ..fileio import write_atomic

    if args.which == "curves":
        from ..figures.curves import plot_scene
        from ..interop.sources import load_scene
        from ..scene import bake, to_csv

        scene = load_scene(demo_scene_path())
        out = Path(args.output or "out")
        write_atomic(out / "demo.csv", to_csv(bake(scene, scene.frame_times()), scene))
        plot_scene(scene, out / "demo.png")
        print(f"wrote {out / 'demo.csv'} and {out / 'demo.png'}")
        return 0
    from ..demos.falling import falling_scene
    from ..interop.sources import load_scene
    from ..outputs.render import render
    from ..outputs.sheet import contact_sheet
    from ..scene import save_scene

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
    workers = workers_for(args)  # the workers' server starts while the scene is made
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


def _render_parser(sub) -> None:
    from ..outputs.encode import PROFILES

    rd = sub.add_parser(
        "render",
        help="render a scene to images or video",
        description="Render a scene's shapes: .png (with --frame), a folder or name_%%04d.png, .gif, .mp4 or .webm.",
    )
    rd.add_argument("scene")
    rd.add_argument("-o", "--output", help="the frame or film to write ('-': one PNG frame to standard output)")
    drawing_flags(rd)
    rd.add_argument("--frames", type=frame_range, help="A:B, the frames to render (B excluded; A: to the end)")
    rd.add_argument("--frame", type=int, help="render only frame K (a .png output without it is frame 0)")
    rd.add_argument(
        "--resume", action="store_true", help="skip the frames a sequence, or the chunks a chunked video, already has"
    )
    cluster_flags(rd)
    rd.add_argument(
        "--chunk-frames",
        type=count,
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


def _join_parser(sub) -> None:
    jn = sub.add_parser(
        "join",
        help="join the segments of a chunked render into the film",
        description="Join the segments (--segment-out) in PARTS into one video, by stream copy.",
    )
    jn.add_argument("parts", help="the folder of segments")
    jn.add_argument("-o", "--output", required=True, help="the film: .mp4 or .webm, as the segments")
    jn.set_defaults(func=_cmd_join)


def _render_many_parser(sub) -> None:
    from ..outputs.many import FORMATS

    rm = sub.add_parser(
        "render-many",
        help="render many scenes, one task per scene",
        description="Render each scene file to OUT/STEM.FORMAT, here or on a Dask cluster (--scheduler).",
    )
    rm.add_argument("scenes", nargs="+")
    rm.add_argument("-o", "--output", required=True, help="the output folder")
    rm.add_argument("--format", choices=FORMATS, default="mp4", help="the outputs' format (default mp4)")
    drawing_flags(rm, workers="without --scheduler: up to N worker processes (default: the cores)")
    cluster_flags(rm)
    rm.set_defaults(func=_cmd_render_many)


def _demo_parser(sub) -> None:
    d = sub.add_parser(
        "demo",
        help="the falling-leaves or petals film, or the curves demo",
        description="leaves / petals: build the falling-leaves (or petals) scene, seeded, and render it to OUT "
        "(.mp4, .webm, .gif or a folder). curves: bake the built-in curves scene to OUT/demo.csv and plot "
        "OUT/demo.png.",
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
        "--count", type=counts(1, MAX_CARDS), default=None, help="how many leaves or petals (default 60 / 80)"
    )
    d.add_argument(
        "--seed",
        type=seeds,
        default=range(7, 8),
        help="the random seed (default 7), or A..B: with "
        "--save-scene FOLDER, the scenes of seeds A to B (for render-many)",
    )
    d.add_argument("--duration", type=positive, default=6.0, help="seconds (default 6)")
    drawing_flags(d, scale="resolution scale of the 1280x720 film (default 1)")
    d.set_defaults(func=_cmd_demo)


PARSERS = {"render": _render_parser, "join": _join_parser, "render-many": _render_many_parser, "demo": _demo_parser}
