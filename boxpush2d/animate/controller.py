"""The hierarchical controller of the animation process: navigate, then push, leg by leg, box by box.

For each box in order, the planner gives the legs (waypoints as intermediate goals, then the box's
pose). In a leg the navigation policy brings the agent to the pushing side of the box, seen from the
leg's goal, and the push policy takes the box to it. When contact is lost (the agent farther than
`lost_distance` from the box for `lost_time`) or the box stops getting closer to the leg's goal for
`stall_time`, or another box is moved (`disturb_distance`), navigation takes over again. With
waypoints on, a navigation policy that does not plan its own way walks through the waypoints of
the agent's grid path round what stands in the straight way.

Each phase runs in an env of the policy's own task, built from a SceneSpec of the world as it is
now with the leg's goal (`Push-v0` for pushing, `Navigate-v0` with `goal: behind_box` for
navigating) and the policy's env kwargs, so a trained policy sees exactly the observations it was
trained on. The box being moved comes first in that scene (the tasks observe the first box when
the goal is not a box's), and velocities carry over from phase to phase. One Episode records the
whole animation in the trajectory format that `boxpush2d video` and `view` read.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal

import gymnasium as gym
import numpy as np
from pydantic import Field

from boxpush2d.animate.planner import (
    BoxPlan,
    NoPathError,
    PlannerConfig,
    box_goals,
    direct_plan,
    fmt_point,
    plan_box,
    recovery_point,
    walk_waypoints,
)
from boxpush2d.animate.scripted import box_gap
from boxpush2d.animate.settle import SETTLE_ACTION_MODE, Rester, SettleConfig, Settler, angle_error
from boxpush2d.config import Closed
from boxpush2d.envs.base import behind_box_goal
from boxpush2d.episodes import Episode, EpisodeRecorder
from boxpush2d.errors import BoxPushError
from boxpush2d.physics.world import G
from boxpush2d.scenes.spec import AgentReachGoal, BoxPoseGoal, Goal, SceneSpec

Policy = Callable[[np.ndarray], Any]
PUSH_ENVS = ("boxpush2d/Push-v0", "boxpush2d/PushDense-v0")
NAVIGATE_ENVS = ("boxpush2d/Navigate-v0",)
# Env settings a phase decides itself; the rest comes from the policy's training config.
_PHASE_KEYS = ("scene", "scene_params", "randomize", "goal", "max_steps", "reward_floor", "render_mode")
_COLLISION_KINDS = ("agent-obstacle", "agent-wall")


@dataclass
class RolePolicy:
    """A policy for one role with the env it was trained in (`env_kwargs` as in its run config)."""

    act: Policy
    env_id: str
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    label: str = ""


class ControllerConfig(Closed):
    waypoints: bool = True  # False: one leg straight to each box's goal
    walk: bool = True  # with waypoints: a navigator that does not plan its own way gets walk waypoints
    box_time: Annotated[float, Field(gt=0)] = 240.0  # [s] of simulated time per box
    lost_distance: Annotated[float, Field(gt=0)] = 1.5  # [m] agent-box gap at which contact counts as lost
    lost_time: Annotated[float, Field(gt=0)] = 4.0  # [s]
    stall_time: Annotated[float, Field(gt=0)] = 12.0  # [s]
    stall_progress: Annotated[float, Field(ge=0)] = 0.1  # [m] the box must gain within stall_time
    pass_radius: Annotated[float, Field(gt=0)] = 1.5  # [m] a box beyond a waypoint this close has passed it
    # [m] a box that passes a waypoint farther from it than this has been carried off the path (a push
    # that overshoots a turn runs it into the wall beyond): it is planned again from where it is, at
    # most `max_replans` times per box (then the pass counts); 0: never
    replan_distance: Annotated[float, Field(ge=0)] = 0.6
    max_replans: Annotated[int, Field(ge=0)] = 4
    # [m] a box pushed this far to the side of its way to a waypoint (the line from where the push
    # began) is planned again from where it is, as one of those re-plans; 0: never. Not for a pusher
    # that keeps its own course (`keeps_course`: the scripted one reads the state and shifts and turns
    # the box on the way, which this would cut short). 0.6 was measured
    # against 0 (experiments/animation/probes/delivery_aisles_2M_{sampling,drift}.json): it caught the
    # library's cart pushed onto the south wall
    drift_distance: Annotated[float, Field(ge=0)] = 0.6
    # [m] on a leg to a waypoint the push goal runs this far ahead of the box's foot on the leg's line
    # (never past the waypoint), to keep a policy that heads for its goal on the line; 0 (default):
    # the goal is the waypoint itself. 2 m was measured against 0 (experiments/animation/README.md,
    # the `pursuit` files) and gained nothing clear, so it stays an option
    pursuit: Annotated[float, Field(ge=0)] = 0.0
    navigate_time: Annotated[float, Field(gt=0)] = 20.0  # [s] then the push policy takes over anyway...
    # ...plus this many times the straight way's length at the agent's max speed: a walk across a big
    # room is not cut short where the agent has not yet reached the box
    navigate_pace: Annotated[float, Field(ge=0)] = 2.0
    # [s] a navigation that has not come stall_progress closer to its goal in this long has timed out:
    # a navigator pinned against furniture or the box does not spend the whole navigate_time there
    navigate_stall_time: Annotated[float, Field(gt=0)] = 6.0
    # [m] a navigation that moves the box this far has shoved it ("shoved", a strike as a stall is):
    # a navigator going round a box pressed into an aisle pushed it 5 m along the aisle; 0: never
    shove_distance: Annotated[float, Field(ge=0)] = 1.0
    # a walk waypoint the navigator did not reach (it timed out: off through another door, pinned on
    # furniture) has the walk planned again from where the agent stands, this many times per
    # navigation; then the agent goes for the pushing side from there
    rewalks: Annotated[int, Field(ge=0)] = 2
    # the tag the policies' sensors see on the boxes other than the one being moved: the shipped
    # policies were trained with one box in the room, so another box tagged "box" looks like theirs
    others_sensed_as: Literal["box", "obstacle"] = "obstacle"
    # after a push on a box has stalled, the push policy's later phases on that box draw their actions
    # from its distribution instead of taking its mode: a mode that dithers at the box (turn left, turn
    # right, each undoing the other) stays in that loop, a draw leaves it (seeded by the run's seed)
    stall_sampling: bool = True
    disturb_distance: Annotated[float, Field(gt=0)] = 0.3  # [m] another box moved this far ends a push phase
    strikes: Annotated[int, Field(ge=1)] = 2  # stalls, losses or failed approaches on one leg: jammed
    jam_radius: Annotated[float, Field(gt=0)] = 1.0  # [m] jams this close count as the same place
    max_jams: Annotated[int, Field(ge=1)] = 3  # jams at one place: the box is given up as jammed there
    max_recoveries: Annotated[int, Field(ge=0)] = 8  # in all, per box
    recovery_tolerance: Annotated[float, Field(gt=0)] = 0.35  # [m] of the point a jammed box is pushed to
    planner: PlannerConfig = PlannerConfig()
    settle: SettleConfig = SettleConfig()


# Why a box does not end the clip at rest on its pose, by how its last settle phase ended (else
# "moved after settling": by the agent's rest step or another box's delivery).
NOT_SETTLED = {
    None: "not delivered",
    "budget": "settle time spent",
    "blocked": "no face in reach",
    "lost": "moved off its pose, not delivered again",
}


@dataclass
class AnimationResult:
    scene: SceneSpec
    episode: Episode
    boxes: list[str]
    delivered: list[str]
    time: float  # [s] simulated
    collisions: int  # agent-obstacle and agent-wall contacts begun
    plans: list[BoxPlan]
    phases: list[dict[str, Any]]
    policies: dict[str, str]
    waypoints: bool
    failures: dict[str, str] = field(default_factory=dict)  # box -> why it was not delivered
    # box -> position_error [m], angle_error [rad], speed [m/s] at the end of the clip, and settled
    final: dict[str, dict[str, Any]] = field(default_factory=dict)

    @property
    def success(self) -> bool:
        return self.delivered == self.boxes

    def summary(self) -> str:
        outcome = "success" if self.success else "FAILED"
        why = "".join(f", {box}: {reason}" for box, reason in self.failures.items())
        return (
            f"{self.scene.name}: {outcome}, {len(self.delivered)}/{len(self.boxes)} boxes delivered"
            f" ({', '.join(self.delivered) or 'none'}){why}, time {self.time:.1f} s, {self.collisions} collisions,"
            f" waypoints {'on' if self.waypoints else 'off'}, push: {self.policies['push']},"
            f" navigate: {self.policies['navigate']}"
            + "".join(
                f"; {box} at the end: {f['position_error']:.3f} m, {f['angle_error']:.3f} rad, {f['speed']:.3f} m/s"
                + ("" if f["settled"] else f" (not settled: {f['why']})")
                for box, f in self.final.items()
            )
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "scene": self.scene.name,
            "success": self.success,
            "boxes": self.boxes,
            "delivered": self.delivered,
            "failures": self.failures,
            "time": self.time,
            "collisions": self.collisions,
            "waypoints": self.waypoints,
            "policies": self.policies,
            "legs": sum(len(p.legs()) for p in self.plans),
            "phases": len(self.phases),
            "final": self.final,
        }


class Animator:
    """Runs the animation of one scene with a push and a navigation policy."""

    def __init__(
        self,
        scene: SceneSpec,
        push: RolePolicy,
        navigate: RolePolicy,
        config: ControllerConfig | None = None,
        order: list[str] | tuple[str, ...] | None = None,
        seed: int = 0,
    ):
        self.scene = scene
        self.push, self.navigate = push, navigate
        self.config = config or ControllerConfig()
        self.goals = box_goals(scene, order)
        self.settle = self.config.settle.for_scene(scene)
        self.seed = seed
        _check_role("push", push, PUSH_ENVS)
        _check_role("navigate", navigate, NAVIGATE_ENVS)

    # --- the world between phases ---------------------------------------------------------------
    def _start(self) -> None:
        s = self.scene
        self.poses = {a.name: (*a.position, a.angle) for a in s.agents} | {
            b.name: (*b.position, b.angle) for b in s.boxes
        }
        self.velocities = {n: (0.0, 0.0, 0.0) for n in self.poses}
        self.t0 = 0.0
        self.collisions = 0
        self.touching: set[str] = set()
        self.recorder = EpisodeRecorder([a.name for a in s.agents] + [b.name for b in s.boxes])
        self.phases: list[dict[str, Any]] = []
        self.replans = 0
        self.stalls = 0  # pushes of the current box that stalled
        self.rng = np.random.default_rng(self.seed)  # the seeds of sampled actions
        self._checked: set[str] = set()

    def _now(self, box: str, goal: Goal | None) -> SceneSpec:
        """The scene as the world is now, the box `box` first, with `goal`."""
        s = self.scene
        agents = tuple(a.model_copy(update=_pose_update(self.poses[a.name])) for a in s.agents)
        boxes = [b.model_copy(update=_pose_update(self.poses[b.name])) for b in s.boxes]
        boxes.sort(key=lambda b: b.name != box)
        return s.replace(agents=agents, boxes=tuple(boxes), goal=goal, goals=())

    def _env(self, role: RolePolicy, box: str, goal: Goal, kind: str):
        kwargs = {k: v for k, v in role.env_kwargs.items() if k not in _PHASE_KEYS}
        scene = self._now(box, goal)
        if self.config.others_sensed_as != "box":  # the moved box keeps its own tag
            others = (b.model_copy(update={"tag": self.config.others_sensed_as}) for b in scene.boxes[1:])
            scene = scene.replace(boxes=(scene.boxes[0], *others))
        kwargs.update(
            scene=scene,
            randomize={"box_angle": False, "goal_angle": False, "agent_angle": False},
            goal="behind_box" if kind == "navigate" and isinstance(goal, BoxPoseGoal) else "scene",
            max_steps=10**9,
            reward_floor=None,
        )
        env = gym.make(role.env_id, **kwargs).unwrapped
        obs, _ = env.reset(seed=self.seed)
        for name, (vx, vy, w) in self.velocities.items():
            body = env.world.body(name)
            body.velocity, body.angular_velocity = (vx, vy), w
        if kind not in self._checked:
            model = getattr(role.act, "model", None)
            if model is not None and model.observation_space.shape != env.observation_space.shape:
                raise BoxPushError(
                    f"the {kind} policy ({role.label}) expects observations of shape {model.observation_space.shape}"
                    f" but its env gives {env.observation_space.shape} in scene '{self.scene.name}'"
                )
            self._checked.add(kind)
        for hook in ("bind", "reset"):
            fn = getattr(role.act, hook, None)
            if fn is not None:
                fn(env) if hook == "bind" else fn()
        return env, obs

    # --- one phase ------------------------------------------------------------------------------
    def _passed(self, x: float, y: float, line) -> bool:
        """A waypoint is passed when the box at (x, y) is beyond it along its leg and within `pass_radius`."""
        if line is None:
            return False
        (sx, sy), (wx, wy) = line
        beyond = (x - wx) * (wx - sx) + (y - wy) * (wy - sy) > 0
        return beyond and math.hypot(x - wx, y - wy) < self.config.pass_radius

    def _off_course(self, xy, line) -> bool:
        """A waypoint passed farther than replan_distance from it, while re-plans are left."""
        d = self.config.replan_distance
        return d > 0 and self.replans < self.config.max_replans and math.dist(xy, line[1]) > d

    def _drifted(self, xy, way) -> bool:
        """The box at xy is drift_distance or more to the side of `way` (from, to), short of its end,
        while re-plans are left."""
        d = self.config.drift_distance
        if d <= 0 or way is None or self.replans >= self.config.max_replans:
            return False
        (sx, sy), (wx, wy) = way
        ux, uy = wx - sx, wy - sy
        length = math.hypot(ux, uy)
        if length < 1e-9:
            return False
        along = ((xy[0] - sx) * ux + (xy[1] - sy) * uy) / length
        side = abs((xy[0] - sx) * uy - (xy[1] - sy) * ux) / length
        return side >= d and along < length

    def _phase(self, kind: str, box: str, goal: Goal, deadline: float, leg: int, line=None) -> str:
        cfg = self.config
        role = self.push if kind == "push" else self.navigate
        env, obs = self._env(role, box, goal, kind)
        start_step, start = self._begin(env)
        watch = _Watch(cfg, 0.5 * math.hypot(*self.scene.box(box).size), goal.orientation() is not None)
        pinned = _Stall(cfg.navigate_stall_time, cfg.stall_progress)
        limit = cfg.navigate_time
        others = {b.name: self.poses[b.name][:2] for b in self.scene.boxes if b.name != box}
        first = True
        carrot = _Pursuit(line, cfg.pursuit, goal) if kind == "push" and line is not None and cfg.pursuit > 0 else None
        sample = getattr(role.act, "sample", None) if kind == "push" and cfg.stall_sampling and self.stalls else None
        steers = getattr(role.act, "keeps_course", False)
        way = (tuple(env.world.pose(box)[:2]), line[1]) if kind == "push" and line is not None and not steers else None
        shove = tuple(env.world.pose(box)[:2]) if kind == "navigate" and cfg.shove_distance > 0 else None
        while True:
            moved = carrot(env.world.pose(box)[:2]) if carrot is not None else None
            if moved is not None:
                obs = env.move_goal(moved)
            action = role.act(obs) if sample is None else sample(obs, int(self.rng.integers(2**31)))
            obs, terminated, info = self._step(env, action, kind, first)
            if first and kind == "navigate":
                limit += cfg.navigate_pace * info["goal_distance"] / self.scene.agent().max_speed
            first = False
            now = self.t0 + env.world.time
            if terminated or (kind == "push" and self._passed(*env.world.pose(box)[:2], line)):
                outcome = "reached" if kind == "push" else "arrived"
                if not terminated and self._off_course(env.world.pose(box)[:2], line):
                    outcome = "off course"
            elif now >= deadline:
                outcome = "budget"
            elif self._drifted(env.world.pose(box)[:2], way):
                outcome = "off course"
            elif kind == "navigate":
                late = now - start > limit or pinned(now, info["goal_distance"])
                outcome = "timeout" if late else None
                if shove is not None and math.dist(env.world.pose(box)[:2], shove) > cfg.shove_distance:
                    outcome = "shoved"
            elif any(math.dist(env.world.pose(n)[:2], p) > cfg.disturb_distance for n, p in others.items()):
                outcome = "disturbed"  # the agent is pushing another box: handed back to navigation
            else:
                outcome = watch(now, box_gap(env), info)
            if outcome is not None:
                break
        self._end(env, kind, box, leg, start_step, start, outcome)
        self.stalls += kind == "push" and outcome == "stalled"
        return outcome

    def _walk(self, box: str, goal: Goal, deadline: float, leg: int) -> str:
        """The navigation of a leg. With waypoints on, the agent first walks through the waypoints of
        its grid path round what stands in the straight way (:func:`walk_waypoints`), each a phase with
        an agent_reach goal there, then to the pushing side of the box. A walk waypoint that times out
        has the walk planned again from where the agent stands, `rewalks` times; then the agent goes
        for the pushing side from there. A navigator that plans its own way (`plans_its_way`) gets no
        walk waypoints."""
        if self.config.walk and self.config.waypoints and not getattr(self.navigate.act, "plans_its_way", False):
            tolerance = {"position": self.config.planner.tolerance}
            for _ in range(1 + self.config.rewalks):
                spec = self._now(box, goal)
                outcome = "arrived"
                for p in walk_waypoints(spec, behind_box_goal(spec).goal.position, self.config.planner):
                    outcome = self._phase(
                        "navigate", box, AgentReachGoal(position=p, tolerance=tolerance), deadline, leg
                    )
                    if outcome != "arrived":
                        break
                if outcome in ("budget", "shoved"):
                    return outcome
                if outcome != "timeout":
                    break
        return self._phase("navigate", box, goal, deadline, leg)

    def _begin(self, env) -> tuple[int, float]:
        if not self.recorder.time:
            self.recorder.state(env, self.t0)
        return self.recorder.steps, self.t0

    def _step(self, env, action, kind: str, first: bool):
        """One decision of a phase env, recorded with the phase's label: (obs, terminated, info)."""
        obs, reward, terminated, _, info = env.step(action)
        began = list(info["contacts_began"])
        if first:  # a contact that went on across the switch did not begin now
            for touching in self.touching:
                if touching in began:
                    began.remove(touching)
        self.touching = set(info["touching"])
        self.collisions += sum(began.count(k) for k in _COLLISION_KINDS)
        self.recorder.step(action, reward, info, began, self.collisions, success=False, targets=0, phase=kind)
        self.recorder.state(env, self.t0)
        return obs, terminated, info

    def _end(self, env, kind: str, box: str, leg: int, start_step: int, start: float, outcome: str) -> None:
        w = env.world
        self.poses = {n: w.pose(n) for n in self.poses}
        self.velocities = {n: w.velocity(n) for n in self.poses}
        self.t0 += w.time
        self.phases.append(
            {
                "role": kind,
                "box": box,
                "leg": leg,
                "start_step": start_step,
                "end_step": self.recorder.steps,
                "start_time": start,
                "end_time": self.t0,
                "outcome": outcome,
            }  # fmt: skip
        )

    def _hold(self, kind: str, controller, goal: Goal, time_limit: float) -> str:
        """Runs the settle or rest controller (continuous actions through the push env's drive) until
        it is done ("settled" / "rested"), finds no stroke it can make ("blocked": every face that
        would help is out of the agent's reach) or `time_limit` [s] has passed ("budget")."""
        role = RolePolicy(controller, self.push.env_id, {**self.push.env_kwargs, "action_mode": SETTLE_ACTION_MODE})
        env, obs = self._env(role, goal.box, goal, kind)
        start_step, start = self._begin(env)
        first, outcome = True, "budget"
        while env.world.time < time_limit:
            obs, _, _ = self._step(env, controller(obs), kind, first)
            first = False
            if controller.done:
                outcome = "settled" if kind == "settle" else "rested"
                break
            if getattr(controller, "stuck", False):
                outcome = "blocked"
                break
        self._end(env, kind, goal.box, -2, start_step, start, outcome)
        return outcome

    def _settle(self, goal: Goal) -> None:
        """Brings a delivered box to rest on its pose within the animation tolerance, then the agent to
        its rest pose."""
        cfg = self.settle
        if not cfg.enabled:
            return
        exact = goal.model_copy(update={"tolerance": cfg.tolerance})
        self.settled[goal.box] = self._hold("settle", Settler(cfg), exact, cfg.time)
        self._hold("rest", Rester(cfg), exact, cfg.rest_time)

    def final_errors(self) -> dict[str, dict[str, float | bool]]:
        """Per box at the end of the clip: position error [m], angle error [rad] (either end leading at
        a symmetric goal), speed [m/s], whether it rests within the animation tolerance, and why not
        (`why`, one of NOT_SETTLED; None when it does)."""
        cfg = self.settle
        out = {}
        for g in self.goals:
            x, y, angle = self.poses[g.box]
            vx, vy, _ = self.velocities[g.box]
            pos = math.dist((x, y), g.position)
            ang = abs(angle_error(g.angle, g.symmetric, angle))
            speed = math.hypot(vx, vy)
            within = pos <= cfg.tolerance.position and ang <= cfg.tolerance.angle
            settled = within and speed < cfg.still_speed
            outcome = self.settled.get(g.box)
            why = None if settled else NOT_SETTLED.get(outcome, "moved after settling")
            out[g.box] = {"position_error": pos, "angle_error": ang, "speed": speed, "settled": settled, "why": why}
        return out

    def _leg_done(self, box: str, goal: Goal, line=None) -> bool:
        from boxpush2d.physics import World

        spec = self._now(box, goal)
        finished = spec.goal.finished(spec, World(spec), spec.agent().name, False)
        return finished or self._passed(*self.poses[box][:2], line)

    # --- the whole animation --------------------------------------------------------------------
    def plan(self, box: str, goal: Goal) -> BoxPlan:
        now = self._now(box, goal)
        if self.config.waypoints:
            return plan_box(now, box, goal, self.config.planner)
        return direct_plan(now, box, goal)

    def run(self) -> AnimationResult:
        self._start()
        self.settled: dict[str, str] = {}  # box -> how its last settle phase ended
        delivered, plans, reasons = [], [], {}
        for goal in self.goals:
            reason = self._deliver(goal, plans)
            if reason is None:
                delivered.append(goal.box)
                self._settle(goal)
            else:
                reasons[goal.box] = reason
        for goal in self.goals:  # a box moved off its pose while a later one was delivered is settled again
            if goal.box in delivered and not self.final_errors()[goal.box]["settled"]:
                # pushed out of its tolerance (by a later box's delivery): delivered again first
                if not self._leg_done(goal.box, goal) and self._deliver(goal, plans) is not None:
                    self.settled[goal.box] = "lost"
                    continue
                self._settle(goal)
        if not self.recorder.time:  # nothing to do: every box already at its pose
            env, _ = self._env(self.navigate, self.goals[0].box, self.goals[0], "navigate")
            self.recorder.state(env, self.t0)
        rec = self.recorder
        if delivered == [g.box for g in self.goals]:
            rec.mark_success()
        policies = {"push": self.push.label, "navigate": self.navigate.label}
        final = self.final_errors()
        meta = {
            "agent": self.scene.agent().name,
            "box": self.goals[0].box,
            "return": rec.total_reward,
            "animation": {
                "boxes": [g.box for g in self.goals],
                "delivered": delivered,
                "collisions": self.collisions,
                "waypoints": self.config.waypoints,
                "policies": policies,
                "plans": [p.to_dict() for p in plans],
                "phases": self.phases,
                "failures": reasons,
                "final": final,
            },
        }
        episode = rec.episode(self.scene, self.seed, meta, env_id="boxpush2d/animate")
        return AnimationResult(
            scene=self.scene,
            episode=episode,
            boxes=[g.box for g in self.goals],
            delivered=delivered,
            time=float(self.t0),
            collisions=self.collisions,
            plans=plans,
            phases=self.phases,
            policies=policies,
            waypoints=self.config.waypoints,
            failures=reasons,
            final=final,
        )

    def _deliver(self, goal: Goal, plans: list[BoxPlan]) -> str | None:
        """Moves one box to its pose, following a plan; a box that jams is pushed free by another face
        (:func:`recovery_point`) and re-planned from where it is, as is a box that has no path because
        it stands pressed against something (`NoPathError.pinned`). None when delivered, else the
        reason it was not: "no path from (x, y)", "jammed at (x, y)", "timed out at (x, y)" or "too heavy at
        (x, y): ..." (the floor holds it with more than the agent can push)."""
        cfg = self.config
        box = goal.box
        deadline = self.t0 + cfg.box_time
        jams: list[tuple[float, float]] = []  # where the box stuck
        self.replans = 0  # plans made again because a push carried the box off its path
        self.stalls = 0
        tried: list[tuple[tuple[float, float], float]] = []  # (where, direction [rad]) of each recovery

        def jams_here() -> list[tuple[float, float]]:
            return [p for p in jams if math.dist(p, self.poses[box][:2]) < cfg.jam_radius]

        while True:
            if self._leg_done(box, goal):  # there already (no plan: its first leg may have no room behind)
                return None
            heavy = self._too_heavy(box)
            if heavy is not None:
                return heavy
            free = None  # where to push the box free from here, once looked for
            try:
                plan = self.plan(box, goal)
            except NoPathError as err:
                if not err.pinned:
                    return f"no path from {fmt_point(self.poses[box])}"
                plan = None  # pressed against something: pushed free first, then planned again
                if err.plan is not None:
                    last = len(jams_here()) + 1 >= cfg.max_jams
                    free = None if last else self._free_point(box, goal, tried)
                    if free is None:
                        # no room behind the box, and nothing frees it (or this is the last try here): tried as it is
                        plan = err.plan
            if plan is not None:
                plans.append(plan)
                outcome = self._follow(plan, deadline)
                if outcome == "delivered":
                    return None
                if outcome == "budget":
                    return f"timed out at {fmt_point(self.poses[box])}"
                if outcome == "off course":
                    self.replans += 1
                    continue
            where = (float(self.poses[box][0]), float(self.poses[box][1]))
            stuck = f"jammed at {fmt_point(where)}" if plan is not None else f"no path from {fmt_point(where)}"
            here = jams_here()
            jams.append(where)
            if len(here) + 1 >= cfg.max_jams or len(jams) > cfg.max_recoveries:
                return stuck
            if plan is not None or free is None:  # (the box has moved since, or it was not looked for)
                free = self._free_point(box, goal, tried)
            if free is None:
                return stuck
            tried.append((where, math.atan2(free[1] - where[1], free[0] - where[0])))
            unjam = BoxPoseGoal(box=box, position=free, tolerance={"position": cfg.recovery_tolerance})
            if self._follow(direct_plan(self._now(box, unjam), box, unjam), deadline, leg=-1) == "budget":
                return f"timed out at {fmt_point(self.poses[box])}"

    def _too_heavy(self, box: str) -> str | None:
        """The reason a box cannot be moved at all where it stands, else None: the floor's friction on
        it (mu m g) is at least the most the agent's drive pushes with (its max_force)."""
        x, y = (float(v) for v in self.poses[box][:2])
        b, agent = self.scene.box(box), self.scene.agent()
        mu = self.scene.friction_at(x, y)
        need = mu * b.mass * G
        if need < agent.max_force:
            return None
        return (f"too heavy at {fmt_point((x, y))}: the floor's friction holds it with {mu:g} x {b.mass:g} kg x g = "
                f"{need:.0f} N, and agent '{agent.name}' pushes with at most {agent.max_force:.0f} N")  # fmt: skip

    def _free_point(self, box: str, goal: Goal, tried) -> tuple[float, float] | None:
        """Where to push the box free from where it stands (:func:`recovery_point`), away from the
        directions `tried` here before."""
        where = self.poses[box][:2]
        away = [a for p, a in tried if math.dist(p, where) < self.config.jam_radius]
        return recovery_point(self._now(box, goal), box, goal, away, self.config.planner)

    def _follow(self, plan: BoxPlan, deadline: float, leg: int = 0) -> str:
        """Runs the legs of `plan`: "delivered", "jammed" (a leg stalled, lost the box, moved another box
        or could not be approached `strikes` times), "off course" (a waypoint passed too far from it:
        planned again) or "budget" (the box's time ran out). `leg` -1 marks a recovery."""
        box = plan.box
        legs = plan.legs()
        points = [tuple(plan.path[0]), *plan.waypoints]
        k, role, strikes = 0, "navigate", 0
        while k < len(legs):
            if self.t0 >= deadline:
                return "budget"
            line = (points[k], points[k + 1]) if k + 1 < len(legs) and not plan.oriented(k) else None
            if self._leg_done(box, legs[k], line):
                k, strikes = k + 1, 0
                continue
            if role == "navigate":
                outcome = self._walk(box, legs[k], deadline, k if leg >= 0 else leg)
            else:
                outcome = self._phase(role, box, legs[k], deadline, k if leg >= 0 else leg, line)
            if outcome == "reached":
                k, strikes = k + 1, 0
            elif outcome in ("budget", "off course"):
                return outcome
            elif outcome in ("lost", "stalled", "timeout", "disturbed", "shoved"):
                strikes += 1
                if strikes >= self.config.strikes:
                    return "jammed"
                role = "navigate" if outcome != "timeout" else "push"
            else:  # arrived
                role = "push"
        return "delivered"


