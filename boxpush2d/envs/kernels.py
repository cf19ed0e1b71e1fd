"""The batched core's compiled kernels: one pass over N worlds per phase of a physics step or decision.

Each kernel is the array form of a per-env reference (named in its docstring) and computes with
`math.*` as that reference does, so that the core reproduces it (tests/envs/test_fixtures.py).
Records are pymunk.batch's body records (columns RX, RY, RA for x, y, angle; global frame).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from boxpush2d.physics.chipmunk import (
    now,
    read_arbiters,
    read_bodies,
    set_max_force,
    space_step,
    velocity_buffer,
    write_velocities,
)
from boxpush2d.physics.raycast import poly_distance
from boxpush2d.physics.world import G

RX, RY, RA = 1, 2, 0  # x, y, angle columns of a body record (pymunk.batch packs ANGLE, POSITION, ...)


@njit(cache=True)
def _wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


@njit(cache=True)
def _inside(x, y, verts, n):
    """boxpush2d.scenes.geometry.point_in_polygon over the first n vertices."""
    inside = False
    for i in range(n):
        x1 = verts[i, 0]
        y1 = verts[i, 1]
        j = i + 1 if i + 1 < n else 0
        x2 = verts[j, 0]
        y2 = verts[j, 1]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


@njit(cache=True)
def _zone_of(i, x, y, zone_verts, zone_nv, n_zones):
    """Index of the topmost floor zone under (x, y) in world i (the last listed wins), -1 if none."""
    for z in range(n_zones[i] - 1, -1, -1):
        if _inside(x, y, zone_verts[i, z], zone_nv[i, z]):
            return z
    return -1


@njit(cache=True)
def drive_servo(rec, active, agent_rec, ctl_rec, fwd, left, omega, max_speed, max_omega, vel):
    """World.drive for every active world's agent: the servo's world-frame velocity into `vel`."""
    for i in range(active.shape[0]):
        if not active[i]:
            continue
        a = rec[agent_rec[i], RA]
        c = math.cos(a)
        s = math.sin(a)
        vx = fwd[i] * c - left[i] * s
        vy = fwd[i] * s + left[i] * c
        speed = math.hypot(vx, vy)
        if speed > max_speed[i]:
            vx = vx * max_speed[i] / speed
            vy = vy * max_speed[i] / speed
        vel[ctl_rec[i], 0] = vx
        vel[ctl_rec[i], 1] = vy
        vel[ctl_rec[i], 2] = min(max(omega[i], -max_omega[i]), max_omega[i])


@njit(cache=True)
def floor_friction(rec, box_world, box_rec, offset, zone_verts, zone_nv, zone_mu, n_zones, floor_mu, box_mu,
                   changed, before):  # fmt: skip
    """Floor friction under each box's centre (flagging those whose mu changed) and its pose now."""
    for j in range(box_world.shape[0]):
        i = box_world[j]
        x = rec[box_rec[j], RX]
        y = rec[box_rec[j], RY]
        z = _zone_of(i, x - offset[i, 0], y - offset[i, 1], zone_verts, zone_nv, n_zones)
        mu = floor_mu[i] if z < 0 else zone_mu[i, z]
        changed[j] = mu != box_mu[j]
        box_mu[j] = mu
        before[j, 0] = x
        before[j, 1] = y
        before[j, 2] = rec[box_rec[j], RA]


@njit(cache=True)
def friction_work(rec, box_world, box_rec, box_mu, box_mass, box_k, before, energy):
    """Work against floor friction in the step, summed per world in box order."""
    for j in range(box_world.shape[0]):
        normal = box_mu[j] * box_mass[j] * G
        dx = rec[box_rec[j], RX] - before[j, 0]
        dy = rec[box_rec[j], RY] - before[j, 1]
        e = normal * (math.hypot(dx, dy) + box_k[j] * abs(rec[box_rec[j], RA] - before[j, 2]))
        energy[box_world[j]] += e


@njit(cache=True)
def entity_of(ent_ids, body_id):
    """Index of `body_id` in the sorted entity ids, -1 if it is none of them."""
    p = np.searchsorted(ent_ids, body_id)
    if p >= ent_ids.shape[0] or ent_ids[p] != body_id:
        return -1
    return p


