"""Compiled ray casting: every ray of every sensor of many worlds in one numba call, the one ray
caster of the envs. What it casts is a public `RayLayout` per body (boxpush2d.physics.raylayout:
angles, edge offsets, length, cast radius, detectable tags, filter).

The kernel reproduces, shape by shape, what pymunk 7 (Munk2D) does in
`Space.segment_query_first(start, end, radius, filter)`, so that its encodings agree with
:meth:`boxpush2d.physics.RaySensor.cast` (the reference) to rounding:

- a shape is skipped when the layout's filter rejects it: the owner's own group, or a category
  outside the layout's mask (sensor shapes, targets and goal markers, are in the mask only when
  the layout detects their tag, `raylayout.ray_mask`);
- a ray whose start lies within `cast_radius` of a shape (inside it included) hits it at alpha 0;
- otherwise a polygon is hit at the first face the swept circle touches (faces nearly parallel to
  the ray, |a·n - b·n| < 1e-5, are skipped as pymunk does) or, for a thick cast, at the first
  bevelled corner; a circle at the first contact of the two circles;
- the first hit of all with alpha < 1 wins (a hit at exactly alpha 1 is a miss); static shapes are
  tried before moving bodies and a tie keeps the first found. A shape whose bounding box, grown
  by the radius, the ray enters at or after the best alpha so far is skipped untested (it cannot
  hold an earlier contact), which is what keeps the kernel at about 0.1 us a ray.

Measured against pymunk 7.4: thick casts are not culled by pymunk's bounding-box tree (a swept
circle grazing a shape whose box the centre line misses still hits it), so the exact swept-circle
test above agrees with it; tests/physics/test_raycast.py checks every family with random poses.

Static geometry (walls, obstacles, targets, goal markers) is read from the world's own pymunk
shapes once per scene; moving bodies (agents as circles, boxes as oriented polygons) are placed
each cast from their poses, so that the caller reads every body state in one batch.

Per ray the output is RaySensor's ML-Agents encoding: a one-hot of the detectable tag hit, a miss
flag and the hit fraction (1.0 on a miss).

The first call compiles the kernels (a few seconds); `cache=True` keeps the machine code in
`__pycache__`, so later processes load it in well under a second.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pymunk
import pymunk.batch
from numba import njit

from boxpush2d.physics.raylayout import RayLayout, tag_columns
from boxpush2d.physics.sensors import RaySensor, RaySensorConfig
from boxpush2d.physics.world import World
from boxpush2d.scenes.geometry import preceding

NO_HIT = 2.0  # alpha of a shape the ray misses (any value > 1)
PARALLEL_EPS = 1e-5  # pymunk skips a face when |a·n - b·n| is below this ("10e-6" in cpPolyShape.c)
DBL_MIN = 2.2250738585072014e-308  # cpvnormalize adds CPFLOAT_MIN to the length

KIND_NONE, KIND_POLY, KIND_CIRCLE = 0, 1, 2


# --------------------------------------------------------------------------------------------
# Kernels
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def _circle_sweep(cx, cy, r1, ax, ay, bx, by, r2):
    """Chipmunk's CircleSegmentQuery: alpha of the first contact, NO_HIT if none in [0, 1]."""
    dax = ax - cx
    day = ay - cy
    dbx = bx - cx
    dby = by - cy
    rsum = r1 + r2
    daa = dax * dax + day * day
    dab = dax * dbx + day * dby
    dbb = dbx * dbx + dby * dby
    qa = daa - 2.0 * dab + dbb
    qb = dab - daa
    det = qb * qb - qa * (daa - rsum * rsum)
    if det >= 0.0:
        t = (-qb - math.sqrt(det)) / qa
        if 0.0 <= t <= 1.0:
            return t
    return NO_HIT


@njit(cache=True, inline="always")
def poly_distance(verts, norms, n, px, py):
    """Signed distance from a point to a convex polygon's boundary (negative inside)."""
    v0x = verts[n - 1, 0]
    v0y = verts[n - 1, 1]
    min_d = np.inf
    outside = False
    for i in range(n):
        v1x = verts[i, 0]
        v1y = verts[i, 1]
        if norms[i, 0] * (px - v1x) + norms[i, 1] * (py - v1y) > 0.0:
            outside = True
        dx = v0x - v1x
        dy = v0y - v1y
        t = (dx * (px - v1x) + dy * (py - v1y)) / (dx * dx + dy * dy)
        t = min(max(t, 0.0), 1.0)
        cx = v1x + dx * t
        cy = v1y + dy * t
        d = math.sqrt((px - cx) * (px - cx) + (py - cy) * (py - cy))
        if d < min_d:
            min_d = d
        v0x = v1x
        v0y = v1y
    return min_d if outside else -min_d


