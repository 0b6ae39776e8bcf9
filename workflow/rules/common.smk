# Config validation, study bookkeeping and path helpers shared by the rules.
import json
import os
from functools import lru_cache
from pathlib import Path
from types import SimpleNamespace

from snakemake.utils import validate


validate(config, schema="../schemas/config.schema.yaml")

ROOT = Path(workflow.basedir)


def _config_error(study, key, what):
    raise ValueError(f"config: studies.{study}.{key}: {what}")


def dp_tag(dp):
    """'dp0p02' for 0.02, 'dp2p5em05' for 2.5e-05: path-safe and unambiguous."""
    tag = f"{dp:g}".replace(".", "p").replace("-", "m").replace("+", "")
    return f"dp{tag}"


STUDIES = {}
for _name, _s in config["studies"].items():
    _scene = Path(_s["scene"]) if Path(_s["scene"]).is_absolute() else ROOT / _s["scene"]
    if not _scene.is_file():
        _config_error(_name, "scene", f"no such scene file {_scene}")
    _cdp = _s["coarse"]["dp"]
    for _i, _dp in enumerate(_s["fine"]["dp"]):
        if _s["chain"] and _s["refine"] and _dp >= _cdp:
            _config_error(_name, f"fine.dp[{_i}]", f"{_dp:g} is not finer than the coarse dp {_cdp:g} (refine: true)")
    _all_dp = [_cdp, *_s["fine"]["dp"]]
    _tags = {dp_tag(d): d for d in _all_dp}
    if len(_tags) != len(set(_all_dp)):
        _config_error(_name, "fine.dp", "two spacings give the same path tag")
    STUDIES[_name] = dict(_s, scene_path=str(_scene), scene_name=_scene.stem, tags=_tags,
                          variant_set={v["name"]: v.get("set", []) for v in _s["variants"]})


def study_dir(w):
    return f"results/{w.study}/{STUDIES[w.study]['scene_name']}"


def run_dir(study, dp, variant, stage):
    s = STUDIES[study]
    return f"results/{study}/{s['scene_name']}/{dp_tag(dp)}/{variant}/{stage}"


def ic_overrides(w):
    """Scene overrides of the initial conditions: the study's and the variant's."""
    s = STUDIES[w.study]
    return list(s["set"]) + list(s["variant_set"][w.variant]) + [f"output.vtk={str(config['vtk']).lower()}"]


def overrides(w, stage):
    """Scene overrides of a run: the study's, the variant's, its tmax, steady block, outputs."""
    s = STUDIES[w.study]
    # the restart continues the coarse run's clock: it runs restart_tmax seconds from there
    end = {"coarse": f"time.tmax={s['coarse']['tmax']}", "restart": f"time.duration={s['fine']['restart_tmax']}",
           "direct": f"time.tmax={s['fine']['direct_tmax']}"}[stage]
    out = ic_overrides(w) + [end]
    if "steady" in s and stage != "restart":
        out.append(f"steady={json.dumps(s['steady'])}")
    return out


def dp_of(w):
    """The dp [m] of a run from its path tag."""
    return STUDIES[w.study]["tags"][w.dp]


@lru_cache(maxsize=None)
def _estimate(study, dp, variant, stage):
    """sphcore.estimate of one job (built once per job while the DAG is made)."""
    from sphcore.estimate import estimate
    from sphcore.scene import load_scene

    w = SimpleNamespace(study=study, dp=dp, variant=variant)
    s = STUDIES[study]
    if stage == "initial_conditions":  # the target particles; no time stepping
        return estimate(load_scene(s["scene_path"], ic_overrides(w), dp_of(w)), tmax=0.0)
    return estimate(load_scene(s["scene_path"], overrides(w, stage), dp_of(w)))


def job_resources(stage):
    """Rule resources estimated from the scene at the job's dp, doubled on each retry."""
    from sphcore.estimate import job_resources as sized

    def pick(k):
        return lambda w, attempt: sized(_estimate(w.study, w.dp, w.variant, stage), config["threads"],
                                        config["resources"], attempt)[k]
    return {"mem_mb": pick(0), "runtime": pick(1)}


def runs_of(study):
    """(dp, variant, stage) of every simulation of a study."""
    s = STUDIES[study]
    out = []
    for v in s["variant_set"]:
        if s["chain"]:
            out.append((s["coarse"]["dp"], v, "coarse"))
        for dp in s["fine"]["dp"]:
            out.append((dp, v, "direct"))
            if s["chain"]:
                out.append((dp, v, "restart"))
    return out


def analysis_runs(study):
    """(stage, dp, variant, run directory, benchmark file) of every step the analysis joins."""
    s = STUDIES[study]
    out = []
    for dp, variant, stage in runs_of(study):
        out.append((stage, dp, variant, run_dir(study, dp, variant, stage),
                    f"benchmarks/{stage}/{study}/{s['scene_name']}/{dp_tag(dp)}/{variant}.tsv"))
        if stage == "restart":
            out.append(("ic", dp, variant, run_dir(study, dp, variant, "ic"),
                        f"benchmarks/initial_conditions/{study}/{s['scene_name']}/{dp_tag(dp)}/{variant}.tsv"))
    return out


def all_targets():
    out = []
    for name in STUDIES:
        out += [f"results/{name}/cost.tsv", f"results/{name}/accuracy_vs_cost.png", f"results/{name}/monitors.png",
                f"results/{name}/chain_saving.tsv"]
    return out


wildcard_constraints:
    study="[A-Za-z0-9_-]+",
    variant="[A-Za-z0-9_.-]+",
    dp="dp[0-9a-z]+",
