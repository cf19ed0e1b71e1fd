"""Studies on a multi-node Ray cluster (a head and worker raylets on this machine, `ray.cluster_utils`):
placement across nodes and equality with the local backend, both storage modes, a worker node lost
mid-study, the driver SIGKILLed and the same command rerun. The cluster tests run short studies with
BOXPUSH2D_RAY_CLUSTER=1, and more seeds and longer runs with BOXPUSH2D_RAY_LONG=1; plain `make test`
skips them (the study-lock test always runs)."""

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

from boxpush2d.ablation import artifacts
from boxpush2d.ablation.runner import run_study
from boxpush2d.ablation.store import Store
from boxpush2d.files import RunDir
from tests.ablation.test_runner import records, status_counts

ray = pytest.importorskip("ray")
from ray.cluster_utils import Cluster  # noqa: E402

pytestmark = pytest.mark.timeout(900)  # a hung Ray call fails the test instead of hanging the suite
LONG = os.environ.get("BOXPUSH2D_RAY_LONG") == "1"
# Three raylets on two cores take minutes to start and to import torch in their workers; `make test` runs
# them only when asked (BOXPUSH2D_RAY_CLUSTER=1, or the long version), so a loaded CI machine is not stalled.
needs_cluster = pytest.mark.skipif(
    not (LONG or os.environ.get("BOXPUSH2D_RAY_CLUSTER") == "1"),
    reason="multi-node Ray tests run with BOXPUSH2D_RAY_CLUSTER=1 (or BOXPUSH2D_RAY_LONG=1)",
)
SEEDS = (0, 1, 2, 3) if LONG else (0, 1, 2)  # x 2 variants: 6 runs (8 long)
TIMESTEPS = {"total_timesteps": 2048, "eval.every": 512, "checkpoint_every": 512} if LONG else {}
WORKER = "boxpush2d_worker"  # the custom resource that places runs on the worker nodes, not the head
WAIT = 600.0  # [s] the bound on every wait: Ray starts slowly on a busy machine
LOOPBACK = {"node_ip_address": "127.0.0.1"}


@pytest.fixture(scope="module")
def cluster():
    """A head (1 CPU, no worker resource) and two workers of 1 and 2 CPUs, all on 127.0.0.1."""
    from ray._private import ray_constants

    saved = os.environ.get("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER")
    os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"  # Ray's own switch for loopback-only nodes: for
    ray_constants.ENABLE_RAY_CLUSTER = False  # the processes it starts, and for this one (read at import)
    c = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False, **LOOPBACK})
    try:
        c.add_node(num_cpus=1, resources={WORKER: 1}, **LOOPBACK)
        c.add_node(num_cpus=2, resources={WORKER: 2}, **LOOPBACK)
        c.wait_for_nodes()
        yield c
    finally:
        if ray.is_initialized():
            ray.shutdown()
        c.shutdown()  # every raylet and the address file it wrote
        ray_constants.ENABLE_RAY_CLUSTER = True
        if saved is None:
            os.environ.pop("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", None)
        else:
            os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = saved


@pytest.fixture
def connected(cluster):
    ray.init(address=cluster.address, include_dashboard=False, log_to_driver=False, _node_ip_address="127.0.0.1")
    try:
        yield cluster
    finally:
        ray.shutdown()


def _study(tiny_study, seeds=SEEDS, **extra):
    path = tiny_study(seeds=seeds, **extra)
    if TIMESTEPS:
        import yaml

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


@needs_cluster
def test_a_study_runs_across_nodes_with_the_local_backends_records(tiny_study, tmp_path, connected):
    study = _study(tiny_study)
    remote = run_study(study, tmp_path / "ray", backend="ray", progress=False, resource=WORKER)
    local = run_study(study, tmp_path / "local", workers=2, progress=False)
    with Store(local / "results.sqlite") as a, Store(remote / "results.sqlite") as b:
        assert b.counts()["done"] == 2 * len(SEEDS)
        assert records(a) == records(b) and [r.id for r in a.runs()] == [r.id for r in b.runs()]
        nodes = {r.node for r in b.runs()}
        assert nodes <= _worker_ids(connected) and len(nodes) == 2  # both workers ran some, the head none
        assert all(r.attempts == 1 and r.lost is None for r in b.runs())
        check_study(remote, b)


