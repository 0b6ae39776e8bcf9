"""One writer per run directory: a lock file naming the run that holds it.

`sphcore run` takes OUT/.sphcore.lock (created exclusively) before it writes anything and
removes it when it ends; a second run into the same directory is refused at once with the
holder's process id, host and start time. A lock whose process is gone (a killed run) is
stale and taken over. The holder touches the file every BEAT_S seconds, so a lock from another
host (a cluster job killed on another node, whose process cannot be asked) counts as stale once
it has not been touched for STALE_S seconds."""

import json
import os
import socket
import time
from pathlib import Path

NAME = ".sphcore.lock"
BEAT_S = 30.0  # [s] wall time between touches of a held lock
STALE_S = 300.0  # [s] a lock of another host untouched this long is stale


class RunLocked(RuntimeError):
    """Another run is writing the directory (the message names it)."""


def holder(out_dir) -> dict | None:
    """The live run holding out_dir's lock, or None (no lock, or a stale one)."""
    path = Path(out_dir) / NAME
    try:
        info = json.loads(path.read_text())
    except (FileNotFoundError, ValueError):
        return None
    if info.get("host") == socket.gethostname():
        try:
            os.kill(int(info["pid"]), 0)
        except ProcessLookupError:
            return None  # that run has died: the lock is stale
        except PermissionError:
            pass
    else:
        try:
            if time.time() - path.stat().st_mtime > STALE_S:
                return None  # another host's run that stopped beating
        except FileNotFoundError:
            return None  # it ended meanwhile
    return info


def refuse_if_locked(out_dir):
    """Raise RunLocked when a live run holds out_dir."""
    info = holder(out_dir)
    if info is not None:
        raise RunLocked(
            f"{Path(out_dir)} is being written by another sphcore run (pid {info['pid']} on "
            f"{info['host']}, started {info['started']}); wait for it to end or choose another "
            f"directory (a stale lock of a killed run is taken over: {Path(out_dir) / NAME})"
        )


class RunLock:
    """Context manager: hold out_dir's lock while a run writes there."""

    def __init__(self, out_dir):
        self.path = Path(out_dir) / NAME
        self.last = -float("inf")

    def beat(self, now):
        """Touch the lock when BEAT_S have passed since the last touch (now: a perf_counter)."""
        if now - self.last > BEAT_S:
            os.utime(self.path)
            self.last = now

    def __enter__(self):
        info = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
        for _ in range(2):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                refuse_if_locked(self.path.parent)
                self.path.unlink(missing_ok=True)  # stale: its run is gone
                continue
            with os.fdopen(fd, "w") as f:
                json.dump(info, f)
            return self
        refuse_if_locked(self.path.parent)
        raise RunLocked(f"{self.path}: could not take the lock")

    def __exit__(self, *exc):
        self.path.unlink(missing_ok=True)
        return False
