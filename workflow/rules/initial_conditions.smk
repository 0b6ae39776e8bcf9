# Initial conditions at each fine dp from the coarse run's last (steady) snapshot.


rule initial_conditions:
    input:
        scene=lambda w: STUDIES[w.study]["scene_path"],
        coarse=lambda w: fill(rules.simulate.output.state, job_of(w, "coarse")._replace(dp=STUDIES[w.study]["coarse"]["dp"])),
    output:
        state=run_file("state.nc", "ic"),
        monitors=run_file("monitors.nc", "ic"),
        picture=report(
            run_file("state.png", "ic"),
            caption="../report/initial_conditions.rst",
            category="Initial conditions",
            subcategory="{study}",
            labels={"dp": "{dp}", "variant": "{variant}"},
        ),
    log:
        at_stage(LOG, "ic"),
    benchmark:
        at_stage(BENCHMARK, "ic")
    threads: config["threads"]
    resources:
        **job_resources("ic"),
    params:
        dp=dp_of,
        overrides=lambda w: ic_overrides(job_of(w, "ic")),
    message:
        "initial conditions of {wildcards.study} at {wildcards.dp} ({wildcards.variant}) from the coarse run [{threads} threads, {resources.mem_mb} MB, {resources.runtime} min]"
    script:
        "../scripts/initial_conditions.py"
