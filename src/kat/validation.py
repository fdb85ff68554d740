"""Validation of a kat configuration before any job starts.

:func:`validate_config` checks a whole workflow configuration (the mapping of ``config/config.yaml``)
and raises :class:`ConfigError` listing *every* problem found, one per line, as
``key: value — what is allowed`` with the key as a dotted path (``ne.rho``, ``study.target_tasks[1]``).
It covers unknown keys (with a "did you mean" suggestion), wrong types (a string, list or boolean where a
number is expected), out-of-range values and inconsistent combinations (a species cap that cannot hold
the population, a target task smaller than the source, a TD block longer than a run, ...).

The rules of every key are declared here once (:data:`SECTIONS`, one line per key: its rule and, where
the name does not say it, what it means); the JSON schema ``workflow/schemas/config.schema.yaml`` is
generated from them and the settings' defaults (:func:`json_schema`; ``python -m kat.validation``), and
:class:`~kat.ne.settings.NESettings` checks itself with them. :func:`check_section` and
:func:`check_setting` check one section or one ``--set KEY=VALUE`` override, for the command line
(:mod:`kat.cli_types`).
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from kat.checkpoint import INTERVALS
from kat.ne.settings import METHODS, NEAT_INPUTS, VARIANTS, NESettings
from kat.policies.kinds import ACTIVATIONS, BASELINE_NAMES
from kat.sim.params import BEV_VALUES, NOISE_SHAPES, SimParams
from kat.sim.task import Task
from kat.td.config import ALGORITHMS, TERMINAL_REWARDS, TDConfig

TASK_PATTERN = re.compile(r"^[0-9]+v[0-9]+$")
MAX_PLAYERS = 16  # as kat.sim.task.Task
NOVELTY_VARIANTS = tuple(v for v in VARIANTS if v != "os")  # the searches that use k-nearest neighbours
CHECKPOINT_DEFAULTS = INTERVALS


class ConfigError(ValueError):
    """An invalid configuration; ``problems`` lists every problem found."""

    def __init__(self, problems: Iterable[Problem], what: str = "kat configuration") -> None:
        self.problems = list(problems)
        n = len(self.problems)
        lines = [f"invalid {what}: {n} problem{'s' if n != 1 else ''}"]
        lines += [f"  {p}" for p in self.problems]
        super().__init__("\n".join(lines))


_MISSING = object()


def show(value: Any, limit: int = 80) -> str:
    """A value as the user wrote it in YAML/JSON terms (null, true, "text", [1, 2]), shortened."""
    if value is _MISSING:
        return "(missing)"
    try:
        text = json.dumps(value, default=repr, ensure_ascii=False)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"


@dataclass(frozen=True)
class Problem:
    """One problem: the dotted key, the offending value and what is allowed."""

    key: str
    value: Any
    allowed: str

    def __str__(self) -> str:
        return f"{self.key}: {show(self.value)} — {self.allowed}"


# ---- rules of single values ----


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _fmt(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else str(x)


@dataclass(frozen=True)
class Rule:
    """What one key accepts: ``kind`` integer, number, boolean, choice or task, with optional bounds
    (``low_open``/``high_open``: exclusive), choices and null."""

    kind: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] = ()
    nullable: bool = False
    doc: str = ""  # what the key means, for the schema (its default is added there)

    def about(self, doc: str) -> Rule:
        """This rule with a description of its key."""
        return dataclasses.replace(self, doc=doc)

    def allowed(self) -> str:
        if self.kind == "boolean":
            text = "true or false"
        elif self.kind == "choice":
            text = "one of " + ", ".join(self.choices)
        elif self.kind == "task":
            text = (f"a task KvT with K >= 3 keepers, T >= 2 takers and K + T <= {MAX_PLAYERS}, "
                    "e.g. 3v2 or 6v5")
        else:
            what = "an integer" if self.kind == "integer" else "a number"
            if self.low is not None and self.high is not None:
                text = (f"{what} in {'(' if self.low_open else '['}{_fmt(self.low)}, "
                        f"{_fmt(self.high)}{')' if self.high_open else ']'}")
            elif self.low is not None:
                text = f"{what} {'>' if self.low_open else '>='} {_fmt(self.low)}"
            elif self.high is not None:
                text = f"{what} {'<' if self.high_open else '<='} {_fmt(self.high)}"
            else:
                text = "a finite number" if self.kind == "number" else what
        return f"null or {text}" if self.nullable else text

    def accepts(self, value: Any) -> bool:
        if value is None:
            return self.nullable
        if self.kind == "boolean":
            return isinstance(value, bool)
        if self.kind == "choice":
            return isinstance(value, str) and value in self.choices
        if self.kind == "task":
            return task_problem(value) is None
        if not (_is_int(value) if self.kind == "integer" else _is_number(value)):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return not (self.high is not None and (value >= self.high if self.high_open else value > self.high))

    def hint(self, value: Any) -> str:
        """A remark for a near miss (a number YAML read as text, a float for an integer, ...)."""
        numeric = self.kind in ("integer", "number")
        if numeric and isinstance(value, str):
            try:
                float(value)
            except ValueError:
                return ""
            if "e" in value.lower() and "." not in value:
                return " (YAML reads 1e-3 as text: write 1.0e-3)"
            return " (it is text: write it without quotes)"
        if isinstance(value, float) and not math.isfinite(value):
            return " (NaN and infinities are not allowed)"
        if self.kind == "integer" and isinstance(value, float) and value.is_integer():
            return f" (write {int(value)}, without the decimal point)"
        if (numeric and isinstance(value, bool)) or (self.kind == "boolean" and _is_number(value)):
            return " (booleans and numbers are not interchangeable)"
        return ""

    def schema(self) -> dict:
        """The JSON-schema fragment of this rule (without the description)."""
        if self.kind == "choice":
            out: dict = {"enum": list(self.choices)}
        elif self.kind == "task":
            out = {"type": "string", "pattern": TASK_PATTERN.pattern}
        else:
            out = {"type": self.kind}
            for bound, is_open, name in ((self.low, self.low_open, "Minimum"), (self.high, self.high_open,
                                                                                "Maximum")):
                if bound is not None:
                    out["exclusive" + name if is_open else name.lower()] = bound
        if self.nullable:
            out["type"] = [out["type"], "null"]
        return out


def integer(low: float | None = None, high: float | None = None) -> Rule:
    return Rule("integer", low, high)


def number(low: float | None = None, high: float | None = None, *, low_open: bool = False,
           high_open: bool = False, nullable: bool = False) -> Rule:
    return Rule("number", low, high, low_open, high_open, nullable=nullable)


def choice(names: Iterable[str]) -> Rule:
    return Rule("choice", choices=tuple(names))


PROBABILITY = number(0, 1)
POSITIVE = number(0, low_open=True)
NON_NEGATIVE = number(0)
COUNT = integer(1)
BOOLEAN = Rule("boolean")
TASK = Rule("task")


@dataclass(frozen=True)
class ListRule:
    """A list of values of one rule, at least ``min_items`` long, without repeats."""

    item: Rule
    min_items: int = 1
    doc: str = ""

    def about(self, doc: str) -> ListRule:
        return dataclasses.replace(self, doc=doc)

    def allowed(self) -> str:
        items = self.item.allowed()
        return f"a {'non-empty ' if self.min_items else ''}list of distinct values, each {items}"

    def schema(self) -> dict:
        return {"type": "array", "minItems": self.min_items, "uniqueItems": True, "items": self.item.schema()}


def task_problem(value: Any) -> str | None:
    """Why ``value`` is not a task name ("KvT", canonical), or None; kat.sim.task.Task decides."""
    if not isinstance(value, str) or not TASK_PATTERN.match(value):
        return "not of the form KvT"
    keepers, takers = _task_size(value)
    try:
        Task(keepers, takers)
    except ValueError as exc:
        if keepers < 3:
            return f"too few keepers: {keepers}"
        if takers < 2:
            return f"too few takers: {takers}"
        if keepers + takers > MAX_PLAYERS:
            return f"too many players: {keepers + takers}"
        return str(exc)
    return None


def _task_size(name: str) -> tuple[int, int]:
    keepers, takers = name.split("v")
    return int(keepers), int(takers)


# ---- the sections ----

# Every key of every section; NE, TD and sim keys are the fields of their settings dataclasses.
NE_RULES: dict[str, Rule] = {
    "pop_size": integer(2),
    "trials": COUNT,
    "source_generations": COUNT,
    "target_generations": COUNT,
    "weight_mutate_rate": PROBABILITY,
    "weight_mutate_power": POSITIVE,
    "weight_replace_rate": PROBABILITY,
    "weight_min": number(),
    "weight_max": number(),
    "bias_mutate_rate": PROBABILITY,
    "conn_add_prob": PROBABILITY,
    "node_add_prob": PROBABILITY,
    "survival_threshold": PROBABILITY,
    "elitism": integer(0),
    "compatibility_threshold": POSITIVE,
    "compatibility_disjoint_coefficient": NON_NEGATIVE,
    "compatibility_weight_coefficient": NON_NEGATIVE,
    "max_species": COUNT,
    "max_species_size": COUNT,
    "threshold_step": POSITIVE,
    "threshold_min": POSITIVE,
    "max_stagnation": COUNT,
    "prune_after": COUNT,
    "prune_generations": COUNT,
    "prune_conn_delete_prob": PROBABILITY,
    "prune_node_delete_prob": PROBABILITY,
    "neat_inputs": choice(NEAT_INPUTS),
    "neat_activation": choice(ACTIVATIONS).about("the NEAT network's activation"),
    "novelty_k": COUNT,
    "archive_size": COUNT,
    "archive_add": integer(0),
    "novelty_threshold": POSITIVE,
    "rho": PROBABILITY,
    "gns_c1": NON_NEGATIVE,
    "gns_c2": NON_NEGATIVE,
    "gns_c3": NON_NEGATIVE,
    "passes_max": POSITIVE,
    "normaliser_seconds": POSITIVE,
}

TD_RULES: dict[str, Rule] = {
    "algorithm": choice(ALGORITHMS),
    "alpha": number(0, 1, low_open=True),
    "gamma": PROBABILITY,
    "lam": PROBABILITY,
    "epsilon": number(0, 1, nullable=True),
    "min_trace": number(0, 1, high_open=True),
    "terminal_reward": choice(TERMINAL_REWARDS),
    "n_tilings": COUNT,
    "distance_width": POSITIVE,
    "angle_width": POSITIVE,
    "centre_range": POSITIVE,
    "pair_range": POSITIVE,
    "angle_range": POSITIVE,
    "block": COUNT,
    "norm_seconds": POSITIVE,
    "source_episodes": COUNT.about("learning episodes in the source task"),
    "target_episodes": COUNT.about("learning episodes in a target task"),
}

SIM_RULES: dict[str, Rule] = {
    "half_width": POSITIVE.about("half the side of the square field (m)"),
    "player_speed_max": NON_NEGATIVE,
    "player_accel_max": NON_NEGATIVE,
    "player_decay": number(0, 1, high_open=True),
    "dash_power_rate": NON_NEGATIVE,
    "player_size": NON_NEGATIVE,
    "kickable_margin": POSITIVE,
    "inertia_moment": NON_NEGATIVE,
    "ball_size": NON_NEGATIVE,
    "ball_decay": number(0, 1, low_open=True, high_open=True),
    "ball_speed_max": NON_NEGATIVE,
    "ball_accel_max": NON_NEGATIVE,
    "kick_power_rate": POSITIVE,
    "max_power": POSITIVE,
    "ball_rand": NON_NEGATIVE.about("ball movement noise"),
    "kick_rand": NON_NEGATIVE.about("kick noise"),
    "player_rand": NON_NEGATIVE.about("player movement noise (when player_noise)"),
    "player_noise": BOOLEAN.about("apply player movement noise (thesis text; the released code did not)"),
    "noise_shape": choice(NOISE_SHAPES).about("movement noise uniform in the square (rcssserver) or the "
                                              "disc"),
    "turnover_cycles": COUNT.about("cycles of taker control that end an episode"),
    "max_cycles": COUNT.about("episode cap (Table 4.4 iterations per trial)"),
    "turn_threshold_deg": number(0, 180),
    "hold_tolerance": NON_NEGATIVE,
    "getopen_radius": NON_NEGATIVE,
    "cone_ratio": NON_NEGATIVE,
    "hold_danger": NON_NEGATIVE,
    "pass_end_speed": NON_NEGATIVE,
    "pass_lead_cycles": integer(0),
    "mark_distance": NON_NEGATIVE,
    "mark_skip": NON_NEGATIVE,
    "horizon": COUNT.about("cycles of ball prediction for interception"),
    "bev_values": choice(BEV_VALUES).about("bird's-eye-view painting values"),
}

SEEDS_ALLOWED = "a count >= 1 (seeds 0..n-1) or a non-empty list of distinct integers >= 0"

_NONE = "an empty list means a study without"
STUDY_RULES: dict[str, Rule | ListRule | str] = {
    "source_task": TASK.about("the source task (3v2 in the thesis); default 3v2"),
    "target_tasks": ListRule(TASK).about("target tasks; each larger than the source (at least its keepers "
                                         "and takers), not the source"),
    "seeds": "seeds",  # special: a count or a list
    "ne_methods": ListRule(choice(METHODS), 0).about(f"NE methods; default all; {_NONE} NE runs"),
    "ne_variants": ListRule(choice(VARIANTS), 0).about(f"NE searches; default all; {_NONE} NE runs"),
    "td_algorithms": ListRule(choice(ALGORITHMS), 0).about(f"TD learners; default all; {_NONE} TD runs"),
}

BASELINE_RULES: dict[str, Rule | ListRule] = {
    "policies": ListRule(choice(BASELINE_NAMES)),
    "episodes": COUNT,
    "seed": integer(0),
}

CHECKPOINT_RULES: dict[str, Rule] = {
    "ne_every": integer(0).about("generations between NE run checkpoints; 0 = never"),
    "td_every": integer(0).about("episode blocks between TD run checkpoints; 0 = never"),
}

SECTIONS: dict[str, dict] = {
    "study": STUDY_RULES,
    "ne": NE_RULES,
    "td": TD_RULES,
    "sim": SIM_RULES,
    "baselines": BASELINE_RULES,
    "checkpoints": CHECKPOINT_RULES,
}
TOP_LEVEL = ("tasks", *SECTIONS)
REQUIRED_TOP = ("tasks", "study", "sim", "baselines")
REQUIRED = {"study": ("target_tasks",), "baselines": ("policies", "episodes", "seed")}
SECTION_WHAT = {
    "study": "a mapping of the study's cells (source_task, target_tasks, seeds, ne_methods, ...)",
    "ne": "a mapping of neuro-evolution settings (kat.ne.settings.NESettings)",
    "td": "a mapping of TD settings (kat.td.config.TDConfig)",
    "sim": "a mapping of simulator parameters (kat.sim.SimParams)",
    "baselines": "a mapping with policies, episodes and seed",
    "checkpoints": "a mapping with ne_every and td_every",
}


def _defaults() -> dict[str, dict]:
    return {
        "ne": {f.name: f.default for f in dataclasses.fields(NESettings)},
        "td": {f.name: f.default for f in dataclasses.fields(TDConfig)},
        "sim": {f.name: f.default for f in dataclasses.fields(SimParams)},
        "checkpoints": dict(CHECKPOINT_DEFAULTS),
    }


DEFAULTS = _defaults()


def _unknown(key: str, known: Iterable[str], where: str) -> str:
    known = list(known)
    close = difflib.get_close_matches(str(key), known, n=1, cutoff=0.6)
    if close:
        return f"unknown {where}; did you mean {close[0]}?"
    return f"unknown {where}; known: {', '.join(known)}"


def _check_value(path: str, value: Any, rule: Rule | ListRule) -> list[Problem]:
    if isinstance(rule, Rule):
        if rule.accepts(value):
            return []
        allowed = rule.allowed()
        if rule.kind == "task" and isinstance(value, str) and TASK_PATTERN.match(value):
            allowed += f" ({task_problem(value)})"
        return [Problem(path, value, allowed + rule.hint(value))]
    if not isinstance(value, list):
        return [Problem(path, value, rule.allowed())]
    if len(value) < rule.min_items:
        return [Problem(path, value, rule.allowed())]
    problems = [p for i, item in enumerate(value) for p in _check_value(f"{path}[{i}]", item, rule.item)]
    repeated = _repeated(value)
    if repeated:
        problems.append(Problem(path, value, f"distinct values ({show(repeated[0])} is repeated)"))
    return problems


def _repeated(values: list) -> list:
    seen, out = [], []
    for v in values:
        if v in seen and v not in out:
            out.append(v)
        seen.append(v)
    return out


def _check_seeds(path: str, seeds: Any) -> list[Problem]:
    if _is_int(seeds):
        return [] if seeds >= 1 else [Problem(path, seeds, SEEDS_ALLOWED)]
    if not isinstance(seeds, list) or not seeds:
        return [Problem(path, seeds, SEEDS_ALLOWED)]
    problems = [Problem(f"{path}[{i}]", s, "an integer >= 0") for i, s in enumerate(seeds)
                if not (_is_int(s) and s >= 0)]
    repeated = _repeated(seeds)
    if repeated:
        problems.append(Problem(path, seeds, f"distinct seeds ({show(repeated[0])} is repeated)"))
    return problems


def check_setting(section: str, key: str, value: Any) -> list[Problem]:
    """Problems of one ``section.key = value`` (e.g. a ``--set`` override): unknown key, type, range."""
    rules = SECTIONS[section]
    if key not in rules:
        return [Problem(f"{section}.{key}", value, _unknown(key, rules, f"{section} key"))]
    if isinstance(rules[key], str):  # "seeds"
        return _check_seeds(f"{section}.{key}", value)
    return _check_value(f"{section}.{key}", value, rules[key])


def check_section(section: str, values: Any, *, variants: Iterable[str] = VARIANTS) -> list[Problem]:
    """Problems of one section's mapping: its keys, their values and their combinations.

    ``variants``: the NE search variants the ``ne`` settings will serve (novelty_k is checked against
    the population only when one of them uses k-nearest neighbours).
    """
    if not isinstance(values, Mapping):
        return [Problem(section, values, SECTION_WHAT[section])]
    rules = SECTIONS[section]
    problems: list[Problem] = []
    for key in REQUIRED.get(section, ()):
        if key not in values:
            problems.append(Problem(f"{section}.{key}", _MISSING, f"required; {_allowed(rules[key])}"))
    bad = set()
    for key, value in values.items():
        found = check_setting(section, key, value)
        if found:
            bad.add(key)
            problems += found
    merged = DEFAULTS.get(section, {}) | {k: v for k, v in values.items() if k in rules}
    consistency = {"ne": _ne_consistency, "td": _td_consistency, "study": _study_consistency}.get(section)
    if consistency is not None:
        problems += consistency(merged, bad, tuple(variants), values)
    return problems


def _allowed(rule: Rule | ListRule | str) -> str:
    return SEEDS_ALLOWED if isinstance(rule, str) else rule.allowed()


def _ne_consistency(ne: dict, bad: set, variants: tuple[str, ...], given: Mapping) -> list[Problem]:
    problems = []
    if not bad & {"max_species", "max_species_size", "pop_size"}:
        cap = ne["max_species"] * ne["max_species_size"]
        if cap < ne["pop_size"]:
            problems.append(Problem(
                "ne.max_species x ne.max_species_size", cap,
                f"at least ne.pop_size ({ne['pop_size']}): {ne['max_species']} species of at most "
                f"{ne['max_species_size']} genomes cannot hold the population",
            ))
    uses_novelty = bool(set(variants) & set(NOVELTY_VARIANTS))
    if not bad & {"novelty_k", "pop_size"} and uses_novelty and ne["novelty_k"] >= ne["pop_size"]:
        problems.append(Problem(
            "ne.novelty_k", ne["novelty_k"],
            f"an integer in [1, {ne['pop_size'] - 1}], below ne.pop_size ({ne['pop_size']}): the k "
            "nearest neighbours are among the other genomes (and the archive)",
        ))
    if not bad & {"weight_min", "weight_max"} and not ne["weight_min"] < ne["weight_max"]:
        problems.append(Problem("ne.weight_min", ne["weight_min"],
                                f"a number below ne.weight_max ({_fmt(ne['weight_max'])})"))
    if not bad & {"archive_add", "archive_size"} and ne["archive_add"] > ne["archive_size"]:
        problems.append(Problem("ne.archive_add", ne["archive_add"],
                                f"an integer in [0, {ne['archive_size']}], at most ne.archive_size"))
    return problems


def _td_consistency(td: dict, bad: set, variants: tuple[str, ...], given: Mapping) -> list[Problem]:
    # Only a block the configuration sets is checked: the default (150, the thesis's) with short runs
    # logs one partial block, which run_td handles; a block set longer than a run is a mistake.
    if "block" not in given or bad & {"block", "source_episodes", "target_episodes"}:
        return []
    shortest = min(td["source_episodes"], td["target_episodes"])
    if td["block"] > shortest:
        return [Problem("td.block", td["block"],
                        f"an integer in [1, {shortest}]: a block cannot be longer than a run "
                        f"(td.source_episodes {td['source_episodes']}, "
                        f"td.target_episodes {td['target_episodes']})")]
    return []


def _study_consistency(study: dict, bad: set, variants: tuple[str, ...], given: Mapping) -> list[Problem]:
    source = study.get("source_task", "3v2")
    targets = study.get("target_tasks")
    if "source_task" in bad or not isinstance(targets, list):
        return []
    keepers, takers = _task_size(source)
    problems = []
    for i, target in enumerate(targets):
        if not TASK.accepts(target):  # reported already
            continue
        k, t = _task_size(target)
        if target == source or (k, t) == (keepers, takers):
            problems.append(Problem(f"study.target_tasks[{i}]", target,
                                    f"a task other than the source task (study.source_task {source})"))
        elif k < keepers or t < takers:
            problems.append(Problem(
                f"study.target_tasks[{i}]", target,
                f"a task at least as large as the source task {source} (K >= {keepers} keepers and "
                f"T >= {takers} takers): transfer goes from the source to larger tasks"))
    return problems


def check_config(config: Any, *, complete: bool = True) -> list[Problem]:
    """Every problem of a workflow configuration (empty when it is valid). ``complete``: the whole
    workflow's configuration, which needs the sections tasks, study, sim and baselines; otherwise (as
    for :meth:`kat.study.Study.from_config`) only the study section is required."""
    if not isinstance(config, Mapping):
        return [Problem("(config)", config, "a mapping of sections: " + ", ".join(TOP_LEVEL))]
    required = REQUIRED_TOP if complete else ("study",)
    problems = [Problem(key, _MISSING, f"a required section ({SECTION_WHAT.get(key, 'a list of tasks')})")
                for key in required if key not in config]
    for key, value in config.items():
        if key not in TOP_LEVEL:
            problems.append(Problem(str(key), value, _unknown(key, TOP_LEVEL, "top-level key")))
        elif key == "tasks":
            problems += _check_value("tasks", value, ListRule(TASK))
    variants = VARIANTS  # the NE variants the ne settings serve: the study's, when they are valid
    study = config.get("study")
    if (isinstance(study, Mapping) and "ne_variants" in study
            and not check_setting("study", "ne_variants", study["ne_variants"])):
        variants = tuple(study["ne_variants"])
    for section in SECTIONS:
        if section in config:
            problems += check_section(section, config[section], variants=variants)
    return problems


def validate_config(config: Any, *, complete: bool = True) -> None:
    """Raise :class:`ConfigError` listing every problem of ``config``; return None when it is valid.
    ``complete``: as for :func:`check_config`."""
    problems = check_config(config, complete=complete)
    if problems:
        raise ConfigError(problems)


# ---- the JSON schema, generated from the rules ----

SCHEMA_FILE = "workflow/schemas/config.schema.yaml"  # relative to the repository root
SCHEMA_DOC = (
    "kat workflow configuration. Every key is documented here; kat.validation.validate_config checks the "
    "same rules first (the Snakefile calls it before this schema) and reports every problem at once, each "
    'as "key: value — what is allowed". Rules the schema cannot express are checked there only: tasks '
    "need K >= 3 keepers, T >= 2 takers and K + T <= 16; target tasks must be larger than the source; "
    "numbers must be finite; ne.max_species x ne.max_species_size must hold ne.pop_size; ne.novelty_k "
    "must be below ne.pop_size (when a novelty variant runs); ne.weight_min < ne.weight_max; "
    "ne.archive_add <= ne.archive_size; a td.block that is set must not exceed td.source_episodes or "
    "td.target_episodes."
)
TASKS_DOC = "keepaway tasks of the baseline policies, written KvT (K >= 3 keepers, T >= 2 takers)"
SECTION_DOCS = {
    "study": "which cells the study runs",
    "ne": "neuro-evolution settings, the fields of kat.ne.settings.NESettings (Table 4.4 defaults; every "
          "key, its meaning and its source are listed in docs/fidelity.md); omitted keys take their defaults",
    "td": "TD settings, the fields of kat.td.config.TDConfig (Table 5.4 defaults, and the run lengths); "
          "omitted keys take their defaults",
    "sim": "simulator parameters (kat.sim.SimParams); omitted keys take their defaults",
    "baselines": "fixed keeper policies evaluated in every task",
    "checkpoints": "how often long runs save a checkpoint they can resume from after an interruption "
                   "(optional; a missing key takes its default)",
}
SEEDS_DOC = "runs per cell, as a count (seeds 0..n-1) or a list of distinct seeds; default 1"
SEEDS_SCHEMA = {"oneOf": [{"type": "integer", "minimum": 1},
                          {"type": "array", "minItems": 1, "uniqueItems": True,
                           "items": {"type": "integer", "minimum": 0}}]}


def _schema_entry(section: str, key: str, rule: Rule | ListRule | str) -> dict:
    entry, doc = (dict(SEEDS_SCHEMA), SEEDS_DOC) if isinstance(rule, str) else (rule.schema(), rule.doc)
    default = DEFAULTS.get(section, {}).get(key, _MISSING)
    parts = [doc] if doc else []
    if default is not _MISSING:
        parts.append(f"default {show(default)}")
    out = {"description": "; ".join(parts)} if parts else {}
    out |= entry
    if section == "checkpoints":
        out["default"] = default  # Snakemake's validate fills these in
    return out


def json_schema() -> dict:
    """The JSON schema of a workflow configuration, from the rules of every key (:data:`SECTIONS`, with
    their descriptions) and the defaults (:data:`DEFAULTS`): workflow/schemas/config.schema.yaml."""
    properties: dict[str, dict] = {"tasks": {"description": TASKS_DOC, **ListRule(TASK).schema()}}
    for section, rules in SECTIONS.items():
        properties[section] = {
            "description": SECTION_DOCS[section],
            "type": "object",
            "additionalProperties": False,
            **({"required": list(REQUIRED[section])} if section in REQUIRED else {}),
            "properties": {key: _schema_entry(section, key, rule) for key, rule in rules.items()},
        }
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "description": SCHEMA_DOC,
            "type": "object", "additionalProperties": False, "required": list(REQUIRED_TOP),
            "properties": properties}


def schema_yaml() -> str:
    """:func:`json_schema` as the YAML text of workflow/schemas/config.schema.yaml."""
    import yaml

    header = (f"# {SCHEMA_FILE}: generated from the rules in src/kat/validation.py; do not edit it,\n"
              f"# edit the rules and run: python -m kat.validation > {SCHEMA_FILE}\n")
    return header + yaml.safe_dump(json_schema(), sort_keys=False, allow_unicode=True, width=110)


if __name__ == "__main__":
    print(schema_yaml(), end="")
