# Simulations, one rule for every stage: the coarse run to steady state, the fine restart from
# the initial conditions, each level of a ladder from its own, and the direct fine run from rest
# (the baseline the chain saves time against).


rule simulate:
    input:
        scene=lambda w: STUDIES[w.study]["scene_path"],
        initial=initial_state,
    output:
        state=run_file("state.nc"),
        monitors=run_file("monitors.nc"),
    log:
        LOG,
    benchmark:
        BENCHMARK
    priority: run_priority
    threads: config["threads"]
    resources:
        **job_resources(),
        **gpu_resources(),
    params:
        dp=dp_of,
        overrides=lambda w: overrides(job_of(w)),
        gpus=lambda w, resources: f", {resources.gpu} GPU" if resources.get("gpu") else "",
    message:
        "{wildcards.stage} run of {wildcards.study} at {wildcards.dp} ({wildcards.variant}) [{threads} threads, {resources.mem_mb} MB, {resources.runtime} min{params.gpus}]"
    script:
        "../scripts/run.py"
