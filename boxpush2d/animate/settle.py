"""Settle and rest: after a box's last leg, bring it to rest on its goal pose within the animation
tolerance, then step the agent back.

:class:`Settler` is a privileged controller like the scripted stand-ins (it reads the simulator's
poses), acting through the same force-limited drive as every policy: it gives `continuous` actions
(turn rate, forward acceleration), so it can walk and push at any speed up to the agent's limits,
and never sets a pose or a velocity. The box is corrected by slow strokes, one at a time:

- a *turn* stroke pushes a long side near one end (the torque turns the box) until the box has
  turned by its angle error; once in contact the agent orbits the box's centre, turning with it, so
  the contact does not slip (a straight push there lets the contact's friction cancel the torque of
  a box whose radius of gyration is close to the push's offset, such as a square crate);
- a *shift* stroke pushes the face whose normal lies along the larger of the position error's two
  components in the box's frame, through its middle, by that component.

A stroke starts only where the agent fits. When the face whose push would help most is out of reach
(the box against a wall or furniture), a *detour* first shifts the box sideways to where that face is
in reach; with no stroke and no detour left the settle gives up (`stuck`, the phase's "blocked")
rather than bump the box about. Between strokes the agent walks round the box (by the corners of a
rectangle about it, where the straight way there is clear) or along a grid path to the next face.
When both errors are within `SettleConfig.finish` of the tolerance and the box has stopped, the box
is settled. :class:`Rester` then takes the agent to its rest pose: in contact (it stands
still), a step back from the box, or a given point.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from boxpush2d.animate.scripted import ScriptedPusher, box_face
from boxpush2d.config import Closed
from boxpush2d.scenes.geometry import wrap_angle
from boxpush2d.scenes.spec import Tolerance

SETTLE_ACTION_MODE = "continuous"  # the settle and rest phases' action mode (any speed, any turn rate)
REST_MODES = ("contact", "step_back", "point")
DEFAULT_TOLERANCE = Tolerance(position=0.05, angle=0.05)


class SettleConfig(Closed):
    enabled: bool = True  # False: the clip ends as the last leg ends (the box may still be sliding)
    # the animation tolerance, tighter than training's; None: the scene's animation_tolerance, else DEFAULT_TOLERANCE
    tolerance: Tolerance | None = None
    finish: Annotated[float, Field(gt=0, le=1)] = 0.6  # strokes stop within this fraction of the tolerance
    time: Annotated[float, Field(gt=0)] = 120.0  # [s] of simulated time per box for settling
    rest: Literal["contact", "step_back", "point"] = "step_back"
    rest_point: tuple[float, float] | None = None  # [m] where the agent rests (rest: point)
    step_back: Annotated[float, Field(gt=0)] = 0.6  # [m] gap between the agent and the box at rest
    rest_time: Annotated[float, Field(gt=0)] = 30.0  # [s] of simulated time to reach the rest pose
    still_speed: Annotated[float, Field(gt=0)] = 0.02  # [m/s] below this the box counts as at rest
    push_speed: Annotated[float, Field(gt=0)] = 0.25  # [m/s] fastest push of a stroke
    walk_speed: Annotated[float, Field(gt=0)] = 1.0  # [m/s] fastest walk between strokes

    @model_validator(mode="after")
    def _point_given(self):
        if (self.rest == "point") != (self.rest_point is not None):
            raise ValueError("rest_point is given exactly when rest is 'point'")
        return self

    def for_scene(self, scene) -> SettleConfig:
        """This config with its tolerance resolved: the call's, else the scene's, else DEFAULT_TOLERANCE."""
        tolerance = self.tolerance or scene.animation_tolerance or DEFAULT_TOLERANCE
        return self.model_copy(update={"tolerance": tolerance})


def angle_error(goal_angle: float | None, symmetric: bool, angle: float) -> float:
    """[rad] signed angle from `angle` to the goal orientation (0 without one; a symmetric goal is
    reached with either end leading)."""
    if goal_angle is None:
        return 0.0
    phi = wrap_angle(goal_angle - angle)
    return wrap_angle(2.0 * phi) / 2.0 if symmetric else phi


class _Unicycle:
    """Turns targets (a heading, a speed) into `continuous` actions (k_phi, k_v) for the env's mode."""

    def __init__(self, env):
        self.env = env
        agent = env.scene.agent(env.agent_name)
        cfg = env.config
        self.dt = cfg.physics_dt * cfg.decision_period
        self.max_speed, self.max_omega = agent.max_speed, agent.max_angular_speed
        self.accel = self.max_speed / env.mode.ACCEL_TIME

    def act(self, turn: float, speed: float) -> np.ndarray:
        """Turn by `turn` [rad] in this decision (as far as the limit allows) and move at `speed` [m/s]."""
        now = float(self.env.mode.speed[0])
        k_v = (speed - now) / (self.accel * self.dt)
        k_phi = turn / (self.max_omega * self.dt)
        return np.clip(np.array([k_phi, k_v], dtype=np.float32), -1.0, 1.0)

    def walk(self, ah: float, a, target, top: float, facing: float | None = None) -> tuple[np.ndarray, bool]:
        """(action, arrived): to `target`, turning first, then to `facing` [rad] there."""
        to = np.asarray(target, dtype=float) - a
        d = float(np.linalg.norm(to))
        if d > 0.035:
            e = wrap_angle(math.atan2(to[1], to[0]) - ah)
            speed = 0.0 if abs(e) > 0.3 else min(top, 1.5 * d) * math.cos(e)
            return self.act(e, speed), False
        if facing is None:
            return self.act(0.0, 0.0), True
        e = wrap_angle(facing - ah)
        if abs(e) > 0.03:
            return self.act(e, 0.0), False
        along = float(to @ (math.cos(ah), math.sin(ah)))  # close: line up along the facing, not sideways
        if abs(along) > 0.03:
            return self.act(e, float(np.clip(1.5 * along, -0.2, 0.2))), False
        return self.act(e, 0.0), True