@njit(cache=True, inline="always")
def _poly_sweep(verts, norms, n, ax, ay, bx, by, r2):
    """Chipmunk's cpPolyShapeSegmentQuery for a polygon of radius 0."""
    alpha = 1.0
    hit = False
    for i in range(n):
        nx = norms[i, 0]
        ny = norms[i, 1]
        an = ax * nx + ay * ny
        d = an - (verts[i, 0] * nx + verts[i, 1] * ny) - r2
        if d < 0.0:
            continue
        bn = bx * nx + by * ny
        if -PARALLEL_EPS < an - bn < PARALLEL_EPS:
            continue
        t = d / (an - bn)
        if t < 0.0 or t > 1.0:
            continue
        px = ax * (1.0 - t) + bx * t
        py = ay * (1.0 - t) + by * t
        dt = nx * py - ny * px
        j = i - 1 if i > 0 else n - 1
        dt_min = nx * verts[j, 1] - ny * verts[j, 0]
        dt_max = nx * verts[i, 1] - ny * verts[i, 0]
        if dt_min <= dt <= dt_max:
            hit = True
            alpha = t
    if r2 > 0.0:
        for i in range(n):
            t = _circle_sweep(verts[i, 0], verts[i, 1], 0.0, ax, ay, bx, by, r2)
            if t < alpha:
                hit = True
                alpha = t
    return alpha if hit else NO_HIT


@njit(cache=True, inline="always")
def _shape_sweep(kind, nv, verts, norms, circ, bb, ax, ay, bx, by, r2):
    """Chipmunk's cpShapeSegmentQuery: a start within r2 of the shape hits at alpha 0."""
    if kind == KIND_POLY:
        near = bb[0] - r2 <= ax <= bb[2] + r2 and bb[1] - r2 <= ay <= bb[3] + r2
        if near and poly_distance(verts, norms, nv, ax, ay) <= r2:
            return 0.0
        return _poly_sweep(verts, norms, nv, ax, ay, bx, by, r2)
    cx = circ[0]
    cy = circ[1]
    r1 = circ[2]
    if math.sqrt((ax - cx) * (ax - cx) + (ay - cy) * (ay - cy)) - r1 <= r2:
        return 0.0
    return _circle_sweep(cx, cy, r1, ax, ay, bx, by, r2)


@njit(cache=True, inline="always")
def _slab(a, inv, lo, hi):
    """Ray parameters [t0, t1] inside the slab lo <= x <= hi along one axis; (inf, -inf) for a ray
    parallel to the slab and outside it, so that the caller's t_in > t_out rejects the box."""
    if inv == np.inf:
        if a < lo or a > hi:
            return np.inf, -np.inf
        return -np.inf, np.inf
    u = (lo - a) * inv
    v = (hi - a) * inv
    return min(u, v), max(u, v)


@njit(cache=True)
def _place_bodies(e, pose, dyn_base, dyn_count, dyn_kind, dyn_nv, loc_verts, loc_norms, dyn_radius,
                  kind, nv, verts, norms, circ, bb):  # fmt: skip
    """Move env e's bodies' shapes to their poses (x, y, angle) as pymunk's body transform does."""
    for d in range(dyn_count[e]):
        s = dyn_base + d
        x = pose[e, d, 0]
        y = pose[e, d, 1]
        c = math.cos(pose[e, d, 2])
        sn = math.sin(pose[e, d, 2])
        kind[e, s] = dyn_kind[e, d]
        if dyn_kind[e, d] == KIND_CIRCLE:
            r = dyn_radius[e, d]
            circ[e, s, 0] = x
            circ[e, s, 1] = y
            circ[e, s, 2] = r
            bb[e, s, 0] = x - r
            bb[e, s, 1] = y - r
            bb[e, s, 2] = x + r
            bb[e, s, 3] = y + r
            continue
        m = dyn_nv[e, d]
        nv[e, s] = m
        bb[e, s, 0] = np.inf
        bb[e, s, 1] = np.inf
        bb[e, s, 2] = -np.inf
        bb[e, s, 3] = -np.inf
        for i in range(m):
            lx = loc_verts[e, d, i, 0]
            ly = loc_verts[e, d, i, 1]
            vx = c * lx - sn * ly + x
            vy = sn * lx + c * ly + y
            verts[e, s, i, 0] = vx
            verts[e, s, i, 1] = vy
            bb[e, s, 0] = min(bb[e, s, 0], vx)
            bb[e, s, 1] = min(bb[e, s, 1], vy)
            bb[e, s, 2] = max(bb[e, s, 2], vx)
            bb[e, s, 3] = max(bb[e, s, 3], vy)
            lx = loc_norms[e, d, i, 0]
            ly = loc_norms[e, d, i, 1]
            norms[e, s, i, 0] = c * lx - sn * ly
            norms[e, s, i, 1] = sn * lx + c * ly


