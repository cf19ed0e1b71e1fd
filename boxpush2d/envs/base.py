"""The common machinery of every boxpush2d task: config, scene per reset, physics, sensing,
actions, reward and rendering, each chosen by name. Tasks subclass and set DEFAULTS.

A task class is what each world of the batched core is made of (boxpush2d.envs.core: its config,
RNG, scene drawing, World, sensors, curriculum channel and drawing); `gymnasium.make(id)` gives the
core with N = 1 (boxpush2d.envs.single). Its own `step` and observation (pymunk-query rays,
boxpush2d.envs.observations) are the per-env reference the core is tested against (tests.envs.oracle)."""

from __future__ import annotations

import copy
import json
import math
from typing import Annotated, Any, ClassVar, Literal

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from pydantic import Field

from boxpush2d.config import MAX_IMAGE_SIDE, Closed, parse_model, set_dotted, unknown_name_message
from boxpush2d.envs.actions import make_action_mode
from boxpush2d.envs.observations import PARTS, require_parts
from boxpush2d.errors import ConfigError
from boxpush2d.physics import RaySensor, RaySensorConfig, World
from boxpush2d.physics.camera import CameraConfig
from boxpush2d.rewards import RewardFn, RewardParams, Snapshot, StepContext, resolve_weights
from boxpush2d.rewards.context import stack_params
from boxpush2d.scenes import FAMILIES, resolve
from boxpush2d.scenes.generators import family_params
from boxpush2d.scenes.geometry import wrap_angle
from boxpush2d.scenes.jitter import Jitter, jitter_scene
from boxpush2d.scenes.spec import AgentReachGoal, SceneSpec

# (config, task class, seed) -> (scene, RNG state after the draw): BoxPushEnv._seeded_draw. Bounded.
_SEEDED_DRAWS: dict[tuple[str, str, int], tuple[SceneSpec, dict]] = {}
_SEEDED_DRAWS_MAX = 4096
OBSTACLE_KINDS = ("agent-obstacle", "agent-wall", "box-obstacle", "box-wall")
# What a curriculum may change between episodes; the rest fixes the spaces and stays.
TUNABLE = ("scene_params", "rewards", "reward_params", "randomize", "max_steps", "reward_floor")


class SensorsConfig(Closed):
    agent: RaySensorConfig | None = None
    box: RaySensorConfig | None = None
    camera: CameraConfig | None = None  # the goal's agent's egocentric image (observation key "image")


class RandomizeConfig(Closed):
    """What is re-drawn at each reset on top of the scene (generated families draw their own)."""

    box_angle: bool = False
    goal_angle: bool = False
    agent_angle: bool = False
    jitter: Jitter | None = None  # the boxes' start poses and the agent's spawn drawn round the scene's (fit)


class EnvConfig(Closed):
    scene: str | SceneSpec = "sparse"  # family, catalog name, YAML path, or a SceneSpec
    scene_params: dict[str, Any] = {}
    randomize: RandomizeConfig = RandomizeConfig()
    action_mode: str = "discrete6"
    sensors: SensorsConfig = SensorsConfig()
    observation: tuple[str, ...] = ()
    rewards: dict[str, Any] | str | None = None
    reward_params: RewardParams = RewardParams()
    goal: Literal["scene", "behind_box"] = "scene"  # behind_box: reach the box's pushing side
    max_steps: Annotated[int, Field(ge=1)] = 500
    decision_period: Annotated[int, Field(ge=1, le=100)] = 5  # physics steps per action
    physics_dt: Annotated[float, Field(gt=0, le=0.1)] = 0.02  # [s]
    reward_floor: float | None = None  # end the episode when the return drops below this
    render_mode: Literal["rgb_array"] | None = None
    render_size: tuple[
        Annotated[int, Field(ge=16, le=MAX_IMAGE_SIDE)], Annotated[int, Field(ge=16, le=MAX_IMAGE_SIDE)]
    ] = (512, 512)


def deep_merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict) and k not in ("rewards", "scene_params"):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = v
    return out


