"""The run lock (sphcore/io/lock.py): one writer per directory. A second run is refused naming
the first; a killed holder leaves nothing to take over; racing processes never hold it together."""

import json
import os
import signal
import subprocess
import sys
import time

import xarray as xr

from sphcore.io import lock

from ..conftest import SCENES

DB = str(SCENES / "dambreak_2d.yaml")

HOLD = """
import sys, time
from sphcore.io.lock import RunLock
with RunLock(sys.argv[1]):
    print("held", flush=True)
    time.sleep(120)
"""

# each racer tries for `seconds` to take the lock, holds it `hold` seconds when it has it, and
# writes every interval it held it (perf_counter is one clock for every process on a machine)
RACE = """
import json, sys, time
from sphcore.io.lock import RunLock, RunLocked
d, out, seconds, hold = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
held, end = [], time.perf_counter() + seconds
while time.perf_counter() < end:
    try:
        with RunLock(d):
            t0 = time.perf_counter()
            time.sleep(hold)
            held.append((t0, time.perf_counter()))
    except RunLocked:
        pass
open(out, "w").write(json.dumps(held))
"""


def test_a_killed_holder_leaves_the_lock_free(tmp_path):
    d = tmp_path / "run"
    d.mkdir()
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(d)], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "held"
        info = lock.holder(d)
        assert info["pid"] == proc.pid and info["host"] == lock.socket.gethostname()
        try:
            with lock.RunLock(d):
                raise AssertionError("took a lock that a live run holds")
        except lock.RunLocked as e:
            assert f"pid {proc.pid}" in str(e)
    finally:
        proc.send_signal(signal.SIGKILL)  # no clean-up: its lock file stays behind
        proc.wait()
    assert (d / lock.NAME).exists() and lock.holder(d) is None
    with lock.RunLock(d):
        assert json.loads((d / lock.NAME).read_text(encoding="utf-8"))["pid"] == os.getpid()
        assert lock.holder(d)["pid"] == os.getpid()
    assert not (d / lock.NAME).exists()


def test_racing_processes_never_hold_the_lock_together(tmp_path):
    # four processes take, hold (5 ms) and give back the lock as fast as they can for 3 s: the
    # file is created and removed thousands of times, so a process that opens it just before its
    # holder removes it is common; no two hold intervals may overlap
    d = tmp_path / "run"
    d.mkdir()
    outs = [tmp_path / f"racer{k}.json" for k in range(4)]
    procs = [subprocess.Popen([sys.executable, "-c", RACE, str(d), str(o), "3.0", "0.005"]) for o in outs]
    for p in procs:
        assert p.wait(timeout=120) == 0
    held = sorted(tuple(iv) for o in outs for iv in json.loads(o.read_text(encoding="utf-8")))
    assert len(held) > 50 and sum(1 for o in outs if json.loads(o.read_text(encoding="utf-8"))) >= 2  # they did contend
    overlaps = [(a, b) for a, b in zip(held, held[1:]) if b[0] < a[1]]
    assert not overlaps, overlaps[:3]
    assert not (d / lock.NAME).exists()


def test_a_second_run_into_a_busy_directory_is_refused(tmp_path):
    out = tmp_path / "busy"
    cmd = [
        sys.executable,
        "-m",
        "sphcore",
        "run",
        DB,
        "--out",
        str(out),
        "--dp",
        "0.05",
        "--quiet",
        "--set",
        "time.tmax=0.4",
        "--set",
        "output.vtk=false",
    ]
    first = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (out / "state.nc.part").exists():
        assert first.poll() is None and time.time() < deadline, first.communicate()
        time.sleep(0.05)
    second = subprocess.run(cmd + ["--force"], capture_output=True, text=True)
    assert second.returncode == 2 and "being written by another sphcore run" in second.stderr, second.stderr
    assert "Traceback" not in second.stderr and f"pid {first.pid}" in second.stderr
    stdout, stderr = first.communicate(timeout=300)
    assert first.returncode == 0, stderr  # the first run is unharmed
    with xr.open_dataset(out / "state.nc") as st:
        assert st.attrs["complete"] == 1 and float(st.time.values[-1]) >= 0.4
    assert not (out / ".sphcore.lock").exists()
