# Simulations: the coarse run to steady state, the fine restart from the initial conditions,
# and the direct fine run from rest (the baseline the chain saves time against).


rule coarse:
    input:
        scene=lambda w: STUDIES[w.study]["scene_path"],
    output:
        state="results/{study}/{scene}/{dp}/{variant}/coarse/state.nc",
        monitors="results/{study}/{scene}/{dp}/{variant}/coarse/monitors.nc",
    params:
        dp=dp_of,
        overrides=lambda w: overrides(w, "coarse"),
    threads: config["threads"]
    resources:
        **job_resources("coarse"),
    log:
        "logs/coarse/{study}/{scene}/{dp}/{variant}.log",
    benchmark:
        "benchmarks/coarse/{study}/{scene}/{dp}/{variant}.tsv"
    message:
        "coarse run of {wildcards.study} at {wildcards.dp} ({wildcards.variant}) until steady state [{threads} threads, {resources.mem_mb} MB, {resources.runtime} min]"
    script:
        "../scripts/run.py"


rule direct:
    input:
        scene=lambda w: STUDIES[w.study]["scene_path"],
    output:
        state="results/{study}/{scene}/{dp}/{variant}/direct/state.nc",
        monitors="results/{study}/{scene}/{dp}/{variant}/direct/monitors.nc",
    params:
        dp=dp_of,
        overrides=lambda w: overrides(w, "direct"),
    threads: config["threads"]
    resources:
        **job_resources("direct"),
    log:
        "logs/direct/{study}/{scene}/{dp}/{variant}.log",
    benchmark:
        "benchmarks/direct/{study}/{scene}/{dp}/{variant}.tsv"
    message:
        "direct fine run of {wildcards.study} at {wildcards.dp} ({wildcards.variant}) from rest [{threads} threads, {resources.mem_mb} MB, {resources.runtime} min]"
    script:
        "../scripts/run.py"


rule restart:
    input:
        scene=lambda w: STUDIES[w.study]["scene_path"],
        initial="results/{study}/{scene}/{dp}/{variant}/ic/state.nc",
    output:
        state="results/{study}/{scene}/{dp}/{variant}/restart/state.nc",
        monitors="results/{study}/{scene}/{dp}/{variant}/restart/monitors.nc",
    params:
        dp=dp_of,
        overrides=lambda w: overrides(w, "restart"),
    threads: config["threads"]
    resources:
        **job_resources("restart"),
    log:
        "logs/restart/{study}/{scene}/{dp}/{variant}.log",
    benchmark:
        "benchmarks/restart/{study}/{scene}/{dp}/{variant}.tsv"
    message:
        "fine restart of {wildcards.study} at {wildcards.dp} ({wildcards.variant}) from the coarse state [{threads} threads, {resources.mem_mb} MB, {resources.runtime} min]"
    script:
        "../scripts/run.py"