@njit(cache=True)
def solid_pair(ent_ids, ent_kind, ent_rank, id_a, id_b):
    """The entities of a contact's two bodies, the lower rank (agent < box < obstacle < wall, then by
    name) first; (-1, -1) unless both are solid entities (sensor shapes make no contacts)."""
    pa = entity_of(ent_ids, id_a)
    pb = entity_of(ent_ids, id_b)
    if pa < 0 or pb < 0 or ent_kind[pa] > 3 or ent_kind[pb] > 3:
        return -1, -1
    if ent_rank[pa] > ent_rank[pb]:
        return pb, pa
    return pa, pb


@njit(cache=True)
def pair_began(stamp, i, ra, rb, tick):
    """Stamps pair (ra, rb) of world i as touching at step `tick`: -1 if it was already counted in this
    step, 1 if it did not touch in the previous one (the contact began), 0 if it did."""
    if stamp[i, ra, rb] == tick:
        return -1
    began = stamp[i, ra, rb] != tick - 1
    stamp[i, ra, rb] = tick
    return 1 if began else 0


@njit(cache=True)
def classify_contacts(ids, count, impulse, ent_ids, ent_world, ent_kind, ent_rank, ent_local, agent_ent, box_ent,
                      agent_mass, stamp, tick, active, touching, collided, pushing, began, agent_began, impact,
                      ev_world, ev_kind, n_ev):  # fmt: skip
    """Classify the step's contacts as World._collect_contacts and the env's step do, per world."""
    for k in range(count.shape[0]):
        if count[k] == 0:
            continue
        pa, pb_ = solid_pair(ent_ids, ent_kind, ent_rank, ids[k, 0], ids[k, 1])
        if pa < 0 or not active[ent_world[pa]]:
            continue
        i = ent_world[pa]
        new = pair_began(stamp, i, ent_rank[pa], ent_rank[pb_], tick)
        if new < 0:
            continue  # one contact per pair
        code = 4 * ent_kind[pa] + ent_kind[pb_]
        touching[i] |= 1 << code
        ea = ent_local[pa]
        eb = ent_local[pb_]
        involved = ea == agent_ent[i] or eb == agent_ent[i] or ea == box_ent[i] or eb == box_ent[i]
        if (code == 2 or code == 3 or code == 6 or code == 7) and involved:
            collided[i] = True
            if new:
                began[i] += 1
                if ent_kind[pa] == 0:
                    agent_began[i] += 1
                    impact[i] += math.hypot(impulse[k, 0], impulse[k, 1]) / agent_mass[i]
        if code == 1 and (ea == agent_ent[i] or eb == agent_ent[i]):
            pushing[i] = True
        if new and n_ev[0] < ev_world.shape[0]:
            ev_world[n_ev[0]] = i
            ev_kind[n_ev[0]] = code
            n_ev[0] += 1


@njit(cache=True)
def touch_targets(rec, active, agent_rec, offset, radius, has_target, t_verts, t_norms, t_nv, touched):
    for i in range(active.shape[0]):
        if active[i] and has_target[i]:
            x = rec[agent_rec[i], RX] - offset[i, 0]
            y = rec[agent_rec[i], RY] - offset[i, 1]
            if poly_distance(t_verts[i], t_norms[i], t_nv[i], x, y) < radius[i]:
                touched[i] = True


@njit(cache=True)
def guard_bodies(rec, body_world, body_rec, active, offset, arena):
    """Index of the first world with a body outside its arena or a non-finite pose, -1 if none."""
    for j in range(body_world.shape[0]):
        i = body_world[j]
        if not active[i]:
            continue
        x = rec[body_rec[j], RX] - offset[i, 0]
        y = rec[body_rec[j], RY] - offset[i, 1]
        a = rec[body_rec[j], RA]
        if not (0.0 <= x <= arena[i, 0] and 0.0 <= y <= arena[i, 1] and a - a == 0.0):
            return i
    return -1