def _clear(a, target, b, bh: float, size, clearance: float) -> bool:
    """Whether the straight way from `a` to `target` keeps `clearance` from the box (centre `b`, angle `bh`)."""
    c, s = math.cos(bh), math.sin(bh)

    def local(p):
        d = np.asarray(p, dtype=float) - b
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    hx, hy = 0.5 * size[0] + clearance, 0.5 * size[1] + clearance
    pa, pt = local(a), local(target)
    line = pa + np.linspace(0.0, 1.0, 25)[:, None] * (pt - pa)
    return not ((np.abs(line[:, 0]) < hx - 0.05) & (np.abs(line[:, 1]) < hy - 0.05)).any()


def _round_box(a, target, b, bh: float, size, clearance: float) -> np.ndarray:
    """The next point on the way from `a` to `target` round the box (centre `b`, angle `bh`): `target`
    when the straight way keeps `clearance` from it, else the next corner of a rectangle `clearance`
    outside it, going round the shorter way."""
    if _clear(a, target, b, bh, size, clearance):
        return np.asarray(target, dtype=float)
    c, s = math.cos(bh), math.sin(bh)
    d = np.asarray(a, dtype=float) - b
    pa = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    d = np.asarray(target, dtype=float) - b
    pt = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    hx, hy = 0.5 * size[0] + clearance, 0.5 * size[1] + clearance
    at = math.atan2(pa[1] / hy, pa[0] / hx)
    delta = (math.atan2(pt[1] / hy, pt[0] / hx) - at) % (2 * math.pi)
    way = 1.0 if delta < math.pi else -1.0
    span = delta if way > 0 else 2 * math.pi - delta
    best, best_k = None, math.inf
    for u, v in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy)):
        k = (way * (math.atan2(v / hy, u / hx) - at)) % (2 * math.pi)
        if 0.1 < k < span + 0.1 and k < best_k:
            best, best_k = (u, v), k
    if best is None:
        return np.asarray(target, dtype=float)
    u, v = best
    return b + np.array([c * u - s * v, s * u + c * v])


