"""The ``inbetweener`` command line: one parser, its commands registered by the modules of this package.

Bad input prints one line, ``inbetweener: error: <file>: <json path>: <what was expected>``, and exits
with code 2; no output file is written.  The commands: :mod:`.evaluate` (bake, plot, inbetween,
schema), :mod:`.compare` (rotations, path, morph-shapes, morph), :mod:`.film` (render, join,
render-many, demo), :mod:`.exchange` (import, export, simplify), :mod:`.edit` (studio) and
:mod:`.video` (track).
"""

from __future__ import annotations

import argparse
import os
import sys

from ..errors import InputError
from .options import demo_scene_path  # noqa: F401  (the demo's scene, for whoever asks the command line)

EXIT_BAD_INPUT = 2
# the order of the commands in the help
ORDER = (
    "bake",
    "plot",
    "inbetween",
    "rotations",
    "path",
    "morph-shapes",
    "morph",
    "render",
    "import",
    "export",
    "simplify",
    "studio",
    "join",
    "render-many",
    "schema",
    "track",
    "demo",
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, not the usage block
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__
    from . import compare, edit, evaluate, exchange, film, video

    p = _Parser(prog="inbetweener", description="Keyframes in, in-between frames out.")
    p.add_argument("--version", action="version", version=f"inbetweener {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    parsers = {
        **evaluate.PARSERS,
        **compare.PARSERS,
        **film.PARSERS,
        **exchange.PARSERS,
        **edit.PARSERS,
        **video.PARSERS,
    }
    for command in ORDER:
        parsers[command](sub)
    return p


# the library names what was wrong by its parameter; the command line by the flag that set it
FLAGS = {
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
    if e.path in FLAGS:
        return InputError(e.message, FLAGS[e.path], e.file)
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