class _Pursuit:
    """The goal of a push along a leg: `ahead` m beyond the box's foot on the leg's line, never past
    the leg's end (the waypoint, where it stays). A new goal only once it has moved 0.1 m."""

    def __init__(self, line, ahead: float, goal: Goal):
        (sx, sy), (wx, wy) = line
        self.start, self.end = np.array([sx, sy], dtype=float), np.array([wx, wy], dtype=float)
        self.length = float(np.linalg.norm(self.end - self.start))
        self.u = (self.end - self.start) / max(self.length, 1e-9)
        self.ahead = max(ahead, goal.tolerance.position + 0.5)  # never reached before the waypoint
        self.goal, self.last = goal, self.end

    def __call__(self, xy) -> Goal | None:
        if self.length < 1e-9:
            return None
        foot = float(np.clip((np.asarray(xy, dtype=float) - self.start) @ self.u, 0.0, self.length))
        point = self.end if foot + self.ahead >= self.length else self.start + (foot + self.ahead) * self.u
        if point is self.last or (point is not self.end and float(np.linalg.norm(point - self.last)) < 0.1):
            return None
        self.last = point
        return self.goal.model_copy(update={"position": (float(point[0]), float(point[1]))})


class _Stall:
    """True once a distance still to go has not shrunk by `gain` [m] within `window` [s]."""

    def __init__(self, window: float, gain: float):
        self.window, self.gain = window, gain
        self.history: deque[tuple[float, float]] = deque()

    def __call__(self, now: float, to_go: float) -> bool:
        self.history.append((now, to_go))
        stalled = False
        while self.history and self.history[0][0] < now - self.window:
            stalled |= to_go > self.history.popleft()[1] - self.gain
        return stalled


