"""Observation parts, chosen by name; an env concatenates the parts its task lists.

Every part is normalised to finite bounds: distances by the arena's diagonal, velocities by the
agent's limits, rays by the ML-Agents encoding (already in [0, 1]).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from boxpush2d.config import unknown_name_message
from boxpush2d.errors import ConfigError

VELOCITY_BOUND = 2.0  # velocities are divided by the agent's limits and clipped to this


@dataclass(frozen=True)
class Part:
    name: str
    size: Callable[[object], int]  # env -> number of floats
    low: float
    high: float
    read: Callable[[object], np.ndarray]  # env -> values
    doc: str


def to_frame(dx: float, dy: float, angle: float) -> tuple[float, float]:
    c, s = math.cos(angle), math.sin(angle)
    return (c * dx + s * dy, -s * dx + c * dy)


def goal_in_box(env) -> np.ndarray:
    bx, by, ba = env.world.pose(env.box_name)
    gx, gy = env.goal_point()
    return np.array(to_frame(gx - bx, gy - by, ba)) / env.diagonal


def orientation(env) -> np.ndarray:
    phi = env.orientation_error()
    return np.array([math.sin(phi), math.cos(phi)])


def box_in_agent(env) -> np.ndarray:
    ax, ay, aa = env.world.pose(env.agent_name)
    bx, by, ba = env.world.pose(env.box_name)
    dx, dy = to_frame(bx - ax, by - ay, aa)
    return np.array([dx / env.diagonal, dy / env.diagonal, math.sin(ba - aa), math.cos(ba - aa)])


def boxes_in_agent(env) -> np.ndarray:
    ax, ay, aa = env.world.pose(env.agent_name)
    out = []
    for b in env.scene.boxes:
        bx, by, _ = env.world.pose(b.name)
        out += [v / env.diagonal for v in to_frame(bx - ax, by - ay, aa)]
    return np.array(out)


def goal_in_agent(env) -> np.ndarray:
    ax, ay, aa = env.world.pose(env.agent_name)
    gx, gy = env.goal_point()
    return np.array(to_frame(gx - ax, gy - ay, aa)) / env.diagonal


def agent_velocity(env) -> np.ndarray:
    vx, vy, w = env.world.velocity(env.agent_name)
    _, _, aa = env.world.pose(env.agent_name)
    agent = env.scene.agent(env.agent_name)
    fwd, left = to_frame(vx, vy, aa)
    v = np.array([fwd / agent.max_speed, left / agent.max_speed, w / agent.max_angular_speed])
    return np.clip(v, -VELOCITY_BOUND, VELOCITY_BOUND)


def box_position(env) -> np.ndarray:
    x, y, _ = env.world.pose(env.box_name)
    return np.array([x / env.scene.arena.width, y / env.scene.arena.height])


def box_size(env) -> np.ndarray:
    w, h = env.scene.box(env.box_name).size
    return np.array([w, h]) / env.diagonal


def agent_rays(env) -> np.ndarray:
    return env.sensors["agent"].observe()


def box_rays(env) -> np.ndarray:
    return env.sensors["box"].observe()


def _sensor_size(key: str) -> Callable[[object], int]:
    return lambda env: env.sensors[key].config.size if key in env.sensors else 0


PARTS: dict[str, Part] = {
    p.name: p
    for p in (
        Part(
            "goal_in_box",
            lambda e: 2,
            -1.0,
            1.0,
            goal_in_box,
            "s_p: goal relative to the box, box frame",
        ),
        Part("orientation", lambda e: 2, -1.0, 1.0, orientation, "s_h: (sin, cos) of phi(j, g)"),
        Part(
            "box_in_agent",
            lambda e: 4,
            -1.0,
            1.0,
            box_in_agent,
            "s_i: box relative to the agent, agent frame, and its relative heading",
        ),
        Part(
            "boxes_in_agent",
            lambda e: 2 * len(e.scene.boxes),
            -1.0,
            1.0,
            boxes_in_agent,
            "every box relative to the agent, agent frame",
        ),
        Part(
            "goal_in_agent",
            lambda e: 2,
            -1.0,
            1.0,
            goal_in_agent,
            "goal point relative to the agent, agent frame",
        ),
        Part(
            "agent_velocity",
            lambda e: 3,
            -VELOCITY_BOUND,
            VELOCITY_BOUND,
            agent_velocity,
            "agent velocity in its frame / limits",
        ),
        Part("box_position", lambda e: 2, 0.0, 1.0, box_position, "box centre / arena size"),
        Part(
            "box_size",
            lambda e: 2,
            0.0,
            1.0,
            box_size,
            "box size / arena diagonal (conditions DB, DC)",
        ),
        Part("agent_rays", _sensor_size("agent"), 0.0, 1.0, agent_rays, "agent ray encodings"),
        Part("box_rays", _sensor_size("box"), 0.0, 1.0, box_rays, "box ray encodings"),
    )
}


def check_parts(names) -> list[str]:
    return ["observation: " + unknown_name_message("observation part", n, list(PARTS)) for n in names if n not in PARTS]


def require_parts(names) -> None:
    problems = check_parts(names)
    if problems:
        raise ConfigError(problems)