@njit(cache=True)
def goal_tests(state, agent_row, box_row, kind, point, tol_pos, tol_ang, has_angle, angle, symmetric, center,
               radius, region, region_nv, eligible, n_boxes, box_rows, touched, dist, phi, success,
               outside):  # fmt: skip
    """The goal classes' measures (scenes/goals.py) for every world: d^t, phi, finished, and the first box
    out of the circle. `kind` holds each class's `code`."""
    for i in range(kind.shape[0]):
        k = kind[i]
        ax = state[i, agent_row[i], 0]
        ay = state[i, agent_row[i], 1]
        bx = state[i, box_row[i], 0]
        by = state[i, box_row[i], 1]
        p = 0.0
        if k == 0 and has_angle[i]:
            p = _wrap(angle[i] - state[i, box_row[i], 2])
            if symmetric[i]:
                p = _wrap(2.0 * p) / 2.0
        phi[i] = p
        outside[i] = -1
        if k == 1 or k == 2:
            d = math.hypot(ax - point[i, 0], ay - point[i, 1])
        elif k == 4:
            d = np.inf
            for j in range(n_boxes[i]):
                if eligible[i, j]:
                    r = math.hypot(
                        state[i, box_rows[i, j], 0] - center[i, 0], state[i, box_rows[i, j], 1] - center[i, 1]
                    )
                    d = min(d, max(0.0, radius[i] - r))
                    if r > radius[i] and outside[i] < 0:
                        outside[i] = j
        else:
            d = math.hypot(bx - point[i, 0], by - point[i, 1])
        dist[i] = d
        if k == 2:
            success[i] = touched[i]
        elif k == 4:
            success[i] = outside[i] >= 0
        elif k == 3:
            success[i] = _inside(bx, by, region[i], region_nv[i])
        elif d > tol_pos[i]:
            success[i] = False
        else:
            success[i] = k == 1 or not has_angle[i] or abs(p) <= tol_ang[i]


@njit(cache=True)
def assemble(idx, codes, cols, state, agent_row, box_row, orient_row, box_rows, n_boxes, goal, diag, arena,
             box_size, limits, goal_angle, symmetric, has_orient, bound, out):  # fmt: skip
    """Write the geometric parts (codes index GEOMETRIC_PARTS; cols: first column) of worlds idx
    into out[k] for k, e in enumerate(idx); state[e, row] is (x, y, angle, vx, vy, omega). Each
    part is the formula of its per-env reader in envs/observations.py (the tests hold them to it)."""
    for k in range(idx.shape[0]):
        e = idx[k]
        ax = state[e, agent_row[e], 0]
        ay = state[e, agent_row[e], 1]
        aa = state[e, agent_row[e], 2]
        bx = state[e, box_row[e], 0]
        by = state[e, box_row[e], 1]
        ba = state[e, box_row[e], 2]
        ca = math.cos(aa)
        sa = math.sin(aa)
        d = diag[e]
        for p in range(codes.shape[0]):
            c = cols[p]
            code = codes[p]
            if code == 0:  # goal_in_box: the goal in the box frame / diagonal
                cb = math.cos(ba)
                sb = math.sin(ba)
                dx = goal[e, 0] - bx
                dy = goal[e, 1] - by
                out[k, c] = (cb * dx + sb * dy) / d
                out[k, c + 1] = (-sb * dx + cb * dy) / d
            elif code == 1:  # orientation: (sin, cos) of phi
                phi = 0.0
                if has_orient[e]:
                    phi = _wrap(goal_angle[e] - state[e, orient_row[e], 2])
                    if symmetric[e]:
                        phi = _wrap(2.0 * phi) / 2.0
                out[k, c] = math.sin(phi)
                out[k, c + 1] = math.cos(phi)
            elif code == 2:  # box_in_agent: the box in the agent frame / diagonal, relative heading
                dx = bx - ax
                dy = by - ay
                out[k, c] = (ca * dx + sa * dy) / d
                out[k, c + 1] = (-sa * dx + ca * dy) / d
                out[k, c + 2] = math.sin(ba - aa)
                out[k, c + 3] = math.cos(ba - aa)
            elif code == 3:  # boxes_in_agent: every box in the agent frame / diagonal
                for j in range(n_boxes):
                    dx = state[e, box_rows[e, j], 0] - ax
                    dy = state[e, box_rows[e, j], 1] - ay
                    out[k, c + 2 * j] = (ca * dx + sa * dy) / d
                    out[k, c + 2 * j + 1] = (-sa * dx + ca * dy) / d
            elif code == 4:  # goal_in_agent
                dx = goal[e, 0] - ax
                dy = goal[e, 1] - ay
                out[k, c] = (ca * dx + sa * dy) / d
                out[k, c + 1] = (-sa * dx + ca * dy) / d
            elif code == 5:  # agent_velocity: in the agent frame / its limits, clipped
                vx = state[e, agent_row[e], 3]
                vy = state[e, agent_row[e], 4]
                fwd = ca * vx + sa * vy
                side = -sa * vx + ca * vy
                out[k, c] = min(max(fwd / limits[e, 0], -bound), bound)
                out[k, c + 1] = min(max(side / limits[e, 0], -bound), bound)
                out[k, c + 2] = min(max(state[e, agent_row[e], 5] / limits[e, 1], -bound), bound)
            elif code == 6:  # box_position / arena size
                out[k, c] = bx / arena[e, 0]
                out[k, c + 1] = by / arena[e, 1]
            elif code == 7:  # box_size / diagonal
                out[k, c] = box_size[e, 0] / d
                out[k, c + 1] = box_size[e, 1] / d


