"""What a run will cost, before it runs: particles from the geometry at dp, steps from tmax and
the time step at rest, then memory and wall time with a safety factor. The workflow turns these
into the resources a cluster job asks for (mem_mb, runtime), so a fine run asks for more than a
coarse one."""

import math
from dataclasses import dataclass

from sphcore.prepare.model import make_model
from sphcore.prepare.particles import build_particles


@dataclass
class Estimate:
    particles: int
    steps: int  # tmax / dt at rest (the CFL and viscous limits with the fluid still)
    particle_steps: float


def estimate(scene, tmax=None) -> Estimate:
    """Particles and steps of a run of `scene` over tmax [s] (default: the scene's duration, or
    its tmax)."""
    parts = build_particles(scene)
    m = make_model(scene, parts.pos, parts.kind)
    dt = min(scene.time.cfl * m.h / m.c0, m.dt_visc)
    span = tmax if tmax is not None else (scene.time.duration or scene.time.tmax)
    steps = int(math.ceil(span / dt))
    return Estimate(len(parts), steps, float(len(parts)) * steps)


def job_resources(est: Estimate, threads: int, spec: dict, attempt: int = 1):
    """(mem_mb, runtime [min]) for a job: spec holds safety, mem_base_mb, kb_per_particle,
    particle_steps_per_s (per thread), min_runtime; each retry (attempt > 1) doubles both."""
    grow = 2 ** (attempt - 1)
    mem = spec["safety"] * (spec["mem_base_mb"] + est.particles * spec["kb_per_particle"] / 1024.0)
    minutes = spec["safety"] * est.particle_steps / (spec["particle_steps_per_s"] * threads) / 60.0
    return int(math.ceil(mem * grow)), int(math.ceil(max(minutes, spec["min_runtime"]) * grow))
