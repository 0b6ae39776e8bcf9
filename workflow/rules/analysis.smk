# Per study: the cost table (one row per step), the coarse-to-fine saving and the plots, built
# by sphcore.study.tables from every step's outputs and benchmark (a missing one is an error).


rule time_steps:
    input:
        # after the study's runs, so that it loads their compiled kernels from numba's cache
        states=analysed(RUN, "state.nc"),
    output:
        timing=report(
            STEP_TIMING,
            caption="../report/step_timing.rst",
            category="Cost and accuracy",
            subcategory="{study}",
        ),
    log:
        "logs/time_steps/{study}.log",
    # every core, so that no other job shares the machine while it times; numba uses the
    # timing block's thread count (1 by default)
    threads: machine_threads
    params:
        study=lambda w: STUDIES[w.study],
    message:
        "one step's time of every variant of {wildcards.study}, alternated in one process [{threads} cores held]"
    script:
        "../scripts/time_steps.py"


localrules:
    analyse,  # seconds of tables and pictures: never a cluster job


rule analyse:
    input:
        unpack(timing_input),
        states=analysed(RUN, "state.nc"),
        monitors=analysed(RUN, "monitors.nc"),
        benchmarks=analysed(BENCHMARK),
    output:
        cost=report(
            "results/{study}/cost.tsv",
            caption="../report/cost.rst",
            category="Cost and accuracy",
            subcategory="{study}",
        ),
        saving=report(
            "results/{study}/chain_saving.tsv",
            caption="../report/saving.rst",
            category="Cost and accuracy",
            subcategory="{study}",
        ),
        convergence=report(
            "results/{study}/convergence.tsv",
            caption="../report/convergence.rst",
            category="Cost and accuracy",
            subcategory="{study}",
        ),
        options=report(
            "results/{study}/options.tsv",
            caption="../report/options.rst",
            category="Cost and accuracy",
            subcategory="{study}",
        ),
        accuracy=report(
            "results/{study}/accuracy_vs_cost.png",
            caption="../report/accuracy_vs_cost.rst",
            category="Cost and accuracy",
            subcategory="{study}",
        ),
        particles=report(
            "results/{study}/accuracy_vs_particles.png",
            caption="../report/accuracy_vs_particles.rst",
            category="Cost and accuracy",
            subcategory="{study}",
        ),
        monitors=report(
            "results/{study}/monitors.png",
            caption="../report/monitors.rst",
            category="Transition to steady state",
            subcategory="{study}",
        ),
    log:
        "logs/analyse/{study}.log",
    params:
        study=lambda w: STUDIES[w.study],
        jobs=lambda w: jobs_of(w.study),
    message:
        "cost and accuracy of study {wildcards.study}"
    script:
        "../scripts/analyse.py"
