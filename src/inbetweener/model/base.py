"""The base of every scene-model type: frozen, strict, unknown fields refused by name."""

from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, model_validator

from ..errors import InputError
from ..values import kind_of

_FIELD_NAMES: dict = {}  # (model class, fields version) -> field names


class Model(BaseModel):
    """A frozen pydantic model whose fields are checked by the types of :mod:`.fields`.

    Unknown fields are errors (they are usually typos) that list the valid ones; ``what``
    describes the JSON object in the error for a value that is not an object.  Fields that a
    subclass accepts beyond its own (a registered mode's) are named by :meth:`extra_fields`.
    """

    model_config = ConfigDict(
        frozen=True,
        extra="forbid",
        populate_by_name=True,
        validate_default=False,
        arbitrary_types_allowed=False,
        defer_build=True,
    )
    what: ClassVar[str] = "an object"
    nullable: ClassVar[frozenset] = (
        frozenset()
    )  # fields where null means something (no fill); elsewhere leave a field out

    def __init__(self, /, **data: Any):
        """Built in code: the same checks as a file's, and a refusal is the same one-line located error."""
        from pydantic import ValidationError

        # numpy arrays and numbers, as code passes them, are the lists and numbers a file would hold; a
        # keyword given None is a field left out (where None does not mean something of its own)
        data = {
            k: v.tolist() if hasattr(v, "tolist") and not isinstance(v, (str, bytes)) else v
            for k, v in data.items()
            if v is not None or k in self.nullable
        }
        try:
            super().__init__(**data)
        except ValidationError as e:
            from .messages import first_error

            raise first_error(e) from None

    def get(self, name: str, default: Any = None) -> Any:
        """A field by name as a scene file says it, or ``default`` where it says nothing (as a mapping's
        ``get``: a mode's own fields, which a key keeps beside its own, included)."""
        if name in type(self).model_fields:
            value = getattr(self, name)
        else:
            value = (self.__pydantic_extra__ or {}).get(name)
        return default if value is None else value

    @classmethod
    def field_names(cls) -> frozenset[str]:
        """The fields a file may give (made once per class, and again when ``fields_version`` changes)."""
        key = (cls, cls.fields_version())
        names = _FIELD_NAMES.get(key)
        if names is None:
            names = _FIELD_NAMES[key] = frozenset(
                {f.alias or name for name, f in cls.model_fields.items()} | set(cls.extra_fields())
            )
        return names

    @classmethod
    def extra_fields(cls) -> dict:
        return {}

    @classmethod
    def fields_version(cls) -> int:
        """Changes when :meth:`extra_fields` may have (a mode registered)."""
        return 0

    @model_validator(mode="before")
    @classmethod
    def _known_fields(cls, data: Any) -> Any:
        if isinstance(data, BaseModel):
            return data
        if not isinstance(data, dict):
            raise InputError(f"expected {cls.what}, got {kind_of(data)}")
        allowed = cls.field_names()
        for k, v in data.items():
            if k not in allowed:
                raise InputError(f"unknown field {str(k)[:60]!r}; expected one of {', '.join(sorted(allowed))}", str(k))
            if v is None and k not in cls.nullable:
                raise InputError(f"null is not a value of {str(k)!r}: leave the field out for its default", str(k))
        return data

    @classmethod
    def __get_pydantic_json_schema__(cls, core_schema, handler):
        schema = handler(core_schema)
        target = handler.resolve_ref_schema(schema)
        for name, prop in target.get("properties", {}).items():  # as the loader: null only where it means something
            options = prop.get("anyOf")
            if name in cls.nullable or not options or {"type": "null"} not in options:
                continue
            rest = [o for o in options if o != {"type": "null"}]
            extra = {
                k: v for k, v in prop.items() if k not in ("anyOf", "default") or (k == "default" and v is not None)
            }
            target["properties"][name] = {**rest[0], **extra} if len(rest) == 1 else {"anyOf": rest, **extra}
        return schema

    def dump(self) -> dict:
        """The fields as given (defaults left out), as JSON values: what the scene file says."""
        return self.model_dump(mode="json", by_alias=True, exclude_unset=True)
