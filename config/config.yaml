# kat default configuration: the reduced-scale study run by `snakemake --cores 2 all`.
# Every key is documented in workflow/schemas/config.schema.yaml.

tasks: [3v2, 4v3, 5v3, 5v4, 6v4, 6v5]

# Simulator parameters (kat.sim.SimParams); anything left out takes its default (docs/simulator.md).
sim:
  turnover_cycles: 4
  max_cycles: 4500
  player_noise: true
  noise_shape: square
  bev_values: thesis

# Fixed keeper policies played in every task, for orientation next to the learned ones.
baselines:
  policies: [hold, random, handcoded]
  episodes: 1000
  seed: 0
