"""Where the files of a study live: one path template per kind of file, and `Job`, the record of
one step of a study. The workflow's rules (workflow/rules/common.smk) and `sphcore analyse`
both take their paths from here, so the layout is written once.

    results/STUDY/SCENE/DP/VARIANT/STAGE/{state.nc, monitors.nc, ...}   (RUN)
    benchmarks/STAGE/STUDY/SCENE/DP/VARIANT.tsv                           (BENCHMARK)
    logs/STAGE/STUDY/SCENE/DP/VARIANT.log                                 (LOG)
STAGE is coarse, ic (initial conditions), restart or direct, and on a ladder of resolutions
ladder_ic and ladder (each level's initial conditions from the level before, and its run); DP is
dp_tag(dp).
"""

from collections import namedtuple
from importlib import resources
from pathlib import Path

import jsonschema
import yaml

from sphcore.config.scene import fill_defaults, key_path, non_finite

RUN = "results/{study}/{scene}/{dp}/{variant}/{stage}"
BENCHMARK = "benchmarks/{stage}/{study}/{scene}/{dp}/{variant}.tsv"
LOG = "logs/{stage}/{study}/{scene}/{dp}/{variant}.log"
SIMULATIONS = ("coarse", "restart", "direct", "ladder")  # the stages that run the solver
REMAPS = ("ic", "ladder_ic")  # the stages that make initial conditions (sphcore init-from)
# the stage whose initial conditions a restarted stage starts from
STARTS_FROM = {"restart": "ic", "ladder": "ladder_ic"}
# a study's tables and pictures, in results/STUDY/ (sphcore.study.tables.write_study)
STUDY_OUTPUTS = {
    "cost": "cost.tsv",
    "saving": "chain_saving.tsv",
    "convergence": "convergence.tsv",
    "options": "options.tsv",
    "accuracy": "accuracy_vs_cost.png",
    "particles": "accuracy_vs_particles.png",
    "monitors": "monitors.png",
}
# a study with a `timing` block: every variant's step time, alternated in one process (analysis.timing)
STEP_TIMING = "results/{study}/step_timing.tsv"

# One step of a study: study name, scene name (the scene file's stem), stage, dp [m], variant
Job = namedtuple("Job", ["study", "scene", "stage", "dp", "variant"])


def dp_tag(dp: float) -> str:
    """'dp0p02' for 0.02, 'dp2p5em05' for 2.5e-05: path-safe and unambiguous."""
    tag = f"{dp:g}".replace(".", "p").replace("-", "m").replace("+", "")
    return f"dp{tag}"


def fill(template: str, job: Job, root=None) -> str:
    """The template's path for this job (under root when given)."""
    path = template.format(study=job.study, scene=job.scene, stage=job.stage, dp=dp_tag(job.dp), variant=job.variant)
    return str(Path(root) / path) if root is not None else path


def study_jobs(name: str, study: dict, scene: str) -> list:
    """Every step of a study (a validated config entry), in the order the chain runs them: per
    variant the coarse run, then per fine dp the direct run, the initial conditions and the
    restart, then per level of the ladder its initial conditions and its run."""
    out = []
    for v in study["variants"]:
        if study["chain"] or study["ladder"]:
            out.append(Job(name, scene, "coarse", study["coarse"]["dp"], v["name"]))
        for dp in study["fine"]["dp"]:
            out.append(Job(name, scene, "direct", dp, v["name"]))
            if study["chain"]:
                out += [Job(name, scene, "ic", dp, v["name"]), Job(name, scene, "restart", dp, v["name"])]
        for dp in study["ladder"]:
            out += [Job(name, scene, "ladder_ic", dp, v["name"]), Job(name, scene, "ladder", dp, v["name"])]
    return out


def source_of(job: Job, study: dict) -> Job:
    """The run an initial-conditions step (ic, ladder_ic) remaps: the coarse run, or on the ladder
    the level before (the coarse run for the first level)."""
    dp = study["coarse"]["dp"]
    if job.stage == "ladder_ic":
        k = study["ladder"].index(job.dp)
        if k > 0:
            return job._replace(stage="ladder", dp=study["ladder"][k - 1])
    return job._replace(stage="coarse", dp=dp)


def config_schema_path() -> str:
    """The study configuration's JSON-schema (package data; the workflow validates with it)."""
    return str(resources.files("sphcore.config").joinpath("schemas/study.schema.yaml"))


def load_config(path) -> dict:
    """A study configuration file, validated and with the schema's defaults filled in."""
    schema = yaml.safe_load(Path(config_schema_path()).read_text(encoding="utf-8"))
    try:
        config = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a text file (a study configuration is YAML text in UTF-8)") from None
    except yaml.YAMLError as e:
        raise ValueError(f"{path}: not valid YAML: {e}") from None
    bad = non_finite(config)
    if bad is not None:
        raise ValueError(f"{path}: {key_path(bad) or '(top level)'}: not a finite number (NaN or infinity)")
    errors = list(jsonschema.Draft202012Validator(schema).iter_errors(config))
    if errors:
        e = errors[0]
        raise ValueError(f"{path}: {key_path(e.absolute_path) or '(top level)'}: {e.message}")
    return fill_defaults(config, schema)


def resolve_studies(config: dict, root, source="config") -> dict:
    """Each study of a validated configuration with the checks its schema cannot make (the scene
    file exists, every fine dp and ladder level is finer than the one before, the spacings give
    distinct path tags), and what the workflow derives from it: scene_path, scene_name, tags
    (path tag -> dp) and variant_set (name -> overrides). Raises ValueError naming
    `source: studies.NAME.KEY` and the fault; scene paths are relative to root."""
    out = {}
    for name, s in config["studies"].items():

        def fail(key, what, name=name):
            raise ValueError(f"{source}: studies.{name}.{key}: {what}")

        scene = Path(s["scene"]) if Path(s["scene"]).is_absolute() else Path(root) / s["scene"]
        if not scene.is_file():
            fail("scene", f"no such scene file {scene}")
        cdp = s["coarse"]["dp"]
        for i, dp in enumerate(s["fine"]["dp"]):
            if s["chain"] and s["refine"] and dp >= cdp:
                fail(f"fine.dp[{i}]", f"{dp:g} is not finer than the coarse dp {cdp:g} (refine: true)")
        prev = cdp
        for i, dp in enumerate(s["ladder"]):
            if dp >= prev:
                fail(f"ladder[{i}]", f"{dp:g} is not finer than the level before it ({prev:g})")
            prev = dp
        every = [cdp, *s["fine"]["dp"], *s["ladder"]]
        tags = {dp_tag(d): d for d in every}
        if len(tags) != len(set(every)):
            fail("fine.dp", "two spacings give the same path tag")
        out[name] = dict(
            s, scene_path=str(scene), scene_name=scene.stem, tags=tags, variant_set={v["name"]: v["set"] for v in s["variants"]}
        )
    return out
