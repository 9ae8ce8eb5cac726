"""The studio's document: the one source of truth for a scene being edited — its JSON document, its
revision, its undo history and its file.  Python owns all of it; a page only sends operations.

An operation is a dict with an ``op`` name (see :data:`OPERATIONS`) and the revision it was based on.
It is applied to a copy of the document, which must then load as a scene (the same checks and the
same located messages as the command line); a refused operation leaves the document as it was.
A drag is :meth:`Document.begin`, any number of :meth:`Document.update` (each the drag's *total*
change from where it began, applied to the document as it was then, so nothing drifts),
then :meth:`Document.commit` — one undo step — or :meth:`Document.cancel`, which leaves no trace.
"""

from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path

from ..errors import InputError

HISTORY = 500  # undo steps kept


class StaleRevision(InputError):
    """An operation or a save based on a revision that is no longer the document's."""


def _objects(doc: dict) -> dict:
    """Every object of the document, depth first, by id."""
    from ..scene.io import document_objects

    return {o["id"]: o for o in document_objects(doc)}


def _object(doc: dict, oid: str, where: str = "object") -> dict:
    objects = _objects(doc)
    if oid not in objects:
        raise InputError(f"no object {oid!r}; the scene has {', '.join(map(repr, objects)) or 'none'}", where)
    return objects[oid]


SPEED = "path.speed"  # the name a path's speed curve goes by among its object's tracks


def _tracks(o: dict) -> dict:
    """An object's tracks by name, with its path's speed curve when that is a track of keys."""
    tracks = dict(o.get("tracks", {}))
    speed = (o.get("path") or {}).get("speed")
    if isinstance(speed, dict) and "keys" in speed:
        tracks[SPEED] = speed
    return tracks


def _track(doc: dict, oid: str, name: str) -> dict:
    tracks = _tracks(_object(doc, oid))
    if name not in tracks:
        raise InputError(
            f"object {oid!r} has no track {name!r}; it has {', '.join(map(repr, tracks)) or 'none'}", "track"
        )
    return tracks[name]


def _key(doc: dict, ref: dict) -> dict:
    [(track, [i])] = _by_track(doc, [ref]).values()
    return track["keys"][i]


def _by_track(doc, refs) -> dict:
    """Key references grouped by track: {(object, track): (track spec, [indices])}, every key checked
    (each track looked up once, however many of its keys are named)."""
    groups: dict = {}
    for ref in refs:
        where = (ref["object"], ref["track"])
        if where not in groups:
            groups[where] = (_track(doc, *where), [])
        keys, i = groups[where][0]["keys"], ref.get("index")
        if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < len(keys):
            raise InputError(f"key {i!r} does not exist ({len(keys)} keys)", f"{where[0]}.{where[1]}.keys")
        groups[where][1].append(i)
    return groups


def _move_keys(doc, keys, dt):
    """Shift keys in time by ``dt``; each track's keys are then sorted (a key may pass another)."""
    for track, indices in _by_track(doc, keys).values():
        for i in set(indices):
            track["keys"][i]["t"] = round(float(track["keys"][i]["t"]) + float(dt), 12)
        track["keys"].sort(key=lambda k: k["t"])


def _set_key(doc, key, **fields):
    k = _key(doc, key)
    for name, value in fields.items():
        if value is None:
            k.pop(name, None)
        else:
            k[name] = value


def _set_handle(doc, key, side, **fields):
    """Set a handle's fields.  Moving one of two aligned handles turns the other to stay opposite
    it, keeping the other's reach in time (as dragging one does in Blender's Graph Editor)."""
    if side not in ("left", "right"):
        raise InputError(f"a handle is 'left' or 'right', not {side!r}", "side")
    k = _key(doc, key)
    handle = k.setdefault("handles", {}).setdefault(side, {})
    for name, value in fields.items():
        if value is None:
            handle.pop(name, None)
        else:
            handle[name] = value
    other = k["handles"].get("right" if side == "left" else "left") or {}
    if (
        handle.get("type") == other.get("type") == "aligned"
        and fields.get("dt")
        and other.get("dt") is not None
        and other.get("dv") is not None
        and handle.get("dv") is not None
    ):
        reach = -abs(float(other["dt"]) / float(fields["dt"]))
        other["dt"] = round(reach * float(handle["dt"]), 12)
        dv = handle["dv"]
        other["dv"] = (
            [round(reach * float(c), 12) for c in dv] if isinstance(dv, list) else round(reach * float(dv), 12)
        )


