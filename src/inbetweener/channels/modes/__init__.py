"""The built-in interpolation modes of every kind, registered when this package is imported."""

from . import orientation, shape, value  # noqa: F401
