"""Every study file committed under experiments/ loads and expands into its runs, so that the
command its README gives does not fail on a typo in the file."""

import shutil
from pathlib import Path

import pytest
import yaml

from boxpush2d.ablation.runner import _register
from boxpush2d.ablation.store import Store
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


STORES = sorted(EXPERIMENTS.glob("*/*/results.sqlite"))


def _study_named(name: str):
    for path in STUDIES:
        if yaml.safe_load(path.read_text()).get("name") == name:
            return path
    raise AssertionError(f"no committed study file is named {name!r}")


@pytest.mark.parametrize("store_path", STORES, ids=lambda p: f"{p.parent.parent.name}/{p.parent.name}")
def test_a_committed_store_resumes_with_every_finished_run(store_path, tmp_path):
    """Rerunning a study's command on its committed store redoes no finished run, whatever fields the
    run config has gained since the store was written."""
    copy = tmp_path / "results.sqlite"
    shutil.copy(store_path, copy)
    with Store(copy) as store:
        spec, base, _ = load_study(_study_named(store.info("name")))
        runs = expand(spec, base)
        done_before = sorted((r.variant, r.seed) for r in store.runs("done"))
        _register(store, spec, runs)
        ids = {r.id: (r.variant, r.seed) for r in runs}
        done = store.runs("done")
        assert sorted((r.variant, r.seed) for r in done) == done_before
        assert all(r.id in ids for r in done)
        assert len({r.id for r in store.runs()} & set(ids)) == len(runs)  # each run held once