def _paste_keys(doc, keys, at):
    """Paste copied keys with their spacing kept, the earliest at time ``at``; a pasted key
    replaces one already at its time (as pasting does in Blender's Dope Sheet)."""
    if not keys:
        raise InputError("nothing to paste", "keys")
    start = min(float(k["key"]["t"]) for k in keys)
    touched = {}
    for item in keys:
        track = _track(doc, item["object"], item["track"])
        new = {**item["key"], "t": round(float(at) + float(item["key"]["t"]) - start, 12)}
        track["keys"] = [k for k in track["keys"] if abs(float(k["t"]) - new["t"]) > 1e-9] + [new]
        touched[id(track)] = track
    for track in touched.values():
        track["keys"].sort(key=lambda k: k["t"])


def _set_shape(doc, object, field, value):  # noqa: A002
    shape = _object(doc, object).get("shape")
    if not isinstance(shape, dict):
        raise InputError(f"object {object!r} has no shape", "object")
    if field == "kind":
        raise InputError("a shape's kind is chosen when the object is made", "field")
    if value is None:
        shape.pop(field, None)
    else:
        shape[field] = value


def _batch(doc, ops):
    """Several operations as one edit (one undo step)."""
    if not isinstance(ops, list) or not ops:
        raise InputError("a batch is a non-empty list of operations", "ops")
    for i, op in enumerate(ops):
        name = op.get("op") if isinstance(op, dict) else None
        if name not in OPERATIONS or name == "batch":
            raise InputError(f"unknown operation {name!r}", f"ops[{i}].op")
        OPERATIONS[name](doc, op)


def _add_key(doc, object, track, t, v, **fields):  # noqa: A002 - the field's name in the protocol
    keys = _track(doc, object, track)["keys"]
    keys.append({"t": t, "v": v, **fields})
    keys.sort(key=lambda k: k["t"])


def _delete_keys(doc, keys):
    for (oid, name), (track, indices) in _by_track(doc, keys).items():
        gone = set(indices)
        track["keys"] = [k for i, k in enumerate(track["keys"]) if i not in gone]
        if not track["keys"]:
            raise InputError("a track keeps at least one key: delete the track instead", f"{oid}.{name}")


def _add_track(doc, object, track, spec):  # noqa: A002
    tracks = _object(doc, object).setdefault("tracks", {})
    if track in tracks:
        raise InputError(f"object {object!r} already has a track {track!r}", "track")
    tracks[track] = spec


def _delete_track(doc, object, track):  # noqa: A002
    _track(doc, object, track)
    if track == SPEED:  # back to the default: constant speed
        del _object(doc, object)["path"]["speed"]
    else:
        del _object(doc, object)["tracks"][track]


def _add_object(doc, spec, parent=None):
    if not isinstance(spec, dict) or "id" not in spec:
        raise InputError("an object needs an 'id'", "spec")
    if spec["id"] in _objects(doc):
        raise InputError(f"an object {spec['id']!r} already exists", "spec.id")
    siblings = _object(doc, parent, "parent").setdefault("children", []) if parent else doc.setdefault("objects", [])
    siblings.append(spec)


def _delete_object(doc, object):  # noqa: A002
    _object(doc, object)

    def prune(items):
        return [
            dict(o, children=prune(o.get("children", []))) if o.get("children") else o
            for o in items
            if o["id"] != object
        ]

    doc["objects"] = prune(doc.get("objects", []))


