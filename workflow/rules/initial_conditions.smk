# Initial conditions at each fine dp from the coarse run's last (steady) snapshot ({remap} ic),
# and at each level of a ladder from the level before ({remap} ladder_ic).


rule initial_conditions:
    input:
        scene=lambda w: STUDIES[w.study]["scene_path"],
        source=source_state,
    output:
        state=run_file("state.nc", "{remap}"),
        monitors=run_file("monitors.nc", "{remap}"),
        picture=report(
            run_file("state.png", "{remap}"),
            caption="../report/initial_conditions.rst",
            category="Initial conditions",
            subcategory="{study}",
            labels={"dp": "{dp}", "variant": "{variant}"},
        ),
    log:
        at_stage(LOG, "{remap}"),
    benchmark:
        at_stage(BENCHMARK, "{remap}")
    threads: config["threads"]
    resources:
        **job_resources(),
    params:
        dp=dp_of,
        overrides=lambda w: ic_overrides(job_of(w)),
        init_from=lambda w: STUDIES[w.study]["init_from"],
    message:
        "initial conditions ({wildcards.remap}) of {wildcards.study} at {wildcards.dp} ({wildcards.variant}) [{threads} threads, {resources.mem_mb} MB, {resources.runtime} min]"
    script:
        "../scripts/initial_conditions.py"
