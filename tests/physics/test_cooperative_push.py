"""PushCollab-style physics: a box whose floor friction mu*m*g exceeds one agent's drive force but
not two agents' stays put under one agent and slides under two pushing together."""

import math

from boxpush2d.physics.world import G, World

from .conftest import make_spec

MAX_FORCE = 400.0  # [N] each agent's servo limit
MU, MASS = 0.5, 120.0  # mu*m*g = 588.6 N: above one agent's 400 N, below two agents' 800 N


def push(n_agents: int, seconds: float = 4.0) -> float:
    """[m] the box moved while n agents (side by side behind it) drive forward at full speed."""
    ys = [4.5, 5.5][:n_agents]
    agents = [{"name": f"a{k}", "position": (8.9, y), "radius": 0.4, "max_force": MAX_FORCE, "max_speed": 1.0}
              for k, y in enumerate(ys)]  # fmt: skip
    box = {"name": "box", "position": (10.0, 5.0), "size": (1.0, 2.2), "mass": MASS}
    spec = make_spec(arena={"width": 20.0, "height": 10.0}, agents=agents, boxes=[box], floor={"friction": MU})
    world = World(spec)
    dt = min(0.01, world.max_dt)
    for _ in range(round(seconds / dt)):
        for a in agents:
            world.drive(a["name"], 1.0, 0.0, 0.0)
        world.step(dt)
    x, y, _ = world.pose("box")
    return math.hypot(x - 10.0, y - 5.0)


def test_the_heavy_box_needs_two_agents():
    assert MAX_FORCE < MU * MASS * G < 2 * MAX_FORCE
    assert push(1) < 0.01  # F <= mu m g: it stays put
    assert push(2) > 1.0  # two servos at 800 N > 588.6 N: it slides with them
