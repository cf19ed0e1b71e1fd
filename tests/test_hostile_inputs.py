"""Fuzzing every loader and CLI entry point with malformed input: each example ends in a documented
result or a BoxPushError (exit 2 at the CLI), never another exception, a hang or a traceback.

Examples per property: BOXPUSH2D_FUZZ_EXAMPLES (default 40, about 300 in all); set it to 1000 for a
long run. Documents are mutations of valid ones (replace, delete or add a value anywhere), so that the
examples reach past the first check.
"""

import copy
import json
import math
import os
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.config import parse_model, parse_yaml
from boxpush2d.errors import BoxPushError
from boxpush2d.scenes.io import parse_scene
from boxpush2d.training.config import RunConfig

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = int(os.environ.get("BOXPUSH2D_FUZZ_EXAMPLES", "40"))
TIME_BOUND = 30.0  # [s] per example: far above any honest input here, far below a hang
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,  # the time bound is asserted below: a loaded CI machine must not make it flaky
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.function_scoped_fixture],
)
runner = CliRunner()

SCENE = {
    "name": "fuzz",
    "arena": {"width": 20.0, "height": 12.0, "wall_thickness": 1.0},
    "floor": {"friction": 0.5, "zones": [{"name": "ice", "polygon": [[1, 1], [5, 1], [5, 5]], "friction": 0.1}]},
    "agents": [{"name": "agent", "position": [2.0, 2.0], "angle": 0.0, "radius": 0.5, "max_speed": 3.0}],
    "boxes": [{"name": "crate", "position": [8.0, 6.0], "size": [1.0, 1.0], "mass": 10.0}],
    "obstacles": [
        {"name": "pillar", "position": [14.0, 9.0], "size": [1.0, 2.0], "angle": 0.3},
        {"name": "tri", "polygon": [[15, 2], [18, 2], [16, 4]]},
    ],
    "goal": {"kind": "box_pose", "box": "crate", "position": [12.0, 6.0], "angle": 0.5},
    "meta": {"family": "hand", "n": [1, 2, 3]},
}
RUN = yaml.safe_load((ROOT / "configs" / "push_easy.yaml").read_text())
STUDY = {
    "name": "fuzz",
    "base": str(ROOT / "configs" / "push_easy.yaml"),
    "seeds": [0, 1],
    "baseline": "full",
    "variants": {"full": {}, "rays": {"env.kwargs.sensors.agent.n_rays": 4}},
    "overrides": {"total_timesteps": 256},
    "eval": {"episodes": 2, "scenes": ["sparse"]},
    "metrics": ["success_rate", "energy"],
}

LEAVES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, -1, 1e-12, 1e308, -1e308, 1e20, 2**63, "", "..", "../x", "a/b", "nope[/b]", "[red]x"]),
    st.text(max_size=12),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=3),
    st.lists(st.booleans(), min_size=2, max_size=2),
    st.dictionaries(st.text(max_size=6), st.integers(), max_size=2),
)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*prefix, i))


def _get(node, path):
    for p in path:
        node = node[p]
    return node


@st.composite
def mutated(draw, base):
    """`base` with one to three values replaced, deleted, or added beside existing ones."""
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_paths(doc))
        path = draw(st.sampled_from(paths))
        op = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
        if not path:
            if op == "replace":
                return draw(LEAVES)
            continue
        parent, key = _get(doc, path[:-1]), path[-1]
        if op == "replace":
            parent[key] = draw(LEAVES)
        elif op == "delete":
            del parent[key]
        elif isinstance(parent, dict):
            parent[draw(st.sampled_from([*map(str, parent), "extra", "name", "size", "angle"]))] = draw(LEAVES)
        else:
            parent.append(draw(LEAVES))
    return doc


def _bounded(fn, *args):
    """Run fn: return its value or the BoxPushError it raised; anything else fails the test."""
    started = time.monotonic()
    try:
        out = fn(*args)
    except BoxPushError as err:
        out = err
    assert time.monotonic() - started < TIME_BOUND, f"{fn.__name__} took {time.monotonic() - started:.1f} s"
    return out


def _dump(doc) -> str:
    try:
        return yaml.safe_dump(doc, allow_unicode=True)
    except (yaml.YAMLError, ValueError, OverflowError):
        return json.dumps(doc, default=str)


