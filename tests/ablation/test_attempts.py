"""Attempts of a run: the store's fencing token and columns, the fence itself, the per-node progress line."""

import sqlite3

from boxpush2d.ablation import artifacts
from boxpush2d.ablation.runner import Progress
from boxpush2d.ablation.store import Store


def test_a_stale_attempt_cannot_commit_into_the_run_folder(tmp_path):
    """The fence itself: an orphan holding an old token throws its work away; the current one commits."""
    run_dir = tmp_path / "runs" / "r1"
    artifacts.set_fence(run_dir, "old")
    orphan = artifacts.staging_dir(run_dir, "old")
    orphan.mkdir(parents=True)
    (orphan / "model.zip").write_text("orphan")
    artifacts.set_fence(run_dir, "new")  # the resumed driver's attempt
    current = artifacts.staging_dir(run_dir, "new")
    current.mkdir(parents=True)
    (current / "model.zip").write_text("current")
    assert artifacts.commit(current, run_dir, "new")
    assert not artifacts.commit(orphan, run_dir, "old") and not orphan.exists()
    assert (run_dir / "model.zip").read_text() == "current" and (run_dir / artifacts.ATTEMPT).read_text() == "new"


def test_the_store_hands_out_a_new_token_per_attempt_and_keeps_lost_reasons_and_errors_whole(tmp_path):
    with Store(tmp_path / "r.sqlite") as store:
        store.add_runs([("r1", "full", 0, {})])
        first = store.mark_running("r1", str(tmp_path / "runs" / "r1"))
        assert store.lose("r1", "NodeDiedError: node 1 died") == 1 and store.token("r1") is None
        second = store.mark_running("r1", str(tmp_path / "runs" / "r1"))
        assert first != second and store.token("r1") == second
        error = "Traceback (most recent call last)\n" + "  frame\n" * 2000 + "ValueError: the end"
        store.fail("r1", 1.0, error, node="n1")
        (row,) = store.runs()
        assert row.error == error and row.node == "n1" and row.attempts == 2  # whole, not its tail
        assert row.lost == "attempt 1: NodeDiedError: node 1 died"


def test_a_store_of_before_gains_the_new_columns_and_reads_without_them(tmp_path):
    path = tmp_path / "old.sqlite"
    db = sqlite3.connect(path)
    db.executescript(
        "CREATE TABLE study (key TEXT PRIMARY KEY, value TEXT);"
        "CREATE TABLE runs (id TEXT PRIMARY KEY, variant TEXT NOT NULL, seed INTEGER NOT NULL, config TEXT NOT NULL,"
        " status TEXT NOT NULL DEFAULT 'pending', attempts INTEGER NOT NULL DEFAULT 0, started REAL, finished REAL,"
        " seconds REAL, error TEXT, run_dir TEXT);"
        "CREATE TABLE metrics (run_id TEXT, scene TEXT, metric TEXT, value REAL);"
        "CREATE TABLE curves (run_id TEXT, timesteps INTEGER, metric TEXT, value REAL);"
        "INSERT INTO runs (id, variant, seed, config) VALUES ('r1', 'full', 0, '{}');"
    )
    db.commit()
    db.close()
    with Store(path, create=False) as reader:
        assert [(r.id, r.node, r.lost) for r in reader.runs()] == [("r1", None, None)]
    with Store(path) as store:
        store.finish("r1", 1.0, {"": {"success_rate": 1.0}}, [], node="n1")
        assert store.runs()[0].node == "n1" and store.integrity() == "ok"


def test_the_progress_bar_counts_runs_per_node_and_tells_queued_from_training():
    bar = Progress(total=4, workers=2, show=False)
    counts = {"pending": 0, "running": 2, "done": 1, "failed": 1}  # the store's: 2 handed to Ray
    bar.update(counts, 2.0, node="0123456789abcdef", status="done")
    bar.update(counts, 3.0, node="fedcba9876543210", status="failed")
    bar.training(counts, {"r3": "fedcba9876543210"}, submitted=2)  # one trains, one is still queued
    assert bar.text(counts).splitlines() == [  # ETA: mean 2.5 s x 2 left / 2 workers, rounded up
        "[############------------] 2/4 runs: 1 done, 1 running, 1 failed, 1 pending; ETA 3 s",
        "  node 01234567: 0 running, 1 done, 0 failed",
        "  node fedcba98: 1 running, 0 done, 1 failed",
    ]
    bar.training(counts, {"r3": "fedcba9876543210", "r4": "fedcba9876543210"}, submitted=2)
    bar.training(counts, {}, submitted=0)
    assert bar.nodes["fedcba9876543210"] == {"running": 0, "done": 0, "failed": 1, "peak": 2}


def test_a_finished_run_is_in_the_database_file_itself_while_the_study_holds_it_open(tmp_path):
    """A copy of results.sqlite without its -wal file (what git commits) holds every finished run."""
    import shutil

    store = Store(tmp_path / "results.sqlite")
    store.add_runs([("r1", "full", 0, {}), ("r2", "full", 1, {})])
    store.mark_running("r1", str(tmp_path / "r1"))
    store.finish("r1", 3.0, {"": {"success_rate": 0.5}}, [(10, "success_rate", 0.5)])
    alone = tmp_path / "copy" / "results.sqlite"
    alone.parent.mkdir()
    shutil.copy(tmp_path / "results.sqlite", alone)  # the study still has it open: no close, no WAL copied
    with Store(alone, create=False) as copy:
        assert [(r.id, r.status) for r in copy.runs()] == [("r1", "done"), ("r2", "pending")]
        assert copy.metrics() == [("full", 0, "", "success_rate", 0.5)]
    store.close()
