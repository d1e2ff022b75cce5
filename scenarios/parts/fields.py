"""The building blocks of every scenario model: strict numbers, names, colours, StrictModel.

Units are SI (m, kg, s, N, N m, rad). Numbers are strict: ``"1.0"`` or ``true`` is not a
number; NaN and infinities are rejected by :class:`StrictModel`; every number is at most
:data:`~robotarena.scenarios.limits.MAX_MAGNITUDE` in magnitude (1,000 km, 11 days, ...),
so sizes and coordinates stay where doubles and the engine hold them exactly enough and no
product of them overflows. Flags are strict too: ``"yes"``, ``"on"`` or ``1`` is not
``true``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, Strict, StringConstraints

from robotarena.scenarios import limits

COLOR_PATTERN = r"^#[0-9a-fA-F]{6}$"
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$"

_MAX = limits.MAX_MAGNITUDE
Number = Annotated[float, Strict(), Field(ge=-_MAX, le=_MAX)]
Positive = Annotated[float, Strict(), Field(gt=0, le=_MAX)]
NonNegative = Annotated[float, Strict(), Field(ge=0, le=_MAX)]
PositiveInt = Annotated[int, Strict(), Field(ge=1, le=limits.MAX_COUNT)]
Flag = Annotated[bool, Strict()]
"""``true`` or ``false`` only (YAML's ``yes``/``on`` and the numbers 0 and 1 are refused)."""
Point = tuple[Number, Number]
Pose = tuple[Number, Number, Number]
Size = tuple[Positive, Positive]
Region = tuple[Point, Point]
Color = Annotated[str, Strict(), StringConstraints(pattern=COLOR_PATTERN)]
Name = Annotated[str, Strict(), StringConstraints(pattern=NAME_PATTERN,
                                                  max_length=limits.MAX_NAME_LENGTH)]


class StrictModel(BaseModel):
    """Base of every scenario model: unknown keys and NaN/inf are errors; instances are frozen."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


def described(
    meaning: str,
    unit: str = "",
    # Any: a field default, of the field's type
    default: Any = ...,
    *,
    default_factory: Callable[[], Any] | None = None,
) -> Any:
    """A pydantic ``Field`` whose JSON Schema carries ``meaning`` and its ``unit``.

    The description reads ``meaning [unit]`` (just ``meaning`` without a unit); the unit is
    also kept as the schema keyword ``unit``, which the format guide reads. Defaults and
    validation are those of the annotated type: this adds words only.
    """
    text = f"{meaning} [{unit}]" if unit else meaning
    extra: dict[str, Any] | None = {"unit": unit} if unit else None
    if default_factory is not None:
        return Field(default_factory=default_factory, description=text, json_schema_extra=extra)
    return Field(default, description=text, json_schema_extra=extra)