@njit(cache=True)
def sense(envs, pose,
          n_static, dyn_base, dyn_count, kind, cat, grp, smask, tag, nv, verts, norms, circ, bb,
          dyn_kind, dyn_nv, loc_verts, loc_norms, dyn_radius,
          ray_slot, ray_angle, ray_col, slot_length, slot_radius, slot_width, slot_tag_col,
          slot_active, slot_owner, slot_group, slot_mask, offsets,
          out_enc, out_frac, out_tag):  # fmt: skip
    """Place the bodies of each env in `envs` at `pose` and cast every ray of its active sensors.

    Ray r belongs to sensor slot ray_slot[r], points ray_angle[r] off its owner's heading and
    starts offsets[e, r] from the owner's centre (its edge); its encoding (one-hot of the tag,
    miss flag, fraction) goes to out_enc[e, ray_col[r]: ray_col[r] + width], its fraction to
    out_frac[e, r] and the global tag id of its hit (-1: a miss) to out_tag[e, r]. slot_tag_col[k, t]
    is the one-hot column of tag id t for slot k (-1: not detectable).
    """
    for k in range(envs.shape[0]):
        e = envs[k]
        _place_bodies(e, pose, dyn_base, dyn_count, dyn_kind, dyn_nv, loc_verts, loc_norms, dyn_radius,
                      kind, nv, verts, norms, circ, bb)  # fmt: skip
        for r in range(ray_slot.shape[0]):
            j = ray_slot[r]
            if not slot_active[e, j]:
                continue
            o = slot_owner[e, j]
            heading = pose[e, o, 2]
            dx = math.cos(heading + ray_angle[r])
            dy = math.sin(heading + ray_angle[r])
            ax = pose[e, o, 0] + offsets[e, r] * dx
            ay = pose[e, o, 1] + offsets[e, r] * dy
            length = slot_length[j]
            bx = ax + length * dx
            by = ay + length * dy
            radius = slot_radius[j]
            q_group = slot_group[e, j]
            q_mask = slot_mask[e, j]
            # Slab test of the centre line against each shape's box grown by the radius: the swept circle
            # cannot touch a shape before the centre enters that box, so a box entered at or after the
            # best alpha so far holds no better hit.
            inv_x = 1.0 / (bx - ax) if bx != ax else np.inf
            inv_y = 1.0 / (by - ay) if by != ay else np.inf
            best = 1.0
            best_tag = -1
            last = dyn_base + dyn_count[e]
            s = 0
            while s < last:
                # static shapes first, then the moving bodies; with the static slots exactly full the
                # bodies start right here (jumping to dyn_base again would never advance)
                if s == n_static[e] and s != dyn_base:
                    s = dyn_base
                    continue
                if (grp[e, s] != 0 and grp[e, s] == q_group) or (cat[e, s] & q_mask) == 0 or smask[e, s] == 0:
                    s += 1
                    continue
                tx0, tx1 = _slab(ax, inv_x, bb[e, s, 0] - radius, bb[e, s, 2] + radius)
                ty0, ty1 = _slab(ay, inv_y, bb[e, s, 1] - radius, bb[e, s, 3] + radius)
                t_in = max(tx0, ty0)
                t_out = min(tx1, ty1)
                if t_in > t_out or t_out < 0.0 or t_in >= best:
                    s += 1
                    continue
                t = _shape_sweep(
                    kind[e, s], nv[e, s], verts[e, s], norms[e, s], circ[e, s], bb[e, s], ax, ay, bx, by, radius
                )
                if t < best:
                    best = t
                    best_tag = tag[e, s]
                s += 1
            c0 = ray_col[r]
            w = slot_width[j]
            for i in range(w):
                out_enc[e, c0 + i] = 0.0
            if best_tag < 0:
                out_enc[e, c0 + w - 2] = 1.0
                out_enc[e, c0 + w - 1] = 1.0
                out_frac[e, r] = 1.0
            else:
                col = slot_tag_col[j, best_tag]
                if col >= 0:
                    out_enc[e, c0 + col] = 1.0
                out_enc[e, c0 + w - 1] = best
                out_frac[e, r] = best
            out_tag[e, r] = best_tag


