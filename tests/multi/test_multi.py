"""boxpush2d.multi: the PettingZoo API and seed tests, the cooperative physics against μ·m·g in closed
form, the per-term, per-agent reward log, and agents that leave while the episode goes on."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, seed_test

import boxpush2d.multi as multi
from boxpush2d.errors import ConfigError
from boxpush2d.multi.scene import box_mass, box_side
from boxpush2d.physics.world import G, World
from boxpush2d.scenes.spec import SceneSpec
from tests.multi.fixtures.make_multi_rollouts import two_box_scene

SHORT = {"max_steps": 40}


def test_parallel_api():
    parallel_api_test(multi.parallel_env(**SHORT), num_cycles=120)


def test_aec_api():
    api_test(multi.env(**SHORT), num_cycles=60)


def test_seeds():
    seed_test(lambda: multi.env(**SHORT), num_cycles=60)
    parallel_seed_test(lambda: multi.parallel_env(**SHORT), num_cycles=60)


def test_other_agents_are_a_tag_in_every_agents_rays():
    env = multi.parallel_env()
    env.reset(seed=3)
    assert len(env.rays.configs) == 2 and env.rays.tags(0).shape[0] == 1  # one row per world, a slot per agent
    # agent_1 sits in agent_0's lane above it: turn agent_0's ray row towards it and look
    a0, a1 = env.agent_state[0, :2], env.agent_state[1, :2]
    heading = np.arctan2(*(a1 - a0)[::-1])
    env.rays.pose[0, 0, 2] = heading  # ray 0 points along the heading
    env.rays.cast()
    assert env.rays.tags(0)[0, 0] == "agent"
    frac = env.rays.frac(0)[0, 0]
    gap = np.linalg.norm(a1 - a0) - 2 * 0.5
    assert frac * env.config.sensor.ray_length == pytest.approx(gap, abs=1e-6)


def _push(n_agents: int, need: int = 2, force: float = 400.0, mu: float = 0.5, steps: int = 100):
    """Box x-velocity while n agents abreast, touching its left face, drive right at full speed."""
    side, m = box_side(need), box_mass(need, force, mu)
    ys = [5.0] if n_agents == 1 else list(np.linspace(5.0 - side / 4, 5.0 + side / 4, n_agents))
    spec = SceneSpec.model_validate({
        "name": "push", "arena": {"width": 20, "height": 10}, "floor": {"friction": mu},
        "agents": [{"name": f"a{i}", "position": [5.0 - side / 2 - 0.5, float(y)], "max_force": force}
                   for i, y in enumerate(ys)],
        "boxes": [{"name": "box", "position": [5.0, 5.0], "size": [side, side], "mass": m}],
    })  # fmt: skip
    world = World(spec)
    out = []
    for _ in range(steps):
        for i in range(n_agents):
            world.drive(f"a{i}", 3.0, 0.0, 0.0)
        world.step(0.02)
        out.append((world.pose("box")[0] - 5.0, world.velocity("box")[0]))
    return np.array(out), m, spec


def test_one_agent_cannot_slide_the_heavy_box_two_together_can():
    force, mu = 400.0, 0.5
    one, m, spec = _push(1)
    assert force < mu * m * G < 2 * force  # the scene's rule: need = 2
    assert abs(one[-1, 0]) < 1e-3 and abs(one[-1, 1]) < 1e-3
    two, _, spec = _push(2)
    assert two[-1, 0] > 1.0
    # while pushing below top speed, box and both agents accelerate together at (2F - μmg) / (m + 2 m_agent)
    a = (2 * force - mu * m * G) / (m + 2 * spec.agents[0].mass)
    measured = (two[75, 1] - two[25, 1]) / (50 * 0.02)
    assert measured == pytest.approx(a, rel=0.02)


def test_pushcollab_boxes_need_the_agents_they_name():
    env = multi.parallel_env(scene_params={"n_agents": 3, "needs": [1, 2, 3]})
    env.reset(seed=0)
    force = env.scene.agents[0].max_force
    for box, need in zip(env.scene.boxes, [1, 2, 3], strict=True):
        assert (need - 1) * force < 0.5 * box.mass * G < need * force


def test_rewards_are_logged_per_term_and_agent_and_add_up():
    env = multi.parallel_env()
    env.reset(seed=1)
    rng = np.random.default_rng(0)
    for _ in range(30):
        acts = {a: int(rng.integers(6)) for a in env.agents}
        before = np.linalg.norm(env.agent_state[:, None, :2] - env.box_state[None, :, :2], axis=-1)[:, 0]
        _, rewards, _, _, infos = env.step(acts)
        after = np.linalg.norm(env.agent_state[:, None, :2] - env.box_state[None, :, :2], axis=-1)[:, 0]
        group = [infos[a]["reward/group/forward"] + infos[a]["reward/group/time"] for a in env.possible_agents]
        assert group[0] == group[1]  # the group terms are the group's
        for i, a in enumerate(env.possible_agents):
            info = infos[a]
            terms = sum(v for k, v in info.items() if k.startswith("reward/"))
            assert rewards[a] == pytest.approx(terms, abs=1e-12)
            assert info["reward/group/time"] == pytest.approx(-0.1 * 0.1)
            expected = 0.0 if info["pushing"] else 0.2 * (before[i] - after[i])
            assert info["reward/agent/approach"] == pytest.approx(expected, abs=1e-9)


def test_an_agent_that_delivered_leaves_and_the_episode_goes_on():
    env = multi.parallel_env(scene=two_box_scene(), retire="delivered", action_mode="continuous")
    env.reset(seed=0)
    still = np.zeros(2, dtype=np.float32)
    ahead = np.array([0.0, 1.0], dtype=np.float32)  # (turn, forward acceleration)
    for _ in range(20):
        _, _, terms, _, infos = env.step({"agent_0": ahead, "agent_1": still})
        if terms["agent_0"]:
            break
    assert terms == {"agent_0": True, "agent_1": False} and infos["agent_0"]["delivered"] == 1
    assert env.agents == ["agent_1"]
    body = env.world.body("agent_0")
    assert body.space is None  # out of the world: nobody's rays or contacts meet it
    obs, rewards, terms, truncs, _ = env.step({"agent_1": ahead})
    assert set(obs) == {"agent_1"} and not terms["agent_1"]
    with pytest.raises(ValueError, match="agent_0"):
        env.step({"agent_0": ahead})


def test_unknown_task_term_or_key_is_a_config_error():
    with pytest.raises(ConfigError, match="PushCollab-v0"):
        multi.parallel_env("boxpush2d/PushCollb-v0")
    with pytest.raises(ConfigError, match="forwrd"):
        multi.parallel_env(group_rewards={"forwrd": 1.0})
    with pytest.raises(ConfigError, match="retire"):
        multi.parallel_env(retire="sometimes")
    with pytest.raises(ConfigError, match="needs 3 agents but n_agents is 2"):
        multi.parallel_env(scene_params={"needs": [3]})
    with pytest.raises(ConfigError, match="box_in_region"):
        multi.parallel_env(scene="sparse", scene_params={})


def test_group_terms_are_the_groups_progress_and_the_same_for_every_agent():
    """Two agents push the heavy box towards the goal strip: the group's `forward` is the box's progress to
    the strip (hand-computed from its x), each agent's `approach` is 0 while it pushes."""
    side, m = box_side(2), box_mass(2, 400.0, 0.5)
    spec = SceneSpec.model_validate({
        "name": "pair", "arena": {"width": 14, "height": 10}, "floor": {"friction": 0.5},
        "agents": [{"name": f"agent_{i}", "position": [4.0 - side / 2 - 0.5, 5.0 + d]} for i, d in enumerate((-0.55, 0.55))],
        "boxes": [{"name": "box_0", "position": [4.0, 5.0], "size": [side, side], "mass": m}],
        "goal": {"kind": "box_in_region", "polygon": [[11.5, 0], [14, 0], [14, 10], [11.5, 10]]},
    })  # fmt: skip
    env = multi.parallel_env(scene=spec, action_mode="continuous")
    env.reset(seed=0)
    ahead = np.array([0.0, 1.0], dtype=np.float32)
    moved = 0.0
    for _ in range(15):
        x0 = env.box_state[0, 0]
        _, rewards, _, _, infos = env.step({a: ahead for a in env.agents})
        progress = env.box_state[0, 0] - x0  # the strip lies along +x: distance falls by the box's x gain
        moved += progress
        for a in env.possible_agents:
            assert infos[a]["reward/group/forward"] == pytest.approx(progress, abs=1e-9)
        assert infos["agent_0"]["reward/group/forward"] == infos["agent_1"]["reward/group/forward"]
    assert moved > 1.0
    assert all(infos[a]["pushing"] and infos[a]["reward/agent/approach"] == 0.0 for a in env.possible_agents)


