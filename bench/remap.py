"""Remap cost: 1e6 target particles from 2e5 source particles in 3D (issue 4: under 60 s on 2
cores). A still 3D tank (hydrostatic pressure) is the source; the target is the same tank at
dp / 5^(1/3), five times the particles. Prints the remap time (median over --repeat; the
first, compiling call is not timed) against the 60 s target.

    python bench/remap.py [--repeat 3]
"""

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml


def scene(dp, path):
    d = {
        "dim": 3,
        "dp": dp,
        "domain": {"min": [-0.2, -0.2, -0.2], "max": [2.2, 1.2, 1.0]},
        "sph": {"coefh": 0.866025},
        "time": {"tmax": 0.1},
        "geometry": [
            {
                "type": "box",
                "role": "boundary",
                "min": [0, 0, 0],
                "max": [2.0, 1.0, 0.8],
                "hollow": True,
                "faces": ["xmin", "xmax", "ymin", "ymax", "zmin"],
            },
            {"type": "box", "role": "fluid", "min": [0, 0, 0], "max": [2.0, 1.0, 0.5]},
        ],
        "output": {"vtk": False},
    }
    path.write_text(yaml.safe_dump(d))
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    from sphcore.config.scene import load_scene
    from sphcore.physics.eos import pressure
    from sphcore.prepare.model import initial_density, make_model
    from sphcore.prepare.particles import build_particles
    from sphcore.remap.init_from import remap
    from sphcore.remap.source import make_source

    with tempfile.TemporaryDirectory() as tmp:
        dp_src = (2.0 * 1.0 * 0.5 / 2e5) ** (1 / 3)
        sc_src = load_scene(scene(dp_src, Path(tmp) / "src.yaml"))
        parts = build_particles(sc_src)
        model = make_model(sc_src, parts.pos, parts.kind)
        fl = parts.kind == 0
        rho = initial_density(model, parts.pos, parts.kind)[fl]
        p = pressure(model.eos, rho, np.empty_like(rho))
        src = make_source(
            parts.pos[fl], np.zeros((fl.sum(), 3)), p, rho, np.full(fl.sum(), model.mass), np.zeros(fl.sum()), 3, dp_src, model.h
        )
        dp_new = dp_src / 5 ** (1 / 3)
        sc_new = load_scene(scene(dp_new, Path(tmp) / "new.yaml"))
        remap(src, load_scene(scene(dp_src * 2, Path(tmp) / "warm.yaml")))  # compile outside the timing
        times = []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            ic = remap(src, sc_new)
            times.append(time.perf_counter() - t0)
        r = ic.report
        print(
            f"source {len(src.p)} fluid particles (dp {dp_src:.4g} m) -> target {r['fluid']} fluid + "
            f"{r['boundary']} boundary (dp {dp_new:.4g} m)"
        )
        print(
            f"remap time: median {statistics.median(times):.1f} s over {a.repeat} (min {min(times):.1f} s); "
            f"target 60 s -> ratio {statistics.median(times) / 60:.2f}"
        )
        print(f"volume {r['volume_new'] / r['volume_prev'] - 1:+.2%}, hydrostatic fallback {r['hydrostatic_fallback']}")


if __name__ == "__main__":
    main()