@FUZZ
@given(mutated(SCENE))
def test_malformed_scenes_give_a_scene_or_a_config_error(doc):
    out = _bounded(parse_scene, doc, "fuzz.yaml")
    text_out = _bounded(lambda t: parse_scene(parse_yaml(t, "fuzz.yaml"), "fuzz.yaml"), _dump(doc))
    if not isinstance(out, BoxPushError):
        assert out.arena.width <= 1000 and all(math.isfinite(a.angle) for a in out.agents)
        assert not isinstance(text_out, BoxPushError) or "YAML" in str(text_out), text_out


@FUZZ
@given(
    st.one_of(
        st.text(max_size=300),
        st.binary(max_size=300).map(lambda b: b.decode("latin-1")),
        st.integers(2, 40).map(lambda n: "a: " + "[" * n * 3 + "]" * n * 3),
        st.integers(3, 9).map(
            lambda n: (
                "a: &a [x,x,x,x,x,x,x,x,x]\n"
                + "".join(
                    f"{c}: &{c} [{', '.join([f'*{p}'] * 9)}]\n"
                    for p, c in zip("abcdefghij"[: n - 1], "bcdefghij", strict=False)
                )
            )
        ),  # fmt: skip
        st.sampled_from(["? [1, 2]: 3", "a: &x [*x]", "!!python/object/apply:os.system ['true']", "a: 1\na: 2"]),
    )
)
def test_any_text_parses_or_gives_one_config_error(text):
    out = _bounded(parse_yaml, text, "fuzz.yaml")
    if not isinstance(out, BoxPushError):
        json.dumps(out, default=str)  # plain data, cheap to walk


@FUZZ
@given(mutated(RUN))
def test_malformed_run_configs_give_a_config_or_a_config_error(doc):
    out = _bounded(parse_model, RunConfig, doc, "fuzz.yaml")
    if not isinstance(out, BoxPushError):
        assert out.env.id.startswith("boxpush2d/")
        gamma = out.hyperparameters.get("gamma", 0.99)
        assert isinstance(gamma, int | float) and 0 <= gamma <= 1


@settings(FUZZ, max_examples=max(5, EXAMPLES // 4))
@given(mutated(STUDY))
def test_malformed_study_files_fail_at_dry_run_or_list_their_runs(tmp_path_factory, doc):
    path = tmp_path_factory.mktemp("study") / "study.yaml"
    path.write_text(_dump(doc))
    started = time.monotonic()
    result = runner.invoke(app, ["ablate", str(path), "--dry-run"])
    assert time.monotonic() - started < TIME_BOUND
    assert result.exit_code in (0, 2), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)


# --- trajectory files -------------------------------------------------------------------------
@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    import gymnasium as gym

    from boxpush2d.episodes import RecordEpisodes, save_trajectory

    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=6), rays=True)
    env.action_space.seed(0)
    env.reset(seed=0)
    done = False
    while not done:
        _, _, te, tr, _ = env.step(env.action_space.sample())
        done = te or tr
    path = tmp_path_factory.mktemp("traj") / "good.npz"
    save_trajectory(path, env.episodes, meta={"fuzz": True})
    with np.load(path) as data:
        arrays = dict(data.items())
    header = json.loads(arrays.pop("header").tobytes().decode())
    return header, arrays


ARRAY_CHANGES = st.sampled_from(["nan", "inf", "huge", "string", "0-d", "transpose", "drop", "int8", "negative"])


@settings(FUZZ, max_examples=EXAMPLES * 2)
@given(data=st.data())
def test_malformed_trajectory_files_give_episodes_or_a_trajectory_error(recording, tmp_path_factory, data):
    from boxpush2d.episodes import load_trajectory
    from boxpush2d.render.video import episode_frames

    header, arrays = copy.deepcopy(recording[0]), {k: v.copy() for k, v in recording[1].items()}
    if data.draw(st.booleans()):
        header = data.draw(mutated(header))
    else:
        name = data.draw(st.sampled_from(sorted(arrays)))
        change = data.draw(ARRAY_CHANGES)
        a = arrays[name]
        if change == "drop":
            del arrays[name]
        elif change == "string":
            arrays[name] = np.array(["x"] * max(1, a.size))
        elif change == "0-d":
            arrays[name] = np.array(1.0)
        elif change == "transpose":
            arrays[name] = a.T.copy()
        elif change == "int8":
            arrays[name] = a.astype(np.int8)
        else:
            value = {"nan": np.nan, "inf": np.inf, "huge": 1e300, "negative": -5.0}[change]
            a = a.astype(float)
            if a.size:
                a.flat[data.draw(st.integers(0, a.size - 1))] = value
            arrays[name] = a
    path = tmp_path_factory.mktemp("traj") / "bad.npz"
    header_bytes = json.dumps(header, default=str).encode() if not isinstance(header, float) else b"1.5"
    np.savez(path, header=np.frombuffer(header_bytes, dtype=np.uint8), **arrays)
    out = _bounded(load_trajectory, path)
    if not isinstance(out, BoxPushError):
        for ep in out[0]:  # what loads must also draw
            next(iter(episode_frames(ep, (48, 48))))


