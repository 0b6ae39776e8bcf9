"""A git revision of this repository checked out beside it: what the benchmarks that compare this
tree with an older commit (same_bits, speed_vs, accuracy_vs, compile) import it from."""

import contextlib
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@contextlib.contextmanager
def checked_out(rev):
    """The path of a temporary git worktree of `rev`, removed when the block ends."""
    with tempfile.TemporaryDirectory() as tmp:
        old = Path(tmp) / "old"
        subprocess.run(["git", "worktree", "add", "-q", "--detach", str(old), rev], cwd=ROOT, check=True)
        try:
            yield old
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(old)], cwd=ROOT)
