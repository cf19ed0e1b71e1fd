"""Every study file committed under experiments/ loads and expands into its runs, so that the
command its README gives does not fail on a typo in the file."""

from pathlib import Path

import pytest
import yaml

from boxpush2d.ablation.study import expand, load_study

EXPERIMENTS = Path(__file__).parents[2] / "experiments"
STUDIES = sorted(p for p in EXPERIMENTS.glob("*/*.yaml") if "variants" in (yaml.safe_load(p.read_text()) or {}))


def test_the_studies_are_found():
    assert {p.parent.name for p in STUDIES} >= {"box_manipulation", "exploration", "physics_aware", "demo"}


@pytest.mark.parametrize("path", STUDIES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_a_committed_study_expands_into_its_runs(path):
    spec, base, _ = load_study(path)
    runs = expand(spec, base)
    if spec.variants:  # else generated per configuration (the mass study's one trial each)
        assert len(runs) == len(spec.seeds) * len(spec.variants)
    assert runs
    assert len({r.id for r in runs}) == len(runs)
