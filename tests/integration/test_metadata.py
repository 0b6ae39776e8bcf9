"""The outputs describe themselves: state.nc and monitors.nc meet CF-1.10 as the IOOS
compliance-checker reads it (but for the simulated time, below), every variable has a long name
and units or flags, the vector axis is a labelled coordinate, and snapshots can be stored in
float32 and compressed for large runs while the checkpoint keeps the exact state."""

import json

import numpy as np
import pytest
import xarray as xr

from ..conftest import run_scene

# a short dam break with a vector gauge and a force gauge, so that every kind of variable is written
GAUGES = "gauges=[{name: u_mid, type: velocity, point: [0.5, 0.5]}, {name: wall, type: force, mk: [0], reference_pressure: 0.0}]"
SHORT = ["time.tmax=0.02", "time.output_interval=0.01", GAUGES]


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("meta")
    run_scene(tmp, "dambreak_2d", SHORT, dp=0.08, name="f64")
    return tmp / "f64"


def cf_failures(path, tmp_path):
    """The CF-1.10 checks (any priority) that the file fails: {check name: messages}."""
    runner = pytest.importorskip("compliance_checker.runner", reason="compliance-checker is in the test extra")
    runner.CheckSuite.load_all_available_checkers()
    out = tmp_path / f"{path.stem}_cf.json"
    runner.ComplianceChecker.run_checker(str(path), ["cf:1.10"], 0, "normal", output_filename=str(out), output_format="json")
    report = json.loads(out.read_text(encoding="utf-8"))["cf:1.10"]
    return {
        r["name"]: r["msgs"]
        for level in ("high_priorities", "medium_priorities", "low_priorities")
        for r in report[level]
        if r["value"][0] < r["value"][1]
    }


@pytest.mark.parametrize("name", ["state.nc", "monitors.nc"])
def test_the_files_meet_cf_but_for_the_simulated_time(short_run, tmp_path, name):
    failed = cf_failures(short_run / name, tmp_path)
    # the one departure: `time` is simulated seconds, not calendar time, so it has no
    # standard_name "time" (which asks for units "s since <epoch>", and readers would decode
    # those as dates)
    time_axis = "§5.1 Independent Latitude, Longitude, Vertical, and Time Axes"
    assert set(failed) <= {time_axis}, failed
    assert all("'time' should have standard_name='time'" in m for m in failed.get(time_axis, []))


def test_every_variable_says_what_it_is(short_run):
    with xr.open_dataset(short_run / "state.nc") as st, xr.open_dataset(short_run / "monitors.nc") as mon:
        for ds in (st, mon):
            for v in ds.variables.values():
                assert v.attrs.get("long_name"), v.name
                assert "units" in v.attrs or "flag_meanings" in v.attrs, v.name
        meanings = st.status.attrs["flag_meanings"].split()
        assert meanings[:4] == ["active", "density_out_of_limits", "left_the_domain", "moved_over_0p9_cell_in_one_step"]
        assert list(st.kind.attrs["flag_values"]) == [0, 1, 2]
        # the vector axis: a coordinate whose flags name x and y
        assert st.pos.dims == ("time", "particle", "component") and list(st.component.values) == [0, 1]
        assert st.component.attrs["flag_meanings"] == "x y"
        assert mon.u_mid_x.attrs["long_name"] == "velocity gauge u_mid, x component"
        assert mon.wall_relative_y.attrs["long_name"] == "force gauge wall, relative to the reference pressure, y component"
        assert st.attrs["history"] and not any("." in k for k in st.attrs)


def test_float32_compressed_snapshots_are_the_exact_run_rounded(short_run, tmp_path):
    run_scene(tmp_path, "dambreak_2d", [*SHORT, "output.precision=float32", "output.compress=true"], dp=0.08, name="f32")
    with xr.open_dataset(short_run / "state.nc") as a, xr.open_dataset(tmp_path / "f32" / "state.nc") as b:
        for v in ("pos", "vel", "rho", "p"):
            assert b[v].dtype == np.float32
            np.testing.assert_array_equal(b[v].values, a[v].values.astype(np.float32))
        np.testing.assert_array_equal(b.status.values, a.status.values)
    # the snapshots take less than 60% of the exact file (measured 40%)
    assert (tmp_path / "f32" / "state.nc").stat().st_size < 0.6 * (short_run / "state.nc").stat().st_size
