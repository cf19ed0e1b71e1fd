"""Studies on a multi-node Ray cluster (a head and worker raylets on this machine,
boxpush2d.ablation.cluster): placement across nodes and equality with the local backend, both storage
modes, an orphaned attempt fenced off, a worker node lost mid-study, the driver SIGKILLed and the same
command rerun. Every study is checked by check_study: the store's PRAGMA integrity_check and the
artifacts of every finished run.

`make test` runs the short version: one cluster for the module (a head that drives and runs nothing,
two workers of 1 CPU), one in-process driver for the module's studies (their task workers and torch
start once) and tiny runs (3 in the killed-driver test). BOXPUSH2D_RAY_LONG=1 (or BOXPUSH2D_FULL=1)
runs the long version: workers of 1 and 2 CPUs, more seeds, longer runs."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import threading
import time
import zipfile
from pathlib import Path

import pytest
import yaml

from boxpush2d.ablation import artifacts
from boxpush2d.ablation.cluster import WORKER, connect, local_cluster
from boxpush2d.ablation.runner import run_study
from boxpush2d.ablation.store import Store
from boxpush2d.files import RunDir
from tests.ablation.test_runner import records, status_counts

ray = pytest.importorskip("ray")

LONG = "1" in (os.environ.get("BOXPUSH2D_RAY_LONG"), os.environ.get("BOXPUSH2D_FULL"))
pytestmark = pytest.mark.timeout(1800 if LONG else 900)  # a hung Ray call fails the test, not the suite
WORKERS = (1, 2) if LONG else (1, 1)  # the worker nodes' CPUs (and units of WORKER)
SEEDS = (0, 1, 2, 3) if LONG else (0, 1, 2)  # x 2 variants: 8 runs (6 short)
LOCAL_SEEDS = SEEDS if LONG else (0,)  # those the local backend also runs (short: one process, 2 runs)
# the runs' length over tests/ablation/conftest.py's tiny runs: longer, or one rollout of 256 steps (short)
TIMESTEPS = {"total_timesteps": 2048, "eval.every": 512, "checkpoint_every": 512} if LONG else \
    {"total_timesteps": 256, "eval.every": 256, "checkpoint_every": 256}  # fmt: skip
WAIT = 600.0  # [s] the bound on every wait: Ray starts slowly on a busy machine
CLUSTER_FLAGS = ("--backend", "ray", "--ray-resource", WORKER)  # as the README's cluster section has them
README = Path(__file__).parents[2] / "README.md"


@pytest.fixture(scope="module")
def cluster():
    """The README's cluster on 127.0.0.1: a head of 0 CPUs and the WORKERS, for the whole module."""
    with local_cluster(0, WORKERS) as c:
        yield c


@pytest.fixture(scope="module")
def driver(cluster):
    """This process as the cluster's driver, for the module's in-process studies."""
    connect(cluster)
    try:
        yield cluster
    finally:
        ray.shutdown()


def _study(tiny_study, seeds=SEEDS, **extra):
    path = tiny_study(seeds=seeds, **extra)
    raw = yaml.safe_load(path.read_text())
    raw["overrides"].update(TIMESTEPS)
    path.write_text(yaml.safe_dump(raw))
    return path


def check_study(out: Path, store: Store) -> None:
    """The store is sound and every finished run's folder is whole and the current attempt's."""
    assert store.integrity() == "ok"
    for row in store.runs("done"):
        run = RunDir(row.run_dir)
        assert run.is_run() and run.summary.is_file() and run.final_episodes.is_file(), row.id
        with zipfile.ZipFile(run.model) as z:
            assert z.testzip() is None
        with run.eval_csv.open() as f:
            steps = [int(r["timesteps"]) for r in csv.DictReader(f)]
        assert steps and steps[-1] >= row.config["total_timesteps"], (row.id, steps)
        assert (run.root / artifacts.ATTEMPT).read_text() == store.token(row.id)  # fenced: this attempt's folder
    assert not any((out / "runs" / artifacts.STAGING).glob("*"))  # no attempt left behind


def _worker_ids(cluster) -> set[str]:
    return {n.node_id for n in cluster.worker_nodes}