class BoxPushEnv(gym.Env):
    """Base class of the tasks; see the task classes for Description / Observation / Action / Reward
    sections (the module docstring says which parts run where)."""

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 10}
    DEFAULTS: ClassVar[dict[str, Any]] = {}
    DEFAULT_PRESET: ClassVar[str] = "box_manipulation"
    ENV_ID: ClassVar[str] = ""

    def __init__(self, **kwargs: Any):
        raw = deep_merge(self.DEFAULTS, kwargs)
        self._raw_config = raw
        self._pending: dict[str, Any] | None = None
        self.config = parse_model(EnvConfig, raw, source=f"{self.ENV_ID or type(self).__name__} kwargs")
        cfg = self.config
        problems = []
        for part in cfg.observation:
            if part in ("agent_rays", "box_rays") and getattr(cfg.sensors, part.split("_")[0]) is None:
                problems.append(f"observation: '{part}' needs sensors.{part.split('_')[0]}")
        if not cfg.observation and cfg.sensors.camera is None:
            problems.append("observation: no parts listed and no sensors.camera: the env would observe nothing")
        if problems:
            raise ConfigError(problems, f"{self.ENV_ID} kwargs")
        require_parts(cfg.observation)
        self.weights = resolve_weights(cfg.rewards, self.DEFAULT_PRESET)
        self.reward_fn = RewardFn(self.weights)
        self.render_mode = cfg.render_mode
        self._family = isinstance(cfg.scene, str) and cfg.scene in FAMILIES
        self._fixed_scene = None if self._family else resolve(cfg.scene, None, cfg.scene_params or None)
        # One scene now fixes the observation and action spaces (a generated family keeps them).
        self._new_episode(self._draw_scene(np.random.default_rng(0)))
        self.action_space = self.mode.space
        sizes = [PARTS[p].size(self) for p in cfg.observation]
        pairs = list(zip(cfg.observation, sizes, strict=True))
        low = np.concatenate([np.full(n, PARTS[p].low) for p, n in pairs] or [np.zeros(0)])
        high = np.concatenate([np.full(n, PARTS[p].high) for p, n in pairs] or [np.zeros(0)])
        self.observation_space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self._low, self._high = low, high  # float64: observations are clipped before the float32 cast
        self._camera = None
        if cfg.sensors.camera is not None:
            self.observation_space = observation_dict(cfg.sensors.camera, self.observation_space)

    @property
    def observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of the vector observation, float64, part by part (the core clips to them too)."""
        return self._low, self._high

    # --- scene and episode ------------------------------------------------------------------
    def _draw_scene(self, rng: np.random.Generator) -> SceneSpec:
        cfg = self.config
        spec = resolve(cfg.scene, rng, cfg.scene_params) if self._family else self._fixed_scene
        spec = self._randomize(spec, rng)
        if cfg.goal == "behind_box":
            spec = behind_box_goal(spec)
        if spec.goal is None:
            raise ConfigError([f"scene '{spec.name}' has no goal; this task needs one"])
        return spec

    def _seeded_draw(self, seed: int) -> SceneSpec:
        """`_draw_scene` of a generated family after a reset with `seed`, remembered: evaluation resets
        with the same seeds every round, and drawing and validating a scene is most of an evaluation
        episode's time. The draw depends only on the config and the freshly seeded RNG, so a repeat
        returns the same (frozen) scene and leaves the RNG where the draw left it."""
        key = (json.dumps(self._raw_config, sort_keys=True, default=str), type(self).__name__, seed)
        hit = _SEEDED_DRAWS.get(key)
        if hit is not None:
            spec, state = hit
            self.np_random.bit_generator.state = state
            return spec
        spec = self._draw_scene(self.np_random)
        if len(_SEEDED_DRAWS) < _SEEDED_DRAWS_MAX:
            _SEEDED_DRAWS[key] = (spec, self.np_random.bit_generator.state)
        return spec

    def _randomize(self, spec: SceneSpec, rng: np.random.Generator) -> SceneSpec:
        r = self.config.randomize
        if r.jitter is not None:
            spec = jitter_scene(spec, rng, r.jitter)
        if r.box_angle and spec.boxes:
            boxes = tuple(b.model_copy(update={"angle": float(rng.uniform(-math.pi, math.pi))}) for b in spec.boxes)
            spec = spec.replace(boxes=boxes)
        if r.goal_angle and spec.goal is not None and spec.goal.oriented:
            spec = spec.replace(goal=spec.goal.model_copy(update={"angle": float(rng.uniform(-math.pi, math.pi))}))
        if r.agent_angle:
            agents = tuple(a.model_copy(update={"angle": float(rng.uniform(-math.pi, math.pi))}) for a in spec.agents)
            spec = spec.replace(agents=agents)
        return spec

    def _new_episode(self, spec: SceneSpec) -> None:
        cfg = self.config
        self.scene = spec
        self.world = self._make_world(spec)
        if cfg.physics_dt > self.world.max_dt:
            raise ConfigError(
                [
                    f"physics_dt {cfg.physics_dt} s exceeds {self.world.max_dt:.4g} s, the largest step at "
                    f"which scene '{spec.name}' cannot tunnel; lower physics_dt"
                ]  # fmt: skip
            )
        self.agent_name = spec.goal.agent_name(spec)
        self.box_name = spec.goal.box_name(spec)
        self.sensors: dict[str, RaySensor] = {}
        if cfg.sensors.agent is not None:
            self.sensors["agent"] = RaySensor(cfg.sensors.agent, self.world, self.agent_name)
        if cfg.sensors.box is not None and self.box_name is not None:
            self.sensors["box"] = RaySensor(cfg.sensors.box, self.world, self.box_name)
        agent = spec.agent(self.agent_name)
        self.mode = make_action_mode(cfg.action_mode, agent.max_speed, agent.max_angular_speed, agent.radius)
        self.diagonal = math.hypot(spec.arena.width, spec.arena.height)
        self.steps = 0
        self.episode_return = 0.0
        self.episode_collisions = 0
        self.episode_energy = 0.0
        self.targets = 0
        self._snapshot = self._snap()

    def _make_world(self, spec: SceneSpec) -> World:
        """The physics of a new scene (the batched core places it in its shared Space)."""
        return World(spec)

    # --- goal measures used by observations -------------------------------------------------
    def goal_point(self) -> tuple[float, float]:
        return self.scene.goal.point()

    def orientation_error(self) -> float:
        return self.scene.goal.orientation_error(self.scene, self.world)

    def _snap(self) -> Snapshot:
        w = self.world
        return Snapshot(
            agent=np.array([w.pose(self.agent_name)]),
            agent_velocity=np.array([w.velocity(self.agent_name)]),
            box=np.array([w.pose(self.box_name) if self.box_name else (0.0, 0.0, 0.0)]),
            has_box=np.array([self.box_name is not None]),
            goal_distance=np.array([self.scene.goal.distance(self.scene, w, self.agent_name)]),
            orientation_error=np.array([self.orientation_error()]),
        )

    def _observe(self) -> np.ndarray | dict[str, np.ndarray]:
        parts = [PARTS[p].read(self) for p in self.config.observation]
        values = np.clip(np.concatenate(parts) if parts else np.zeros(0), self._low, self._high).astype(np.float32)
        camera = self.config.sensors.camera
        if camera is None:
            return values
        if self._camera is None or self._camera_scene is not self.scene:  # a batch of one world
            from boxpush2d.physics.camera import CameraBatch

            self._camera = self._camera or CameraBatch(1, camera)
            self._camera.load(0, self.scene, self.world.names, self.agent_name)
            self._camera_scene = self.scene
        state = np.array([[self.world.pose(n) for n in self.world.names]])
        image = self._camera.render([0], state)[0].copy()
        return observation_value(image, values)

    # --- gymnasium API ----------------------------------------------------------------------
    # --- the curriculum channel -------------------------------------------------------------
    def set_parameters(self, params: dict[str, Any]) -> None:
        """Dotted overrides such as `scene_params.n_obstacles`, `rewards.collision` or
        `reward_params.penalty_offset`; validated now, in effect from the next reset."""
        raw = copy.deepcopy(self._pending if self._pending is not None else self._raw_config)
        problems = []
        for key, value in params.items():
            head = key.partition(".")[0]
            if head not in TUNABLE:
                problems.append(f"{key}: " + unknown_name_message("tunable parameter", head, list(TUNABLE)))
                continue
            if head == "rewards" and not isinstance(raw.get("rewards"), dict):
                preset = raw.get("rewards") or self.DEFAULT_PRESET
                raw["rewards"] = {"preset": preset}
            try:
                set_dotted(raw, key, value, EnvConfig, where="set_parameters")
            except ConfigError as err:
                problems += err.problems
        if problems:
            raise ConfigError(problems, "set_parameters")
        config = parse_model(EnvConfig, raw, source="set_parameters")
        resolve_weights(config.rewards, self.DEFAULT_PRESET)
        if self._family:
            family_params(config.scene, config.scene_params)
        self._pending = raw

    def parameters(self) -> dict[str, Any]:
        """The tunable part of the config now in effect."""
        return {k: copy.deepcopy(self._raw_config.get(k)) for k in TUNABLE}

    def next_config(self) -> dict[str, Any]:
        """The raw config the next reset takes: a curriculum's pending change, else the one in effect."""
        return self._pending if self._pending is not None else self._raw_config

    def schedule_config(self, raw: dict[str, Any]) -> None:
        """Take `raw` (a `next_config` of an env of the same id) from the next reset on."""
        if raw != self._raw_config:
            self._pending = copy.deepcopy(raw)

    def _apply_pending(self) -> None:
        if self._pending is None:
            return
        self._raw_config, self._pending = self._pending, None
        self.config = parse_model(EnvConfig, self._raw_config, source="set_parameters")
        self.weights = resolve_weights(self.config.rewards, self.DEFAULT_PRESET)
        self.reward_fn = self.reward_fn.with_weights(self.weights)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self._apply_pending()
        seeded = seed is not None and self._family
        self._new_episode(self._seeded_draw(seed) if seeded else self._draw_scene(self.np_random))
        self.mode.reset()
        for s in self.sensors.values():
            s.reset()
        return self._observe(), self._info({}, [], [], 0.0, False)

    def step(self, action):
        cfg = self.config
        dt = cfg.physics_dt
        decision_dt = dt * cfg.decision_period
        action = self.mode.check(action)  # (1, ...): a batch of one
        fwd, left, omega = (float(v[0]) for v in self.mode.command(action, decision_dt))
        began: list[str] = []
        touching: set[str] = set()
        collided = pushing = touched = False
        collisions_began = agent_began = 0
        impact = energy = 0.0
        agent_mass = self.scene.agent(self.agent_name).mass
        target = self.scene.goal.target_square()
        for _ in range(cfg.decision_period):
            _, _, heading = self.world.pose(self.agent_name)
            c, s = math.cos(heading), math.sin(heading)
            self.world.drive(self.agent_name, fwd * c - left * s, fwd * s + left * c, omega)
            ledger = self.world.step(dt)
            for contact in ledger.contacts:
                touching.add(contact.kind)
                involved = self.agent_name in (contact.a, contact.b) or self.box_name in (
                    contact.a,
                    contact.b,
                )
                if contact.kind in OBSTACLE_KINDS and involved:
                    collided = True
                    if contact.began:
                        collisions_began += 1
                        if contact.kind.startswith("agent"):
                            agent_began += 1
                            impact += contact.impulse / agent_mass
                if contact.kind == "agent-box" and self.agent_name in (contact.a, contact.b):
                    pushing = True
                if contact.began:
                    began.append(contact.kind)
            energy += sum(self.world.step_energy.values())
            if target is not None and self.world.touching_target(self.agent_name):
                touched = True
        self.steps += 1
        self.episode_collisions += agent_began
        self.episode_energy += energy
        success = self.scene.goal.finished(self.scene, self.world, self.agent_name, touched)
        self.targets += int(touched)
        prev, cur = self._snapshot, self._snap()
        self._snapshot = cur
        rays = self.sensors.get("agent")
        one = np.array  # the reward terms are array functions: this env is a batch of one
        ctx = StepContext(
            prev=prev,
            cur=cur,
            dt=decision_dt,
            step=one([self.steps]),
            params=stack_params([cfg.reward_params]),
            box_radius=one([self.box_radius()]),
            collided=one([collided]),
            collisions_began=one([collisions_began]),
            agent_collisions_began=one([agent_began]),
            episode_collisions=one([self.episode_collisions]),
            impact_speed=one([impact]),
            pushing=one([pushing]),
            energy=one([energy]),
            energy_cost=self.reward_fn.energy_cost(energy, pushing),
            episode_energy_cost=self.reward_fn.episode_energy_cost(self.episode_energy, success),
            success=one([success]),
            target_reached=one([touched]),
            action=self.mode.normalised(action),
            nearest_obstacle=one([self._nearest_obstacle(rays)]),
        )
        reward, parts = self.reward_fn(ctx)
        self.episode_return += reward
        obs = self._observe()
        terminated = success or (cfg.reward_floor is not None and self.episode_return < cfg.reward_floor)
        truncated = not terminated and self.steps >= cfg.max_steps
        info = self._info(parts, began, sorted(touching), energy, success)
        return obs, float(reward), bool(terminated), bool(truncated), info

    def box_radius(self) -> float:
        """[m] the goal box's half diagonal (the agent's radius in a task without a box)."""
        if self.box_name is None:
            return self.scene.agent(self.agent_name).radius
        return 0.5 * math.hypot(*self.scene.box(self.box_name).size)

    def _nearest_obstacle(self, sensor: RaySensor | None) -> float:
        if sensor is None:
            return math.inf
        hits = [f for f, t in zip(sensor.last_fractions, sensor.last_tags, strict=True) if t in ("obstacle", "wall")]
        return min(hits) * sensor.config.ray_length if hits else math.inf

    def _info(self, parts, began, touching, energy, success) -> dict[str, Any]:
        info: dict[str, Any] = {f"reward/{k}": v for k, v in parts.items()}
        bx = self.world.pose(self.box_name) if self.box_name else None
        info.update(
            is_success=bool(success),
            contacts_began=list(began),
            touching=list(touching),
            energy=float(energy),
            episode_energy=float(self.episode_energy),
            goal_distance=float(self._snapshot.goal_distance[0]),
            orientation_error=float(self._snapshot.orientation_error[0]),
            collisions=int(self.episode_collisions),
            targets=int(self.targets),
            time=float(self.world.time),
            zone=self.world.zone_at(bx[0], bx[1]) if bx else None,
        )
        info.update(self.scene.goal.outcome(self.scene, self.world))
        return info

    def render(self):
        from boxpush2d.render.frames import FrameRenderer

        size = tuple(self.config.render_size)
        renderer = getattr(self, "_renderer", None)
        if renderer is None or renderer.spec is not self.scene or renderer.size != size:
            renderer = self._renderer = FrameRenderer(self.scene, size)  # static layer once per scene
        poses = {n: self.world.pose(n) for n in self.world.names}
        rays = [seg for s in self.sensors.values() for seg in s.segments()]
        hud = [f"t {self.world.time:5.1f} s  return {self.episode_return:+.2f}"]
        return renderer.draw(poses, rays, hud=hud)


