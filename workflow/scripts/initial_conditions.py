"""Snakemake adaptor: initial conditions at the fine dp from the last snapshot of the run before
(coarse, or a ladder's level), through the command line (`sphcore init-from`) with the study's
init_from options."""

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from sphcore.cli import main  # noqa: E402

sm = snakemake  # noqa: F821
opts = sm.params.init_from
args = ["init-from", sm.input.source, "--scene", sm.input.scene, "--out", sm.output.state, "--dp", repr(sm.params.dp)]
args += ["--threads", str(sm.threads), "--kc-limit", repr(opts["kc_limit"])]
args += [a for o in sm.params.overrides for a in ("--set", o)]
args += [a for mk in opts["mkfluid"] or () for a in ("--mkfluid", str(mk))]
args += [a for name in opts["fields"] for a in ("--field", name)]
sys.exit(main(args))