def test_damaged_trajectory_archives_are_trajectory_errors(recording, tmp_path):
    from boxpush2d.episodes import TrajectoryError, load_trajectory

    good = tmp_path / "good.npz"
    np.savez(good, header=np.frombuffer(json.dumps(recording[0]).encode(), dtype=np.uint8), **recording[1])
    for name, content in {"empty": b"", "random": os.urandom(2048), "half": good.read_bytes()[:1500]}.items():
        bad = tmp_path / f"{name}.npz"
        bad.write_bytes(content)
        with pytest.raises(TrajectoryError):
            load_trajectory(bad)
    pickled = tmp_path / "pickled.npz"  # an object array needs pickle, which the loader never allows
    with zipfile.ZipFile(pickled, "w") as z, z.open("header.npy", "w") as f:
        np.lib.format.write_array(f, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(TrajectoryError):
        load_trajectory(pickled)


# --- the CLI in-process and as real processes -----------------------------------------------------
@settings(FUZZ, max_examples=max(5, EXAMPLES // 2))
@given(doc=mutated(SCENE), command=st.sampled_from(["validate", "show"]))
def test_the_scene_commands_exit_0_or_2_on_malformed_files(tmp_path_factory, doc, command):
    path = tmp_path_factory.mktemp("scene") / "scene[red]x.yaml"
    path.write_text(_dump(doc))
    args = ["scenes", "validate", str(path), "--no-tasks"] if command == "validate" else ["scenes", "show", str(path)]
    started = time.monotonic()
    result = runner.invoke(app, args)
    assert time.monotonic() - started < TIME_BOUND
    assert result.exit_code in (0, 2), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    if result.exit_code == 2:
        assert "scene[red]x.yaml" in result.output, result.output  # markup never eats a name


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["scenes", "show", "nope[/b].yaml"], "nope[/b].yaml: file not found"),
        (["scenes", "show", "nope[red]X.yaml"], "nope[red]X.yaml: file not found"),
        (["scenes", "show", "sparse", "--png", "{tmp}"], "is a directory"),
        (["scenes", "show", "sparse", "--png", "{tmp}/x.png", "--size", "0"], "must be 16 to 4096"),
        (["scenes", "show", "sparse", "--png", "{tmp}/x.png", "--size", "100000"], "must be 16 to 4096"),
        (["scenes", "show", "sparse", "-p", "arena=[1e308, 20]"], "less than or equal to 1000"),
        (["eval", "{policy}", "--episodes", "0"], "Invalid value for '--episodes'"),
        (["eval", "{policy}", "--episodes", "-2"], "Invalid value for '--episodes'"),
        (["eval", "{policy}", "--env", "CartPole-v1"], "unknown boxpush2d env id"),
        (["eval", "{policy}", "--env", "os:Anything"], "unknown boxpush2d env id"),
        (["report", "{tmp}"], "not a study directory"),
    ],
)
def test_cli_mistakes_are_exit_2_with_the_user_text_intact(tmp_path, args, message):
    policy = ROOT / "experiments" / "animation" / "policies" / "default_push"
    args = [a.format(tmp=tmp_path, policy=policy) for a in args]
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.output.split()), result.output
    assert not list(tmp_path.glob(".*tmp*")), "a temporary file was left behind"


