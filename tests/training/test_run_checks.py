"""Run configs SB3 would reject deep inside fail before training; a failed train leaves nothing that
blocks a rerun; resume refuses a changed config and resumes the same way every time."""

import csv
import shutil
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from boxpush2d.cli import app

ROOT = Path(__file__).resolve().parents[2]
EASY = ROOT / "configs" / "push_easy.yaml"
runner = CliRunner()


def config(tmp_path, hyper=None, name="c.yaml", **changes) -> Path:
    raw = yaml.safe_load(EASY.read_text())
    raw.update(total_timesteps=512, n_envs=2, eval={"every": 256, "episodes": 2}, checkpoint_every=256)
    raw["hyperparameters"].update({"n_steps": 128, "batch_size": 128, **(hyper or {})})
    raw.update(changes)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(raw))
    return path


@pytest.mark.parametrize(
    ("hyper", "changes", "message"),
    [
        ({}, {"algo": "sac", "hyperparameters": {}}, "algo 'sac' needs a continuous"),
        (
            {},
            {
                "algo": "dqn",
                "hyperparameters": {},
                "env": {"id": "boxpush2d/Push-v0", "kwargs": {"action_mode": "continuous"}},
            },
            "algo 'dqn' needs a Discrete",
        ),
        ({"learning_rate": "fast"}, {}, "learning_rate: must be a number, got 'fast'"),
        ({"learning_rate": -1e-3}, {}, "learning_rate: must be > 0"),
        ({"n_steps": 0}, {}, "n_steps: must be >= 1"),
        ({"gamma": float("nan")}, {}, "gamma: must be a number, got nan"),
        ({"clip_range": {"a": 1}}, {}, "clip_range: must be a number"),
        ({"batch_size": True}, {}, "batch_size: must be an integer, got True"),
        ({}, {"n_envs": True}, "n_envs: must be a number, not true/false"),
        ({}, {"env": {"id": "CartPole-v1"}}, "unknown boxpush2d env id 'CartPole-v1'"),
        ({}, {"env": {"id": "os:Anything"}}, "unknown boxpush2d env id 'os:Anything'"),
    ],
)
def test_configs_sb3_rejects_late_fail_before_training(tmp_path, hyper, changes, message):
    cfg = config(tmp_path, hyper, **changes)
    run = tmp_path / "run"
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.output.split()), result.output
    assert not (run / "config.yaml").exists()


def test_a_train_that_fails_after_starting_leaves_no_config_that_blocks_a_rerun(tmp_path):
    cfg = config(tmp_path, curriculum=str(tmp_path / "missing_curriculum.yaml"))
    run = tmp_path / "run"
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 2 and "missing_curriculum.yaml" in result.output, result.output
    assert not run.exists()
    run.mkdir()  # a folder the user made beforehand keeps existing, but holds no run
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 2 and run.is_dir() and not (run / "config.yaml").exists()


def _progress(run: Path, key: str) -> list[str]:
    with open(run / "progress.csv") as f:
        return [r[key] for r in csv.DictReader(f)]


def test_resume_refuses_a_changed_config_and_resumes_the_same_way_every_time(tmp_path):
    cfg = config(tmp_path)
    run = tmp_path / "run"
    assert runner.invoke(app, ["train", str(cfg), "--run-dir", str(run), "--no-progress"]).exit_code == 0
    changed = config(tmp_path, {"gamma": 0.9}, name="changed.yaml", seed=3)
    before = (run / "config.yaml").read_text()
    result = runner.invoke(app, ["train", str(changed), "--run-dir", str(run), "--resume", "--total-timesteps", "1024",
                                 "--no-progress"])  # fmt: skip
    assert result.exit_code == 2, result.output
    text = " ".join(result.output.split())
    assert "hyperparameters.gamma, seed differ" in text and (run / "config.yaml").read_text() == before
    # Two copies resumed from the same checkpoint: the same learning curve (RNG state restored from
    # the checkpoint; the episodes in flight at the checkpoint restart, as train() documents).
    copy = tmp_path / "copy"
    shutil.copytree(run, copy)
    for r in (run, copy):
        (r / "model.zip").unlink()  # a run killed after its checkpoint at 512
        args = ["train", str(cfg), "--run-dir", str(r), "--resume", "--total-timesteps", "1024", "--no-progress"]
        result = runner.invoke(app, args)
        assert result.exit_code == 0, result.output
    for key in ("train/loss", "rollout/ep_rew_mean", "train/approx_kl"):
        assert _progress(run, key) == _progress(copy, key) and _progress(run, key)


@pytest.mark.parametrize("algo", ["ppo", "sac", "dqn", "recurrent_ppo"])
def test_the_written_out_hyperparameters_are_the_algorithms_signatures(algo):
    from boxpush2d.training.config import ALGOS, HYPERPARAMETERS, signature_hyperparameters

    assert set(HYPERPARAMETERS) == set(ALGOS)
    assert list(HYPERPARAMETERS[algo]) == signature_hyperparameters(algo)


def test_validating_a_run_config_and_a_study_imports_no_torch(tmp_path):
    """A study's driver (and `--dry-run`) validates every run's config and env without torch: its
    import costs seconds in each fresh process."""
    import subprocess
    import sys

    from tests.ablation.conftest import write_tiny_study

    study = write_tiny_study(tmp_path / "study.yaml")
    code = ("import sys; from boxpush2d.training.config import load_run_config; "
            "from boxpush2d.ablation.study import expand, load_study; "
            f"load_run_config('configs/push_easy.yaml'); spec, base, _ = load_study('{study}'); "
            "assert len(expand(spec, base)) == 4; print('torch' in sys.modules)")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).parents[2])  # fmt: skip
    assert out.stdout.strip() == "False", out.stderr
