"""Snakemake adaptor: a study's cost table, coarse-to-fine saving and pictures (sphcore.study.tables)."""

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.study.tables import write_study  # noqa: E402

sm = snakemake  # noqa: F821
outputs = dict(sm.output.items())
if "timing" in sm.input.keys():
    outputs["timing"] = sm.input.timing
for row in write_study(sm.params.jobs, sm.params.study, outputs):
    print(row)
