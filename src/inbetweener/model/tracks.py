"""Track specifications and their keys, as scene files write them.

Four kinds, told apart by ``type`` (or, for orientation, by the keys' forms): a value track
(numbers, vectors, angles or colors), an orientation track, a shape track (outlines) and an image
morph.  Fields that belong to one interpolation mode (``alpha``, ``tension``, a key's ``tangent``
...) come from the :mod:`registry <inbetweener.channels.registry>`, so that a registered mode's
fields are accepted, checked and described in the schema like the built-in ones.
"""

from typing import Annotated, Any, ClassVar, Literal

from pydantic import Discriminator, Field, StrictBool, Tag, TypeAdapter, model_validator
from pydantic_core import core_schema

from ..channels import registry
from ..channels.segments import EXTRAPOLATIONS

# each set of names is defined once, where its meaning is implemented
from ..color import HUE_METHODS
from ..color import SPACES as COLOR_SPACES
from ..curves.bezier import HANDLE_TYPES
from ..errors import InputError
from ..morph.image import METHODS as IMAGE_METHODS
from ..rotation.keys import KEY_FORMS as ORIENTATION_FORMS
from ..values import Easing, Number, NumberArray, Text, Value, Vector3, WholeNumber, kind_of
from .base import Model

MAX_KEYS = 100_000  # keys in one track


class ModeName(str):
    """An interpolation mode's name, checked against the registry when a scene is read (so a mode
    registered later is valid), and listed in the schema as the registry holds it then."""

    kind: ClassVar[str] = "value"

    @classmethod
    def __get_pydantic_core_schema__(cls, source, handler):
        return core_schema.no_info_plain_validator_function(cls._check)

    @classmethod
    def __get_pydantic_json_schema__(cls, schema, handler):
        return {"type": "string", "enum": list(registry.names(cls.kind))}

    @classmethod
    def _check(cls, x: Any) -> str:
        if not isinstance(x, str):
            raise InputError(f"expected an interpolation name, got {kind_of(x)}")
        registry.get(x, cls.kind, path="")
        return x


class OrientationModeName(ModeName):
    kind = "orientation"


class ShapeModeName(ModeName):
    kind = "shape"


class _Registered(Model):
    """A model that also takes the fields the registered modes of ``channel`` declare at ``where``."""

    channel: ClassVar[str] = "value"
    where: ClassVar[str] = "track"

    @classmethod
    def extra_fields(cls) -> dict:
        own = cls.model_fields
        return {k: v for k, v in registry.fields(cls.where, cls.channel).items() if k not in own}

    @classmethod
    def fields_version(cls) -> int:
        return registry.version()

    @model_validator(mode="before")
    @classmethod
    def _registered_fields(cls, data: Any) -> Any:
        if isinstance(data, dict):
            for name, f in cls.extra_fields().items():
                if name in data:
                    try:
                        _adapter(f.type).validate_python(data[name])
                    except InputError as e:
                        raise e.at(name) from None
                    except Exception as e:  # a registered type's own validation error
                        from .messages import first_error

                        raise first_error(e).at(name) from None
        return data

    @classmethod
    def _registered_schema(cls, schema: dict) -> None:
        props = schema.setdefault("properties", {})
        for name, f in cls.extra_fields().items():
            sub = _adapter(f.type).json_schema(ref_template="#/$defs/{model}")
            if f.default is not None:
                sub = {**sub, "default": list(f.default) if isinstance(f.default, tuple) else f.default}
            if f.doc:
                sub = {**sub, "description": f.doc}
            users = registry.users(name, cls.where, cls.channel)
            sub = {**sub, "x-modes": users, "x-stored": f.stored}  # which modes read it: the studio's inspector
            props[name] = sub
        schema["additionalProperties"] = False


_ADAPTERS: dict = {}


def _adapter(tp) -> TypeAdapter:
    key = repr(tp)
    if key not in _ADAPTERS:
        _ADAPTERS[key] = TypeAdapter(tp)
    return _ADAPTERS[key]


# registered fields arrive as extras (checked by _registered_fields); the schema lists them
_REGISTERED = {"extra": "allow", "json_schema_extra": lambda schema, cls: cls._registered_schema(schema)}