class _Watch:
    """Tells when a push phase hands back to navigation: "lost" when the agent has been farther than
    lost_distance from the box for lost_time, "stalled" when the box (its distance to the goal, plus
    its turn still to make as an arc) has not gained stall_progress in stall_time."""

    def __init__(self, cfg: ControllerConfig, radius: float, oriented: bool):
        self.cfg, self.radius, self.oriented = cfg, radius, oriented
        self.lost_since: float | None = None
        self.stall = _Stall(cfg.stall_time, cfg.stall_progress)

    def __call__(self, now: float, gap: float, info: dict[str, Any]) -> str | None:
        cfg = self.cfg
        if gap <= cfg.lost_distance:
            self.lost_since = None
        elif self.lost_since is None:
            self.lost_since = now
        elif now - self.lost_since >= cfg.lost_time:
            return "lost"
        progress = info["goal_distance"] + (self.radius * abs(info["orientation_error"]) if self.oriented else 0.0)
        return "stalled" if self.stall(now, progress) else None


def _pose_update(pose) -> dict[str, Any]:
    return {"position": (float(pose[0]), float(pose[1])), "angle": float(pose[2])}


def _check_role(kind: str, role: RolePolicy, allowed: tuple[str, ...]) -> None:
    if role.env_id not in allowed:
        raise BoxPushError(
            f"the {kind} policy ({role.label or 'given'}) was trained on '{role.env_id}'; a {kind} policy must "
            f"come from {' or '.join(allowed)}"
        )
