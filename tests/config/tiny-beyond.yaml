# The three searches beyond the thesis (issue #27) beside ONS at toy scale, for the workflow test: every
# table, figure and the claims report carry their rows, marked beyond the thesis.
tasks: [3v2]
study:
  source_task: 3v2
  target_tasks: [4v3]
  seeds: 1
  ne_methods: [neat, hyperneat]
  ne_variants: [ons, aons, nslc, me]
  td_algorithms: [q]
# aons_patience 1 moves rho every generation; a 4^3 grid lets MAP-Elites' archive fill and change hands
ne: {pop_size: 8, trials: 2, source_generations: 2, target_generations: 2, max_species: 4, max_species_size: 4,
     novelty_k: 7, aons_patience: 1, me_cells_per_dim: 4}
td: {source_episodes: 30, target_episodes: 60, block: 15}
sim: {max_cycles: 300}
baselines: {policies: [hold], episodes: 10, seed: 0}