def test_a_study_runs_across_nodes_with_the_local_backends_records(tiny_study, tmp_path, driver):
    """In archive storage (the run folders come back through the object store); the killed-driver and
    lost-node tests run in shared storage."""
    remote = run_study(_study(tiny_study), tmp_path / "ray", backend="ray", progress=False, resource=WORKER,
                       storage="archive")  # fmt: skip
    local = run_study(_study(tiny_study, LOCAL_SEEDS), tmp_path / "local", workers=min(2, len(LOCAL_SEEDS)),
                      progress=False)  # fmt: skip
    with Store(local / "results.sqlite") as a, Store(remote / "results.sqlite") as b:
        assert b.counts()["done"] == 2 * len(SEEDS) and a.counts()["done"] == 2 * len(LOCAL_SEEDS)
        assert records(a) and records(a) == records(b, set(LOCAL_SEEDS))
        assert [r.id for r in a.runs()] == [r.id for r in b.runs() if r.seed in LOCAL_SEEDS]
        nodes = {r.node for r in b.runs()}
        assert nodes <= _worker_ids(driver) and len(nodes) == 2  # both workers ran some, the head none
        seen = b.info("nodes")  # the progress per node, as the driver saw it
        assert set(seen) == nodes and sum(c["done"] for c in seen.values()) == 2 * len(SEEDS)
        assert all(c["running"] == 0 for c in seen.values()), seen
        assert max(c["peak"] for c in seen.values()) >= 1, seen  # seen training (tiny runs: not every node)
        assert all(r.attempts == 1 and r.lost is None for r in b.runs())
        check_study(remote, b)


def test_an_archive_over_its_limit_fails_its_run_with_a_clear_error(tiny_study, tmp_path, driver):
    """A limit smaller than any packed run: a clear error naming it, the traceback whole in the store."""
    small = _study(tiny_study, seeds=(0,), variants={"full": {}})
    small = run_study(small, tmp_path / "small", backend="ray", progress=False, resource=WORKER,
                      storage="archive", archive_limit_mb=0.001)  # fmt: skip
    with Store(small / "results.sqlite") as store:
        rows = store.runs()
        assert [r.status for r in rows] == ["failed"]
        for r in rows:
            assert r.error.startswith("Traceback (most recent call last)") and "execute_remote" in r.error
            assert "over the archive limit of 0.0 MiB (--archive-limit-mb)" in r.error.splitlines()[-1]
            assert not Path(r.run_dir).exists()
        check_study(small, store)


def test_an_orphaned_attempt_on_a_worker_node_cannot_commit_over_the_current_one(tiny_study, tmp_path, driver):
    """The fence across nodes: an attempt whose token the store has replaced (its driver died and a
    resumed one handed the run out again) trains on a worker and is refused at commit; the current
    attempt, on the other worker, commits, and its folder stays as it was."""
    from boxpush2d.ablation.runner import execute_remote
    from boxpush2d.ablation.study import expand, load_study

    spec, base, _ = load_study(_study(tiny_study, seeds=(0,), variants={"full": {}}))
    run = expand(spec, base)[0]
    run_dir = tmp_path / "runs" / run.id
    args = (run.id, run.config.model_dump(mode="json"), str(run_dir), spec.eval.model_dump(mode="json"))
    task = ray.remote(num_cpus=1, max_retries=0, resources={WORKER: 1})(execute_remote)
    artifacts.set_fence(run_dir, "old")
    orphan = task.remote(*args, "old", "shared", 0)
    artifacts.set_fence(run_dir, "new")  # the resumed driver's attempt, while the orphan trains
    current = ray.get(task.remote(*args, "new", "shared", 0), timeout=WAIT)
    assert current["ok"] and not current["fenced"], current.get("error")
    committed = {p.name: p.stat().st_mtime_ns for p in run_dir.iterdir()}
    stale = ray.get(orphan, timeout=WAIT)
    assert stale["ok"] and stale["fenced"] and stale["node"] in _worker_ids(driver)
    assert (run_dir / artifacts.ATTEMPT).read_text() == "new"
    assert {p.name: p.stat().st_mtime_ns for p in run_dir.iterdir()} == committed  # untouched by the orphan
    assert not artifacts.staging_dir(run_dir, "old").exists()  # its work thrown away


