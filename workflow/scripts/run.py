"""Snakemake adaptor: one sphcore run (coarse, direct, restart or a ladder's level) with the rule's threads."""

import sys
from pathlib import Path

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.config.scene import load_scene  # noqa: E402
from sphcore.core.jit import set_threads  # noqa: E402
from sphcore.run.loop import Run  # noqa: E402
from sphcore.study.layout import STARTS_FROM  # noqa: E402

sm = snakemake  # noqa: F821
set_threads(sm.threads)
scene = load_scene(sm.input.scene, sm.params.overrides, sm.params.dp)
out = Path(sm.output.state).parent
if sm.wildcards.stage in STARTS_FROM:
    run = Run.from_initial(scene, sm.input.initial, out)
else:
    run = Run(scene, out)
print(run.run().text())
