"""`boxpush2d train` and `boxpush2d eval` end to end: learning, determinism, resume, errors."""

import csv
import json
import shutil
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.errors import ConfigError
from boxpush2d.training.config import load_run_config

ROOT = Path(__file__).resolve().parents[2]
EASY = ROOT / "configs" / "push_easy.yaml"
runner = CliRunner()


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def tiny_config(tmp_path, **changes) -> Path:
    raw = yaml.safe_load(EASY.read_text())
    raw.update(total_timesteps=1024, n_envs=2, eval={"every": 512, "episodes": 3}, checkpoint_every=512)
    raw["hyperparameters"].update(n_steps=128, batch_size=128)
    raw.update(changes)
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory) -> Path:
    """One training of `tiny_config` as it is, shared by the tests that read it or copy it (never change it)."""
    tmp = tmp_path_factory.mktemp("tiny")
    run = tmp / "run"
    result = runner.invoke(app, ["train", str(tiny_config(tmp)), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 0, result.output
    return run


def test_ppo_through_train_reaches_080_success_on_an_easy_push(tmp_path):
    """Budget: 60k timesteps (about a minute here); the test reads the run's own eval.csv."""
    result = runner.invoke(app, ["train", str(EASY), "--run-dir", str(tmp_path / "run"), "--no-progress"])
    assert result.exit_code == 0, result.output
    run = tmp_path / "run"
    rows = read_csv(run / "eval.csv")
    assert int(rows[-1]["timesteps"]) <= 61_000
    assert float(rows[-1]["success_rate"]) >= 0.8, rows
    assert float(rows[0]["success_rate"]) < float(rows[-1]["success_rate"])
    progress = read_csv(run / "progress.csv")
    assert {
        "reward/forward",
        "reward/success",
        "rollout/success_rate",
        "rollout/ep_rew_mean",
    } <= set(progress[0])
    assert any(run.glob("events.out.tfevents.*")) and (run / "model.zip").exists()
    assert yaml.safe_load((run / "config.yaml").read_text())["seed"] == 0


def test_same_config_and_seed_give_the_same_run(tmp_path, tiny_run):
    cfg = tiny_config(tmp_path)
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(tmp_path / "b"), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert (tiny_run / "eval.csv").read_text() == (tmp_path / "b" / "eval.csv").read_text()
    pa, pb = read_csv(tiny_run / "progress.csv"), read_csv(tmp_path / "b" / "progress.csv")
    for key in ("train/loss", "rollout/ep_rew_mean", "reward/forward"):
        assert [r[key] for r in pa] == [r[key] for r in pb]


def test_resume_continues_from_the_last_checkpoint(tmp_path, tiny_run):
    cfg = tiny_config(tmp_path)
    run = tmp_path / "run"
    shutil.copytree(tiny_run, run)  # a finished 1024-step run of this config
    again = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"])
    assert again.exit_code == 2 and "--resume" in again.output
    result = runner.invoke(
        app,
        [
            "train",
            str(cfg),
            "--run-dir",
            str(run),
            "--resume",
            "--total-timesteps",
            "2048",
            "--no-progress",
        ],
    )
    assert result.exit_code == 0, result.output
    summary = json.loads((run / "summary.json").read_text())
    assert summary["timesteps"] == 2048
    steps = [int(r["timesteps"]) for r in read_csv(run / "eval.csv")]
    assert steps == sorted(steps) and steps[-1] == 2048 and 1024 in steps
    assert (run / "progress.until_1024.csv").exists()
    # the training time covers both parts: the first part's last time_elapsed plus the second's
    first = read_csv(run / "progress.until_1024.csv")[-1]
    second = read_csv(run / "progress.csv")[-1]
    both = float(first["time/time_elapsed"]) + float(second["time/time_elapsed"])
    assert summary["train_seconds"] == pytest.approx(both)


def test_eval_compares_models_on_the_same_scenes(tmp_path, tiny_run):
    run = tiny_run
    out = tmp_path / "eval.json"
    result = runner.invoke(app, ["eval", str(run), str(run / "model.zip"), "--env", "boxpush2d/Push-v0",
                                 "--episodes", "3", "--json", str(out)])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "success_rate" in result.output and "path_optimality" in result.output
    data = json.loads(out.read_text())
    first, second = data.values()
    assert [e["seed"] for e in first["episodes"]] == [e["seed"] for e in second["episodes"]]


def test_run_config_errors_name_the_field():
    with pytest.raises(
        ConfigError,
        match="unknown ppo hyperparameter 'learning_rat' \\(did you mean 'learning_rate'\\?\\)",
    ):
        load_run_config_from({"hyperparameters": {"learning_rat": 1e-3}})
    with pytest.raises(ConfigError, match="unknown key 'n_env'"):
        load_run_config_from({"n_env": 3})
    with pytest.raises(ConfigError, match="algo"):
        load_run_config_from({"algo": "a2c"})


def test_workers_need_the_batched_core_and_equal_slices():
    assert load_run_config_from({"vec_env": "batched", "n_envs": 8, "workers": 2}).workers == 2
    assert load_run_config_from({}).workers == 1  # the core in this process
    with pytest.raises(ConfigError, match="workers: 3 does not divide n_envs \\(8\\).*allowed values: 1, 2, 4, 8"):
        load_run_config_from({"vec_env": "batched", "n_envs": 8, "workers": 3})
    with pytest.raises(ConfigError, match="workers: 16 does not divide n_envs \\(8\\)"):
        load_run_config_from({"vec_env": "batched", "n_envs": 8, "workers": 16})
    with pytest.raises(ConfigError, match="workers: 2 worker processes shard the batched core; with vec_env subproc"):
        load_run_config_from({"vec_env": "subproc", "workers": 2})
    with pytest.raises(ConfigError, match="workers"):
        load_run_config_from({"vec_env": "batched", "workers": 0})


def load_run_config_from(raw):
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "run.yaml"
        path.write_text(yaml.safe_dump(raw))
        return load_run_config(path)


def test_train_cli_reports_a_bad_config_without_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("env: {id: boxpush2d/Push-v0}\nalgo: ppo\nhyperparameters: {n_step: 3}\n")
    result = runner.invoke(app, ["train", str(bad), "--run-dir", str(tmp_path / "r")])
    assert result.exit_code == 2
    assert "n_step" in result.output and "Traceback" not in result.output
    assert not (tmp_path / "r").exists()


def test_curiosity_is_logged_apart_from_the_extrinsic_terms(tmp_path):
    cfg = tiny_config(tmp_path, intrinsic={"curiosity": {"strength": 0.05, "train_every": 64, "batch_size": 64}})
    run = tmp_path / "run"
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 0, result.output
    progress = read_csv(run / "progress.csv")
    assert {"reward/curiosity", "curiosity/intrinsic_mean", "curiosity/forward_loss"} <= set(progress[-1])
    assert float(progress[-1]["reward/curiosity"]) > 0.0
    assert any((run / "checkpoints").glob("*.curiosity.pt"))


def test_record_writes_a_trajectory_file_and_train_saves_the_final_one(tmp_path, tiny_run):
    from boxpush2d.episodes import load_trajectory

    run = tiny_run
    final, _ = load_trajectory(run / "trajectories.npz")
    assert len(final) == 3 and final[0].rays is not None
    out = tmp_path / "rec.npz"
    result = runner.invoke(app, ["record", str(run), "--episodes", "2", "--out", str(out)])
    assert result.exit_code == 0, result.output
    episodes, meta = load_trajectory(out)
    assert len(episodes) == 2 and meta["model"] == str(run)
    assert [e.seed for e in episodes] == [e.seed for e in final[:2]]


def test_the_exploration_curriculum_example_runs_and_resumes_with_its_lessons(tmp_path):
    raw = yaml.safe_load((ROOT / "configs" / "explore_curriculum.yaml").read_text())
    curriculum = yaml.safe_load((ROOT / raw["curriculum"]).read_text())
    # lesson 0 ends on a trivially met criterion so that the run shows a lesson change
    for spec in curriculum["environment_parameters"].values():
        spec["curriculum"][0]["completion_criteria"].update(measure="progress", threshold=0.05, min_lesson_length=1)
    raw.update(curriculum=curriculum, total_timesteps=1024, n_envs=2, vec_env="subproc", checkpoint_every=512,
               eval={"every": 512, "episodes": 2, "wall": 60.0})  # fmt: skip
    raw["env"]["kwargs"]["max_steps"] = 60
    raw["hyperparameters"].update(n_steps=128, batch_size=128)
    cfg = tmp_path / "explore.yaml"
    cfg.write_text(yaml.safe_dump(raw))
    run = tmp_path / "run"
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 0, result.output
    changes = read_csv(run / "curriculum.csv")
    assert {r["parameter"] for r in changes} >= {"scene_params.n_obstacles"}
    assert any(r["lesson"] == "1" for r in changes)
    assert "curriculum/scene_params.n_obstacles" in read_csv(run / "progress.csv")[-1]
    state = json.loads(sorted((run / "checkpoints").glob("*.json"))[-1].read_text())
    assert state["curriculum"]
    resumed = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--resume", "--total-timesteps", "1536",
                                  "--no-progress"])  # fmt: skip
    assert resumed.exit_code == 0, resumed.output
    # the summary says where each parameter's lessons ended: the last change the CSV logged, of 7
    last = {r["parameter"]: int(r["lesson"]) for r in read_csv(run / "curriculum.csv")}
    reached = json.loads((run / "summary.json").read_text())["curriculum"]
    assert reached == {p: {"lesson": last.get(p, 0), "of": 7} for p in curriculum["environment_parameters"]}


