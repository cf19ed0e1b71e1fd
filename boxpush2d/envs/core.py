"""The batched core: N worlds of one task stepped, sensed, rewarded and observed at once.

Description:
    `Core` holds N worlds in one shared pymunk Space (each offset in the plane; measured faster than
    N Spaces, experiments/benchmarks/shared_space_probe.py). Everything above pymunk works on
    arrays over the N worlds: the drive servo, the friction-zone lookup, contact classification and
    counts, energy, goal tests, reward terms (array functions, boxpush2d.rewards), termination,
    truncation and observation (the compiled ray kernel, boxpush2d.physics.raycast). A decision's
    physics steps are one compiled call (boxpush2d.envs.kernels.physics_decision): it calls
    Chipmunk's step and pymunk.batch's C iterators for body states and contacts directly
    (boxpush2d.physics.chipmunk), with the servo, friction, contact, target and guard kernels
    between them.
    Scene drawing, validation and world building at reset stay per world: each world's slot is an
    instance of the task class (its config, its RNG `np_random`, its curriculum channel), whose
    world lives in the shared Space.
Faces:
    boxpush2d.envs.vector builds the gymnasium VectorEnv and the SB3 VecEnv on it; boxpush2d.envs.single
    the gymnasium Env (N = 1).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from types import SimpleNamespace
from typing import Any

import gymnasium as gym
import numpy as np
import pymunk
import pymunk.batch as pb
from gymnasium.envs.registration import load_env_creator

from boxpush2d.envs.actions import check_batch, make_action_mode
from boxpush2d.envs.base import OBSTACLE_KINDS, BoxPushEnv, observation_value
from boxpush2d.envs.kernels import (
    RA,
    RX,
    RY,
    assemble,
    goal_tests,
    physics_decision,
    zones_of,
)
from boxpush2d.envs.observations import PARTS, VELOCITY_BOUND
from boxpush2d.errors import PhysicsGuardError
from boxpush2d.physics.camera import CameraBatch
from boxpush2d.physics.chipmunk import SpaceIO, constraint_address
from boxpush2d.physics.contacts import KIND_ORDER
from boxpush2d.physics.raycast import RayBatch
from boxpush2d.physics.world import ITERATIONS, World
from boxpush2d.rewards import StepContext
from boxpush2d.rewards.compose import EnergyNormaliser, weighted_terms
from boxpush2d.rewards.context import RewardParams, Snapshot, restack_params, stack_params
from boxpush2d.rewards.terms import TERMS
from boxpush2d.scenes.goals import BoxOutsideCircleGoal

SENSOR_KEYS = ("agent", "box")
KINDS = ("agent", "box", "obstacle", "wall")  # entity kind codes 0..3; 4: sensor shapes (no contacts)
PAIR_KINDS = tuple(f"{a}-{b}" for a in KINDS for b in KINDS)  # code 4 * a + b
# classify_contacts spells these codes out: agent-obstacle, agent-wall, box-obstacle, box-wall; agent-box
assert [PAIR_KINDS.index(k) for k in OBSTACLE_KINDS] == [2, 3, 6, 7] and PAIR_KINDS.index("agent-box") == 1
NO_BOX = -(1 << 40)  # an entity index no entity has
PITCH_FACTOR, PITCH_MIN = 8.0, 400.0  # [m] worlds sit this far apart: no ray or body reaches the next
_F = pb.BodyFields
STATE_FIELDS = _F.ANGLE | _F.POSITION | _F.VELOCITY | _F.ANGULAR_VELOCITY
VEL_FIELDS = _F.VELOCITY | _F.ANGULAR_VELOCITY
_A = pb.ArbiterFields
ARB_FIELDS = _A.BODY_A_ID | _A.BODY_B_ID | _A.TOTAL_IMPULSE | _A.CONTACT_COUNT


def _columns() -> np.ndarray:
    """Record columns of (x, y, angle, vx, vy, omega) in pymunk.batch's packing of STATE_FIELDS."""
    lay = pb.get_body_layout(STATE_FIELDS)
    pos, vel = lay[_F.POSITION][0], lay[_F.VELOCITY][0]
    return np.array([pos, pos + 1, lay[_F.ANGLE][0], vel, vel + 1, lay[_F.ANGULAR_VELOCITY][0]])


STATE_COLUMNS = _columns()
assert tuple(STATE_COLUMNS[:3]) == (RX, RY, RA) and list(STATE_COLUMNS[3:]) == [3, 4, 5]  # the kernels' record columns
assert pb.get_body_layout(VEL_FIELDS).float_stride == 3  # (vx, vy, omega)