def _walk_round(mover, env, box, target, top: float, facing: float | None = None):
    """(action, arrived): to `target` straight when it is near and the way clears the box; round the
    box by the corners of a rectangle about it where the agent fits there (slowly: a bump moves the
    box); else along the mover's grid path round the obstacles and the boxes. Then to `facing`."""
    w = env.world
    ax, ay, ah = w.pose(env.agent_name)
    bx, by, bh = w.pose(box.name)
    a, b, target = np.array([ax, ay]), np.array([bx, by]), np.asarray(target, dtype=float)
    radius = mover.radius
    if np.linalg.norm(target - a) < 0.8 and _clear(a, target, b, bh, box.size, radius) and mover.way(a, target):
        return mover.drive.walk(ah, a, target, min(top, 0.5), facing)
    gridded = mover.gridded is not None and np.linalg.norm(target - mover.gridded) < 0.3
    corner = _round_box(a, target, b, bh, box.size, radius + 0.15)
    if not gridded and corner is not target and mover.room(corner) and mover.way(a, corner):
        return mover.drive.walk(ah, a, corner, min(top, 0.5))[0], False
    mover.gridded = target  # the grid path from here on to this target: a corner now might lead back
    return mover.drive.walk(ah, a, mover.walker.point(target), top)[0], False


class _Mover:
    """What both controllers move with: the drive, a grid walker, and where the agent fits."""

    SLACK = 0.03  # [m] the agent stands this far from obstacles at least

    def __init__(self, env):
        self.env = env
        self.drive = _Unicycle(env)
        self.radius = env.scene.agent(env.agent_name).radius
        self.pusher = ScriptedPusher()  # its clearance map tells where the agent fits; its walker walks
        self.pusher.bind(env)
        self.walker = self.pusher.walker
        self.gridded: np.ndarray | None = None  # the target the agent walks to along the grid path

    def room(self, point) -> bool:
        """Whether the agent fits at `point` beside the obstacles, walls and other boxes, with SLACK."""
        grid, cmap = self.pusher.grid, self.pusher.clearance
        spec, r = self.env.scene, self.radius
        if not (r <= point[0] <= spec.arena.width - r and r <= point[1] <= spec.arena.height - r):
            return False
        return bool(cmap[grid.index(point)] >= r + self.SLACK)

    def way(self, a, target) -> bool:
        """Whether the agent walks straight from `a` to `target` clear of the obstacles, walls and other
        boxes (a straight walk through one pushes another box off its pose)."""
        grid, cmap = self.pusher.grid, self.pusher.clearance
        a, target = np.asarray(a, dtype=float), np.asarray(target, dtype=float)
        n = max(2, int(math.dist(a, target) / (0.5 * grid.cell)) + 1)
        spec, r = self.env.scene, self.radius
        for p in a + np.linspace(0.0, 1.0, n)[1:, None] * (target - a):
            inside = r <= p[0] <= spec.arena.width - r and r <= p[1] <= spec.arena.height - r
            if not inside or cmap[grid.index(p)] < r:
                return False
        return True

    def box_fits(self, centre, angle: float, size) -> bool:
        """Whether the box at `centre`, `angle` keeps clear of the obstacles, walls and other boxes."""
        grid, cmap = self.pusher.grid, self.pusher.clearance
        c, s = math.cos(angle), math.sin(angle)
        spec = self.env.scene
        for u in np.linspace(-0.5, 0.5, 5):
            for v in np.linspace(-0.5, 0.5, 5):
                x, y = u * size[0], v * size[1]
                p = np.asarray(centre) + (c * x - s * y, s * x + c * y)
                if not (0.0 < p[0] < spec.arena.width and 0.0 < p[1] < spec.arena.height):
                    return False
                if cmap[grid.index(p)] < 0.05:
                    return False
        return True


