"""Units of the small functions every study figure rests on, on synthetic inputs with known
answers: the steady-state test, the Fourtakas series (its 2e-11 claim), the Martin & Moyce front
error, the chain saving, the options table's timed ratios and the cluster resource estimate."""

import dataclasses
import math

import numpy as np
import pytest
from numba import njit

from sphcore.analysis.references import martin_moyce, martin_moyce_error
from sphcore.config.scene import Steady
from sphcore.physics.density_diffusion import hydrostatic_rho, make_ddt
from sphcore.physics.eos import make_tait
from sphcore.run.callbacks import is_steady
from sphcore.study.estimate import Estimate, job_resources
from sphcore.study.tables import chain_saving, option_costs
from sphcore.study.timing import round_times, step_rows

SPEC = Steady(quantities=["u"], window=0.5, rtol=0.01, atol=0.0, min_time=0.0, test="range")


def history(t, u):
    return [(float(a), {"u": float(b)}) for a, b in zip(t, u)]


def test_is_steady():
    t = np.linspace(0, 2, 41)  # outputs every 0.05 s
    settling = 1 - np.exp(-t / 0.1)  # within 1% of its mean after about t = 0.5
    assert is_steady(history(t, settling), SPEC)
    assert not is_steady(history(t[t <= 0.4], settling[t <= 0.4]), SPEC)  # the window is not yet covered
    assert not is_steady(history(t, 1 - np.exp(-t / 1.0)), SPEC)  # still drifting by 3% over 0.5 s
    assert not is_steady(history(t, settling), dataclasses.replace(SPEC, min_time=1.8))  # the window must start after it
    wobble = 1e-4 * np.sin(40 * t)  # around zero: rtol cannot hold, atol does
    assert not is_steady(history(t, wobble), SPEC)
    assert is_steady(history(t, wobble), dataclasses.replace(SPEC, atol=3e-4))
    assert not is_steady(history(t, np.where(t > 1.9, np.nan, settling)), SPEC)
    assert not is_steady(history([0.0, 0.6], [1.0, 1.0]), SPEC)  # fewer than 3 samples in the window


def test_is_steady_on_the_means_of_a_noisy_flow():
    t = np.linspace(0, 3, 301)  # outputs every 0.01 s
    ring = 0.05 * np.sin(2 * np.pi * t / 0.1)  # a 10% swing, five periods to a window
    means = dataclasses.replace(SPEC, test="means")
    settling = 1 - np.exp(-t / 0.2) + ring
    assert not is_steady(history(t, settling), SPEC)  # its range never falls within 1%
    assert is_steady(history(t, settling), means)  # its means over 2..2.5 and 2.5..3 s agree
    assert not is_steady(history(t[t <= 1.0], settling[t <= 1.0]), means)  # mean 0.97 over 0.5..1 s, 0.63 before
    assert not is_steady(history(t[t <= 0.95], np.ones(96)), means)  # two windows are not yet covered
    drifting = 1 + 0.05 * t + ring  # its means rise by 0.025 a window, 2% of the mean
    assert not is_steady(history(t, drifting), means)
    assert is_steady(history(t, drifting), dataclasses.replace(means, rtol=0.03))


@njit
def _hydrostatic_rho(ddt, x):
    return hydrostatic_rho(ddt, x)


@pytest.mark.parametrize("gamma", [7.0, 1.4])
def test_hydrostatic_rho_series_meets_its_claim(gamma):
    """rho0 [(1 + x)^(1/gamma) - 1] from the Fourtakas term's five series coefficients, against
    expm1(log1p(x) / gamma) (correctly rounded to a few ulp), for 1e-10 <= |x| <= 1e-2."""
    rho0 = 1000.0
    ddt = make_ddt({"model": "fourtakas", "delta": 0.1}, 0.01, 20.0, make_tait(rho0, 20.0, gamma), [0.0, 0.0, -9.81])
    x = np.concatenate([-np.logspace(-10, -2, 200), np.logspace(-10, -2, 200)])
    exact = np.array([rho0 * math.expm1(math.log1p(v) / gamma) for v in x])
    got = np.array([_hydrostatic_rho(ddt, v) for v in x])
    rel = np.abs(got / exact - 1)
    print(f"hydrostatic_rho, gamma = {gamma}: largest relative error {rel.max():.2e} for |x| <= 1e-2")
    assert rel.max() < 2e-11
    assert _hydrostatic_rho(ddt, 0.5) == rho0 * (1.5 ** (1 / gamma) - 1.0)  # beyond the series' range: pow itself