def test_a_task_that_raises_is_a_failure_with_its_traceback_and_a_dead_worker_a_loss(driver):
    """The driver tells the two apart: a run whose task raised on its worker is failed with the remote
    traceback whole (a retry elsewhere would raise again); a dead worker or node loses the attempt."""
    from boxpush2d.ablation.runner import ray_failure

    @ray.remote(num_cpus=1, max_retries=0)
    def boom():
        raise ValueError("no boxpush2d on this worker")

    with pytest.raises(ray.exceptions.RayError) as info:
        ray.get(boom.remote(), timeout=WAIT)
    lost, text = ray_failure(info.value)
    assert not lost and text.startswith("ray::boom()") and "\x1b" not in text  # Ray's header, no colours
    assert 'test_ray_cluster.py", line' in text and "in boom" in text  # the remote frames
    assert text.rstrip().endswith("ValueError: no boxpush2d on this worker")
    lost, text = ray_failure(ray.exceptions.WorkerCrashedError())
    assert lost and text.startswith("WorkerCrashedError: ") and "\n" not in text


def test_a_killed_driver_resumes_on_the_same_cluster(tiny_study, tmp_path, driver):
    """The README's command in a fresh driver process, SIGKILLed mid-study, then the same command again.
    Short, the rerun goes through the CLI in this process, the module's driver of the same cluster, whose
    task workers are warm (a fresh driver's workers would each import torch again: about 15 s); long,
    it is a second fresh process that finds the cluster through RAY_ADDRESS."""
    three = {"full": {}, "rays_4": {"env.kwargs.sensors.agent.n_rays": 4},
             "rays_6": {"env.kwargs.sensors.agent.n_rays": 6}}  # fmt: skip
    study = _study(tiny_study, seeds=SEEDS) if LONG else _study(tiny_study, seeds=(0,), variants=three)
    # 3 runs short: two start on the two workers, the driver dies at the first done, the rest are redone
    out = tmp_path / "out"
    args = ["ablate", str(study), "--out", str(out), *CLUSTER_FLAGS, "--no-progress"]
    env = {k: v for k, v in os.environ.items() if k != "RAY_ADDRESS"}
    # the first driver finds the cluster with --address auto (the head wrote its address file)
    proc = subprocess.Popen([sys.executable, "-m", "boxpush2d", *args, "--address", "auto"], env=env,
                            start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)  # fmt: skip
    deadline = time.monotonic() + WAIT
    try:
        while time.monotonic() < deadline and status_counts(out / "results.sqlite").get("done", 0) < 1:
            assert proc.poll() is None, proc.stderr.read().decode()[-3000:]
            time.sleep(0.5)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the driver, mid-study
        proc.wait(timeout=30)
        proc.stderr.close()
    with Store(out / "results.sqlite") as store:
        before = {r.id: (r.seconds, r.attempts, r.node) for r in store.runs("done")}
        assert 1 <= len(before) < len(store.runs()), "the driver was not killed mid-study"
    if LONG:
        again = subprocess.run([sys.executable, "-m", "boxpush2d", *args],
                               env={**env, "RAY_ADDRESS": driver.address}, capture_output=True, text=True,
                               timeout=WAIT)  # fmt: skip
        assert again.returncode == 0, again.stderr[-3000:]
    else:
        from typer.testing import CliRunner

        from boxpush2d.cli import app

        again = CliRunner().invoke(app, [*args, "--address", "auto"])
        assert again.exit_code == 0, again.output[-3000:]
    with Store(out / "results.sqlite") as store:
        assert store.counts()["done"] == len(store.runs())
        after = {r.id: (r.seconds, r.attempts, r.node) for r in store.runs()}
        assert all(after[k] == v for k, v in before.items())  # finished runs kept, not redone
        assert any(a > 1 for _, a, _ in (after[k] for k in after if k not in before))  # interrupted: redone
        check_study(out, store)


def test_the_driver_finds_its_cluster_as_rays_users_expect(monkeypatch):
    """--address wins, then RAY_ADDRESS; with neither, a local Ray of the workers' CPUs (never a
    cluster that happens to run on this machine)."""
    from boxpush2d.ablation.runner import ray_init

    calls = []
    monkeypatch.setattr(ray, "init", lambda **kw: calls.append(kw))
    monkeypatch.setenv("RAY_ADDRESS", "10.0.0.1:6379")
    ray_init("auto", 2)
    ray_init(None, 2)
    monkeypatch.delenv("RAY_ADDRESS")
    ray_init(None, 3)
    assert [c["address"] for c in calls] == ["auto", "10.0.0.1:6379", "local"] and calls[2]["num_cpus"] == 3


