"""The value types of scene files, each checked once: numbers, values, colors, easings.

Each type validates and returns the input *unchanged* (an int stays an int, a color string stays
the string), so a model dumps back exactly what the user wrote; the checks raise
:class:`~inbetweener.errors.InputError` with a path relative to the field, which the loader
places under the field's own JSON path.
"""

import math
from typing import Annotated, Any, Literal

from .errors import InputError

MAX_STRING = 100_000  # characters in any string of a scene file (SVG data included)
MAX_MAGNITUDE = 1e12  # of any number in a scene file: beyond it, cubic coefficients and pixels overflow
MAX_ITEMS = 1_000_000  # numbers in one value (a vertex array)


def kind_of(x: Any) -> str:
    """How a JSON value is named in an error: 'a string', 'a list', ..."""
    return {
        dict: "an object",
        list: "a list",
        str: "a string",
        bool: "a boolean",
        type(None): "null",
        int: "a number",
        float: "a number",
    }.get(type(x), type(x).__name__)


def check_number(x: Any) -> int | float:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError(f"expected a number, got {kind_of(x)}")
    if not math.isfinite(x):
        raise InputError("expected a finite number")
    if abs(x) > MAX_MAGNITUDE:
        raise InputError(f"{x:.3g} is beyond the largest number a scene may hold (±{MAX_MAGNITUDE:.0e})")
    return x


def _positive(x: Any) -> int | float:
    if check_number(x) <= 0:
        raise InputError(f"expected a positive number, got {x:g}")
    return x


def _unit(x: Any) -> int | float:
    if not 0 <= check_number(x) <= 1:
        raise InputError(f"expected a number in [0, 1], got {x:g}")
    return x


def check_string(x: Any) -> str:
    if not isinstance(x, str):
        raise InputError(f"expected a string, got {kind_of(x)}")
    if len(x) > MAX_STRING:
        raise InputError(f"a string of {len(x)} characters is longer than the limit of {MAX_STRING}")
    return x


def _whole(x: Any) -> int:
    if isinstance(x, bool) or not isinstance(x, int):
        if isinstance(x, float) and x.is_integer():
            return x
        raise InputError(f"expected a whole number, got {kind_of(x) if not isinstance(x, float) else x}")
    return x


def check_value(x: Any) -> Any:
    """A key value: a number, a string, a boolean, or a rectangular nested list of numbers."""
    if isinstance(x, (bool, str)):
        return check_string(x) if isinstance(x, str) else x
    if isinstance(x, (int, float)):
        return check_number(x)
    if isinstance(x, list):
        _array(x, 0, [0])
        return x
    raise InputError(f"expected a number, a list of numbers, a string or a boolean, got {kind_of(x)}")


_PLAIN = (int, float)  # exactly: a bool is not a number here


def _array(x: list, depth: int, count: list) -> tuple:
    """The shape of a nested list of numbers (every number finite), else a located error."""
    if depth > 8:
        raise InputError("lists nested more than 8 deep")
    if not x:
        raise InputError("expected a non-empty list")
    # the usual value, a list of plain numbers, checked in one pass (a NaN, an infinity or a number
    # too large fails the comparison: the loop below says which)
    if all(type(v) in _PLAIN for v in x) and all(abs(v) <= MAX_MAGNITUDE for v in x):
        count[0] += len(x)
        if count[0] > MAX_ITEMS:
            raise InputError(f"more than {MAX_ITEMS} numbers in one value")
        return (len(x),)
    shapes = set()
    for i, item in enumerate(x):
        try:
            if isinstance(item, list):
                shapes.add(_array(item, depth + 1, count))
            else:
                check_number(item)
                count[0] += 1
                shapes.add(())
        except InputError as e:
            raise e.at(f"[{i}]") from None
        if len(shapes) > 1:
            raise InputError("the lists are not all the same shape", f"[{i}]")
    if count[0] > MAX_ITEMS:
        raise InputError(f"more than {MAX_ITEMS} numbers in one value")
    return (len(x),) + shapes.pop()


def check_color(x: Any) -> Any:
    from .color import parse_color

    if isinstance(x, list):
        if not 3 <= len(x) <= 4:
            raise InputError(f"expected a color as 3 or 4 numbers, got {len(x)}")
        return _each(x, check_number)
    parse_color(check_string(x))
    return x