class Settler:
    """The fine-alignment controller (continuous actions) for the box of its bound env, whose goal is
    the box's pose with the animation tolerance. `done` is True once the box rests within it."""

    GAP = 0.12  # [m] between the agent and a face where a stroke starts
    STROKE_TIME = 8.0  # [s] longest stroke
    STROKE_OFFSET = 0.95  # of the half side: where a turn stroke pushes (beyond the radius of gyration)
    APPROACH_TIME = 25.0  # [s] to reach a stroke's start, else that stroke is blocked ...
    BLOCKED_TIME = 30.0  # [s] ... for this long
    FAR = 0.2  # [m] a box farther than this from its goal is shifted before it is turned
    MIN_SHIFT = 0.01  # [m] smaller shifts are not worth a stroke
    TURN_DRIFT = 0.2  # [m] a turn stroke ends when it has moved the box this far
    DETOURS = np.arange(0.3, 4.01, 0.3)  # [m] sideways shifts tried to bring a blocked face into reach
    TURN_SPEED = 0.08  # [m/s] fastest push of a turn stroke: a slow push turns the box rather than sliding it

    def __init__(self, config: SettleConfig):
        self.config = config
        self.env = None
        self.stroke: dict | None = None
        self.done = False
        self.stuck = False  # no stroke the agent can reach would bring the box nearer its pose
        self.strokes = 0

    def bind(self, env) -> None:
        self.env = env
        self.mover = _Mover(env)
        self.drive = self.mover.drive
        self.box = env.scene.box(env.box_name)
        self.radius = self.mover.radius

    def reset(self) -> None:
        self.stroke, self.done, self.stuck, self.strokes = None, False, False, 0
        self.blocked: dict[tuple[int, float], float] = {}  # (face, offset sign) -> until when
        self.then: int | None = None  # after a detour: the face it brought into reach, pushed next

    def errors(self) -> tuple[np.ndarray, float]:
        """(position error [m] as a world vector from the box to the goal, angle error [rad])."""
        env = self.env
        g = env.scene.goal
        bx, by, bh = env.world.pose(env.box_name)
        return np.array(g.position) - (bx, by), angle_error(g.angle, g.symmetric, bh)

    def __call__(self, obs) -> np.ndarray:
        env, cfg = self.env, self.config
        w = env.world
        ax, ay, ah = w.pose(env.agent_name)
        bx, by, bh = w.pose(env.box_name)
        a, b = np.array([ax, ay]), np.array([bx, by])
        e, phi = self.errors()
        tol = cfg.tolerance
        if self.stroke is None:
            vx, vy, spin = w.velocity(env.box_name)
            still = math.hypot(vx, vy) < 0.5 * cfg.still_speed and abs(spin) < 0.05
            if not still:  # the box still slides (from the last leg's push): plan from where it stops
                return self.drive.act(0.0, 0.0)
            if np.linalg.norm(e) <= cfg.finish * tol.position and abs(phi) <= cfg.finish * tol.angle:
                self.done = True
                return self.drive.act(0.0, 0.0)
            self.stroke = self._plan(e, phi, bh, w.time)
            if self.stroke is None:
                self.stuck = True
                return self.drive.act(0.0, 0.0)
            self.strokes += 1
        st = self.stroke
        n, t, half_n, half_t = box_face(self.box.size, bh, st["k"])
        stand = b - n * (half_n + self.radius + self.GAP) + st["offset"] * t
        if st["stage"] == "approach":
            facing = math.atan2(n[1], n[0])
            action, there = _walk_round(self.mover, env, self.box, stand, cfg.walk_speed, facing)
            if there:
                st.update(stage="push", t=w.time, pose=(bx, by, bh))
            elif w.time - st["since"] > self.APPROACH_TIME:  # cannot get there: another stroke for a while
                self.blocked[(st["k"], math.copysign(1.0, st["offset"]))] = w.time + self.BLOCKED_TIME
                self.stroke = None
            return action
        if st["stage"] == "push":
            sx, sy, sh = st["pose"]
            if st["kind"] == "shift":
                left = st["amount"] - float((b - (sx, sy)) @ st["n"])
            else:
                left = abs(st["amount"]) - abs(wrap_angle(bh - sh))
                left *= half_t  # as an arc at the pushed end [m]
            along = float((a - b) @ n) + half_n + self.radius  # <= 0 in contact
            gap = max(0.0, -along)
            lateral = float((a - b) @ t) - st["offset"]
            drift = st["kind"] == "turn" and math.dist((bx, by), (sx, sy)) > self.TURN_DRIFT  # it slides, not turns
            longest = self.STROKE_TIME + (abs(st["amount"]) / cfg.push_speed if st["kind"] == "shift" else 0.0)
            if left <= 0.005 or w.time - st["t"] > longest or abs(lateral) > 0.5 * half_t or drift:
                st["stage"] = "retreat"
            else:
                top, way = cfg.push_speed, n
                if st["kind"] == "turn":
                    top = min(top, self.TURN_SPEED)
                    if gap < 0.01:  # in contact: orbit the box's centre, turning with it (no slip at the contact)
                        way = np.array([-(a - b)[1], (a - b)[0]])
                        way = way if way @ n > 0 else -way
                speed = float(np.clip(1.2 * (left + gap), 0.03, top))
                turn = wrap_angle(math.atan2(way[1], way[0]) - ah)
                return self.drive.act(0.5 * turn, speed)
        along = -float((a - b) @ n) - half_n - self.radius  # gap to the face
        if along < self.GAP:
            return self.drive.act(0.0, -0.15)
        self.stroke = None
        return self.drive.act(0.0, 0.0)

    def _plan(self, e: np.ndarray, phi: float, bh: float, now: float) -> dict:
        """The next stroke: turn while the angle error is out, else shift along the larger error; a
        stroke whose start the agent cannot reach (an obstacle there, or blocked) gives way to the next."""
        cfg = self.config
        size = self.box.size
        w = self.env.world
        b = np.array(w.pose(self.env.box_name)[:2])
        options = []  # (preference, stroke)
        long_face = 1 if size[0] >= size[1] else 0  # pushing along the box's y axis hits a long side
        turning = abs(phi) > cfg.finish * cfg.tolerance.angle
        far = float(np.linalg.norm(e)) > self.FAR
        for k in range(4):
            n, t, half_n, half_t = box_face(size, bh, k)
            along = float(n @ e)
            if turning and k % 2 == long_face % 2:  # best the long side whose push also helps the position
                offset = -math.copysign(self.STROKE_OFFSET * half_t, phi)  # the torque turns by -offset
                stroke = {"kind": "turn", "k": k, "offset": offset, "amount": phi}
                options.append((along + (-0.5 if far else 0.5), stroke))
            if along > self.MIN_SHIFT:  # a shift first when the box is far off, else after the turn
                stroke = {"kind": "shift", "k": k, "offset": 0.0, "amount": along, "n": n}
                options.append((along - (1.0 if turning and not far else 0.0), stroke))
        then, self.then = self.then, None
        usable, out_of_reach = [], []
        for pref, st in options:
            if not self._reachable(st, b, bh, now):
                out_of_reach.append((pref, st))
                continue
            n, t, half_n, half_t = box_face(size, bh, st["k"])
            moved = b + n * (st["amount"] if st["kind"] == "shift" else self.TURN_DRIFT)
            back = moved + n * (half_n + self.radius + self.GAP)  # where the agent pushes it back from
            pref -= 0.0 if st["kind"] == "shift" or self.mover.room(back) else 1.0  # a turn must not trap the box
            pref += 10.0 if st["kind"] == "shift" and st["k"] == then else 0.0  # what the detour was for
            usable.append((pref, st))
        best = max(usable, key=lambda o: o[0]) if usable else None
        wanted = max((o for o in out_of_reach if o[1]["kind"] == "shift"), key=lambda o: o[0], default=None)
        if wanted is not None and (best is None or wanted[0] > best[0] + 0.05) and then is None:
            detour = self._detour(wanted[1], b, bh, now)  # the shift that would help most is out of reach
            if detour is not None:
                return {**detour, "stage": "approach", "since": now}
        if best is None:  # only strokes blocked for a while after failed approaches: try them again
            waiting = [o for o in out_of_reach if self.mover.room(self._stand(o[1], b, bh))]
            if not waiting:
                return None
            self.blocked.clear()
            best = max(waiting, key=lambda o: o[0])
        return {**best[1], "stage": "approach", "since": now}

    def _stand(self, st: dict, b, bh: float) -> np.ndarray:
        n, t, half_n, _ = box_face(self.box.size, bh, st["k"])
        return b - n * (half_n + self.radius + self.GAP) + st["offset"] * t

    def _reachable(self, st: dict, b, bh: float, now: float) -> bool:
        """Whether the agent fits where stroke `st` starts, and the stroke is not blocked for a while."""
        sign = math.copysign(1.0, st["offset"])
        return self.mover.room(self._stand(st, b, bh)) and self.blocked.get((st["k"], sign), -1.0) < now

    def _detour(self, wanted: dict, b, bh: float, now: float) -> dict | None:
        """A sideways shift (along face `wanted`'s tangent, the shortest of DETOURS either way) after
        which the agent fits behind that face, the box fits all the way, and the agent can push it
        back: the box against a wall or furniture is first moved to where its far face is in reach.
        None if there is none."""
        size = self.box.size
        k = wanted["k"]
        for s in self.DETOURS:
            for side in (1, 3):  # faces k + 1 (push along +t) and k + 3 (along -t)
                kk = (k + side) % 4
                n2 = box_face(size, bh, kk)[0]
                sideways = {"kind": "shift", "k": kk, "offset": 0.0, "amount": float(s), "n": n2}
                there = b + s * n2
                fits = all(self.mover.box_fits(b + f * s * n2, bh, size) for f in np.linspace(0.25, 1.0, 4))
                if not (fits and self._reachable(sideways, b, bh, now)):
                    continue
                if not self._reachable(wanted, there, bh, now):
                    continue
                # the agent, behind the box after the sideways push, walks round one of its ends to the face
                h2, hk = 0.5 * size[kk % 2] + self.radius + 0.15, 0.5 * size[k % 2] + self.radius + 0.15
                if not any(self.mover.room(there + f * h2 * n2 - hk * wanted["n"]) for f in (-1.0, 1.0)):
                    continue
                pushed = there + wanted["n"] * wanted["amount"]
                back = {"kind": "shift", "k": (kk + 2) % 4, "offset": 0.0, "amount": float(s), "n": -n2}
                if self._reachable(back, pushed, bh, now):
                    self.then = k
                    return sideways
        return None


