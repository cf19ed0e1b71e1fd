"""Fixtures shared by the render and export tests: Debian's chromium through playwright, three.js from
the npm registry (installed once into pytest's cache, as CI installs chromium), and recorded episodes."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import gymnasium as gym
import pytest

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip
BROWSER_TIMEOUT = 60.0  # [s] the bound on every wait in a page (software WebGL is slow on a loaded machine)
THREE_VERSION = "0.187.0"  # three.js from npm, for the pages that play glTF


@pytest.fixture(scope="module")  # per module: a test that starts its own playwright must find none running
def browser():
    if not CHROMIUM.exists():
        pytest.skip(f"{CHROMIUM} is missing: CI installs Debian's chromium (tests/render/BROWSER_SETUP.md)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, timeout=BROWSER_TIMEOUT * 1000)
        yield b
        b.close()


@pytest.fixture
def page(browser):
    context = browser.new_context(viewport={"width": 800, "height": 500})
    context.set_default_timeout(BROWSER_TIMEOUT * 1000)
    yield context.new_page()
    context.close()


@pytest.fixture(scope="session")
def three_js(request, tmp_path_factory) -> Path:
    """The `three` npm package's folder (build/ and examples/jsm/), installed once per cache
    (once per session when pytest runs without its cache, `-p no:cacheprovider`)."""
    cache = getattr(request.config, "cache", None)
    name = f"npm-three-{THREE_VERSION}"
    root = Path(cache.mkdir(name)) if cache is not None else tmp_path_factory.mktemp(name)
    pkg = root / "node_modules" / "three"
    if (pkg / "build" / "three.module.js").is_file():
        return pkg
    npm = shutil.which("npm")
    if npm is None:
        pytest.skip("npm is missing: .ci/run installs Debian's nodejs and npm")
    # installed beside the cache and renamed into it: a second pytest process (xdist) finds it whole or not at all
    staging = Path(tempfile.mkdtemp(prefix=f"{name}-", dir=root.parent))
    cmd = [npm, "install", "--no-audit", "--no-fund", "--no-save", "--prefix", str(staging), f"three@{THREE_VERSION}"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
        if done.returncode != 0 or not (staging / "node_modules" / "three" / "build" / "three.module.js").is_file():
            pytest.skip(f"npm install three failed: {done.stderr.strip()[-300:]}")
        if not (pkg / "build" / "three.module.js").is_file():  # else another process got there first
            shutil.rmtree(root / "node_modules", ignore_errors=True)  # what an interrupted install left
            (staging / "node_modules").rename(root / "node_modules")
    except subprocess.TimeoutExpired:
        pytest.skip("npm install three timed out (no registry?)")
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return pkg


@pytest.fixture(scope="session")
def random_run(tmp_path_factory):
    """A trajectory file of three random Push-v0 episodes (each in its own randomised scene)."""
    import boxpush2d  # noqa: F401 - registers the envs
    from boxpush2d.episodes import RecordEpisodes, save_trajectory

    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=25))
    env.action_space.seed(0)
    for seed in range(3):
        env.reset(seed=seed)
        done = False
        while not done:
            *_, term, trunc, _ = env.step(env.action_space.sample())
            done = term or trunc
    return save_trajectory(tmp_path_factory.mktemp("run") / "t.npz", env.episodes)
