"""`boxpush2d animate`: animate a scene with a push and a navigation policy and write its outputs.

Outputs in OUT: `trajectories.npz` (one Episode; `boxpush2d video OUT` and `boxpush2d view OUT`
read it), `animation.mp4` (the clean look by default; the debug look adds rays, HUD, the planned paths
and waypoints), `animation.glb` (glTF 2.0: the scene's meshes and the animation, for Blender, Unity,
Godot or three.js; see boxpush2d.export.gltf), `viewer.html` (offline viser player) and
`summary.json`; a one-line summary is printed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from boxpush2d.animate.controller import AnimationResult, Animator, ControllerConfig, RolePolicy
from boxpush2d.animate.scripted import ScriptedNavigator, ScriptedPusher
from boxpush2d.animate.settle import DEFAULT_TOLERANCE, SettleConfig
from boxpush2d.animate.styles import SCRIPTED, default_style, get_style
from boxpush2d.episodes import TRAJECTORY_FILE
from boxpush2d.errors import BoxPushError
from boxpush2d.scenes.spec import SceneSpec, Tolerance

VIDEO_FILE = "animation.mp4"
HTML_FILE = "viewer.html"
SUMMARY_FILE = "summary.json"
PATH_COLOR = (170, 60, 200)
WAYPOINT_COLOR = (200, 40, 160)


def scripted_role(kind: str) -> RolePolicy:
    if kind == "push":
        return RolePolicy(ScriptedPusher(), "boxpush2d/Push-v0", {}, "scripted")
    return RolePolicy(ScriptedNavigator(), "boxpush2d/Navigate-v0", {}, "scripted")


def trained_role(kind: str, path: Path) -> RolePolicy:
    """A role from a run directory or model file of `boxpush2d train` (its config.yaml names the env)."""
    from boxpush2d.training.evaluate import load_policy

    path = Path(path)
    default_env = "boxpush2d/Push-v0" if kind == "push" else "boxpush2d/Navigate-v0"
    env_id, kwargs, policy = load_policy(path, default_env if path.is_file() else None, None)
    return RolePolicy(policy, env_id, kwargs, str(path))


def resolve_roles(
    push: Path | None, navigate: Path | None, style_name: str | None, echo: Callable[[str], Any] = print
) -> tuple[RolePolicy, RolePolicy]:
    """--push / --navigate win over --style; without any, the default style (the generalist
    policies, or the scripted stand-ins with a printed note while those are not trained)."""
    if style_name is None:
        style_name, note = default_style()
        if note is not None and (push is None or navigate is None):
            echo(note)
    chosen = get_style(style_name)
    roles = []
    for kind, given, from_style in (("push", push, chosen.push), ("navigate", navigate, chosen.navigate)):
        path = given if given is not None else from_style
        roles.append(scripted_role(kind) if path is None else trained_role(kind, path))
    return roles[0], roles[1]


def parse_switch(value: str | bool, option: str) -> bool:
    if isinstance(value, bool):
        return value
    text = str(value).strip().lower()
    if text in ("on", "true", "yes", "1"):
        return True
    if text in ("off", "false", "no", "0"):
        return False
    raise BoxPushError(f"{option} '{value}': expected on or off")


def parse_settle_tolerance(text: str | None) -> Tolerance | None:
    """`--settle-tolerance POSITION[,ANGLE]` [m, rad]: the animation tolerance (None: the scene's or the
    default). One number sets the position only (the angle keeps the default)."""
    if text is None:
        return None
    form = "expected POSITION[,ANGLE], positive numbers in metres and radians, e.g. 0.05,0.05"
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise BoxPushError(f"--settle-tolerance '{text}': {form}") from None
    if not 1 <= len(values) <= 2 or not all(math.isfinite(v) and v > 0 for v in values):
        raise BoxPushError(f"--settle-tolerance '{text}': {form}")
    angle = values[1] if len(values) == 2 else DEFAULT_TOLERANCE.angle
    return Tolerance(position=values[0], angle=angle)


def parse_rest(text: str | None, spec: SceneSpec) -> dict[str, Any]:
    """`--rest contact|step_back|X,Y`: where the agent rests after settling a box (X,Y [m] a point in
    the arena)."""
    if text is None:
        return {}
    value = str(text).strip()
    if value in ("contact", "step_back"):
        return {"rest": value}
    form = "expected contact, step_back or a point X,Y [m] in the arena"
    try:
        x, y = (float(v) for v in value.split(","))
    except ValueError:
        raise BoxPushError(f"--rest '{text}': {form}") from None
    r = spec.agent().radius
    w, h = spec.arena.width, spec.arena.height
    if not (r <= x <= w - r and r <= y <= h - r):
        raise BoxPushError(
            f"--rest '{text}': the point must lie in the arena of scene '{spec.name}', x in [{r:g}, {w - r:g}]"
            f" and y in [{r:g}, {h - r:g}] m (the agent's radius from the walls)"
        )
    return {"rest": "point", "rest_point": (x, y)}


def parse_order(text: str | None) -> list[str] | None:
    if text is None or not text.strip():
        return None
    return [n.strip() for n in text.split(",") if n.strip()]


def load_scene(scene: str | Path | SceneSpec, seed: int) -> SceneSpec:
    from boxpush2d.scenes import resolve

    return resolve(scene if isinstance(scene, SceneSpec) else str(scene), seed)


def overlay(result: AnimationResult, view) -> Callable[[np.ndarray], np.ndarray]:
    """Draws the planned box paths and the waypoints onto a frame of `view` (the debug look's extra)."""

    def draw(frame: np.ndarray) -> np.ndarray:
        img = frame.copy()
        for plan in result.plans:
            cv2.polylines(img, [view.px(plan.path)], False, PATH_COLOR, 1, cv2.LINE_AA, shift=4)
            for p in plan.waypoints:
                cv2.circle(img, view.pt(p), max(3, round(0.12 * view.scale)), WAYPOINT_COLOR, -1, cv2.LINE_AA)
        return img

    return draw


def write_outputs(result: AnimationResult, out: Path, video: bool = True, html: bool = True,
                  size: tuple[int, int] = (640, 640), fps: float | None = None, speed: float = 1.0,
                  look="clean") -> dict[str, Path]:  # fmt: skip
    """The trajectory, the MP4 (in `look`, at real speed: `fps` resamples, `speed` changes it), the viewer
    page and the summary."""
    from boxpush2d.episodes import save_trajectory
    from boxpush2d.files import write_text_atomic

    out = Path(out)
    files = {"trajectory": save_trajectory(out / TRAJECTORY_FILE, [result.episode], meta={"animate": result.to_dict()})}
    if video:
        from boxpush2d.render.frames import FrameRenderer, get_look
        from boxpush2d.render.video import episode_frames, playback_rate, write_video

        look = get_look(look)
        frames = episode_frames(result.episode, size, title=result.scene.name, look=look, fps=fps, speed=speed)
        if look.name == "debug":
            draw = overlay(result, FrameRenderer(result.scene, size, look).view)
            frames = (draw(f) for f in frames)
        write_video(frames, out / VIDEO_FILE, fps=playback_rate(result.episode, fps, speed))
        files["video"] = out / VIDEO_FILE
    from boxpush2d.export.gltf import GLTF_FILE, export_gltf

    files["gltf"] = export_gltf({0: result.episode}, out / GLTF_FILE, source=str(out / TRAJECTORY_FILE))
    if html:
        from boxpush2d.render.viewer import export_html

        files["html"] = export_html(files["trajectory"], out / HTML_FILE)
    files["summary"] = write_text_atomic(out / SUMMARY_FILE, json.dumps(result.to_dict(), indent=2) + "\n")
    return files


def animate_main(
    scene: str | Path | SceneSpec,
    push: Path | None = None,
    navigate: Path | None = None,
    style: str | None = None,
    waypoints: str | bool = "on",
    order: str | None = None,
    out: Path = Path("out/animate"),
    seed: int = 0,
    video: bool = True,
    html: bool = True,
    echo: Callable[[str], Any] = print,
    look="clean",
    fps: float | None = None,
    speed: float = 1.0,
    size: tuple[int, int] = (640, 640),
    settle: str | bool = "on",
    settle_tolerance: str | None = None,
    rest: str | None = None,
) -> AnimationResult:
    """`boxpush2d animate SCENE`: plan, run the controller, write trajectory, MP4, glTF, HTML and summary.

    SCENE is a catalog name, a YAML file or a family name (generated with `seed`). Errors a user can
    make (unknown scene or style, a box with no path, a policy of the wrong task) raise BoxPushError.
    """
    from boxpush2d.render.frames import get_look
    from boxpush2d.render.video import check_rate

    look = get_look(look)  # bad options fail before the animation runs
    check_rate(fps), check_rate(speed, "--speed", "times real speed")
    settling = parse_switch(settle, "--settle")
    tolerance = parse_settle_tolerance(settle_tolerance)
    spec = load_scene(scene, seed)
    settle_config = SettleConfig(enabled=settling, tolerance=tolerance, **parse_rest(rest, spec))
    push_role, nav_role = resolve_roles(push, navigate, style, echo)
    if SCRIPTED in (push_role.label, nav_role.label):
        echo(
            f"policies: push {push_role.label}, navigate {nav_role.label}"
            + (" (built-in scripted stand-ins, not trained policies)" if push_role.label == nav_role.label else "")
        )
    else:
        echo(f"policies: push {push_role.label}, navigate {nav_role.label}")
    config = ControllerConfig(waypoints=parse_switch(waypoints, "--waypoints"), settle=settle_config)
    result = Animator(spec, push_role, nav_role, config, parse_order(order), seed).run()
    files = write_outputs(result, Path(out), video=video, html=html, size=size, fps=fps, speed=speed, look=look)
    echo(result.summary())
    echo("wrote " + ", ".join(str(p) for p in files.values()))
    return result
