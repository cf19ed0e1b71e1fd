"""Model files never run code: every pickled entry is rebuilt or the file is refused (training.models)."""

import base64
import io
import json
import os
import pickle
import shutil
import zipfile
from pathlib import Path

import gymnasium as gym
import pytest
import torch
import yaml
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.training.evaluate import load_policy
from boxpush2d.training.models import ModelFileError, load_model, pickle_globals

ROOT = Path(__file__).resolve().parents[2]
POLICY = ROOT / "experiments" / "animation" / "policies" / "default_push"
runner = CliRunner()


class _Touch:
    """Unpickling this calls os.system: the payload a hostile model file would carry."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def _run_copy(tmp_path: Path) -> Path:
    run = tmp_path / "run"
    shutil.copytree(POLICY, run)
    return run


def _rewrite_zip(path: Path, change) -> None:
    """Rewrite one model zip, passing {name: bytes} through `change`."""
    with zipfile.ZipFile(path) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    change(entries)
    with zipfile.ZipFile(path, "w") as z:
        for name, data in entries.items():
            z.writestr(name, data)


def _poison_data(path: Path, key: str, payload) -> None:
    def change(entries):
        data = json.loads(entries["data"])
        data[key] = {":type:": "<class 'function'>", ":serialized:": base64.b64encode(pickle.dumps(payload)).decode()}
        entries["data"] = json.dumps(data).encode()

    _rewrite_zip(path, change)


def test_the_committed_policies_load_and_act():
    env_id, kwargs, policy = load_policy(POLICY, None, None)
    env = gym.make(env_id, **kwargs)
    obs, _ = env.reset(seed=0)
    assert env.action_space.contains(policy(obs))


@pytest.mark.parametrize("key", ["lr_schedule", "clip_range", "observation_space", "policy_class"])
def test_a_pickled_os_system_in_a_known_entry_is_refused_by_eval(tmp_path, key):
    run = _run_copy(tmp_path)
    marker = tmp_path / "pwned"
    _poison_data(run / "model.zip", key, _Touch(marker))
    result = runner.invoke(app, ["eval", str(run), "--episodes", "1"])
    assert result.exit_code == 2, result.output
    assert "refusing to load" in result.output and "system" in result.output
    assert not marker.exists()


def test_an_unknown_pickled_entry_is_refused_even_when_harmless(tmp_path):
    run = _run_copy(tmp_path)
    _poison_data(run / "model.zip", "extra_state", [1, 2, 3])
    with pytest.raises(ModelFileError, match="extra_state"):
        load_policy(run, None, None)


def test_pickled_code_in_the_weights_is_refused(tmp_path):
    """SB3 reads the .pth entries with torch.load(weights_only=True); a pickled call there fails."""
    run = _run_copy(tmp_path)
    marker = tmp_path / "pwned"
    buf = io.BytesIO()
    torch.save({"x": _Touch(marker)}, buf)  # torch.save pickles the object as it is
    _rewrite_zip(run / "model.zip", lambda e: e.__setitem__("policy.pth", buf.getvalue()))
    result = runner.invoke(app, ["eval", str(run), "--episodes", "1"])
    assert result.exit_code == 2 and "cannot load" in result.output, result.output
    assert not marker.exists()


def test_a_hostile_model_file_is_refused_by_every_entry_point(tmp_path):
    """record, animate --push, train --resume and the study runner all go through load_model."""
    run = _run_copy(tmp_path)
    marker = tmp_path / "pwned"
    _poison_data(run / "model.zip", "lr_schedule", _Touch(marker))
    record = runner.invoke(app, ["record", str(run), "--out", str(tmp_path / "t.npz"), "--episodes", "1"])
    animate = runner.invoke(app, ["animate", "living_room", "--push", str(run), "--out", str(tmp_path / "anim")])
    for result in (record, animate):
        assert result.exit_code == 2 and "refusing to load" in result.output, result.output
    # train --resume: a checkpoint is loaded with the run's vec env
    cfg = yaml.safe_load((run / "config.yaml").read_text())
    (run / "checkpoints").mkdir()
    ckpt = run / "checkpoints" / "model_000000000128.zip"
    shutil.copy(run / "model.zip", ckpt)
    ckpt.with_suffix(".json").write_text(json.dumps({"timesteps": 128}))
    (run / "model.zip").unlink()
    resume = runner.invoke(app, ["train", str(run / "config.yaml"), "--run-dir", str(run), "--resume", "--no-progress"])
    assert resume.exit_code == 2 and "refusing to load" in resume.output, resume.output
    assert cfg == yaml.safe_load((run / "config.yaml").read_text())
    assert not marker.exists()


@pytest.mark.parametrize(
    "content",
    [b"", b"PK\x03\x04 truncated", os.urandom(4096), None],
    ids=["empty", "truncated-header", "random", "truncated-zip"],
)
def test_damaged_model_files_are_exit_2(tmp_path, content):
    run = _run_copy(tmp_path)
    model = run / "model.zip"
    if content is None:
        content = model.read_bytes()[: model.stat().st_size // 2]
    model.write_bytes(content)
    result = runner.invoke(app, ["eval", str(run), "--episodes", "1"])
    assert result.exit_code == 2, result.output
    assert "model" in result.output and "Traceback" not in result.output


def test_a_model_evaluated_on_another_env_is_named_as_a_mismatch(tmp_path):
    result = runner.invoke(app, ["eval", str(POLICY / "model.zip"), "--env", "boxpush2d/Explore-v0", "--episodes", "1"])
    assert result.exit_code == 2 and "do not fit this env" in result.output, result.output
    bare = tmp_path / "model.zip"
    shutil.copy(POLICY / "model.zip", bare)
    result = runner.invoke(app, ["eval", str(bare), "--env", "boxpush2d/Explore-v0", "--episodes", "1"])
    assert result.exit_code == 2 and "not a model file of" in result.output, result.output


def test_the_pickle_scanner_reads_imports_without_running_them(tmp_path):
    marker = tmp_path / "pwned"
    names = pickle_globals(pickle.dumps(_Touch(marker)))
    assert names == {("posix", "system")} or names == {("os", "system")}
    assert not marker.exists()
    assert pickle_globals(b"not a pickle") is None


def test_load_model_needs_no_pickle_for_each_algorithm(tmp_path):
    from stable_baselines3 import DQN, SAC

    for cls, algo, kwargs in ((SAC, "sac", {"action_mode": "continuous"}), (DQN, "dqn", {})):
        env = gym.make("boxpush2d/Navigate-v0" if algo == "dqn" else "boxpush2d/Push-v0", **kwargs)
        model = cls("MlpPolicy", env, learning_starts=8, batch_size=8, buffer_size=100, seed=0)
        model.learn(16)
        path = tmp_path / f"{algo}.zip"
        model.save(path)
        loaded = load_model(path, algo, spaces=(env.observation_space, env.action_space))
        obs, _ = env.reset(seed=0)
        assert (loaded.predict(obs, deterministic=True)[0] == model.predict(obs, deterministic=True)[0]).all()