def test_a_lost_worker_node_retries_its_runs_and_counts_none_twice(tiny_study, tmp_path, driver):
    """Last in the module: it kills the worker with the most slots while each of its slots trains a run,
    and the other worker finishes the study."""
    cluster = driver
    slots = {n["NodeID"]: int(n["Resources"].get(WORKER, 0)) for n in ray.nodes() if n["Alive"]}
    doomed = max(cluster.worker_nodes, key=lambda n: slots[n.node_id])
    study = _study(tiny_study, seeds=(0,) if not LONG else (0, 1))  # 2 runs: one per worker (4 long: 3 slots)
    busy = sum(slots.values())  # runs training at once when every slot is
    out = tmp_path / "out"
    errors: list[BaseException] = []

    def drive():
        try:
            run_study(study, out, backend="ray", progress=False, resource=WORKER)
        except BaseException as err:  # noqa: BLE001 - handed to the test's thread
            errors.append(err)

    def training() -> bool:  # every slot has a run that has started and not yet finished training
        staging = out / "runs" / artifacts.STAGING
        return len(list(staging.glob("*/config.yaml"))) >= busy and not any(staging.glob("*/model.zip"))

    driver_thread = threading.Thread(target=drive, daemon=True)
    driver_thread.start()
    deadline = time.monotonic() + WAIT
    while time.monotonic() < deadline and not training() and driver_thread.is_alive():
        time.sleep(0.1)
    assert training(), ("the runs were not all training at once", errors)
    cluster.remove_node(doomed, allow_graceful=False)  # the node dies under its training runs
    driver_thread.join(timeout=WAIT)
    assert not driver_thread.is_alive() and not errors, errors
    with Store(out / "results.sqlite") as store:
        rows = store.runs()
        assert [r.status for r in rows] == ["done"] * len(rows) and len(rows) == 2 * (2 if LONG else 1)
        lost = [r for r in rows if r.lost]
        assert len(lost) == slots[doomed.node_id] and all(r.attempts == 1 + len(r.lost.splitlines()) for r in lost)
        assert all(r.lost.startswith("attempt 1: ") and "Error" in r.lost for r in lost)  # count and reason
        assert doomed.node_id not in {r.node for r in rows}
        # none counted twice: every run has metrics, and a lost run's curves are as long as a clean run's,
        # without a point recorded twice
        assert {r[0] for r in store.db.execute("SELECT run_id FROM metrics")} == {r.id for r in rows}
        points = dict(store.db.execute("SELECT run_id, COUNT(*) FROM curves GROUP BY run_id").fetchall())
        assert set(points) == {r.id for r in rows} and len(set(points.values())) == 1, points
        twice = "SELECT run_id, timesteps, metric FROM curves GROUP BY run_id, timesteps, metric HAVING COUNT(*) > 1"
        assert store.db.execute(twice).fetchall() == []
        check_study(out, store)


def test_the_readmes_cluster_commands_are_the_tests(tmp_path):
    """The README's cluster block: a head of 0 CPUs (as local_cluster starts it), workers declaring
    WORKER, and the ablate line with the flags the killed-driver test runs (plus its rerun's
    --address auto), each an option of the CLI."""
    from typer.testing import CliRunner

    from boxpush2d.cli import app

    text = README.read_text()
    block = text[text.index("**On a Ray cluster**") :].split("```bash", 1)[1].split("```", 1)[0]
    lines = [line.split("#")[0].strip() for line in block.replace("\\\n", " ").splitlines() if line.strip()]
    head, worker, ablate = (next(x for x in lines if x.startswith(p)) for p in
                            ("ray start --head", "ray start --address", "boxpush2d ablate"))  # fmt: skip
    assert "--num-cpus 0" in head and f'"{WORKER}":' in worker
    words = ablate.split()
    for flag, value in zip(CLUSTER_FLAGS[::2], CLUSTER_FLAGS[1::2], strict=True):
        assert words[words.index(flag) + 1] == value, flag
    assert words[words.index("--address") + 1] == "auto"
    usage = " ".join(CliRunner().invoke(app, ["ablate", "--help"], terminal_width=200).output.split())
    assert all(w in usage for w in words if w.startswith("--"))


def test_the_study_lock_holds_for_the_ray_backend(tiny_study, tmp_path):
    from typer.testing import CliRunner

    from boxpush2d.cli import app
    from boxpush2d.files import DirectoryLock

    out = tmp_path / "out"
    with DirectoryLock(out):
        result = CliRunner().invoke(app, ["ablate", str(tiny_study()), "--out", str(out), "--backend", "ray",
                                          "--address", "127.0.0.1:1", "--no-progress"])  # fmt: skip
    assert result.exit_code == 2 and "in use by" in " ".join(result.output.split())
    assert not (out / "results.sqlite").exists()
