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


def write_tiny_study(path: Path, variants=None, seeds=(0, 1), **extra) -> Path:
    """A study file of tiny runs of push_easy: `variants` (default full and rays_4) x `seeds`."""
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
    path.write_text(yaml.safe_dump(study))
    return path


@pytest.fixture
def tiny_study(tmp_path):
    def make(variants=None, seeds=(0, 1), **extra):
        return write_tiny_study(tmp_path / "study.yaml", variants, seeds, **extra)

    return make
