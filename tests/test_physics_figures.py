"""experiments/physics_aware/figures.py: the per-configuration mass trials' statistics against values
worked out by hand from a few episodes."""

import pytest

from tests.scripts import load_script


@pytest.fixture(scope="module")
def figures():
    return load_script("physics_aware/figures.py", "physics_figures")


def ep(success: bool, heavy: bool | None, energy: float) -> dict:
    return {"success": success, "pushed_heavy": heavy, "energy": energy}


def test_trial_counts_heavy_pushes_and_energy_over_successes_only(figures):
    episodes = [ep(True, True, 30.0), ep(True, False, 10.0), ep(True, False, 20.0), ep(False, None, 99.0)]
    t = figures.trial("energy_aware_c13", episodes)
    assert (t["reward"], t["configuration"]) == ("energy_aware", 13)
    assert (t["episodes"], t["successes"], t["heavy"]) == (4, 3, 1)
    assert t["success_rate"] == pytest.approx(0.75)
    assert t["heavy_rate"] == pytest.approx(1 / 3)
    assert t["energy_per_success"] == pytest.approx(20.0)  # (30 + 10 + 20) / 3: the failure's 99 J is left out
    failed = figures.trial("basic_c0", [ep(False, None, 5.0)])
    assert failed["heavy_rate"] is None and failed["energy_per_success"] is None and failed["success_rate"] == 0


def test_per_reward_means_over_trials_and_counts_light_only_trials(figures):
    trials = [
        figures.trial("basic_c0", [ep(True, False, 10.0), ep(True, False, 30.0)]),  # light only, 20 J
        figures.trial("basic_c1", [ep(True, True, 40.0), ep(False, None, 1.0)]),  # heavy, 40 J
        figures.trial("basic_c2", [ep(False, None, 2.0), ep(False, None, 3.0)]),  # never succeeded
    ]
    r = figures.per_reward(trials)
    assert (r["trials"], r["trials_with_success"], r["always_light"]) == (3, 2, 1)
    assert (r["heavy_episodes"], r["successful_episodes"]) == (1, 3)
    assert r["heavy_rate"]["mean"] == pytest.approx(0.5) and r["heavy_rate"]["n"] == 2  # (0 + 1) / 2 trials
    assert r["energy_per_success"]["mean"] == pytest.approx(30.0)  # (20 + 40) / 2
    assert r["success_rate"]["mean"] == pytest.approx(0.5) and r["success_rate"]["n"] == 3  # (1 + 0.5 + 0) / 3
    assert list(r["by_configuration"]) == [0, 1, 2]
