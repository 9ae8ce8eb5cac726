"""Channels: what a compiled track is, for every kind of value, and the registry of interpolation modes.

Every channel follows one protocol (:mod:`.protocol`): ``times``, ``value_shape``, ``kind`` and
``channel(t, order=0)``, and describes itself for exporters (:meth:`describe`).  The kinds: value
(:class:`~.value.ValueChannel`), color (:class:`~.color.ColorChannel`), orientation
(:class:`~.orientation.OrientationChannel`), shape (:class:`~.shape.ShapeChannel`), image
(:class:`~.image.ImageChannel`), the channels computed along a path (:mod:`.path`), and a vector
whose components are channels of their own (:class:`~.components.ComponentChannel`: separate
dimensions).  Their
interpolation modes are registered units (:mod:`.registry`; the built-ins in :mod:`.modes`).
"""

from . import modes  # noqa: F401  (the built-in modes register themselves)

_EXPORTS = {
    "Channel": "protocol",
    "Description": "protocol",
    "ValueChannel": "value",
    "ColorChannel": "color",
    "OrientationChannel": "orientation",
    "ShapeChannel": "shape",
    "ImageChannel": "image",
    "ComponentChannel": "components",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):  # the channel classes load with their math, when first asked for
    if name in _EXPORTS:
        from importlib import import_module

        return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
