"""One process at a time owns a study directory: a second `ablate` exits 2 naming the holder, or waits."""

import socket
import subprocess
import sys
import time

from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.files import DirectoryLock

HOLD = """
import sys, time
from boxpush2d.files import DirectoryLock
lock = DirectoryLock(sys.argv[1]).acquire()
print("locked", flush=True)
time.sleep(float(sys.argv[2]))
"""


def _holder(folder, seconds: float) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(folder), str(seconds)], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "locked"
    return proc


def test_a_second_ablate_on_a_held_study_directory_exits_2_naming_the_holder(tiny_study, tmp_path):
    out = tmp_path / "out"
    holder = _holder(out, 60)
    try:
        result = CliRunner().invoke(app, ["ablate", str(tiny_study()), "--out", str(out), "--no-progress"])
        assert result.exit_code == 2, result.output
        text = " ".join(result.output.split())
        assert f"pid {holder.pid}" in text and socket.gethostname() in text and "--wait" in text
        assert not (out / "results.sqlite").exists()  # it touched nothing
    finally:
        holder.kill()
        holder.wait()


def test_wait_takes_the_lock_when_the_holder_ends_and_a_dead_holder_leaves_no_lock(tmp_path):
    holder = _holder(tmp_path, 1.5)
    waited = []
    started = time.monotonic()
    lock = DirectoryLock(tmp_path).acquire(wait=True, on_wait=waited.append)
    try:
        assert time.monotonic() - started >= 0.5 and waited and f"pid {holder.pid}" in waited[0]
    finally:
        lock.release()
        holder.wait()
    killed = _holder(tmp_path, 60)
    killed.kill()
    killed.wait()
    DirectoryLock(tmp_path).acquire().release()  # the kernel dropped the dead process's lock
