"""Randomisations around one authored scene (what `boxpush2d fit` trains and evaluates on).

Each draw moves the boxes that have a goal by up to `box_shift` [m] along x and y and turns them by
up to `box_turn` [rad], and places the goal's agent again: within `agent_shift` [m] of its authored
spawn, or, with `agent_spawn_radius`, round the first box as the generated families place it
(:meth:`SceneBuilder.spawn_point`: that distance from the box, within `agent_spawn_arc` of the side
away from its goal). Goals, obstacles, floor and the other boxes stay as authored. Places are checked
with the builder's free-space tests (cheap enough for every reset), not with the full validator; a
draw that finds no free place after `tries` keeps the authored scene.
"""

from __future__ import annotations

import math
from typing import Annotated

import numpy as np
from pydantic import Field

from boxpush2d.config import Closed
from boxpush2d.scenes.builder import SceneBuilder
from boxpush2d.scenes.geometry import box_polygon, inside_arena
from boxpush2d.scenes.spec import SceneSpec

PosFloat = Annotated[float, Field(gt=0)]
BOX_GAP = 0.05  # [m] a moved box keeps from obstacles and other boxes
AGENT_GAP = 0.1  # [m] the agent keeps from everything (as the families place it)


class Jitter(Closed):
    """Half-ranges drawn uniformly per episode."""

    box_shift: Annotated[float, Field(ge=0)] = 0.3  # [m] along x and along y
    box_turn: Annotated[float, Field(ge=0, le=math.pi)] = 0.5  # [rad]
    agent_shift: Annotated[float, Field(ge=0)] = 1.0  # [m] round the authored spawn (without agent_spawn_radius)
    agent_spawn_radius: tuple[PosFloat, PosFloat] | None = None  # [m] from the first box, as the families
    agent_spawn_arc: Annotated[float, Field(gt=0, le=math.pi)] = math.pi  # [rad] half-angle, away from the goal
    tries: Annotated[int, Field(ge=1, le=10_000)] = 100


def goal_boxes(spec: SceneSpec) -> list[str]:
    """The boxes that have a box_pose goal, in the scene's order of goals."""
    return list(dict.fromkeys(g.box if g.box is not None else spec.box(None).name for g in spec.box_goals()))


def jitter_scene(spec: SceneSpec, rng: np.random.Generator, j: Jitter) -> SceneSpec:
    """One randomisation of `spec` (see the module); `spec` itself when no free one is found."""
    moved_names = goal_boxes(spec)
    if not moved_names:
        return spec
    goals = {g.box if g.box is not None else spec.box(None).name: g for g in spec.box_goals()}
    agent = spec.agent(spec.goal.agent_name(spec) if spec.goal is not None else None)
    for _ in range(j.tries):
        b = SceneBuilder.around(spec, keep_boxes=[x.name for x in spec.boxes if x.name not in moved_names])
        b.agents = [a for a in spec.agents if a.name != agent.name]  # the others stay where they are authored
        ok = True
        for name in moved_names:
            box = spec.box(name)
            at = (float(box.position[0] + rng.uniform(-j.box_shift, j.box_shift)),
                  float(box.position[1] + rng.uniform(-j.box_shift, j.box_shift)))  # fmt: skip
            turn = float(rng.uniform(-j.box_turn, j.box_turn))
            moved = box.model_copy(update={"position": at, "angle": float(box.angle + turn)})
            if not inside_arena(box_polygon(moved), spec) or not b.rect_free(at, moved.size, moved.angle, gap=BOX_GAP):
                ok = False
                break
            b.boxes.append(moved)
        if not ok:
            continue
        spot = _agent_spot(b, rng, j, agent, b.boxes[-len(moved_names)], goals[moved_names[0]].position)
        if spot is None:
            continue
        placed = agent.model_copy(update={"position": spot, "angle": float(rng.uniform(-math.pi, math.pi))})
        agents = tuple(placed if a.name == agent.name else a for a in spec.agents)
        order = {x.name: x for x in b.boxes}
        return spec.replace(boxes=tuple(order[x.name] for x in spec.boxes), agents=agents)
    return spec


def _agent_spot(b: SceneBuilder, rng, j: Jitter, agent, box, goal_at) -> tuple[float, float] | None:
    r = agent.radius
    if j.agent_spawn_radius is not None:
        return b.spawn_point(rng, box.position, goal_at, r, j.agent_spawn_radius, j.agent_spawn_arc, tries=1)
    w, h = b.arena.width, b.arena.height
    d, a = j.agent_shift * math.sqrt(float(rng.uniform())), float(rng.uniform(-math.pi, math.pi))
    spot = (agent.position[0] + d * math.cos(a), agent.position[1] + d * math.sin(a))
    if r <= spot[0] <= w - r and r <= spot[1] <= h - r and b.circle_free(spot, r, AGENT_GAP):
        return spot
    return None
