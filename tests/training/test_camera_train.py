"""A smoke run of `boxpush2d train` and `eval` on a camera env: MultiInputPolicy on the Dict space
(a CNN on the image, an MLP on the vector parts), on both vector envs; its episodes recorded, drawn
as a video and exported to the viewer. The learning benchmark from
pixels is not here (it is a long run)."""

import yaml
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.training.config import load_run_config
from boxpush2d.training.train import policy_name

from .test_train import EASY, read_csv

runner = CliRunner()
CAMERA = {"size": [36, 36], "fov": 8.0, "tags": ["box", "goal", "wall"]}


def test_camera_env_trains_and_evaluates_with_multi_input_policy(tmp_path):
    raw = yaml.safe_load(EASY.read_text())
    raw["env"]["kwargs"]["sensors"]["camera"] = CAMERA
    raw.update(total_timesteps=64, n_envs=2, vec_env="batched", eval={"every": 64, "episodes": 1},
               checkpoint_every=64)  # fmt: skip
    raw["hyperparameters"].update(n_steps=32, batch_size=32, n_epochs=1)
    cfg_path = tmp_path / "camera.yaml"
    cfg_path.write_text(yaml.safe_dump(raw))
    run = tmp_path / "run"
    result = runner.invoke(app, ["train", str(cfg_path), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert (run / "model.zip").exists() and read_csv(run / "eval.csv")
    from stable_baselines3 import PPO

    model = PPO.load(run / "model.zip", device="cpu")
    assert type(model.policy).__name__ == "MultiInputActorCriticPolicy"
    assert set(model.observation_space.spaces) == {"image", "vector"}
    ev = runner.invoke(app, ["eval", str(run), "--episodes", "1"])
    assert ev.exit_code == 0, ev.output
    # the camera run goes through record, video and the viewer like a ray run
    traj = tmp_path / "camera.npz"
    rec = runner.invoke(app, ["record", str(run), "--out", str(traj), "--episodes", "1"])
    assert rec.exit_code == 0, rec.output
    from boxpush2d.episodes import load_trajectory

    [ep], _ = load_trajectory(traj)
    assert ep.steps >= 1 and ep.pose.shape[0] == ep.steps + 1
    gif = tmp_path / "camera.gif"
    vid = runner.invoke(app, ["video", str(traj), "--out", str(gif), "--size", "96x96"])
    assert vid.exit_code == 0, vid.output
    from PIL import Image

    with Image.open(gif) as im:
        assert im.n_frames == ep.steps + 1
    html = tmp_path / "camera.html"
    view = runner.invoke(app, ["view", str(traj), "--export", str(html)])
    assert view.exit_code == 0, view.output
    assert html.stat().st_size > 10_000


def test_policy_follows_the_observation_space():
    cfg = load_run_config(EASY)
    import gymnasium as gym

    plain = gym.make(cfg.env.id, **cfg.env_kwargs())
    camera = gym.make(cfg.env.id, **{**cfg.env_kwargs(), "sensors": {"camera": CAMERA}})
    assert policy_name("ppo", plain.observation_space) == "MlpPolicy"
    assert policy_name("ppo", camera.observation_space) == "MultiInputPolicy"
    assert policy_name("recurrent_ppo", camera.observation_space) == "MultiInputLstmPolicy"
