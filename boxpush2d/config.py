"""Closed, typed configuration models and readable error messages for them.

Every model derives from :class:`Closed`: an unknown key is an error that names the key, the
closest known key and all allowed keys, never a silent default.
"""

from __future__ import annotations

import difflib
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError, model_validator

from boxpush2d.errors import ConfigError

M = TypeVar("M", bound=BaseModel)


def suggest(name: str, known: list[str] | tuple[str, ...]) -> str:
    """' (did you mean 'x'?)' when a close known name exists, else ''."""
    close = difflib.get_close_matches(str(name), list(known), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def unknown_name_message(kind: str, name: str, known: list[str] | tuple[str, ...]) -> str:
    return f"unknown {kind} '{name}'{suggest(name, known)}; allowed: {', '.join(sorted(known))}"


class Closed(BaseModel):
    """Base of every config and scene model: frozen, finite numbers only, unknown keys rejected."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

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


def format_validation_error(err: ValidationError, raw: Any) -> list[str]:
    """One line per problem: `<location>: <message>` with pydantic's boilerplate trimmed."""
    errors = err.errors()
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
        where = _loc_text(tuple(e["loc"]), raw)
        lines.append(f"{where}: {msg}" if where else msg)
    return lines


def parse_model(model: type[M], raw: Any, source: str | None = None) -> M:
    """Validate `raw` into `model`, raising ConfigError with one readable line per problem."""
    try:
        return model.model_validate(raw)
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, raw), source) from None