def _each(items: list, check) -> list:
    """``check`` every item; an error is placed at the item's index."""
    for i, item in enumerate(items):
        try:
            check(item)
        except InputError as e:
            raise e.at(f"[{i}]") from None
    return items


def check_background(x: Any) -> Any:
    """One color, or a list of two or more colors (a vertical gradient, top to bottom)."""
    from .color import is_gradient

    return _each(x, check_color) if is_gradient(x) else check_color(x)


def check_easing(x: Any) -> str:
    from .easing import easing

    easing(check_string(x))  # parses CSS easing strings and Penner names; raises a one-line error
    return x


def check_svg(x: Any) -> str:
    from .path.svg import parse_svg

    parse_svg(check_string(x))
    return x


_NUMBER = {"type": "number", "minimum": -MAX_MAGNITUDE, "maximum": MAX_MAGNITUDE}
# a nested list of numbers refers to itself; pydantic cannot hold such a reference in a field's
# schema, so fields carry this marker and the schema generator swaps it for the reference
ARRAY_MARK = {"x-inbetweener": "NumberArray"}
_VALUE_ARRAY = {"type": "array", "minItems": 1, "items": {"anyOf": [_NUMBER, ARRAY_MARK]}}
_COLOR = {"anyOf": [{"type": "string"}, {"type": "array", "items": _NUMBER, "minItems": 3, "maxItems": 4}]}


def _same(x):
    return x


def _field_type(name: str, check, json_schema: dict, python_type=Any):
    """A field type checked by ``check`` and written back as read (an int stays an int), with its
    JSON Schema; its pydantic core schema is built once and shared by every field of the type."""
    from pydantic_core import core_schema

    compiled = core_schema.no_info_plain_validator_function(
        check, serialization=core_schema.plain_serializer_function_ser_schema(_same)
    )

    def core(cls, source, handler):
        return compiled

    def schema(cls, cs, handler):
        return dict(json_schema)

    marker = type(
        name,
        (),
        {
            "__get_pydantic_core_schema__": classmethod(core),
            "__get_pydantic_json_schema__": classmethod(schema),
            "__doc__": check.__doc__,
        },
    )
    return Annotated[python_type, marker]


Number = _field_type("Number", check_number, _NUMBER, float)
PositiveNumber = _field_type(
    "PositiveNumber", _positive, {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_MAGNITUDE}, float
)
UnitNumber = _field_type("UnitNumber", _unit, {"type": "number", "minimum": 0, "maximum": 1}, float)
WholeNumber = _field_type(
    "WholeNumber", _whole, {"type": "integer", "minimum": -MAX_MAGNITUDE, "maximum": MAX_MAGNITUDE}, int
)
Text = _field_type("Text", check_string, {"type": "string", "maxLength": MAX_STRING}, str)
Value = _field_type("Value", check_value, {"anyOf": [_NUMBER, {"type": "string"}, {"type": "boolean"}, ARRAY_MARK]})
NumberArray = _field_type("NumberArray", lambda x: check_value(x) if isinstance(x, list) else _not_list(x), ARRAY_MARK)
Color = _field_type("Color", check_color, _COLOR)
Background = _field_type(
    "Background", check_background, {"anyOf": [_COLOR, {"type": "array", "items": _COLOR, "minItems": 2}]}
)
Easing = _field_type("Easing", check_easing, {"type": "string"}, str)
SvgData = _field_type("SvgData", check_svg, {"type": "string", "maxLength": MAX_STRING}, str)
NUMBER_ARRAY_SCHEMA = _VALUE_ARRAY  # the $defs entry every NumberArray reference points to


def _not_list(x):
    raise InputError(f"expected a list of numbers, got {kind_of(x)}")


def fixed_list(n: int, most: int | None = None):
    """A list of exactly ``n`` numbers (a 3-vector, a quaternion), or of ``n`` to ``most``."""
    from pydantic import Field

    return Annotated[list[Number], Field(min_length=n, max_length=n if most is None else most)]


Vector3 = fixed_list(3)
Quaternion = fixed_list(4)  # (w, x, y, z)
# fields that hold a list of exactly this many numbers, for the error that says so
FIXED_LENGTHS = {"euler": 3, "axis": 3, "quat": 4, "orientation": 4, "up": 3, "look_at": 3, "anchor": 2}
BsplineFit = Literal["approximating", "interpolating"]  # a B-spline through its keys, or near them
