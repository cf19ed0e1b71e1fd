"""Study files: expansion, generated variants, validation of dotted paths, stable ids."""

import re

import pytest
import yaml

from boxpush2d.ablation.study import expand, load_study
from boxpush2d.errors import ConfigError
from boxpush2d.rewards import PRESETS


def test_expansion_is_variants_times_seeds_with_stable_ids(tiny_study):
    spec, base, _ = load_study(tiny_study())
    runs = expand(spec, base)
    # seed-major, so a study stopped part-way has every variant at the same seeds
    assert [(r.variant, r.seed) for r in runs] == [("full", 0), ("rays_4", 0), ("full", 1), ("rays_4", 1)]
    assert len({r.id for r in runs}) == 4
    assert [r.id for r in expand(*load_study(tiny_study())[:2])] == [r.id for r in runs]  # stable
    rays = next(r for r in runs if r.variant == "rays_4")
    assert rays.config.env.kwargs["sensors"]["agent"]["n_rays"] == 4 and rays.config.total_timesteps == 512
    # a different seed list changes nothing for the runs that stay
    other = expand(*load_study(tiny_study(seeds=(1, 5)))[:2])
    assert {r.id for r in other} & {r.id for r in runs} == {r.id for r in runs if r.seed == 1}


def test_generated_variants_drop_scale_and_sweep(tiny_study):
    spec, base, _ = load_study(
        tiny_study(
            variants={"full": {}},
            generate={
                "drop_each": "rewards",
                "scale_each": {"rewards": [0.5, 2.0]},
                "sweep": {"env.kwargs.sensors.agent.n_rays": [4, 30]},
            },
        )  # fmt: skip
    )
    runs = expand(spec, base)
    names = sorted({r.variant for r in runs})
    terms = PRESETS["box_manipulation"]
    assert {f"no_{t}" for t in terms} <= set(names) and "forward_x0.5" in names and "success_x2" in names
    assert {"n_rays_4", "n_rays_30", "full"} <= set(names)
    by = {r.variant: r for r in runs if r.seed == 0}
    assert by["no_forward"].config.rewards == {**terms, "forward": 0.0}
    assert by["collision_x2"].config.rewards["collision"] == 2 * terms["collision"]
    assert len(runs) == 2 * (1 + len(terms) * 3 + 2)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        (
            {"env.kwargs.sensors.agent.n_ray": 4},
            "no key 'n_ray' under env.kwargs.sensors.agent (did you mean 'n_rays'?)",
        ),
        ({"env.kwarg.scene": "dense"}, "no key 'kwarg' under env (did you mean 'kwargs'?)"),
        ({"hyperparameters.learning_rat": 1.0}, "did you mean 'learning_rate'"),
        ({"env.kwargs.scene_params.box_lvl": 3}, "no key 'box_lvl' under env.kwargs.scene_params"),
        ({"env.kwargs.scene_params.box_level": 30}, "box_level"),
        ({"env.kwargs.action_mode": "hover"}, "unknown action mode 'hover'"),
        ({"totl_timesteps": 3}, "did you mean 'total_timesteps'"),
    ],
)
def test_a_wrong_path_or_value_is_named(tiny_study, override, message):
    spec, base, _ = load_study(tiny_study(variants={"full": {}, "bad": override}))
    with pytest.raises(ConfigError, match=message.replace("(", "\\(").replace(")", "\\)").replace("?", "\\?")):
        expand(spec, base)


def test_study_file_errors(tiny_study, tmp_path):
    path = tiny_study(baseline="nope")
    with pytest.raises(ConfigError, match="unknown baseline variant 'nope'"):
        expand(*load_study(path)[:2])
    raw = yaml.safe_load(path.read_text())
    raw["base"] = "missing.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(ConfigError, match="run config 'missing.yaml' not found"):
        load_study(path)
    raw["sedes"] = [1]
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(ConfigError, match="did you mean 'seeds'"):
        load_study(path)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"seeds": [0, 0]}, "seeds: 0 given twice"),
        ({"variants": {"full": {}, "": {}}}, "'' is not a valid name"),
        ({"name": "../../.."}, "name: '../../..' is not a valid name"),
        ({"variants": {"full": {}, "a/b": {}}}, "'a/b' is not a valid name"),
        (
            {"metrics": ["success_rate", "sucess_rate"]},
            "unknown metric 'sucess_rate' \\(did you mean 'success_rate'\\?\\)",
        ),
        ({"eval": {"episodes": 3, "scenes": ["sparse", "corridr"]}}, "eval scene 'corridr'.*unknown scene 'corridr'"),
        ({"variants": {"full": {}, "c": {"curriculum": "no_such_curriculum.yaml"}}}, "no_such_curriculum.yaml"),
        (
            {"variants": {"full": {}, "lr": {"hyperparameters.learning_rate": "fast"}}},
            "learning_rate: must be a number",
        ),
        ({"variants": {"full": {}, "sac": {"algo": "sac"}}}, "algo 'sac' needs a continuous"),
    ],
)
def test_study_mistakes_fail_at_dry_run(tiny_study, changes, message):
    """Each of these used to surface only after every run had trained (or never)."""
    from typer.testing import CliRunner

    from boxpush2d.cli import app

    result = CliRunner().invoke(app, ["ablate", str(tiny_study(**changes)), "--dry-run"])
    assert result.exit_code == 2, result.output
    assert re.search(message, " ".join(result.output.split())), result.output
