"""`init_from`: a new run starts from another run's weights (fine-tuning with its own hyperparameters)."""

import json
from pathlib import Path

import pytest
import torch
import yaml
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.training.config import load_run_config
from boxpush2d.training.models import load_model
from tests.training.test_train import tiny_config

runner = CliRunner()


def _weights(run: Path) -> dict[str, torch.Tensor]:
    """The policy's trained parameters (not the observation statistics, which move between rollouts)."""
    from stable_baselines3.common.env_util import make_vec_env

    cfg = load_run_config(run / "config.yaml")
    venv = make_vec_env(cfg.env.id, n_envs=1, env_kwargs=cfg.env_kwargs())
    try:
        model = load_model(run / "model.zip", cfg.algo, env=venv)
    finally:
        venv.close()
    return {k: v.clone() for k, v in model.policy.state_dict().items() if "running" not in k and "count" not in k}


@pytest.fixture(scope="module")
def source(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("source")
    result = runner.invoke(app, ["train", str(tiny_config(tmp)), "--run-dir", str(tmp / "run"), "--no-progress"])
    assert result.exit_code == 0, result.output
    return tmp / "run"


def test_a_run_starts_from_the_weights_it_names(tmp_path, source):
    # a learning rate of 1e-12 keeps Adam's steps below 1e-9: the weights stay the source's
    cfg = tiny_config(tmp_path, init_from=str(source))
    raw = yaml.safe_load(cfg.read_text())
    raw["hyperparameters"]["learning_rate"] = 1e-12
    cfg.write_text(yaml.safe_dump(raw))
    result = runner.invoke(app, ["train", str(cfg), "--run-dir", str(tmp_path / "tuned"), "--no-progress"])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "tuned" / "summary.json").read_text())
    assert summary["timesteps"] == 1024  # its own budget, trained in full
    (tmp_path / "f").mkdir()
    fresh = runner.invoke(app, ["train", str(tiny_config(tmp_path / "f", seed=1)), "--run-dir",
                                str(tmp_path / "fresh"), "--no-progress"])  # fmt: skip
    assert fresh.exit_code == 0, fresh.output
    have, want, other = _weights(tmp_path / "tuned"), _weights(source), _weights(tmp_path / "fresh")
    assert have.keys() == want.keys()
    assert all(torch.allclose(have[k], want[k], atol=1e-8) for k in want)
    assert not all(torch.allclose(other[k], want[k], atol=1e-3) for k in want)
    assert yaml.safe_load((tmp_path / "tuned" / "config.yaml").read_text())["init_from"] == str(source)


def test_init_from_a_missing_file_or_another_network_is_refused(tmp_path, source):
    missing = tiny_config(tmp_path, init_from=str(tmp_path / "nowhere.zip"))
    result = runner.invoke(app, ["train", str(missing), "--run-dir", str(tmp_path / "a"), "--no-progress"])
    assert result.exit_code == 2
    assert "init_from" in result.output and "nowhere.zip" in result.output
    assert not (tmp_path / "a" / "config.yaml").exists()

    raw = yaml.safe_load(tiny_config(tmp_path, init_from=str(source)).read_text())
    raw["network"] = {**raw.get("network", {}), "hidden_units": 17}
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump(raw))
    result = runner.invoke(app, ["train", str(other), "--run-dir", str(tmp_path / "b"), "--no-progress"])
    assert result.exit_code == 2
    assert "init_from" in result.output and "network" in result.output
    assert not (tmp_path / "b" / "config.yaml").exists()