def grid_cell(spec, pitch: float | None, cell: int, grid: int) -> tuple[float, tuple[float, float]]:
    """(pitch, offset) of grid cell `cell` for a world of `spec` in a shared Space: the pitch is fixed by
    the first scene placed (None before it), so that no ray or body of one world reaches the next."""
    extent = max(spec.arena.width, spec.arena.height) + 2 * spec.arena.wall_thickness
    if pitch is None:
        pitch = max(PITCH_FACTOR * extent, PITCH_MIN)
    if extent > pitch / 2:
        raise ValueError(f"scene '{spec.name}' ({extent:.0f} m) is too large for the core's grid pitch "
                         f"{pitch:.0f} m, fixed by the first scene")  # fmt: skip
    return pitch, ((cell % grid) * pitch, (cell // grid) * pitch)


def record_index(space: pymunk.Space, buf: pb.Buffer) -> tuple[int, Callable[[np.ndarray], np.ndarray]]:
    """(the Space's number of body records, body ids -> their rows in pymunk.batch's record order, -1
    for a body not in the Space)."""
    buf.clear()
    pb.get_space_bodies(space, _F.BODY_ID, buf)
    native = np.frombuffer(buf.int_buf(), dtype=np.uintp).astype(np.uint64)
    order = np.argsort(native)
    sorted_ids = native[order]

    def rec_of(ids: np.ndarray) -> np.ndarray:
        pos = np.minimum(np.searchsorted(sorted_ids, ids), len(sorted_ids) - 1)
        return np.where(sorted_ids[pos] == ids, order[pos], -1)

    return len(native), rec_of


def task_class(env_id: str) -> type[BoxPushEnv]:
    spec = gym.spec(env_id)
    cls = load_env_creator(spec.entry_point) if isinstance(spec.entry_point, str) else spec.entry_point
    cls = getattr(cls, "TASK", cls)  # the single-env face names its task
    if not (isinstance(cls, type) and issubclass(cls, BoxPushEnv)):
        raise ValueError(f"{env_id}: the batched core needs a BoxPushEnv task, not {cls!r}")
    return cls


GEOMETRIC_PARTS = ("goal_in_box", "orientation", "box_in_agent", "boxes_in_agent", "goal_in_agent",
                   "agent_velocity", "box_position", "box_size")  # fmt: skip
RAY_PARTS = {"agent_rays": "agent", "box_rays": "box"}
assert set(PARTS) == set(GEOMETRIC_PARTS) | set(RAY_PARTS), "every observation part needs its batched formula"


# --------------------------------------------------------------------------------------------
# Slots: the task's own config, RNG, scene drawing and curriculum channel, its world in the Space
# --------------------------------------------------------------------------------------------
class _Slot:
    """Mixin: the task's world lives in the core's shared Space, at this slot's offset."""

    def __init__(self, core: Core, index: int, **kwargs: Any):
        self._core, self._index = core, index
        super().__init__(**kwargs)

    def _make_world(self, spec) -> World:
        old = getattr(self, "world", None)
        if old is not None and old.shared:
            old.detach()
        return self._core._world(self._index, spec)

    def _observe(self):
        return None


_SLOT_CLASSES: dict[type, type] = {}


def slot_class(task: type[BoxPushEnv]) -> type[BoxPushEnv]:
    if task not in _SLOT_CLASSES:
        cls = type(f"Slot{task.__name__}", (_Slot, task), {"__module__": __name__})
        _SLOT_CLASSES[task] = globals()[cls.__name__] = cls  # importable by name: slots pickle
    return _SLOT_CLASSES[task]


class _Grow:
    """Per-world arrays padded to the largest scene seen; grown (and kept) when a larger one comes."""

    def __init__(self, n: int):
        self.n = n
        self.arrays: dict[str, np.ndarray] = {}

    def get(self, name: str, shape: tuple[int, ...], dtype=float, fill=0) -> np.ndarray:
        a = self.arrays.get(name)
        if a is None or any(s > t for s, t in zip(shape, a.shape[1:], strict=True)):
            new = np.full((self.n, *(max(s, t) for s, t in zip(shape, a.shape[1:] if a is not None else shape,
                                                              strict=True))), fill, dtype=dtype)  # fmt: skip
            if a is not None:
                new[(slice(None), *(slice(0, t) for t in a.shape[1:]))] = a
            self.arrays[name] = a = new
        return a


# --------------------------------------------------------------------------------------------
# The core
# --------------------------------------------------------------------------------------------
class Core:
    """N worlds of one registered task (see the module docstring)."""

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        env_kwargs: dict[str, Any] | None = None,
        place: tuple[int, int] | None = None,
    ):
        # place = (first, total): these worlds are worlds first.. of a batch of `total` split over
        # processes (boxpush2d.envs.workers), placed where that batch's one core places them, so
        # that the same float sums give the same results
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        self.first, total = place or (0, num_envs)
        self.env_id, self.n = env_id, num_envs
        n = num_envs
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.iterations = ITERATIONS
        self.pitch: float | None = None
        self.offsets = np.zeros((n, 2))
        self.arena = np.ones((n, 2))
        self.grid = max(1, math.ceil(math.sqrt(total)))
        self.pad = _Grow(n)
        self._loaded = np.zeros(n, dtype=bool)
        self._dirty = True
        kwargs = {**gym.spec(env_id).kwargs, **(env_kwargs or {})}
        cls = slot_class(task_class(env_id))
        self.slots: list[BoxPushEnv] = [cls(self, i, **kwargs) for i in range(n)]
        s0 = self.slots[0]
        cfg = s0.config
        self.observation_space, self.action_space = s0.observation_space, s0.action_space
        self.metadata, self.render_mode = s0.metadata, s0.render_mode
        self.dt = cfg.physics_dt
        self.substeps = cfg.decision_period
        self.mode = make_action_mode(cfg.action_mode, 1.0, 1.0, 1.0, n=n)
        self.energy_norm = EnergyNormaliser(n)
        # observation layout
        self.parts = tuple(cfg.observation)
        sizes = [PARTS[p].size(s0) for p in self.parts]
        edges = np.cumsum([0, *sizes])
        slices = [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]
        geometric = [(GEOMETRIC_PARTS.index(p), sl.start) for p, sl in zip(self.parts, slices, strict=True)
                     if p in GEOMETRIC_PARTS]  # fmt: skip
        self._codes = np.array([c for c, _ in geometric], dtype=np.int64)
        self._cols = np.array([c for _, c in geometric], dtype=np.int64)
        self._ray_parts = [(RAY_PARTS[p], sl) for p, sl in zip(self.parts, slices, strict=True) if p in RAY_PARTS]
        self.low, self.high = s0.observation_bounds
        self.sensor_keys = [k for k in SENSOR_KEYS if getattr(cfg.sensors, k) is not None]
        self.rays = RayBatch(n, [getattr(cfg.sensors, k) for k in self.sensor_keys])
        self.history = {}
        for k in self.sensor_keys:
            sc = getattr(cfg.sensors, k)
            self.history[k] = np.zeros((n, sc.stack, sc.count * sc.ray_width))
        self._fresh = np.ones(n, dtype=bool)
        self.obs = np.zeros((n, int(edges[-1])), dtype=np.float32)
        self.camera = CameraBatch(n, cfg.sensors.camera) if cfg.sensors.camera is not None else None
        self.n_boxes_obs = len(s0.scene.boxes)
        # per-world episode state
        self.steps = np.zeros(n, dtype=np.int64)
        self.episode_return = np.zeros(n)
        self.episode_collisions = np.zeros(n, dtype=np.int64)
        self.episode_energy = np.zeros(n)
        self.targets = np.zeros(n, dtype=np.int64)
        self.time = np.zeros(n)
        self.max_steps = np.zeros(n, dtype=np.int64)
        self.floor = np.full(n, np.nan)
        self.box_radius = np.ones(n)
        self.agent_mass = np.ones(n)
        self.has_box = np.zeros(n, dtype=bool)
        self.prev: Snapshot | None = None
        self.weights: list[dict[str, float]] = [{} for _ in range(n)]
        self._groups: list[tuple[dict[str, float], np.ndarray]] = []
        self._term_names: list[str] = []
        self._weight_keys: list[tuple | None] = [None] * n  # each world's weights as _regroup keys them
        self.params: SimpleNamespace | None = None
        self.params_list: list[RewardParams | None] = [None] * n
        # the flat per-box arrays, world-major (_refresh_boxes)
        self.box_world = np.zeros(0, dtype=np.int64)
        self._box_body_ids = np.zeros(0, dtype=np.uint64)
        self.box_mass, self.box_k, self.box_mu = np.zeros(0), np.zeros(0), np.zeros(0)
        self._box_list = np.empty(0, dtype=object)
        self._tick = 10
        self._buf = pb.Buffer()
        self.io = SpaceIO(self.space, STATE_FIELDS, VEL_FIELDS, ARB_FIELDS)  # the compiled physics steps
        self._clock = np.zeros(2, dtype=np.int64)
        self.physics_seconds = np.zeros(1)  # [s] spent in Chipmunk's step, summed (the bench's physics limit)
        self._box_pivots, self._box_gears = np.zeros(0, dtype=np.uint64), np.zeros(0, dtype=np.uint64)
        self._all = np.arange(n)
        self._ones = np.ones(n, dtype=bool)
        self._zone_names = np.full((n, 1), None, dtype=object)
        self._box_names = np.full((n, 1), None, dtype=object)
        self._obstacle_tag = np.zeros(0, dtype=bool)
        self.last: dict[str, Any] = {}

    # --- worlds -----------------------------------------------------------------------------
    def _world(self, i: int, spec) -> World:
        """World i for a new scene, placed on the grid of the shared Space."""
        self.pitch, self.offsets[i] = grid_cell(spec, self.pitch, self.first + i, self.grid)
        self._loaded[i] = False
        self._dirty = True
        return World(spec, space=self.space, offset=tuple(self.offsets[i]))

    def _load(self, i: int) -> None:
        """World i's scene into the arrays (after its reset)."""
        slot = self.slots[i]
        world, spec, cfg = slot.world, slot.scene, slot.config
        names = world.names
        d, pad = len(names), self.pad
        rows = {name: k for k, name in enumerate(names)}
        self.arena[i] = (spec.arena.width, spec.arena.height)
        self.agent_row = pad.get("agent_row", (), np.int64)
        self.box_row = pad.get("box_row", (), np.int64)
        self.agent_row[i] = rows[slot.agent_name]
        self.box_row[i] = rows[slot.box_name] if slot.box_name is not None else self.agent_row[i]
        self.has_box[i] = slot.box_name is not None
        self.box_radius[i] = slot.box_radius()
        agent = spec.agent(slot.agent_name)
        self.agent_mass[i] = agent.mass
        self.mode.set_limits(i, agent.max_speed, agent.max_angular_speed, agent.radius)
        self.mode.reset(np.array([i]))
        self.max_speed = pad.get("max_speed", (), float, 1.0)
        self.max_omega = pad.get("max_omega", (), float, 1.0)
        self.max_speed[i], self.max_omega[i] = agent.max_speed, agent.max_angular_speed
        self._speed_limits = np.stack([self.max_speed, self.max_omega], axis=1)  # for _assemble, per step
        # bodies and static shapes as contact entities
        ents = []  # (body id, kind code, name, local index)
        for shape in world.shapes:
            name, kind, _ = world.shape_info(shape)
            code = KINDS.index(kind) if kind in KINDS else 4
            ents.append((shape.body.id, code, name))
        solid = sorted((e for e in ents if e[1] < 4), key=lambda e: (KIND_ORDER[KINDS[e[1]]], e[2]))
        rank = {e[2]: r for r, e in enumerate(solid)}
        e_n = len(ents)
        self.e_ids = pad.get("e_ids", (e_n,), np.uint64)
        self.e_kind = pad.get("e_kind", (e_n,), np.int64, 5)
        self.e_rank = pad.get("e_rank", (e_n,), np.int64)
        self.e_local = pad.get("e_local", (e_n,), np.int64, -1)
        self.e_count = pad.get("e_count", (), np.int64)
        self.e_ids[i] = 0
        self.e_kind[i] = 5
        for k, (bid, code, name) in enumerate(ents):
            self.e_ids[i, k], self.e_kind[i, k] = bid, code
            self.e_rank[i, k] = rank.get(name, 0)
            self.e_local[i, k] = rows.get(name, -1 - k)
        self.e_count[i] = e_n
        self.agent_ent = pad.get("agent_ent", (), np.int64)
        self.box_ent = pad.get("box_ent", (), np.int64, NO_BOX)
        self.agent_ent[i] = self.agent_row[i]
        self.box_ent[i] = self.box_row[i] if slot.box_name is not None else NO_BOX
        self.stamp = pad.get("stamp", (len(solid), len(solid)), np.int64, -100)
        self.stamp[i] = -100
        self.body_ids = pad.get("body_ids", (d,), np.uint64)
        self.n_bodies = pad.get("n_bodies", (), np.int64)
        self.body_ids[i] = 0
        self.body_ids[i, :d] = [world.body(name).id for name in names]
        self.n_bodies[i] = d
        self.ctl_ids = pad.get("ctl_ids", (), np.uint64)
        self.ctl_ids[i] = world.record(slot.agent_name).control.id
        # boxes: floor friction and energy
        if not hasattr(self, "_box_recs"):  # (a getattr default would build the N lists at every load)
            self._box_recs = [[] for _ in range(self.n)]
        self._box_recs[i] = [world.record(b.name) for b in spec.boxes]
        # floor zones (the last listed on top)
        zones = spec.floor.zones
        zv = max([len(z.polygon) for z in zones], default=1)
        self.zone_verts = pad.get("zone_verts", (max(len(zones), 1), zv, 2))
        self.zone_nv = pad.get("zone_nv", (max(len(zones), 1),), np.int64)
        self.zone_mu = pad.get("zone_mu", (max(len(zones), 1),))
        self.n_zones = pad.get("n_zones", (), np.int64)
        self.floor_mu = pad.get("floor_mu", ())
        for z, zone in enumerate(zones):
            poly = np.asarray(zone.polygon, dtype=float)
            self.zone_verts[i, z, : len(poly)] = poly
            self.zone_nv[i, z], self.zone_mu[i, z] = len(poly), zone.friction
        self.n_zones[i], self.floor_mu[i] = len(zones), spec.floor.friction
        if self._zone_names.shape[1] < len(zones) + 1:
            grown = np.full((self.n, len(zones) + 1), None, dtype=object)
            grown[:, : self._zone_names.shape[1]] = self._zone_names
            self._zone_names = grown
        self._zone_names[i, :] = None
        self._zone_names[i, : len(zones)] = [z.name for z in zones]  # index -1 (no zone) reads the last: None
        nb = len(spec.boxes)
        self.box_rows = pad.get("box_rows", (max(nb, 1),), np.int64)
        self.n_boxes = pad.get("n_boxes", (), np.int64)
        self.box_rows[i, :nb] = [rows[b.name] for b in spec.boxes]
        self.n_boxes[i] = nb
        self._load_goal(i)
        if self._box_names.shape[1] < nb + 1:
            grown = np.full((self.n, nb + 1), None, dtype=object)
            grown[:, : self._box_names.shape[1]] = self._box_names
            self._box_names = grown
        self._box_names[i, :] = None
        self._box_names[i, :nb] = [b.name for b in spec.boxes]
        self.orient_row = pad.get("orient_row", (), np.int64)
        self.orient_row[i] = rows[spec.goal.box_name(spec)] if self.has_angle[i] else self.box_row[i]
        self.box_size = pad.get("box_size", (2,))
        self.box_size[i] = spec.box(slot.box_name).size if slot.box_name is not None else (0.0, 0.0)
        self.diag = pad.get("diag", (), float, 1.0)
        self.diag[i] = slot.diagonal
        self.agent_radius = pad.get("agent_radius", ())
        self.agent_radius[i] = agent.radius
        if "boxes_in_agent" in self.parts and nb != self.n_boxes_obs:
            raise ValueError(f"{self.env_id}: a scene with {nb} boxes; the observation holds {self.n_boxes_obs}")
        # reward, termination
        self.weights[i] = dict(slot.weights)
        self.max_steps[i] = cfg.max_steps
        self.floor[i] = np.nan if cfg.reward_floor is None else cfg.reward_floor
        self.params_list[i] = cfg.reward_params
        # sensors
        layouts = [slot.sensors[k].layout if k in slot.sensors else None for k in self.sensor_keys]
        self.rays.load(i, world, layouts, names)
        if self.camera is not None:
            self.camera.load(i, spec, names, slot.agent_name)
        self._fresh[i] = True
        self._loaded[i] = True

    def _load_goal(self, i: int) -> None:
        """World i's goal into the arrays (at its reset, or when the goal moves: `move_goal`)."""
        slot, pad = self.slots[i], self.pad
        spec = slot.scene
        k = spec.goal.kernel(spec)
        self.goal_kind = pad.get("goal_kind", (), np.int64)
        self.goal_point = pad.get("goal_point", (2,))
        self.tol = pad.get("tol", (2,))
        self.has_angle = pad.get("has_angle", (), bool)
        self.goal_angle = pad.get("goal_angle", ())
        self.symmetric = pad.get("symmetric", (), bool)
        self.center = pad.get("center", (2,))
        self.radius = pad.get("radius", ())
        self.goal_kind[i] = k.code
        self.goal_point[i] = slot.goal_point()
        self.tol[i] = k.tolerance
        self.has_angle[i] = k.angle is not None
        self.goal_angle[i] = k.angle if self.has_angle[i] else 0.0
        self.symmetric[i] = bool(k.symmetric) if self.has_angle[i] else False
        self.center[i] = k.center
        self.radius[i] = k.radius
        region = np.asarray(k.region if k.region is not None else [(0.0, 0.0)], dtype=float)
        self.region = pad.get("region", (len(region), 2))
        self.region_nv = pad.get("region_nv", (), np.int64)
        self.region[i, : len(region)] = region
        self.region_nv[i] = len(region) if k.region is not None else 0
        nb = int(self.n_boxes[i])
        self.eligible = pad.get("eligible", (max(nb, 1),), bool)
        if k.eligible is not None:
            allowed = set(k.eligible)
            self.eligible[i] = False
            self.eligible[i, :nb] = [b.name in allowed for b in spec.boxes]
        target = spec.goal.target_square()
        tv = np.asarray(goals_target_polygon(target), dtype=float)
        self.t_verts = pad.get("t_verts", (len(tv), 2))
        self.t_norms = pad.get("t_norms", (len(tv), 2))
        self.t_nv = pad.get("t_nv", (), np.int64)
        self.has_target = pad.get("has_target", (), bool)
        self.has_target[i] = target is not None
        if target is not None:
            from boxpush2d.physics.raycast import edge_normals

            self.t_verts[i, : len(tv)] = tv
            self.t_norms[i, : len(tv)] = edge_normals(tv)
            self.t_nv[i] = len(tv)

    def move_goal(self, i: int, goal) -> None:
        """Moves world i's goal (the same box and agent) without touching its world: its arrays, its
        previous goal measures (so the next step's progress is measured to the new goal) and its
        observation. The animation slides a push goal along its leg with it."""
        slot = self.slots[i]
        if goal.box_name(slot.scene) != slot.box_name or goal.agent_name(slot.scene) != slot.agent_name:
            raise ValueError("move_goal keeps the episode's box and agent")
        slot.scene = slot.scene.model_copy(update={"goal": goal})
        self._load_goal(i)
        state = self._local_state(self._read())
        dist, phi, _, _ = self._measure(state, np.zeros(self.n, dtype=bool))
        self.prev.goal_distance[i], self.prev.orientation_error[i] = dist[i], phi[i]
        idx = np.array([i])
        self.obs[idx] = self._assemble(idx, state)
        if self.camera is not None:
            self.camera.render(idx, state)

    def _refresh(self) -> None:
        """After worlds came or went: pymunk.batch's record order, the contact entities, the boxes, the
        reward groups. Only what the fresh worlds changed is redone in Python; the rest is whole-batch
        array work, so that one world's reset does not cost in proportion to N."""
        fresh = np.flatnonzero(~self._loaded)
        for i in fresh:
            self._load(int(i))
        records, rec_of = record_index(self.space, self._buf)
        mask = np.arange(self.body_ids.shape[1])[None, :] < self.n_bodies[:, None]
        self.body_rec = np.zeros(self.body_ids.shape, dtype=np.int64)
        self.body_rec[mask] = rec_of(self.body_ids[mask])
        self.body_world, self.body_flat = np.nonzero(mask)
        self.body_flat_rec = self.body_rec[mask]
        self.agent_rec = self.body_rec[self._all, self.agent_row]
        self.ctl_rec = rec_of(self.ctl_ids)
        emask = np.arange(self.e_ids.shape[1])[None, :] < self.e_count[:, None]
        ids = self.e_ids[emask]
        eo = np.argsort(ids)
        self.ent_ids = ids[eo]
        self.ent_world = np.nonzero(emask)[0][eo]
        self.ent_kind = self.e_kind[emask][eo]
        self.ent_rank = self.e_rank[emask][eo]
        self.ent_local = self.e_local[emask][eo]
        self._refresh_boxes(fresh)
        self.box_rec = rec_of(self._box_body_ids)
        self.io.reserve_velocities(records)
        self.io.settle()  # pymunk's bookkeeping of the worlds that came and went
        if self.params is None:
            self.params = stack_params(self.params_list)
        else:
            restack_params(self.params, self.params_list, fresh)
        keys = [tuple(self.weights[i].items()) for i in fresh]
        if any(self._weight_keys[i] != key for i, key in zip(fresh, keys, strict=True)):
            for i, key in zip(fresh, keys, strict=True):
                self._weight_keys[i] = key
            self._regroup()
        self._targets = bool(self.has_target.any())
        tags = self.rays.tag_names[:-1]
        self._obstacle_tag = np.array([t in ("obstacle", "wall") for t in tags] + [False], dtype=bool)
        self._dirty = False

    def _refresh_boxes(self, fresh: np.ndarray) -> None:
        """The flat per-box arrays, world-major: the rows of the worlds that stayed are carried (a box's
        `mu` is live state, set by the floor zone it is on), the fresh worlds' rows are read anew."""
        keep = ~np.isin(self.box_world, fresh)
        new = [(i, r) for i in fresh for r in self._box_recs[i]]
        records = np.empty(len(new), dtype=object)
        records[:] = [r for _, r in new]
        world = np.concatenate([self.box_world[keep], np.array([i for i, _ in new], dtype=np.int64)])
        by_world = np.argsort(world, kind="stable")
        self.box_world = world[by_world]

        def merged(old, values, dtype):
            return np.concatenate([old[keep], np.array(values, dtype=dtype)])[by_world]

        self._box_body_ids = merged(self._box_body_ids, [r.body.id for _, r in new], np.uint64)
        self.box_mass = merged(self.box_mass, [r.mass for _, r in new], float)
        self.box_k = merged(self.box_k, [r.gyration for _, r in new], float)
        self.box_mu = merged(self.box_mu, [r.mu for _, r in new], float)
        self._box_list = np.concatenate([self._box_list[keep], records])[by_world]
        self._box_pivots = merged(self._box_pivots, [constraint_address(r.pivot) for _, r in new], np.uint64)
        self._box_gears = merged(self._box_gears, [constraint_address(r.gear) for _, r in new], np.uint64)

    def _regroup(self) -> None:
        """Worlds grouped by their reward weights, and each term's mask of worlds."""
        groups: dict[tuple, list[int]] = {}
        for i, key in enumerate(self._weight_keys):
            groups.setdefault(key, []).append(i)
        self._groups = [(dict(key), np.array(idx)) for key, idx in groups.items()]
        self._term_names = list(dict.fromkeys(name for w in self.weights for name in w))
        self.term_mask = {name: np.array([name in w for w in self.weights]) for name in self._term_names}
        self.term_everywhere = {name: bool(m.all()) for name, m in self.term_mask.items()}
        self._reads = frozenset().union(*(TERMS[name].reads for name in self._term_names))

    def _read(self) -> np.ndarray:
        """Every body's record in the Space, (records, 6) as pymunk.batch packs them (columns RX, RY,
        RA, then vx, vy, omega; global frame): a view, valid until the next read."""
        self._buf.clear()
        pb.get_space_bodies(self.space, STATE_FIELDS, self._buf)
        return np.frombuffer(self._buf.float_buf(), dtype=np.float64).reshape(-1, 6)

    def _local_state(self, rec: np.ndarray) -> np.ndarray:
        """(N, bodies, 6) of (x, y, angle, vx, vy, omega) in each world's own frame, rows in world.names order."""
        state = rec[self.body_rec][..., STATE_COLUMNS]
        state[..., 0] -= self.offsets[:, None, 0]
        state[..., 1] -= self.offsets[:, None, 1]
        return state

    def _snapshot(self, state: np.ndarray, dist: np.ndarray, phi: np.ndarray) -> Snapshot:
        a = state[self._all, self.agent_row]
        b = state[self._all, self.box_row]
        return Snapshot(agent=a[:, :3].copy(), agent_velocity=a[:, 3:6].copy(),
                        box=np.where(self.has_box[:, None], b[:, :3], 0.0), has_box=self.has_box.copy(),
                        goal_distance=dist, orientation_error=phi)  # fmt: skip

    def _measure(self, state: np.ndarray, touched: np.ndarray):
        n = self.n
        dist, phi, success, outside = np.zeros(n), np.zeros(n), np.zeros(n, dtype=bool), np.zeros(n, np.int64)
        goal_tests(state, self.agent_row, self.box_row, self.goal_kind, self.goal_point, self.tol[:, 0],
                   self.tol[:, 1], self.has_angle, self.goal_angle, self.symmetric, self.center, self.radius,
                   self.region, self.region_nv, self.eligible, self.n_boxes, self.box_rows, touched, dist, phi,
                   success, outside)  # fmt: skip
        return dist, phi, success, outside

    # --- reset ------------------------------------------------------------------------------
    def reset(self, idx, seeds=None, options=None) -> list[dict[str, Any]]:
        """Reset worlds idx (seeds: one per world or None); returns their reset infos."""
        idx = np.asarray(idx, dtype=np.int64).reshape(-1)
        infos = []
        for k, i in enumerate(idx):
            seed = None if seeds is None else seeds[k]
            _, info = self.slots[i].reset(seed=seed, options=options)
            infos.append(info)
            self.steps[i] = 0
            self.episode_return[i] = self.episode_collisions[i] = self.episode_energy[i] = self.targets[i] = 0
            self.time[i] = 0.0
        self._refresh()
        rec = self._read()
        state = self._local_state(rec)
        dist, phi, _, _ = self._measure(state, np.zeros(self.n, dtype=bool))
        snap = self._snapshot(state, dist, phi)
        if self.prev is None:
            self.prev = snap
        else:
            for f in Snapshot.__dataclass_fields__:
                getattr(self.prev, f)[idx] = getattr(snap, f)[idx]
        self._observe(idx, rec, state)
        return infos

    # --- step -------------------------------------------------------------------------------
    def step(self, actions, active: np.ndarray | None = None, checked: bool = False) -> dict[str, Any]:
        """One decision of every world (those not `active` are stepped by the Space but not
        scored: they are about to be reset). Returns arrays: reward, terminated, truncated, success
        and the rest of the step's measures (`infos` makes the per-world infos of them). `checked`:
        the actions are already `mode.check`'s (N, ...) array (the single env checks its own)."""
        if self._dirty:
            self._refresh()
        n = self.n
        active = self._ones if active is None else np.asarray(active, dtype=bool)
        if not (checked and len(actions) == n and active is self._ones):
            actions = self._checked(actions, active)
        decision_dt = self.dt * self.substeps
        fwd, left, omega = self.mode.command(actions, decision_dt)
        reads = self._reads
        nearest = self._nearest() if "nearest_obstacle" in reads else np.full(n, np.nan)
        touching = np.zeros(n, dtype=np.int64)
        collided, pushing, touched = (np.zeros(n, dtype=bool) for _ in range(3))
        began, agent_began = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
        impact, energy = np.zeros(n), np.zeros(n)
        ev_world, ev_kind, n_ev = np.zeros(64 * n, np.int64), np.zeros(64 * n, np.int64), np.zeros(1, np.int64)
        nb = len(self.box_world)
        changed = np.zeros(nb, dtype=bool)
        bad, rec = physics_decision(
            self.io.io, self.dt, self.substeps, self._tick, self._clock, self.physics_seconds, active, self.agent_rec,
            self.ctl_rec, fwd, left, omega, self.max_speed, self.max_omega, self.box_world, self.box_rec, self.offsets,
            self.zone_verts, self.zone_nv, self.zone_mu, self.n_zones, self.floor_mu, self.box_mu, self.box_mass,
            self.box_k, self._box_pivots, self._box_gears, changed, self.ent_ids, self.ent_world, self.ent_kind,
            self.ent_rank, self.ent_local, self.agent_ent, self.box_ent, self.agent_mass, self.stamp, touching,
            collided, pushing, began, agent_began, impact, ev_world, ev_kind, n_ev, self._targets, self.agent_radius,
            self.has_target, self.t_verts, self.t_norms, self.t_nv, touched, self.body_world, self.body_flat_rec,
            self.arena, energy,
        )  # fmt: skip
        self._tick += self.substeps
        for j in np.flatnonzero(changed) if changed.any() else ():  # boxes that crossed into another zone
            self._box_list[j].mu = self.box_mu[j]
        if bad >= 0:
            raise PhysicsGuardError("; ".join(self.slots[bad].world.problems()))
        everyone = active is self._ones
        for _ in range(self.substeps):  # as World.time adds up, one physics step at a time
            if everyone:
                self.time += self.dt
            else:
                self.time[active] += self.dt
        on = slice(None) if everyone else active  # every world stepped: no boolean masks to apply
        self.steps[on] += 1
        self.episode_collisions[on] += agent_began[on]
        self.episode_energy[on] += energy[on]
        state = self._local_state(rec)
        dist, phi, success, outside = self._measure(state, touched)
        self.targets[on] += touched[on]
        cur = self._snapshot(state, dist, phi)
        ctx = StepContext(prev=self.prev, cur=cur, dt=decision_dt, step=self.steps.copy(), params=self.params,
                          box_radius=self.box_radius, collided=collided, collisions_began=began,
                          agent_collisions_began=agent_began, episode_collisions=self.episode_collisions.copy(),
                          impact_speed=impact, pushing=pushing, energy=energy,
                          energy_cost=self.energy_norm.energy_cost(energy, pushing & active, "energy_cost" in reads),
                          episode_energy_cost=self.energy_norm.episode_energy_cost(
                              self.episode_energy, success & active, "episode_energy_cost" in reads),
                          success=success, target_reached=touched, action=self.mode.normalised(actions),
                          nearest_obstacle=nearest)  # fmt: skip
        reward, parts = self._reward(ctx)
        for f in Snapshot.__dataclass_fields__:
            getattr(self.prev, f)[on] = getattr(cur, f)[on]
        self.episode_return[on] += reward[on]
        with np.errstate(invalid="ignore"):
            terminated = success | (self.episode_return < self.floor)
        truncated = ~terminated & (self.steps >= self.max_steps)
        idx = self._all if everyone else np.flatnonzero(active)
        self._observe(idx, rec, state)
        self.last = {"reward": reward, "terminated": terminated & active, "truncated": truncated & active,
                     "success": success, "parts": parts, "touching": touching, "energy": energy,
                     "goal_distance": dist, "orientation_error": phi, "outside": outside, "state": state,
                     "events": (ev_world[: n_ev[0]], ev_kind[: n_ev[0]]), "active": active}  # fmt: skip
        return self.last

    def _checked(self, actions, active) -> np.ndarray:
        if active.all():
            return check_batch(self.mode.space, actions, self.n)
        a = np.array(actions)  # worlds about to be reset: their actions are ignored
        if a.shape[:1] == (self.n,):
            a[~active] = 0
        return check_batch(self.mode.space, a, self.n)

    def _reward(self, ctx: StepContext):
        if len(self._groups) == 1:
            return weighted_terms(self._groups[0][0], ctx)
        total = np.zeros(self.n)
        parts: dict[str, np.ndarray] = {}
        for weights, idx in self._groups:
            t, p = weighted_terms(weights, ctx)
            total[idx] = t[idx]
            for k, v in p.items():
                parts.setdefault(k, np.full(self.n, np.nan))[idx] = v[idx]
        return total, parts

    def _nearest(self) -> np.ndarray:
        """[m] from the agent's edge to the nearest obstacle or wall its rays saw at the last observation."""
        if "agent" not in self.sensor_keys:
            return np.full(self.n, math.inf)
        k = self.sensor_keys.index("agent")
        frac = self.rays.frac(k)
        tag = self.rays.tag_id[:, self.rays.ray_range(k)]
        hit = self._obstacle_tag[tag]
        length = self.rays.configs[k].ray_length
        near = np.where(hit, frac, np.inf).min(axis=1) * length
        return np.where(self.rays.slot_active[:, k], near, math.inf)

    # --- observation ------------------------------------------------------------------------
    def _observe(self, idx: np.ndarray, rec: np.ndarray, state: np.ndarray) -> None:
        if len(idx) == 0:
            return
        d = self.body_rec.shape[1]
        sel = slice(None) if len(idx) == self.n else idx  # (idx is sorted) views, not copies, for all worlds
        self.rays.pose[sel, :d] = rec[self.body_rec[sel]][..., STATE_COLUMNS[:3]]
        self.rays.cast(idx)
        fresh = self._fresh[idx]
        for k, key in enumerate(self.sensor_keys):
            hist = self.history[key]
            enc = self.rays.enc(k)[sel].reshape(len(idx), -1)
            if hist.shape[1] > 1:
                hist[idx, :-1] = hist[idx, 1:]
                hist[idx[fresh]] = enc[fresh, None, :]
            hist[sel, -1] = enc
        self._fresh[sel] = False
        self.obs[idx] = self._assemble(idx, state)
        if self.camera is not None:
            self.camera.render(idx, state)

    def _assemble(self, idx: np.ndarray, state: np.ndarray) -> np.ndarray:
        """The observation vectors of worlds idx: the geometric parts from `state`, the ray parts
        from the sensors' history as it stands."""
        values = np.empty((len(idx), self.obs.shape[1]))
        assemble(idx, self._codes, self._cols, state, self.agent_row, self.box_row, self.orient_row, self.box_rows,
                 self.n_boxes_obs if "boxes_in_agent" in self.parts else 0, self.goal_point, self.diag, self.arena,
                 self.box_size, self._speed_limits, self.goal_angle, self.symmetric,
                 self.has_angle, VELOCITY_BOUND, values)  # fmt: skip
        for key, sl in self._ray_parts:
            values[:, sl] = self.history[key][idx].reshape(len(idx), -1)
        return np.clip(values, self.low, self.high, out=values)

    def observations(self, copy: bool = True) -> np.ndarray | dict[str, np.ndarray]:
        """Every world's observation: the (N, dim) array, or with a camera a dict of (N, ...) arrays."""
        vector = self.obs.copy() if copy else self.obs
        if self.camera is None:
            return vector
        return observation_value(self.camera.images.copy() if copy else self.camera.images, vector)

    def observation_of(self, i: int) -> np.ndarray | dict[str, np.ndarray]:
        """World i's observation (a copy)."""
        if self.camera is None:
            return self.obs[i].copy()
        return observation_value(self.camera.images[i].copy(), self.obs[i].copy())

    def sync(self, idx=None) -> None:
        """Copy the arrays' state into the slots (world time, episode counters, the sensors' last
        rays) for readers of one env: the renderer, the episode recorder."""
        idx = self._all if idx is None else np.asarray(idx).reshape(-1)
        for i in idx:
            slot = self.slots[i]
            slot.world.time = float(self.time[i])
            slot.steps, slot.episode_return = int(self.steps[i]), float(self.episode_return[i])
            slot.episode_collisions, slot.episode_energy = (
                int(self.episode_collisions[i]),
                float(self.episode_energy[i]),
            )
            slot.targets = int(self.targets[i])
            for k, key in enumerate(self.sensor_keys):
                sensor = slot.sensors.get(key)
                if sensor is not None:
                    sensor.last_fractions = self.rays.frac(k)[i].copy()
                    sensor.last_tags = list(self.rays.tags(k)[i])

    # --- infos ------------------------------------------------------------------------------
    def capture(self) -> dict[str, Any]:
        """What the last step's infos are made of, kept as it was then (later steps and resets
        change the core's own arrays)."""
        last = self.last
        cap = {k: last[k] for k in ("parts", "success", "energy", "goal_distance", "orientation_error", "outside",
                                    "touching", "events")}  # fmt: skip
        cap.update(episode_energy=self.episode_energy.copy(), collisions=self.episode_collisions.copy(),
                   targets=self.targets.copy(), time=self.time.copy(), weights=list(self.weights),
                   outside_goal=self.goal_kind == BoxOutsideCircleGoal.code,
                   zone_names=self._zone_names, box_names=self._box_names)  # fmt: skip
        zone = np.full(self.n, -1, dtype=np.int64)
        if self.n_zones.max(initial=0) > 0:
            b = last["state"][self._all, self.box_row]
            zones_of(b, self.zone_verts, self.zone_nv, self.n_zones, zone)
            zone[~self.has_box] = -1
        cap["zone"] = zone
        return cap

    def info_arrays(self, cap: dict[str, Any]) -> dict[str, np.ndarray]:
        """Infos of every world, one (N,) array per key of BoxPushEnv's info (lists and names as
        object arrays); `reward/<name>` hold NaN where a world does not weigh that term."""
        n = self.n
        out: dict[str, np.ndarray] = {f"reward/{k}": v for k, v in cap["parts"].items()}
        out["is_success"] = cap["success"]
        began = np.empty(n, dtype=object)
        for i in range(n):
            began[i] = []
        ev_world, ev_kind = cap["events"]
        for i, code in zip(ev_world.tolist(), ev_kind.tolist(), strict=True):
            began[i].append(PAIR_KINDS[code])
        out["contacts_began"] = began
        touching = np.empty(n, dtype=object)
        for i, mask in enumerate(cap["touching"].tolist()):
            touching[i] = touching_list(mask)
        out["touching"] = touching
        for k in ("energy", "episode_energy", "goal_distance", "orientation_error", "collisions", "targets", "time"):
            out[k] = cap[k]
        out["zone"] = cap["zone_names"][self._all, cap["zone"]]
        out["box_outside"] = cap["box_names"][self._all, cap["outside"]]
        return out

    def info_of(self, cap: dict[str, Any], i: int) -> dict[str, Any]:
        """World i's info as the task's own step gives it (Python values)."""
        info: dict[str, Any] = {f"reward/{k}": float(cap["parts"][k][i]) for k in cap["weights"][i]}
        ev_world, ev_kind = cap["events"]
        info.update(
            is_success=bool(cap["success"][i]),
            contacts_began=[PAIR_KINDS[c] for w, c in zip(ev_world.tolist(), ev_kind.tolist(), strict=True) if w == i],
            touching=touching_list(int(cap["touching"][i])),
            energy=float(cap["energy"][i]),
            episode_energy=float(cap["episode_energy"][i]),
            goal_distance=float(cap["goal_distance"][i]),
            orientation_error=float(cap["orientation_error"][i]),
            collisions=int(cap["collisions"][i]),
            targets=int(cap["targets"][i]),
            time=float(cap["time"][i]),
            zone=cap["zone_names"][i, cap["zone"][i]],
        )
        if cap["outside_goal"][i]:
            info["box_outside"] = cap["box_names"][i, cap["outside"][i]]
        return info

    def close(self) -> None:
        for slot in self.slots:
            slot.close()


_TOUCHING: dict[int, list[str]] = {}


def touching_list(mask: int) -> list[str]:
    found = _TOUCHING.get(mask)
    if found is None:
        found = _TOUCHING[mask] = sorted(PAIR_KINDS[c] for c in range(16) if mask >> c & 1)
    return list(found)


def goals_target_polygon(target) -> list:
    if target is None:
        return [(0.0, 0.0)]
    from boxpush2d.scenes.geometry import target_polygon

    return [tuple(p) for p in target_polygon(target)]


__all__ = ["PAIR_KINDS", "Core", "assemble", "slot_class", "task_class"]
