"""inbetweener: keyframes in, in-between frames out.

>>> from inbetweener import Track, Key
>>> Track([Key(0, 0.0), Key(1, 10.0)])([0.25, 0.5])
array([2.5, 5. ])
"""

from .errors import InputError
from .track import Handle, Key, Track, inbetweens

__all__ = ["InputError", "Handle", "Key", "Track", "inbetweens", "load_scene"]
__version__ = "0.1.0"


def load_scene(source, **kwargs):
    """Load a scene file (see :func:`inbetweener.scene.load_scene`)."""
    from .scene import load_scene as _load

    return _load(source, **kwargs)
