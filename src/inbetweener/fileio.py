"""Files at the edges: JSON / YAML documents and images in; outputs written safely (a temporary
file beside the target, flushed to disk, renamed when complete)."""

from __future__ import annotations

import codecs
import hashlib
import json
import os
import socket
import tempfile
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path
from typing import Any

from .errors import InputError

YAML_SUFFIXES = (".yaml", ".yml")


def read_document(path: str | Path) -> Any:
    """Parse a JSON or YAML file; syntax errors become one-line InputErrors with line and column."""
    p = Path(path)
    try:
        text = _text(p.read_bytes())
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except OSError as e:
        raise InputError(f"cannot read the file: {e.strerror or e}", file=str(path)) from None
    except UnicodeDecodeError as e:
        raise InputError(
            f"cannot read the file: not {e.encoding.upper()} text (byte 0x{e.object[e.start]:02x} at "
            f"offset {e.start:,})",
            file=str(path),
        ) from None
    try:
        if p.suffix.lower() in YAML_SUFFIXES:
            doc = _yaml(text)
        else:
            # NaN and Infinity are read as numbers, so that the scene's checks name where they stand
            doc = json.loads(text, object_pairs_hook=_no_duplicates)
        _within_limits(doc)
        return doc
    except json.JSONDecodeError as e:
        raise InputError(f"line {e.lineno} column {e.colno}: JSON syntax error: {e.msg}", file=str(path)) from None
    except RecursionError:
        raise InputError(f"the document is nested more than {MAX_DEPTH} levels deep", file=str(path)) from None
    except InputError as e:
        raise e.at(file=str(path)) from None


# byte-order marks that editors write (Notepad: UTF-8's; PowerShell: UTF-16's), longest first
_BOMS = [
    (codecs.BOM_UTF32_LE, "utf-32"),
    (codecs.BOM_UTF32_BE, "utf-32"),
    (codecs.BOM_UTF8, "utf-8-sig"),
    (codecs.BOM_UTF16_LE, "utf-16"),
    (codecs.BOM_UTF16_BE, "utf-16"),
]


def _text(data: bytes) -> str:
    """A document's text: UTF-8, or what its byte-order mark says."""
    encoding = next((name for bom, name in _BOMS if data.startswith(bom)), "utf-8")
    return data.decode(encoding)


MAX_DEPTH = 64  # levels of nesting in a document
MAX_VALUES = 2_000_000  # values in a document, counted as expanded (YAML aliases count each time they are used)


def _no_duplicates(pairs: list) -> dict:
    out = {}
    for k, v in pairs:
        if k in out:
            raise InputError(f"the field {str(k)[:60]!r} appears twice in one object")
        out[k] = v
    return out


def _within_limits(doc: Any) -> None:
    """Refuse documents nested too deep or too large once expanded (a YAML 'billion laughs')."""
    stack, count = [(doc, 0)], 0
    while stack:
        node, depth = stack.pop()
        count += 1
        if count > MAX_VALUES:
            raise InputError(f"the document holds more than {MAX_VALUES:,} values (once YAML aliases are expanded)")
        if depth > MAX_DEPTH:
            raise InputError(f"the document is nested more than {MAX_DEPTH} levels deep")
        if isinstance(node, dict):
            stack.extend((v, depth + 1) for v in node.values())
        elif isinstance(node, list):
            stack.extend((v, depth + 1) for v in node)


def _yaml(text: str) -> Any:
    """YAML with the 1.2 core schema (``on``/``yes`` are strings, ``1:30`` is not 90), duplicate keys
    refused, parsed by libyaml where it is installed."""
    import yaml

    try:
        return yaml.load(text, Loader=_yaml_loader())
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1} column {mark.column + 1}: " if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise InputError(f"{where}YAML syntax error: {problem}") from None


_LOADER = []


