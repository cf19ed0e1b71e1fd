"""Animation styles: named pairs of trained policies (push, navigate) from reward-weight variants.

The box study found that an animator chooses a style by the reward weights: "careful" doubles the
collision weight, "hasty" doubles the finish-time weight, "default" keeps the presets; "generalist"
(what `animate` uses by default) was trained on the randomised `furnished_room` family. Each style's
policies are run directories (model.zip + config.yaml, as `boxpush2d train` writes them) under
experiments/animation/policies/, trained by the commands in experiments/animation/README.md.
"scripted" uses the built-in scripted stand-ins (boxpush2d.animate.scripted) and needs no files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from boxpush2d.config import unknown_name_message
from boxpush2d.errors import BoxPushError
from boxpush2d.files import RunDir

POLICY_DIR = Path(__file__).resolve().parents[2] / "experiments" / "animation" / "policies"
SCRIPTED = "scripted"
GENERALIST = "generalist"
DEFAULT_STYLE = GENERALIST  # what `animate` uses without --style, --push and --navigate


@dataclass(frozen=True)
class Style:
    name: str
    doc: str
    push: Path | None  # None: the scripted stand-in
    navigate: Path | None

    def missing(self) -> list[Path]:
        return [p for p in (self.push, self.navigate) if p is not None and not RunDir(p).model.exists()]


STYLES: dict[str, Style] = {
    s.name: s
    for s in (
        Style(
            "default",
            "trained with the box_manipulation / navigation presets",
            POLICY_DIR / "default_push",
            POLICY_DIR / "default_navigate",
        ),  # fmt: skip
        Style("careful", "collision weight doubled", POLICY_DIR / "careful_push", POLICY_DIR / "careful_navigate"),
        Style("hasty", "finish-time weight doubled", POLICY_DIR / "hasty_push", POLICY_DIR / "hasty_navigate"),
        Style(
            GENERALIST,
            "trained on the furnished_room family (any room, agent and box); the default",
            POLICY_DIR / "generalist_push",
            POLICY_DIR / "generalist_navigate",
        ),  # fmt: skip
        Style(
            "generalist-navigate",
            "the generalist navigation policy with the scripted pusher",
            None,
            POLICY_DIR / "generalist_navigate",
        ),  # fmt: skip
        Style(SCRIPTED, "scripted stand-ins (no trained policy)", None, None),
    )
}


def get_style(name: str) -> Style:
    """The style called `name`; an unknown name is an error that lists the known ones."""
    if name not in STYLES:
        raise BoxPushError("--style: " + unknown_name_message("style", name, list(STYLES)))
    found = STYLES[name]
    missing = found.missing()
    if missing:
        raise BoxPushError(
            f"--style {name}: no trained policy at {', '.join(str(p) for p in missing)}; train it with the commands "
            "in experiments/animation/README.md, or use --style scripted"
        )
    return found


def default_style() -> tuple[str, str | None]:
    """The style `animate` uses without --style, --push and --navigate, and a note when it falls back:
    the generalist policies once they are trained, else the scripted stand-ins."""
    missing = STYLES[DEFAULT_STYLE].missing()
    if not missing:
        return DEFAULT_STYLE, None
    return SCRIPTED, (
        f"note: the {DEFAULT_STYLE} policies are not trained yet (no {missing[0]}; see "
        "experiments/animation/README.md); using the scripted stand-ins"
    )