def test_front_error_against_martin_moyce():
    T_ref, Z_ref = martin_moyce()
    a = 1.0
    t = np.linspace(0, 1.0, 4001)  # the front sampled like a run's monitors (resampling costs < 1e-4)
    T = t * math.sqrt(2 * 9.81 / a)
    exact = np.interp(T, T_ref, Z_ref)
    assert martin_moyce_error(t, exact * a) < 1e-4
    # a run that leads the experiment by dT = 0.1: the free shift takes it out
    assert martin_moyce_error(t, np.interp(T + 0.1, T_ref, Z_ref) * a) < 1e-4
    assert martin_moyce_error(t, np.interp(T + 0.1, T_ref, Z_ref) * a, max_shift=0.0) > 0.02
    # 5% too far everywhere: 5% without the shift; the free shift hides two thirds of it (1.6%)
    assert martin_moyce_error(t, 1.05 * exact * a, max_shift=0.0) == pytest.approx(0.05, abs=1e-4)
    assert martin_moyce_error(t, 1.05 * exact * a) < 0.02
    assert math.isnan(martin_moyce_error(t[:20], exact[:20]))  # the run ends before T = 1.5


def test_chain_saving():
    def rec(cost, stepping, pairs, steady=1, q=1.0, err=0.01, t_steady=-1.0):
        out = {"cost_s": cost, "stepping_s": stepping, "pair_interactions": pairs}
        return out | {"steady": steady, "steady_quantity": q, "error": err, "time_to_steady_s": t_steady}

    rows = {
        ("coarse", "c", "base"): rec(10.0, 6.0, 1e6),
        # the initial conditions: a 2 s job of which its remap, less compiling, took 0.5 s; no pairs
        ("ic", "f", "base"): {"cost_s": 2.0, "stepping_s": 0.5},
        ("restart", "f", "base"): rec(20.0, 15.0, 3e6, q=1.02, err=0.03),
        ("direct", "f", "base"): rec(80.0, 70.0, 2e7, t_steady=1.2),
    }
    (s,) = chain_saving(rows, "c", "u")
    assert s["chain_s"] == 32.0 and s["chain_over_direct"] == 0.4
    # the time stepping (the initial conditions' remap without compiling) and the work (pairs alone)
    assert s["chain_over_direct_stepping"] == pytest.approx((6.0 + 0.5 + 15.0) / 70.0, rel=1e-12)
    assert s["chain_over_direct_work"] == pytest.approx((1e6 + 3e6) / 2e7, rel=1e-12)
    assert s["relative_difference"] == pytest.approx(0.02, rel=1e-12)
    assert s["restart_error"] == 0.03 and s["direct_time_to_steady_s"] == 1.2
    assert "chain_over_direct_at_tolerance" not in s  # no series: no saving at equal accuracy


def test_chain_saving_at_the_rates_measured_alone():
    # the timing job's seconds per pair interaction at each dp (2 us coarse, 3 us fine) turn the
    # runs' work into seconds (the remap, which computes no pairs, left out): (1e6 x 2 + 3e6 x 3) / (2e7 x 3)
    def rec(dp, pairs):
        return {"dp": dp, "cost_s": 1.0, "stepping_s": 1.0, "pair_interactions": pairs, "steady": 1, "error": 0.0, "time_to_steady_s": -1.0}

    rows = {
        ("coarse", 0.04, "base"): rec(0.04, 1e6),
        ("ic", 0.02, "base"): {"cost_s": 2.0, "stepping_s": 0.5},
        ("restart", 0.02, "base"): rec(0.02, 3e6),
        ("direct", 0.02, "base"): rec(0.02, 2e7),
    }
    timing = [{"dp": "0.04", "variant": "base", "us_per_pair": "2.0"}, {"dp": "0.02", "variant": "base", "us_per_pair": "3.0"}]
    (s,) = chain_saving(rows, 0.04, "u", timing=timing)
    assert s["chain_over_direct_timed"] == pytest.approx((2.0 + 9.0) / 60.0, rel=1e-12)
    # a dp the timing job did not time gives no figure rather than a wrong one
    (s,) = chain_saving(rows, 0.04, "u", timing=timing[1:])
    assert math.isnan(s["chain_over_direct_timed"])
    (s,) = chain_saving(rows, 0.04, "u")
    assert "chain_over_direct_timed" not in s


