"""A pure-numpy reference of the observation an exported policy expects, for porting to an engine.

An engine that runs `policy.onnx` builds, every decision, the vector the env builds. This module does
it from plain values an engine has (poses, velocities, what each ray hit), with the env's own
arithmetic (`boxpush2d.envs.observations`: the frame change and the velocity bound) and the layout
read from the ONNX metadata (`read_metadata(path)`: parts in order, ray layouts). A test holds it equal
to the env's observations. Port it line by line; it has no other dependency.

State (all in the world frame, SI units, angles counter-clockwise from +x):

    agent            (x, y, theta) of the agent
    agent_velocity   (vx, vy, omega)
    max_speed, max_angular_speed   the agent's limits [m/s], [rad/s]
    box              (x, y, theta) of the task's box;  box_size (w, h) [m]
    boxes            [(x, y, theta), ...] every box, in scene order (part boxes_in_agent)
    goal             (gx, gy) the goal point
    orientation_error  phi [rad], wrapped to (-pi, pi]: goal angle minus box angle (0 if ignored)
    arena            (width, height) [m]
    rays             {"agent": [(tag or None, fraction), ...], "box": [...]}: per ray of the layout,
                     the tag of the first shape hit (None on a miss) and the hit fraction of the length
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np

from boxpush2d.envs.observations import VELOCITY_BOUND, to_frame  # the env's own bound and frame change


def ray_frame(layout: dict[str, Any], hits: list[tuple[str | None, float]]) -> np.ndarray:
    """One frame of ray encodings, (rays, tags + 2), from what each ray hit."""
    tags = layout["tags"]
    out = np.zeros((len(layout["angles"]), len(tags) + 2))
    for i, (tag, fraction) in enumerate(hits):
        if tag is None:
            out[i, -2], out[i, -1] = 1.0, 1.0  # a miss: the miss flag, and the full length
            continue
        if tag in tags:
            out[i, tags.index(tag)] = 1.0
        out[i, -1] = fraction
    return out


class RayStack:
    """The stacked ray part: `stack` frames, oldest first; right after a reset the first frame repeats."""

    def __init__(self, layout: dict[str, Any]):
        self.layout = layout
        self.frames: deque[np.ndarray] = deque(maxlen=layout["stack"])

    def reset(self) -> None:
        self.frames.clear()

    def push(self, hits: list[tuple[str | None, float]]) -> np.ndarray:
        frame = ray_frame(self.layout, hits).ravel()
        while len(self.frames) < self.layout["stack"] - 1:
            self.frames.append(frame)
        self.frames.append(frame)
        return np.concatenate(self.frames)


def _agent_frame(s: dict[str, Any], x: float, y: float) -> tuple[float, float]:
    ax, ay, aa = s["agent"]
    return to_frame(x - ax, y - ay, aa)


def part(name: str, s: dict[str, Any], stacks: dict[str, RayStack]) -> np.ndarray:
    """The values of one observation part (before the final clip)."""
    diagonal = math.hypot(*s["arena"])
    if name == "goal_in_box":
        bx, by, ba = s["box"]
        return np.array(to_frame(s["goal"][0] - bx, s["goal"][1] - by, ba)) / diagonal
    if name == "orientation":
        return np.array([math.sin(s["orientation_error"]), math.cos(s["orientation_error"])])
    if name == "box_in_agent":
        dx, dy = _agent_frame(s, *s["box"][:2])
        rel = s["box"][2] - s["agent"][2]
        return np.array([dx / diagonal, dy / diagonal, math.sin(rel), math.cos(rel)])
    if name == "boxes_in_agent":
        return np.array([v / diagonal for b in s["boxes"] for v in _agent_frame(s, *b[:2])])
    if name == "goal_in_agent":
        return np.array(_agent_frame(s, *s["goal"])) / diagonal
    if name == "agent_velocity":
        vx, vy, w = s["agent_velocity"]
        fwd, left = to_frame(vx, vy, s["agent"][2])
        v = np.array([fwd / s["max_speed"], left / s["max_speed"], w / s["max_angular_speed"]])
        return np.clip(v, -VELOCITY_BOUND, VELOCITY_BOUND)
    if name == "box_position":
        return np.array([s["box"][0] / s["arena"][0], s["box"][1] / s["arena"][1]])
    if name == "box_size":
        return np.asarray(s["box_size"], dtype=float) / diagonal
    if name in ("agent_rays", "box_rays"):
        key = name.split("_")[0]
        return stacks[key].push(s["rays"][key])
    raise ValueError(f"unknown observation part '{name}'")


def stacks_for(meta: dict[str, Any]) -> dict[str, RayStack]:
    """One RayStack per ray part of the layout; reset them when an episode starts."""
    return {p["name"].split("_")[0]: RayStack(p["rays"]) for p in meta["observation"]["parts"] if "rays" in p}


def assemble(meta: dict[str, Any], state: dict[str, Any], stacks: dict[str, RayStack]) -> np.ndarray:
    """The (N,) float32 observation: every part in the layout's order, each clipped to its bounds."""
    parts = meta["observation"]["parts"]
    values = [np.clip(part(p["name"], state, stacks), p["low"], p["high"]) for p in parts]
    return np.concatenate(values).astype(np.float32)