class Rester:
    """Takes the agent to its rest pose after settling: `contact` stands still where it is,
    `step_back` backs away from the box to a gap of `step_back`, `point` walks round the box to
    `rest_point`. `done` once there and still."""

    def __init__(self, config: SettleConfig):
        self.config = config
        self.env = None
        self.done = False

    def bind(self, env) -> None:
        self.env = env
        self.box = env.scene.box(env.box_name)
        self.mover = _Mover(env)
        self.drive = self.mover.drive
        self.radius = self.mover.radius

    def reset(self) -> None:
        self.done = False

    def __call__(self, obs) -> np.ndarray:
        from boxpush2d.scenes.geometry import point_polygon_distance, rect_polygon

        env, cfg = self.env, self.config
        w = env.world
        ax, ay, ah = w.pose(env.agent_name)
        bx, by, bh = w.pose(env.box_name)
        vx, vy, spin = w.velocity(env.agent_name)
        still = math.hypot(vx, vy) < 0.01 and abs(spin) < 0.02 and abs(float(env.mode.speed[0])) < 0.01
        if cfg.rest == "contact":
            self.done = still
            return self.drive.act(0.0, 0.0)
        a, b = np.array([ax, ay]), np.array([bx, by])
        if cfg.rest == "step_back":
            gap = point_polygon_distance((ax, ay), rect_polygon((bx, by), self.box.size, bh)) - self.radius
            if gap < cfg.step_back:
                away = a - b
                e = wrap_angle(math.atan2(-away[1], -away[0]) - ah)  # keep facing the box, back off
                return self.drive.act(0.5 * e if abs(e) < 0.5 else 0.0, -min(0.4, 1.5 * (cfg.step_back - gap) + 0.05))
            self.done = still
            return self.drive.act(0.0, 0.0)
        action, arrived = _walk_round(self.mover, env, self.box, cfg.rest_point, cfg.walk_speed)
        self.done = arrived and still
        return action
