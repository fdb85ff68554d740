"""Policy kinds: the integers the compiled decision dispatch switches on, and what each needs to see."""

HOLD = 0
RANDOM = 1
HANDCODED = 2
# Evolved controllers plug in here (see kat.policies.decide): each kind says which observation it reads.

NAMES = {HOLD: "hold", RANDOM: "random", HANDCODED: "handcoded"}
