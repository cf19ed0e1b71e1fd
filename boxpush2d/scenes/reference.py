"""The scene schema as a Markdown reference: every key of every scene object with the form it takes, its
default and its description (the field docstrings in `spec.py`). The README's schema section is this
text, written by `python docs/scene_reference.py`; a test keeps the two equal."""

from __future__ import annotations

import json

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from boxpush2d.config import form_of
from boxpush2d.scenes.goals import GOAL_CLASSES, BoxPoseGoal
from boxpush2d.scenes.spec import Agent, Arena, Box, Floor, Obstacle, SceneSpec, Target, Tolerance, Zone

MODELS: tuple[type[BaseModel], ...] = (SceneSpec, Arena, Floor, Zone, Agent, Box, Obstacle, *GOAL_CLASSES, Tolerance,
                                       Target)  # fmt: skip
KEYS = {SceneSpec: "the file", Arena: "arena", Floor: "floor", Zone: "floor.zones[]", Agent: "agents[]",
        Box: "boxes[]", Obstacle: "obstacles[]", Tolerance: "goal.tolerance", Target: "goal.target",
        **{c: f"goal with kind: {c.model_fields['kind'].default}" for c in GOAL_CLASSES}}  # fmt: skip
KEYS[BoxPoseGoal] += "; also goals[]"
START, END = "<!-- scene-reference:start -->", "<!-- scene-reference:end -->"


def _default(info, name: str) -> str:
    if info.is_required() or name == "kind":  # a goal's kind has a default for code only
        return "required"
        return "required"
    value = info.default if info.default is not PydanticUndefined else info.default_factory()
    if isinstance(value, BaseModel):
        return "see below" if value.model_dump() else "{}"
    if value is None:
        return "none"
    return f"`{json.dumps(value if not isinstance(value, tuple) else list(value))}`"


def reference() -> str:
    """Markdown tables, one per scene object."""
    out = []
    for model in MODELS:
        doc = (model.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
        out.append(f"**{model.__name__}** ({KEYS[model]}){': ' + doc if doc and model is not SceneSpec else ''}\n")
        out.append("| key | form | default | meaning |")
        out.append("|---|---|---|---|")
        for name, info in model.model_fields.items():
            desc = (info.description or "").replace("|", "\\|").replace("\n", " ")
            out.append(f"| `{name}` | {form_of(info)} | {_default(info, name)} | {desc} |")
        out.append("")
    return "\n".join(out).rstrip() + "\n"


def replace_section(text: str) -> str:
    """`text` with the part between START and END replaced by `reference()`."""
    head, start, rest = text.partition(START)
    _, end, tail = rest.partition(END)
    if not start or not end:
        raise ValueError(f"the markers {START} and {END} are missing")
    return f"{head}{START}\n{reference()}{END}{tail}"
