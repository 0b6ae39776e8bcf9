"""Snakemake adaptor: one step's time of every variant of a study at each dp of its routes,
alternated in one process (sphcore.study.timing), at the timing block's thread count."""

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.core.jit import set_threads  # noqa: E402
from sphcore.study.tables import write_tsv  # noqa: E402
from sphcore.study.timing import time_variants  # noqa: E402

sm = snakemake  # noqa: F821
s = sm.params.study
set_threads(s["timing"]["threads"])
variants = {v["name"]: v["set"] for v in s["variants"]}
# every dp a route runs at (the fine ones; the coarse one and the ladder's with a chain or a ladder), so that
# chain_saving.tsv can cost each run's work at its own dp's rate
dps = sorted({*s["fine"]["dp"], *((s["coarse"]["dp"], *s["ladder"]) if s["chain"] or s["ladder"] else ())}, reverse=True)
rows = time_variants(s["scene_path"], s["set"], variants, dps, s["timing"]["steps"], s["timing"]["rounds"])
for r in rows:
    print(r)
write_tsv(sm.output.timing, rows)
