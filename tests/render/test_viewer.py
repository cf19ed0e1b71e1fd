"""The viser viewer: inputs and errors, loopback binding, the live page and the offline export
in headless Debian Chromium (see BROWSER_SETUP.md for what CI installs)."""

from __future__ import annotations

import shutil
import socket
import time
from pathlib import Path

import cv2
import gymnasium as gym
import numpy as np
import pytest

import boxpush2d  # noqa: F401 - registers the envs
from boxpush2d.episodes import RecordEpisodes, save_trajectory
from boxpush2d.errors import BoxPushError
from boxpush2d.render.meshes import prism, triangulate
from boxpush2d.render.viewer import (
    ViewerError,
    export_html,
    find_runs,
    serve,
    view_main,
)

pytestmark = pytest.mark.timeout(120)  # a hung browser or server fails the test, not CI
TIMEOUT = 20.0  # [s] the bound on every wait; the client connects in a few seconds on SwiftShader


def wait_for(cond, timeout: float = TIMEOUT, what: str = "condition"):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if value := cond():
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """A run directory whose trajectories.npz holds three short recorded episodes."""
    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=30))
    for seed in range(3):
        env.reset(seed=seed)
        env.action_space.seed(seed)
        done = False
        while not done:
            _, _, term, trunc, _ = env.step(env.action_space.sample())
            done = term or trunc
    env.close()
    run = tmp_path_factory.mktemp("run")
    save_trajectory(run / "trajectories.npz", env.episodes)
    return run


@pytest.fixture
def viewer(run_dir):
    handle = serve(run_dir, port=0)  # any free port: tests may run beside a real viewer
    yield handle
    handle.stop()


def local(url: str) -> bool:
    return url.startswith(("file:", "data:", "blob:"))


def not_blank(png: bytes) -> float:
    img = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    assert img is not None and img.size
    return float(img.std())


# --- inputs, errors, geometry ---------------------------------------------------------------------
def test_inputs_and_user_errors(run_dir, tmp_path):
    assert find_runs(run_dir) == {run_dir.name: run_dir / "trajectories.npz"}
    assert find_runs(run_dir / "trajectories.npz") == {"trajectories": run_dir / "trajectories.npz"}
    with pytest.raises(ViewerError, match="no such file"):
        serve(tmp_path / "nope.npz")
    with pytest.raises(ViewerError, match="holds no trajectories.npz"):
        export_html(tmp_path, tmp_path / "x.html")
    corrupt = tmp_path / "corrupt.npz"
    corrupt.write_bytes(b"PK\x03\x04 not a zip")
    with pytest.raises(BoxPushError, match="corrupt"):
        serve(corrupt)
    study = tmp_path / "study"
    for name in ("a/seed_0", "b/seed_0"):
        shutil.copytree(run_dir, study / name)
    assert list(find_runs(study)) == ["a/seed_0", "b/seed_0"]
    with pytest.raises(ViewerError, match="export takes one trajectory file"):
        export_html(study, tmp_path / "x.html")


def test_study_directory_offers_a_run_dropdown(run_dir, tmp_path):
    for name in ("a", "b"):
        shutil.copytree(run_dir, tmp_path / name)
    with serve(tmp_path, port=0) as h:
        assert h.run is not None and h.run.options == ("a", "b")
        h.run.value = "b"  # fires the callback as a browser would
        assert len(h.episode.options) == 3 and h.timestep.max == 30


def test_triangulate_concave_and_prism_faces_outward():
    ell = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
    p, faces = triangulate(ell)
    a, b, c = p[faces[:, 0]], p[faces[:, 1]], p[faces[:, 2]]
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    assert len(faces) == 4 and np.all(cross > 0) and np.isclose(cross.sum() / 2, 3.0)
    v, f = prism([[0, 0], [1, 0], [1, 1], [0, 1]], 0.0, 1.0)
    tri = v[f]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert np.all(np.einsum("ij,ij->i", normal, tri.mean(axis=1) - (0.5, 0.5, 0.5)) > 0)


