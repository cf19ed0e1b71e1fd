from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
TINY_OVERRIDES = {
    "total_timesteps": 512,
    "n_envs": 2,
    "hyperparameters.n_steps": 128,
    "hyperparameters.batch_size": 128,
    "eval.every": 256,
    "eval.episodes": 2,
    "checkpoint_every": 256,
}


@pytest.fixture
def tiny_study(tmp_path):
    def make(variants=None, seeds=(0, 1), **extra):
        study = {
            "name": "tiny",
            "base": str(ROOT / "configs" / "push_easy.yaml"),
            "seeds": list(seeds),
            "baseline": "full",
            "variants": variants or {"full": {}, "rays_4": {"env.kwargs.sensors.agent.n_rays": 4}},
            "overrides": TINY_OVERRIDES,
            "eval": {"episodes": 3},
            **extra,
        }
        path = tmp_path / "study.yaml"
        path.write_text(yaml.safe_dump(study))
        return path

    return make
