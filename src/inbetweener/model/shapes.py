"""What an object looks like: one type per shape kind, its defaults and its outline stated here once.

Coordinates are the canvas's (x right, y down), in the object's own frame: a shape is centred
on the object's origin.  The placement and paint fields (``position``, ``rotation``, ``fill`` ...)
are the static values of properties that tracks of the same name animate.

Each kind is one class, registered by :func:`register_shape`; its ``outline()`` is its geometry
(:class:`~inbetweener.path.outline.Outline`, with the kind's derived defaults applied), which the
renderer draws and every exporter writes.  A kind without an outline (an image, a group) draws
otherwise.  Adding a kind is one module: a :class:`Shape` subclass with ``kind: Literal["name"]``
and ``outline()``, passed to :func:`register_shape`.
"""

from typing import Any, ClassVar, Literal

from pydantic import model_validator

from ..errors import InputError
from ..values import (
    Color,
    Number,
    NumberArray,
    PositiveNumber,
    Quaternion,
    SvgData,
    Text,
    UnitNumber,
    WholeNumber,
    fixed_list,
)
from .base import Model

MAX_SIDES = 10_000

Vector = fixed_list(2, 3)

# the properties a drawn object has, by kind: these are the track names the renderer reads
PLACEMENT = ("position", "rotation", "scale", "anchor", "opacity", "z", "orientation")
PAINT = ("fill", "stroke", "stroke_width")
PAINT_COLORS = ("fill", "stroke")
OUTLINE = ("outline", "morph")


class Shape(Model):
    """The fields every kind shares: placement, paint and, for cards in 3-D, back and shading."""

    what: ClassVar[str] = "a shape object with 'kind'"
    nullable: ClassVar[frozenset] = frozenset(("fill", "stroke", "back"))
    properties: ClassVar[tuple[str, ...]] = PLACEMENT + PAINT + OUTLINE
    kind: str = "rect"  # each kind narrows it (here first, so that files write it first)
    fill: Color | None = "#3366cc"
    stroke: Color | None = None
    stroke_width: Number = 0
    position: Vector = (0, 0)
    rotation: Number = 0
    scale: Number | fixed_list(2) = 1
    anchor: fixed_list(2) = (0, 0)
    opacity: Number = 1
    z: Number = 0
    back: Color | None = None  # a card's fill seen from behind (default: its front fill, see back_fill)
    shade: UnitNumber = 0  # how much a card darkens as it turns edge-on
    orientation: Quaternion | None = None  # a card's fixed orientation (w, x, y, z)

    def outline(self):
        """The shape's geometry in its own coordinates (an Outline), or None for a kind drawn otherwise."""
        return None

    def back_fill(self):
        """The fill a card shows from behind: ``back``, else its front fill."""
        return self.back if self.back is not None else self.fill


class Rect(Shape):
    kind: Literal["rect"] = "rect"
    width: PositiveNumber = 100
    height: PositiveNumber = 100
    radius: Number = 0  # corner radius

    def outline(self):
        from ..path.outline import Outline

        return Outline.rect(float(self.width), float(self.height), float(self.radius))


class Ellipse(Shape):
    kind: Literal["ellipse"]
    width: PositiveNumber = 100
    height: PositiveNumber | None = None  # default: the width (a circle)

    def outline(self):
        from ..path.outline import Outline

        w = float(self.width)
        return Outline.ellipse(w, w if self.height is None else float(self.height))


class Polygon(Shape):
    kind: Literal["polygon"]
    points: NumberArray

    @model_validator(mode="after")
    def _outline(self):
        from ..morph.shape import as_outline

        try:
            as_outline(self.points)
        except InputError as e:
            raise e.at("points") from None
        return self

    def outline(self):
        from ..path.outline import Outline

        return Outline.polygon(self.points)


def _sides(n) -> None:
    if not 3 <= n <= MAX_SIDES:
        raise InputError(f"expected between 3 and {MAX_SIDES} sides, got {n:g}", "sides")


class Regular(Shape):
    kind: Literal["regular"]
    sides: WholeNumber = 5
    radius: PositiveNumber = 50

    @model_validator(mode="after")
    def _check(self):
        _sides(self.sides)
        return self

    def _corners(self, radii):
        import numpy as np

        from ..path.outline import Outline

        count = len(radii)
        a = -np.pi / 2 + np.arange(count) * 2 * np.pi / count  # the first corner straight up
        return Outline.polygon(np.c_[radii * np.cos(a), radii * np.sin(a)])

    def outline(self):
        import numpy as np

        return self._corners(np.full(int(self.sides), float(self.radius)))


