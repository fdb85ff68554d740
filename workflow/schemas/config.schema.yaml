$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  kat workflow configuration. Every key is documented here; kat.validation.validate_config checks the
  same rules first (the Snakefile calls it before this schema) and reports every problem at once, each
  as "key: value — what is allowed". Rules the schema cannot express are checked there only: tasks need
  K >= 3 keepers, T >= 2 takers and K + T <= 16; target tasks must be larger than the source; numbers
  must be finite; ne.max_species x ne.max_species_size must hold ne.pop_size; ne.novelty_k must be below
  ne.pop_size (when a novelty variant runs); ne.weight_min < ne.weight_max; ne.archive_add <=
  ne.archive_size; a td.block that is set must not exceed td.source_episodes or td.target_episodes.
type: object
additionalProperties: false
required: [tasks, study, sim, baselines]
properties:
  tasks:
    description: keepaway tasks of the baseline policies, written KvT (K >= 3 keepers, T >= 2 takers)
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string, pattern: "^[0-9]+v[0-9]+$"}
  study:
    description: which cells the study runs
    type: object
    additionalProperties: false
    required: [target_tasks]
    properties:
      source_task:
        description: the source task (3v2 in the thesis); default 3v2
        type: string
        pattern: "^[0-9]+v[0-9]+$"
      target_tasks:
        description: target tasks; each larger than the source (at least its keepers and takers), not the source
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[0-9]+v[0-9]+$"}
      seeds:
        description: runs per cell, as a count (seeds 0..n-1) or a list of distinct seeds; default 1
        oneOf:
          - {type: integer, minimum: 1}
          - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
      ne_methods:
        description: NE methods; default all; an empty list means a study without NE runs
        type: array
        minItems: 0
        uniqueItems: true
        items: {enum: [neat, hyperneat]}
      ne_variants:
        description: NE search variants; default all; an empty list means a study without NE runs
        type: array
        minItems: 0
        uniqueItems: true
        items: {enum: [os, ns, ons, gns, ogn]}
      td_algorithms:
        description: TD algorithms; default all; an empty list means a study without TD runs
        type: array
        minItems: 0
        uniqueItems: true
        items: {enum: [sarsa, q]}
  ne:
    description: >-
      neuro-evolution settings, the fields of kat.ne.settings.NESettings (Table 4.4 defaults; every key,
      its meaning and its source are listed in docs/fidelity.md); omitted keys take their defaults
    type: object
    additionalProperties: false
    properties:
      pop_size: {type: integer, minimum: 2, description: default 150}
      trials: {type: integer, minimum: 1, description: default 30}
      source_generations: {type: integer, minimum: 1, description: default 30}
      target_generations: {type: integer, minimum: 1, description: default 100}
      weight_mutate_rate: {type: number, minimum: 0, maximum: 1, description: default 0.05}
      weight_mutate_power: {type: number, exclusiveMinimum: 0, description: default 0.5}
      weight_replace_rate: {type: number, minimum: 0, maximum: 1, description: default 0.01}
      weight_min: {type: number, description: default -5.0}
      weight_max: {type: number, description: default 5.0}
      bias_mutate_rate: {type: number, minimum: 0, maximum: 1, description: default 0.05}
      conn_add_prob: {type: number, minimum: 0, maximum: 1, description: default 0.1}
      node_add_prob: {type: number, minimum: 0, maximum: 1, description: default 0.05}
      neat_mutation:
        enum: [per_gene, per_offspring]
        description: "default 'per_gene'; how NEAT children are mutated (kat.ne.mutation)"
      cppn_mutation:
        enum: [per_gene, per_offspring]
        description: "default 'per_offspring' (the released HyperNEAT pack); how CPPN children are mutated"
      offspring_weight_prob: {type: number, minimum: 0, maximum: 1, description: default 0.8 (per_offspring roulette share of the weight mutation)}
      asexual_prob: {type: number, minimum: 0, maximum: 1, description: default 0.75 (per_offspring clone-and-mutate share)}
      offspring_weight_scale: {type: number, exclusiveMinimum: 0, description: default 1.0 (multiplies the released weight-mutation steps)}
      cppn_conn_add_prob: {type: number, minimum: 0, maximum: 1, description: default 0.15 (per_offspring CPPNs)}
      cppn_conn_delete_prob: {type: number, minimum: 0, maximum: 1, description: default 0.05 (per_offspring CPPNs)}
      cppn_weight_init: {enum: [gaussian, uniform], description: "default 'gaussian' N(0, 1); 'uniform' U(-5, 5) as released"}
      cppn_leo_seed: {type: boolean, description: seed from-scratch CPPNs with the LEO locality seed; default true}
      survival_threshold: {type: number, minimum: 0, maximum: 1, description: default 0.2}
      elitism: {type: integer, minimum: 0, description: default 1}
      compatibility_threshold: {type: number, exclusiveMinimum: 0, description: default 3.0}
      compatibility_disjoint_coefficient: {type: number, minimum: 0, description: default 1.0}
      compatibility_weight_coefficient: {type: number, minimum: 0, description: default 0.4}
      max_species: {type: integer, minimum: 1, description: default 10}
      max_species_size: {type: integer, minimum: 1, description: default 30}
      threshold_step: {type: number, exclusiveMinimum: 0, description: default 0.3}
      threshold_min: {type: number, exclusiveMinimum: 0, description: default 0.3}
      max_stagnation: {type: integer, minimum: 1, description: default 15}
      prune_after: {type: integer, minimum: 1, description: default 10}
      prune_generations: {type: integer, minimum: 1, description: default 5}
      prune_conn_delete_prob: {type: number, minimum: 0, maximum: 1, description: default 0.3}
      prune_node_delete_prob: {type: number, minimum: 0, maximum: 1, description: default 0.1}
      neat_inputs: {enum: [fixed13, full], description: "default 'fixed13'"}
      neat_activation:
        description: "default 'sigmoid'; the NEAT network's activation (kat.policies.activations.NAMES)"
        enum: [sigmoid, tanh, sin, gauss, relu, identity, clamped, abs, thesis_identity, thesis_gauss,
               bipolar_sigmoid, thesis_abs, sine]
      novelty_k: {type: integer, minimum: 1, description: default 15}
      archive_size: {type: integer, minimum: 1, description: default 1000}
      archive_add: {type: integer, minimum: 0, description: default 10}
      novelty_threshold: {type: number, exclusiveMinimum: 0, description: default 0.03}
      rho: {type: number, minimum: 0, maximum: 1, description: default 0.6}
      gns_c1: {type: number, minimum: 0, description: default 1.0}
      gns_c2: {type: number, minimum: 0, description: default 1.0}
      gns_c3: {type: number, minimum: 0, description: default 0.4}
      passes_max: {type: number, exclusiveMinimum: 0, description: default 20.0}
      normaliser_seconds: {type: number, exclusiveMinimum: 0, description: default 18.0}
  td:
    description: >-
      TD settings, the fields of kat.td.config.TDConfig (Table 5.4 defaults) plus source_episodes and
      target_episodes; omitted keys take their defaults
    type: object
    additionalProperties: false
    properties:
      algorithm: {enum: [sarsa, q], description: "default 'sarsa'"}
      alpha: {type: number, exclusiveMinimum: 0, maximum: 1, description: default 0.125}
      gamma: {type: number, minimum: 0, maximum: 1, description: default 0.85}
      lam: {type: number, minimum: 0, maximum: 1, description: default 0.0}
      epsilon: {type: [number, "null"], minimum: 0, maximum: 1, description: default null}
      min_trace: {type: number, minimum: 0, exclusiveMaximum: 1, description: default 0.01}
      terminal_reward: {enum: [elapsed, negated], description: "default 'elapsed'"}
      n_tilings: {type: integer, minimum: 1, description: default 32}
      distance_width: {type: number, exclusiveMinimum: 0, description: default 3.0}
      angle_width: {type: number, exclusiveMinimum: 0, description: default 10.0}
      centre_range: {type: number, exclusiveMinimum: 0, description: default 14.14}
      pair_range: {type: number, exclusiveMinimum: 0, description: default 28.28}
      angle_range: {type: number, exclusiveMinimum: 0, description: default 180.0}
      block: {type: integer, minimum: 1, description: default 150}
      norm_seconds: {type: number, exclusiveMinimum: 0, description: default 18.0}
      source_episodes: {type: integer, minimum: 1, description: learning episodes in the source task; default 4500}
      target_episodes: {type: integer, minimum: 1, description: learning episodes in a target task; default 15000}
  sim:
    description: simulator parameters (kat.sim.SimParams); omitted keys take their defaults
    type: object
    additionalProperties: false
    properties:
      half_width: {type: number, exclusiveMinimum: 0, description: half the side of the square field (m); default 10.0}
      player_speed_max: {type: number, minimum: 0, description: default 1.05}
      player_accel_max: {type: number, minimum: 0, description: default 1.0}
      player_decay: {type: number, minimum: 0, exclusiveMaximum: 1, description: default 0.4}
      dash_power_rate: {type: number, minimum: 0, description: default 0.06}
      player_size: {type: number, minimum: 0, description: default 0.3}
      kickable_margin: {type: number, exclusiveMinimum: 0, description: default 0.7}
      inertia_moment: {type: number, minimum: 0, description: default 5.0}
      ball_size: {type: number, minimum: 0, description: default 0.085}
      ball_decay: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: default 0.94}
      ball_speed_max: {type: number, minimum: 0, description: default 3.0}
      ball_accel_max: {type: number, minimum: 0, description: default 2.7}
      kick_power_rate: {type: number, exclusiveMinimum: 0, description: default 0.027}
      max_power: {type: number, exclusiveMinimum: 0, description: default 100.0}
      ball_rand: {type: number, minimum: 0, description: ball movement noise; default 0.05}
      kick_rand: {type: number, minimum: 0, description: kick noise; default 0.1}
      player_rand: {type: number, minimum: 0, description: player movement noise (when player_noise); default 0.1}
      player_noise: {type: boolean, description: apply player movement noise (thesis text; the released code did not); default true}
      noise_shape: {enum: [square, disc], description: "movement noise uniform in the square (rcssserver) or the disc; default 'square'"}
      turnover_cycles: {type: integer, minimum: 1, description: cycles of taker control that end an episode; default 4}
      max_cycles: {type: integer, minimum: 1, description: episode cap (Table 4.4 iterations per trial); default 4500}
      turn_threshold_deg: {type: number, minimum: 0, maximum: 180, description: default 10.0}
      hold_tolerance: {type: number, minimum: 0, description: default 0.1}
      getopen_radius: {type: number, minimum: 0, description: default 1.5}
      cone_ratio: {type: number, minimum: 0, description: default 0.3}
      hold_danger: {type: number, minimum: 0, description: default 5.0}
      pass_end_speed: {type: number, minimum: 0, description: default 1.2}
      pass_lead_cycles: {type: integer, minimum: 0, description: default 3}
      mark_distance: {type: number, minimum: 0, description: default 4.0}
      mark_skip: {type: number, minimum: 0, description: default 3.0}
      horizon: {type: integer, minimum: 1, description: cycles of ball prediction for interception; default 32}
      bev_values: {enum: [thesis, released], description: "bird's-eye-view painting values; default 'thesis'"}
      regime: {enum: [text, released], description: "simulator behaviours: kat's own ('text') or those of the thesis's released simulator RoboCup# ('released', docs/fidelity.md; also defaults player_noise false, noise_shape disc, pass_lead_cycles 4, taker_start outside); default 'text'"}
      taker_start: {enum: [inside, outside], description: "takers start 0-3 m inside the field's fourth corner, or outside it in x as the released code placed them; default 'inside' ('outside' under regime released)"}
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
  checkpoints:
    description: >-
      how often long runs save a checkpoint they can resume from after an interruption (optional; a
      missing key takes its default)
    type: object
    additionalProperties: false
    properties:
      ne_every:
        description: generations between NE run checkpoints; 0 = never
        type: integer
        minimum: 0
        default: 5
      td_every:
        description: episode blocks between TD run checkpoints; 0 = never
        type: integer
        minimum: 0
        default: 10
