"""The recorded validation figures (tests/figures.py): a figure that moves beyond its tolerance
fails its test, one within it passes, and --update-figures or a first run records it."""

import json

import pytest

from .. import figures as fig_module


@pytest.fixture
def case(tmp_path, monkeypatch):
    monkeypatch.setattr(fig_module, "VALIDATION", tmp_path)
    (tmp_path / "tank").mkdir()
    return lambda update=False: fig_module.CaseFigures("tank", update, {})


def test_a_figure_that_moves_beyond_its_tolerance_fails(case, tmp_path):
    case(update=True).check("p_error", 0.0110, tol=2e-3, what="pressure error", test="t::a")
    assert json.loads((tmp_path / "tank" / "figures.json").read_text())["p_error"]["value"] == 0.0110
    case().check("p_error", 0.0125, tol=2e-3, what="pressure error")  # within: passes
    with pytest.raises(AssertionError, match="moved"):
        case().check("p_error", 0.0140, tol=2e-3, what="pressure error")
    with pytest.raises(AssertionError):
        case().check("p_error", float("nan"), tol=2e-3, what="pressure error")


def test_a_figure_not_recorded_yet_is_recorded_with_a_warning(case, tmp_path):
    with pytest.warns(UserWarning, match="recorded a new figure"):
        case().check("gap", 1.0, tol=5e-3, unit="dp", what="gap", test="t::b")
    assert json.loads((tmp_path / "tank" / "figures.json").read_text())["gap"]["unit"] == "dp"


def test_two_workers_recording_into_one_file_keep_both_figures(case, tmp_path):
    # two workers of `pytest -n --update-figures` read the case's file before either writes
    first, second = case(update=True), case(update=True)
    first.check("front", 1.0, tol=1e-3, what="front", test="t::c")
    second.check("gap", 2.0, tol=1e-3, what="gap", test="t::d")
    assert set(json.loads((tmp_path / "tank" / "figures.json").read_text())) == {"front", "gap"}
