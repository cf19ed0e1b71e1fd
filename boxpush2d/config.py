"""Closed, typed configuration models and readable error messages for them.

Every model derives from :class:`Closed`: an unknown key is an error that names the key, the
closest known key and all allowed keys, never a silent default.
"""

from __future__ import annotations

import copy
import difflib
import os
import types
import typing
from collections.abc import Callable
from pathlib import Path
from types import UnionType
from typing import Annotated, Any, Literal, TypeVar, Union, get_args, get_origin

import annotated_types as at
import yaml
from pydantic import BaseModel, ConfigDict, ValidationError, model_validator
from pydantic.fields import FieldInfo

from boxpush2d.errors import ConfigError

M = TypeVar("M", bound=BaseModel)

# --- the one YAML reader ------------------------------------------------------------------------
# Every YAML the project reads (scenes, run configs, studies, curricula, --param values) goes through
# here: safe_load only, no key given twice, and bounded so that no file can hang or exhaust a reader
# ("billion laughs" aliases, recursive aliases, deep nesting, huge documents).
MAX_YAML_BYTES = 4 * 2**20
MAX_YAML_DEPTH = 64  # nested mappings and lists
MAX_YAML_NODES = 200_000  # values in the document once every alias is expanded


class YamlLimitError(yaml.YAMLError):
    pass


