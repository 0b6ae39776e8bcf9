"""Snakemake adaptor: initial conditions at the fine dp from the last snapshot of the run before (coarse, or a ladder's level)."""

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.config.scene import load_scene  # noqa: E402
from sphcore.core.jit import set_threads  # noqa: E402
from sphcore.remap.init_from import remap, write_initial_state  # noqa: E402
from sphcore.remap.source import read_source  # noqa: E402

sm = snakemake  # noqa: F821
set_threads(sm.threads)
scene = load_scene(sm.input.scene, sm.params.overrides, sm.params.dp)
ic = remap(read_source(sm.input.source), scene)
write_initial_state(ic, scene, sm.output.state, picture=True)
print(ic.report)
