# [beyond] item 2 (issue #27): the three searches beyond the thesis (aons, nslc, me) beside OS and ONS at the
# thesis's scale (Table 4.4's population, trials and 30 + 100 generations; the released regime, turnover
# 20), in 4v3, NEAT and HyperNEAT, with and without transfer, 10 seeds per cell; SARSA(λ) and Q(λ) for the
# claims that compare with TD. Its OS and ONS cells are config/thesis-targets.yaml's (same settings, seeds
# and cell paths): at a commit where they are bit-identical they can be copied rather than rerun.
#   kat estimate --config config/beyond.yaml --cores 2 --holds-from RESULTS
#   snakemake --cores 2 all --configfile config/beyond.yaml --rerun-incomplete
# 360 runs (NE: 100 source, 100 bt, 100 nt, of which OS and ONS are 120; TD: 20 source, 40 target).
tasks: [3v2, 4v3]

study:
  source_task: 3v2
  target_tasks: [4v3]
  seeds: 10
  ne_methods: [neat, hyperneat]
  ne_variants: [os, ons, aons, nslc, me]
  td_algorithms: [sarsa, q]

ne:                      # Table 4.4 (also the defaults of NESettings)
  pop_size: 150
  trials: 30
  source_generations: 30
  target_generations: 100
  max_species: 10
  max_species_size: 30

td:                      # §5.3/§5.4 run lengths
  source_episodes: 4500
  target_episodes: 15000

sim:                     # the study's regime (docs/fidelity.md)
  regime: released
  turnover_cycles: 20
  max_cycles: 4500
  player_noise: false
  noise_shape: disc
  bev_values: thesis

baselines:
  policies: [hold, random, handcoded]
  episodes: 1000
  seed: 0

checkpoints:
  ne_every: 10
  td_every: 10
