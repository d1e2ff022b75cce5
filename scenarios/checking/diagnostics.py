"""Readable scenario errors: field paths, offending values, what is allowed, "did you mean".

pydantic's raw errors are turned into one line per problem::

    crossing.yaml: robots[2].control.polar.kp_linear: must be >= 0, got -1.0
    crossing.yaml: defaults.mas: unknown key 'mas' (did you mean 'mass'?); allowed keys: ...
"""

from __future__ import annotations

import difflib
import re
import types
import typing
from collections.abc import Iterable, Sequence
from typing import Any

from pydantic import BaseModel, Tag, ValidationError

from robotarena.scenarios.checking.checks import CrossCheckError
from robotarena.scenarios.limits import MAX_NAME_LENGTH
from robotarena.scenarios.parts.components import COLOR_PATTERN, NAME_PATTERN

PathPart = str | int

PATTERN_TEXT = {
    COLOR_PATTERN: "must be a colour '#rrggbb'",
    NAME_PATTERN: "must be a name of letters, digits, '_', '.' and '-', starting with a "
    "letter or digit",
}


def did_you_mean(word: str, options: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest option, or an empty string."""
    close = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def format_path(parts: Sequence[PathPart]) -> str:
    """``('robots', 2, 'control')`` -> ``robots[2].control``."""
    text = ""
    for part in parts:
        if not isinstance(part, int) and not (isinstance(part, str) and part.isprintable()):
            part = repr(part)  # a key with a line break or a tab must not split the message
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text


# ---------------------------------------------------------------- walking the model types


def strip_type(tp: object) -> Any:
    """Remove Annotated wrappers and a None member from Optional."""
    while typing.get_origin(tp) is typing.Annotated:
        tp = typing.get_args(tp)[0]
    if is_union(tp):
        members = [m for m in typing.get_args(tp) if m is not type(None)]
        if len(members) == 1:
            return strip_type(members[0])
    return tp


def is_union(tp: object) -> bool:
    return typing.get_origin(tp) in (typing.Union, types.UnionType)


def _is_model(tp: object) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def union_members(tp: object) -> list[tuple[str | None, Any]]:
    """(tag, type) of each member of a (discriminated) union, tags from Tag or ``type``."""
    out: list[tuple[str | None, Any]] = []
    for member in typing.get_args(_strip_annotated(tp)):
        if member is type(None):
            continue
        tag: str | None = None
        if typing.get_origin(member) is typing.Annotated:
            tag = next((m.tag for m in member.__metadata__ if isinstance(m, Tag)), None)
        inner = strip_type(member)
        if tag is None and _is_model(inner) and "type" in inner.model_fields:
            args = typing.get_args(inner.model_fields["type"].annotation)
            tag = args[0] if len(args) == 1 and isinstance(args[0], str) else None
        out.append((tag, inner))
    return out


def _strip_annotated(tp: object) -> Any:
    while typing.get_origin(tp) is typing.Annotated:
        tp = typing.get_args(tp)[0]
    return tp


def field_names(tp: object) -> list[str]:
    """Keys allowed for a model type (all members' keys for a union of models)."""
    tp = strip_type(tp)
    if _is_model(tp):
        return list(tp.model_fields)
    if is_union(tp):
        names: list[str] = []
        for _, member in union_members(tp):
            names += [n for n in field_names(member) if n not in names]
        return names
    return []


def descend(tp: object, part: PathPart) -> tuple[Any, bool] | None:
    """Type reached from ``tp`` by one path part, and whether the part was a union tag.

    None when the part does not exist there (unknown key, index into a non-list).
    """
    tp = strip_type(tp)
    if isinstance(part, int):
        origin = typing.get_origin(tp)
        args = typing.get_args(tp)
        if origin is list:
            return args[0], False
        if origin is tuple and args:
            return (args[-1] if args[-1] is Ellipsis else args[min(part, len(args) - 1)]), False
        return None
    if _is_model(tp):
        field = tp.model_fields.get(part)
        return None if field is None else (field.annotation, False)
    if is_union(tp):
        members = union_members(tp)
        for tag, member in members:
            if tag == part:
                return member, True
        for _, member in members:
            if _is_model(member) and part in member.model_fields:
                return member.model_fields[part].annotation, False
    return None


def walk(root: object, loc: Sequence[PathPart]) -> tuple[list[PathPart], Any]:
    """Display path of a pydantic ``loc`` (union tags removed) and the type at its end."""
    shown: list[PathPart] = []
    tp: object = root
    for part in loc:
        step = descend(tp, part) if tp is not None else None
        if step is None:
            tp = None
            shown.append(part)
            continue
        tp, is_tag = step
        if not is_tag:
            shown.append(part)
    return shown, tp


# ---------------------------------------------------------------- one error -> one line


def short(value: object, limit: int = 80) -> str:
    """A compact repr of an offending value, at most ``limit`` characters.

    Only as much of the value is looked at as can be shown, so a huge or deeply nested
    value (a billion-laughs expansion, a 10^6-item list) costs no more than a small one.
    """
    if isinstance(value, dict):
        parts: list[str] = []
        size = 0
        for key in value:
            plain = isinstance(key, str) and key.isprintable()
            parts.append(key[:limit] if plain else _bounded_repr(key, limit))
            size += len(parts[-1]) + 2
            if size > limit:
                break
        text = "a mapping {" + ", ".join(parts) + "}"
    else:
        text = _bounded_repr(value, limit)
    return text if len(text) <= limit else text[: limit - 3] + "..."


_REPR_DEPTH = 8
"""Levels of nested lists and mappings shown by :func:`short` before ``...``."""


def _bounded_repr(value: object, budget: int, depth: int = 0) -> str:
    """repr(value), cut off once about ``budget`` characters are written."""
    if isinstance(value, list | tuple | dict):
        if depth >= _REPR_DEPTH:
            return "..."
        is_dict = isinstance(value, dict)
        opening, closing = ("{", "}") if is_dict else (("[", "]") if isinstance(value, list)
                                                       else ("(", ")"))
        parts: list[str] = []
        size = 1
        items: Iterable[Any] = value.items() if isinstance(value, dict) else value
        for item in items:
            if size > budget:
                parts.append("...")
                break
            if is_dict:
                key, val = item
                part = (f"{_bounded_repr(key, budget - size, depth + 1)}: "
                        f"{_bounded_repr(val, budget - size, depth + 1)}")
            else:
                part = _bounded_repr(item, budget - size, depth + 1)
            parts.append(part)
            size += len(part) + 2
        return opening + ", ".join(parts) + closing
    if isinstance(value, str | bytes):
        return repr(value[: budget + 1])
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 256:
        return f"<an integer of {value.bit_length()} bits>"
    text = repr(value)
    return text[: budget + 1]


def _quoted(text: str) -> list[str]:
    return re.findall(r"'([^']*)'", text)


def _length_text(err: dict[str, Any], tp: object) -> str:
    ctx = err.get("ctx", {})
    actual = ctx.get("actual_length")
    args = typing.get_args(strip_type(tp)) if tp is not None else ()
    if typing.get_origin(strip_type(tp)) is tuple and args and args[-1] is not Ellipsis:
        return f"must have exactly {len(args)} items, got {actual}: {short(err.get('input'))}"
    if err["type"] == "too_short":
        return f"must have at least {ctx.get('min_length')} items, got {actual}"
    return f"must have at most {ctx.get('max_length')} items, got {actual}"


def describe(err: dict[str, Any], parent: object, tp: object, key: PathPart | None) -> str:
    """What is wrong and what is allowed, for one pydantic error dict."""
    kind = err["type"]
    ctx = err.get("ctx", {})
    got = f", got {short(err.get('input'))}"
    if kind == "missing":
        return "required key is missing"
    if kind == "extra_forbidden":
        allowed = field_names(parent)
        hint = did_you_mean(str(key), allowed)
        return f"unknown key {key!r}{hint}; allowed keys here: {', '.join(allowed)}"
    bounds = {
        "greater_than": ("> ", "gt"),
        "greater_than_equal": (">= ", "ge"),
        "less_than": ("< ", "lt"),
        "less_than_equal": ("<= ", "le"),
    }
    if kind in bounds:
        op, name = bounds[kind]
        return f"must be {op}{ctx.get(name)}{got}"
    simple = {
        "finite_number": "must be a finite number (not NaN or infinity)",
        "float_type": "must be a number",
        "float_parsing": "must be a number",
        "int_type": "must be an integer",
        "int_parsing": "must be an integer",
        "int_from_float": "must be an integer",
        "bool_type": "must be true or false",
        "bool_parsing": "must be true or false",
        "string_type": "must be a string",
        "list_type": "must be a list",
        "tuple_type": "must be a list",
        "model_type": "must be a mapping of keys to values",
        "model_attributes_type": "must be a mapping of keys to values",
        "dict_type": "must be a mapping of keys to values",
    }
    if kind in simple:
        return simple[kind] + got
    if kind == "string_pattern_mismatch":
        pattern = ctx.get("pattern", "")
        return PATTERN_TEXT.get(pattern, f"must match the pattern {pattern}") + got
    if kind == "string_too_long":
        why = (f" (its members are named '<group>_000', ..., and a name has at most "
               f"{MAX_NAME_LENGTH} characters)") if key == "group" else ""
        return f"must be at most {ctx.get('max_length')} characters{why}" + got
    if kind == "literal_error":
        options = _quoted(str(ctx.get("expected", "")))
        hint = did_you_mean(str(err.get("input")), options)
        return f"must be one of {', '.join(options)}{got}{hint}"
    if kind in ("too_short", "too_long"):
        return _length_text(err, tp)
    if kind == "union_tag_invalid":
        options = _quoted(str(ctx.get("expected_tags", "")))
        tag = str(ctx.get("tag"))
        return f"unknown type {tag!r}{did_you_mean(tag, options)}; allowed: {', '.join(options)}"
    if kind == "union_tag_not_found":
        options = [str(t) for t, _ in union_members(tp)] if tp is not None else []
        listed = ", ".join(str(t) for t in options)
        return f"needs a 'type' key; allowed types: {listed}"
    if kind == "value_error" and "error" in ctx:
        return str(ctx["error"])
    return str(err.get("msg", "invalid value")) + got


def error_items(exc: ValidationError, root: type[BaseModel]) -> list[tuple[str, str]]:
    """(field path, message) for each problem in ``exc``, cross-check problems expanded."""
    lines: list[tuple[str, str]] = []
    for err in exc.errors():
        ctx = err.get("ctx", {})
        if err["type"] == "value_error" and isinstance(ctx.get("error"), CrossCheckError):
            lines += [(p.path, p.message) for p in ctx["error"].problems]
            continue
        loc = list(err["loc"])
        shown, tp = walk(root, loc)
        parent = walk(root, loc[:-1])[1] if loc else root
        key = loc[-1] if loc else None
        if err["type"] in ("union_tag_invalid", "union_tag_not_found"):
            shown = [*shown, "type"]
        args = typing.get_args(strip_type(parent))
        if err["type"] == "missing" and isinstance(key, int) and args and args[-1] is not Ellipsis:
            # a fixed-length list (pose, point, size) that is too short: one line for the list
            item = (format_path(shown[:-1]), f"must have exactly {len(args)} items, got "
                    f"{len(err.get('input') or [])}: {short(err.get('input'))}")
            if item not in lines:
                lines.append(item)
            continue
        message = describe(dict(err), parent, tp, key)
        if err["type"] == "missing" and shown[:1] == ["robots"] and len(shown) == 3:
            message += " (a robot entry needs name and start; a group entry needs group, count "
            message += "and layout)"
        lines.append((format_path(shown) or "(top level)", message))
    return lines
