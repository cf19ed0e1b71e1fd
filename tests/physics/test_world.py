"""The world against closed-form Coulomb friction, energy, drive limits, contacts and guards."""

import math

import pytest

from boxpush2d.errors import PhysicsGuardError
from boxpush2d.physics import World
from boxpush2d.physics.world import G
from tests.physics.conftest import make_spec

DT = 1.0 / 120.0
STEPS_1S = 120


def box_world(mass=10.0, mu=0.5, size=(1.0, 1.0), zones=()):
    return World(
        make_spec(
            floor={"friction": mu, "zones": list(zones)},
            boxes=[{"name": "box", "position": (5.0, 5.0), "size": size, "mass": mass}],
        )
    )


def push(world, force, steps=STEPS_1S, name="box"):
    for _ in range(steps):
        world.apply_force(name, force)
        world.step(DT)


def test_push_above_friction_accelerates_at_closed_form_rate():
    w = box_world()
    push(w, (100.0, 0.0))
    a = (100.0 - 0.5 * 10.0 * G) / 10.0
    assert w.velocity("box")[0] == pytest.approx(a * 1.0, rel=0.02)
    assert w.pose("box")[0] - 5.0 == pytest.approx(0.5 * a * 1.0**2, rel=0.02)
    assert abs(w.pose("box")[1] - 5.0) < 1e-9


def test_push_below_static_friction_does_not_move():
    w = box_world()
    push(w, (30.0, 0.0))
    x, y, a = w.pose("box")
    assert math.dist((x, y), (5.0, 5.0)) < 1e-9 and abs(a) < 1e-9
    assert w.energy("box") == pytest.approx(0.0, abs=1e-9)


def test_rotation_friction_matches_closed_form():
    mass, size = 10.0, (1.0, 1.0)
    k = math.sqrt((size[0] ** 2 + size[1] ** 2) / 12.0)
    inertia = mass * (size[0] ** 2 + size[1] ** 2) / 12.0
    limit = 0.5 * mass * G * k  # [N m]
    w = box_world(mass=mass)
    for _ in range(STEPS_1S):
        w.apply_torque("box", 2.0 * limit)
        w.step(DT)
    alpha = (2.0 * limit - limit) / inertia
    assert w.velocity("box")[2] == pytest.approx(alpha, rel=0.02)
    assert w.pose("box")[2] == pytest.approx(0.5 * alpha, rel=0.02)
    w = box_world(mass=mass)
    for _ in range(STEPS_1S):
        w.apply_torque("box", 0.9 * limit)
        w.step(DT)
    assert abs(w.pose("box")[2]) < 1e-9


def test_work_against_friction_is_mu_m_g_times_distance():
    w = box_world()
    push(w, (100.0, 0.0))
    distance = w.pose("box")[0] - 5.0
    assert w.energy("box") == pytest.approx(0.5 * 10.0 * G * distance, rel=0.03)


def test_heavy_box_costs_five_times_the_energy_over_the_same_distance():
    light, heavy = box_world(mass=10.0), box_world(mass=50.0)
    push(light, (100.0, 0.0))
    push(heavy, (500.0, 0.0))  # same acceleration, so the same distance
    assert heavy.pose("box")[0] == pytest.approx(light.pose("box")[0], rel=1e-3)
    assert heavy.energy("box") / light.energy("box") == pytest.approx(5.0, rel=0.03)


def test_friction_comes_from_the_zone_under_the_box():
    zone = {"name": "ice", "polygon": [(0, 0), (40, 0), (40, 10), (0, 10)], "friction": 0.1}
    w = box_world(mu=0.8, zones=[zone])
    push(w, (100.0, 0.0))
    assert w.velocity("box")[0] == pytest.approx((100.0 - 0.1 * 10.0 * G) / 10.0, rel=0.02)
    assert w.friction_at(5.0, 5.0) == 0.1 and w.zone_at(5.0, 5.0) == "ice"


def _agent_behind_box(mass: float, mu: float) -> float:
    """Box displacement after the agent drives into it at full speed for 3 s."""
    w = World(
        make_spec(
            floor={"friction": mu},
            agents=[{"position": (3.4, 5.0), "radius": 0.4, "max_force": 400.0, "max_speed": 2.0}],
            boxes=[{"name": "box", "position": (4.5, 5.0), "size": (1.0, 1.0), "mass": mass}],
        )
    )
    for _ in range(3 * STEPS_1S):
        w.drive("agent", 2.0, 0.0, 0.0)
        w.step(DT)
    return w.pose("box")[0] - 4.5


