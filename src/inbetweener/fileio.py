"""Files at the edges: JSON / YAML documents and images in; outputs written safely (a temporary
file beside the target, flushed to disk, renamed when complete)."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from .errors import InputError

YAML_SUFFIXES = (".yaml", ".yml")


def read_document(path: str | Path) -> Any:
    """Parse a JSON or YAML file; syntax errors become one-line InputErrors with line and column."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read the file: {e}", file=str(path)) from None
    if p.suffix.lower() in YAML_SUFFIXES:
        import yaml

        try:
            return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            where = f"line {mark.line + 1} column {mark.column + 1}: " if mark else ""
            problem = getattr(e, "problem", None) or str(e).splitlines()[0]
            raise InputError(f"{where}YAML syntax error: {problem}", file=str(path)) from None
    try:
        # NaN and Infinity are read as numbers, so that the scene's checks name where they stand
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"line {e.lineno} column {e.colno}: JSON syntax error: {e.msg}", file=str(path)) from None


def write_atomic(path: str | Path, data: str | bytes, durable: bool = False) -> None:
    """Write ``data`` to ``path`` so that no half-written file is ever left behind; ``durable``: the
    bytes reach the disk before the name does (a saved document survives a crash)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode("utf-8") if isinstance(data, str) else data)
            if durable:
                f.flush()
                os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files; outputs get the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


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
