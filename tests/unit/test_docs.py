"""The documentation: the site builds with warnings as errors, and every generated part (the key
reference, config/README.md's key table, the validation pages' tables) is what its source gives."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _module(path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_site_builds_with_warnings_as_errors(tmp_path):
    pytest.importorskip("mkdocs", reason="the docs extra (mkdocs) is part of the test extra")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    r = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(tmp_path / "site")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    site = tmp_path / "site"
    for page in ("reference/scene/index.html", "validation/dam_break/index.html", "performance/index.html", "config/index.html"):
        assert (site / page).is_file(), page


def test_the_key_reference_has_every_key_of_the_schemas():
    keys = _module(ROOT / "docs" / "keys.py")
    for name in ("scene", "study"):
        schema, table = keys.schema(name), keys.table(name)
        for key in schema["properties"]:
            assert f"| `{key}` |" in table, (name, key)
    scene = keys.table("scene")
    # nested keys, list items and the variants of an item are all reached, with their defaults
    assert "| `physics.shifting.hold_volume` | boolean | `false` |" in scene
    assert '`geometry[].radius (type: ["circle", "cylinder"])`' in scene
    assert "`open_boundaries.zones[].velocity.mode`" in scene


def test_config_readme_lists_the_study_keys_of_the_schema():
    keys = _module(ROOT / "docs" / "keys.py")
    assert keys.config_readme() == keys.CONFIG_README.read_text(encoding="utf-8"), "run python docs/keys.py --write"


def test_every_validation_page_shows_the_figures_its_tests_recorded():
    render = _module(ROOT / "validation" / "render.py")
    stale = [str(p) for p in render.pages() if render.rendered(p) != p.read_text(encoding="utf-8")]
    assert stale == [], "run python validation/render.py"
    cases = {p.parent.name for p in render.pages()}
    index = (ROOT / "validation" / "README.md").read_text(encoding="utf-8")
    assert all(f"({c}/README.md)" in index for c in cases)
