"""The static player page: its controls in headless Chromium, and the poses it draws against the trajectory."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.episodes import load_trajectory

pytestmark = pytest.mark.timeout(120)


def test_player_controls_play_pause_speed_episode_and_scrub(random_run, tmp_path, page):
    res = CliRunner().invoke(app, ["view", str(random_run), "--player", str(tmp_path / "player.html")])
    assert res.exit_code == 0, res.output
    eps, _ = load_trajectory(random_run)
    requests = []
    page.on("request", lambda r: requests.append(r.url))
    page.goto((tmp_path / "player.html").as_uri())
    assert page.locator("#episode option").count() == len(eps)

    page.locator("#scrub").fill("7")  # scrub to state 7: the drawn poses are the recorded ones
    for name in ("agent", "box"):
        got = page.evaluate(f"window.player.pose({name!r})")
        np.testing.assert_allclose(got, eps[0].path(name)[7], atol=1e-6)

    page.select_option("#speed", "0.25")  # the 2.5 s episode then lasts 10 s: time to pause it mid-way
    page.get_by_role("button", name="play").click()
    page.wait_for_function("window.player.state.t > 0.7")  # from state 7, at 0.7 s: it plays on
    page.get_by_role("button", name="pause").click()
    held = page.evaluate("window.player.state.t")
    page.wait_for_timeout(300)
    assert page.evaluate("window.player.state.t") == held < 2.5 and page.evaluate("window.player.state.speed") == 0.25

    page.select_option("#episode", "2")
    assert page.evaluate("window.player.state.episode") == 2 and page.evaluate("window.player.state.t") == 0
    np.testing.assert_allclose(page.evaluate("window.player.pose('box')"), eps[2].path("box")[0], atol=1e-6)
    assert page.locator("#scrub").get_attribute("max") == str(eps[2].steps)
    assert all(u.startswith("file://") for u in requests), requests  # offline: nothing fetched
