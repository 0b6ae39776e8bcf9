"""Snakemake adaptor: one sphcore run (coarse, direct, restart or a ladder's level) with the rule's
threads, on the study's device, through the command line (`sphcore run`), so that a study's run is a user's run."""

import sys
from pathlib import Path

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.cli import main  # noqa: E402
from sphcore.study.layout import STARTS_FROM  # noqa: E402

sm = snakemake  # noqa: F821
args = [
    "run",
    sm.input.scene,
    "--out",
    str(Path(sm.output.state).parent),
    "--dp",
    repr(sm.params.dp),
    "--threads",
    str(sm.threads),
    "--device",
    sm.config["device"],
    "--quiet",
]
args += [a for o in sm.params.overrides for a in ("--set", o)]
if sm.wildcards.stage in STARTS_FROM:
    args += ["--initial", sm.input.initial]
sys.exit(main(args))
