# The whole DAG at toy scale, for tests and CI (statistics are meaningless at this size).
tasks: [3v2]
study:
  source_task: 3v2
  target_tasks: [4v3]
  seeds: 2
  ne_methods: [neat, hyperneat]
  ne_variants: [os, ons]
  td_algorithms: [sarsa, q]
# novelty_k below pop_size: the k nearest neighbours are among the other 7 genomes (and the archive)
ne: {pop_size: 8, trials: 2, source_generations: 2, target_generations: 2, max_species: 4, max_species_size: 4,
     novelty_k: 7}
td: {source_episodes: 30, target_episodes: 60, block: 15}
sim: {max_cycles: 300}
baselines: {policies: [hold, handcoded], episodes: 20, seed: 0}
