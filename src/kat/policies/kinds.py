"""Policy kinds: the integers the compiled decision dispatch switches on, and what each needs to see."""

HOLD = 0
RANDOM = 1
HANDCODED = 2
NEAT = 3  # compiled NEAT network over the fixed 13-value view (kat.policies.network)
NEAT_FULL = 4  # compiled NEAT network over the task's full state vector (Table 4.3)
HYPERNEAT = 5  # HyperNEAT substrate over the bird's-eye view

NAMES = {HOLD: "hold", RANDOM: "random", HANDCODED: "handcoded", NEAT: "neat", NEAT_FULL: "neat_full",
         HYPERNEAT: "hyperneat"}