def test_video_flags_are_checked(tmp_path, recording):
    traj = tmp_path / "t.npz"
    np.savez(traj, header=np.frombuffer(json.dumps(recording[0]).encode(), dtype=np.uint8), **recording[1])
    for flags, message in (
        (["--fps", "nan"], "--fps nan: expected a positive number of frames per second"),
        (["--fps", "-1"], "--fps -1.0: expected a positive number of frames per second"),
        (["--fps", "1e9"], "--fps must be a number in (0, 240.0]"),
        (["--speed", "0"], "--speed 0.0: expected a positive number"),
        (["--size", "40000x40000"], "must be 16 to 4096"),
        (["--size", "0x0"], "must be 16 to 4096"),
    ):
        result = runner.invoke(app, ["video", str(traj), "--out", str(tmp_path / "v.gif"), "--no-progress", *flags])
        assert result.exit_code == 2 and message in result.output, (flags, result.output)
    out = tmp_path / "new" / "folder" / "v.gif"  # a missing output folder is made
    result = runner.invoke(app, ["video", str(traj), "--out", str(out), "--size", "32x32", "--no-progress"])
    assert result.exit_code == 0 and out.is_file(), result.output
    assert oct(out.stat().st_mode & 0o777) == oct(0o666 & ~_umask())


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_results_stores_that_are_not_ours_are_refused_and_left_alone(tmp_path):
    import sqlite3

    for name, make in {
        "random": lambda p: p.write_bytes(os.urandom(4096)),
        "empty": lambda p: p.write_bytes(b""),
        "foreign": lambda p: sqlite3.connect(p).executescript("CREATE TABLE songs (title TEXT);").close(),
    }.items():
        study = tmp_path / name
        study.mkdir()
        db = study / "results.sqlite"
        make(db)
        before = db.read_bytes()
        result = runner.invoke(app, ["report", str(study)])
        assert result.exit_code == 2 and "results.sqlite" in result.output, result.output
        assert db.read_bytes() == before, f"report wrote into the {name} file"


@pytest.mark.parametrize(
    ("content", "args"),
    [
        (
            "a: &a [x,x,x,x,x,x,x,x,x]\n"
            + "".join(f"{c}: &{c} [{', '.join([f'*{p}'] * 9)}]\n" for p, c in zip("abcdefgh", "bcdefghi", strict=True)),
            ["scenes", "validate"],
        ),
        ("meta: " + "[" * 20000 + "]" * 20000 + "\n", ["scenes", "show"]),
        ("name: x\narena: {width: 1e308, height: 1}\nagents: [{position: [0.5, 0.5]}]\n", ["scenes", "validate"]),
    ],
    ids=["alias-bomb", "deep-nesting", "huge-arena"],
)
def test_real_processes_exit_2_without_a_traceback(tmp_path, content, args):
    path = tmp_path / "hostile.yaml"
    path.write_text(content)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-m", "boxpush2d", *args, str(path)], capture_output=True, text=True,
                          timeout=120, env=env)  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and "hostile.yaml" in proc.stderr


@pytest.mark.parametrize(
    ("scene", "message"),
    [
        ({}, "no task can run it"),  # no goal: every task refuses it, and says why
        ({"boxes": [{"position": [5, 5], "size": [1e-9, 1e-9]}]}, "greater than or equal to 0.01"),
        ({"arena": {"width": 20, "height": 20, "wall_thickness": 1e-9}}, "wall_thickness"),
        ({"agents": [{"position": [2, 2], "max_speed": 1e300}]}, "max_speed"),
        ({"agents": [{"position": [2, 2], "angle": 1e20}]}, "angle"),
        ({"boxes": [{"position": [5, 5], "size": [True, True], "mass": True}]}, "must be a number, not true/false"),
        (
            {
                "obstacles": [
                    {"name": "star", "polygon": [[10, 14], [7.6, 6.8], [13.8, 11.2], [6.2, 11.2], [12.4, 6.8]]}
                ]
            },
            "must be convex",
        ),
    ],
    ids=["no-goal", "tiny-box", "tiny-wall", "absurd-speed", "huge-angle", "bools", "pentagram"],
)
def test_validate_reports_what_no_env_could_run(tmp_path, scene, message):
    raw = {"name": "s", "arena": {"width": 20, "height": 20}, "agents": [{"position": [2, 2]}], **scene}
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(raw))
    result = runner.invoke(app, ["scenes", "validate", str(path)])
    assert result.exit_code == 2 and message in " ".join(result.output.split()), result.output


def test_validate_names_the_tasks_a_scene_suits():
    result = runner.invoke(
        app, ["scenes", "validate", str(ROOT / "boxpush2d" / "scenes" / "catalog" / "explore_0.yaml")]
    )
    assert result.exit_code == 0 and "suits boxpush2d/Explore-v0" in " ".join(result.output.split()), result.output
    assert "boxpush2d/Push-v0" not in result.output  # no box to push


def test_user_text_in_tables_is_printed_literally(tmp_path):
    import shutil

    run = tmp_path / "pol[red]x"
    shutil.copytree(ROOT / "experiments" / "animation" / "policies" / "default_push", run)
    result = runner.invoke(app, ["eval", str(run), "--episodes", "1"])
    assert result.exit_code == 0 and "pol[red]x" in result.output, result.output
