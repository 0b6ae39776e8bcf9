"""What open boundaries cost (issue 13): the share of a step the zone work takes.

Runs each scene with zones for `--steps` steps after a compiling step, `--repeat` times, and
prints the median wall time per step, the open_boundaries timer's share of the step (its
classify / create / remove pass and the buffer values), and the sort's share (the slot pool's
inactive particles are sorted with the rest). A scene without zones pays nothing for them: the
zone code is never called (tests/validation/test_open_boundaries.py) and bench/same_bits.py shows the bits
unchanged.

    python bench/open_boundaries.py [--steps 1000] [--repeat 3]
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sphcore.config.scene import load_scene  # noqa: E402
from sphcore.prepare.model import fresh_state  # noqa: E402
from sphcore.run.stepper import make_stepper  # noqa: E402

SCENES = ("open_channel_2d", "poiseuille_open_2d", "cylinder_schafer_turek_2d")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    print(f"{'scene':28s} {'particles':>9s} {'active':>7s} {'ms/step':>8s} {'zones':>6s} {'sort':>6s}")
    for name in SCENES:
        sc = load_scene(ROOT / "config" / "scenes" / f"{name}.yaml")
        per, zone, sort = [], [], []
        for _ in range(a.repeat):
            s = make_stepper(sc, fresh_state(sc))
            s.advance()  # compiles
            s.timing = True
            t0 = time.perf_counter()
            for _ in range(a.steps):
                s.advance()
            wall = time.perf_counter() - t0
            per.append(1e3 * wall / a.steps)
            zone.append(s.timers["open_boundaries"] / wall)
            sort.append(s.timers["neighbours"] / wall)
        med = statistics.median
        print(f"{name:28s} {len(s.state):9d} {s.n_active():7d} {med(per):8.3f} {med(zone):6.1%} {med(sort):6.1%}")


if __name__ == "__main__":
    main()
