# Laptop defaults, used automatically for the top-level Snakefile (`snakemake all`).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-triggers: [mtime, params, input, software-env, code]
