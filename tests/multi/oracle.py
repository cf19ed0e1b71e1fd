"""The per-env multi-agent push (one World per env, Python loops over agents and contacts): what
`boxpush2d.multi.parallel_env` built before the multi-agent task moved onto the batched core
(boxpush2d.multi.core), kept as an independent reference for its tests
(tests/multi/fixtures/make_multi_rollouts.py records from it).

"""

from __future__ import annotations

import copy
import math
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from boxpush2d.config import parse_model
from boxpush2d.envs.actions import make_action_mode
from boxpush2d.envs.base import OBSTACLE_KINDS
from boxpush2d.errors import ConfigError
from boxpush2d.multi.parallel import GENERATED, MultiConfig
from boxpush2d.multi.scene import CollabParams, collab_scene
from boxpush2d.physics import RaySensor, World
from boxpush2d.physics.raycast import BodyStates, RayBatch
from boxpush2d.physics.world import G
from boxpush2d.rewards import Snapshot, StepContext, resolve_weights
from boxpush2d.rewards.compose import EnergyNormaliser, weighted_terms
from boxpush2d.rewards.context import stack_params
from boxpush2d.scenes import resolve
from boxpush2d.scenes.geometry import point_in_polygon
from boxpush2d.scenes.goals import BoxInRegionGoal
from boxpush2d.scenes.spec import SceneSpec


