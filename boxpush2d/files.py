"""Atomic writes and the run-directory layout, used by every module that writes an artefact.

`atomic_path(path)` hands out a temporary name in the destination's folder; whatever is written
there replaces `path` in one rename after an fsync, so a reader (or a kill) never sees half a file.
The final file gets ordinary permissions (0666 minus the umask), not mkstemp's 0600.
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from boxpush2d.errors import BoxPushError


def _read_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _read_umask()  # read once: os.umask sets as it reads, which is unsafe beside threads


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside `path`; on success it is fsynced and renamed onto `path`.

    The temporary name ends with the destination's suffix (`.tmp.zip`, `.tmp.npz`), so writers
    that choose their format by the name (imageio, numpy, SB3) behave as for the real one.
    On an error the temporary file goes and `path` is untouched.
    """
    path = Path(path)
    if path.is_dir():
        raise BoxPushError(f"{path}: is a directory; give a file name to write")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    except OSError as err:
        raise BoxPushError(f"{path}: cannot write there ({err.strerror or err})") from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_UMASK)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_bytes_atomic(path: str | os.PathLike, data: bytes) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


@dataclass(frozen=True)
class RunDir:
    """The layout of one training run's directory; the only place that spells these names."""

    root: Path

    CONFIG: ClassVar[str] = "config.yaml"
    MODEL: ClassVar[str] = "model.zip"
    CHECKPOINTS: ClassVar[str] = "checkpoints"
    SUMMARY: ClassVar[str] = "summary.json"
    EVAL_CSV: ClassVar[str] = "eval.csv"
    FINAL_EPISODES: ClassVar[str] = "final_episodes.csv"
    TRAJECTORIES: ClassVar[str] = "trajectories.npz"
    PROGRESS_CSV: ClassVar[str] = "progress.csv"
    CURRICULUM_CSV: ClassVar[str] = "curriculum.csv"

    def __init__(self, root: str | os.PathLike):
        object.__setattr__(self, "root", Path(root))

    config = property(lambda self: self.root / self.CONFIG)
    model = property(lambda self: self.root / self.MODEL)
    checkpoints = property(lambda self: self.root / self.CHECKPOINTS)
    summary = property(lambda self: self.root / self.SUMMARY)
    eval_csv = property(lambda self: self.root / self.EVAL_CSV)
    final_episodes = property(lambda self: self.root / self.FINAL_EPISODES)
    trajectories = property(lambda self: self.root / self.TRAJECTORIES)
    progress_csv = property(lambda self: self.root / self.PROGRESS_CSV)
    curriculum_csv = property(lambda self: self.root / self.CURRICULUM_CSV)

    def earlier_progress(self, timesteps: int) -> Path:
        """Where a resumed run keeps the progress.csv of its part that ended at `timesteps`."""
        return self.root / f"progress.until_{timesteps}.csv"

    def progress_parts(self) -> list[Path]:
        """SB3's progress CSVs of every part of the run, in order (earlier parts of a resumed run first)."""
        earlier = sorted(self.root.glob("progress.until_*.csv"), key=lambda p: int(p.stem.split("_")[-1]))
        return [p for p in [*earlier, self.progress_csv] if p.exists()]

    def training_seconds(self) -> tuple[list[float], list[float]]:
        """(timesteps, seconds of training so far) at each row of the progress CSVs, the seconds summed
        over the parts of a resumed run (SB3's time/time_elapsed restarts in each part)."""
        import csv

        steps: list[float] = []
        secs: list[float] = []
        offset = 0.0
        for part in self.progress_parts():
            with part.open() as f:
                rows = [r for r in csv.DictReader(f) if r.get("time/total_timesteps") and r.get("time/time_elapsed")]
            for r in rows:
                steps.append(float(r["time/total_timesteps"]))
                secs.append(offset + float(r["time/time_elapsed"]))
            if rows:
                offset = secs[-1]
        return steps, secs

    def checkpoint(self, timesteps: int) -> Path:
        return self.checkpoints / f"model_{timesteps:012d}.zip"

    def checkpoint_state(self, checkpoint: Path) -> Path:
        """The JSON beside a checkpoint: its timesteps, curriculum and RNG state."""
        return checkpoint.with_suffix(".json")

    def latest_checkpoint(self) -> Path | None:
        found = sorted(self.checkpoints.glob("model_*.zip"))
        return found[-1] if found else None

    def is_run(self) -> bool:
        return self.config.is_file()


class DirectoryLock:
    """An exclusive lock on a folder (flock on `<folder>/.lock`), released when its process ends
    however it ends. The lock file names the holder (pid, host, start time) for the message that
    a second process gets."""

    FILE = ".lock"

    def __init__(self, folder: str | os.PathLike, what: str = "directory"):
        self.path = Path(folder) / self.FILE
        self.what = what
        self._fd: int | None = None

    def holder(self) -> str:
        try:
            info = json.loads(self.path.read_text() or "{}")
        except (OSError, ValueError):
            info = {}
        if not info:
            return "another process"
        return f"pid {info.get('pid')} on host {info.get('host')} (since {info.get('since')})"

    def acquire(self, wait: bool = False, on_wait=None) -> DirectoryLock:
        import fcntl

        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                if not wait:
                    raise BoxPushError(
                        f"{self.path.parent}: this {self.what} is in use by {self.holder()}; "
                        "wait for it to finish, or pass --wait to wait for it"
                    ) from None
                if on_wait is not None:
                    on_wait(self.holder())
                fcntl.flock(fd, fcntl.LOCK_EX)
            info = {"pid": os.getpid(), "host": socket.gethostname(), "since": time.strftime("%Y-%m-%d %H:%M:%S")}
            os.ftruncate(fd, 0)
            os.pwrite(fd, json.dumps(info).encode(), 0)
        except BaseException:
            os.close(fd)
            raise
        self._fd = fd
        return self

    def release(self) -> None:
        if self._fd is not None:
            os.ftruncate(self._fd, 0)
            os.close(self._fd)  # closing the descriptor drops the flock
            self._fd = None

    def __enter__(self) -> DirectoryLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