class Handle(Model):
    """A Bézier handle: its type, and for ``free``/``aligned`` its offset (dt, dv) from the key (what
    Blender stores for the computed types too: kept, inert)."""

    what: ClassVar[str] = "a handle object with 'type' (and 'dt', 'dv' for free/aligned)"
    type: Literal[HANDLE_TYPES] = "auto-clamped"
    dt: Number | None = None
    dv: Value | None = None

    def __init__(self, type: str | None = None, dt=None, dv=None, /, **data: Any):  # noqa: A002 - the file's name
        positional = {k: v for k, v in (("type", type), ("dt", dt), ("dv", dv)) if v is not None}
        super().__init__(**positional, **data)

    @model_validator(mode="after")
    def _offset(self):
        if self.type in ("free", "aligned") and (self.dt is None or self.dv is None):
            raise InputError(f"a {self.type!r} handle needs both dt and dv")
        return self


class Handles(Model):
    what: ClassVar[str] = "an object with 'left' and/or 'right'"
    left: Handle | None = None
    right: Handle | None = None


class ExtrapolationPair(Model):
    what: ClassVar[str] = "an object with 'before' and/or 'after'"
    before: Literal[EXTRAPOLATIONS] = "constant"
    after: Literal[EXTRAPOLATIONS] = "constant"


ExtrapolationName = Literal[EXTRAPOLATIONS]
Extrapolation = Annotated[
    Annotated[ExtrapolationName, Tag("~name")] | Annotated[ExtrapolationPair, Tag("~pair")],
    Discriminator(lambda v: "~name" if isinstance(v, str) else "~pair"),
]


class Key(_Registered):
    """One keyframe of a value track: time ``t``, value ``v`` and per-key overrides.

    In code, ``Key(0.5, [1, 2], ease="ease-in")``, and a Bézier key's handles as ``left=`` / ``right=``
    (each a :class:`Handle`); a mode's own per-key fields (``tension``, ``tangent`` ...) by name.
    """

    model_config = {**Model.model_config, **_REGISTERED}
    what: ClassVar[str] = "a key object with 't' and 'v'"
    where: ClassVar[str] = "key"
    t: Number
    v: Value
    interpolation: ModeName | None = None
    ease: Easing | None = None
    handles: Handles | None = None
    back: Number | None = None
    amplitude: Number | None = None
    period: Number | None = None

    def __init__(self, t=None, v=None, /, *, left: Handle | None = None, right: Handle | None = None, **data: Any):
        if t is not None:
            data["t"] = t
        if v is not None:
            data["v"] = v
        if left is not None or right is not None:
            data["handles"] = Handles(**{k: h for k, h in (("left", left), ("right", right)) if h is not None})
        super().__init__(**data)


class ValueTrack(_Registered):
    """Keys of numbers, vectors, angles or colors, and how to get from each key to the next."""

    model_config = {**Model.model_config, **_REGISTERED}
    what: ClassVar[str] = "a track object with 'keys'"
    kind: ClassVar[str] = "value"
    file_type: ClassVar[str | None] = None  # the ``type`` a file gives a track of this kind
    keys: list[Key] = Field(min_length=1, max_length=MAX_KEYS)
    interpolation: ModeName = "linear"
    extrapolation: Extrapolation = "constant"
    ease: Easing | None = None
    angle: Literal["deg", "rad"] | None = None
    wrap: Literal["none", "shortest"] = "none"
    space: Literal[COLOR_SPACES] | None = None
    hue: Literal[HUE_METHODS] | None = None
    back: Number = 1.70158
    amplitude: Number = 0.8
    period: Number = 4.1


EulerAngles = Vector3


class OrientationKey(_Registered):
    """One orientation key: exactly one of Euler angles, a quaternion (w, x, y, z), a matrix, or axis + angle."""

    model_config = {
        **Model.model_config,
        **_REGISTERED,
        "json_schema_extra": lambda schema, cls: cls._orientation_schema(schema),
    }
    channel: ClassVar[str] = "orientation"
    where: ClassVar[str] = "key"
    what: ClassVar[str] = "a key object with 't' and one of euler, quat, matrix, axis"
    t: Number
    euler: EulerAngles | None = None
    order: Text | None = None
    degrees: StrictBool | None = None
    quat: Annotated[list[Number], Field(min_length=4, max_length=4)] | None = None
    matrix: NumberArray | None = None
    axis: EulerAngles | None = None
    angle: Number | None = None
    ease: Easing | None = None

    @model_validator(mode="after")
    def _one_form(self):
        forms = [f for f in ORIENTATION_FORMS if getattr(self, f) is not None]
        if len(forms) != 1:
            raise InputError(
                f"an orientation key needs exactly one of {', '.join(ORIENTATION_FORMS)}, got {forms or 'none'}"
            )
        if self.axis is not None and self.angle is None:
            raise InputError("an axis key needs 'angle' too", "axis")
        return self

    @classmethod
    def _orientation_schema(cls, schema: dict) -> None:
        cls._registered_schema(schema)
        schema["oneOf"] = [{"required": [f]} for f in ORIENTATION_FORMS]
        schema["dependentRequired"] = {"axis": ["angle"]}


