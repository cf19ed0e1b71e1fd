"""The cooperative push scene: boxes that need one, two or three agents, as in ML-Agents' PushBlockCollab.

A box that needs k agents weighs m = (k - 1/2)·F / (μ g) on a floor of friction μ, F the agents'
max_force: its floor friction μ m g = (k - 1/2) F is above what k - 1 agents can push and below k agents'.
Every box counts once its centre lies in the goal strip along the arena's right wall.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field, model_validator

from boxpush2d.config import Closed
from boxpush2d.physics.world import G
from boxpush2d.scenes.spec import SceneSpec


class CollabParams(Closed):
    n_agents: Annotated[int, Field(ge=1, le=6)] = 2
    needs: tuple[Annotated[int, Field(ge=1, le=3)], ...] = (2,)  # agents each box needs to slide
    width: Annotated[float, Field(ge=8, le=40)] = 14.0  # [m]
    height: Annotated[float, Field(ge=6, le=40)] = 10.0  # [m]
    friction: Annotated[float, Field(gt=0, le=2)] = 0.5  # floor μ
    max_force: Annotated[float, Field(gt=0)] = 400.0  # [N] every agent's drive limit
    goal_width: Annotated[float, Field(gt=0)] = 2.5  # [m] the goal strip along the right wall

    @model_validator(mode="after")
    def _enough_agents(self) -> CollabParams:
        if max(self.needs, default=1) > self.n_agents:
            raise ValueError(f"needs: a box needs {max(self.needs)} agents but n_agents is {self.n_agents}")
        if not self.needs:
            raise ValueError("needs: give at least one box (the agents each box needs, 1-3)")
        return self


def box_mass(need: int, max_force: float, friction: float) -> float:
    """[kg] mass whose floor friction is (need - 1/2) agents' max_force."""
    return (need - 0.5) * max_force / (friction * G)


def box_side(need: int) -> float:
    """[m] side of the square box: wide enough for `need` agents (radius 0.5 m) abreast."""
    return max(1.0, 1.1 * need)


def collab_scene(rng: np.random.Generator, params: CollabParams) -> SceneSpec:
    p = params
    lane = p.height / p.n_agents
    agents = [
        {"name": f"agent_{i}", "position": [float(rng.uniform(1.0, 2.5)), float((i + 0.5) * lane)],
         "angle": float(rng.uniform(-0.5, 0.5)), "max_force": p.max_force}
        for i in range(p.n_agents)
    ]  # fmt: skip
    gap = p.height / len(p.needs)
    boxes = []
    for j, need in enumerate(p.needs):
        side = box_side(need)
        y = (j + 0.5) * gap + rng.uniform(-0.25, 0.25) * max(gap - side, 0.0)
        x = rng.uniform(0.4, 0.6) * p.width
        boxes.append({"name": f"box_{j}", "position": [float(x), float(y)], "size": [side, side],
                      "mass": box_mass(need, p.max_force, p.friction)})  # fmt: skip
    x0 = p.width - p.goal_width
    region = [[x0, 0.0], [p.width, 0.0], [p.width, p.height], [x0, p.height]]
    return SceneSpec.model_validate({
        "name": "push_collab",
        "arena": {"width": p.width, "height": p.height},
        "floor": {"friction": p.friction},
        "agents": agents,
        "boxes": boxes,
        "goal": {"kind": "box_in_region", "polygon": region},
        "meta": {"family": "push_collab", "params": p.model_dump(mode="json")},
    })  # fmt: skip
