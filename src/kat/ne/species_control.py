"""Species-count control and SharpNEAT-style pruning, applied between generations.

neat-python has no maximum number of species and no pruning phase. Both are driven from the run loop,
which knows the objective (neat-python only sees the selection score):

* the compatibility threshold moves up by ``threshold_step`` while there are more than ``max_species``
  species and down (not below ``threshold_min``) while there are fewer, so the population settles at
  about ``max_species`` species (§3.1: "adjusted upwards if there are too many species or downwards if
  there are too few");
* after ``prune_after`` generations without a new best objective, structural additions stop and
  connection/node deletions start for ``prune_generations`` generations (§3.1, SharpNEAT's pruning).
"""

from __future__ import annotations

from kat.ne.settings import NESettings


class SpeciesControl:
    """Adjusts a neat-python config in place once per generation."""

    def __init__(self, settings: NESettings, config) -> None:
        self.settings = settings
        self.config = config
        self.best = float("-inf")
        self.since_improvement = 0
        self.pruning_left = 0
        gc = config.genome_config
        self._grow = (gc.conn_add_prob, gc.node_add_prob, gc.conn_delete_prob, gc.node_delete_prob)

    @property
    def threshold(self) -> float:
        return float(self.config.species_set_config.compatibility_threshold)

    @property
    def pruning(self) -> bool:
        return self.pruning_left > 0

    def update(self, n_species: int, best_objective: float) -> None:
        """Call after a generation was evaluated, before neat-python reproduces and re-speciates."""
        s = self.settings
        ssc = self.config.species_set_config
        if n_species > s.max_species:
            ssc.compatibility_threshold = self.threshold + s.threshold_step
        elif n_species < s.max_species:
            ssc.compatibility_threshold = max(s.threshold_min, self.threshold - s.threshold_step)

        if best_objective > self.best:
            self.best = best_objective
            self.since_improvement = 0
        else:
            self.since_improvement += 1
        if self.pruning_left > 0:
            self.pruning_left -= 1
            if self.pruning_left == 0:
                self._set(*self._grow)
                self.since_improvement = 0
        elif self.since_improvement >= s.prune_after:
            self.pruning_left = s.prune_generations
            self._set(0.0, 0.0, s.prune_conn_delete_prob, s.prune_node_delete_prob)

    def _set(self, conn_add: float, node_add: float, conn_delete: float, node_delete: float) -> None:
        gc = self.config.genome_config
        gc.conn_add_prob, gc.node_add_prob = conn_add, node_add
        gc.conn_delete_prob, gc.node_delete_prob = conn_delete, node_delete

    def state(self) -> dict:
        return {
            "best": self.best,
            "since_improvement": self.since_improvement,
            "pruning_left": self.pruning_left,
            "threshold": self.threshold,
        }
