# Initial conditions at each fine dp from the coarse run's last (steady) snapshot.


rule initial_conditions:
    input:
        scene=lambda w: STUDIES[w.study]["scene_path"],
        coarse=lambda w: os.path.join(run_dir(w.study, STUDIES[w.study]["coarse"]["dp"], w.variant, "coarse"), "state.nc"),
    output:
        state="results/{study}/{scene}/{dp}/{variant}/ic/state.nc",
        monitors="results/{study}/{scene}/{dp}/{variant}/ic/monitors.nc",
        picture=report("results/{study}/{scene}/{dp}/{variant}/ic/state.png", caption="../report/initial_conditions.rst",
                       category="Initial conditions", subcategory="{study}", labels={"dp": "{dp}", "variant": "{variant}"}),
    params:
        dp=dp_of,
        overrides=lambda w: ic_overrides(w),
    threads: config["threads"]
    resources:
        **job_resources("initial_conditions"),
    log:
        "logs/initial_conditions/{study}/{scene}/{dp}/{variant}.log",
    benchmark:
        "benchmarks/initial_conditions/{study}/{scene}/{dp}/{variant}.tsv"
    message:
        "initial conditions of {wildcards.study} at {wildcards.dp} ({wildcards.variant}) from the coarse run [{threads} threads, {resources.mem_mb} MB, {resources.runtime} min]"
    script:
        "../scripts/initial_conditions.py"