class OrientationTrack(_Registered):
    """Orientation keys, interpolated on the sphere of rotations (slerp by default)."""

    model_config = {**Model.model_config, **_REGISTERED}
    what: ClassVar[str] = "a track object with 'keys'"
    channel: ClassVar[str] = "orientation"
    kind: ClassVar[str] = "orientation"
    file_type: ClassVar[str] = "orientation"
    type: Literal["orientation"] = "orientation"
    keys: list[OrientationKey] = Field(min_length=1, max_length=MAX_KEYS)
    interpolation: OrientationModeName = "slerp"
    extrapolation: Extrapolation = "constant"
    ease: Easing | None = None
    order: Text = "YXZ"
    degrees: StrictBool = True


class ShapeKey(Model):
    """One outline: ``points`` (N x 2) or SVG path data sampled at ``samples`` points."""

    what: ClassVar[str] = "a key with 't' and 'points' or 'svg'"
    t: Number
    points: NumberArray | None = None
    svg: Annotated[str, Field()] | None = None
    samples: WholeNumber = 64
    ease: Easing | None = None

    @model_validator(mode="after")
    def _outline(self):
        if self.points is None and self.svg is None:
            raise InputError("a shape key needs 'points' or 'svg'")
        if not 3 <= self.samples <= 100_000:
            raise InputError(f"expected between 3 and 100000 samples, got {self.samples}", "samples")
        return self


class ShapeTrack(Model):
    """Outlines as keys, blended by ``method``."""

    what: ClassVar[str] = "a track object with 'keys'"
    kind: ClassVar[str] = "shape"
    file_type: ClassVar[str] = "shape"
    type: Literal["shape"]
    keys: list[ShapeKey] = Field(min_length=1, max_length=MAX_KEYS)
    method: ShapeModeName = "linear"
    match: Literal["index", "auto"] | None = None
    ease: Easing | None = None
    extrapolation: Extrapolation = "constant"


class ImageMorphTrack(Model):
    """An image morph: ``images`` (files beside the scene), ``method``, and a value track 0 -> n-1 as ``keys``."""

    what: ClassVar[str] = "a track object with 'images' and 'keys'"
    kind: ClassVar[str] = "image"
    file_type: ClassVar[str] = "image-morph"
    type: Literal["image-morph"]
    images: list[Text] = Field(min_length=2)
    method: Literal[IMAGE_METHODS] = "dissolve"
    lines: NumberArray | None = None  # line pairs for the field morph, [[[x, y], [x, y]] (source), [...] (target)], ...
    points: NumberArray | None = None  # point pairs for the mesh morph
    keys: list[Key] = Field(min_length=1, max_length=MAX_KEYS)
    interpolation: ModeName = "linear"
    ease: Easing | None = None
    extrapolation: Extrapolation = "constant"


def track_kind(v: Any) -> str:
    """Which kind of track a description is: by ``type``, else orientation if a key has an orientation form."""
    if isinstance(v, Model):
        return "~" + (getattr(v, "file_type", None) or "value")
    if not isinstance(v, dict):
        return "~value"  # the value track's own check names what was expected
    t = v.get("type")
    if t is not None:
        return "~" + t if t in ("orientation", "shape", "image-morph") else "~?"
    keys = v.get("keys")
    if isinstance(keys, list) and any(isinstance(k, dict) and any(f in k for f in ORIENTATION_FORMS) for k in keys):
        return "~orientation"
    return "~value"


AnyTrack = Annotated[
    Annotated[ValueTrack, Tag("~value")]
    | Annotated[OrientationTrack, Tag("~orientation")]
    | Annotated[ShapeTrack, Tag("~shape")]
    | Annotated[ImageMorphTrack, Tag("~image-morph")],
    Discriminator(
        track_kind,
        custom_error_type="track_type",
        custom_error_message="unknown track type; expected 'orientation', 'shape' or 'image-morph'",
    ),
]
