"""Keyframes from video (the chapter's video-based position interpolation): follow an object
through a video (:mod:`.follow`), then reduce the dense track to a few keys (:mod:`.reduce`)."""

from .follow import follow_color, follow_roi, read_video
from .reduce import reduce_keys

__all__ = ["follow_color", "follow_roi", "read_video", "reduce_keys"]