def _move_path_point(doc, object, index, point):  # noqa: A002
    path = _object(doc, object).get("path")
    if not path or "points" not in path:
        raise InputError(f"object {object!r} has no path of points", "object")
    if not isinstance(index, int) or not 0 <= index < len(path["points"]):
        raise InputError(f"path point {index!r} does not exist ({len(path['points'])} points)", "index")
    path["points"][index] = point


OPERATIONS = {
    "move_keys": lambda d, a: _move_keys(d, a["keys"], a["dt"]),
    "set_value": lambda d, a: _set_key(d, a["key"], v=a["value"]),
    "set_time": lambda d, a: _set_key(d, a["key"], t=a["t"]),
    "set_interpolation": lambda d, a: _set_key(d, a["key"], interpolation=a.get("interpolation")),
    "set_ease": lambda d, a: _set_key(d, a["key"], ease=a.get("ease")),
    "set_fields": lambda d, a: _set_key(d, a["key"], **a["fields"]),
    "set_handle": lambda d, a: _set_handle(
        d, a["key"], a["side"], dt=a.get("dt"), dv=a.get("dv"), **({"type": a["type"]} if "type" in a else {})
    ),
    "set_handle_type": lambda d, a: _set_handle(
        d,
        a["key"],
        a["side"],
        type=a["type"],
        **({"dt": None, "dv": None} if a["type"] not in ("free", "aligned") else {}),
    ),
    "add_key": lambda d, a: _add_key(d, a["object"], a["track"], a["t"], a["v"], **a.get("fields", {})),
    "delete_keys": lambda d, a: _delete_keys(d, a["keys"]),
    "add_track": lambda d, a: _add_track(d, a["object"], a["track"], a["spec"]),
    "delete_track": lambda d, a: _delete_track(d, a["object"], a["track"]),
    "add_object": lambda d, a: _add_object(d, a["spec"], a.get("parent")),
    "delete_object": lambda d, a: _delete_object(d, a["object"]),
    "move_path_point": lambda d, a: _move_path_point(d, a["object"], a["index"], a["point"]),
    "paste_keys": lambda d, a: _paste_keys(d, a["keys"], a["at"]),
    "set_shape": lambda d, a: _set_shape(d, a["object"], a["field"], a.get("value")),
    "batch": lambda d, a: _batch(d, a["ops"]),
}


def channel_of(scene, oid: str, name: str):
    """The compiled channel of an object's track (``path.speed``: its path's speed curve), or None."""
    obj = next((o for o in scene.objects if o.id == oid), None)
    if obj is None:
        return None
    if name == SPEED:
        position = obj.tracks.get("position")
        motion = position.describe().params.get("motion") if position is not None else None
        return motion.speed if motion is not None else None
    return obj.tracks.get(name)


def _inserted(doc: dict, scene, op: dict) -> dict:
    """``insert_key`` as the paste it amounts to: on each named track, a key at ``t`` with the value
    the track has there now, so the curve still passes where it did (Blender's Insert Keyframe)."""
    import numpy as np

    keys, t = [], op["t"]
    if not isinstance(t, (int, float)) or isinstance(t, bool) or not np.isfinite(t):
        raise InputError(f"a key's time is a number, got {t!r}", "t")
    for ref in op["tracks"]:
        channel = channel_of(scene, ref["object"], ref["track"])
        keyed = channel is not None and channel.kind in ("value", "color", "orientation")
        if not keyed or channel.describe().values is None or channel.describe().discrete:
            raise InputError(
                f"{ref['object']}.{ref['track']} is not a track of values or orientations: set its keys by hand",
                "tracks",
            )
        value = np.asarray(channel([float(t)]), dtype=float)[0]
        plain = lambda x: round(float(x), 12) if np.ndim(x) == 0 else [round(float(c), 12) for c in x]  # noqa: E731
        if channel.kind == "orientation":
            key = {"t": t, "quat": plain(value)}
        else:
            key = {"t": t, "v": plain(value)}
            spec = _track(doc, ref["object"], ref["track"])
            before = [k for k in spec["keys"] if k["t"] <= t] or spec["keys"][:1]
            if (
                before[-1].get("interpolation") or spec.get("interpolation")
            ) == "hermite":  # its keys carry their slope
                key["tangent"] = plain(np.asarray(channel([float(t)], 1), dtype=float)[0])
        keys.append({"object": ref["object"], "track": ref["track"], "key": key})
    return {"op": "paste_keys", "keys": keys, "at": t}