class Star(Regular):
    kind: Literal["star"]
    inner: PositiveNumber | None = None  # default: half the radius

    def inner_radius(self) -> float:
        return float(self.radius) / 2 if self.inner is None else float(self.inner)

    def outline(self):
        import numpy as np

        n, r = int(self.sides), float(self.radius)
        return self._corners(np.where(np.arange(2 * n) % 2 == 0, r, self.inner_radius()))


class PathShape(Shape):
    kind: Literal["path"]
    svg: SvgData

    def outline(self):
        from ..path.outline import Outline

        return Outline.svg(self.svg)


class Image(Shape):
    properties: ClassVar[tuple[str, ...]] = PLACEMENT + ("morph",)
    kind: Literal["image"]
    src: Text | None = None  # a file beside the scene; or a 'morph' track of images
    width: PositiveNumber | None = None  # default: the image's own size (see size)
    height: PositiveNumber | None = None

    def size(self, pixels_wide: int, pixels_high: int) -> tuple[float, float]:
        """The drawn size of a picture of that many pixels: width and height as given; one of them
        alone keeps the picture's aspect; neither, its own size."""
        w = float(pixels_wide if self.width is None else self.width)
        h = float(w * pixels_high / pixels_wide if self.height is None else self.height)
        return w, h


class TextShape(Shape):
    properties: ClassVar[tuple[str, ...]] = PLACEMENT + ("fill",)
    kind: Literal["text"]
    text: Text
    size: PositiveNumber = 24
    align: Literal["left", "center", "right"] = "center"
    fill: Color | None = "#000000"

    def outline(self):
        from ..path.glyphs import text_outline

        return text_outline(self.text, float(self.size), self.align)


class Group(Shape):
    properties: ClassVar[tuple[str, ...]] = PLACEMENT
    kind: Literal["group"]


# --------------------------------------------------------------------------- the kinds
SHAPES: dict[str, type[Shape]] = {}
_VERSION = [0]


def register_shape(cls: type[Shape]) -> type[Shape]:
    """Add (or replace) a shape kind, named by its ``kind`` field's one value; usable in scene files,
    the schema and the studio from then on."""
    (kind,) = cls.model_fields["kind"].annotation.__args__
    SHAPES[kind] = cls
    _VERSION[0] += 1
    return cls


def unregister_shape(kind: str) -> None:
    SHAPES.pop(kind, None)
    _VERSION[0] += 1


for _cls in (Rect, Ellipse, Polygon, Regular, Star, PathShape, Image, TextShape, Group):
    register_shape(_cls)


def shape_kinds() -> tuple[str, ...]:
    return tuple(SHAPES)


def _validate_shape(v: Any) -> Shape:
    """A shape object of any registered kind (``rect`` where it names none)."""
    if isinstance(v, Shape):
        return v
    if not isinstance(v, dict):
        raise InputError(f"expected {Shape.what}, got {type(v).__name__ if v is not None else 'null'}")
    kind = v.get("kind", "rect")
    cls = SHAPES.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise InputError(f"unknown value {kind!r}; expected one of {', '.join(SHAPES)}", "kind")
    from pydantic import ValidationError

    try:
        return cls.model_validate(v)
    except ValidationError as e:
        from .messages import first_error

        raise first_error(e) from None


class AnyShape:
    """The type of a ``shape`` field: one of the registered kinds, told apart by ``kind``.  Its JSON
    Schema is a marker the schema generator replaces with the kinds registered then."""

    MARK = {"x-inbetweener": "AnyShape"}

    @classmethod
    def __get_pydantic_core_schema__(cls, source, handler):
        from pydantic_core import core_schema

        return core_schema.no_info_plain_validator_function(
            _validate_shape,
            serialization=core_schema.plain_serializer_function_ser_schema(
                lambda s: s.model_dump(mode="json", by_alias=True, exclude_unset=True)
            ),
        )

    @classmethod
    def __get_pydantic_json_schema__(cls, schema, handler):
        return dict(cls.MARK)
