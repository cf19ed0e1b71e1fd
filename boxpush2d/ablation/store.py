"""The results store: one SQLite file (WAL) per study, written only by the study's main process.

Tables:
    study(key TEXT PRIMARY KEY, value TEXT)                      name, spec (JSON), baseline, ...
    runs(id TEXT PRIMARY KEY, variant TEXT, seed INT, config TEXT (JSON of the RunConfig),
         status TEXT ('pending' | 'running' | 'done' | 'failed'), attempts INT,
         started REAL, finished REAL, seconds REAL (wall time of the last attempt), error TEXT,
         run_dir TEXT, node TEXT (the Ray node id that ran the finished attempt; NULL locally),
         token TEXT (the attempt's fencing token: only the attempt holding it may commit the run's folder),
         lost TEXT (one line per attempt lost to a dead node or worker: attempt number and reason))
    metrics(run_id TEXT, scene TEXT, metric TEXT, value REAL, PRIMARY KEY (run_id, scene, metric))
    curves(run_id TEXT, timesteps INT, metric TEXT, value REAL, PRIMARY KEY (run_id, timesteps, metric))

`scene` in metrics is the evaluation scene's name ('' for the run's own). A NaN metric is stored as NULL.
"""

from __future__ import annotations

import json
import math
import sqlite3
import time
import uuid
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from boxpush2d.errors import BoxPushError

SCHEMA = """
CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS runs (
    id TEXT PRIMARY KEY, variant TEXT NOT NULL, seed INTEGER NOT NULL, config TEXT NOT NULL,
    status TEXT NOT NULL DEFAULT 'pending', attempts INTEGER NOT NULL DEFAULT 0,
    started REAL, finished REAL, seconds REAL, error TEXT, run_dir TEXT, node TEXT, token TEXT, lost TEXT
);
CREATE TABLE IF NOT EXISTS metrics (
    run_id TEXT NOT NULL REFERENCES runs(id), scene TEXT NOT NULL, metric TEXT NOT NULL, value REAL,
    PRIMARY KEY (run_id, scene, metric)
);
CREATE TABLE IF NOT EXISTS curves (
    run_id TEXT NOT NULL REFERENCES runs(id), timesteps INTEGER NOT NULL, metric TEXT NOT NULL, value REAL,
    PRIMARY KEY (run_id, timesteps, metric)
);
"""


@dataclass(frozen=True)
class RunRow:
    id: str
    variant: str
    seed: int
    config: dict[str, Any]
    status: str
    attempts: int
    seconds: float | None
    error: str | None
    run_dir: str | None
    node: str | None = None
    lost: str | None = None


TABLES = ("study", "runs", "metrics", "curves")
ADDED_RUN_COLUMNS = ("node", "token", "lost")  # added after the first stores were written
_SQLITE_HEADER = b"SQLite format 3\x00"


class StoreError(BoxPushError):
    """A results file that is not a boxpush2d results store (damaged, foreign, or missing)."""


