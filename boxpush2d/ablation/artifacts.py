"""How a Ray task's run folder reaches the study folder, and why a stale attempt cannot clobber it.

Every attempt trains into a staging folder of its own. The study's store hands each attempt a token
(`Store.mark_running`); the driver writes the current token into the run's fence file. An attempt
commits its staging folder into `runs/<id>` only while holding the fence's lock and only if the
fence still names its token, so a task orphaned by a dead driver (or a retried node) finds a newer
token and throws its work away instead of writing into the resumed study's run folder.

Storage modes:
    shared   every node mounts the study folder; the task commits under the fence itself.
    archive  no shared storage: the task packs its staging folder as a gzipped tar (bounded in
             size), returns it through Ray's object store, and the driver (the only writer, holding
             the study lock) checks the token against the store and unpacks it.
"""

from __future__ import annotations

import fcntl
import io
import os
import shutil
import tarfile
from pathlib import Path

from boxpush2d.errors import BoxPushError

STORAGE_MODES = ("shared", "archive")
STAGING = ".attempts"  # runs/.attempts/<id>.<token>: an attempt's folder before it is committed
FENCES = ".fence"  # runs/.fence/<id>: the token of the run's current attempt
ATTEMPT = ".attempt"  # runs/<id>/.attempt: the token of the attempt whose folder this is


def fence_path(run_dir: Path) -> Path:
    return run_dir.parent / FENCES / run_dir.name


def staging_dir(run_dir: Path, token: str) -> Path:
    return run_dir.parent / STAGING / f"{run_dir.name}.{token}"


class _FenceLock:
    def __init__(self, path: Path):
        self.path = path

    def __enter__(self) -> int:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        fcntl.flock(self.fd, fcntl.LOCK_EX)
        return self.fd

    def __exit__(self, *exc) -> None:
        os.close(self.fd)


def set_fence(run_dir: Path, token: str) -> None:
    """The driver names the one attempt that may commit this run's folder from now on."""
    with _FenceLock(fence_path(run_dir)) as fd:
        os.ftruncate(fd, 0)
        os.pwrite(fd, token.encode(), 0)
        os.fsync(fd)


def commit(staging: Path, run_dir: Path, token: str) -> bool:
    """Move `staging` into place as `run_dir` if `token` is still the run's; False (and the staging
    folder removed) for a stale attempt, which leaves `run_dir` as it was."""
    with _FenceLock(fence_path(run_dir)) as fd:
        current = os.pread(fd, 64, 0).decode()
        if current != token:
            shutil.rmtree(staging, ignore_errors=True)
            return False
        if run_dir.is_dir():  # an earlier attempt's folder (e.g. committed by an orphan): replaced whole
            old = run_dir.with_name(f"{run_dir.name}.replaced")
            shutil.rmtree(old, ignore_errors=True)
            run_dir.rename(old)
            shutil.rmtree(old)
        (staging / ATTEMPT).write_text(token)
        staging.rename(run_dir)
        return True


def pack(folder: Path, limit_bytes: int, what: str) -> bytes:
    """The folder as a gzipped tar in memory; a BoxPushError naming the limit when it is larger."""
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:gz", compresslevel=6) as tar:
        tar.add(folder, arcname=".")
    size = buf.tell()
    if size > limit_bytes:
        raise BoxPushError(
            f"{what}: its run folder packs to {size / 2**20:.1f} MiB, over the archive limit of "
            f"{limit_bytes / 2**20:.1f} MiB (--archive-limit-mb); raise the limit or use --storage shared"
        )
    return buf.getvalue()


def unpack(archive: bytes, run_dir: Path, token: str) -> None:
    """The driver's side of archive mode: unpack into a staging folder, then commit it."""
    staging = staging_dir(run_dir, token)
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    with tarfile.open(fileobj=io.BytesIO(archive), mode="r:gz") as tar:
        tar.extractall(staging, filter="data")  # no absolute paths, links out or devices
    if not commit(staging, run_dir, token):
        raise BoxPushError(f"{run_dir}: the archive's attempt is no longer the run's current one")


def clear_staging(runs_dir: Path) -> None:
    """Leftovers of lost or orphaned attempts, once no task of this study is running."""
    shutil.rmtree(runs_dir / STAGING, ignore_errors=True)
