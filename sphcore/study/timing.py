"""The wall time of one time step per variant and dp of a study, measured so that they compare:
all of them in one process, from the scene's particles at rest, over `rounds` rounds of `steps`
steps each (after a first round that loads numba's cache or compiles, left out), the variants in
a new order each round. A variant's ratio to the baseline is the median over the rounds of its
round time over the baseline's in the same round, so a slow spell of a shared machine, which
lasts longer than a round, cancels; the time of a pair interaction at each dp, measured the same
way, turns the runs' work into a cost that the schedule of the study's jobs does not change.

Timing from rest keeps the runs short and alike. It leaves out how the flow changes a step's
cost later (a splash thins the neighbour lists), for every variant alike; the runs' step counts,
which options.tsv multiplies by, carry the rest. The caller sets numba's threads; the workflow
times at one by default, since beside a busy process a parallel step's time depends on how the
system shares the cores out, and not alike at every dp (the tiny study's time per pair at its
coarsest dp over its finest's: 2.01 alone, 1.73 at two threads beside a busy process)."""

import math
import statistics
import tempfile
import time
from pathlib import Path

import numba

from sphcore.config.scene import load_scene
from sphcore.run.loop import Run


def round_times(runs: dict, steps: int, rounds: int) -> dict:
    """{name: [seconds of `steps` steps, one per round]} of runs {name: Run}, each advanced
    (rounds + 1) x steps steps; the first round is left out, and round k takes the names in
    the order rotated by k."""
    names = list(runs)
    out = {n: [] for n in names}
    for k in range(rounds + 1):
        shift = k % len(names)
        for n in names[shift:] + names[:shift]:
            stepper = runs[n].stepper
            t0 = time.perf_counter()
            for _ in range(steps):
                stepper.advance()
            if k:
                out[n].append(time.perf_counter() - t0)
    return out


def step_rows(times: dict, baseline: str, steps: int, dp: float, particles: dict, pairs: dict) -> list:
    """Rows {variant, dp, particles, threads (numba's), steps, rounds, step_ms (median), step_ms_min,
    step_over_baseline (median of the per-round ratios), its spread (the rounds' lowest and
    highest ratio), pairs_per_step (the run's pair interactions per step), us_per_pair (the
    median step's microseconds per pair interaction)} from round_times' {name: [seconds]}."""
    base = times[baseline]
    rows = []
    for n, t in times.items():
        ratios = [a / b for a, b in zip(t, base, strict=True)]
        step_ms = 1e3 * statistics.median(t) / steps
        rows.append(
            {
                "variant": n,
                "dp": dp,
                "particles": particles[n],
                "threads": numba.get_num_threads(),
                "steps": steps,
                "rounds": len(t),
                "step_ms": step_ms,
                "step_ms_min": 1e3 * min(t) / steps,
                "step_over_baseline": statistics.median(ratios),
                "step_over_baseline_low": min(ratios),
                "step_over_baseline_high": max(ratios),
                "pairs_per_step": pairs[n],
                "us_per_pair": 1e3 * step_ms / pairs[n] if pairs[n] else math.nan,
            }
        )
    return rows


def time_variants(scene_path, common: list, variants: dict, dps: list, steps: int, rounds: int) -> list:
    """step_rows of every variant {name: overrides} (the first one the baseline) at each dp of
    `dps`, the scene's overrides `common` then the variant's: every (dp, variant) run in one
    rotation, so that a slow spell of the machine falls on all of them alike and the rate of
    one dp compares with another's. The runs write into a temporary directory that is removed."""
    baseline = next(iter(variants))
    with tempfile.TemporaryDirectory(prefix="sphcore-timing-") as tmp:
        runs = {}
        for dp in dps:
            for n, over in variants.items():
                scene = load_scene(scene_path, [*common, *over, "output.vtk=false"], dp)
                runs[(dp, n)] = Run(scene, Path(tmp) / f"{dp:g}-{n}")
        times = round_times(runs, steps, rounds)
    rows = []
    for dp in dps:
        at = {n: runs[(dp, n)].stepper for n in variants}
        pairs = {n: s.work["pair_interactions"] / max(s.step, 1) for n, s in at.items()}
        rows += step_rows({n: times[(dp, n)] for n in variants}, baseline, steps, dp, {n: len(s.state) for n, s in at.items()}, pairs)
    return rows
