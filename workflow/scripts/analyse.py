"""Snakemake adaptor: a study's cost table, coarse-to-fine saving and pictures."""
import math
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.analysis import plots  # noqa: E402
from sphcore.analysis.study import benchmark_seconds, chain_saving, run_record, write_tsv  # noqa: E402

sm = snakemake  # noqa: F821
study = sm.params.study
ref = study["reference"]
steady = study.get("steady") or {}
quantity = ref.get("quantity") or (steady.get("quantities") or ["kinetic_energy"])[0]
rows = {}
for stage, dp, variant, directory, bench in sm.params.runs:
    rec = {"study": sm.wildcards.study, "variant": variant, "stage": stage, "dp": dp}
    if stage == "ic":
        rec.update(benchmark_s=benchmark_seconds(bench), error=math.nan)
    else:
        rec.update(run_record(f"{directory}/state.nc", f"{directory}/monitors.nc", bench, ref,
                              steady.get("window", 0.2), quantity))
    rec["cost_s"] = rec["benchmark_s"] or rec.get("wall_s", 0.0)
    rows[(stage, dp, variant)] = rec
saving = chain_saving(rows, study["coarse"]["dp"], quantity)
write_tsv(sm.output.cost, list(rows.values()))
write_tsv(sm.output.saving, saving)
title = f"study {sm.wildcards.study}: {study['scene_name']}, reference {ref.get('kind', 'none')}"
plots.accuracy_vs_cost(list(rows.values()), saving, sm.output.accuracy, title)
series = [(f"{stage} dp {dp:g} ({variant})", f"{directory}/monitors.nc",
           rows[("coarse", study["coarse"]["dp"], variant)]["t_end"] if stage == "restart" else 0.0)
          for stage, dp, variant, directory, _ in sm.params.runs if stage != "ic"]
plots.monitors_over_time(series, quantity, sm.output.monitors, title)
for s in saving:
    print(s)
