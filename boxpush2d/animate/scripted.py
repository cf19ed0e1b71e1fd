"""Scripted stand-ins for the push and navigation policies (discrete6 actions).

They are callables obs -> action like a trained policy, but privileged: `bind(env)` hands them the
phase's env, and they read the simulator state (poses, the goal, the obstacles) instead of the
observation. The controller calls `bind(env)` and `reset()` at the start of every phase.

- :class:`ScriptedPusher` is greedy: it pushes the box straight at its current goal, turning it
  first (in open space) so that a face points there, and at an oriented goal turns it to the goal's
  orientation. It only looks at obstacles to choose a face it can stand behind, to keep the box off
  them and to walk round them, so it needs waypoints to get a box through a cluttered room.
- :class:`ScriptedNavigator` walks to the env's goal point (the pushing side of the box) along a
  shortest path on the occupancy grid, round obstacles and boxes where they stand, replanned every
  second.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from boxpush2d.animate.planner import WALK_MARGIN, agent_path
from boxpush2d.scenes.geometry import point_polygon_distance, rect_polygon, wrap_angle
from boxpush2d.scenes.occupancy import OccupancyGrid, grid_cell

FORWARD, BACKWARD, LEFT, RIGHT, CLOCKWISE, ANTICLOCKWISE = range(6)
_AXIS_ACTIONS = ((0.0, FORWARD), (math.pi / 2, LEFT), (math.pi, BACKWARD), (-math.pi / 2, RIGHT))
TURN_TOLERANCE = 0.35  # [rad] a move more than this off the agent's nearest axis turns the agent first


def steer(heading: float, direction, turn: bool = True) -> int:
    """The discrete6 action that moves an agent with `heading` along world `direction`: the agent-frame
    axis nearest to it, after turning the agent when it is more than TURN_TOLERANCE off that axis."""
    rel = wrap_angle(math.atan2(direction[1], direction[0]) - heading)
    axis, action = min(_AXIS_ACTIONS, key=lambda a: abs(wrap_angle(rel - a[0])))
    off = wrap_angle(rel - axis)
    if turn and abs(off) > TURN_TOLERANCE:
        return ANTICLOCKWISE if off > 0 else CLOCKWISE
    return action


def face(heading: float, angle: float) -> int | None:
    """A turn that brings `heading` to within TURN_TOLERANCE of `angle` (mod pi/2), or None."""
    off = (wrap_angle(angle - heading) + math.pi / 4) % (math.pi / 2) - math.pi / 4  # any of four axes may lead
    if abs(off) <= TURN_TOLERANCE:
        return None
    if abs(off) > math.pi / 4 - 0.15:  # halfway between two axes: always the same way round
        return ANTICLOCKWISE
    return ANTICLOCKWISE if off > 0 else CLOCKWISE


class ScriptedPusher:
    """Greedy pusher: turn the box until a face points at the goal, then push that face straight.

    In this physics a push through the middle of a face never turns the box (floor friction resists
    a torque up to mu·m·g·k), so the pusher separates the two: it turns the box in place with strokes
    near opposite ends of its long sides (offset beyond the radius of gyration k) until one face's
    normal points at the goal, or near an oriented goal until the box has the goal's orientation, and
    then pushes the face that points most nearly at the goal through its middle.
    """

    # it reads the state and steers the box on its way itself: the controller's drift re-plan
    # (ControllerConfig.drift_distance) is for policies that see only their observations
    keeps_course = True
    STEER_RANGE = 3.0  # [m] from an oriented goal, the pusher keeps the box at the goal's orientation
    ALIGN = (0.35, 0.12)  # [rad] heading error that starts / ends turning the box on the way
    LOOK = 0.5  # [m] a face is judged by the clearance this far along its push
    OPEN_WEIGHT = 1.0  # score lost per unit of clearance lost per metre pushed
    JAM_TIME = 4.0  # [s] without progress near an obstacle, the box is jammed
    UNJAM_TIME = 2.5  # [s] of pushing it away from the obstacles then
    LEAD = 0.15  # [s] the box's turn is judged where its spin takes it this much later
    STAND_OFF = 0.35  # [m] where the agent lines up before closing in
    STROKE_TIME = 2.5  # [s] longest push of one turning stroke
    STROKE_TURN = 0.35  # [rad] a turning stroke ends after this much turn
    STROKE_OFFSET = 0.9  # of the half side: where a turning stroke pushes
    LATERAL_SLACK = 0.1  # [m] of contact offset tolerated before a sideways step
    FACE_HYSTERESIS = 0.15  # another face must be this much better (cosine) to take over
    NEAR = 1.0  # [m] closer than this to a waypoint, the box is not turned any more
    WALK = 1.2  # [m] to a place farther than this the agent walks along a grid path
    DETOUR = 2.5  # [m] a stroke side whose way there is this much longer than the straight line is skipped
    BLOCKED_TIME = 5.0  # [s] ... for this long
    TURN_ON_THE_WAY = 0.6  # [rad] smaller turns push the box on towards the goal as they turn it

    def __init__(self):
        self.env = None
        self.walker = GridWalker()
        self.reset()

    def bind(self, env) -> None:
        self.env = env
        self.walker.bind(env)
        spec = env.scene
        others = tuple(b for b in spec.boxes if b.name != env.box_name)
        # the grid of obstacles, walls and other boxes, and its clearance map [m]: the settler reads them too
        self.grid = OccupancyGrid.of(spec.replace(boxes=others, goal=None, goals=()), grid_cell(spec), boxes=True)
        self.clearance = self.grid.clearance()
        self._away = np.gradient(self.clearance)  # (d/dy, d/dx): away from obstacles

    def _free(self, point, radius: float) -> bool:
        """Whether the agent fits at `point` (obstacles, walls and the other boxes where they started)."""
        spec = self.env.scene
        if not (radius <= point[0] <= spec.arena.width - radius and radius <= point[1] <= spec.arena.height - radius):
            return False
        return bool(self.clearance[self.grid.index(point)] >= radius + GridWalker.MARGIN)

    def _stand(self, ctx, k: int, offset: float, stand_off: float = 0.1):
        """Where the agent stands to push face k, `offset` m along the face from its middle."""
        _, _, b, bh, size, r, _ = ctx
        n, t, half_n, half_t = box_face(size, bh, k)
        return b - n * (half_n + r + stand_off) + offset * t

    def reset(self) -> None:
        self.walker.reset()
        self.turning = False
        self.history: deque[tuple[float, float]] = deque()
        self.unjam_until = -math.inf
        self.face: int | None = None
        self._blocked: dict[int, float] = {}  # side -> until when it is too far round to stroke from
        self.side = 1
        self.stroke: dict | None = None

    def __call__(self, obs):
        env = self.env
        if env is None:
            raise RuntimeError("ScriptedPusher needs bind(env) before it acts")
        w = env.world
        ax, ay, ah = w.pose(env.agent_name)
        bx, by, bh = w.pose(env.box_name)
        box = env.scene.box(env.box_name)
        r = env.scene.agent(env.agent_name).radius
        g = env.scene.goal
        gx, gy = env.goal_point()
        dist = math.hypot(gx - bx, gy - by)
        heading = math.atan2(gy - by, gx - bx)
        ctx = (np.array([ax, ay]), ah, np.array([bx, by]), bh, box.size, r, w.time)
        spin = w.velocity(env.box_name)[2]
        self._angle_ahead = bh + spin * self.LEAD  # where the box's turn is heading
        if g.angle is not None and dist < self.STEER_RANGE:
            error = env.orientation_error()  # turn to the goal's orientation
            start, stop = 0.7 * g.tolerance.angle, 0.4 * g.tolerance.angle
        elif dist > self.NEAR:
            error = wrap_angle(4 * (heading - bh)) / 4  # turn a face towards the goal
            start, stop = self.ALIGN
        else:
            error, start, stop = 0.0, math.inf, math.inf
        error = wrap_angle(error - spin * self.LEAD)
        if abs(error) > start:
            self.turning = True
        elif abs(error) < stop:
            self.turning, self.stroke = False, None
        room = self.clearance[self.grid.index((bx, by))]
        if self.turning and room < 0.5 * math.hypot(*box.size) + 0.5 * r:
            self.turning, self.stroke = False, None  # no room to walk round the box here: push on
        heading = self._unjam(w.time, dist, room, box.size, heading, (bx, by))
        if self.turning:
            toward = np.array([math.cos(heading), math.sin(heading)]) if dist > g.tolerance.position else None
            action = self._turn(ctx, error, toward)
            if action is not None:
                return action  # else there is no room to turn the box here: push on
        self.face = self._best_face(ctx, heading)
        n, t, half_n, half_t = box_face(box.size, bh, self.face)
        return self._push_face(ctx, n, t, half_n, half_t, 0.0)[0]

    def _unjam(self, now: float, dist: float, room: float, size, heading: float, where) -> float:
        """The heading to push along: along and away from the obstacles for UNJAM_TIME when the box,
        close to them, has not got closer to its goal for JAM_TIME."""
        h = self.history
        h.append((now, dist))
        while len(h) > 1 and h[1][0] <= now - self.JAM_TIME:
            h.popleft()
        jammed = h[0][0] <= now - self.JAM_TIME and h[0][1] - dist < 0.1 and room < 0.5 * math.hypot(*size) + 0.15
        if jammed and not self.turning:
            self.unjam_until = now + self.UNJAM_TIME
            h.clear()
        if now >= self.unjam_until:
            return heading
        i, j = self.grid.index(where)
        away = np.array([self._away[1][i, j], self._away[0][i, j]])
        if np.linalg.norm(away) < 1e-9:
            return heading
        away /= np.linalg.norm(away)
        along = np.array([-away[1], away[0]])  # slide along the obstacle, on towards the goal
        if along @ np.array([math.cos(heading), math.sin(heading)]) < 0:
            along = -along
        u = along + 0.5 * away
        return math.atan2(u[1], u[0])

    def _best_face(self, ctx, heading: float) -> int:
        """The face to push: the one pointing most nearly at the goal that the agent can stand behind."""
        b, bh, r = ctx[2], ctx[3], ctx[5]
        comfort = 0.5 * math.hypot(*ctx[4]) + r  # [m] closer than this to an obstacle, the box may catch
        here = min(self.clearance[self.grid.index(b)], comfort)
        score = []
        for k in range(4):  # pointing at the goal, and not into an obstacle
            a = bh + k * math.pi / 2
            ahead = min(self.clearance[self.grid.index(b + self.LOOK * np.array([math.cos(a), math.sin(a)]))], comfort)
            score.append(math.cos(a - heading) - self.OPEN_WEIGHT * max(here - ahead, 0.0) / self.LOOK)
        free = [k for k in range(4) if self._free(self._stand(ctx, k, 0.0), r) and score[k] > 0.0] or list(range(4))
        best = max(free, key=lambda k: score[k])
        if self.face in free and score[self.face] + self.FACE_HYSTERESIS >= score[best]:
            return self.face
        return best

    def _push_face(self, ctx, n, t, half_n: float, half_t: float, offset: float) -> tuple[int, bool]:
        """(action, pushing): push the face of the box that faces -n along n, `offset` m along t from its
        middle; first walk round to it and line up."""
        a, ah, b, _, _, r, _ = ctx
        rel = a - b
        along, lat = float(rel @ n), float(rel @ t)
        behind = -(half_n + r + self.STAND_OFF + 0.3) < along < -(half_n + 0.5 * r)
        if behind and abs(lat - offset) < 0.1 + 0.6 * half_t:
            turn = face(ah, math.atan2(n[1], n[0]))
            if turn is not None:
                return turn, False
            if abs(offset - lat) > self.LATERAL_SLACK:
                return steer(ah, math.copysign(1.0, offset - lat) * t, turn=False), False
            return steer(ah, n, turn=False), True
        stand = b - n * (half_n + r + self.STAND_OFF) + offset * t
        return self._go(ctx, stand, n), False

    def _go(self, ctx, target, facing) -> int:
        """Walk to `target`: straight when it is near and the way does not touch the box, else along a
        grid path round the box and the obstacles; facing `facing` when close."""
        a, ah, b, bh, size, r, _ = ctx
        to_target = target - a
        if np.linalg.norm(to_target) < 0.6:
            turn = face(ah, math.atan2(facing[1], facing[0]))
            if turn is not None:
                return turn
        clear = _segment_distance(b, a, target) >= 0.5 * math.hypot(*size) + r + 0.1
        far = bool(np.linalg.norm(to_target) > self.WALK)
        if far or not clear:
            return self.walker.step(target, turn=far)
        return steer(ah, to_target, turn=False)

    def _turn(self, ctx, error: float, toward=None) -> int | None:
        """Turn the box by `error` with strokes near one end of a long side: from the side that also
        moves the box `toward` (a unit vector) if one does and the turn is small, else alternately from
        both (in place); None when the agent can stand at neither."""
        _, _, b, bh, size, r, now = ctx
        long_face = 1 if size[0] >= size[1] else 0  # pushing along the box's y axis hits a long side

        def stroke(side):
            k = long_face + (1 - side)
            n, t, half_n, half_t = box_face(size, bh, k)
            offset = -math.copysign(self.STROKE_OFFSET * half_t, error)  # the torque turns by -offset
            return k, n, t, half_n, half_t, offset

        sides = [
            sd
            for sd in (self.side, -self.side)
            if self._free(self._stand(ctx, stroke(sd)[0], stroke(sd)[5]), r) and self._blocked.get(sd, -1.0) < now
        ]
        if not sides:
            self.stroke = None
            return None
        helps = [sd for sd in sides if toward is not None and stroke(sd)[1] @ toward > 0.3]
        st = self.stroke
        if helps and abs(error) <= self.TURN_ON_THE_WAY:
            self.side = helps[0]
        elif st is not None:
            done = (
                now - st["t"] > self.STROKE_TIME
                or abs(wrap_angle(self._angle_ahead - st["angle"])) > min(self.STROKE_TURN, abs(st["error"]))
                or np.linalg.norm(b - st["pos"]) > 0.4
            )
            if done:
                self.stroke = None
                if -self.side in sides:
                    self.side = -self.side
        if self.side not in sides:
            self.side = sides[0]
        _, n, t, half_n, half_t, offset = stroke(self.side)
        planned = self.walker.planned
        action, pushing = self._push_face(ctx, n, t, half_n, half_t, offset)
        if self.walker.planned != planned and self.walker.detour > self.DETOUR:
            self._blocked[self.side] = now + self.BLOCKED_TIME  # that side is a long way round: not now
            self.stroke = None
        if pushing and self.stroke is None:
            self.stroke = {"t": now, "angle": bh, "error": error, "pos": b.copy()}
        return action


def box_face(size, box_angle: float, k: int):
    """Face k of a box (k = 0..3: pushed along the box's +x, +y, -x, -y axis): the push direction n,
    the face's direction t (n turned by +90 degrees), and the half extents along n and t."""
    a = box_angle + (k % 4) * math.pi / 2
    n = np.array([math.cos(a), math.sin(a)])
    t = np.array([-n[1], n[0]])
    half_n, half_t = (0.5 * size[0], 0.5 * size[1]) if k % 2 == 0 else (0.5 * size[1], 0.5 * size[0])
    return n, t, half_n, half_t


def _segment_distance(p, a, b) -> float:
    ab = b - a
    t = float(np.clip((p - a) @ ab / max(ab @ ab, 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(a + t * ab - p))


class GridWalker:
    """Walks an agent to a point along a shortest grid path round obstacles and boxes where they
    stand (replanned every REPLAN_EVERY decisions or when the point moves)."""

    REPLAN_EVERY = 10  # decisions
    LOOKAHEAD = 0.8  # [m]
    MARGIN = WALK_MARGIN  # [m] kept between the agent and what it walks round

    def __init__(self):
        self.env = None
        self.reset()

    def bind(self, env) -> None:
        self.env = env
        self._cell = max(grid_cell(env.scene), 0.1)

    def reset(self) -> None:
        self._path: np.ndarray | None = None
        self._goal: np.ndarray | None = None
        self._age = 0
        self.detour = 0.0  # [m] the last plan's length beyond the straight line (inf: no path)
        self.planned = 0  # plans made

    def _plan(self, start, goal) -> np.ndarray | None:
        env = self.env
        boxes = []
        for b in env.scene.boxes:
            x, y, ang = env.world.pose(b.name)
            boxes.append(b.model_copy(update={"position": (x, y), "angle": ang}))
        now = env.scene.replace(boxes=tuple(boxes), goal=None, goals=())
        grid = OccupancyGrid.of(now, self._cell, boxes=True)
        return agent_path(grid, grid.clearance(), now.agent(env.agent_name).radius, start, goal, self.MARGIN)

    def step(self, target, turn: bool = True) -> int:
        """The discrete6 action towards `target` [m] (turning the agent to the way first if `turn`)."""
        ah = self.env.world.pose(self.env.agent_name)[2]
        a = np.array(self.env.world.pose(self.env.agent_name)[:2])
        return steer(ah, self.point(target) - a, turn)

    def point(self, target) -> np.ndarray:
        """The point [m] to head for now on the way to `target`."""
        ax, ay, _ = self.env.world.pose(self.env.agent_name)
        a = np.array([ax, ay])
        goal = np.asarray(target, dtype=float)
        moved = self._goal is None or np.linalg.norm(goal - self._goal) > 0.3
        if moved or self._age >= self.REPLAN_EVERY:
            self._path, self._goal, self._age = self._plan(a, goal), goal, 0
            self.planned += 1
            steps = np.diff(np.vstack([a, self._path]), axis=0) if self._path is not None else None
            self.detour = math.inf if steps is None else float(np.linalg.norm(steps, axis=1).sum()) - math.dist(a, goal)
        self._age += 1
        if self._path is None:
            return goal
        d = np.linalg.norm(self._path - a, axis=1)
        k = int(np.argmin(d))
        ahead = np.flatnonzero(d[k:] >= self.LOOKAHEAD)
        return self._path[k + int(ahead[0])] if ahead.size else self._path[-1]


class ScriptedNavigator:
    """Walks to the env's goal point (the pushing side of the box) with a :class:`GridWalker`."""

    plans_its_way = True  # round obstacles: the controller gives it no walk waypoints

    def __init__(self):
        self.walker = GridWalker()

    def bind(self, env) -> None:
        self.walker.bind(env)

    def reset(self) -> None:
        self.walker.reset()

    def __call__(self, obs):
        if self.walker.env is None:
            raise RuntimeError("ScriptedNavigator needs bind(env) before it acts")
        return self.walker.step(self.walker.env.goal_point())


def box_gap(env) -> float:
    """Distance [m] between the agent's disc and the box's footprint (0 when touching)."""
    ax, ay, _ = env.world.pose(env.agent_name)
    bx, by, bh = env.world.pose(env.box_name)
    box = env.scene.box(env.box_name)
    poly = rect_polygon((bx, by), box.size, bh)
    return max(0.0, point_polygon_distance((ax, ay), poly) - env.scene.agent(env.agent_name).radius)
