# Local runs: snakemake --workflow-profile workflow/profiles/default
cores: 2                  # this machine's cores; each simulation takes config `threads` of them
rerun-incomplete: true    # a killed job's outputs are rebuilt, never trusted
printshellcmds: true      # show what runs
keep-going: false         # stop at the first failed job