class Document:
    """A scene document being edited: ``doc`` (the scene file's JSON document), ``revision``, the
    undo history, and the file it is saved to."""

    def __init__(self, path: str | Path, doc: dict | None = None):
        from ..scene.io import dump, load_scene

        self.path = Path(path)
        self.base = str(self.path.parent)
        if doc is None:
            if self.path.exists():
                doc = dump(load_scene(self.path))
            else:  # a new scene: a canvas and an empty object, created when first saved
                doc = {
                    "inbetweener": 1,
                    "canvas": {"width": 1280, "height": 720, "fps": 30, "duration": 2},
                    "objects": [
                        {"id": "object", "shape": {"kind": "rect", "width": 100, "height": 100, "position": [640, 360]}}
                    ],
                }
        self._compiled = (doc, self._check(doc))
        self.doc, self.revision = doc, 0
        self.saved_revision = 0 if self.path.exists() else -1
        self._undo: list = []
        self._redo: list = []
        self._drag = None
        self._disk = self._fingerprint()

    # ---------------------------------------------------------------- edits
    def _check(self, doc: dict):
        """The compiled scene of ``doc``, or the error the command line would print."""
        from ..scene.io import load_scene

        return load_scene(doc, base=self.base)

    def scene(self):
        """The compiled scene of the document as it is now (compiled once per state)."""
        if self._compiled is None or self._compiled[0] is not self.doc:
            self._compiled = (self.doc, self._check(self.doc))
        return self._compiled[1]

    def _applied(self, doc: dict, op: dict) -> dict:
        name = op.get("op") if isinstance(op, dict) else None
        if name not in OPERATIONS and name != "insert_key":
            raise InputError(
                f"unknown operation {name!r}; expected one of {', '.join([*OPERATIONS, 'insert_key'])}", "op"
            )
        new = copy.deepcopy(doc)
        try:
            if name == "insert_key":  # it needs the curve as it is: evaluated here, then pasted
                op = _inserted(doc, self._check(doc) if doc is not self.doc else self.scene(), op)
            OPERATIONS[op["op"]](new, op)
        except KeyError as e:
            raise InputError(f"the operation {name!r} needs {e.args[0]!r}", "op") from None
        except (TypeError, ValueError, AttributeError) as e:
            if isinstance(e, InputError):
                raise
            raise InputError(f"the operation {name!r} has a field of the wrong type ({e})", "op") from None
        self._compiled = (new, self._check(new))  # checked, and kept: the views ask for this state next
        return new

    def based_on(self, revision) -> None:
        """Refuse (HTTP 409) what was based on a revision that is no longer the document's."""
        if revision != self.revision:
            raise StaleRevision(
                f"the edit was based on revision {revision}, the document is at {self.revision}: reload it", "revision"
            )

    def apply(self, op: dict, revision: int) -> int:
        """Apply one operation (one undo step); returns the new revision."""
        self.based_on(revision)
        if self._drag is not None:
            raise InputError("a drag is in progress: commit or cancel it first", "op")
        new = self._applied(self.doc, op)
        self._push(new)
        return self.revision

    def _remember(self, before: dict) -> None:
        """One undo step back to ``before``; what could be redone is gone."""
        self._undo.append(before)
        del self._undo[:-HISTORY]
        self._redo.clear()

    def _push(self, new: dict) -> None:
        self._remember(self.doc)
        self.doc = new
        self.revision += 1

    def begin(self, revision: int) -> None:
        """Start a drag at the document as it is now."""
        self.based_on(revision)
        self._drag = self.doc  # the document as the drag found it

    def update(self, op: dict) -> int:
        """The drag so far: ``op`` is its total change from where it began.  The document shows it
        (and its revision grows, so that views follow), but the history does not, yet."""
        self.doc = self._applied(self._drag_start(), op)
        self.revision += 1
        return self.revision

    def _drag_start(self, end: bool = False) -> dict:
        """The document as the drag in progress found it (``end``: and the drag is over)."""
        start = self._drag
        if start is None:
            raise InputError("no drag in progress", "op")
        if end:
            self._drag = None
        return start

    def commit(self) -> int:
        """End the drag: one undo step back to where it began."""
        start = self._drag_start(end=True)
        if self.doc is not start:
            self._remember(start)
        return self.revision

    def cancel(self) -> int:
        """Abandon the drag: the document as it was, no history entry."""
        start = self._drag_start(end=True)
        if self.doc is not start:
            self.doc = start
            self.revision += 1
        return self.revision

    def undo(self) -> int:
        return self._step(self._undo, self._redo, "undo")

    def redo(self) -> int:
        return self._step(self._redo, self._undo, "redo")

    def _step(self, source: list, target: list, what: str) -> int:
        """Undo (or redo): the state on top of ``source`` becomes the document, which goes onto ``target``."""
        if self._drag is not None or not source:
            raise InputError(f"nothing to {what}" if self._drag is None else "a drag is in progress", what)
        target.append(self.doc)
        self.doc = source.pop()
        self.revision += 1
        return self.revision

    # ---------------------------------------------------------------- the file
    @property
    def dirty(self) -> bool:
        return self.revision != self.saved_revision

    def _fingerprint(self):
        try:
            return hashlib.sha256(self.path.read_bytes()).hexdigest()
        except OSError:
            return None

    def save(self, revision: int) -> None:
        """Write the document atomically (a temporary file, fsync, rename), keeping the previous
        file as ``NAME.bak``; refused when based on a stale revision or when the file changed on disk
        since it was read (a conflict to resolve first)."""
        from ..fileio import write_atomic
        from ..scene.io import dumps, parse_scene

        self.based_on(revision)
        if self._fingerprint() != self._disk:
            raise StaleRevision(
                f"{str(self.path)!r} changed on disk since it was read: reload it or overwrite it", "file"
            )
        text = dumps(parse_scene(self.doc, str(self.path)))
        if self.path.exists():
            old = self.path.read_bytes()
            if old != text.encode():
                write_atomic(self.path.with_name(self.path.name + ".bak"), old, durable=True)
        write_atomic(self.path, text, durable=True)
        self.saved_revision, self._disk = self.revision, self._fingerprint()

    def check_disk(self) -> str:
        """What happened to the file since it was read: ``same``, ``reloaded`` (changed, and the
        document had no unsaved edits: it is the file's now) or ``conflict`` (changed, and there are
        unsaved edits: both kept until the user chooses)."""
        if self._fingerprint() == self._disk:
            return "same"
        if self.dirty:
            return "conflict"
        self.reload()
        return "reloaded"

    def reload(self) -> None:
        """The file's version becomes the document (one undo step: the edits it replaced come back with undo)."""
        from ..scene.io import dump, load_scene

        if self._drag is not None:
            raise InputError("a drag is in progress", "reload")
        now = self._fingerprint()
        self._push(dump(load_scene(self.path)))
        self.saved_revision, self._disk = self.revision, now

    def overwrite(self) -> None:
        """Resolve a conflict in favour of the document: the next save replaces the changed file."""
        self._disk = self._fingerprint()

    def state(self) -> dict:
        """What a view needs: revision, dirty flag, and each object's track names and key times."""
        objects = {}
        for oid, o in _objects(self.doc).items():
            objects[oid] = {name: [k["t"] for k in spec.get("keys", [])] for name, spec in _tracks(o).items()}
        return {"revision": self.revision, "dirty": self.dirty, "objects": objects}

    def text(self) -> str:
        return json.dumps(self.doc, sort_keys=True)