def _in_agent_frame(points: np.ndarray, agents: np.ndarray) -> np.ndarray:
    """(K, B, 2) points (K, B, 2) or (K, 2) seen from each of K agents' (x, y, heading)."""
    d = points - agents[:, None, :2] if points.ndim == 3 else points - agents[:, :2]
    c, s = np.cos(agents[:, 2]), np.sin(agents[:, 2])
    if points.ndim == 3:
        c, s = c[:, None], s[:, None]
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def _distance_to_polygon(p: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """[m] from each point (M, 2) to the polygon (0 inside)."""
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    length2 = np.maximum(np.einsum("vk,vk->v", ab, ab), 1e-24)  # a repeated vertex: a zero-length edge
    t = np.clip(np.einsum("mvk,vk->mv", p[:, None] - a[None], ab) / length2, 0.0, 1.0)
    near = a[None] + t[..., None] * ab[None]
    d = np.linalg.norm(p[:, None] - near, axis=-1).min(axis=1)
    inside = np.array([point_in_polygon(x, y, poly) for x, y in p], dtype=bool)
    return np.where(inside, 0.0, d)


class MultiPushOracle(ParallelEnv):
    """Cooperative box pushing with several agents (see the module docstring)."""

    metadata = {"name": "boxpush2d_multi_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, **kwargs: Any):
        self.config = cfg = parse_model(MultiConfig, kwargs)
        resolve_weights(dict(cfg.group_rewards), "")  # unknown term names are a ConfigError
        resolve_weights(dict(cfg.agent_rewards), "")
        self.render_mode = None
        self.np_random, _ = gymnasium.utils.seeding.np_random(None)
        spec = self._draw_scene(np.random.default_rng(0))  # the spaces: fixed by the scene's counts
        self.possible_agents = [a.name for a in spec.agents]
        self.box_names = [b.name for b in spec.boxes]
        self.agents: list[str] = []
        k = len(self.possible_agents)
        self.mode = make_action_mode(cfg.action_mode, 1.0, 1.0, 1.0, n=k)
        width = cfg.sensor.count * cfg.sensor.ray_width + 3 + 4 * len(self.box_names) + 2
        obs_space = spaces.Box(-1.0, 1.0, (width,), np.float32)
        self._observation_spaces = {a: copy.deepcopy(obs_space) for a in self.possible_agents}
        self._action_spaces = {a: copy.deepcopy(self.mode.space) for a in self.possible_agents}
        self.rays = RayBatch(k, [cfg.sensor])
        self.states = BodyStates(1)
        self.world: World | None = None

    # --- spaces -----------------------------------------------------------------------------
    # one space object per agent, the same at every call (PettingZoo seeds and compares them)
    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self._action_spaces[agent]

    # --- scene ------------------------------------------------------------------------------
    def _draw_scene(self, rng: np.random.Generator) -> SceneSpec:
        cfg = self.config
        if cfg.scene == GENERATED:
            spec = collab_scene(rng, parse_model(CollabParams, cfg.scene_params, "scene_params"))
        else:
            spec = resolve(cfg.scene, rng, cfg.scene_params or None)
        if not isinstance(spec.goal, BoxInRegionGoal) or not spec.boxes:
            raise ConfigError([f"scene: '{spec.name}' has no boxes or no box_in_region goal; the multi-agent push "
                               "needs both (or use the generated 'push_collab')"])  # fmt: skip
        return spec

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self.np_random, _ = gymnasium.utils.seeding.np_random(seed)
            for i, a in enumerate(self.possible_agents):
                self._action_spaces[a].seed(seed + i)
                self._observation_spaces[a].seed(seed + i)
        spec = self._draw_scene(self.np_random)
        names = [a.name for a in spec.agents]
        if names != self.possible_agents or [b.name for b in spec.boxes] != self.box_names:
            raise ConfigError(["scene: every scene of one env must have the same agents and boxes (the spaces "
                               f"were fixed by {self.possible_agents} and {self.box_names})"])  # fmt: skip
        self.scene, cfg = spec, self.config
        self.world = World(spec)
        self.agents = list(self.possible_agents)
        self.live = np.ones(len(names), dtype=bool)
        self.sensors = [RaySensor(cfg.sensor, self.world, a) for a in names]
        self.bodies = names + self.box_names
        self._load_rays()
        ag = [spec.agent(a) for a in names]
        for i, a in enumerate(ag):
            self.mode.set_limits(i, a.max_speed, a.max_angular_speed, a.radius)
        self.mode.reset()
        self.max_speed = np.array([a.max_speed for a in ag])
        self.max_omega = np.array([a.max_angular_speed for a in ag])
        self.agent_mass = np.array([a.mass for a in ag])
        self.force = np.array([a.max_force for a in ag])
        self.region = np.asarray(spec.goal.polygon, dtype=float)
        self.diag = math.hypot(spec.arena.width, spec.arena.height)
        mu = spec.floor.friction  # zones change it on the way; the observation names the box's weight
        self.need = np.array([min(1.0, mu * b.mass * G / self.force.sum()) for b in spec.boxes])
        self.delivered = np.zeros(len(self.box_names), dtype=bool)
        self.steps = 0
        self.energy_norm = EnergyNormaliser(len(names))
        self.group_energy = EnergyNormaliser(1)
        self.returns = np.zeros(len(names))
        self.episode_collisions = np.zeros(len(names), dtype=np.int64)
        self.episode_energy = 0.0
        self.params = stack_params([cfg.reward_params] * len(names))
        self._read()
        self.box_distance = _distance_to_polygon(self.box_state[:, :2], self.region)  # [m] 0 inside
        obs = self._observations()
        return {a: obs[i] for i, a in enumerate(self.agents)}, {a: {} for a in self.agents}

    def _load_rays(self) -> None:
        """The live bodies (a retired agent has left the Space) into the state reader and the rays."""
        live = [b for b, k in zip(self.bodies, [*self.live, *[True] * len(self.box_names)], strict=True) if k]
        self._ray_rows = [self.bodies.index(b) for b in live]
        self.states.load(0, self.world, live)
        for i, sensor in enumerate(self.sensors):
            self.rays.load(i, self.world, [sensor.layout if self.live[i] else None], live)

    def _read(self) -> None:
        rows = self._ray_rows
        full = getattr(self, "_full", None)
        if full is None or full.shape[0] != len(self.bodies):
            full = self._full = np.zeros((len(self.bodies), 6))
        full[rows] = self.states.read()[0, : len(rows)]
        k = len(self.possible_agents)
        self.agent_state, self.box_state = full[:k].copy(), full[k:].copy()

    # --- measures ---------------------------------------------------------------------------
    def _nearest_box(self, agents: np.ndarray, boxes: np.ndarray) -> np.ndarray:
        d = np.linalg.norm(agents[:, None, :2] - boxes[None, :, :2], axis=-1)
        d[:, self.delivered] = np.inf
        return d.argmin(axis=1)

    def _snapshot(self, agents, velocities, boxes, dist, target, open_boxes) -> Snapshot:
        k = len(agents)
        return Snapshot(agent=agents, agent_velocity=velocities, box=boxes[target],
                        has_box=np.full(k, open_boxes.any()),
                        goal_distance=np.full(k, float(dist[open_boxes].sum())),
                        orientation_error=np.zeros(k))  # fmt: skip

    def _observations(self) -> np.ndarray:
        self.rays.pose[:, : len(self._ray_rows)] = self._full[self._ray_rows, :3]
        self.rays.cast()
        a = self.agent_state
        c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
        vel = np.stack([(c * a[:, 3] + s * a[:, 4]) / self.max_speed, (-s * a[:, 3] + c * a[:, 4]) / self.max_speed,
                        a[:, 5] / self.max_omega], axis=1)  # fmt: skip
        k, nb = len(a), len(self.box_names)
        rel = _in_agent_frame(np.broadcast_to(self.box_state[None, :, :2], (k, nb, 2)), a) / self.diag
        boxes = np.concatenate([rel, np.broadcast_to(self.delivered[None, :, None], (k, nb, 1)),
                                np.broadcast_to(self.need[None, :, None], (k, nb, 1))], axis=2)  # fmt: skip
        goal = _in_agent_frame(self.region.mean(axis=0)[None].repeat(k, 0), a) / self.diag
        out = np.concatenate([self.rays.enc(0).reshape(k, -1), vel, boxes.reshape(k, -1), goal], axis=1)
        out[~self.live] = 0.0
        return np.clip(out, -1.0, 1.0).astype(np.float32)

    # --- step -------------------------------------------------------------------------------
    def step(self, actions: dict[str, Any]):
        if self.world is None or not self.agents:
            raise RuntimeError("step() needs reset() first (and agents left)")
        unknown = sorted(set(actions) - set(self.agents))
        if unknown:
            raise ValueError(f"actions for agents not in the episode: {unknown}; its agents: {self.agents}")
        cfg, world, names = self.config, self.world, self.possible_agents
        k = len(names)
        space = self.mode.space
        batch = np.zeros((k, *(space.shape or ())), dtype=space.dtype)
        for i, a in enumerate(names):
            if a in actions:
                batch[i] = actions[a]
        batch = self.mode.check(batch, "agents")
        dt, decision_dt = cfg.physics_dt, cfg.physics_dt * cfg.decision_period
        fwd, left, omega = self.mode.command(batch, decision_dt)
        prev_agents, prev_vel = self.agent_state[:, :3].copy(), self.agent_state[:, 3:].copy()
        prev_boxes = self.box_state[:, :3].copy()
        target = self._nearest_box(prev_agents, prev_boxes)
        open_before = ~self.delivered
        collided, pushing = np.zeros(k, dtype=bool), np.zeros(k, dtype=bool)
        began, impact = np.zeros(k, dtype=np.int64), np.zeros(k)
        touched = np.zeros((k, len(self.box_names)), dtype=bool)
        kinds_began: list[list[str]] = [[] for _ in names]  # per agent, for the episode recorder
        kinds_touching: list[set[str]] = [set() for _ in names]
        row = {a: i for i, a in enumerate(names)}
        box_row = {b: j for j, b in enumerate(self.box_names)}
        energy, box_collided, box_began = 0.0, False, 0
        for _ in range(cfg.decision_period):
            heading = self.agent_state[:, 2]
            c, s = np.cos(heading), np.sin(heading)
            vx, vy = fwd * c - left * s, fwd * s + left * c
            for i in np.flatnonzero(self.live):
                world.drive(names[i], float(vx[i]), float(vy[i]), float(omega[i]))
            for contact in world.step(dt).contacts:
                i = row.get(contact.a)
                if i is None:
                    if contact.kind in OBSTACLE_KINDS:  # a box against an obstacle or wall
                        box_collided = True
                        box_began += int(contact.began)
                    continue
                kinds_touching[i].add(contact.kind)
                if contact.began:
                    kinds_began[i].append(contact.kind)
                if contact.kind in OBSTACLE_KINDS:
                    collided[i] = True
                    if contact.began:
                        began[i] += 1
                        impact[i] += contact.impulse / self.agent_mass[i]
                elif contact.kind == "agent-box":
                    pushing[i] = True
                    touched[i, box_row[contact.b]] = True
            energy += sum(world.step_energy.values())
            self._read()
        self.steps += 1
        prev_dist, self.box_distance = self.box_distance, _distance_to_polygon(self.box_state[:, :2], self.region)
        new = (self.box_distance == 0.0) & ~self.delivered
        self.delivered |= new
        self.episode_collisions += began
        self.episode_energy += energy
        all_done = bool(self.delivered.all())
        prev = self._snapshot(prev_agents, prev_vel, prev_boxes, prev_dist, target, open_before)
        cur = self._snapshot(self.agent_state[:, :3].copy(), self.agent_state[:, 3:].copy(), self.box_state[:, :3],
                             self.box_distance, target, open_before)  # fmt: skip
        e = np.full(k, energy)
        ctx = StepContext(prev=prev, cur=cur, dt=decision_dt, step=np.full(k, self.steps), params=self.params,
                          box_radius=np.ones(k), collided=collided, collisions_began=began,
                          agent_collisions_began=began, episode_collisions=self.episode_collisions.copy(),
                          impact_speed=impact, pushing=pushing, energy=e,
                          energy_cost=self.energy_norm.energy_cost(e, pushing),
                          episode_energy_cost=np.zeros(k), success=np.full(k, bool(new.any())),
                          target_reached=np.zeros(k, dtype=bool), action=self.mode.normalised(batch))  # fmt: skip
        gctx = self._group_context(ctx, box_collided, box_began, prev_boxes, target, open_before)
        group, group_parts = weighted_terms(dict(cfg.group_rewards), gctx)  # one row: the group's
        group = np.repeat(group, k)
        group_parts = {t: np.repeat(v, k) for t, v in group_parts.items()}
        own, own_parts = weighted_terms(dict(cfg.agent_rewards), ctx)
        reward = group + own
        self.returns += np.where(self.live, reward, 0.0)
        retired = np.zeros(k, dtype=bool)
        if cfg.retire == "delivered" and not all_done:
            retired = self.live & touched[:, new].any(axis=1)
        truncated = self.steps >= cfg.max_steps and not all_done
        obs = self._observations()
        out_obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        for a in self.agents:
            i = row[a]
            out_obs[a], rewards[a] = obs[i], float(reward[i])
            terms[a], truncs[a] = bool(all_done or retired[i]), bool(truncated)
            info = {f"reward/group/{t}": float(v[i]) for t, v in group_parts.items()}
            info.update({f"reward/agent/{t}": float(v[i]) for t, v in own_parts.items()})
            info.update(delivered=int(self.delivered.sum()), boxes=len(self.box_names), pushing=bool(pushing[i]),
                        collisions=int(self.episode_collisions[i]), episode_return=float(self.returns[i]),
                        is_success=all_done, energy=energy, contacts_began=kinds_began[i],
                        touching=sorted(kinds_touching[i]))  # fmt: skip
            infos[a] = info
        if retired.any():
            for i in np.flatnonzero(retired):
                rec = world.record(names[i])
                world.space.remove(rec.body, rec.shape, rec.control, rec.pivot, rec.gear)
            self.live &= ~retired
            self._load_rays()
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        return out_obs, rewards, terms, truncs, infos

    def _group_context(self, ctx: StepContext, box_collided: bool, box_began: int, prev_boxes: np.ndarray,
                       target: np.ndarray, open_boxes: np.ndarray) -> StepContext:  # fmt: skip
        """The group's measures as a batch of one: the agents' mean pose and velocity, the first open box,
        the boxes' summed distance to the goal, a collision when a box meets an obstacle or wall, pushing
        when any agent pushes, the agents' mean action."""
        live = self.live

        def snap(s: Snapshot, boxes: np.ndarray) -> Snapshot:
            first = int(np.flatnonzero(open_boxes)[0]) if open_boxes.any() else 0
            return Snapshot(agent=s.agent[live].mean(axis=0, keepdims=True),
                            agent_velocity=s.agent_velocity[live].mean(axis=0, keepdims=True),
                            box=boxes[first : first + 1], has_box=s.has_box[:1], goal_distance=s.goal_distance[:1],
                            orientation_error=s.orientation_error[:1])  # fmt: skip

        one = np.array
        return StepContext(prev=snap(ctx.prev, prev_boxes), cur=snap(ctx.cur, self.box_state[:, :3]), dt=ctx.dt,
                           step=ctx.step[:1], params=stack_params([self.config.reward_params]),
                           box_radius=np.ones(1), collided=one([box_collided]),
                           collisions_began=one([box_began + ctx.collisions_began.sum()]),
                           agent_collisions_began=one([ctx.agent_collisions_began.sum()]),
                           episode_collisions=one([ctx.episode_collisions.sum()]),
                           impact_speed=one([ctx.impact_speed.sum()]), pushing=one([ctx.pushing.any()]),
                           energy=ctx.energy[:1],
                           energy_cost=self.group_energy.energy_cost(ctx.energy[:1], one([ctx.pushing.any()])),
                           episode_energy_cost=np.zeros(1), success=ctx.success[:1], target_reached=np.zeros(1, bool),
                           action=ctx.action[live].mean(axis=0, keepdims=True))  # fmt: skip

    def state(self) -> np.ndarray:
        """The group's state for a centralised critic: every agent's and box's pose and velocity, flat."""
        return np.concatenate([self.agent_state.ravel(), self.box_state.ravel(), self.delivered]).astype(np.float32)

    def render(self):
        return None

    def close(self) -> None:
        self.world = None


__all__ = ["MultiPushOracle"]