# --------------------------------------------------------------------------------------------
# Body states in one pymunk.batch call
# --------------------------------------------------------------------------------------------
STATE_FIELDS = ("x", "y", "angle", "vx", "vy", "omega")
_BATCH_FIELDS = (
    pymunk.batch.BodyFields.POSITION
    | pymunk.batch.BodyFields.ANGLE
    | pymunk.batch.BodyFields.VELOCITY
    | pymunk.batch.BodyFields.ANGULAR_VELOCITY
)


def _state_columns() -> np.ndarray:
    """Float-record columns of (x, y, angle, vx, vy, omega) in pymunk.batch's packing."""
    layout = pymunk.batch.get_body_layout(_BATCH_FIELDS)
    f = pymunk.batch.BodyFields
    pos, ang = layout[f.POSITION][0], layout[f.ANGLE][0]
    vel, omega = layout[f.VELOCITY][0], layout[f.ANGULAR_VELOCITY][0]
    return np.array([pos, pos + 1, ang, vel, vel + 1, omega]), layout.float_stride


_COLUMNS, _STRIDE = _state_columns()


class BodyStates:
    """(x, y, angle, vx, vy, omega) of chosen bodies of N worlds: one `pymunk.batch` call per world.

    `load(i, world, names)` fixes world i's bodies (rows of `state[i]`, in `names` order);
    `read(envs)` refreshes `state` for those worlds and returns it (N x bodies x 6).
    """

    def __init__(self, num_envs: int):
        self.n = num_envs
        self.state = np.zeros((num_envs, 0, 6))
        self._raw = np.zeros((num_envs, 0))  # each world's float records, as pymunk.batch packs them
        self._index = np.zeros((num_envs, 0), dtype=np.intp)  # raw column of each state value
        self._bytes = memoryview(b"")  # the raw records as bytes, once a world is loaded
        self._spaces: list[pymunk.Space | None] = [None] * num_envs
        self._buffers = [pymunk.batch.Buffer() for _ in range(num_envs)]
        self._all = np.arange(num_envs)

    def load(self, i: int, world: World, names: Sequence[str]) -> None:
        buf = self._buffers[i]
        buf.clear()
        pymunk.batch.get_space_bodies(world.space, pymunk.batch.BodyFields.BODY_ID, buf)
        ids = list(memoryview(buf.int_buf()).cast("P"))
        row = {body_id: k for k, body_id in enumerate(ids)}
        d, width = len(names), len(ids) * _STRIDE
        if d > self.state.shape[1] or width > self._raw.shape[1]:
            d_new, w_new = max(d, self.state.shape[1]), max(width, self._raw.shape[1])
            state = np.zeros((self.n, d_new, 6))
            state[:, : self.state.shape[1]] = self.state
            raw = np.zeros((self.n, w_new))
            raw[:, : self._raw.shape[1]] = self._raw
            index = np.zeros((self.n, d_new * 6), dtype=np.intp)
            index[:, : self._index.shape[1]] = self._index
            self.state, self._raw, self._index = state, raw, index
            self._bytes = memoryview(self._raw).cast("B")
        rows = np.array([row[world.body(name).id] for name in names], dtype=np.intp)
        self._index[i] = 0
        self._index[i, : d * 6] = (rows[:, None] * _STRIDE + _COLUMNS[None, :]).ravel()
        self._spaces[i] = world.space

    def read(self, envs: np.ndarray | None = None) -> np.ndarray:
        envs = self._all if envs is None else envs
        row_bytes = self._raw.shape[1] * 8
        raw_bytes = self._bytes
        for i in envs:
            buf = self._buffers[i]
            buf.clear()
            pymunk.batch.get_space_bodies(self._spaces[i], _BATCH_FIELDS, buf)
            records = buf.float_buf()
            start = int(i) * row_bytes
            raw_bytes[start : start + len(records)] = records
        self.state.reshape(self.n, -1)[envs] = self._raw[envs[:, None], self._index[envs]]
        return self.state