def test_batched_vec_env_trains_like_the_reference(tmp_path, tiny_run):
    assert yaml.safe_load((tiny_run / "config.yaml").read_text())["vec_env"] == "batched"  # push_easy's
    runs = {"batched": read_csv(tiny_run / "progress.csv")}
    cfg = tiny_config(tmp_path, vec_env="dummy")  # the reference: one single env per slot
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(tmp_path / "dummy"), "--no-progress"])
    assert result.exit_code == 0, result.output
    runs["dummy"] = read_csv(tmp_path / "dummy" / "progress.csv")
    # same seeds, same scenes, same observations: the learning curves agree
    for key in ("rollout/ep_rew_mean", "reward/forward", "train/loss"):
        a = [float(r[key]) for r in runs["dummy"] if r[key]]
        b = [float(r[key]) for r in runs["batched"] if r[key]]
        assert len(a) == len(b) > 0
        assert a == pytest.approx(b, rel=1e-4, abs=1e-6), key


def test_evaluation_follows_the_lesson_unless_told_to_use_the_configured_task(tmp_path):
    from boxpush2d.curriculum import Curriculum
    from boxpush2d.training.train import TaskEval

    lessons = {"environment_parameters": {"scene_params.goal_position": {"curriculum": [
        {"name": "Near", "value": [11.0, 8.0],
         "completion_criteria": {"measure": "success_rate", "threshold": 0.9, "min_lesson_length": 10}},
        {"name": "Far", "value": [12.5, 8.0]},
    ]}}}  # fmt: skip
    for follow, expected in ((True, {"scene_params.goal_position": [11.0, 8.0]}), (False, None)):
        cfg = load_run_config(tiny_config(tmp_path, eval={"every": 512, "episodes": 3, "follow_curriculum": follow}))
        evaluator = TaskEval(cfg, tmp_path)
        evaluator.curriculum = Curriculum.from_dict(lessons, source="test")
        assert evaluator._lesson_values() == expected


def test_a_normalised_policy_trains_saves_and_evaluates(tmp_path):
    cfg = tiny_config(tmp_path, network={"hidden_units": 32, "num_layers": 2, "normalize_observations": True})
    run = tmp_path / "run"
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 0, result.output
    from stable_baselines3 import PPO

    from boxpush2d.training.normalize import norm_layers

    (layer,) = norm_layers(PPO.load(run / "model.zip", device="cpu").policy)
    assert layer.count.item() > 0 and float(layer.var.min()) >= 0.0  # statistics were gathered and saved
    out = runner.invoke(app, ["eval", str(run), "--episodes", "2"])
    assert out.exit_code == 0, out.output
