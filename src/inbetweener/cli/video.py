"""Keyframes from a video: track."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from .options import count, positive, roi


def _tracked_scene(args, position, shape, fps: float, n_frames: int):
    """The scene ``track`` writes: the video's canvas and frame rate and a marker that moves as the object
    did; or, with ``--object`` and an existing ``-o`` scene, that scene with the object's position replaced."""
    from .. import model as m
    from ..scene import parse_scene, read_document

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
    from .. import model as m
    from ..capture import follow_color, follow_roi, read_video, reduce_keys
    from ..capture.reduce import AUTO_CANDIDATES
    from ..color import parse_color
    from ..scene import save_scene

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
        from ..capture.reduce import reduce_keys_auto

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
        from ..figures.track import plot_tracking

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


def _track_parser(sub) -> None:
    from ..channels import registry

    MODES = registry.names()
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
    tk.add_argument("--roi", type=roi, help="x,y,w,h: the object's box in the first frame (CamShift on its colors)")
    tk.add_argument("--color", help="the object's color (#hex, rgb(), ...): follow the largest blob of it")
    tk.add_argument(
        "--color-tolerance", type=positive, default=40.0, help="CIELAB distance counted as the color (default 40)"
    )
    tk.add_argument("--keys", type=count, help="use at most N keys")
    tk.add_argument("--tolerance", type=positive, help="add keys until every frame is within PX pixels (default 2)")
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


PARSERS = {"track": _track_parser}
