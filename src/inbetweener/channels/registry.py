"""The registry of interpolators: one registered unit per interpolation mode, for every kind.

An :class:`Interpolator` names a mode, the channel kind it serves, the fields it reads from keys
and tracks (their types and defaults: the scene model, its JSON Schema, the studio's inspector and
the "field of another mode" check all take them from here), and the function that builds it:

* ``value`` modes (numbers, vectors and colors): ``segments(track)`` receives the
  :class:`~inbetweener.channels.value.ValueChannel` being built (its ``times``, ``values`` (n, D),
  ``modes``, :meth:`~inbetweener.channels.value.ValueChannel.param` and
  :meth:`~inbetweener.channels.value.ValueChannel.key_field`) and returns the power coefficients
  (4, n - 1, D) of every segment in the local parameter u (see :mod:`inbetweener.curves.piecewise`);
  the track keeps those of the segments that use the mode.
* ``orientation`` modes: ``build(track)`` receives the
  :class:`~inbetweener.channels.orientation.OrientationChannel` being built (its ``times``, unit
  quaternion ``keys`` (n, 4), ``param`` and ``key_field``) and returns the segments: a callable
  ``segments(i, u) -> (N, 4)`` quaternions with ``segments.omega(i, u) -> (N, 3)``, the world angular
  velocity per unit of u (see :class:`~inbetweener.channels.modes.orientation.OrientationSegments`).
* ``shape`` modes: ``build(a, b)`` receives two outlines (N, 2) and returns ``blend(u) -> (M, N, 2)``.

Adding a mode of any kind is one :func:`register` call in one module::

    register(Interpolator("toy", segments=my_segments, key_fields={"wobble": Field(Number, 0.0)}))

Per-key fields are *mode fields* unless marked ``stored``: a mode field on a key (or a track) whose
segments use no mode that reads it is an error that names the modes that do; stored fields (what
Blender keeps on every key: its interpolation, easing and handles) load inert wherever no segment
uses them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError

KINDS = ("value", "orientation", "shape")  # the channel kinds whose modes are registered (colors use value modes)


@dataclass(frozen=True)
class Field:
    """A field that a mode reads: its type (a :mod:`inbetweener.values` type), its default, whether it
    is stored state (kept inert where no segment uses it), and what it means."""

    type: Any
    default: Any = None
    stored: bool = False
    doc: str = ""


def _as_fields(fields: Mapping) -> dict[str, Field]:
    return {k: v if isinstance(v, Field) else Field(*v) for k, v in fields.items()}


@dataclass(frozen=True)
class Interpolator:
    """One interpolation mode: its name, the channel kind it serves, its fields and its builder."""

    name: str
    segments: Callable[[Any], Any] | None = None  # value modes: track -> (4, n-1, D) power coefficients
    kind: str = "value"
    key_fields: Mapping[str, Field] = field(default_factory=dict)  # name -> Field (or (type, default))
    track_fields: Mapping[str, Field] = field(default_factory=dict)
    doc: str = ""
    build: Callable[..., Any] | None = None  # orientation: track -> segments; shape: (a, b) -> blend(u)
    spins: bool = False  # orientation: follows keyed turns of more than half a revolution

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"unknown channel kind {self.kind!r}; expected one of {', '.join(KINDS)}")
        if self.kind != "value" and self.build is None:
            raise ValueError(f"an {self.kind} mode needs 'build'")
        object.__setattr__(self, "key_fields", _as_fields(self.key_fields))
        object.__setattr__(self, "track_fields", _as_fields(self.track_fields))


_REGISTRY: dict[str, dict[str, Interpolator]] = {k: {} for k in KINDS}
_VERSION = [0]  # grows with every registration: caches of what derives from the registry check it


def register(interpolator: Interpolator) -> Interpolator:
    """Add (or replace) a mode; it is usable in tracks, scene files, the schema and the studio from then on."""
    _REGISTRY[interpolator.kind][interpolator.name] = interpolator
    _VERSION[0] += 1
    return interpolator


def unregister(name: str, kind: str = "value") -> None:
    _REGISTRY[kind].pop(name, None)
    _VERSION[0] += 1


def version() -> int:
    return _VERSION[0]


def names(kind: str = "value") -> tuple[str, ...]:
    return tuple(_REGISTRY[kind])


def one_of(items, last: str = "or") -> str:
    """``'a', 'b' or 'c'``: the valid choices as an error names them (``last``: the word before the last)."""
    quoted = [repr(x) for x in items]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + f" {last} " + quoted[-1]


def get(name: str, kind: str = "value", path: str = "interpolation") -> Interpolator:
    """The registered mode ``name``, or an error listing the valid ones."""
    try:
        return _REGISTRY[kind][name]
    except (KeyError, TypeError):
        what = {"value": "interpolation", "orientation": "orientation interpolation", "shape": "shape blending method"}[
            kind
        ]
        raise InputError(f"unknown {what} {name!r}; expected one of {', '.join(_REGISTRY[kind])}", path) from None


def fields(where: str, kind: str = "value") -> dict[str, Field]:
    """Every field that the modes of ``kind`` read from a key (``where="key"``) or a track, by name
    (made once per version of the registry: every key of a scene asks; do not change the dict)."""
    made = _FIELDS.get((where, kind))
    if made is None or made[0] != _VERSION[0]:
        out: dict[str, Field] = {}
        for mode in _REGISTRY[kind].values():
            out.update(mode.key_fields if where == "key" else mode.track_fields)
        made = _FIELDS[(where, kind)] = (_VERSION[0], out)
    return made[1]


_FIELDS: dict = {}  # (where, kind) -> (registry version, fields)


def users(name: str, where: str, kind: str = "value") -> list[str]:
    """The modes of ``kind`` that read field ``name`` from a key (``where="key"``) or from a track (a
    per-key field given on the track stands for every key's)."""
    return [
        m.name for m in _REGISTRY[kind].values() if name in m.key_fields or (where != "key" and name in m.track_fields)
    ]


def misplaced(name: str, where: str, kind: str, modes) -> str | None:
    """Why field ``name``, given on a key (``where="key"``) or a track whose segments use ``modes``,
    belongs to another mode (``tension applies to 'cardinal' and 'kochanek-bartels'; this track is
    'catmull-rom'``), or None: a mode in use reads it, it is stored state, or no mode declares it."""
    readers = users(name, where, kind)
    if not readers:
        return None
    declared = fields("key", kind).get(name) or fields("track", kind)[name]
    if declared.stored or set(readers) & set(modes):
        return None
    used = sorted(set(modes))
    what = "this key's segments are" if where == "key" else "this track is"
    return f"{name} applies to {one_of(readers, 'and')}; {what} {one_of(used, 'and') if used else 'a single key'}"


def describe(kind: str = "value") -> list[dict]:
    """The modes of ``kind`` as the studio's inspector reads them: name, doc and fields (with their
    JSON Schema, default and whether they are stored state)."""
    from pydantic import TypeAdapter

    def one(f: Field) -> dict:
        default = list(f.default) if isinstance(f.default, tuple) else f.default
        return {"schema": TypeAdapter(f.type).json_schema(), "default": default, "stored": f.stored, "doc": f.doc}

    return [
        {
            "name": m.name,
            "doc": m.doc,
            "key_fields": {k: one(f) for k, f in m.key_fields.items()},
            "track_fields": {k: one(f) for k, f in m.track_fields.items()},
        }
        for m in _REGISTRY[kind].values()
    ]