# --------------------------------------------------------------------------------------------
# The geometry of many worlds, and their sensors
# --------------------------------------------------------------------------------------------
def edge_normals(verts: np.ndarray) -> np.ndarray:
    """Chipmunk's plane normals: normal i belongs to the edge from vertex i-1 to vertex i."""
    edge = verts - preceding(verts)
    inv = 1.0 / (np.sqrt((edge * edge).sum(axis=1)) + DBL_MIN)
    return np.stack([edge[:, 1] * inv, -edge[:, 0] * inv], axis=1)


class RayBatch:
    """The rays of several sensor layouts ("slots", e.g. agent and box) cast in N worlds at once.

    `load(i, world, layouts)` reads world i's shapes (once per scene) and, per slot, the RayLayout
    it casts there (a sensor's `layout`; None: the slot is off in that world). The caller then
    writes every moving body's (x, y, angle) into `pose[i]` (rows in `load`'s `bodies` order) and
    calls `cast()`. Slot k's encodings are `enc(k)` (N x rays x (tags + 2)), its hit fractions `frac(k)`
    and the tag names hit `tags(k)`; `frames` holds every slot's encodings, flat, side by side.
    """

    def __init__(self, num_envs: int, configs: Sequence[RaySensorConfig]):
        n = num_envs
        self.n = n
        self.configs = list(configs)
        counts = [len(c.angles()) for c in self.configs]
        widths = [c.ray_width for c in self.configs]
        self.ray_slot = np.repeat(np.arange(len(counts)), counts).astype(np.int64)
        self.ray_angle = np.concatenate([c.angles() for c in self.configs] or [np.zeros(0)]).astype(np.float64)
        block = np.repeat(widths, counts)
        self.ray_col = (np.cumsum(block) - block).astype(np.int64)
        self._ray_start = np.cumsum([0, *counts])
        self._col_start = np.cumsum([0, *(c * w for c, w in zip(counts, widths, strict=True))])
        self.slot_length = np.array([c.ray_length for c in self.configs], dtype=np.float64)
        self.slot_radius = np.array([c.cast_radius for c in self.configs], dtype=np.float64)
        self.slot_width = np.array(widths, dtype=np.int64)
        k = len(self.configs)
        self.slot_active = np.zeros((n, k), dtype=np.bool_)
        self.slot_owner = np.zeros((n, k), dtype=np.int64)
        self.slot_group = np.zeros((n, k), dtype=np.int64)
        self.slot_mask = np.zeros((n, k), dtype=np.int64)
        self.slot_tag_col = np.zeros((k, 0), dtype=np.int64)
        r = len(self.ray_slot)
        self.offsets = np.zeros((n, r))
        self.frames = np.zeros((n, int(self._col_start[-1])))
        self.fractions = np.ones((n, r))
        self.tag_id = np.full((n, r), -1, dtype=np.int64)
        self.tag_ids: dict[str, int] = {}
        self.tag_names = np.array([None], dtype=object)  # global tag id -> name; id -1 -> None
        self.n_static = np.zeros(n, dtype=np.int64)
        self.dyn_count = np.zeros(n, dtype=np.int64)
        self._all = np.arange(n, dtype=np.int64)
        self._loaded: list[tuple | None] = [None] * n  # (world, sensors, bodies) per env
        self._alloc(8, 2, 4)

    # --- storage ----------------------------------------------------------------------------
    def _alloc(self, s_cap: int, d_cap: int, v_cap: int) -> None:
        """(Re)allocate for s_cap static shapes, d_cap bodies and v_cap vertices; reload the worlds."""
        n, total = self.n, s_cap + d_cap
        old_pose = self.__dict__.get("pose")
        self.kind = np.zeros((n, total), dtype=np.int64)
        self.cat = np.zeros((n, total), dtype=np.int64)
        self.grp = np.zeros((n, total), dtype=np.int64)
        self.smask = np.zeros((n, total), dtype=np.int64)
        self.tag = np.full((n, total), -1, dtype=np.int64)
        self.nv = np.zeros((n, total), dtype=np.int64)
        self.verts = np.zeros((n, total, v_cap, 2))
        self.norms = np.zeros((n, total, v_cap, 2))
        self.circ = np.zeros((n, total, 3))
        self.bb = np.zeros((n, total, 4))  # l, b, r, t
        self.dyn_kind = np.zeros((n, d_cap), dtype=np.int64)
        self.dyn_nv = np.zeros((n, d_cap), dtype=np.int64)
        self.loc_verts = np.zeros((n, d_cap, v_cap, 2))
        self.loc_norms = np.zeros((n, d_cap, v_cap, 2))
        self.dyn_radius = np.zeros((n, d_cap))
        self.pose = np.zeros((n, d_cap, 3))
        if old_pose is not None:
            self.pose[:, : old_pose.shape[1]] = old_pose
        self.s_cap, self.d_cap, self.v_cap = s_cap, d_cap, v_cap
        for i, loaded in enumerate(self._loaded):
            if loaded is not None:
                self.load(i, *loaded)

    def _grow(self, s: int, d: int, v: int) -> bool:
        if s <= self.s_cap and d <= self.d_cap and v <= self.v_cap:
            return False
        self._alloc(max(s, 2 * self.s_cap), max(d, self.d_cap), max(v, self.v_cap))
        return True

    def _tag_id(self, tag: str) -> int:
        if tag not in self.tag_ids:
            self.tag_ids[tag] = len(self.tag_ids)
            self.tag_names = np.array([*self.tag_ids, None], dtype=object)
            self.slot_tag_col = np.array(
                [tag_columns(c.detectable_tags, list(self.tag_ids)) for c in self.configs], dtype=np.int64
            ).reshape(len(self.configs), len(self.tag_ids))
        return self.tag_ids[tag]

    # --- loading a scene --------------------------------------------------------------------
    def load(self, i: int, world: World, layouts: Sequence[RayLayout | None], bodies: Sequence[str] | None = None):
        """Read world i's shapes and, per slot, the ray layout cast in it (None: that slot is off).

        `bodies` fixes the order of `pose[i]` (default: `world.names`).
        """
        bodies = list(world.names if bodies is None else bodies)
        self._loaded[i] = (world, list(layouts), bodies)
        static, moving = [], []
        for shape in world.shapes:
            (moving if shape.body.body_type != pymunk.Body.STATIC else static).append(shape)
        nverts = [len(s.get_vertices()) for s in static + moving if isinstance(s, pymunk.Poly)]
        if self._grow(len(static), len(bodies), max(nverts, default=1)):
            return  # growing reloaded every world, this one included
        for j, shape in enumerate(static):
            self._put_shape(i, j, world, shape)
        self.n_static[i] = len(static)
        by_body = {world.shape_info(s)[0]: s for s in moving}
        self.dyn_count[i] = len(bodies)
        for d, name in enumerate(bodies):
            shape = by_body[name]
            self._put_shape(i, self.s_cap + d, world, shape)
            if isinstance(shape, pymunk.Circle):
                if tuple(shape.offset) != (0.0, 0.0):
                    raise NotImplementedError(f"'{name}': circles off their body's centre are not supported")
                self.dyn_kind[i, d] = KIND_CIRCLE
                self.dyn_radius[i, d] = shape.radius
            else:
                loc = np.array([tuple(v) for v in shape.get_vertices()], dtype=np.float64)
                self.dyn_kind[i, d] = KIND_POLY
                self.dyn_nv[i, d] = len(loc)
                self.loc_verts[i, d, : len(loc)] = loc
                self.loc_norms[i, d, : len(loc)] = edge_normals(loc)
        for k, (config, layout) in enumerate(zip(self.configs, layouts, strict=True)):
            self.slot_active[i, k] = layout is not None
            if layout is None:
                continue
            _check_layout(layout, config, k)
            self.slot_owner[i, k] = bodies.index(layout.owner)
            # the layout's own filter and edge offsets: one source for what its rays skip and start from
            self.slot_group[i, k] = layout.filter.group
            self.slot_mask[i, k] = layout.filter.mask
            self.offsets[i, self.ray_range(k)] = layout.offsets

    def _put_shape(self, i: int, s: int, world: World, shape: pymunk.Shape) -> None:
        info = world.shape_info(shape)
        self.tag[i, s] = self._tag_id(info[2]) if info is not None else -1
        f = shape.filter
        self.cat[i, s], self.grp[i, s], self.smask[i, s] = f.categories, f.group, f.mask
        bb = shape.bb
        self.bb[i, s] = (bb.left, bb.bottom, bb.right, bb.top)
        if isinstance(shape, pymunk.Circle):
            self.kind[i, s] = KIND_CIRCLE
            self.circ[i, s] = (shape.offset.x, shape.offset.y, shape.radius)
        elif isinstance(shape, pymunk.Poly):
            if shape.radius != 0.0:
                raise NotImplementedError("polygons with a rounding radius are not supported")
            verts = np.array([tuple(v) for v in shape.get_vertices()], dtype=np.float64)
            self.kind[i, s] = KIND_POLY
            self.nv[i, s] = len(verts)
            self.verts[i, s, : len(verts)] = verts
            self.norms[i, s, : len(verts)] = edge_normals(verts)
        else:
            raise NotImplementedError(f"{type(shape).__name__} shapes are not supported by the ray kernel")

    # --- casting ----------------------------------------------------------------------------
    def cast(self, envs: np.ndarray | None = None) -> None:
        """Cast every active slot's rays in `envs` (default all) from the poses in `pose`."""
        envs = self._all if envs is None else np.asarray(envs, dtype=np.int64)
        tag_col = self.slot_tag_col if self.slot_tag_col.shape[1] else np.full((len(self.configs), 1), -1)
        sense(envs, self.pose,
              self.n_static, self.s_cap, self.dyn_count, self.kind, self.cat, self.grp, self.smask, self.tag,
              self.nv, self.verts, self.norms, self.circ, self.bb,
              self.dyn_kind, self.dyn_nv, self.loc_verts, self.loc_norms, self.dyn_radius,
              self.ray_slot, self.ray_angle, self.ray_col, self.slot_length, self.slot_radius, self.slot_width,
              tag_col, self.slot_active, self.slot_owner, self.slot_group, self.slot_mask, self.offsets,
              self.frames, self.fractions, self.tag_id)  # fmt: skip

    def enc(self, k: int) -> np.ndarray:
        """Slot k's encodings, N x rays x (tags + 2) (a view of `frames`)."""
        c = self.configs[k]
        return self.frames[:, self._col_start[k] : self._col_start[k + 1]].reshape(self.n, -1, c.ray_width)

    def ray_range(self, k: int) -> slice:
        """Slot k's rays among all rays (columns of `fractions`, `tag_id` and `offsets`)."""
        return slice(int(self._ray_start[k]), int(self._ray_start[k + 1]))

    def frac(self, k: int) -> np.ndarray:
        return self.fractions[:, self.ray_range(k)]

    def tags(self, k: int) -> np.ndarray:
        """Tag names of slot k's hits (None on a miss), N x rays, as an object array."""
        return self.tag_names[self.tag_id[:, self.ray_range(k)]]


def _check_layout(layout: RayLayout, config: RaySensorConfig, k: int) -> None:
    """A slot casts its config's rays: a layout of other angles, length, radius or tags is refused."""
    same = (np.array_equal(layout.angles, config.angles()) and layout.length == config.ray_length
            and layout.cast_radius == config.cast_radius and layout.tags == tuple(config.detectable_tags)
            and layout.stack == config.stack)  # fmt: skip
    if not same:
        raise ValueError(f"the rays of '{layout.owner}' differ from slot {k}'s config: {config}")
    if layout.filter is None:
        raise ValueError(f"the rays of '{layout.owner}' have no filter (a recorded layout): they cannot be cast")


def cast_world(world: World, sensor: RaySensor) -> np.ndarray:
    """One frame of `sensor`'s encodings through the kernel; the same as `sensor.cast()`."""
    batch = RayBatch(1, [sensor.config])
    batch.load(0, world, [sensor.layout])
    states = BodyStates(1)
    states.load(0, world, world.names)
    batch.pose[0, : len(world.names)] = states.read()[0, :, :3]
    batch.cast()
    return batch.enc(0)[0].copy()
