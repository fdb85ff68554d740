"""Neuro-evolution: NEAT and HyperNEAT on neat-python, the five searches, population transfer."""
