"""The top-down physics world: a pymunk space built from a SceneSpec.

Physics decisions (see DESIGN.md): gravity is zero in the plane and the floor is modelled by
Coulomb friction joints to the static body (a PivotJoint limited to mu*m*g and a GearJoint limited
to mu*m*g*k, k the radius of gyration), with mu read from the floor zone under the body's centre
every step. Agents are driven by a force-limited velocity servo: a kinematic control body joined to
the agent by joints whose max_force bounds what the drive can push.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

from boxpush2d.errors import PhysicsGuardError
from boxpush2d.physics import categories as cat
from boxpush2d.physics.contacts import Contact, ContactLedger, pair_key
from boxpush2d.scenes.geometry import obstacle_polygon, point_in_polygon, rect_polygon, target_polygon
from boxpush2d.scenes.goals import Disc, Region
from boxpush2d.scenes.spec import SceneSpec

G = 9.81  # [m/s^2] gravity, acting only through the floor's normal force
ITERATIONS = 20  # solver iterations: heavy boxes against a force-limited drive need a stiff solve
MAX_SPEED_FACTOR = 2.0  # a pushed box may move this much faster than the fastest agent
TUNNEL_FRACTION = 0.5  # per step, a body may move at most this fraction of the thinnest feature


@dataclass
class _Body:
    name: str
    kind: str  # "agent" | "box"
    body: pymunk.Body
    shape: pymunk.Shape
    group: int
    mass: float
    gyration: float  # [m] radius of gyration k
    pivot: pymunk.PivotJoint  # floor friction (boxes) or drive (agents)
    gear: pymunk.GearJoint
    control: pymunk.Body | None = None  # agents only
    max_speed: float = 0.0
    max_angular_speed: float = 0.0
    mu: float = -1.0  # floor friction now applied to the joints


class World:
    """Physics of one scene. Small public surface: step, forces, drive, poses, energy, contacts.

    By default the world owns its Space. Given `space` and `offset`, it lives in a Space shared with
    other worlds (the batched core steps them all at once), shifted by `offset` [m] in the plane so
    that the worlds never meet; every pose it reports stays in the scene's own frame. A shared
    world gives each static shape its own static body, so that a contact read by body ids
    (`pymunk.batch`) names the wall or obstacle touched; `detach()` takes it out of the Space.
    """

    def __init__(self, spec: SceneSpec, space: pymunk.Space | None = None, offset: tuple[float, float] = (0.0, 0.0)):
        self.spec = spec
        self.shared = space is not None
        if space is None:
            space = pymunk.Space()
            space.gravity = (0.0, 0.0)
            space.iterations = ITERATIONS
        self.space = space
        self.offset = (float(offset[0]), float(offset[1]))
        self._objects: list = []  # everything this world added to the space, for detach()
        self.static_bodies: dict[str, pymunk.Body] = {}  # shared worlds: one per static shape, by name
        self.time = 0.0  # [s]
        self.steps = 0
        self.contacts = ContactLedger()
        self._kind_of: dict[pymunk.Shape, tuple[str, str, str]] = {}  # shape -> (name, kind, tag)
        self._bodies: dict[str, _Body] = {}
        self._energy: dict[str, float] = {}
        self.step_energy: dict[str, float] = {}
        self._build_static()
        for i, a in enumerate(spec.agents):
            self._add_agent(a, group=i + 1)
        for j, b in enumerate(spec.boxes):
            self._add_box(b, group=len(spec.agents) + j + 1)
        self._prev_pairs: set[tuple[str, str]] = set()
        self.max_dt = self._max_safe_dt()

    # --- construction -----------------------------------------------------------------------
    def _add(self, *objects) -> None:
        self.space.add(*objects)
        self._objects.extend(objects)

    def _static_body(self, name: str) -> pymunk.Body:
        if not self.shared:
            return self.space.static_body
        body = pymunk.Body(body_type=pymunk.Body.STATIC)
        self._add(body)
        self.static_bodies[name] = body
        return body

    def _shift(self, points) -> list[tuple[float, float]]:
        ox, oy = self.offset
        return [(float(x) + ox, float(y) + oy) for x, y in points]

    def _static_poly(self, verts, kind: str, name: str, tag: str, friction: float = 0.5, sensor: bool = False):
        shape = pymunk.Poly(self._static_body(name), self._shift(verts))
        shape.friction = friction
        shape.sensor = sensor
        shape.filter = pymunk.ShapeFilter(categories=cat.KIND_CATEGORY[kind])
        self._add(shape)
        self._kind_of[shape] = (name, kind, tag)
        return shape

    def _build_static(self) -> None:
        w, h, t = self.spec.arena.width, self.spec.arena.height, self.spec.arena.wall_thickness
        walls = {
            "wall_south": (-t, -t, w + t, 0.0),
            "wall_north": (-t, h, w + t, h + t),
            "wall_west": (-t, 0.0, 0.0, h),
            "wall_east": (w, 0.0, w + t, h),
        }
        for name, (x0, y0, x1, y1) in walls.items():
            self._static_poly([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], "wall", name, "wall")
        for ob in self.spec.obstacles:
            self._static_poly(obstacle_polygon(ob), "obstacle", ob.name, ob.tag, ob.friction)
        g = self.spec.goal
        if g is None:
            return
        target = g.target_square()
        if target is not None:
            self._static_poly(target_polygon(target), "target", "target", target.tag, sensor=True)
        region = g.sensor_region()
        if isinstance(region, Disc):
            shape = pymunk.Circle(self._static_body("goal"), region.radius, self._shift([region.center])[0])
        elif isinstance(region, Region):
            shape = pymunk.Poly(self._static_body("goal"), self._shift(region.polygon))
        else:
            return
        shape.sensor = True
        shape.filter = pymunk.ShapeFilter(categories=cat.GOAL)
        self._add(shape)
        self._kind_of[shape] = ("goal", "goal", "goal")

    def _add_agent(self, a, group: int) -> None:
        moment = pymunk.moment_for_circle(a.mass, 0.0, a.radius)
        body = pymunk.Body(a.mass, moment)
        body.position = self._shift([a.position])[0]
        body.angle = a.angle
        shape = pymunk.Circle(body, a.radius)
        shape.friction = a.friction
        shape.filter = pymunk.ShapeFilter(group=group, categories=cat.AGENT)
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        control.position = body.position
        pivot = pymunk.PivotJoint(control, body, (0, 0), (0, 0))
        pivot.max_bias = 0.0  # a pure velocity servo: no positional correction
        pivot.max_force = a.max_force
        gear = pymunk.GearJoint(control, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = a.max_force * a.radius  # [N m] torque limit of the drive
        self._add(body, shape, control, pivot, gear)
        k = a.radius / math.sqrt(2.0)
        self._register(_Body(a.name, "agent", body, shape, group, a.mass, k, pivot, gear, control,
                             a.max_speed, a.max_angular_speed))  # fmt: skip

    def _add_box(self, b, group: int) -> None:
        w, h = b.size
        body = pymunk.Body(b.mass, pymunk.moment_for_box(b.mass, (w, h)))
        body.position = self._shift([b.position])[0]
        body.angle = b.angle
        shape = pymunk.Poly.create_box(body, (w, h))
        shape.friction = b.friction
        shape.filter = pymunk.ShapeFilter(group=group, categories=cat.BOX)
        static = self.space.static_body
        pivot = pymunk.PivotJoint(static, body, (0, 0), (0, 0))
        pivot.max_bias = 0.0
        gear = pymunk.GearJoint(static, body, 0.0, 1.0)
        gear.max_bias = 0.0
        self._add(body, shape, pivot, gear)
        k = math.sqrt((w * w + h * h) / 12.0)
        self._register(_Body(b.name, "box", body, shape, group, b.mass, k, pivot, gear))

    def _register(self, rec: _Body) -> None:
        self._bodies[rec.name] = rec
        self._kind_of[rec.shape] = (rec.name, rec.kind, self._tag_of(rec))
        self._energy[rec.name] = 0.0
        self.step_energy[rec.name] = 0.0

    def _tag_of(self, rec: _Body) -> str:
        items = self.spec.agents if rec.kind == "agent" else self.spec.boxes
        return next(i.tag for i in items if i.name == rec.name)

    def _max_safe_dt(self) -> float:
        """The largest step at which the fastest body moves at most half of the thinnest feature."""
        v = max([a.max_speed for a in self.spec.agents]) * MAX_SPEED_FACTOR
        features = [a.radius for a in self.spec.agents] + [0.5 * min(b.size) for b in self.spec.boxes]
        features.append(0.5 * self.spec.arena.wall_thickness)
        return TUNNEL_FRACTION * min(features) / v

    def detach(self) -> None:
        """Take this world's bodies, shapes and joints out of its (shared) Space."""
        self.space.remove(*self._objects)
        self._objects = []

    def remove(self, name: str) -> None:
        """Take one body out of the Space (an agent that left mid-episode): its shape, drive and floor
        joints go with it; its record stays, frozen where it left, so its pose can still be read."""
        rec = self._record(name)
        parts = [p for p in (rec.body, rec.shape, rec.control, rec.pivot, rec.gear) if p is not None]
        self.space.remove(*parts)
        gone = {id(p) for p in parts}
        self._objects = [o for o in self._objects if id(o) not in gone]

    # --- queries ----------------------------------------------------------------------------
    @property
    def names(self) -> list[str]:
        return list(self._bodies)

    @property
    def shapes(self) -> list[pymunk.Shape]:
        """This world's shapes (a shared Space also holds other worlds')."""
        return list(self._kind_of)

    def record(self, name: str) -> _Body:
        """The body's record: pymunk body, shape, floor joints, drive, mass and gyration."""
        return self._record(name)

    def body(self, name: str) -> pymunk.Body:
        return self._record(name).body

    def _record(self, name: str) -> _Body:
        try:
            return self._bodies[name]
        except KeyError:
            raise KeyError(f"no body named '{name}'; bodies: {', '.join(self._bodies)}") from None

    def pose(self, name: str) -> tuple[float, float, float]:
        b = self._record(name).body
        x, y = b.position
        return (x - self.offset[0], y - self.offset[1], b.angle)

    def velocity(self, name: str) -> tuple[float, float, float]:
        b = self._record(name).body
        vx, vy = b.velocity
        return (vx, vy, b.angular_velocity)

    def energy(self, name: str) -> float:
        """Cumulative work [J] done against floor friction by this body (0 for agents)."""
        self._record(name)
        return self._energy[name]

    def friction_at(self, x: float, y: float) -> float:
        return self.spec.friction_at(x, y)

    def zone_at(self, x: float, y: float) -> str | None:
        for z in reversed(self.spec.floor.zones):
            if point_in_polygon(x, y, z.polygon):
                return z.name
        return None

    def shape_info(self, shape: pymunk.Shape) -> tuple[str, str, str] | None:
        """(name, kind, tag) of a shape of this world."""
        return self._kind_of.get(shape)

    def group_of(self, name: str) -> int:
        return self._record(name).group

    def touching_target(self, agent: str) -> bool:
        shape = self._record(agent).shape
        return any(self._kind_of.get(q.shape, ("", ""))[1] == "target" for q in self.space.shape_query(shape))

    # --- actions ----------------------------------------------------------------------------
    def apply_force(self, name: str, force: tuple[float, float]) -> None:
        """A world-frame force [N] at the body's centre, for the next step."""
        b = self._record(name).body
        b.apply_force_at_world_point(tuple(force), b.position)

    def apply_torque(self, name: str, torque: float) -> None:
        """A torque [N m] about the body's centre, for the next step."""
        self._record(name).body.torque += torque

    def drive(self, name: str, vx: float, vy: float, omega: float) -> None:
        """Ask an agent's servo for a world-frame velocity [m/s] and turn rate [rad/s].

        Both are clipped to the agent's limits; the servo then pushes with at most max_force, so a
        heavy box on a rough floor slows the agent down.
        """
        rec = self._record(name)
        if rec.control is None:
            raise ValueError(f"'{name}' is a {rec.kind}, not an agent: only agents have a drive")
        speed = math.hypot(vx, vy)
        if speed > rec.max_speed:
            vx, vy = vx * rec.max_speed / speed, vy * rec.max_speed / speed
        omega = max(-rec.max_angular_speed, min(rec.max_angular_speed, omega))
        rec.control.velocity = (vx, vy)
        rec.control.angular_velocity = omega

    # --- stepping ---------------------------------------------------------------------------
    def step(self, dt: float) -> ContactLedger:
        if not 0.0 < dt <= self.max_dt * (1 + 1e-9):
            raise ValueError(
                f"step dt={dt} s must be in (0, {self.max_dt:.4g}] s so that no body tunnels "
                f"through a wall at the scene's top speed"
            )
        before = {}
        for rec in self._bodies.values():
            if rec.kind == "box":
                x, y = rec.body.position
                mu = self.friction_at(x - self.offset[0], y - self.offset[1])
                if mu != rec.mu:
                    rec.mu = mu
                    rec.pivot.max_force = mu * rec.mass * G
                    rec.gear.max_force = mu * rec.mass * G * rec.gyration
                before[rec.name] = (x, y, rec.body.angle)
        self.space.step(dt)
        self.time += dt
        self.steps += 1
        for name, (x0, y0, a0) in before.items():
            rec = self._bodies[name]
            x, y = rec.body.position
            normal = rec.mu * rec.mass * G
            e = normal * (math.hypot(x - x0, y - y0) + rec.gyration * abs(rec.body.angle - a0))
            self.step_energy[name] = e
            self._energy[name] += e
        self.contacts = self._collect_contacts()
        self._guard()
        return self.contacts

    def _collect_contacts(self) -> ContactLedger:
        seen: dict[tuple[str, str], Contact] = {}
        prev = self._prev_pairs

        def visit(arb: pymunk.Arbiter) -> None:
            sa, sb = arb.shapes
            ia, ib = self._kind_of.get(sa), self._kind_of.get(sb)
            if ia is None or ib is None or ia[1] in cat.SENSOR_CATEGORIES or ib[1] in cat.SENSOR_CATEGORIES:
                return
            a, b, kind = pair_key(ia[0], ia[1], ib[0], ib[1])
            if (a, b) not in seen:
                imp = arb.total_impulse
                seen[(a, b)] = Contact(a, b, kind, math.hypot(imp.x, imp.y), (a, b) not in prev)

        for rec in self._bodies.values():
            rec.body.each_arbiter(visit)
        ledger = ContactLedger(list(seen.values()))
        self._prev_pairs = set(seen)
        return ledger

    def problems(self) -> list[str]:
        """Non-finite states and bodies outside the arena, named; empty when all is well."""
        w, h = self.spec.arena.width, self.spec.arena.height
        out = []
        for rec in self._bodies.values():
            x, y = rec.body.position
            x, y = x - self.offset[0], y - self.offset[1]
            vx, vy = rec.body.velocity
            values = (x, y, rec.body.angle, vx, vy, rec.body.angular_velocity)
            if not all(math.isfinite(v) for v in values):
                out.append(f"{rec.kind} '{rec.name}' has a non-finite state {values} at t={self.time:.3f} s")
            elif not (0.0 <= x <= w and 0.0 <= y <= h):
                out.append(
                    f"{rec.kind} '{rec.name}' left the arena: centre ({x:.3f}, {y:.3f}) "
                    f"outside [0, {w}] x [0, {h}] at t={self.time:.3f} s"
                )
        return out

    def _guard(self) -> None:
        # The hot path reads poses only: a non-finite velocity makes the pose non-finite within a
        # step, and NaN fails every comparison below. The full report is built only on trouble.
        w, h = self.spec.arena.width, self.spec.arena.height
        ox, oy = self.offset
        for rec in self._bodies.values():
            x, y = rec.body.position
            x, y = x - ox, y - oy
            a = rec.body.angle
            if not (0.0 <= x <= w and 0.0 <= y <= h and a - a == 0.0):
                raise PhysicsGuardError("; ".join(self.problems()))


def box_footprint(world: World, name: str) -> np.ndarray:
    """The box's corners in the world frame, from its current pose."""
    x, y, a = world.pose(name)
    box = world.spec.box(name)
    return rect_polygon((x, y), box.size, a)
