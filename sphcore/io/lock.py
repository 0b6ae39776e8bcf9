"""One writer per run directory: an operating-system lock on OUT/.sphcore.lock.

`sphcore run` takes an exclusive `flock` on OUT/.sphcore.lock before it writes anything, writes
its process id, host and start time into the file, and removes the file when it ends. A second
run into the same directory is refused at once, naming the holder. The lock belongs to the
holder's open file, not to the file's existence: when a run dies, however it dies (SIGKILL, a
node that goes down), the kernel, or on NFS the server once the client's lease runs out,
releases it, and the next run takes it. So there is no stale lock to take over and no race in
taking one over. Linux sends `flock` on NFS to the server as a POSIX lock, so runs on different
nodes of a cluster exclude each other too. A run that finds the file removed under it (the
holder ended between its open and its lock) locks the new file instead."""

import fcntl
import json
import os
import socket
import time
from pathlib import Path

NAME = ".sphcore.lock"


class RunLocked(RuntimeError):
    """Another run is writing the directory (the message names it)."""


def _read_info(path) -> dict:
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {"pid": "?", "host": "?", "started": "?"}  # its holder has not written it yet


def holder(out_dir) -> dict | None:
    """The live run holding out_dir's lock (its pid, host and start time), or None."""
    path = Path(out_dir) / NAME
    try:
        fd = os.open(path, os.O_RDWR)
    except FileNotFoundError:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return _read_info(path)
    finally:
        os.close(fd)  # (closing releases a lock taken here)
    return None


def _refusal(out_dir, info) -> RunLocked:
    return RunLocked(
        f"{Path(out_dir)} is being written by another sphcore run (pid {info.get('pid')} on "
        f"{info.get('host')}, started {info.get('started')}); wait for it to end or choose another directory"
    )


def refuse_if_locked(out_dir):
    """Raise RunLocked when a live run holds out_dir."""
    info = holder(out_dir)
    if info is not None:
        raise _refusal(out_dir, info)


class RunLock:
    """Context manager: hold out_dir's lock while a run writes there."""

    def __init__(self, out_dir):
        self.path = Path(out_dir) / NAME
        self.fd = None

    def __enter__(self):
        for _ in range(100):
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                raise _refusal(self.path.parent, _read_info(self.path)) from None
            try:
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)  # locked a file its holder removed on leaving: lock the one there now
        else:
            raise RunLocked(f"{self.path}: could not take the lock")
        info = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
        os.ftruncate(fd, 0)
        os.write(fd, json.dumps(info).encode())
        self.fd = fd
        return self

    def __exit__(self, *exc):
        self.path.unlink(missing_ok=True)  # while still held: a run that opened it meanwhile sees it gone
        os.close(self.fd)
        self.fd = None
        return False
