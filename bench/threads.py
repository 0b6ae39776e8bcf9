"""How do the step's loops scale with threads on this machine, and what does the machine itself
allow? In one process, on one fixed state of a throughput case (bench/throughput.py), alternated
between thread counts: a parallel loop of arithmetic on its own 160 KB and one that streams 32 MB
(what the cores and the memory give), the pair loop (physics.forces.interact) and the sort
(Stepper._sort), each batch about --batch seconds. Prints each alternation's speed-ups against
the first thread count and their medians, then the balance of the pair loop's passes: the rows'
work (pairs j > i with a fluid member, and a scan per particle that looks) summed per task as the
loop deals them, the share of an even split per thread count.

    python bench/threads.py [--case 2d|3d] [--dp 0.01] [--time 0.05] [--threads 1 2] [--repeat 12]
"""

import argparse
import statistics
import tempfile
import time

import numpy as np
from numba import njit, prange
from throughput import CASES

from sphcore.config.scene import load_scene
from sphcore.core.jit import set_threads
from sphcore.core.neighbours import within
from sphcore.core.passes import deal_rows
from sphcore.physics.forces import interact
from sphcore.run.loop import Run


@njit(parallel=True, cache=True)
def arithmetic(a, reps):
    """reps square roots per element of a, in place: the cores' own speed."""
    for i in prange(a.size):
        x = a[i]
        for _ in range(reps):
            x = np.sqrt(x * x + 1.0) * 0.999
        a[i] = x


@njit(parallel=True, cache=True)
def stream(a, b):
    """b += 1.0001 a over arrays larger than the caches: the memory's speed."""
    for i in prange(a.size):
        b[i] = a[i] * 1.0001 + b[i]


def state_of(case, dp, t):
    """A stepper of the case at dp [m], stepped to t [s]."""
    scene, settings, _ = CASES[case]
    sc = load_scene(scene, settings + [f"time.tmax={t}", f"time.output_interval={t}"], dp=dp)
    run = Run(sc, tempfile.mkdtemp())
    run.run()
    return run.stepper


def loops(stepper):
    """The timed loops: name -> a call of it."""
    st, m = stepper.state, stepper.model
    a, big_a, big_b = np.random.rand(20_000), np.random.rand(2_000_000), np.random.rand(2_000_000)
    return {
        "arithmetic": lambda: arithmetic(a, 100),
        "stream 32 MB": lambda: stream(big_a, big_b),
        "pair loop": lambda: interact(st, stepper.cells, stepper.nfluid, m.pair_terms(None, None), stepper.rates),
        "sort": stepper._sort,
    }


def seconds_per_call(f, batch):
    """The mean seconds of a call of f over a batch of about `batch` seconds."""
    f()
    t0 = time.perf_counter()
    f()
    n = max(3, int(batch / max(time.perf_counter() - t0, 1e-6)))
    t0 = time.perf_counter()
    for _ in range(n):
        f()
    return (time.perf_counter() - t0) / n


@njit(cache=True)
def pair_work(pos, kind, cells, s2):
    """Per sorted particle: its pairs j > i within 2h with a fluid member, and 3 for its scan
    when it looks (a fluid particle, or a boundary particle with fluid in reach): what the pair
    loop does for it, in rough units."""
    n = cells.start[cells.start.size - 2]
    work = np.zeros(n)
    nb = np.empty(cells.most, np.int64)
    r2s = np.empty(cells.most)
    for i in range(n):
        m = within(pos[i, 0], pos[i, 1], pos[i, 2], -1, pos, cells, cells.cell[i], s2, nb, r2s, i + 1)
        pairs = 0
        for q in range(m):
            if kind[i] == 0 or kind[nb[q]] == 0:
                pairs += 1
        work[i] = pairs + (3.0 if kind[i] == 0 or pairs > 0 else 0.0)
    return work


def balance(cells, nfluid, row_work, threads):
    """The share of an even split that the pair loop's passes give `threads` threads: per pass,
    the rows' work (row_work, of pair_work) summed per task as the loop deals them (one task per
    thread, core.passes.deal_rows); the sum of the even shares over the sum of the busiest
    thread's."""
    c = cells
    order, bounds = deal_rows(c.rows, c.passes, c.start, nfluid, threads)
    even = busiest = 0.0
    for k in range(len(c.passes) - 1):
        tasks = [row_work[order[bounds[k * threads + t] : bounds[k * threads + t + 1]]].sum() for t in range(threads)]
        even += sum(tasks) / threads
        busiest += max(tasks)
    return even / busiest


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", choices=sorted(CASES), default="2d")
    ap.add_argument("--dp", type=float, default=0.01)
    ap.add_argument("--time", type=float, default=0.05, help="simulated time of the state [s]")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=12)
    ap.add_argument("--batch", type=float, default=0.2, help="seconds of calls per measurement")
    a = ap.parse_args()
    stepper = state_of(a.case, a.dp, a.time)
    fs = loops(stepper)
    print(f"{a.case} dam break, dp {a.dp}, at {a.time} s: {stepper.n_active()} particles; speed-up over {a.threads[0]} thread(s)")
    ups = {(name, t): [] for name in fs for t in a.threads[1:]}
    seconds = {(name, t): [] for name in fs for t in a.threads}
    for _ in range(a.repeat):  # alternated: a slow spell of a shared machine weighs on every count
        per = {}
        for t in a.threads:
            set_threads(t)
            for name, f in fs.items():
                per[name, t] = seconds_per_call(f, a.batch)
                seconds[name, t].append(per[name, t])
        for name in fs:
            for t in a.threads[1:]:
                ups[name, t].append(per[name, a.threads[0]] / per[name, t])
        print("  " + "  ".join(f"{name} {ups[name, t][-1]:.2f}" for name in fs for t in a.threads[1:]))
    for (name, t), v in ups.items():
        print(f"{name:>14}, {t} threads: median {statistics.median(v):.2f}x, range {min(v):.2f}-{max(v):.2f}")
    for name in fs:
        per_call = ", ".join(f"{1e6 * statistics.median(seconds[name, t]):.0f} us at {t}" for t in a.threads)
        print(f"{name:>14}: a call takes {per_call} (medians)")
    c = stepper.cells
    work = pair_work(stepper.state.pos, stepper.state.kind, c, 4.0 * stepper.model.h**2)
    row_work = np.array([work[c.start[i] : c.start[j]].sum() for i, j in c.rows])
    for t in sorted({*a.threads, 16}):
        print(f"pair loop balance at {t:>2} threads: {balance(c, stepper.nfluid, row_work, t):.3f} of an even split")


if __name__ == "__main__":
    main()