def _yaml_loader():
    if _LOADER:
        return _LOADER[0]
    import re

    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

    class Loader(base):
        def construct_mapping(self, node, deep=False):
            keys = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=deep)
                if key in keys:
                    raise InputError(
                        f"line {key_node.start_mark.line + 1}: the field {str(key)[:60]!r} appears twice in one mapping"
                    )
                keys.add(key)
            return super().construct_mapping(node, deep)

    # the YAML 1.2 core schema's implicit types, in place of YAML 1.1's
    Loader.yaml_implicit_resolvers = {}
    for tag, pattern, first in (
        ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
        ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
        (
            "float",
            r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
            "-+.0123456789",
        ),
        ("null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    ):
        Loader.add_implicit_resolver(f"tag:yaml.org,2002:{tag}", re.compile(pattern), list(first))
    Loader.add_constructor(
        "tag:yaml.org,2002:int",
        lambda loader, node: (
            int(loader.construct_scalar(node), 0)
            if loader.construct_scalar(node).startswith(("0o", "0x"))
            else int(loader.construct_scalar(node))
        ),
    )
    _LOADER.append(Loader)
    return Loader


def output_target(path: str | Path) -> Path:
    """Check that ``path`` can become a regular file: its folder can be made, and it is not a folder, a
    FIFO, a device or a symlink (which a rename would replace); remove temporary files that an earlier,
    killed run left for the same output.  Errors name the path."""
    path = Path(path)
    if path.is_symlink() or (path.exists() and not path.is_file()):
        what = "a symlink" if path.is_symlink() else "a folder" if path.is_dir() else "not a regular file"
        raise InputError(f"the output {str(path)!r} is {what}; outputs are written as regular files", "output")
    above = next((p for p in path.parents if p.exists() or p.is_symlink()), None)
    if above is not None and not above.is_dir():
        raise InputError(f"cannot write {str(path)!r}: {str(above)!r} is there and is not a folder", "output")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise InputError(f"cannot make the folder of {str(path)!r}: {e.strerror or e}", "output") from None
    _remove_stale(path.parent)
    return path


_CLEANED: set = set()  # folders whose stale temporary files this process has removed


def _remove_stale(folder: Path) -> None:
    """Remove the temporary files (``.NAME.PID.XXXX.inb...``) of writers that are no longer running —
    once per folder and process: a sequence of many frames does not scan its folder for each one."""
    key = str(folder.resolve())
    if key in _CLEANED:
        return
    _CLEANED.add(key)
    for stale in folder.glob(".*.inb*"):
        parts = stale.name.rsplit(".inb", 1)[0].split(".")
        writer = parts[-2] if len(parts) >= 3 else ""  # ".", NAME..., PID-HOST, XXXX
        pid, _, host = writer.partition("-")
        # in a folder that several machines share, only this machine's dead writers are known dead
        if pid.isdigit() and host in ("", _HOST) and not pid_alive(int(pid)):
            stale.unlink(missing_ok=True)


_HOST = hashlib.sha256(socket.gethostname().encode()).hexdigest()[:8]


def temporary_beside(path: Path, suffix: str = "") -> str:
    """A new temporary file beside ``path``, named for this process and machine (``.NAME.PID-HOST.XXXX.inb``,
    plus ``suffix`` for encoders that read it), so that a later run can tell a stale one and remove it."""
    try:
        fd, tmp = tempfile.mkstemp(
            prefix=f".{path.name}.{os.getpid()}-{_HOST}.", suffix=".inb" + suffix, dir=path.parent
        )
    except OSError as e:
        raise InputError(f"cannot write in {str(path.parent)!r}: {e.strerror or e}", "output") from None
    os.close(fd)
    return tmp


def pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def write_atomic(path: str | Path, data: str | bytes, durable: bool = False) -> None:
    """Write ``data`` to ``path`` so that no half-written file is ever left behind; ``durable``: the
    bytes reach the disk before the name does (a saved document survives a crash)."""
    try:
        raw = data.encode("utf-8") if isinstance(data, str) else data
    except UnicodeEncodeError as e:
        raise InputError(
            f"cannot encode {e.object[e.start : e.end]!r} for {str(path)!r} (an id or text that is not valid Unicode)",
            "output",
        ) from None
    with atomic_file(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(raw)
            if durable:
                f.flush()
                os.fsync(f.fileno())


@contextmanager
def atomic_file(path: str | Path, suffix: str = ""):
    """A temporary file's name beside ``path``, for a writer that wants a file name of its own (an
    encoder: ``suffix`` tells it the format); when the block ends it becomes ``path`` by a rename, and
    if the block fails it is removed — no half-written output is ever left.  Errors name ``path``."""
    path = output_target(path)
    tmp = temporary_beside(path, suffix)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files; outputs get the usual mode
        os.replace(tmp, path)
    except OSError as e:  # a full disk, a file-size limit, a folder that turned read-only
        raise InputError(f"cannot write {str(path)!r}: {e.strerror or e}", "output") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def read_image(path: str | Path):
    """An image file as a float array in [0, 1]: (H, W, 4) when it has transparency, else (H, W, 3)."""
    import numpy as np
    from PIL import Image

    try:
        with Image.open(path) as im:
            has_alpha = im.mode in ("RGBA", "LA", "PA") or (im.mode == "P" and "transparency" in im.info)
            return np.asarray(im.convert("RGBA" if has_alpha else "RGB"), dtype=float) / 255.0
    except FileNotFoundError:
        raise InputError("no such image file", file=str(path)) from None
    except OSError as e:
        raise InputError(f"cannot read the image: {e}", file=str(path)) from None


@lru_cache(maxsize=32)
def read_rgba(path: str):
    """An image file as floats (H, W, 4) in [0, 1] (RGBA: opaque where the file has no alpha), cached
    per process (sprites and morph images are read again for every frame)."""
    import numpy as np

    pixels = read_image(path)
    return pixels if pixels.shape[-1] == 4 else np.concatenate([pixels, np.ones(pixels.shape[:2] + (1,))], axis=-1)


def png_bytes(img) -> bytes:
    """One uint8 frame (H, W, 3 or 4) as PNG file bytes."""
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG")
    return buf.getvalue()