def observation_dict(camera: CameraConfig, vector: spaces.Box) -> spaces.Dict:
    """The observation space of an env with a camera: its image and, if the task lists any, the vector parts."""
    from boxpush2d.physics.camera import camera_space

    items = {"image": camera_space(camera)}
    if vector.shape[0]:
        items["vector"] = vector
    return spaces.Dict(items)


def observation_value(image: np.ndarray, vector: np.ndarray) -> dict[str, np.ndarray]:
    """An observation of `observation_dict`'s space (batched or not: the last axis of vector is the part)."""
    return {"image": image, "vector": vector} if vector.shape[-1] else {"image": image}


def behind_box_goal(spec: SceneSpec, margin: float = 0.3) -> SceneSpec:
    """An agent_reach goal at the box's pushing side: behind it, opposite the box's goal."""
    box = spec.box(spec.goal.box_name(spec) if spec.goal is not None else None)
    gx, gy = spec.goal.point() if spec.goal is not None else (spec.arena.width / 2, spec.arena.height / 2)
    ang = math.atan2(gy - box.position[1], gx - box.position[0])
    back = 0.5 * math.hypot(*box.size) + spec.agent().radius + margin
    pos = (box.position[0] - back * math.cos(ang), box.position[1] - back * math.sin(ang))
    w, h = spec.arena.width, spec.arena.height
    r = spec.agent().radius
    pos = (min(max(pos[0], r), w - r), min(max(pos[1], r), h - r))
    goal = AgentReachGoal(position=pos, tolerance={"position": 0.5, "angle": 0.26})
    return spec.replace(goal=goal, meta={**spec.meta, "facing": wrap_angle(ang)})