def test_evaluation_records_every_agent_and_box_as_the_env_moved_them(tmp_path):
    """The recorded episode is the env's own: replaying its actions in a fresh env from the same seed
    gives the recorded pose of every agent and box at every state; its reward terms add up to its reward
    (the live agents' mean); the trajectory file, the video frames and the viewer read it back."""
    from boxpush2d.episodes import load_trajectory, save_trajectory
    from boxpush2d.multi.evaluate import evaluate_multi
    from boxpush2d.render.video import episode_frames
    from boxpush2d.render.viewer import export_html, paths

    rng = np.random.default_rng(0)
    rows, _, [ep] = evaluate_multi("boxpush2d/PushCollab-v0", SHORT, lambda obs: rng.integers(0, 6, len(obs)),
                                   1, seed=5)  # fmt: skip
    env = multi.parallel_env(**SHORT)
    env.reset(seed=5)
    assert ep.bodies == env.possible_agents + env.box_names and ep.steps == rows[0]["steps"] == 40
    k = len(env.possible_agents)
    for t in range(ep.steps):
        np.testing.assert_allclose(ep.pose[t], [env.world.pose(b) for b in ep.bodies], atol=1e-9)
        env.step({a: int(ep.action[t][i]) for i, a in enumerate(env.agents)})  # one column per agent
    np.testing.assert_allclose(ep.pose[-1], [env.world.pose(b) for b in ep.bodies], atol=1e-9)
    np.testing.assert_allclose(ep.term_values.sum(axis=1), ep.reward, atol=1e-9)
    assert ep.reward.sum() == pytest.approx(rows[0]["return"])
    path = save_trajectory(tmp_path / "t.npz", [ep])
    [back], _ = load_trajectory(path)
    np.testing.assert_array_equal(back.pose, ep.pose)
    frames = list(episode_frames(back, size=(160, 120)))
    assert len(frames) == ep.steps + 1 and not np.array_equal(frames[0], frames[-1])
    starts = paths(back, "agent")[:, 0, :2]  # the viewer draws every agent's path, from its start
    for i in range(k):
        assert np.isclose(starts, ep.pose[0, i, :2], atol=1e-5).all(axis=1).any()
    assert export_html(path, tmp_path / "v.html").stat().st_size > 10_000
