"""The scene model: a canvas, a camera, objects with tracks, shapes and paths.

``Scene.model_validate(document)`` checks a parsed scene file (every field's type, every
unknown field, every easing string and SVG path) and keeps the values as written, so that
``scene.dump()`` gives the document back; :mod:`inbetweener.scene` compiles a model into
channels and reads and writes files.
"""

from typing import Annotated, Any, ClassVar, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from ..errors import InputError
from ..values import Background, Number, NumberArray, PositiveNumber, SvgData, Text, UnitNumber, Vector3
from .base import Model
from .shapes import AnyShape
from .tracks import AnyTrack, ValueTrack

SCENE_VERSION = 1
MAX_OBJECTS = 100_000


def _by_type(number_tag: str):
    """Tags a constant-or-track union by the JSON type: an object is a track."""
    return Discriminator(lambda v: "~track" if isinstance(v, (dict, Model)) else number_tag)


class SpeedPreset(Model):
    """A speed curve from a preset: ``ease-in`` etc., over ``duration`` (default: the scene's)."""

    what: ClassVar[str] = "a speed preset"
    preset: Literal["linear", "ease-in", "ease-out", "ease-in-out"]
    duration: PositiveNumber | None = None
    profile: Literal["sine", "parabolic"] = "sine"
    accel: Number = 0.25  # the share of the duration spent accelerating (parabolic), in (0, 0.5]


def _speed_kind(v: Any) -> str:
    if isinstance(v, SpeedPreset) or (isinstance(v, dict) and "preset" in v):
        return "~preset"
    return "~track"


class PathSpec(Model):
    """An object moving along a curve: the curve, a speed curve, and how it turns."""

    what: ClassVar[str] = "a path object with 'svg' or 'points'"
    svg: SvgData | None = None
    points: NumberArray | None = None
    curve: Literal["polyline", "catmull-rom", "bspline", "bezier", "quadratic-bezier"] = "catmull-rom"
    alpha: UnitNumber = 0.5
    speed: (
        Annotated[
            Annotated[SpeedPreset, Tag("~preset")] | Annotated[ValueTrack, Tag("~track")],
            Discriminator(_speed_kind),
        ]
        | None
    ) = None
    velocity: ValueTrack | None = None
    progress: Literal["distance", "normalized", "parameter"] = "distance"
    orient: Literal["tangent", "frenet", "rmf"] | None = None
    offset_angle: Number = 0
    up: Vector3 = (0.0, 0.0, 1.0)
    bank: Number = 0
    outside: Literal["clamp", "error"] = "clamp"

    @model_validator(mode="after")
    def _one_curve(self):
        if self.svg is None and self.points is None:
            raise InputError("a path needs 'svg' (path data) or 'points'")
        if self.speed is not None and self.velocity is not None:
            raise InputError("give either 'speed' or 'velocity', not both", "velocity")
        if self.velocity is not None and self.progress != "distance":
            raise InputError("a velocity curve integrates to a distance: 'progress' must be 'distance'", "progress")
        return self


class Camera(Model):
    """A perspective camera: position and look_at (3-vectors or tracks), fov in degrees (or a track), up."""

    what: ClassVar[str] = "a camera object with position, look_at and fov"
    position: Annotated[
        Annotated[Vector3, Tag("~vector")] | Annotated[AnyTrack, Tag("~track")], _by_type("~vector")
    ] = (0.0, 0.0, 1000.0)
    look_at: Annotated[Annotated[Vector3, Tag("~vector")] | Annotated[AnyTrack, Tag("~track")], _by_type("~vector")] = (
        0.0,
        0.0,
        0.0,
    )
    fov: Annotated[
        Annotated[PositiveNumber, Tag("~number")] | Annotated[AnyTrack, Tag("~track")], _by_type("~number")
    ] = 40.0
    up: Vector3 = (0.0, 1.0, 0.0)


class Canvas(Model):
    """The picture: its size in pixels, its background (a color or a top-to-bottom gradient)."""

    what: ClassVar[str] = "a canvas object with width and height"
    width: PositiveNumber = 640
    height: PositiveNumber = 360
    background: Background = "#ffffff"
    fps: PositiveNumber | None = None  # may stand here instead of at the top level
    duration: PositiveNumber | None = None


class SceneObject(Model):
    """An animated object: an id, named tracks, and optionally a path, a shape and children."""

    what: ClassVar[str] = "an object with 'id' and 'tracks'"
    id: Text
    tracks: dict[str, AnyTrack] = Field(default_factory=dict)
    path: PathSpec | None = None
    shape: AnyShape | None = None
    children: list["SceneObject"] = Field(default_factory=list)

    @model_validator(mode="after")
    def _known_tracks(self):
        """A drawn object's tracks must name properties its kind has (a typo would animate nothing); an
        object without a shape groups its children when one of them draws, and otherwise is data (an
        imported glTF node, say): its tracks may have any name."""
        from .shapes import Group

        properties = self.shape.properties if self.shape is not None else Group.properties if self.draws() else None
        if properties is None:
            return self
        kind = self.shape.kind if self.shape is not None else "group"
        for name in self.tracks:
            if name not in properties:
                raise InputError(
                    f"a {kind} has no property {str(name)[:60]!r} to animate; "
                    f"expected one of {', '.join(sorted(set(properties)))}",
                    f"tracks.{name}",
                )
        return self

    def draws(self) -> bool:
        """Whether this object or one of its descendants has a shape."""
        return self.shape is not None or any(c.draws() for c in self.children)


class Scene(Model):
    """A scene file (version 1): frame rate, duration, canvas, camera and objects."""

    what: ClassVar[str] = "a scene object at the top level"
    inbetweener: Literal[1]
    schema_: Text | None = Field(None, alias="$schema")
    name: Text | None = None
    fps: PositiveNumber | None = None  # default 30
    duration: PositiveNumber | None = None  # default: the last key's time
    canvas: Canvas | None = None
    camera: Camera | None = None
    objects: Annotated[list[SceneObject], Field(max_length=MAX_OBJECTS)] = Field(default_factory=list)

    @model_validator(mode="before")
    @classmethod
    def _version_first(cls, data: Any) -> Any:
        if isinstance(data, dict) and "inbetweener" not in data:
            raise InputError(f"missing field 'inbetweener' (the scene format version, {SCENE_VERSION})", "inbetweener")
        if isinstance(data, dict) and (data["inbetweener"] != SCENE_VERSION or isinstance(data["inbetweener"], bool)):
            raise InputError(
                f"unsupported scene version {str(data['inbetweener'])[:20]!r}; expected {SCENE_VERSION}", "inbetweener"
            )
        return data

    @model_validator(mode="after")
    def _unique_and_consistent(self):
        seen: set[str] = set()

        def walk(objects, path):
            for i, o in enumerate(objects):
                if o.id in seen:
                    raise InputError(f"duplicate object id {o.id!r}", f"{path}[{i}].id")
                seen.add(o.id)
                walk(o.children, f"{path}[{i}].children")

        walk(self.objects, "objects")
        if self.canvas is not None:
            for key in ("fps", "duration"):
                mine, theirs = getattr(self, key), getattr(self.canvas, key)
                if mine is not None and theirs is not None and mine != theirs:
                    raise InputError(f"the canvas says {key} {theirs!r} but the scene says {mine!r}", f"canvas.{key}")
        return self

    @property
    def frame_rate(self) -> float:
        """fps, from the top level or the canvas (default 30)."""
        return float(self.fps or (self.canvas.fps if self.canvas else None) or 30)
