"""Closed, typed configuration models and readable error messages for them.

Every model derives from :class:`Closed`: an unknown key is an error that names the key, the
closest known key and all allowed keys, never a silent default.
"""

from __future__ import annotations

import difflib
import types
import typing
from typing import Annotated, Any, Literal, TypeVar, get_args, get_origin

import annotated_types as at
from pydantic import BaseModel, ConfigDict, ValidationError, model_validator
from pydantic.fields import FieldInfo

from boxpush2d.errors import ConfigError

M = TypeVar("M", bound=BaseModel)


def suggest(name: str, known: list[str] | tuple[str, ...]) -> str:
    """' (did you mean 'x'?)' when a close known name exists, else ''."""
    close = difflib.get_close_matches(str(name), list(known), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def unknown_name_message(kind: str, name: str, known: list[str] | tuple[str, ...]) -> str:
    return f"unknown {kind} '{name}'{suggest(name, known)}; allowed: {', '.join(sorted(known))}"


class Closed(BaseModel):
    """Base of every config and scene model: frozen, finite numbers only, unknown keys rejected. A field's
    docstring (the string literal under it) is its description in the JSON Schema and in error hints."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True)

    @model_validator(mode="before")
    @classmethod
    def _reject_unknown_keys(cls, data: Any) -> Any:
        if isinstance(data, dict):
            known = list(cls.model_fields)
            unknown = [k for k in data if k not in cls.model_fields]
            if unknown:
                raise ValueError("; ".join(unknown_name_message("key", k, known) for k in unknown))
        return data


def _loc_text(loc: tuple[Any, ...], raw: Any) -> str:
    """Render a pydantic location as `obstacles[1] (table).size`, naming objects by their `name`."""
    parts: list[str] = []
    node = raw
    for item in loc:
        if isinstance(item, int):
            label = f"[{item}]"
            if isinstance(node, list) and 0 <= item < len(node):
                node = node[item]
                if isinstance(node, dict) and isinstance(node.get("name"), str):
                    label += f" ({node['name']})"
            else:
                node = None
            parts.append(label)
        else:
            # Pydantic inserts union-member tags such as 'rect' into locations; they are not keys.
            if isinstance(node, dict) and item not in node and parts and _is_tag(item):
                continue
            parts.append(("." if parts else "") + str(item))
            node = node.get(item) if isinstance(node, dict) else None
    return "".join(parts)


def _is_tag(item: str) -> bool:
    return item.startswith("function-") or item in {"rect", "polygon"}


# Errors that say only what the input is not; the line then says what the field expects.
_HINTED = ("missing", "too_short", "too_long", "int_from_float", "model_type", "dict_type")


def _bounds(meta: list[Any], integer: bool) -> str:
    lo = next(((m.ge, ">=") for m in meta if isinstance(m, at.Ge)), None) or next(
        ((m.gt, ">") for m in meta if isinstance(m, at.Gt)), None
    )
    hi = next(((m.le, "<=") for m in meta if isinstance(m, at.Le)), None) or next(
        ((m.lt, "<") for m in meta if isinstance(m, at.Lt)), None
    )
    if lo and hi and lo[1] == ">=" and hi[1] == "<=":
        return f" {lo[0]}-{hi[0]}" if integer else f" in [{lo[0]}, {hi[0]}]"
    return "".join(f" {op} {v}" for v, op in (b for b in (lo, hi) if b))


def _nouns(tp: Any, meta: list[Any] = ()) -> tuple[str, str]:
    """(singular with article, plural) of what a type accepts, e.g. ('a number > 0', 'numbers > 0')."""
    if get_origin(tp) is Annotated:
        base, *extra = get_args(tp)
        meta = [*meta, *(m for e in extra for m in (e.metadata if isinstance(e, FieldInfo) else [e]))]
        return _nouns(base, meta)
    if tp is bool:
        return "true or false", "true or false values"
    if tp is int:
        b = _bounds(list(meta), True)
        return f"an integer{b}", f"integers{b}"
    if tp is float:
        b = _bounds(list(meta), False)
        return f"a number{b}", f"numbers{b}"
    if tp is str:
        return "a string", "strings"
    if get_origin(tp) is Literal:
        return "one of " + ", ".join(map(str, get_args(tp))), "values"
    if get_origin(tp) in (typing.Union, types.UnionType):
        parts = [_nouns(a)[0] for a in get_args(tp) if a is not type(None)]
        return " or ".join(parts), "values"
    if get_origin(tp) is tuple:
        args = get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            least = next((m.min_length for m in meta if isinstance(m, at.MinLen)), 0)
            many = f"at least {least} " if least else ""
            return f"a list of {many}{_nouns(args[0])[1]}", "lists"
        items = [_nouns(a) for a in args]
        if len({i[1] for i in items}) == 1:
            return f"a list of {len(args)} {items[0][1]}", f"lists of {len(args)} {items[0][1]}"
        return "a list [" + ", ".join(i[0] for i in items) + "]", "lists"
    if get_origin(tp) is dict or tp is dict:
        return "a mapping", "mappings"
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return f"a mapping with keys {', '.join(tp.model_fields)}", "mappings"
    return "a value of another form", "values"


def _field_at(model: type[BaseModel], loc: tuple[Any, ...]) -> tuple[tuple[Any, ...], FieldInfo] | None:
    """The innermost model field along an error location (its location prefix and FieldInfo)."""
    tp: Any = model
    found = None
    for i, item in enumerate(loc):
        if get_origin(tp) in (typing.Union, types.UnionType):
            members = [a for a in get_args(tp) if isinstance(a, type) and issubclass(a, BaseModel)]
            tp = next((m for m in members if isinstance(item, str) and item in m.model_fields), tp)
        if isinstance(item, str) and isinstance(tp, type) and issubclass(tp, BaseModel):
            if item not in tp.model_fields:
                continue  # a union member's tag, not a key
            info = tp.model_fields[item]
            found, tp = (loc[: i + 1], info), info.annotation
        elif isinstance(item, int) and get_origin(tp) is tuple:
            args = get_args(tp)
            tp = args[0] if len(args) == 2 and args[1] is Ellipsis else (args[item] if item < len(args) else None)
            while get_origin(tp) is Annotated:
                tp = get_args(tp)[0]
        else:
            break
    return found


def form_of(info: FieldInfo) -> str:
    """What a field accepts, in words from its type: 'a list of 3 integers 0-255', 'a number > 0'."""
    return _nouns(info.annotation, list(info.metadata))[0]


def expected_form(info: FieldInfo) -> str:
    """`expected <form from the type>`, and the field's description when it has one."""
    form = form_of(info)
    desc = (info.description or "").strip().split("\n\n")[0].replace("\n", " ")
    return f"expected {form}" + (f" ({desc[0].lower() + desc[1:].rstrip('.')})" if desc else "")


def format_validation_error(err: ValidationError, raw: Any, model: type[BaseModel] | None = None) -> list[str]:
    """One line per problem: `<location>: <message>` with pydantic's boilerplate trimmed; where the message
    only says what the input is not, the field's expected form (from its type and description) follows,
    once per field."""
    errors = err.errors()
    hinted: set[tuple[Any, ...]] = set()
    item_locs = {tuple(e["loc"][:-1]) for e in errors if e["loc"] and isinstance(e["loc"][-1], int)}
    item_locs |= {tuple(e["loc"][:i]) for e in errors for i in range(len(e["loc"])) if isinstance(e["loc"][i], int)}
    lines = []
    for e in errors:
        # A list whose item failed also reports being too short; the item's error says it all.
        if e["type"] == "too_short" and tuple(e["loc"]) in item_locs:
            continue
        msg = e["msg"]
        for prefix in ("Value error, ", "Assertion failed, "):
            if msg.startswith(prefix):
                msg = msg[len(prefix) :]
        if e["type"] == "finite_number":
            msg = "must be a finite number (got NaN or infinity)"
        hint = _field_at(model, tuple(e["loc"])) if model is not None else None
        kind = e["type"]
        if hint is not None and hint[0] not in hinted and (kind.endswith(("_type", "_parsing")) or kind in _HINTED):
            hinted.add(hint[0])
            msg = f"{msg}; {expected_form(hint[1])}"
        where = _loc_text(tuple(e["loc"]), raw)
        lines.append(f"{where}: {msg}" if where else msg)
    return lines


def parse_model(model: type[M], raw: Any, source: str | None = None) -> M:
    """Validate `raw` into `model`, raising ConfigError with one readable line per problem."""
    try:
        return model.model_validate(raw)
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, raw, model), source) from None