class Store:
    """`create=False` (readers such as `report`) opens read-only and never writes a schema into a
    file; `create=True` (the study's main process) creates a missing or empty file. Either way a
    damaged file or another program's database is a StoreError naming it."""

    def __init__(self, path: str | Path, create: bool = True):
        self.path = Path(path)
        tables = self._existing_tables(create)
        if create:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
            self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            if not tables:
                self.db.executescript(SCHEMA)
            for column in set(ADDED_RUN_COLUMNS) - self._run_columns():
                self.db.execute(f"ALTER TABLE runs ADD COLUMN {column} TEXT")
        else:
            self.db = sqlite3.connect(f"{self.path.resolve().as_uri()}?mode=ro", uri=True, timeout=30.0)

    def _run_columns(self) -> set[str]:
        return {r[1] for r in self.db.execute("PRAGMA table_info(runs)")}

    def _existing_tables(self, create: bool) -> set[str]:
        """Our tables in the file (empty for a new or empty file); StoreError for anything else."""
        size = self.path.stat().st_size if self.path.is_file() else None
        if size is None and self.path.exists():
            raise StoreError(f"{self.path}: is not a file")
        if not size:
            if create:
                return set()
            raise StoreError(f"{self.path}: {'missing' if size is None else 'empty'}; not a results store")
        with self.path.open("rb") as f:
            if f.read(16) != _SQLITE_HEADER:
                raise StoreError(f"{self.path}: not an SQLite file (damaged or not a results store)")
        try:
            db = sqlite3.connect(f"{self.path.resolve().as_uri()}?mode=ro", uri=True)
            try:
                names = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
            finally:
                db.close()
        except sqlite3.DatabaseError as err:
            raise StoreError(f"{self.path}: damaged SQLite file ({err})") from None
        if names and set(TABLES) - names or names - set(TABLES):
            raise StoreError(
                f"{self.path}: an SQLite file of another program (tables: {', '.join(sorted(names))}); "
                "not a boxpush2d results store"
            )
        if not names and not create:
            raise StoreError(f"{self.path}: an empty database; not a results store")
        return names

    def close(self) -> None:
        self.db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- study ------------------------------------------------------------------------------
    def set_info(self, key: str, value: Any) -> None:
        self.db.execute("INSERT OR REPLACE INTO study VALUES (?, ?)", (key, json.dumps(value)))

    def info(self, key: str, default: Any = None) -> Any:
        row = self.db.execute("SELECT value FROM study WHERE key = ?", (key,)).fetchone()
        return json.loads(row[0]) if row else default

    # --- runs -------------------------------------------------------------------------------
    def add_runs(self, runs: Iterable[tuple[str, str, int, dict[str, Any]]]) -> None:
        """Register runs (id, variant, seed, config); known ids keep their status and results."""
        with self.db:
            self.db.executemany(
                "INSERT OR IGNORE INTO runs (id, variant, seed, config) VALUES (?, ?, ?, ?)",
                [(i, v, s, json.dumps(c, sort_keys=True)) for i, v, s, c in runs],
            )

    def adopt(self, old_id: str, new_id: str, config: dict[str, Any]) -> None:
        """A row written under an older config schema becomes the run it is today: its id (with its
        metrics and curves) and its config restated in today's schema, in one transaction."""
        with self.db:
            for table in ("metrics", "curves"):
                self.db.execute(f"UPDATE {table} SET run_id = ? WHERE run_id = ?", (new_id, old_id))
            self.db.execute("UPDATE runs SET id = ?, config = ? WHERE id = ?",
                            (new_id, json.dumps(config, sort_keys=True), old_id))  # fmt: skip

    def drop(self, run_id: str) -> None:
        """A row with no results that another row already stands for."""
        with self.db:
            for table in ("metrics", "curves"):
                self.db.execute(f"DELETE FROM {table} WHERE run_id = ?", (run_id,))
            self.db.execute("DELETE FROM runs WHERE id = ?", (run_id,))

    def recover(self) -> int:
        """Runs left 'running' by a study process that died go back to 'pending'; returns how many."""
        cur = self.db.execute("UPDATE runs SET status = 'pending' WHERE status = 'running'")
        return cur.rowcount

    def runs(self, status: str | None = None) -> list[RunRow]:
        extra = [c if c in self._run_columns() else "NULL" for c in ("node", "lost")]  # a store of before
        q = f"SELECT id, variant, seed, config, status, attempts, seconds, error, run_dir, {', '.join(extra)} FROM runs"
        rows = self.db.execute(q + (" WHERE status = ?" if status else "") + " ORDER BY variant, seed",
                               (status,) if status else ()).fetchall()  # fmt: skip
        return [RunRow(r[0], r[1], r[2], json.loads(r[3]), *r[4:]) for r in rows]

    def counts(self) -> dict[str, int]:
        out = {"pending": 0, "running": 0, "done": 0, "failed": 0}
        for status, n in self.db.execute("SELECT status, COUNT(*) FROM runs GROUP BY status"):
            out[status] = n
        return out

    def mark_running(self, run_id: str, run_dir: str) -> str:
        """A new attempt: its number counted, and a fresh fencing token returned (any older attempt's
        token is void from now on)."""
        token = uuid.uuid4().hex
        self.db.execute(
            "UPDATE runs SET status = 'running', attempts = attempts + 1, started = ?, error = NULL, run_dir = ?, "
            "token = ? WHERE id = ?",
            (time.time(), run_dir, token, run_id),
        )
        return token

    def token(self, run_id: str) -> str | None:
        row = self.db.execute("SELECT token FROM runs WHERE id = ?", (run_id,)).fetchone()
        return row[0] if row else None

    def lose(self, run_id: str, reason: str) -> int:
        """The running attempt was lost (its node or worker died): the reason kept, the run pending
        again; returns the attempts made so far."""
        attempts, lost = self.db.execute("SELECT attempts, lost FROM runs WHERE id = ?", (run_id,)).fetchone()
        line = f"attempt {attempts}: {reason}"
        self.db.execute("UPDATE runs SET status = 'pending', token = NULL, lost = ? WHERE id = ?",
                        ("\n".join(filter(None, [lost, line])), run_id))  # fmt: skip
        return attempts

    def finish(self, run_id: str, seconds: float, metrics: dict[str, dict[str, float]],
               curves: list[tuple[int, str, float]], node: str | None = None) -> None:  # fmt: skip
        """Results and the 'done' status in one transaction: a kill leaves all or nothing."""
        with self.db:
            self.db.execute("DELETE FROM metrics WHERE run_id = ?", (run_id,))
            self.db.execute("DELETE FROM curves WHERE run_id = ?", (run_id,))
            self.db.executemany(
                "INSERT INTO metrics VALUES (?, ?, ?, ?)",
                [(run_id, scene, k, _num(v)) for scene, ms in metrics.items() for k, v in ms.items()],
            )
            self.db.executemany("INSERT INTO curves VALUES (?, ?, ?, ?)",
                                [(run_id, t, k, _num(v)) for t, k, v in curves])  # fmt: skip
            self.db.execute(
                "UPDATE runs SET status = 'done', finished = ?, seconds = ?, error = NULL, node = ? WHERE id = ?",
                (time.time(), seconds, node, run_id),
            )
        # Into the database file itself, not only its WAL: a copy of results.sqlite alone (committed,
        # archived, mailed) then holds every finished run. PASSIVE: it waits for no reader.
        self.db.execute("PRAGMA wal_checkpoint(PASSIVE)")

    def fail(self, run_id: str, seconds: float, error: str, node: str | None = None) -> None:
        """The error kept whole (a worker's full traceback)."""
        self.db.execute(
            "UPDATE runs SET status = 'failed', finished = ?, seconds = ?, error = ?, node = ? WHERE id = ?",
            (time.time(), seconds, error, node, run_id),
        )

    # --- results ----------------------------------------------------------------------------
    def metrics(self, scene: str | None = None) -> list[tuple[str, int, str, str, float | None]]:
        """(variant, seed, scene, metric, value) of finished runs."""
        q = (
            "SELECT r.variant, r.seed, m.scene, m.metric, m.value FROM metrics m JOIN runs r ON r.id = m.run_id "
            "WHERE r.status = 'done'"
        )
        args: tuple = ()
        if scene is not None:
            q += " AND m.scene = ?"
            args = (scene,)
        return self.db.execute(q + " ORDER BY r.variant, r.seed", args).fetchall()

    def curves(self) -> list[tuple[str, int, int, str, float | None]]:
        """(variant, seed, timesteps, metric, value) of finished runs."""
        return self.db.execute(
            "SELECT r.variant, r.seed, c.timesteps, c.metric, c.value FROM curves c JOIN runs r ON r.id = c.run_id "
            "WHERE r.status = 'done' ORDER BY r.variant, r.seed, c.timesteps"
        ).fetchall()

    def integrity(self) -> str:
        return self.db.execute("PRAGMA integrity_check").fetchone()[0]


def _num(v: Any) -> float | None:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None
