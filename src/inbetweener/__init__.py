"""inbetweener: keyframes in, in-between frames out.

>>> from inbetweener import Track, Key
>>> Track([Key(0, 0.0), Key(1, 10.0)])([0.25, 0.5])
array([2.5, 5. ])

``Key`` and ``Handle`` are the scene model's (:mod:`inbetweener.model`), ``Track`` is the value
channel they make (:class:`inbetweener.channels.value.ValueChannel`); each loads when first used.
"""

from .errors import InputError

__all__ = ["InputError", "Handle", "Key", "Track", "inbetweens", "load_scene", "dump", "save_scene"]
__version__ = "0.1.0"

_LAZY = {
    "Key": ("model.tracks", "Key"),
    "Handle": ("model.tracks", "Handle"),
    "Track": ("channels.value", "ValueChannel"),
    "inbetweens": ("inbetween", "inbetweens"),
}


def __getattr__(name: str):
    if name in _LAZY:
        from importlib import import_module

        module, attr = _LAZY[name]
        return getattr(import_module(f".{module}", __name__), attr)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def load_scene(source, base=None):
    """Load a scene: a scene file (JSON or YAML), a glTF file, a parsed mapping or a scene model."""
    from .interop.sources import load_scene as _load

    return _load(source, base)


def dump(scene) -> dict:
    """The scene file's document of a scene (a model or a loaded scene), values as written."""
    from .scene import dump as _dump

    return _dump(scene)


def save_scene(scene, path) -> None:
    """Write a scene to ``path`` atomically, JSON or YAML by the suffix."""
    from .scene import save_scene as _save

    _save(scene, path)
