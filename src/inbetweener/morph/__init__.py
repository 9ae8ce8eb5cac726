"""Morphing: shape blending of outlines and image metamorphosis."""

from . import image, shape

__all__ = ["image", "shape"]
