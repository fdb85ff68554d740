# kat default configuration: a reduced-scale study of every cell, run by `snakemake --cores 2 all`.
# The thesis's full scale is config/thesis.yaml. Keys: workflow/schemas/config.schema.yaml.

tasks: [3v2, 4v3, 5v3, 5v4, 6v4, 6v5]

study:
  source_task: 3v2
  target_tasks: [4v3, 5v3, 5v4, 6v4, 6v5]
  seeds: 5                       # runs per cell (seeds 0..4)
  ne_methods: [neat, hyperneat]
  ne_variants: [os, ns, ons, gns, ogn]
  td_algorithms: [sarsa, q]

# kat.ne.settings.NESettings; omitted keys take the thesis's values (Table 4.4)
ne:
  pop_size: 16
  trials: 5
  source_generations: 4
  target_generations: 8
  max_species: 4                 # with 16 genomes; the thesis caps 150 at 10 species of at most 30
  max_species_size: 8

# kat.td.config.TDConfig (Table 5.4) plus the run lengths
td:
  source_episodes: 450
  target_episodes: 1200

# Simulator parameters (kat.sim.SimParams); anything left out takes its default (docs/simulator.md).
sim:
  # The thesis's numbers come from its released simulator, RoboCup#: the released regime follows its
  # behaviours (docs/fidelity.md, "The released regime"); `regime: text` is kat's own simulator.
  # One turnover for every method: 20 cycles, the released NEAT and RL programs' value (the HyperNEAT
  # program used 5: `turnover_cycles: 5`); the choice and its evidence are in docs/fidelity.md.
  regime: released
  turnover_cycles: 20
  max_cycles: 4500
  player_noise: false
  noise_shape: disc
  bev_values: thesis

# Fixed keeper policies played in every task, for orientation next to the learned ones.
baselines:
  policies: [hold, random, handcoded]
  episodes: 1000
  seed: 0

# How often runs save a checkpoint to resume from after an interruption (0 = never).
checkpoints:
  ne_every: 5                    # generations between NE checkpoints
  td_every: 10                   # episode blocks between TD checkpoints
