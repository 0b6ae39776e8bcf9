# Per study: the cost table (one row per run), the coarse-to-fine saving, and the plots.


rule analyse:
    input:
        states=lambda w: [os.path.join(r[3], "state.nc") for r in analysis_runs(w.study)],
        monitors=lambda w: [os.path.join(r[3], "monitors.nc") for r in analysis_runs(w.study)],
    output:
        cost=report("results/{study}/cost.tsv", caption="../report/cost.rst", category="Cost and accuracy",
                    subcategory="{study}"),
        saving=report("results/{study}/chain_saving.tsv", caption="../report/saving.rst",
                      category="Cost and accuracy", subcategory="{study}"),
        accuracy=report("results/{study}/accuracy_vs_cost.png", caption="../report/accuracy_vs_cost.rst",
                        category="Cost and accuracy", subcategory="{study}"),
        monitors=report("results/{study}/monitors.png", caption="../report/monitors.rst",
                        category="Transition to steady state", subcategory="{study}"),
    params:
        study=lambda w: STUDIES[w.study],
        runs=lambda w: analysis_runs(w.study),
    log:
        "logs/analyse/{study}.log",
    message:
        "cost and accuracy of study {wildcards.study}"
    script:
        "../scripts/analyse.py"
