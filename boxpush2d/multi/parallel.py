"""Several agents in one world, behind PettingZoo's ParallelEnv API.

Description:
    Every agent of the scene has its own force-limited drive, its own ray sensor and its own
    observation; the other agents are the detectable tag `agent` in everyone's rays. The agents
    are the rows of one batch: the action mode turns all their actions into drive commands at
    once, the compiled ray kernel (`RayBatch`) casts every agent's rays in one call, and the reward
    terms (boxpush2d.rewards) are evaluated once over a StepContext whose N rows are the agents.
    It is the batched core of the multi-agent push (boxpush2d.multi.core) with one world: the same
    implementation steps every agent of every world when the agents are SB3 slots
    (boxpush2d.multi.vec).
Observation (per agent, float32):
    the agent's rays (ML-Agents encoding over `sensor.detectable_tags`), its velocity in its own frame
    (/ max speed, / max turn rate), per box its centre in the agent's frame (/ arena diagonal), a
    delivered flag and the share of the scene's agents it needs to slide, and the goal region's
    centre in the agent's frame (/ diagonal); clipped to [-1, 1].
Action: the action mode's space (default `discrete6`), the same for every agent.
Reward:
    agent i gets Σ group_rewards (terms evaluated once, over the group's measures: `forward` is the
    summed progress of the undelivered boxes to the goal region (0 while a box meets an obstacle or
    wall), `success` 1 on a decision that delivers a box, `time`) plus Σ agent_rewards (terms over agent i's own measures: `approach` to its nearest
    undelivered box, `collisions`, `pushing`, `action`, ...). `infos[agent]` has every weighted term as
    `reward/group/<term>` and `reward/agent/<term>`.
Termination:
    every agent when every box is delivered; with `retire: delivered`, an agent that touched a box
    in the decision it was delivered is done and leaves the world, and the episode goes on.
    Truncation after `max_steps` decisions.
"""

from __future__ import annotations

import copy
from typing import Annotated, Any, Literal

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from pydantic import Field

from boxpush2d.config import Closed, parse_model
from boxpush2d.multi.core import GENERATED, MultiCore
from boxpush2d.physics import RaySensorConfig, World
from boxpush2d.rewards import RewardParams, resolve_weights
from boxpush2d.scenes.spec import SceneSpec

TAGS = ("obstacle", "wall", "box", "agent")


class MultiConfig(Closed):
    scene: str | SceneSpec = GENERATED  # push_collab (generated from scene_params), or any scene of box_in_region
    scene_params: dict[str, Any] = {}  # push_collab: CollabParams fields
    action_mode: str = "discrete6"
    sensor: RaySensorConfig = RaySensorConfig(n_rays=16, ray_length=8.0, detectable_tags=TAGS)
    group_rewards: dict[str, float] = {"forward": 1.0, "success": 5.0, "time": -0.1}
    agent_rewards: dict[str, float] = {"approach": 0.2, "collisions": -0.1}
    reward_params: RewardParams = RewardParams()
    retire: Literal["never", "delivered"] = "never"
    max_steps: Annotated[int, Field(ge=1)] = 400
    decision_period: Annotated[int, Field(ge=1, le=100)] = 5  # physics steps per action
    physics_dt: Annotated[float, Field(gt=0, le=0.1)] = 0.02  # [s]


class MultiPushEnv(ParallelEnv):
    """Cooperative box pushing with several agents (see the module docstring)."""

    metadata = {"name": "boxpush2d_multi_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, **kwargs: Any):
        self.config = cfg = parse_model(MultiConfig, kwargs)
        resolve_weights(dict(cfg.group_rewards), "")  # unknown term names are a ConfigError
        resolve_weights(dict(cfg.agent_rewards), "")
        self.render_mode = None
        self.core = MultiCore(cfg, 1)
        self.possible_agents = list(self.core.agent_names)
        self.box_names = list(self.core.box_names)
        self.agents: list[str] = []
        obs_space = spaces.Box(-1.0, 1.0, (self.core.width,), np.float32)
        self._observation_spaces = {a: copy.deepcopy(obs_space) for a in self.possible_agents}
        self._action_spaces = {a: copy.deepcopy(self.core.mode.space) for a in self.possible_agents}
        self.bodies = self.possible_agents + self.box_names

    # --- spaces -----------------------------------------------------------------------------
    # one space object per agent, the same at every call (PettingZoo seeds and compares them)
    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self._action_spaces[agent]

    # --- the one world's views --------------------------------------------------------------
    @property
    def np_random(self) -> np.random.Generator:
        return self.core.rngs[0]

    @property
    def world(self) -> World | None:
        return self.core.worlds[0]

    @property
    def scene(self) -> SceneSpec | None:
        return self.core.scenes[0]

    @property
    def rays(self):
        """The ray batch: row 0 is this world, sensor slot k agent k's rays."""
        return self.core.rays

    @property
    def agent_state(self) -> np.ndarray:
        """(agents, 6): x, y, angle, vx, vy, omega in the scene's frame."""
        return self.core.agent_state[0]

    @property
    def box_state(self) -> np.ndarray:
        return self.core.box_state[0]

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self.core.seed(0, seed)
            for i, a in enumerate(self.possible_agents):
                self._action_spaces[a].seed(seed + i)
                self._observation_spaces[a].seed(seed + i)
        self.core.reset(0)
        self.agents = list(self.possible_agents)
        obs = self.core.obs
        return {a: obs[i].copy() for i, a in enumerate(self.agents)}, {a: {} for a in self.agents}

    def step(self, actions: dict[str, Any]):
        if self.world is None or not self.agents:
            raise RuntimeError("step() needs reset() first (and agents left)")
        unknown = sorted(set(actions) - set(self.agents))
        if unknown:
            raise ValueError(f"actions for agents not in the episode: {unknown}; its agents: {self.agents}")
        core = self.core
        space = core.mode.space
        batch = np.zeros((core.k, *(space.shape or ())), dtype=space.dtype)
        for i, a in enumerate(self.possible_agents):
            if a in actions:
                batch[i] = actions[a]
        out = core.step(core.mode.check(batch, "agents"))
        obs, infos = core.obs, core.infos(out, np.arange(core.k))
        names = self.possible_agents
        out_obs, rewards, terms, truncs, info = {}, {}, {}, {}, {}
        for a in self.agents:
            i = names.index(a)
            out_obs[a], rewards[a] = obs[i].copy(), float(out["reward"][i])
            terms[a], truncs[a] = bool(out["terminated"][i]), bool(out["truncated"][i])
            info[a] = infos[i]
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        return out_obs, rewards, terms, truncs, info

    def state(self) -> np.ndarray:
        """The group's state for a centralised critic: every agent's and box's pose and velocity, flat."""
        return self.core.state(0)

    def render(self):
        return None

    def close(self) -> None:
        self.core.close()


__all__ = ["TAGS", "MultiConfig", "MultiPushEnv"]
