# Config validation, the study's jobs and their paths, shared by the rules. The path templates
# and the job record come from sphcore.study.layout (also used by `sphcore analyse`).
import json
import os
from functools import lru_cache
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from sphcore.study.layout import (
    BENCHMARK,
    LOG,
    REMAPS,
    RUN,
    SIMULATIONS,
    STARTS_FROM,
    STEP_TIMING,
    STUDY_OUTPUTS,
    Job,
    config_schema_path,
    dp_tag,
    fill,
    resolve_studies,
    source_of,
    study_jobs,
)

validate(config, schema=config_schema_path())

ROOT = Path(workflow.basedir)


STUDIES = resolve_studies(config, ROOT)  # the checks a schema cannot make (sphcore analyse makes them too)


def at_stage(template, stage):
    """A path template with its stage filled in (the other wildcards left for Snakemake)."""
    return template.replace("{stage}", stage)


def run_file(name, stage=None):
    """The path pattern of a file of a run (its stage fixed when given, else the {stage} wildcard)."""
    pattern = os.path.join(RUN, name)
    return at_stage(pattern, stage) if stage else pattern


def stage_of(w):
    """The stage of a rule's wildcards: {stage} for a simulation, {remap} for initial conditions."""
    return w.stage if hasattr(w, "stage") else w.remap


def job_of(w, stage=None):
    """The Job of a rule's wildcards (the stage from the wildcards unless given)."""
    return Job(w.study, STUDIES[w.study]["scene_name"], stage or stage_of(w), dp_of(w), w.variant)


def initial_state(w):
    """The initial conditions a restarted stage (restart, ladder) starts from; none otherwise."""
    stage = STARTS_FROM.get(w.stage)
    return fill(run_file("state.nc"), job_of(w, stage)) if stage else []


def source_state(w):
    """The state an initial-conditions step remaps: the coarse run's, or the ladder's level before."""
    return fill(run_file("state.nc"), source_of(job_of(w), STUDIES[w.study]))


def jobs_of(study):
    """Every Job of a study, in the order the chain runs them."""
    s = STUDIES[study]
    return study_jobs(study, s, s["scene_name"])


def ic_overrides(job):
    """Scene overrides of a job's initial conditions: the study's and the variant's."""
    s = STUDIES[job.study]
    return list(s["set"]) + list(s["variant_set"][job.variant]) + [f"output.vtk={str(config['vtk']).lower()}"]


def overrides(job):
    """Scene overrides of a run: the study's, the variant's, its end time, steady block, outputs."""
    s = STUDIES[job.study]
    # a restart (and a ladder's level) continues the clock of the run it starts from: it runs
    # restart_tmax seconds from there
    end = {
        "coarse": f"time.tmax={s['coarse']['tmax']}",
        "restart": f"time.duration={s['fine']['restart_tmax']}",
        "ladder": f"time.duration={s['fine']['restart_tmax']}",
        "direct": f"time.tmax={s['fine']['direct_tmax']}",
    }[job.stage]
    out = ic_overrides(job) + [end]
    if "steady" in s:  # the restart too stops at its own steady state, restart_tmax at the latest
        out.append(f"steady={json.dumps(s['steady'])}")
    return out


def dp_of(w):
    """The dp [m] of a job from its path tag."""
    return STUDIES[w.study]["tags"][w.dp]


@lru_cache(maxsize=None)
def _estimate(job):
    """sphcore.study.estimate of one job (built once per job while the DAG is made)."""
    from sphcore.study.estimate import estimate
    from sphcore.config.scene import load_scene

    path = STUDIES[job.study]["scene_path"]
    if job.stage in REMAPS:  # the target particles; no time stepping
        return estimate(load_scene(path, ic_overrides(job), job.dp), tmax=0.0)
    return estimate(load_scene(path, overrides(job), job.dp))


def job_resources():
    """Rule resources estimated from the scene at the job's dp and the job's own threads,
    doubled on each retry."""
    from sphcore.study.estimate import job_resources as sized

    def pick(k):
        return lambda w, threads, attempt: sized(_estimate(job_of(w)), threads, config["resources"], attempt)[k]

    return {"mem_mb": pick(0), "runtime": pick(1)}


def gpu_resources():
    """A simulation of a `device: gpu` study asks for one GPU (the `gpu` resource: on SLURM,
    snakemake-executor-plugin-slurm's --gpus=1)."""
    return {"gpu": 1} if config["device"] == "gpu" else {}


def run_priority(w):
    """A simulation's scheduling priority: its estimated particle steps in millions, so that the
    longest runs start first and short ones fill in beside them (not a long run at the end
    with one core idle)."""
    return int(_estimate(job_of(w)).particle_steps // 1e6)


def analysed(template, name=""):
    """The files of every step of a study that the analysis reads: `name` in each run directory
    (template RUN), or each step's benchmark (template BENCHMARK)."""
    return lambda w: [os.path.join(fill(template, j), name) if name else fill(template, j) for j in jobs_of(w.study)]


def machine_threads(w):
    """Every core of a local run, so that no other job runs beside a timing job; on a cluster
    (an allocation of its own) and without --cores (a dry run, --report) the simulations' threads."""
    if workflow.local_exec:
        try:
            return workflow.cores
        except WorkflowError:
            pass
    return config["threads"]


def timing_input(w):
    """The analysis' step timing input ({"timing": path}) for a study with a `timing` block."""
    return {"timing": STEP_TIMING.format(study=w.study)} if STUDIES[w.study].get("timing") else {}


def all_targets():
    out = []
    for name in STUDIES:
        out += [f"results/{name}/{f}" for f in STUDY_OUTPUTS.values()]
    return out


wildcard_constraints:
    study="[A-Za-z0-9_-]+",
    variant="[A-Za-z0-9_.-]+",
    dp="dp[0-9a-z]+",
    stage="|".join(SIMULATIONS),
    remap="|".join(REMAPS),