def test_chain_saving_at_equal_accuracy():
    # the direct run (80 s, 70 s of it stepping) comes within 1% of its steady value 1.0 at
    # t = 5 of 10 s; the restart (20 s, 16 s stepping; its clock continues the coarse run's, 20 s)
    # at 20.5 of 20..22 s: direct 80 - 70 / 2 = 45 s, chain 10 + 2 + (20 - 16 x 0.75) = 20 s
    def rec(cost, stepping=0.0, q=1.0):
        run = {"cost_s": cost, "stepping_s": stepping, "pair_interactions": 1.0}
        return run | {"steady": 1, "steady_quantity": q, "error": 0.0, "time_to_steady_s": -1.0}

    rows = {
        ("coarse", "c", "base"): rec(10.0),
        ("ic", "f", "base"): rec(2.0),
        ("restart", "f", "base"): rec(20.0, 16.0, q=1.002),
        ("direct", "f", "base"): rec(80.0, 70.0),
    }
    t_d, t_r = np.linspace(0.0, 10.0, 1001), np.linspace(20.0, 22.0, 201)
    series = {
        ("direct", "f", "base"): (t_d, 1.0 + 0.5 * (t_d < 5.0 - 1e-9), 100.0 * t_d),
        ("restart", "f", "base"): (t_r, 1.0 - 0.3 * (t_r < 20.5 - 1e-9), 100.0 * (t_r - 20.0) + 7.0),
    }
    (s,) = chain_saving(rows, "c", "u", series, tol=0.01)
    assert s["direct_s_to_tolerance"] == pytest.approx(45.0, rel=1e-12)
    assert s["chain_s_to_tolerance"] == pytest.approx(20.0, rel=1e-12)
    assert s["chain_over_direct_at_tolerance"] == pytest.approx(20.0 / 45.0, rel=1e-12)
    # a route that ends outside the tolerance has no cost to it
    series[("restart", "f", "base")] = (t_r, np.full_like(t_r, 1.05), t_r)
    (s,) = chain_saving(rows, "c", "u", series, tol=0.01)
    assert math.isnan(s["chain_s_to_tolerance"])


def test_round_times_alternate_the_variants_and_leave_out_the_first_round():
    order = []

    class Stepper:
        def __init__(self, name):
            self.name, self.steps = name, 0

        def advance(self):
            self.steps += 1
            if self.steps % 3 == 1:  # each variant's first step of a round
                order.append(self.name)

    class FakeRun:
        def __init__(self, name):
            self.stepper = Stepper(name)

    runs = {n: FakeRun(n) for n in "abc"}
    times = round_times(runs, steps=3, rounds=4)
    assert {n: len(t) for n, t in times.items()} == {"a": 4, "b": 4, "c": 4}
    assert all(r.stepper.steps == 15 for r in runs.values())  # 3 steps x (4 rounds + the first)
    # round k starts with the k-th name, so each variant is timed first, middle and last
    assert "".join(order) == "abc" + "bca" + "cab" + "abc" + "bca"


def test_step_rows_take_the_median_of_each_rounds_ratio():
    # b costs 1.5 a; the machine slows 3x from round 3, which b (timed after a) meets first: the
    # paired ratios are 1.5 but for the one round the spell split, where a ratio of medians reads 4.5
    times = {"a": [1.0, 1.0, 1.0, 3.0, 3.0], "b": [1.5, 1.5, 4.5, 4.5, 4.5]}
    rows = {r["variant"]: r for r in step_rows(times, "a", steps=10, dp=0.02, particles={"a": 5, "b": 5}, pairs={"a": 50.0, "b": 0.0})}
    assert rows["a"]["step_over_baseline"] == 1.0 and rows["a"]["step_ms"] == 100.0
    assert rows["a"]["us_per_pair"] == 2000.0 and math.isnan(rows["b"]["us_per_pair"])  # 100 ms over 50 pairs; none counted
    assert rows["b"]["step_over_baseline"] == 1.5 and rows["b"]["step_ms"] == 450.0
    assert (rows["b"]["step_over_baseline_low"], rows["b"]["step_over_baseline_high"]) == (1.5, 4.5)
    assert rows["b"]["step_ms_min"] == 150.0 and rows["b"]["rounds"] == 5


def test_option_costs_multiply_the_timed_step_ratio_by_the_step_count_ratio():
    def rec(variant, steps, stepping, error):
        run = {"stage": "direct", "variant": variant, "dp": 0.02, "steps": steps}
        return {**run, "cost_s": stepping + 5.0, "stepping_s": stepping, "error": error}

    rows = [rec("base", 1000, 40.0, 0.02), rec("verlet", 1000, 10.0, 0.021), rec("laminar", 1500, 90.0, 0.008)]
    timing = [
        {"variant": "base", "dp": "0.02", "step_ms": "4.0", "step_over_baseline": "1.0"},
        {"variant": "verlet", "dp": "0.02", "step_ms": "2.2", "step_over_baseline": "0.55"},
        {"variant": "laminar", "dp": "0.02", "step_ms": "4.4", "step_over_baseline": "1.1"},
    ]
    out = {o["variant"]: o for o in option_costs(rows, "base", timing)}
    assert out["verlet"]["stepping_over_baseline"] == 0.25  # the runs' own (noisy) ratio
    assert out["verlet"]["timed_stepping_over_baseline"] == pytest.approx(0.55, rel=1e-12)
    assert out["laminar"]["steps_over_baseline"] == 1.5
    assert out["laminar"]["timed_stepping_over_baseline"] == pytest.approx(1.65, rel=1e-12)
    assert out["laminar"]["error_over_baseline"] == pytest.approx(0.4, rel=1e-12)
    assert "timed_stepping_over_baseline" not in option_costs(rows, "base")[0]
    with pytest.raises(KeyError, match="no row for variant laminar at dp 0.02"):
        option_costs(rows, "base", timing[:2])