@needs_cluster
def test_archive_storage_brings_the_run_folders_back_through_the_object_store(tiny_study, tmp_path, connected):
    study = _study(tiny_study, seeds=(0,))
    out = run_study(study, tmp_path / "ray", backend="ray", progress=False, resource=WORKER, storage="archive")
    with Store(out / "results.sqlite") as store:
        assert store.counts()["done"] == 2
        check_study(out, store)
    # a limit smaller than any packed run: a clear error naming it, the traceback whole in the store
    small = run_study(study, tmp_path / "small", backend="ray", progress=False, resource=WORKER,
                      storage="archive", archive_limit_mb=0.001)  # fmt: skip
    with Store(small / "results.sqlite") as store:
        rows = store.runs()
        assert [r.status for r in rows] == ["failed", "failed"]
        for r in rows:
            assert r.error.startswith("Traceback (most recent call last)") and "execute_remote" in r.error
            assert "over the archive limit of 0.0 MiB (--archive-limit-mb)" in r.error.splitlines()[-1]
            assert not Path(r.run_dir).exists()
        check_study(small, store)


@needs_cluster
def test_a_killed_driver_resumes_on_the_same_cluster(tiny_study, tmp_path, cluster):
    study = _study(tiny_study, seeds=SEEDS if LONG else (0, 1))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "boxpush2d", "ablate", str(study), "--out", str(out), "--backend", "ray",
           "--ray-resource", WORKER, "--no-progress"]  # fmt: skip
    env = {**os.environ, "RAY_ADDRESS": cluster.address}  # the first driver finds the cluster as Ray users do
    proc = subprocess.Popen(cmd, env=env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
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
    env.pop("RAY_ADDRESS")  # the rerun finds it with --address auto (the head wrote its address file)
    again = subprocess.run([*cmd, "--address", "auto"], env=env, capture_output=True, text=True,
                           timeout=WAIT)  # fmt: skip
    assert again.returncode == 0, again.stderr[-3000:]
    with Store(out / "results.sqlite") as store:
        assert store.counts()["done"] == len(store.runs())
        after = {r.id: (r.seconds, r.attempts, r.node) for r in store.runs()}
        assert all(after[k] == v for k, v in before.items())  # finished runs kept, not redone
        assert any(a > 1 for _, a, _ in (after[k] for k in after if k not in before))  # interrupted: redone
        check_study(out, store)


@needs_cluster
def test_a_lost_worker_node_retries_its_runs_and_counts_none_twice(tiny_study, tmp_path, connected):
    cluster = connected
    doomed = cluster.add_node(num_cpus=2, resources={"boxpush2d_loss": 2}, **LOOPBACK)
    cluster.wait_for_nodes()
    study = _study(tiny_study, seeds=(0, 1) if LONG else (0,))  # 4 runs long, else 2: both on the doomed node
    out = tmp_path / "out"
    errors: list[BaseException] = []

    def drive():
        try:
            run_study(study, out, backend="ray", progress=False, resource="boxpush2d_loss")
        except BaseException as err:  # noqa: BLE001 - handed to the test's thread
            errors.append(err)

    driver = threading.Thread(target=drive, daemon=True)
    driver.start()
    deadline = time.monotonic() + WAIT
    staging = out / "runs" / artifacts.STAGING
    while time.monotonic() < deadline and len(list(staging.glob("*/config.yaml"))) < 2:
        time.sleep(0.3)  # both slots of the doomed node are training
    assert len(list(staging.glob("*/config.yaml"))) >= 2, "the runs did not start"
    cluster.remove_node(doomed)  # the node dies under two training runs
    cluster.add_node(num_cpus=1, resources={"boxpush2d_loss": 1}, **LOOPBACK)  # somewhere to retry
    driver.join(timeout=WAIT)
    assert not driver.is_alive() and not errors, errors
    with Store(out / "results.sqlite") as store:
        rows = store.runs()
        assert [r.status for r in rows] == ["done"] * len(rows) and len(rows) in (2, 4)
        lost = [r for r in rows if r.lost]
        assert len(lost) >= 2 and all(r.attempts == 1 + len(r.lost.splitlines()) for r in lost)
        assert all(r.lost.startswith("attempt 1: ") and "Error" in r.lost for r in lost)  # count and reason
        assert doomed.node_id not in {r.node for r in rows}
        # none counted twice: one metrics set per run, curves without repeats
        n = store.db.execute("SELECT COUNT(*), COUNT(DISTINCT run_id || scene || metric) FROM metrics").fetchone()
        assert n[0] == n[1] and {r[0] for r in store.db.execute("SELECT run_id FROM metrics")} == {r.id for r in rows}
        check_study(out, store)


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
