"""How the suite runs in parallel (`make test`: pytest-xdist, one worker per core): one torch thread per
worker, tests that share a module fixture kept together, the longest files first, SB3's default log
folders under pytest's tmp. And the fixtures shared by the render and export tests: Debian's chromium
through playwright, three.js from the npm registry (installed once into pytest's cache, as CI installs
chromium), and recorded episodes."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

# One torch/OpenMP thread per test process (set before torch loads, inherited by the CLI subprocesses):
# `make test` runs one pytest worker per core, and threads on top of them only fight over the cores.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import gymnasium as gym  # noqa: E402
import pytest  # noqa: E402

# Test files holding the longest tests, started first: under pytest-xdist (`make test`), a long test
# drawn last keeps one worker busy while the others idle. Whole files move (a file's tests keep their
# order), so no module-scoped fixture is built twice; a renamed file just loses its place.
LONG_FIRST = (
    "tests/training/test_train.py",  # the 60k-step learning run
    "tests/envs/test_learners.py",  # PPO learns to push
    "tests/scenes/test_properties.py",  # hypothesis over every scene family
    "tests/envs/test_fixtures.py",  # 64 worlds against the fixture
    "tests/ablation/test_runner.py",
    "tests/envs/test_vector.py",
)
# Module-scoped fixtures that cost next to nothing, in files of long tests: their tests may spread over
# the workers (every other module-scoped fixture keeps its tests in one worker, built once).
SPREAD = {"scene_file", "fixture"}


def pytest_collection_modifyitems(config, items):
    """Under xdist (`--dist loadgroup`): the tests of a module that share a module-scoped fixture (a
    tiny training, a study, a browser) run in one worker, so that fixture is built once; and the
    files of the longest tests go first. Every worker collects the same order, as xdist requires."""
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        if info is None:
            continue
        shared = [n for n in info.names_closure if n not in SPREAD and n in info.name2fixturedefs]
        if any(info.name2fixturedefs[n][-1].scope in ("module", "class") for n in shared):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))

    def rank(item) -> int:
        path = item.nodeid.split("::")[0]
        return LONG_FIRST.index(path) if path in LONG_FIRST else len(LONG_FIRST)

    items.sort(key=rank)  # stable: every file keeps its tests' order


@pytest.fixture(scope="session", autouse=True)
def _sb3_logs_in_tmp(tmp_path_factory):
    """SB3 gives a model without a logger of its own a fresh /tmp/SB3-<date> folder per learn(): here
    they go under pytest's temporary folder instead."""
    old = os.environ.get("SB3_LOGDIR")
    os.environ["SB3_LOGDIR"] = str(tmp_path_factory.mktemp("sb3-logs"))
    yield
    if old is None:
        os.environ.pop("SB3_LOGDIR", None)
    else:
        os.environ["SB3_LOGDIR"] = old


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