def test_job_resources():
    spec = {"safety": 2.0, "mem_base_mb": 500.0, "kb_per_particle": 1.0, "particle_steps_per_s": 1e6, "min_runtime": 1}
    est = Estimate(particles=10240, steps=3000, particle_steps=10240 * 3000.0)
    # memory 2 (500 + 10240 / 1024) = 1020 MB; time 2 x 3.072e7 / (1e6 x 2 threads) = 30.72 s -> the floor
    assert job_resources(est, 2, spec) == (1020, 1)
    big = Estimate(particles=10240, steps=300000, particle_steps=10240 * 300000.0)
    assert job_resources(big, 2, spec) == (1020, 52)  # 3072 s = 51.2 min, rounded up
    assert job_resources(big, 2, spec, attempt=2) == (2040, 103)  # a retry doubles both


def test_window_mean_gives_the_standard_error_of_a_correlated_signal():
    from sphcore.analysis.errors import window_mean

    # AR(1) noise x_k = phi x_(k-1) + e_k, sd(e) = 1: the variance of the mean of N records is
    # 1 / ((1 - phi)^2 N) for N much longer than the correlation (1 / (1 - phi) = 4 records)
    rng = np.random.default_rng(7)
    phi, n, dt = 0.75, 40000, 0.01
    x = np.zeros(n)
    e = rng.standard_normal(n)
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    t = np.arange(n) * dt
    mean, se, batches = window_mean(t, 3.0 + x, 0.0, t[-1], batch=8.0)  # 800 records a batch
    assert batches == 49  # 399.99 s hold 49 whole batches of 8 s; the last 7.99 s are dropped
    expected = 1.0 / ((1 - phi) * math.sqrt(49 * 800))
    assert abs(se / expected - 1) < 0.3, (se, expected)  # a batch-means estimate from 49 batches: +-10% sd
    assert abs(mean - 3.0) < 4 * expected
    naive = x.std() / math.sqrt(n)
    assert se > 2.0 * naive  # sd / sqrt(N) understates it by sqrt((1 + phi) / (1 - phi)) = 2.6
    assert math.isnan(window_mean(t, x, 0.0, 5.0, batch=8.0)[1])  # no whole batch


def test_the_monitors_picture_draws_the_value_the_study_judges_against(tmp_path):
    import xarray as xr

    from sphcore.analysis.plots import monitors_over_time

    t = np.linspace(0.0, 1.0, 11)
    xr.Dataset({"u_centre_x": ("time", 1.25e-5 * (1 - np.exp(-5 * t)))}, coords={"time": t}).to_netcdf(tmp_path / "m.nc")
    series = [("direct dp 1.25e-05 (base)", tmp_path / "m.nc")]
    drawn = monitors_over_time(series, "u_centre_x", tmp_path / "a.png", "t", (1.25e-5, "reference: u_centre_x = 1.25e-05"))
    assert drawn == ["direct dp 1.25e-05 (base)", "reference: u_centre_x = 1.25e-05"] and (tmp_path / "a.png").is_file()
    assert monitors_over_time(series, "u_centre_x", tmp_path / "b.png", "t") == ["direct dp 1.25e-05 (base)"]


def test_the_compile_clock_counts_numba_compiling_and_not_the_rest():
    # a function new to numba compiles inside the block (one outermost compile, its nested
    # callee counted once with it); then 0.2 s of sleep that is not compiling
    import time

    import numba

    from sphcore.core.jit import CompileClock

    seed = time.time_ns()  # a constant numba has not seen: no cache can hold this function

    @numba.njit
    def inner(x):
        return x * 2 + seed

    @numba.njit
    def outer(x):
        return inner(x) + 1

    with CompileClock() as clock:
        outer(1)
        compiled = clock.seconds()[1]
        time.sleep(0.2)
        wall, compiling = clock.seconds()
    assert compiled > 0.01 and compiling == compiled and compiling < wall - 0.19  # inside the wall time, once
    assert wall - compiling == pytest.approx(0.2, abs=0.1)
    with CompileClock() as clock:
        outer(2)  # compiled already
    assert clock.seconds()[1] == 0.0