# --- the live server ------------------------------------------------------------------------------
def listening_addresses(port: int) -> set[str]:
    try:
        import psutil
    except ImportError:  # Linux without psutil: read the kernel's socket tables
        found = set()
        for table in ("/proc/net/tcp", "/proc/net/tcp6"):
            for line in Path(table).read_text().splitlines()[1:]:
                local, state = line.split()[1], line.split()[3]
                addr, hexport = local.rsplit(":", 1)
                if state == "0A" and int(hexport, 16) == port:  # 0A: LISTEN
                    found.add("127.0.0.1" if addr == "0100007F" else addr)
        return found
    conns = psutil.Process().net_connections(kind="tcp")
    return {c.laddr.ip for c in conns if c.status == psutil.CONN_LISTEN and c.laddr.port == port}


def test_binds_loopback_by_default_and_reports_the_real_port(run_dir):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        busy = taken.getsockname()[1]
        with serve(run_dir, port=busy) as h:
            assert h.port != busy  # viser moved on to a free port; the URL says which
            assert h.url == f"http://127.0.0.1:{h.port}"
            assert listening_addresses(h.port) == {"127.0.0.1"}


def test_view_main_prints_the_url_and_exports(run_dir, tmp_path, capsys):
    h = view_main(run_dir, "127.0.0.1", 0, None, block=False)
    try:
        assert h.url in capsys.readouterr().out
    finally:
        h.stop()
    out = tmp_path / "run.html"
    assert view_main(run_dir, "127.0.0.1", 0, out) is None
    assert out.stat().st_size > 100_000 and str(out) in capsys.readouterr().out


def test_live_viewer_in_chromium(viewer, page, tmp_path):
    page.goto(viewer.url)
    wait_for(viewer.server.get_clients, what="the page's websocket")
    # The episode dropdown: choose the second episode in the page.
    second = viewer.episode.options[1]
    page.get_by_role("combobox", name="Episode", exact=True).click()
    page.get_by_role("option", name=second).click()
    wait_for(lambda: viewer.episode.value == second, what="the episode to change")
    # Play: the timestep advances on the server and in the page's slider.
    page.get_by_role("button", name="Play").click()
    wait_for(lambda: viewer.timestep.value >= 3, what="the timestep slider to advance")
    slider_id = page.locator("label", has_text="Timestep").get_attribute("for")
    thumb = page.locator(f'[id="{slider_id}"] [role="slider"]')
    wait_for(lambda: float(thumb.get_attribute("aria-valuenow")) > 0, what="the page's slider")
    page.get_by_role("button", name="Pause").click()
    canvas = page.locator("canvas").first
    time.sleep(0.5)  # let the renderer draw the last poses
    png = canvas.screenshot()
    (tmp_path / "live.png").write_bytes(png)  # kept by pytest for a person to look at
    assert not_blank(png) > 10.0


def test_export_plays_offline_from_file(run_dir, tmp_path, page):
    html = export_html(run_dir, tmp_path / "episodes.html")
    requests, sockets = [], []
    page.on("request", lambda r: requests.append(r.url))
    page.on("websocket", lambda ws: sockets.append(ws.url))
    page.route("**/*", lambda route: route.continue_() if local(route.request.url) else route.abort())
    with page.expect_console_message(lambda m: "Embedded data loaded" in m.text, timeout=TIMEOUT * 1000):
        page.goto(html.as_uri())
    canvas = page.locator("canvas").first
    canvas.wait_for()
    time.sleep(2.0)  # the scene fades in and plays; any late fetch would show up here
    png = canvas.screenshot()
    (tmp_path / "export.png").write_bytes(png)
    assert not_blank(png) > 10.0
    offsite = [u for u in requests if not local(u)]
    assert not offsite and not sockets, f"the export reached out: {offsite + sockets}"
