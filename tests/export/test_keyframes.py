"""Plain keyframes (t, x, y, theta) per body, as CSV and JSON, against the trajectory they came from."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.episodes import load_trajectory
from boxpush2d.export.keyframes import RIG_COLUMNS


def test_csv_per_body_equals_the_trajectory(random_run, tmp_path):
    eps, _ = load_trajectory(random_run)
    res = CliRunner().invoke(app, ["export", str(random_run), "--csv", str(tmp_path / "kf")])
    assert res.exit_code == 0, res.output
    files = sorted(p.name for p in (tmp_path / "kf").iterdir())
    assert files == sorted(f"episode{i}_{b}.csv" for i, ep in enumerate(eps) for b in ep.bodies)
    for i, ep in enumerate(eps):
        for k, body in enumerate(ep.bodies):
            with open(tmp_path / "kf" / f"episode{i}_{body}.csv", newline="") as f:
                rows = list(csv.reader(f))
            rig = list(RIG_COLUMNS) if body == ep.agent else []
            assert rows[0] == ["t", "x", "y", "theta", *rig] and len(rows) == ep.steps + 2
            got = np.array([r[:4] for r in rows[1:]], dtype=float)
            np.testing.assert_allclose(got[:, 0], ep.time - ep.time[0], rtol=0, atol=1e-12)
            np.testing.assert_allclose(got[:, 1:3], ep.pose[:, k, :2], rtol=0, atol=1e-12)  # full precision
            np.testing.assert_allclose(np.cos(got[:, 3]), np.cos(ep.pose[:, k, 2]), atol=1e-12)
            assert np.all(np.abs(np.diff(got[:, 3])) < np.pi)  # unwrapped: no jumps of 2 pi


def test_json_holds_summary_and_keyframes_per_episode(animation, tmp_path):
    (ep,), _ = load_trajectory(animation)
    res = CliRunner().invoke(app, ["export", str(animation), "--json", str(tmp_path / "k.json"), "--fps", "5"])
    assert res.exit_code == 0, res.output
    doc = json.loads((tmp_path / "k.json").read_text())
    assert doc["format"] == "boxpush2d-keyframes" and doc["units"]["theta"] == "rad"
    (e,) = doc["episodes"]
    assert e["success"] is True and e["scene"] == ep.scene.name and set(e["bodies"]) == set(ep.bodies)
    crate = e["bodies"]["crate"]
    t = np.array(crate["t"])
    np.testing.assert_allclose(np.diff(t)[:-1], 0.2, atol=1e-12)
    np.testing.assert_allclose(crate["y"], np.interp(t, ep.time - ep.time[0], ep.path("crate")[:, 1]), atol=1e-12)
    assert e["return"] == pytest.approx(sum(e["reward_terms"].values()))
