"""Running studies: results in the store, resume after SIGKILL, failing runs isolated, Ray backend."""

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from boxpush2d.ablation.runner import run_study
from boxpush2d.ablation.store import Store
from boxpush2d.ablation.study import expand, load_study


def records(store: Store, seeds=None):
    """The success rates and returns of a study's runs (of `seeds` only, if given), sorted."""
    return sorted((v, s, sc, m, val) for v, s, sc, m, val in store.metrics()
                  if m in ("success_rate", "return") and (seeds is None or s in seeds))  # fmt: skip


@pytest.fixture(scope="module")
def local_study(tmp_path_factory):
    """(study file, its output) of the tiny study (2 variants x seeds 0, 1) run by the local backend, 2 workers."""
    from tests.ablation.conftest import write_tiny_study

    tmp = tmp_path_factory.mktemp("local")
    study = write_tiny_study(tmp / "study.yaml")
    return study, run_study(study, tmp / "out", workers=2, progress=False)


def test_a_study_runs_and_rerunning_skips_what_is_done(local_study):
    study, out = local_study
    with Store(out / "results.sqlite") as store:
        assert store.counts()["done"] == 4
        first = {r.id: r.seconds for r in store.runs()}
        assert {m for *_, m, _ in store.metrics()} >= {"success_rate", "path_optimality", "collisions_per_minute"}
        assert {m for *_, m, _ in store.curves()} >= {"success_rate"}
    run_study(study, out, workers=2, progress=False)
    with Store(out / "results.sqlite") as store:
        assert {r.id: r.seconds for r in store.runs()} == first and all(r.attempts == 1 for r in store.runs())


def test_a_failing_run_is_recorded_and_the_study_goes_on(tiny_study, tmp_path):
    """Bad values fail at expansion now; a run can still fail at run time (here: its folder is a file)."""
    study = tiny_study(variants={"full": {}, "broken": {"hyperparameters.gamma": 0.97}}, seeds=(0,))
    broken = next(r for r in expand(*load_study(study)[:2]) if r.variant == "broken")
    (tmp_path / "out" / "runs").mkdir(parents=True)
    (tmp_path / "out" / "runs" / broken.id).write_text("a file where the run's folder goes")
    out = run_study(study, tmp_path / "out", workers=2, progress=False)
    with Store(out / "results.sqlite") as store:
        rows = {r.variant: r for r in store.runs()}
        assert rows["full"].status == "done"
        assert rows["broken"].status == "failed" and "is a file, not a folder" in rows["broken"].error


def status_counts(db_path):
    """Runs per status in a study's store, read-only; {} while it cannot be read (being created)."""
    try:
        con = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True, timeout=5)
        try:
            return dict(con.execute("SELECT status, COUNT(*) FROM runs GROUP BY status").fetchall())
        finally:
            con.close()
    except sqlite3.Error:
        return {}


def start_ablate(study, out) -> subprocess.Popen:
    """`boxpush2d ablate STUDY --out OUT --workers 1` in a session of its own (killable as a group)."""
    cmd = [
        sys.executable,
        "-m",
        "boxpush2d",
        "ablate",
        str(study),
        "--out",
        str(out),
        "--workers",
        "1",
        "--no-progress",
    ]
    return subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def test_resume_after_sigkill_loses_and_reruns_nothing_finished(tiny_study, tmp_path):
    study = tiny_study(seeds=(0, 1))  # 4 runs, one after another: killed in the third
    out = tmp_path / "out"
    proc = start_ablate(study, out)
    deadline = time.time() + 180
    try:
        while time.time() < deadline and status_counts(out / "results.sqlite").get("done", 0) < 2:
            time.sleep(0.3)
        assert status_counts(out / "results.sqlite").get("done", 0) >= 2, "the study did not get going"
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the study process and its workers, mid-run
        proc.wait(timeout=30)
    with Store(out / "results.sqlite") as store:
        assert store.integrity() == "ok"
        before = {r.id: (r.seconds, r.attempts) for r in store.runs("done")}
        assert 2 <= len(before) < 4
    run_study(study, out, workers=2, progress=False)
    with Store(out / "results.sqlite") as store:
        assert store.counts()["done"] == 4 and store.integrity() == "ok"
        after = {r.id: (r.seconds, r.attempts) for r in store.runs()}
        assert all(after[k] == v for k, v in before.items())  # finished runs kept, not rerun


def test_sigterm_to_the_study_process_stops_its_workers_and_a_rerun_finishes(tiny_study, tmp_path):
    import psutil

    study = tiny_study(seeds=(0,))
    out = tmp_path / "out"
    proc = start_ablate(study, out)
    try:
        deadline, workers = time.time() + 180, []
        while time.time() < deadline and not (workers and status_counts(out / "results.sqlite").get("running")):
            time.sleep(0.3)
            workers = psutil.Process(proc.pid).children(recursive=True)
        assert workers, "the study did not start a worker"
        proc.send_signal(signal.SIGTERM)  # to the study process only, as a scheduler or `kill` sends it
        assert proc.wait(timeout=60) != 0
        _, alive = psutil.wait_procs(workers, timeout=30)
        assert not alive, f"workers left running: {[p.pid for p in alive]}"
    finally:
        with contextlib.suppress(ProcessLookupError):  # whatever is left, so the test never leaks a process
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    run_study(study, out, workers=1, progress=False)
    with Store(out / "results.sqlite") as store:
        assert store.counts()["done"] == 2 and store.integrity() == "ok"


def test_the_ray_backend_gives_the_same_records(tiny_study, tmp_path, local_study):
    ray = pytest.importorskip("ray")
    study = tiny_study(seeds=(0,))
    local = local_study[1]  # its seed-0 runs are this study's runs
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)  # never a cluster running here
    try:
        remote = run_study(study, tmp_path / "ray", backend="ray", progress=False)
    finally:
        ray.shutdown()
    with Store(local / "results.sqlite") as a, Store(remote / "results.sqlite") as b:
        assert b.counts()["done"] == 2
        assert records(b) and records(a, seeds={0}) == records(b)
        assert [r.id for r in a.runs() if r.seed == 0] == [r.id for r in b.runs()]


@pytest.mark.parametrize(
    "reached, want",
    [
        ({}, {}),
        (
            {"a": {"lesson": 6, "of": 7}, "b": {"lesson": 6, "of": 7}},
            {"lesson_reached": 7.0, "last_lesson_reached": 1.0},
        ),
        (
            {"a": {"lesson": 6, "of": 7}, "b": {"lesson": 2, "of": 7}},
            {"lesson_reached": 3.0, "last_lesson_reached": 0.0},
        ),
    ],
)
def test_a_runs_lessons_become_the_lesson_reached_and_whether_it_is_the_last(reached, want):
    from boxpush2d.ablation.runner import lesson_metrics

    assert lesson_metrics(reached) == want
