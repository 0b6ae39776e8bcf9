"""Validation figures as data: each validation test records the figures it measures in
`validation/<case>/figures.json`, and the case's page (`validation/<case>/README.md`) is rendered
from that file (`python validation/render.py`). A figure that moves beyond its tolerance from the
recorded value fails the test; `pytest --update-figures` records the new values instead (review
the diff of figures.json, then render the pages). A figure not recorded yet is recorded with a
warning.

    def test_front(figures):
        err = ...
        figures("dam_break").check("front_rms_dp0.04", err, tol=0.005, what="front error, dp 0.04", gate="< 0.10")
"""

import fcntl
import json
import math
import warnings
from pathlib import Path

import pytest

VALIDATION = Path(__file__).resolve().parents[1] / "validation"


class CaseFigures:
    """The recorded figures of one validation case (validation/<case>/figures.json)."""

    def __init__(self, case: str, update: bool, changed: dict):
        self.path = VALIDATION / case / "figures.json"
        if not self.path.parent.is_dir():
            raise FileNotFoundError(f"{self.path.parent} is missing: every validation case has its page there")
        self.update, self.changed = update, changed
        self.data = changed.get(self.path) or (_read(self.path) if self.path.is_file() else {})

    def check(self, name: str, value: float, tol: float, what: str, unit: str = "", gate: str = "", test: str = ""):
        """Compare `value` with the recorded figure `name` (|value - recorded| <= tol, absolute,
        in `unit`), or record it under --update-figures. `what` says what the figure is on the
        page, `gate` the physics gate the test asserts on it (for the page)."""
        value = float(value)
        test = test or _current_test()
        entry = {"value": value, "tol": tol, "unit": unit, "what": what, "gate": gate, "test": test}
        if self.update or name not in self.data:
            if not self.update:  # a figure never recorded (a slow test's first run) is recorded, not failed
                warnings.warn(f"{self.path}: recorded a new figure {name!r} = {value:.6g}; render the page", stacklevel=2)
            self.data = _record(self.path, name, entry)  # at once: a long slow run that is stopped keeps what it measured
            self.changed[self.path] = self.data
            return
        recorded = self.data[name]["value"]
        assert math.isfinite(value) and abs(value - recorded) <= tol, (
            f"{self.path}: {name} ({what}) is {value:.6g} {unit}, recorded {recorded:.6g} +- {tol:g}: "
            "a figure on the validation page moved (rerun with --update-figures if the change is meant)"
        )


def _current_test() -> str:
    import os

    node = os.environ.get("PYTEST_CURRENT_TEST", "")
    return node.rsplit(" (", 1)[0]


def pytest_addoption(parser):
    parser.addoption("--update-figures", action="store_true", help="record the validation figures the tests measure")


def _read(path) -> dict:
    """The figures of the file `path`, read under a shared lock (a worker may be writing it)."""
    with open(path, encoding="utf-8") as fh:
        fcntl.flock(fh, fcntl.LOCK_SH)
        return json.loads(fh.read())


def _record(path, name, entry) -> dict:
    """Add figure `name` to the file `path` and return what the file holds then: read, changed and
    written under an exclusive lock, since the suite's workers (pytest -n) record into the same
    files."""
    path.touch()
    with open(path, "r+", encoding="utf-8") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)  # released when the file closes
        text = fh.read()
        data = json.loads(text) if text.strip() else {}
        data[name] = entry
        fh.seek(0)
        fh.truncate()
        fh.write(json.dumps(dict(sorted(data.items())), indent=1) + "\n")
    return data


@pytest.fixture(scope="session")
def _figures_changed():
    """The recorded figures this session changed, by file (each file is rewritten as it changes)."""
    return {}


@pytest.fixture
def figures(request, _figures_changed):
    """figures(case) -> CaseFigures of validation/<case>/ (see the module docstring)."""
    update = request.config.getoption("--update-figures")
    return lambda case: CaseFigures(case, update, _figures_changed)
