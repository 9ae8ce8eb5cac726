"""The registry of interpolators: one registered unit per interpolation mode.

An :class:`Interpolator` names a mode, the channel kind it serves (``value`` — numbers, vectors
and colors —, ``orientation`` or ``shape``), the fields it reads from keys and tracks (their
types and defaults: the scene model and its JSON Schema take them from here), and for value
modes the function that builds its segments.  Adding a mode is one :func:`register` call::

    register(Interpolator("toy", segments=my_segments, key_fields={"wobble": (Number, 0.0)}))

``segments(track)`` receives the :class:`~inbetweener.track.Track` being built (its ``times``,
``values`` (n, D), ``keys``, ``modes`` and :meth:`~inbetweener.track.Track.param`) and returns the
power coefficients (4, n - 1, D) of every segment in the local parameter u (see
:mod:`inbetweener.curves.piecewise`); the track keeps those of the segments that use the mode.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError

KINDS = ("value", "orientation", "shape")


@dataclass(frozen=True)
class Interpolator:
    """One interpolation mode: its name, the channel kind it serves, its fields and its segment builder."""

    name: str
    segments: Callable[[Any], Any] | None = None  # value modes: track -> (4, n-1, D) power coefficients
    kind: str = "value"
    key_fields: Mapping[str, tuple[Any, Any]] = field(default_factory=dict)  # name -> (type, default)
    track_fields: Mapping[str, tuple[Any, Any]] = field(default_factory=dict)
    doc: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"unknown channel kind {self.kind!r}; expected one of {', '.join(KINDS)}")


_REGISTRY: dict[str, dict[str, Interpolator]] = {k: {} for k in KINDS}
_VERSION = [0]  # grows with every registration: caches of what derives from the registry check it


def register(interpolator: Interpolator) -> Interpolator:
    """Add (or replace) a mode; it is usable in tracks, scene files and the schema from then on."""
    _REGISTRY[interpolator.kind][interpolator.name] = interpolator
    _VERSION[0] += 1
    return interpolator


def unregister(name: str, kind: str = "value") -> None:
    _REGISTRY[kind].pop(name, None)
    _VERSION[0] += 1


def version() -> int:
    _builtins()
    return _VERSION[0]


def names(kind: str = "value") -> tuple[str, ...]:
    _builtins()
    return tuple(_REGISTRY[kind])


def get(name: str, kind: str = "value", path: str = "interpolation") -> Interpolator:
    """The registered mode ``name``, or an error listing the valid ones."""
    _builtins()
    try:
        return _REGISTRY[kind][name]
    except (KeyError, TypeError):
        raise InputError(
            f"unknown interpolation {name!r}; expected one of {', '.join(_REGISTRY[kind])}", path
        ) from None


def fields(where: str, kind: str = "value") -> dict[str, tuple[Any, Any]]:
    """Every field that the modes of ``kind`` read from a key (``where="key"``) or a track, by name
    (made once per version of the registry: every key of a scene asks; do not change the dict)."""
    _builtins()
    made = _FIELDS.get((where, kind))
    if made is None or made[0] != _VERSION[0]:
        out: dict[str, tuple[Any, Any]] = {}
        for mode in _REGISTRY[kind].values():
            out.update(mode.key_fields if where == "key" else mode.track_fields)
        made = _FIELDS[(where, kind)] = (_VERSION[0], out)
    return made[1]


_FIELDS: dict = {}  # (where, kind) -> (registry version, fields)


_LOADED = [False]


def _builtins() -> None:
    if not _LOADED[0]:  # the built-in modes register themselves when their module is imported
        _LOADED[0] = True
        from . import modes  # noqa: F401
