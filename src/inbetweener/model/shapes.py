"""What an object looks like: one type per shape kind, its defaults stated here once.

Coordinates are the canvas's (x right, y down), in the object's own frame: a shape is centred
on the object's origin.  The placement and paint fields (``position``, ``rotation``, ``fill`` ...)
are the static values of properties that tracks of the same name animate.
"""

from typing import Annotated, Any, ClassVar, Literal, Union

from pydantic import Discriminator, Field, Tag, model_validator

from ..errors import InputError
from .base import Model
from ..values import Color, Number, NumberArray, PositiveNumber, SvgData, Text, UnitNumber, WholeNumber

SHAPE_KINDS = ("rect", "ellipse", "polygon", "regular", "star", "path", "image", "text", "group")
MAX_SIDES = 10_000

Vector = Annotated[list[Number], Field(min_length=2, max_length=3)]
Quaternion = Annotated[list[Number], Field(min_length=4, max_length=4)]

# fields that hold a list of exactly this many numbers, for the error that says so
FIXED_LENGTHS = {"euler": 3, "axis": 3, "quat": 4, "orientation": 4, "up": 3, "look_at": 3, "anchor": 2}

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
    scale: Number | Annotated[list[Number], Field(min_length=2, max_length=2)] = 1
    anchor: Annotated[list[Number], Field(min_length=2, max_length=2)] = (0, 0)
    opacity: Number = 1
    z: Number = 0
    back: Color | None = None  # a card's fill seen from behind (default: its front fill)
    shade: UnitNumber = 0  # how much a card darkens as it turns edge-on
    orientation: Quaternion | None = None  # a card's fixed orientation (w, x, y, z)


class Rect(Shape):
    kind: Literal["rect"] = "rect"
    width: PositiveNumber = 100
    height: PositiveNumber = 100
    radius: Number = 0  # corner radius


class Ellipse(Shape):
    kind: Literal["ellipse"]
    width: PositiveNumber = 100
    height: PositiveNumber | None = None  # default: the width (a circle)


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


class Star(Regular):
    kind: Literal["star"]
    inner: PositiveNumber | None = None  # default: half the radius


class PathShape(Shape):
    kind: Literal["path"]
    svg: SvgData


class Image(Shape):
    properties: ClassVar[tuple[str, ...]] = PLACEMENT + ("morph",)
    kind: Literal["image"]
    src: Text | None = None  # a file beside the scene; or a 'morph' track of images
    width: PositiveNumber | None = None  # default: the image's own size
    height: PositiveNumber | None = None


class TextShape(Shape):
    properties: ClassVar[tuple[str, ...]] = PLACEMENT + ("fill",)
    kind: Literal["text"]
    text: Text
    size: PositiveNumber = 24
    align: Literal["left", "center", "right"] = "center"
    fill: Color | None = "#000000"


class Group(Shape):
    properties: ClassVar[tuple[str, ...]] = PLACEMENT
    kind: Literal["group"]


def shape_kind(v: Any) -> str:
    if isinstance(v, Shape):
        return "~" + v.kind
    if not isinstance(v, dict):
        return "~rect"  # the rect's own check names what was expected
    kind = v.get("kind", "rect")
    return "~" + kind if kind in SHAPE_KINDS else "~?"


AnyShape = Annotated[
    Union[  # noqa: UP007 - a union of a generated tuple of types
        tuple(
            Annotated[cls, Tag("~" + kind)]
            for kind, cls in zip(
                SHAPE_KINDS, (Rect, Ellipse, Polygon, Regular, Star, PathShape, Image, TextShape, Group)
            )
        )
    ],
    Discriminator(shape_kind, custom_error_type="shape_kind", custom_error_message="unknown shape kind"),
]
