"""The trajectory format: round trips, and clear errors for missing, truncated, corrupt or foreign files."""

import json
import zipfile

import gymnasium as gym
import numpy as np
import pytest

import boxpush2d  # noqa: F401
from boxpush2d.episodes import (
    CONTACT_KINDS,
    RecordEpisodes,
    TrajectoryError,
    load_trajectory,
    save_trajectory,
)
from tests.recording import random_episode


def recorded(env_id="boxpush2d/Push-v0", episodes=2, **kwargs):
    env = RecordEpisodes(gym.make(env_id, max_steps=40, **kwargs), rays=True)
    env.action_space.seed(0)
    for i in range(episodes):
        env.reset(seed=i)
        done = False
        while not done:
            *_, te, tr, _ = env.step(env.action_space.sample())
            done = te or tr
    return env.episodes


def test_recorded_episodes_hold_every_step():
    (ep,) = recorded(episodes=1)
    t = ep.steps
    assert t == 40 and ep.time.shape == (t + 1,) and ep.pose.shape == (t + 1, len(ep.bodies), 3)
    assert ep.term_values.shape == (t, len(ep.terms)) and set(ep.terms) >= {"forward", "collision"}
    np.testing.assert_allclose(ep.term_values.sum(axis=1), ep.reward)
    assert ep.rays.shape == (t + 1, 12) and ep.ray_tags.dtype == np.int8
    assert ep.began.shape == (t, len(CONTACT_KINDS))
    assert ep.scene.name == "sparse" and ep.seed == 0 and ep.env_id == "boxpush2d/Push-v0"


@pytest.mark.parametrize("env_id", ["boxpush2d/Push-v0", "boxpush2d/Explore-v0", "boxpush2d/VariableMass-v0"])
def test_round_trip(tmp_path, env_id):
    episodes = recorded(env_id)
    path = save_trajectory(tmp_path / "t.npz", episodes, meta={"note": "probe"})
    loaded, meta = load_trajectory(path)
    assert meta == {"note": "probe"} and len(loaded) == len(episodes)
    for a, b in zip(episodes, loaded, strict=True):
        assert a.scene == b.scene and a.bodies == b.bodies and a.terms == b.terms and a.seed == b.seed
        for name in ("time", "pose", "velocity", "action", "reward", "term_values", "began", "touching",
                     "energy", "success", "collisions", "targets", "rays", "ray_tags"):  # fmt: skip
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    with zipfile.ZipFile(path) as z:  # no pickled objects anywhere
        assert all(n.endswith(".npy") for n in z.namelist())


def test_missing_truncated_and_corrupt_files_are_named(tmp_path):
    path = save_trajectory(tmp_path / "t.npz", recorded(episodes=1))
    with pytest.raises(TrajectoryError, match="file not found"):
        load_trajectory(tmp_path / "nope.npz")
    data = path.read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(TrajectoryError, match="cut.npz: not a readable trajectory file"):
        load_trajectory(tmp_path / "cut.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip at all")
    with pytest.raises(TrajectoryError, match="truncated or corrupt"):
        load_trajectory(tmp_path / "junk.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(TrajectoryError, match="no header"):
        load_trajectory(tmp_path / "other.npz")


def _rewrite(src, dst, header_change=None, drop=None):
    with np.load(src, allow_pickle=False) as d:
        files = dict(d.items())
    header = json.loads(files["header"].tobytes())
    if header_change:
        header_change(header)
    files["header"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    for k in drop or ():
        files.pop(k)
    np.savez(dst, **files)
    return dst


def test_wrong_version_format_and_missing_arrays(tmp_path):
    src = save_trajectory(tmp_path / "t.npz", recorded(episodes=1))
    with pytest.raises(TrajectoryError, match="version 99; this boxpush2d reads versions 1, 2, 3"):
        load_trajectory(_rewrite(src, tmp_path / "v.npz", lambda h: h.update(version=99)))
    with pytest.raises(TrajectoryError, match="format 'movie'"):
        load_trajectory(_rewrite(src, tmp_path / "f.npz", lambda h: h.update(format="movie")))
    with pytest.raises(TrajectoryError, match="episode 0: lacks arrays pose"):
        load_trajectory(_rewrite(src, tmp_path / "m.npz", drop=["e0/pose"]))
    with pytest.raises(TrajectoryError, match="invalid scene"):
        load_trajectory(_rewrite(src, tmp_path / "s.npz", lambda h: h["episodes"][0]["scene"].pop("arena")))


def test_header_carries_the_sensor_ray_layout_and_segments_match_the_sensor():
    env, ep = random_episode(seed=3, steps=5)
    sensor = env.unwrapped.sensors["agent"]
    layout = sensor.layout.to_dict()
    assert ep.ray_owner == layout["owner"] == env.unwrapped.agent_name
    assert ep.ray_angles == layout["angles"] and ep.ray_offsets == layout["offsets"]
    start, end, tags = ep.ray_segments(ep.steps)  # the last state is the world the sensor saw last
    for (s, e, tag), s2, e2, tag2 in zip(sensor.segments(), start, end, tags, strict=True):
        np.testing.assert_allclose(s2, s, atol=1e-9)
        np.testing.assert_allclose(e2, e, atol=1e-6)  # fractions are stored as float32
        assert tag2 == tag


def test_a_box_sensor_layout_starts_its_rays_at_the_box_edge():
    from boxpush2d.physics import World
    from boxpush2d.physics.sensors import RaySensor, RaySensorConfig
    from boxpush2d.scenes import resolve

    spec = resolve("sparse", 0)
    box = spec.boxes[0]
    sensor = RaySensor(RaySensorConfig(n_rays=4), World(spec), box.name)
    layout = sensor.layout.to_dict()
    hx, hy = 0.5 * box.size[0], 0.5 * box.size[1]
    np.testing.assert_allclose(layout["offsets"], [hx, hy, hx, hy])  # rays at 0, 90, 180, 270 degrees
    assert layout["owner"] == box.name and len(layout["angles"]) == 4 and layout["ray_width"] == 5


def test_version_1_files_migrate_on_load(tmp_path):
    src = save_trajectory(tmp_path / "t.npz", recorded(episodes=1))

    def to_v1(h):
        h["version"] = 1
        for e in h["episodes"]:
            e.pop("ray_offsets"), e.pop("ray_owner")

    (new,), _ = load_trajectory(src)
    (old,), _ = load_trajectory(_rewrite(src, tmp_path / "v1.npz", to_v1))
    radius = old.scene.agent(old.meta["agent"]).radius
    assert old.ray_owner == old.meta["agent"] and old.ray_offsets == [radius] * len(old.ray_angles)
    for a, b in zip(new.ray_segments(7), old.ray_segments(7), strict=True):
        np.testing.assert_array_equal(a, b)  # an agent's offsets are its radius: the same rays
    with pytest.raises(TrajectoryError, match="12 ray angles but 0 ray offsets"):
        load_trajectory(_rewrite(src, tmp_path / "bad.npz", lambda h: h["episodes"][0].update(ray_offsets=[])))


def test_a_run_directory_loads_through_the_one_loader(tmp_path):
    from boxpush2d.episodes import TRAJECTORY_FILE

    save_trajectory(tmp_path / TRAJECTORY_FILE, recorded(episodes=1))
    (ep,), _ = load_trajectory(tmp_path)
    assert ep.steps == 40
    (tmp_path / "empty").mkdir()
    with pytest.raises(TrajectoryError, match=f"a folder without {TRAJECTORY_FILE}"):
        load_trajectory(tmp_path / "empty")
