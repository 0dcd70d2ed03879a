import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from afford.experiments.lock import LOCK_FILE, RunDirLock, RunDirLockedError

REPO = Path(__file__).resolve().parents[2]

HOLDER = textwrap.dedent("""
    import sys, time
    from afford.experiments.lock import RunDirLock
    lock = RunDirLock(sys.argv[1]).acquire()
    print("locked", flush=True)
    time.sleep(120)
""")


def _hold_in_another_process(out: Path) -> subprocess.Popen:
    env = os.environ | {"PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])}
    process = subprocess.Popen([sys.executable, "-c", HOLDER, str(out)], env=env,
                               stdout=subprocess.PIPE, text=True)  # fmt: skip
    assert process.stdout.readline().strip() == "locked"
    return process


def test_a_second_process_is_refused_naming_the_directory_and_the_holders_pid(tmp_path):
    out = tmp_path / "run"
    holder = _hold_in_another_process(out)
    try:
        with pytest.raises(RunDirLockedError) as info:
            RunDirLock(out).acquire()
        message = str(info.value)
        assert str(out) in message and f"pid {holder.pid}" in message
        assert "\n" not in message
    finally:
        holder.kill()
        holder.wait(timeout=10)


def test_the_lock_of_a_killed_run_is_taken_over(tmp_path):
    out = tmp_path / "run"
    holder = _hold_in_another_process(out)
    holder.send_signal(signal.SIGKILL)
    holder.wait(timeout=10)
    assert (out / LOCK_FILE).read_text().strip() == str(holder.pid)  # left behind
    with RunDirLock(out):
        assert (out / LOCK_FILE).read_text().strip() == str(os.getpid())


def test_the_lock_is_reentrant_within_a_process_and_released_at_the_end(tmp_path):
    out = tmp_path / "run"
    with RunDirLock(out):
        (out / "episodes.jsonl").write_text("")
        with RunDirLock(out):
            pass
        # still held by the outer one: a fresh open file description cannot take it
        script = f"from afford.experiments.lock import RunDirLock; RunDirLock({str(out)!r}).acquire()"
        env = os.environ | {"PYTHONPATH": str(REPO)}
        done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True)
        assert done.returncode != 0 and "RunDirLockedError" in done.stderr
    start = time.monotonic()
    with RunDirLock(out):  # released: taken again at once
        assert time.monotonic() - start < 1


def test_a_directory_the_lock_created_and_nothing_else_used_is_removed(tmp_path):
    out = tmp_path / "run"
    with RunDirLock(out):
        assert out.is_dir()
    assert not out.exists()
