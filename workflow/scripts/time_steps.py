"""Snakemake adaptor: one step's time of every variant of a study at each fine dp, alternated in
one process (sphcore.study.timing), with the simulations' thread count."""

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.core.jit import set_threads  # noqa: E402
from sphcore.study.tables import write_tsv  # noqa: E402
from sphcore.study.timing import time_variants  # noqa: E402

sm = snakemake  # noqa: F821
set_threads(sm.params.sim_threads)
s = sm.params.study
variants = {v["name"]: v["set"] for v in s["variants"]}
rows = time_variants(s["scene_path"], s["set"], variants, s["fine"]["dp"], s["timing"]["steps"], s["timing"]["rounds"])
for r in rows:
    print(r)
write_tsv(sm.output.timing, rows)
