"""The multi-agent push on the batched core: E worlds of K agents each, stepped, sensed, rewarded and
observed at once.

Description:
    The E worlds live in one shared pymunk Space, each offset in the plane (as boxpush2d.envs.core
    places its worlds). Agent k of world e is slot e·K + k of every per-agent array. Per physics
    step the core's compiled kernels drive every live agent's servo, look up the floor friction
    under every box and sum its work (boxpush2d.envs.kernels), one kernel here classifies the
    step's contacts per agent and per world, and body states and contacts are read and written with
    `pymunk.batch`. Per decision the goal measures, the group's and every agent's reward terms
    (boxpush2d.rewards, array functions over E group rows and E·K agent rows) and every agent's
    observation (the compiled ray kernel: one row per world, one sensor slot per agent) are array
    work over the whole batch. Scene drawing and world building at reset stay per world, each world
    with its own RNG.
    The semantics are those of the per-env implementation it replaced (tests/multi/oracle.py;
    tests/multi/test_multi_fixtures.py holds the core to its rollouts), documented in
    boxpush2d.multi.parallel.
Faces:
    boxpush2d.multi.parallel.MultiPushEnv (PettingZoo, E = 1) and boxpush2d.multi.vec.MultiAgentVecEnv
    (SB3, every agent of every world a slot).
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
import pymunk
import pymunk.batch as pb
from numba import njit

from boxpush2d.config import parse_model
from boxpush2d.envs.actions import make_action_mode
from boxpush2d.envs.core import (
    ARB_FIELDS,
    KINDS,
    PAIR_KINDS,
    STATE_COLUMNS,
    STATE_FIELDS,
    VEL_FIELDS,
    grid_cell,
    record_index,
    touching_list,
)
from boxpush2d.envs.kernels import guard_bodies, pair_began, physics_substep, solid_pair
from boxpush2d.errors import ConfigError, PhysicsGuardError
from boxpush2d.multi.scene import CollabParams, collab_scene
from boxpush2d.physics import RaySensor, World
from boxpush2d.physics.chipmunk import SpaceIO, constraint_address, read_arbiters, read_bodies
from boxpush2d.physics.contacts import KIND_ORDER
from boxpush2d.physics.raycast import RayBatch
from boxpush2d.physics.world import ITERATIONS, G
from boxpush2d.rewards import Snapshot, StepContext
from boxpush2d.rewards.compose import EnergyNormaliser, weighted_terms
from boxpush2d.rewards.context import stack_params
from boxpush2d.scenes import resolve
from boxpush2d.scenes.geometry import following
from boxpush2d.scenes.goals import BoxInRegionGoal
from boxpush2d.scenes.spec import SceneSpec

GENERATED = "push_collab"


@njit(cache=True)
def classify_agent_contacts(ids, count, impulse, ent_ids, ent_world, ent_kind, ent_rank, ent_slot, ent_box,
                            agent_mass, stamp, tick, touching, collided, pushing, began, impact, touched,
                            box_collided, box_began, ev_slot, ev_code, n_ev):  # fmt: skip
    """The step's contacts as the per-env multi-agent push read World's contact ledger: one contact per
    pair (ordered agent < box < obstacle < wall, then by name), begun when the pair did not touch in
    the previous step. A pair led by an agent counts for that agent (kinds touching, begun kinds,
    obstacle or wall collisions with their impact, pushing and the box touched); a box against an
    obstacle or wall counts for its world."""
    for k in range(count.shape[0]):
        if count[k] == 0:
            continue
        pa, pb_ = solid_pair(ent_ids, ent_kind, ent_rank, ids[k, 0], ids[k, 1])
        if pa < 0:
            continue
        i = ent_world[pa]
        new = pair_began(stamp, i, ent_rank[pa], ent_rank[pb_], tick)
        if new < 0:
            continue
        code = 4 * ent_kind[pa] + ent_kind[pb_]
        if ent_kind[pa] == 0:
            s = ent_slot[pa]
            touching[s] |= 1 << code
            if new and n_ev[0] < ev_slot.shape[0]:
                ev_slot[n_ev[0]] = s
                ev_code[n_ev[0]] = code
                n_ev[0] += 1
            if code == 2 or code == 3:
                collided[s] = True
                if new:
                    began[s] += 1
                    impact[s] += math.hypot(impulse[k, 0], impulse[k, 1]) / agent_mass[s]
            elif code == 1:
                pushing[s] = True
                touched[s, ent_box[pb_]] = True
        elif code == 6 or code == 7:
            box_collided[i] = True
            if new:
                box_began[i] += 1


@njit(cache=True)
def multi_physics_decision(io, dt, substeps, tick, clock, spent, live, agent_rec, ctl_rec, fwd, left, omega,
                           max_speed, max_omega, box_world, box_rec, offset, zone_verts, zone_nv, zone_mu, n_zones,
                           floor_mu, box_mu, box_mass, box_k, pivots, gears, zone_changed, ent_ids, ent_world, ent_kind,
                           ent_rank, ent_slot, ent_box, agent_mass, stamp, touching, collided, pushing, began, impact,
                           touched, box_collided, box_began, ev_slot, ev_code, n_ev, ev_start, body_world, body_rec,
                           worlds_on, arena, energy):  # fmt: skip
    """The physics steps of one decision of every world in one call: per step the core's
    `physics_substep` for every live agent and box, then the contacts per agent and the guard.
    `ev_start[s]` is where step s's begun contacts start in `ev_slot`. Returns (the first world whose
    guard failed (the steps stop there), -1 if none; the body records after the last step, a view
    valid until the next read)."""
    nb = box_world.shape[0]
    changed = np.zeros(nb, dtype=np.bool_)
    before = np.zeros((nb, 3))
    rec = read_bodies(io, 6)
    for s in range(substeps):
        ev_start[s] = n_ev[0]
        rec = physics_substep(io, dt, rec, live, agent_rec, ctl_rec, fwd, left, omega, max_speed, max_omega,
                              box_world, box_rec, offset, zone_verts, zone_nv, zone_mu, n_zones, floor_mu, box_mu,
                              box_mass, box_k, pivots, gears, zone_changed, changed, before, clock, spent,
                              energy)  # fmt: skip
        ints, floats = read_arbiters(io, 3, 2)
        classify_agent_contacts(ints[:, :2], ints[:, 2], floats, ent_ids, ent_world, ent_kind, ent_rank, ent_slot,
                                ent_box, agent_mass, stamp, tick + s + 1, touching, collided, pushing, began, impact,
                                touched, box_collided, box_began, ev_slot, ev_code, n_ev)  # fmt: skip
        bad = guard_bodies(rec, body_world, body_rec, worlds_on, offset, arena)
        if bad >= 0:
            return bad, rec
    ev_start[substeps] = n_ev[0]
    return -1, rec


def in_agent_frame(points: np.ndarray, agents: np.ndarray) -> np.ndarray:
    """(M, B, 2) points seen from each of M agents' (x, y, heading); points (M, B, 2)."""
    d = points - agents[:, None, :2]
    c, s = np.cos(agents[:, 2])[:, None], np.sin(agents[:, 2])[:, None]
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def region_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """[m] from each point (E, B, 2) to its world's polygon (E, V, 2) (0 inside; a repeated vertex pads)."""
    a, b = poly, following(poly, axis=1)
    ab = b - a
    length2 = np.maximum(np.einsum("evk,evk->ev", ab, ab), 1e-24)
    rel = points[:, :, None, :] - a[:, None]  # (E, B, V, 2)
    t = np.clip(np.einsum("ebvk,evk->ebv", rel, ab) / length2[:, None], 0.0, 1.0)
    near = a[:, None] + t[..., None] * ab[:, None]
    d = np.linalg.norm(points[:, :, None, :] - near, axis=-1).min(axis=2)
    x, y = points[..., 0][..., None], points[..., 1][..., None]
    x1, y1, x2, y2 = a[:, None, :, 0], a[:, None, :, 1], b[:, None, :, 0], b[:, None, :, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = ((y1 > y) != (y2 > y)) & (x < x1 + (y - y1) * (x2 - x1) / (y2 - y1))
    inside = np.logical_xor.reduce(cross, axis=2)
    return np.where(inside, 0.0, d)


class MultiCore:
    """E worlds of the multi-agent push (see the module docstring). `cfg` is a MultiConfig."""

    def __init__(self, cfg, n_worlds: int):
        if n_worlds < 1:
            raise ValueError(f"n_worlds must be at least 1, got {n_worlds}")
        self.config, self.e = cfg, n_worlds
        e = n_worlds
        self.rngs = [gymnasium.utils.seeding.np_random(None)[0] for _ in range(e)]
        spec = self.draw_scene(np.random.default_rng(0))  # the spaces: fixed by the scene's counts
        self.agent_names = [a.name for a in spec.agents]
        self.box_names = [b.name for b in spec.boxes]
        self.k, self.nb = k, nb = len(self.agent_names), len(self.box_names)
        n = e * k
        self.mode = make_action_mode(cfg.action_mode, 1.0, 1.0, 1.0, n=n)
        self.width = cfg.sensor.count * cfg.sensor.ray_width + 3 + 4 * nb + 2
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.iterations = ITERATIONS
        self.pitch: float | None = None
        self.grid = max(1, math.ceil(math.sqrt(e)))
        self.offsets = np.zeros((e, 2))
        self.arena = np.ones((e, 2))
        self.worlds: list[World | None] = [None] * e
        self.scenes: list[SceneSpec | None] = [None] * e
        self.sensors: list[list[RaySensor]] = [[] for _ in range(e)]
        self.rays = RayBatch(e, [cfg.sensor] * k)  # row: a world; slot k: agent k's rays
        # per agent slot
        self.live = np.zeros(n, dtype=bool)  # in its world (a retired agent has left it)
        self.playing = np.zeros(n, dtype=bool)  # in the episode (PettingZoo's `agents`)
        self.max_speed, self.max_omega = np.ones(n), np.ones(n)
        self.agent_mass, self.force = np.ones(n), np.ones(n)
        self.returns = np.zeros(n)
        self.episode_collisions = np.zeros(n, dtype=np.int64)
        self.agent_state = np.zeros((e, k, 6))
        self.energy_norm = EnergyNormaliser(n)
        self.params = stack_params([cfg.reward_params] * n)
        # per world
        self.box_state = np.zeros((e, nb, 6))
        self.box_distance = np.zeros((e, nb))
        self.delivered = np.zeros((e, nb), dtype=bool)
        self.need = np.zeros((e, nb))
        self.diag = np.ones(e)
        self.region = np.zeros((e, 1, 2))
        self.goal_centre = np.zeros((e, 2))  # the region's mean vertex (before padding)
        self.steps = np.zeros(e, dtype=np.int64)
        self.episode_energy = np.zeros(e)
        self.group_energy = EnergyNormaliser(e)
        self.group_params = stack_params([cfg.reward_params] * e)
        self.obs = np.zeros((n, self.width), dtype=np.float32)
        self._group_w, self._agent_w = dict(cfg.group_rewards), dict(cfg.agent_rewards)
        self._buf = pb.Buffer()
        self.io = SpaceIO(self.space, STATE_FIELDS, VEL_FIELDS, ARB_FIELDS)  # the compiled physics steps
        self._clock = np.zeros(2, dtype=np.int64)
        self.physics_seconds = np.zeros(1)  # [s] spent in Chipmunk's step, summed
        self._worlds_on = np.ones(e, dtype=bool)
        self._box_pivots, self._box_gears = np.zeros(e * nb, dtype=np.uint64), np.zeros(e * nb, dtype=np.uint64)
        self._tick = 10
        self._dirty = True
        self.stamp = np.full((e, 1, 1), -100, dtype=np.int64)
        self._ents: list[list[tuple[int, int, int, int, int]]] = [[] for _ in range(e)]
        self._box_recs: list[list] = [[] for _ in range(e)]
        self.zone_verts = np.zeros((e, 1, 1, 2))
        self.zone_nv = np.zeros((e, 1), dtype=np.int64)
        self.zone_mu = np.zeros((e, 1))
        self.n_zones = np.zeros(e, dtype=np.int64)
        self.floor_mu = np.zeros(e)
        self.box_mu = np.zeros(e * nb)
        self.box_world = np.repeat(np.arange(e), nb)
        self.box_mass, self.box_k = np.ones(e * nb), np.ones(e * nb)

    # --- scenes and worlds ------------------------------------------------------------------
    def draw_scene(self, rng: np.random.Generator) -> SceneSpec:
        cfg = self.config
        if cfg.scene == GENERATED:
            spec = collab_scene(rng, parse_model(CollabParams, cfg.scene_params, "scene_params"))
        else:
            spec = resolve(cfg.scene, rng, cfg.scene_params or None)
        if not isinstance(spec.goal, BoxInRegionGoal) or not spec.boxes:
            raise ConfigError([f"scene: '{spec.name}' has no boxes or no box_in_region goal; the multi-agent push "
                               "needs both (or use the generated 'push_collab')"])  # fmt: skip
        return spec

    def seed(self, i: int, seed: int) -> None:
        self.rngs[i], _ = gymnasium.utils.seeding.np_random(seed)

    def reset(self, i: int) -> None:
        """A new episode in world i, its scene drawn from the world's own RNG."""
        spec = self.draw_scene(self.rngs[i])
        if [a.name for a in spec.agents] != self.agent_names or [b.name for b in spec.boxes] != self.box_names:
            raise ConfigError(["scene: every scene of one env must have the same agents and boxes (the spaces "
                               f"were fixed by {self.agent_names} and {self.box_names})"])  # fmt: skip
        cfg, k = self.config, self.k
        self.pitch, self.offsets[i] = grid_cell(spec, self.pitch, i, self.grid)
        old = self.worlds[i]
        if old is not None:
            old.detach()
        world = self.worlds[i] = World(spec, space=self.space, offset=tuple(self.offsets[i]))
        self.scenes[i] = spec
        self.arena[i] = (spec.arena.width, spec.arena.height)
        self.sensors[i] = [RaySensor(cfg.sensor, world, a) for a in self.agent_names]
        sl = slice(i * k, (i + 1) * k)
        self.live[sl] = self.playing[sl] = True
        ag = [spec.agent(a) for a in self.agent_names]
        for j, a in enumerate(ag):
            self.mode.set_limits(i * k + j, a.max_speed, a.max_angular_speed, a.radius)
        self.mode.reset(np.arange(i * k, (i + 1) * k))
        self.max_speed[sl] = [a.max_speed for a in ag]
        self.max_omega[sl] = [a.max_angular_speed for a in ag]
        self.agent_mass[sl] = [a.mass for a in ag]
        self.force[sl] = [a.max_force for a in ag]
        region = np.asarray(spec.goal.polygon, dtype=float)
        if region.shape[0] > self.region.shape[1]:
            grown = np.repeat(self.region[:, -1:], region.shape[0], axis=1)
            grown[:, : self.region.shape[1]] = self.region
            self.region = grown
        self.region[i] = region[-1]  # a repeated last vertex pads: a zero-length edge
        self.region[i, : len(region)] = region
        self.goal_centre[i] = region.mean(axis=0)
        self.diag[i] = math.hypot(spec.arena.width, spec.arena.height)
        mu = spec.floor.friction  # zones change it on the way; the observation names the box's weight
        self.need[i] = [min(1.0, mu * b.mass * G / self.force[sl].sum()) for b in spec.boxes]
        self.delivered[i] = False
        self.steps[i] = 0
        for norm, rows in ((self.energy_norm, np.arange(i * k, (i + 1) * k)), (self.group_energy, np.array([i]))):
            norm.step_energy.reset(rows)
            norm.episode_energy.reset(rows)
        self.returns[sl] = 0.0
        self.episode_collisions[sl] = 0
        self.episode_energy[i] = 0.0
        self._load_contacts(i, world, spec)
        self._load_floor(i, world, spec)
        self._load_rays(i)
        self._dirty = True
        self._refresh()
        self._read_states(self._read(), np.array([i]))
        self.box_distance[i] = region_distance(self.box_state[i : i + 1, :, :2], self.region[i : i + 1])[0]
        self._observe(np.array([i]))

    def _load_contacts(self, i: int, world: World, spec: SceneSpec) -> None:
        """World i's shapes as contact entities: (body id, kind code, rank, agent slot, box index)."""
        ents = []
        for shape in world.shapes:
            name, kind, _ = world.shape_info(shape)
            ents.append((shape.body.id, KINDS.index(kind) if kind in KINDS else 4, name))
        solid = sorted((x for x in ents if x[1] < 4), key=lambda x: (KIND_ORDER[KINDS[x[1]]], x[2]))
        rank = {x[2]: r for r, x in enumerate(solid)}
        agents, boxes = {a: j for j, a in enumerate(self.agent_names)}, {b: j for j, b in enumerate(self.box_names)}
        self._ents[i] = [(bid, code, rank.get(name, 0), i * self.k + agents[name] if name in agents else -1,
                          boxes.get(name, -1)) for bid, code, name in ents]  # fmt: skip
        if len(solid) > self.stamp.shape[1]:  # grown, keeping the other worlds' pairs
            grown = np.full((self.e, len(solid), len(solid)), -100, dtype=np.int64)
            r = self.stamp.shape[1]
            grown[:, :r, :r] = self.stamp
            self.stamp = grown
        self.stamp[i] = -100

    def _load_floor(self, i: int, world: World, spec: SceneSpec) -> None:
        zones = spec.floor.zones
        nz, nv = max(len(zones), 1), max([len(z.polygon) for z in zones], default=1)
        if nz > self.zone_verts.shape[1] or nv > self.zone_verts.shape[2]:
            grown = np.zeros((self.e, max(nz, self.zone_verts.shape[1]), max(nv, self.zone_verts.shape[2]), 2))
            grown[:, : self.zone_verts.shape[1], : self.zone_verts.shape[2]] = self.zone_verts
            self.zone_verts = grown
            for name in ("zone_nv", "zone_mu"):
                old = getattr(self, name)
                new = np.zeros((self.e, grown.shape[1]), dtype=old.dtype)
                new[:, : old.shape[1]] = old
                setattr(self, name, new)
        for z, zone in enumerate(zones):
            poly = np.asarray(zone.polygon, dtype=float)
            self.zone_verts[i, z, : len(poly)] = poly
            self.zone_nv[i, z], self.zone_mu[i, z] = len(poly), zone.friction
        self.n_zones[i], self.floor_mu[i] = len(zones), spec.floor.friction
        recs = self._box_recs[i] = [world.record(b) for b in self.box_names]
        sl = slice(i * self.nb, (i + 1) * self.nb)
        self.box_mass[sl] = [r.mass for r in recs]
        self.box_k[sl] = [r.gyration for r in recs]
        self.box_mu[sl] = [r.mu for r in recs]
        self._box_pivots[sl] = [constraint_address(r.pivot) for r in recs]
        self._box_gears[sl] = [constraint_address(r.gear) for r in recs]

    def _live_bodies(self, i: int) -> list[str]:
        k = self.k
        return [a for j, a in enumerate(self.agent_names) if self.live[i * k + j]] + self.box_names

    def _load_rays(self, i: int) -> None:
        """World i's live bodies (a retired agent has left the Space) into its ray row."""
        k = self.k
        layouts = [s.layout if self.live[i * k + j] else None for j, s in enumerate(self.sensors[i])]
        self.rays.load(i, self.worlds[i], layouts, self._live_bodies(i))

    def retire(self, slots: np.ndarray) -> None:
        """Agents that leave their world: out of the Space, their rays off, their rows frozen."""
        for s in slots:
            i, j = divmod(int(s), self.k)
            self.worlds[i].remove(self.agent_names[j])
            self.live[s] = False
        for i in np.unique(np.asarray(slots) // self.k):
            self._load_rays(int(i))
        self._dirty = True

    def _refresh(self) -> None:
        """pymunk.batch's record order and the contact entities, after worlds or agents came or went."""
        records, rec_of = record_index(self.space, self._buf)
        loaded = [i for i in range(self.e) if self.worlds[i] is not None]
        k = self.k
        agent_ids = np.zeros(self.e * k, dtype=np.uint64)
        ctl_ids = np.zeros(self.e * k, dtype=np.uint64)
        box_ids = np.zeros(self.e * self.nb, dtype=np.uint64)
        for i in loaded:
            w = self.worlds[i]
            for j, a in enumerate(self.agent_names):
                r = w.record(a)
                agent_ids[i * k + j], ctl_ids[i * k + j] = r.body.id, r.control.id
            box_ids[i * self.nb : (i + 1) * self.nb] = [w.body(b).id for b in self.box_names]
        self.agent_rec = rec_of(agent_ids)
        self.ctl_rec = rec_of(ctl_ids)
        self.box_rec = rec_of(box_ids)
        # the guard's bodies: live agents and boxes
        live_agents = np.flatnonzero(self.live & (self.agent_rec >= 0))
        self.body_world = np.concatenate([live_agents // k, self.box_world]).astype(np.int64)
        self.body_flat_rec = np.concatenate([self.agent_rec[live_agents], self.box_rec]).astype(np.int64)
        ents = np.array([x for i in loaded for x in self._ents[i]], dtype=np.int64).reshape(-1, 5)
        worlds = np.array([i for i in loaded for _ in self._ents[i]], dtype=np.int64)
        ids = ents[:, 0].astype(np.uint64)
        eo = np.argsort(ids)
        self.ent_ids, self.ent_world = ids[eo], worlds[eo]
        self.ent_kind, self.ent_rank = ents[eo, 1], ents[eo, 2]
        self.ent_slot, self.ent_box = ents[eo, 3], ents[eo, 4]
        self.io.reserve_velocities(records)
        self.io.settle()  # pymunk's bookkeeping of the worlds and agents that came and went
        self._dirty = False

    def _read(self) -> np.ndarray:
        self._buf.clear()
        pb.get_space_bodies(self.space, STATE_FIELDS, self._buf)
        return np.frombuffer(self._buf.float_buf(), dtype=np.float64).reshape(-1, 6)

    def _read_states(self, rec: np.ndarray, worlds: np.ndarray | None = None) -> None:
        """Live agents' and boxes' states in their worlds' frames (a retired agent's row keeps its last)."""
        k, nb = self.k, self.nb
        live = self.live.reshape(self.e, k)
        worlds = np.arange(self.e) if worlds is None else worlds
        a = rec[self.agent_rec.reshape(self.e, k)[worlds]][..., STATE_COLUMNS]
        b = rec[self.box_rec.reshape(self.e, nb)[worlds]][..., STATE_COLUMNS]
        for s in (a, b):
            s[..., 0] -= self.offsets[worlds, None, 0]
            s[..., 1] -= self.offsets[worlds, None, 1]
        keep = live[worlds][..., None]
        self.agent_state[worlds] = np.where(keep, a, self.agent_state[worlds])
        self.box_state[worlds] = b

    # --- step -------------------------------------------------------------------------------
    def step(self, actions: np.ndarray) -> dict[str, Any]:
        """One decision of every world: `actions` (E·K, ...) checked by the action mode; the rows of
        agents not playing are ignored. Returns per-agent and per-world arrays (see the faces)."""
        if self._dirty:
            self._refresh()
        cfg, e, k, nb = self.config, self.e, self.k, self.nb
        n = e * k
        dt, decision_dt = cfg.physics_dt, cfg.physics_dt * cfg.decision_period
        fwd, left, omega = self.mode.command(actions, decision_dt)
        prev_agents, prev_vel = self.agent_state[..., :3].copy(), self.agent_state[..., 3:].copy()
        prev_boxes = self.box_state[..., :3].copy()
        d = np.linalg.norm(prev_agents[:, :, None, :2] - prev_boxes[:, None, :, :2], axis=-1)
        d[np.broadcast_to(self.delivered[:, None, :], d.shape)] = np.inf
        target = d.argmin(axis=2)  # (E, K): each agent's nearest undelivered box
        open_before = ~self.delivered
        touching = np.zeros(n, dtype=np.int64)
        collided, pushing = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
        began, impact = np.zeros(n, dtype=np.int64), np.zeros(n)
        touched = np.zeros((n, nb), dtype=bool)
        box_collided, box_began = np.zeros(e, dtype=bool), np.zeros(e, dtype=np.int64)
        energy = np.zeros(e)
        cap = 64 * n * cfg.decision_period
        ev_slot, ev_code, n_ev = np.zeros(cap, np.int64), np.zeros(cap, np.int64), np.zeros(1, np.int64)
        ev_start = np.zeros(cfg.decision_period + 1, np.int64)
        changed = np.zeros(e * nb, dtype=bool)
        live = self.live
        bad, rec = multi_physics_decision(
            self.io.io, dt, cfg.decision_period, self._tick, self._clock, self.physics_seconds, live, self.agent_rec,
            self.ctl_rec, fwd, left, omega, self.max_speed, self.max_omega, self.box_world, self.box_rec, self.offsets,
            self.zone_verts, self.zone_nv, self.zone_mu, self.n_zones, self.floor_mu, self.box_mu, self.box_mass,
            self.box_k, self._box_pivots, self._box_gears, changed, self.ent_ids, self.ent_world, self.ent_kind,
            self.ent_rank, self.ent_slot, self.ent_box, self.agent_mass, self.stamp, touching, collided, pushing,
            began, impact, touched, box_collided, box_began, ev_slot, ev_code, n_ev, ev_start, self.body_world,
            self.body_flat_rec, self._worlds_on, self.arena, energy,
        )  # fmt: skip
        self._tick += cfg.decision_period
        for j in np.flatnonzero(changed) if changed.any() else ():  # boxes that crossed into another zone
            self._box_recs[j // nb][j % nb].mu = self.box_mu[j]
        if bad >= 0:
            raise PhysicsGuardError("; ".join(self.worlds[bad].problems()))
        for w in self.worlds:
            for _ in range(cfg.decision_period):  # as World.step adds up its clock
                w.time += dt
            w.steps += cfg.decision_period
        self.steps += 1
        self._read_states(rec)
        prev_dist = self.box_distance
        self.box_distance = region_distance(self.box_state[..., :2], self.region)
        new = (self.box_distance == 0.0) & ~self.delivered
        self.delivered |= new
        self.episode_collisions += began
        self.episode_energy += energy
        all_done = self.delivered.all(axis=1)
        # the agents' context: one row per agent slot, the world's goal measures on each
        agents_now = self.agent_state[..., :3].copy()
        vel_now = self.agent_state[..., 3:].copy()
        rows = np.arange(e)[:, None]

        def snapshot(agents, velocities, boxes, dist) -> Snapshot:
            open_dist = np.where(open_before, dist, 0.0).sum(axis=1)
            return Snapshot(agent=agents.reshape(n, 3), agent_velocity=velocities.reshape(n, 3),
                            box=boxes[rows, target].reshape(n, 3), has_box=np.repeat(open_before.any(axis=1), k),
                            goal_distance=np.repeat(open_dist, k), orientation_error=np.zeros(n))  # fmt: skip

        prev = snapshot(prev_agents, prev_vel, prev_boxes, prev_dist)
        cur = snapshot(agents_now, vel_now, self.box_state[..., :3], self.box_distance)
        e_agents = np.repeat(energy, k)
        action = self.mode.normalised(actions)
        success = np.repeat(new.any(axis=1), k)
        step = np.repeat(self.steps, k)
        ctx = StepContext(prev=prev, cur=cur, dt=decision_dt, step=step, params=self.params, box_radius=np.ones(n),
                          collided=collided, collisions_began=began, agent_collisions_began=began,
                          episode_collisions=self.episode_collisions.copy(), impact_speed=impact, pushing=pushing,
                          energy=e_agents, energy_cost=self.energy_norm.energy_cost(e_agents, pushing),
                          episode_energy_cost=np.zeros(n), success=success, target_reached=np.zeros(n, dtype=bool),
                          action=action)  # fmt: skip
        gctx = self._group_context(ctx, prev_boxes, box_collided, box_began, open_before, energy)
        group, group_parts = weighted_terms(self._group_w, gctx)
        own, own_parts = weighted_terms(self._agent_w, ctx)
        reward = np.repeat(group, k) + own
        self.returns += np.where(live, reward, 0.0)
        retired = np.zeros(n, dtype=bool)
        if cfg.retire == "delivered":
            delivered_by = (touched.reshape(e, k, nb) & new[:, None, :]).any(axis=2).reshape(n)
            retired = live & delivered_by & ~np.repeat(all_done, k)
        truncated = np.repeat((self.steps >= cfg.max_steps) & ~all_done, k)
        terminated = np.repeat(all_done, k) | retired
        self._observe(np.arange(e))
        events = [[] for _ in range(n)]
        for a, b in zip(ev_start[:-1].tolist(), ev_start[1:].tolist(), strict=True):  # per physics step, in order
            for s, code in zip(ev_slot[a:b].tolist(), ev_code[a:b].tolist(), strict=True):
                events[s].append(PAIR_KINDS[code])
        out = {"reward": reward, "terminated": terminated & self.playing, "truncated": truncated & self.playing,
               "playing": self.playing.copy(), "group_parts": group_parts, "agent_parts": own_parts,
               "pushing": pushing, "touching": touching, "began": events, "energy": energy,
               "delivered": self.delivered.sum(axis=1), "all_done": all_done, "retired": retired,
               "returns": self.returns.copy(), "collisions": self.episode_collisions.copy()}  # fmt: skip
        if retired.any():
            self.retire(np.flatnonzero(retired))
        self.playing &= ~(terminated | truncated)
        return out

    def infos(self, out: dict[str, Any], slots: np.ndarray) -> list[dict[str, Any]]:
        """The info of each agent slot in `slots` after `step` gave `out`: every weighted term as
        `reward/group/<term>` and `reward/agent/<term>`, and the decision's measures."""
        k = self.k
        group = {f"reward/group/{t}": np.repeat(v, k).tolist() for t, v in out["group_parts"].items()}
        own = {f"reward/agent/{t}": v.tolist() for t, v in out["agent_parts"].items()}
        terms = {**group, **own}
        pushing, touching = out["pushing"].tolist(), out["touching"].tolist()
        delivered, energy, done = out["delivered"].tolist(), out["energy"].tolist(), out["all_done"].tolist()
        collisions, returns = out["collisions"].tolist(), out["returns"].tolist()
        infos = []
        for s in np.asarray(slots).tolist():
            i = s // k
            info = {t: v[s] for t, v in terms.items()}
            info.update(delivered=delivered[i], boxes=self.nb, pushing=pushing[s], collisions=collisions[s],
                        episode_return=returns[s], is_success=done[i], energy=energy[i],
                        contacts_began=list(out["began"][s]), touching=touching_list(touching[s]))  # fmt: skip
            infos.append(info)
        return infos

    def _group_context(self, ctx: StepContext, prev_boxes: np.ndarray, box_collided: np.ndarray,
                       box_began: np.ndarray, open_boxes: np.ndarray, energy: np.ndarray) -> StepContext:  # fmt: skip
        """The group's measures, one row per world: the live agents' mean pose, velocity and action, the
        first open box, the boxes' summed distance to the goal, a collision when a box meets an
        obstacle or wall, pushing when any agent pushes."""
        e, k = self.e, self.k
        live = self.live.reshape(e, k)
        count = live.sum(axis=1)[:, None]

        def mean(x):  # (E·K, c) -> (E, c) over live agents
            x = x.reshape(e, k, -1)
            return np.where(live[..., None], x, 0.0).sum(axis=1) / count

        first = np.where(open_boxes.any(axis=1), open_boxes.argmax(axis=1), 0)

        def snap(s: Snapshot, boxes: np.ndarray) -> Snapshot:
            return Snapshot(agent=mean(s.agent), agent_velocity=mean(s.agent_velocity),
                            box=boxes[np.arange(e), first], has_box=s.has_box[::k],
                            goal_distance=s.goal_distance[::k], orientation_error=s.orientation_error[::k])  # fmt: skip

        per = lambda x: x.reshape(e, k)  # noqa: E731
        push_any = per(ctx.pushing).any(axis=1)
        return StepContext(prev=snap(ctx.prev, prev_boxes), cur=snap(ctx.cur, self.box_state[..., :3]), dt=ctx.dt,
                           step=ctx.step[::k], params=self.group_params, box_radius=np.ones(e),
                           collided=box_collided, collisions_began=box_began + per(ctx.collisions_began).sum(axis=1),
                           agent_collisions_began=per(ctx.agent_collisions_began).sum(axis=1),
                           episode_collisions=per(ctx.episode_collisions).sum(axis=1),
                           impact_speed=per(ctx.impact_speed).sum(axis=1), pushing=push_any, energy=energy,
                           energy_cost=self.group_energy.energy_cost(energy, push_any),
                           episode_energy_cost=np.zeros(e), success=ctx.success[::k],
                           target_reached=np.zeros(e, dtype=bool), action=mean(ctx.action))  # fmt: skip

    # --- observation ------------------------------------------------------------------------
    def _observe(self, worlds: np.ndarray) -> None:
        """Every agent's observation in `worlds` (see boxpush2d.multi.parallel), into `obs`."""
        k, nb = self.k, self.nb
        # ray poses in the Space's frame, rows as the ray rows list the bodies: live agents, then boxes
        pose = np.concatenate([self.agent_state[worlds, :, :3], self.box_state[worlds, :, :3]], axis=1)
        pose[..., :2] += self.offsets[worlds, None, :]
        live = self.live.reshape(self.e, k)[worlds]
        if live.all():
            self.rays.pose[worlds, : k + nb] = pose
        else:
            for r, i in enumerate(worlds):
                keep = np.concatenate([live[r], np.ones(nb, dtype=bool)])
                self.rays.pose[i, : int(keep.sum())] = pose[r, keep]
        self.rays.cast(worlds)
        m = len(worlds)
        a = self.agent_state[worlds].reshape(m * k, 6)
        slots = (worlds[:, None] * k + np.arange(k)).ravel()
        c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
        ms, mo = self.max_speed[slots], self.max_omega[slots]
        vel = np.stack([(c * a[:, 3] + s * a[:, 4]) / ms, (-s * a[:, 3] + c * a[:, 4]) / ms, a[:, 5] / mo], axis=1)
        diag = np.repeat(self.diag[worlds], k)[:, None, None]
        boxes_xy = np.repeat(self.box_state[worlds][..., :2], k, axis=0)
        rel = in_agent_frame(boxes_xy, a) / diag
        flags = np.repeat(np.stack([self.delivered[worlds], self.need[worlds]], axis=2).astype(float), k, axis=0)
        boxes = np.concatenate([rel, flags], axis=2)
        centre = np.repeat(self.goal_centre[worlds], k, axis=0)
        goal = in_agent_frame(centre[:, None, :], a)[:, 0] / diag[:, 0]
        rays = np.stack([self.rays.enc(j)[worlds].reshape(m, -1) for j in range(k)], axis=1).reshape(m * k, -1)
        out = np.concatenate([rays, vel, boxes.reshape(m * k, -1), goal], axis=1)
        out[~self.live[slots]] = 0.0
        self.obs[slots] = np.clip(out, -1.0, 1.0)

    def state(self, i: int) -> np.ndarray:
        """World i's state for a centralised critic: every agent's and box's pose and velocity, flat."""
        return np.concatenate([self.agent_state[i].ravel(), self.box_state[i].ravel(),
                               self.delivered[i]]).astype(np.float32)  # fmt: skip

    def close(self) -> None:
        for i, w in enumerate(self.worlds):
            if w is not None:
                w.detach()
            self.worlds[i] = None


__all__ = ["GENERATED", "MultiCore", "classify_agent_contacts", "region_distance"]