@njit(cache=True)
def zones_of(xy, zone_verts, zone_nv, n_zones, out):
    for i in range(out.shape[0]):
        out[i] = _zone_of(i, xy[i, 0], xy[i, 1], zone_verts, zone_nv, n_zones)


@njit(cache=True)
def physics_substep(io, dt, rec, active, agent_rec, ctl_rec, fwd, left, omega, max_speed, max_omega, box_world,
                    box_rec, offset, zone_verts, zone_nv, zone_mu, n_zones, floor_mu, box_mu, box_mass, box_k, pivots,
                    gears, zone_changed, changed, before, clock, spent, energy):  # fmt: skip
    """One physics step of every world from the records `rec`: the drive servo of every active agent,
    the floor friction under each box (a box that crossed into another zone gets its floor joints' new
    force limits, flagged in `zone_changed`), Chipmunk's step (its wall time added to `spent`) and the
    work against friction into `energy`. Returns the records after the step."""
    vel = velocity_buffer(io, rec.shape[0])
    vel[:, :] = rec[:, 3:6]
    drive_servo(rec, active, agent_rec, ctl_rec, fwd, left, omega, max_speed, max_omega, vel)
    write_velocities(io)
    floor_friction(rec, box_world, box_rec, offset, zone_verts, zone_nv, zone_mu, n_zones, floor_mu, box_mu, changed,
                   before)  # fmt: skip
    for j in range(box_world.shape[0]):
        if changed[j]:
            force = box_mu[j] * box_mass[j] * G
            set_max_force(io, pivots[j], force)
            set_max_force(io, gears[j], force * box_k[j])
            zone_changed[j] = True
    t0 = now(io, clock)
    space_step(io, dt)
    spent[0] += now(io, clock) - t0
    rec = read_bodies(io, 6)
    friction_work(rec, box_world, box_rec, box_mu, box_mass, box_k, before, energy)
    return rec


@njit(cache=True)
def physics_decision(io, dt, substeps, tick, clock, spent, active, agent_rec, ctl_rec, fwd, left, omega, max_speed,
                     max_omega, box_world, box_rec, offset, zone_verts, zone_nv, zone_mu, n_zones, floor_mu, box_mu,
                     box_mass, box_k, pivots, gears, zone_changed, ent_ids, ent_world, ent_kind, ent_rank, ent_local,
                     agent_ent, box_ent, agent_mass, stamp, touching, collided, pushing, began, agent_began, impact,
                     ev_world, ev_kind, n_ev, targets, agent_radius, has_target, t_verts, t_norms, t_nv, touched,
                     body_world, body_rec, arena, energy):  # fmt: skip
    """The physics steps of one decision of every world, in one call: per step `physics_substep`, then
    the contacts, the target touches and the guard, as the Python loop over these kernels did.
    Returns (the first world whose guard failed (the steps stop there), -1 if none; the body records
    after the last step, a view valid until the next read)."""
    nb = box_world.shape[0]
    changed = np.zeros(nb, dtype=np.bool_)
    before = np.zeros((nb, 3))
    rec = read_bodies(io, 6)
    for s in range(substeps):
        rec = physics_substep(io, dt, rec, active, agent_rec, ctl_rec, fwd, left, omega, max_speed, max_omega,
                              box_world, box_rec, offset, zone_verts, zone_nv, zone_mu, n_zones, floor_mu, box_mu,
                              box_mass, box_k, pivots, gears, zone_changed, changed, before, clock, spent,
                              energy)  # fmt: skip
        ints, floats = read_arbiters(io, 3, 2)
        classify_contacts(ints[:, :2], ints[:, 2], floats, ent_ids, ent_world, ent_kind, ent_rank, ent_local,
                          agent_ent, box_ent, agent_mass, stamp, tick + s + 1, active, touching, collided, pushing,
                          began, agent_began, impact, ev_world, ev_kind, n_ev)  # fmt: skip
        if targets:
            touch_targets(rec, active, agent_rec, offset, agent_radius, has_target, t_verts, t_norms, t_nv, touched)
        bad = guard_bodies(rec, body_world, body_rec, active, offset, arena)
        if bad >= 0:
            return bad, rec
    return -1, rec
