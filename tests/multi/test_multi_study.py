"""Studies vary the number of agents: a study file over PushCollab-v0 sweeps scene_params.n_agents, each
variant is checked at expansion, and a run trains and is scored with the group metrics."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from boxpush2d.ablation.runner import _execute
from boxpush2d.ablation.study import expand, load_study
from boxpush2d.errors import ConfigError

BASE = Path(__file__).resolve().parents[2] / "configs" / "push_collab.yaml"


def _study(tmp_path: Path, **changes) -> Path:
    spec = {"name": "agents", "base": str(BASE), "seeds": [0], "metrics": ["success_rate", "return"],
            "generate": {"sweep": {"env.kwargs.scene_params.n_agents": [2, 3]}}, "baseline": "n_agents_2",
            "variants": {}, **changes}  # fmt: skip
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def test_a_study_sweeps_the_number_of_agents(tmp_path):
    spec, base, _ = load_study(_study(tmp_path))
    runs = expand(spec, base)
    assert sorted(r.variant for r in runs) == ["n_agents_2", "n_agents_3"]
    assert {r.variant: r.config.env.kwargs["scene_params"]["n_agents"] for r in runs} == {
        "n_agents_2": 2,
        "n_agents_3": 3,
    }


def test_a_variant_with_too_few_agents_is_named_at_expansion(tmp_path):
    spec, base, _ = load_study(_study(tmp_path, generate={"sweep": {"env.kwargs.scene_params.n_agents": [1]}},
                                      baseline="n_agents_1"))  # fmt: skip
    with pytest.raises(ConfigError, match="n_agents_1.*needs 2 agents but n_agents is 1"):
        expand(spec, base)
    spec, base, _ = load_study(_study(tmp_path, variants={"typo": {"env.kwargs.scene_params.n_agent": 3}},
                                      baseline="typo", generate={}))  # fmt: skip
    with pytest.raises(ConfigError, match="n_agent"):
        expand(spec, base)


def test_a_study_run_of_three_agents_trains_and_is_scored(tmp_path):
    spec, base, _ = load_study(_study(tmp_path, overrides={"total_timesteps": 384, "n_envs": 1,
                                                           "hyperparameters.n_steps": 128,
                                                           "hyperparameters.batch_size": 128,
                                                           "hyperparameters.n_epochs": 1,
                                                           "env.kwargs.max_steps": 40, "eval.episodes": 1,
                                                           "eval.every": 10**6}))  # fmt: skip
    run = next(r for r in expand(spec, base) if r.variant == "n_agents_3")
    out = _execute(run.config.model_dump(mode="json"), tmp_path / "run", {"episodes": 2, "seed": 100})
    agg = out["metrics"][""]
    assert 0.0 <= agg["delivered_fraction"] <= 1.0 and agg["success_rate"] in (0.0, 0.5, 1.0)
    assert {"return/agent_0", "return/agent_1", "return/agent_2"} <= set(agg)
