$schema: "https://json-schema.org/draft/2020-12/schema"
description: kat workflow configuration
type: object
additionalProperties: false
properties:
  tasks:
    description: keepaway tasks, written KvT (K >= 3 keepers, T >= 2 takers)
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string, pattern: "^[0-9]+v[0-9]+$"}
  study:
    description: which cells the study runs
    type: object
    additionalProperties: false
    properties:
      source_task: {type: string, pattern: "^[0-9]+v[0-9]+$", description: the source task (3v2 in the thesis)}
      target_tasks:
        description: target tasks; each at least as large as the source
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[0-9]+v[0-9]+$"}
      seeds:
        description: runs per cell, as a count (seeds 0..n-1) or a list of distinct seeds
        oneOf:
          - {type: integer, minimum: 1}
          - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
      ne_methods: {type: array, uniqueItems: true, items: {enum: [neat, hyperneat]}}
      ne_variants: {type: array, uniqueItems: true, items: {enum: [os, ns, ons, gns, ogn]}}
      td_algorithms: {type: array, uniqueItems: true, items: {enum: [sarsa, q]}}
  ne:
    description: >-
      neuro-evolution settings, the fields of kat.ne.settings.NESettings (Table 4.4 defaults; every key,
      its meaning and its source are listed in docs/fidelity.md); unknown keys and out-of-range values are
      refused before any job starts
    type: object
    additionalProperties: false
    properties:
      pop_size: {type: integer, description: "default 150"}
      trials: {type: integer, description: "default 30"}
      source_generations: {type: integer, description: "default 30"}
      target_generations: {type: integer, description: "default 100"}
      weight_mutate_rate: {type: number, description: "default 0.05"}
      weight_mutate_power: {type: number, description: "default 0.5"}
      weight_replace_rate: {type: number, description: "default 0.01"}
      weight_min: {type: number, description: "default -5.0"}
      weight_max: {type: number, description: "default 5.0"}
      bias_mutate_rate: {type: number, description: "default 0.05"}
      conn_add_prob: {type: number, description: "default 0.1"}
      node_add_prob: {type: number, description: "default 0.05"}
      survival_threshold: {type: number, description: "default 0.2"}
      elitism: {type: integer, description: "default 1"}
      compatibility_threshold: {type: number, description: "default 3.0"}
      compatibility_disjoint_coefficient: {type: number, description: "default 1.0"}
      compatibility_weight_coefficient: {type: number, description: "default 0.4"}
      max_species: {type: integer, description: "default 10"}
      max_species_size: {type: integer, description: "default 30"}
      threshold_step: {type: number, description: "default 0.3"}
      threshold_min: {type: number, description: "default 0.3"}
      max_stagnation: {type: integer, description: "default 15"}
      prune_after: {type: integer, description: "default 10"}
      prune_generations: {type: integer, description: "default 5"}
      prune_conn_delete_prob: {type: number, description: "default 0.3"}
      prune_node_delete_prob: {type: number, description: "default 0.1"}
      neat_inputs: {type: string, description: "default 'fixed13'"}
      neat_activation: {type: string, description: "default 'sigmoid'"}
      novelty_k: {type: integer, description: "default 15"}
      archive_size: {type: integer, description: "default 1000"}
      archive_add: {type: integer, description: "default 10"}
      novelty_threshold: {type: number, description: "default 0.03"}
      rho: {type: number, description: "default 0.6"}
      gns_c1: {type: number, description: "default 1.0"}
      gns_c2: {type: number, description: "default 1.0"}
      gns_c3: {type: number, description: "default 0.4"}
      passes_max: {type: number, description: "default 20.0"}
      normaliser_seconds: {type: number, description: "default 18.0"}
  td:
    description: >-
      TD settings, the fields of kat.td.config.TDConfig (Table 5.4 defaults) plus source_episodes and
      target_episodes; unknown keys and out-of-range values are refused before any job starts
    type: object
    additionalProperties: false
    properties:
      algorithm: {type: string, description: "default 'sarsa'"}
      alpha: {type: number, description: "default 0.125"}
      gamma: {type: number, description: "default 0.85"}
      lam: {type: number, description: "default 0.0"}
      epsilon: {type: [number, "null"], description: "default None"}
      min_trace: {type: number, description: "default 0.01"}
      terminal_reward: {type: string, description: "default 'elapsed'"}
      n_tilings: {type: integer, description: "default 32"}
      distance_width: {type: number, description: "default 3.0"}
      angle_width: {type: number, description: "default 10.0"}
      centre_range: {type: number, description: "default 14.14"}
      pair_range: {type: number, description: "default 28.28"}
      angle_range: {type: number, description: "default 180.0"}
      block: {type: integer, description: "default 150"}
      norm_seconds: {type: number, description: "default 18.0"}
      source_episodes: {type: integer, minimum: 1, description: learning episodes in the source task}
      target_episodes: {type: integer, minimum: 1, description: learning episodes in a target task}
  sim:
    description: simulator parameters (kat.sim.SimParams); omitted keys take their defaults
    type: object
    additionalProperties: false
    properties:
      half_width: {type: number, exclusiveMinimum: 0, description: half the side of the square field (m)}
      player_speed_max: {type: number, minimum: 0}
      player_accel_max: {type: number, minimum: 0}
      player_decay: {type: number, minimum: 0, exclusiveMaximum: 1}
      dash_power_rate: {type: number, minimum: 0}
      player_size: {type: number, minimum: 0}
      kickable_margin: {type: number, exclusiveMinimum: 0}
      inertia_moment: {type: number, minimum: 0}
      ball_size: {type: number, minimum: 0}
      ball_decay: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      ball_speed_max: {type: number, minimum: 0}
      ball_accel_max: {type: number, minimum: 0}
      kick_power_rate: {type: number, exclusiveMinimum: 0}
      max_power: {type: number, exclusiveMinimum: 0}
      ball_rand: {type: number, minimum: 0, description: ball movement noise}
      kick_rand: {type: number, minimum: 0, description: kick noise}
      player_rand: {type: number, minimum: 0, description: player movement noise (when player_noise)}
      player_noise: {type: boolean, description: apply player movement noise (thesis text; the released code did not)}
      noise_shape: {enum: [square, disc], description: movement noise uniform in the square (rcssserver) or the disc}
      turnover_cycles: {type: integer, minimum: 1, description: cycles of taker control that end an episode}
      max_cycles: {type: integer, minimum: 1, description: episode cap (Table 4.4 iterations per trial)}
      turn_threshold_deg: {type: number, minimum: 0, maximum: 180}
      hold_tolerance: {type: number, minimum: 0}
      getopen_radius: {type: number, minimum: 0}
      cone_ratio: {type: number, minimum: 0}
      hold_danger: {type: number, minimum: 0}
      pass_end_speed: {type: number, minimum: 0}
      pass_lead_cycles: {type: integer, minimum: 0}
      mark_distance: {type: number, minimum: 0}
      mark_skip: {type: number, minimum: 0}
      horizon: {type: integer, minimum: 1, description: cycles of ball prediction for interception}
      bev_values: {enum: [thesis, released], description: bird's-eye-view painting values}
  baselines:
    description: fixed keeper policies evaluated in every task
    type: object
    additionalProperties: false
    required: [policies, episodes, seed]
    properties:
      policies:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [hold, random, handcoded]}
      episodes: {type: integer, minimum: 1}
      seed: {type: integer, minimum: 0}
required: [tasks, sim, baselines, study]