def test_force_limited_agent_pushes_heavy_box_on_rough_floor_slower():
    light_smooth = _agent_behind_box(mass=10.0, mu=0.2)
    heavy_rough = _agent_behind_box(mass=50.0, mu=0.8)  # 392 N of friction against a 400 N drive
    assert light_smooth > 4.0  # nearly the agent's top speed of 2 m/s for 3 s
    assert heavy_rough < 0.35 * light_smooth
    # Closed form for the heavy case: a perfectly inelastic impact (10 kg at 2 m/s onto 50 kg),
    # then the 400 N drive against 392 N of friction accelerates agent and box together.
    v0 = 10.0 * 2.0 / 60.0
    accel = (400.0 - 0.8 * 50.0 * G) / 60.0
    t = 3.0 - 0.1 / 2.0  # less the time to close the 0.1 m gap
    assert heavy_rough == pytest.approx(v0 * t + 0.5 * accel * t**2, rel=0.2)


def test_drive_is_a_velocity_servo_clipped_to_the_limits():
    w = World(make_spec(agents=[{"position": (5.0, 5.0), "max_speed": 2.0, "max_angular_speed": 1.0}]))
    for _ in range(STEPS_1S):
        w.drive("agent", 10.0, 10.0, 5.0)
        w.step(DT)
    vx, vy, omega = w.velocity("agent")
    assert math.hypot(vx, vy) == pytest.approx(2.0, rel=1e-3)
    assert omega == pytest.approx(1.0, rel=1e-3)
    with pytest.raises(ValueError, match="not an agent"):
        box_world().drive("box", 1.0, 0.0, 0.0)


@pytest.mark.parametrize("with_box", [False, True])
def test_nothing_tunnels_through_a_wall_at_top_speed(with_box):
    boxes = [{"name": "box", "position": (37.0, 5.0), "size": (1.0, 1.0), "mass": 1.0}] if with_box else []
    w = World(make_spec(agents=[{"position": (35.0, 5.0), "max_speed": 8.0, "max_force": 5000.0}], boxes=boxes))
    dt = w.max_dt
    for _ in range(int(3.0 / dt)):
        w.drive("agent", 8.0, 0.0, 0.0)
        w.step(dt)
    # Soft contacts let a 5 kN drive press in a little; a tunnelled body would be past x = 40.
    assert w.pose("agent")[0] < 40.0 - 0.5 * 0.5
    if with_box:
        assert w.pose("box")[0] < 40.0 - 0.5 * 0.5
        assert w.pose("agent")[0] < w.pose("box")[0]
    with pytest.raises(ValueError, match="tunnel"):
        w.step(2.0 * dt)


def test_contact_ledger_reports_pairs_beginnings_and_impulses():
    w = World(
        make_spec(
            agents=[{"position": (5.0, 5.0), "radius": 0.5}],
            boxes=[{"name": "box", "position": (7.0, 5.0), "size": (1.0, 1.0), "mass": 10.0}],
            obstacles=[{"name": "pillar", "position": (9.0, 5.0), "size": (1.0, 1.0)}],
        )
    )
    kinds_began: list[str] = []
    touching_steps = 0
    for _ in range(2 * STEPS_1S):
        w.drive("agent", 2.0, 0.0, 0.0)
        ledger = w.step(DT)
        kinds_began += [c.kind for c in ledger.began()]
        touching_steps += bool(ledger.touching("agent-box"))
    assert kinds_began.count("agent-box") == 1
    assert kinds_began.count("box-obstacle") == 1
    assert touching_steps > 10
    contact = w.contacts.touching("box-obstacle")[0]
    assert (contact.a, contact.b) == ("box", "pillar") and contact.impulse > 0.0
    assert w.contacts.any(("agent-box",), name="agent")


def test_guard_reports_non_finite_state_and_bodies_outside_the_arena():
    w = box_world()
    w.body("box").velocity = (float("nan"), 0.0)
    with pytest.raises(PhysicsGuardError, match="box 'box' has a non-finite state"):
        w.step(DT)
    w = box_world()
    w.body("box").position = (45.0, 5.0)
    with pytest.raises(PhysicsGuardError, match="left the arena"):
        w.step(DT)


def test_same_actions_give_the_same_states():
    def run():
        w = World(
            make_spec(
                agents=[{"position": (3.0, 5.0)}],
                boxes=[{"name": "box", "position": (5.0, 5.3), "size": (1.5, 1.0), "angle": 0.4}],
            )
        )
        for i in range(300):
            w.drive("agent", 2.0 * math.cos(i / 30), 1.5 * math.sin(i / 20), 0.5)
            w.step(DT)
        return w.pose("agent"), w.pose("box"), w.energy("box")

    assert run() == run()
