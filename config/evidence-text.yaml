# [beyond] item 3 (issue #27): the evidence study (config/evidence.yaml, the released regime at turnover 20)
# in kat's other simulator, the thesis text's regime at its own settings (player noise in a square,
# turnover 4 cycles, the takers starting inside; docs/fidelity.md). Everything else is evidence.yaml's:
#   snakemake --configfile config/evidence-text.yaml --cores 2 all
#   kat compare-claims released=<evidence results>/report/claims.csv text=results/report/claims.csv \
#       --out docs/results/regimes/claims_by_regime
tasks: [3v2, 4v3, 6v5]

study:
  source_task: 3v2
  target_tasks: [4v3, 6v5]
  seeds: 10
  ne_methods: [neat, hyperneat]
  ne_variants: [os, ns, ons, gns, ogn]
  td_algorithms: [sarsa, q]

ne:                      # Table 4.4's population, trials and species caps; fewer generations
  pop_size: 150
  trials: 30
  source_generations: 5
  target_generations: 4
  max_species: 10
  max_species_size: 30

td:                      # §5.3/§5.4 run lengths
  source_episodes: 4500
  target_episodes: 15000

sim:                     # the text regime's own values (kat.sim.params.SimParams's defaults)
  regime: text
  max_cycles: 4500

baselines:
  policies: [hold, random, handcoded]
  episodes: 1000
  seed: 0

checkpoints:
  ne_every: 5
  td_every: 10
