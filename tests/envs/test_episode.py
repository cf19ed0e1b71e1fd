"""Constructed episodes: collisions zero forward progress, success ends the episode, reward floor."""

import math

import gymnasium as gym
import pytest

import boxpush2d  # noqa: F401
from boxpush2d.scenes.spec import SceneSpec


def corridor_scene(agent_x=1.2, angle=math.pi) -> SceneSpec:
    return SceneSpec.model_validate(
        {
            "name": "probe",
            "arena": {"width": 12.0, "height": 6.0},
            "agents": [{"position": (agent_x, 3.0), "angle": angle, "radius": 0.5}],
            "boxes": [{"name": "box", "position": (5.0, 3.0), "size": (1.0, 1.0)}],
            "goal": {"kind": "box_pose", "box": "box", "position": (8.0, 3.0)},
        }
    )


def test_driving_into_a_wall_costs_collision_and_zeroes_forward_progress():
    env = gym.make("boxpush2d/Push-v0", scene=corridor_scene(), rewards={"forward": 1.0, "collision": -1.0})
    env.reset(seed=0)
    for _ in range(5):
        _, reward, *_, info = env.step(0)  # forward, i.e. west into the wall
    assert "agent-wall" in info["touching"]
    assert info["reward/forward"] == 0.0
    assert info["reward/collision"] == pytest.approx(-0.1)  # -1 x dt, dt = 5 x 0.02 s
    assert reward == pytest.approx(-0.1)


def test_pushing_the_box_onto_its_goal_succeeds_and_pays_forward_progress():
    env = gym.make("boxpush2d/Push-v0", scene=corridor_scene(agent_x=3.8, angle=0.0))
    env.reset(seed=0)
    forward = 0.0
    for _ in range(200):
        _, _, terminated, truncated, info = env.step(0)
        forward += info["reward/forward"]
        if terminated or truncated:
            break
    assert terminated and info["is_success"] and info["reward/success"] == 10.0
    # forward progress telescopes: initial distance 3 m minus the final distance
    assert forward == pytest.approx(3.0 - info["goal_distance"], abs=1e-9)


def test_return_below_the_floor_aborts_the_episode():
    env = gym.make("boxpush2d/Explore-v0", rewards={"step": -1.0}, reward_floor=-2.5)
    env.reset(seed=0)
    ends = [env.step(env.action_space.sample())[2] for _ in range(3)]
    assert ends == [False, False, True]


def test_variable_mass_reports_which_box_left_the_circle():
    env = gym.make(
        "boxpush2d/VariableMass-v0",
        scene_params={"configuration": 0, "facing": 0, "circle_radius": 3.0},
    )
    env.reset(seed=0)
    u = env.unwrapped
    light = u.world.pose("light_box")
    # turn to face the light box, then drive through it
    heading = math.atan2(light[1] - 6.0, light[0] - 6.0)
    u.world.body("agent").angle = heading
    u.world.body("agent").position = (6.0, 6.0)
    for _ in range(300):
        _, _, terminated, _, info = env.step(0)  # diffdrive forward
        if terminated:
            break
    assert terminated and info["box_outside"] == "light_box"


def test_parameters_change_through_one_channel_at_the_next_reset():
    from boxpush2d.errors import ConfigError

    env = gym.make("boxpush2d/Explore-v0").unwrapped
    env.reset(seed=0)
    assert len(env.scene.obstacles) == 10
    env.set_parameters({"scene_params.n_obstacles": 20, "rewards.collisions": -0.5})
    env.step(env.action_space.sample())
    assert len(env.scene.obstacles) == 10 and env.weights["collisions"] == -0.1  # not yet
    env.reset()
    assert len(env.scene.obstacles) == 20 and env.weights["collisions"] == -0.5
    assert env.parameters()["scene_params"] == {"n_obstacles": 20}
    with pytest.raises(ConfigError, match="unknown tunable parameter 'sensors'"):
        env.set_parameters({"sensors.agent.n_rays": 3})
    with pytest.raises(ConfigError, match="did you mean 'n_obstacles'"):
        env.set_parameters({"scene_params.n_obstacle": 3})
    with pytest.raises(ConfigError, match="unknown reward term"):
        env.set_parameters({"rewards.colisions": 3})