class _BoundedLoader(yaml.SafeLoader):
    """safe_load that refuses a key given twice, unhashable keys, and documents beyond the limits."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent, index):
        self._depth += 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                raise YamlLimitError(f"{_mark(self.peek_event().start_mark)}nested deeper than {MAX_YAML_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def get_single_node(self):
        node = super().get_single_node()
        if node is not None:
            _check_expanded_size(node)
        return node

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                hash(key)
            except TypeError:
                raise YamlLimitError(
                    f"{_mark(key_node.start_mark)}a key must be a plain value, not a list or mapping"
                ) from None
            if key in seen:
                raise YamlLimitError(f"{_mark(key_node.start_mark)}key '{key}' is given twice")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _mark(mark) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""


def _check_expanded_size(root) -> None:
    """Count the values of the document with aliases expanded (without expanding them), and find
    aliases that contain themselves."""
    sizes: dict[int, int] = {}
    active: set[int] = set()

    def size(node) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        if key in active:
            raise YamlLimitError(f"{_mark(node.start_mark)}an alias refers to itself (a recursive alias)")
        active.add(key)
        total = 1
        if isinstance(node, yaml.MappingNode):
            total += sum(size(k) + size(v) for k, v in node.value)
        elif isinstance(node, yaml.SequenceNode):
            total += sum(size(v) for v in node.value)
        active.discard(key)
        if total > MAX_YAML_NODES:
            raise YamlLimitError(
                f"{_mark(node.start_mark)}more than {MAX_YAML_NODES:,} values once its aliases are expanded "
                "(an alias bomb?)"
            )
        sizes[key] = total
        return total

    size(root)


def parse_yaml(text: str, source: str | None = None) -> Any:
    """Parse YAML text with the bounded safe loader; any problem is one ConfigError naming the line."""
    if len(text) > MAX_YAML_BYTES:
        raise ConfigError([f"larger than {MAX_YAML_BYTES // 2**20} MiB; not a config or scene file"], source)
    try:
        return yaml.load(text, Loader=_BoundedLoader)  # noqa: S506 (a SafeLoader subclass)
    except YamlLimitError as err:
        raise ConfigError([str(err)], source) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        problem = getattr(err, "problem", None) or str(err)
        raise ConfigError([f"{_mark(mark)}invalid YAML ({problem})"], source) from None
    except RecursionError:
        raise ConfigError([f"nested deeper than {MAX_YAML_DEPTH} levels"], source) from None


def read_yaml(path: str | os.PathLike) -> Any:
    """A YAML file through `parse_yaml`; a missing, unreadable or huge file names itself."""
    p = Path(path)
    try:
        with p.open("rb") as f:
            data = f.read(MAX_YAML_BYTES + 1)
        text = data.decode("utf-8")
    except FileNotFoundError:
        raise ConfigError(["file not found"], str(p)) from None
    except IsADirectoryError:
        raise ConfigError(["is a directory, not a YAML file"], str(p)) from None
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError([f"cannot read: {err}"], str(p)) from None
    return parse_yaml(text, str(p))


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
            # Pydantic reads `true` as 1.0 for a number; in a config that is always a mistake.
            flags = [k for k, v in data.items() if _bool_for_number(cls.model_fields[k].annotation, v)]
            if flags:
                raise ValueError("; ".join(f"{k}: must be a number, not true/false" for k in flags))
        return data


def _bool_for_number(tp: Any, value: Any) -> bool:
    """True where `value` holds a bool in a place the annotation `tp` wants an int or float."""
    # Nothing to find in a value that is no bool, list or tuple: answered before the annotation is read,
    # since scenes are validated at every reset and most of their values are plain numbers and strings.
    if not isinstance(value, bool | list | tuple):
        return False
    if get_origin(tp) is Annotated:
        tp = get_args(tp)[0]
    if tp is int or tp is float:
        return isinstance(value, bool)
    origin, args = get_origin(tp), get_args(tp)
    if origin in (Union, UnionType):
        if bool in args or any(a is Any for a in args):
            return False
        return any(_bool_for_number(a, value) for a in args if a is not type(None))
    if origin in (tuple, list) and isinstance(value, list | tuple) and args:
        if len(args) == 2 and args[1] is Ellipsis:
            return any(_bool_for_number(args[0], v) for v in value)
        if origin is list:
            return any(_bool_for_number(args[0], v) for v in value)
        return any(_bool_for_number(a, v) for a, v in zip(args, value, strict=False))
    return False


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
            # Pydantic inserts union-member tags such as 'rect' (or a discriminated union's `kind`
            # value, e.g. a goal's 'box_pose') into locations; they are not keys.
            if isinstance(node, dict) and item not in node and parts and (_is_tag(item) or node.get("kind") == item):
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

    def num(v: Any) -> str:
        return f"{v:.7g}" if isinstance(v, float) else str(v)  # 12.56637, not 12.566370614359172

    if lo and hi:
        if integer and lo[1] == ">=" and hi[1] == "<=":
            return f" {lo[0]}-{hi[0]}"
        return f" in {'[' if lo[1] == '>=' else '('}{num(lo[0])}, {num(hi[0])}{']' if hi[1] == '<=' else ')'}"
    return "".join(f" {op} {num(v)}" for v, op in (b for b in (lo, hi) if b))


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
        members = _union_models(tp)
        if members:
            tagged = [m for m in members if "kind" in m.model_fields and m.model_fields["kind"].default == item]
            if tagged:  # a discriminated union's tag: the member of that kind
                tp = tagged[0]
                continue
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


def _union_models(tp: Any) -> list[type[BaseModel]]:
    """The model classes of a union (through Annotated and nested unions); [] if `tp` is no union."""
    while get_origin(tp) is Annotated:
        tp = get_args(tp)[0]
    if get_origin(tp) not in (typing.Union, types.UnionType):
        return []
    out = []
    for a in get_args(tp):
        while get_origin(a) is Annotated:
            a = get_args(a)[0]
        if isinstance(a, type) and issubclass(a, BaseModel):
            out.append(a)
        else:
            out += _union_models(a)
    return out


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


# --- limits on what a user's number may allocate ------------------------------------------------
MAX_ARENA_SIDE = 1000.0  # [m] arena width and height; the occupancy grid and rays are sized from it
MAX_IMAGE_SIDE = 4096  # [px] width and height of any picture or video frame


# --- dotted overrides ---------------------------------------------------------------------------
# Where a config holds a free dict, a hook says which keys are valid under it: a model class, a list
# of names, or None (any key). Everywhere else the keys are the pydantic models' own fields.
KeyHook = Callable[[dict[str, Any]], "type[BaseModel] | list[str] | tuple[str, ...] | None"]


def _field_model(model: type[BaseModel], name: str) -> type[BaseModel] | None:
    """The model class a field holds (through Optional and unions), or None for plain values."""
    field = model.model_fields.get(name)
    if field is None:
        return None
    todo = [field.annotation]
    while todo:
        t = todo.pop()
        if isinstance(t, type) and issubclass(t, BaseModel):
            return t
        todo.extend(get_args(t))
    return None


def keys_at(
    root: type[BaseModel], path: list[str], raw: dict[str, Any], hooks: dict[tuple[str, ...], KeyHook] | None = None
) -> list[str] | None:
    """The valid keys at `path` inside a config of model `root`, or None where any key is allowed."""
    hooks = hooks or {}
    node: Any = root
    for i in range(len(path) + 1):
        prefix = tuple(path[:i])
        if prefix in hooks:
            node = hooks[prefix](raw)
        elif i > 0:
            node = _field_model(node, path[i - 1]) if isinstance(node, type) else None
        if node is None:
            return None
    if isinstance(node, type) and issubclass(node, BaseModel):
        return list(node.model_fields)
    return list(node)


def set_dotted(
    raw: dict[str, Any],
    dotted: str,
    value: Any,
    root: type[BaseModel],
    hooks: dict[tuple[str, ...], KeyHook] | None = None,
    where: str = "override",
) -> None:
    """Set `a.b.c = value` inside the plain-data config `raw` (a dict for model `root`), checking
    every part against the keys valid there; intermediate dicts are created as needed."""
    parts = str(dotted).split(".")
    if not all(parts):
        raise ConfigError([f"{where}: '{dotted}': an empty part in a dotted key"])
    node = raw
    for i, part in enumerate(parts):
        known = keys_at(root, parts[:i], raw, hooks)
        if known is not None and part not in known:
            prefix = ".".join(parts[:i]) or "(top level)"
            raise ConfigError(
                [
                    f"{where}: '{dotted}': no key '{part}' under {prefix}{suggest(part, known)}; "
                    f"valid: {', '.join(sorted(known))}"
                ]  # fmt: skip
            )
        if i == len(parts) - 1:
            node[part] = copy.deepcopy(value)
        else:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]


def flatten(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """{'a': {'b': 1}} -> {'a.b': 1}: leaves under their dotted keys (lists are leaves)."""
    out: dict[str, Any] = {}
    for k, v in data.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out
