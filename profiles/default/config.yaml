# Local runs: loaded by snakemake on its own (profiles/default next to the Snakefile)
cores: 2                  # this machine's cores; each simulation takes config `threads` of them
rerun-incomplete: true    # a killed job's outputs are rebuilt, never trusted
printshellcmds: true      # show what runs
keep-going: false         # stop at the first failed job
