"""The thesis's headline claims, each tested against this study's data with a computed verdict.

A claim is a set of two-sample comparisons with a claimed direction. Verdict rules (docs/analysis.md):
``reproduced`` when at least half of the comparisons are significant (p < 0.05) in the claimed direction
and at most a tenth are significant against it; ``not reproduced`` when significant comparisons against
the claim are at least a tenth of all and at least as many as those for it (and there is at least one,
so one chance result among many does not refute a claim); otherwise ``inconclusive``,
which is also the verdict when no comparison could reach p < 0.05 at these sample sizes.
Beside it, each claim's effect with its 95 % interval and the interval verdict (kat.analysis.effects).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from statistics import median

import numpy as np
import pandas as pd

from kat.analysis import measures
from kat.analysis.checks import learning_markdown
from kat.analysis.data import BEYOND_NOTE, METHOD_LABEL, VARIANT_LABEL, StudyData, task_key
from kat.analysis.effects import (
    EFFECT_COLUMNS,
    INCONCLUSIVE,
    NOT_REPRODUCED,
    REPRODUCED,
    THESIS_TARGET_GENERATIONS,
    Cell,
    Pool,
    difference,
    effect_frames,
    thesis_complexity,
    thesis_gain,
    thesis_generations,
    thesis_performance,
    thesis_td_level,
)
from kat.analysis.effects import __doc__ as effects_doc
from kat.analysis.labels import key_label, task_label
from kat.analysis.stats import (
    ALPHA,
    POWER,
    Estimate,
    compare,
    detectable_effect,
    gain_percent,
    mean_difference,
)
from kat.io import atomic_path
from kat.vocabulary import THESIS_VARIANTS

GAIN_RANGE = (4.0, 11.0)


@dataclass
class Claim:
    """One headline claim: its comparisons (``evidence``, one row per cell, with each cell's effect and
    interval), the significance verdict and summary, and the effect in the thesis's ``unit``: pooled
    rows (``pooled``; the last is the headline) and the interval verdict of the headline."""

    id: str
    statement: str
    source: str
    verdict: str
    summary: str
    evidence: pd.DataFrame = field(default_factory=pd.DataFrame)
    unit: str = ""
    digits: int = 3
    pooled: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(columns=EFFECT_COLUMNS))
    interval_verdict: str = INCONCLUSIVE
    no_thesis: str = "the thesis prints no number: direction only"

    @property
    def headline(self) -> dict:
        """The pooled row the interval verdict comes from (empty when the claim has no comparison)."""
        return self.pooled.iloc[-1].to_dict() if len(self.pooled) else {}

    def effect_text(self) -> str:
        """The headline effect and interval beside the thesis's effect, in the claim's unit."""
        h = self.headline
        if not h or not math.isfinite(h["effect"]):
            return "no effect could be estimated"
        fmt = f"+.{self.digits}f"
        text = f"{h['effect']:{fmt}}"
        if math.isfinite(h["ci_low"]):
            text += f" [{h['ci_low']:{fmt}}, {h['ci_high']:{fmt}}]"
        else:
            text += " (no interval)"
        runs = f"{h['runs_a']}/{h['runs_b']} runs"
        text += f" {self.unit}, {h['comparison']} ({h['cells']} pooled, {runs})"
        if math.isfinite(h["thesis_effect"]):
            return text + f"; thesis {h['thesis_effect']:{fmt}} ({h['thesis_source']})"
        return f"{text}; {self.no_thesis}"


def _comparison(label: str, a, b, claimed: int) -> dict:
    c = compare(a, b)
    direction = c.direction * claimed
    return {
        "comparison": label,
        "n_a": c.n_a,
        "n_b": c.n_b,
        "mean_a": c.mean_a,
        "mean_b": c.mean_b,
        "p": c.p,
        "d": c.d,
        "min_p": c.min_p,
        "detectable_d": detectable_effect(c.n_a, c.n_b),
        "significant": c.significant,
        "supports": c.significant and direction > 0,
        "contradicts": c.significant and direction < 0,
        "agrees_in_direction": direction > 0,
    }


def verdict_of(evidence: pd.DataFrame) -> tuple[str, str]:
    """(verdict, summary) of a claim's comparisons by the module's rules."""
    tested = evidence[np.isfinite(evidence["p"].astype(float))] if len(evidence) else evidence
    n = len(tested)
    if n == 0:
        return INCONCLUSIVE, "no comparison has data in both samples"
    s_for, s_against = int(tested["supports"].sum()), int(tested["contradicts"].sum())
    agree = int(tested["agrees_in_direction"].sum())
    d = tested["d"].abs().replace(np.inf, np.nan).dropna()
    text = (
        f"{s_for} of {n} comparisons significant in the claimed direction, {s_against} against; "
        f"{agree} of {n} point the claimed way; median effect size d = {d.median():.2f}"
        if len(d)
        else f"{s_for} of {n} significant for, {s_against} against"
    )
    detectable = tested.get("detectable_d", pd.Series(dtype=float)).astype(float)
    detectable = detectable.replace(np.inf, np.nan).dropna()
    if len(detectable):
        text += (f"; at these sample sizes a comparison detects an effect of d = ±{detectable.median():.2f} "
                 f"with {POWER:.0%} power")
    if not (tested["min_p"] < ALPHA).any():
        return (
            INCONCLUSIVE,
            text + f"; with {int(tested['n_a'].max())} runs per sample no test can reach p < 0.05",
        )
    if s_for >= n / 2 and s_against <= n / 10:
        return REPRODUCED, text
    if s_against >= max(1, s_for, n / 10):
        return NOT_REPRODUCED, text
    return INCONCLUSIVE, text


EVIDENCE_COLUMNS = [
    "comparison",
    "n_a",
    "n_b",
    "mean_a",
    "mean_b",
    "p",
    "d",
    "min_p",
    "detectable_d",
    "significant",
    "supports",
    "contradicts",
    "agrees_in_direction",
]
# The per-cell effect columns the evidence rows carry beside the tests.
CELL_EFFECT_COLUMNS = ["effect", "ci_low", "ci_high", "thesis_effect", "thesis_source", "interval_verdict"]


@dataclass(frozen=True)
class _Spec:
    """How a claim measures its effect: the unit (as printed), the decimals, where the thesis's effect
    comes from, the estimator and the pools."""

    unit: str
    thesis_source: str
    digits: int = 3
    estimator: Callable[..., Estimate] = mean_difference
    pools: tuple[Pool, ...] = ()
    no_thesis: str = Claim.no_thesis


def _claim(claim_id: str, statement: str, source: str, cells: list[Cell], claimed: int, spec: _Spec) -> Claim:
    rows = [_comparison(c.label, c.a, c.b, claimed) for c in cells]
    evidence = pd.DataFrame(rows, columns=EVIDENCE_COLUMNS)
    per_cell, pooled = effect_frames(cells, spec.estimator, claimed, spec.thesis_source, spec.pools)
    for column in CELL_EFFECT_COLUMNS:
        evidence[column] = per_cell[column].to_numpy() if len(cells) else pd.Series(dtype=object)
    verdict, summary = verdict_of(evidence)
    return Claim(
        claim_id,
        statement,
        source,
        verdict,
        summary,
        evidence,
        spec.unit,
        spec.digits,
        pooled,
        pooled["interval_verdict"].iloc[-1] if len(pooled) else INCONCLUSIVE,
        spec.no_thesis,
    )


def _values(frame: pd.DataFrame, column: str, **where) -> list[float]:
    mask = np.ones(len(frame), dtype=bool)
    for key, value in where.items():
        mask &= (frame[key] == value).to_numpy()
    return frame.loc[mask, column].tolist()


def _pool_name(keys: dict) -> str:
    """A pool's label from its keys, e.g. ``HyperNEAT 4vs3: all searches``."""
    words = []
    for key, value in keys.items():
        if key == "method":
            words.append(METHOD_LABEL[value])
        elif key == "task":
            words.append(task_label(value))
        else:
            words.append(key_label(value))
    return f"{' '.join(words)}: all searches"


def _pool(*by: str) -> Pool:
    return Pool(by, _pool_name)


PERFORMANCE = "normalised task performance (hold / 18 s)"
COMPLEXITY = "normalised complexity (nodes + connections / the method's largest)"


def _hyperneat_beats_neat(data: StudyData, perf: pd.DataFrame) -> Claim:
    cells = [
        Cell(
            f"{v.upper()} {task_label(t)} {tr}: HyperNEAT vs NEAT",
            _values(perf, "performance", method="hyperneat", variant=v, task=t, transfer=tr),
            _values(perf, "performance", method="neat", variant=v, task=t, transfer=tr),
            {"task": t, "transfer": tr, "variant": v},
            difference(thesis_performance("hyperneat", v, t, tr), thesis_performance("neat", v, t, tr)),
        )
        for v in data.variants
        for t in data.tasks
        for tr in ("bt", "nt")
    ]
    spec = _Spec(f"{PERFORMANCE}, HyperNEAT - NEAT", "Table A.1", pools=(_pool("task", "transfer"),))
    return _claim(
        "hyperneat_beats_neat",
        "HyperNEAT evolves better keepaway teams than NEAT",
        "Table A.1, B.11-B.15",
        cells,
        +1,
        spec,
    )


def _transfer_claims(data: StudyData, perf: pd.DataFrame, eff: pd.DataFrame) -> list[Claim]:
    grid = [(m, v, t) for m in data.methods for v in data.variants for t in data.tasks]
    budget = int(eff["budget"].max()) if len(eff) else 0

    def thesis_generations_here(m, v, t, tr):
        # Table 4.6's gaps are over the thesis's target budget; under any other they are another measure.
        return thesis_generations(m, v, t, tr) if budget == THESIS_TARGET_GENERATIONS else math.nan

    def cells(frame, column, what, thesis):
        return [
            Cell(
                f"{key_label(f'{m}/{v}')} {task_label(t)}: BT vs NBT{what}",
                _values(frame, column, method=m, variant=v, task=t, transfer="bt"),
                _values(frame, column, method=m, variant=v, task=t, transfer="nt"),
                {"method": m, "task": t, "variant": v},
                difference(thesis(m, v, t, "bt"), thesis(m, v, t, "nt")),
            )
            for m, v, t in grid
        ]

    pools = (_pool("method", "task"),)
    return [
        _claim(
            "transfer_effectiveness",
            "Behaviour transfer gives higher final task performance than evolving from scratch",
            "Table A.1, B.16-B.20",
            cells(perf, "performance", "", thesis_performance),
            +1,
            _Spec(f"{PERFORMANCE}, BT - NBT", "Table A.1", pools=pools),
        ),
        _claim(
            "transfer_efficiency",
            "Behaviour transfer reaches the task-performance threshold in fewer generations",
            "Table 4.6, B.6-B.10",
            cells(eff, "generations", " generations", thesis_generations_here),
            -1,
            _Spec(
                "generations to the threshold, BT - NBT",
                "Table 4.6",
                digits=1,
                pools=pools,
                no_thesis=f"Table 4.6's gaps are over {THESIS_TARGET_GENERATIONS} target generations, this "
                f"study ran {budget}: direction only",
            ),
        ),
    ]


def _variant_claims(data: StudyData, perf: pd.DataFrame, cx: pd.DataFrame) -> list[Claim]:
    def versus(frame, column, best, others, what, thesis):
        return [
            Cell(
                f"{METHOD_LABEL[m]} {task_label(t)}: {best.upper()} vs {o.upper()} {what}",
                _values(frame, column, method=m, variant=best, task=t, transfer="bt"),
                _values(frame, column, method=m, variant=o, task=t, transfer="bt"),
                {"method": m, "task": t, "variant": f"{best}-{o}"},
                difference(thesis(m, best, t), thesis(m, o, t)),
            )
            for m in data.methods
            for t in data.tasks
            for o in others
            if o in data.variants
        ]

    def bt_performance(m, v, t):
        return thesis_performance(m, v, t, "bt")

    present = set(data.variants)
    ons = (
        versus(perf, "performance", "ons", [v for v in data.variants if v != "ons"], "performance",
               bt_performance)
        if "ons" in present
        else []
    )
    worst = []
    for bad in ("gns", "ogn"):
        if bad in present:
            worst += versus(perf, "performance", bad, ["os", "ns", "ons"], "performance", bt_performance)
    simple = []
    for lean in ("ns", "ons"):
        if lean in present:
            simple += versus(cx, "normalised", lean, ["os", "gns", "ogn"], "complexity", thesis_complexity)
    complex_ = (
        versus(cx, "normalised", "gns", ["os", "ns", "ons", "ogn"], "complexity", thesis_complexity)
        if "gns" in present
        else []
    )
    pools = (_pool("method", "task"),)
    performance = _Spec(f"{PERFORMANCE} (BT), first variant - second", "Table A.1", pools=pools)
    complexity = _Spec(f"{COMPLEXITY} (BT), first variant - second", "Table 4.8", pools=pools)
    return [
        _claim(
            "ons_best",
            "ONS is the best search variant (highest task performance)",
            "Table A.1, D.1",
            ons,
            +1,
            performance,
        ),
        _claim(
            "gns_ogn_worst",
            "GNS and OGN are the worst variants (lowest task performance)",
            "Table A.1, D.1",
            worst,
            -1,
            performance,
        ),
        _claim(
            "ns_ons_simplest",
            "NS and ONS evolve the simplest networks",
            "Table 4.8, C.1-C.5",
            simple,
            -1,
            complexity,
        ),
        _claim(
            "gns_most_complex",
            "GNS evolves the most complex networks",
            "Table 4.8, C.1-C.5",
            complex_,
            +1,
            complexity,
        ),
    ]


def _gain_claim(data: StudyData, perf: pd.DataFrame) -> Claim:
    cells, gains = [], []
    for m in data.methods:
        for v in data.variants:
            for t in data.tasks:
                bt = _values(perf, "performance", method=m, variant=v, task=t, transfer="bt")
                nt = _values(perf, "performance", method=m, variant=v, task=t, transfer="nt")
                gain = measures.performance_gain(bt, nt)
                label = f"{key_label(f'{m}/{v}')} {task_label(t)}: gain {gain:.2f}%"
                keys = {"method": m, "task": t, "variant": v}
                cells.append(Cell(label, bt, nt, keys, thesis_gain(m, v, t)))
                if math.isfinite(gain):
                    gains.append(gain)
    spec = _Spec("% gain (eq. 4.2)", "Table 4.5", digits=2, estimator=gain_percent,
                 pools=(_pool("method", "task"),))
    claim = _claim(
        "gain_4_to_11",
        "Behaviour transfer improves task performance by about 4-11% (eq. 4.2)",
        "Table 4.5",
        cells,
        +1,
        spec,
    )
    # The gain claim's significance-side verdict is the median gain's place in the thesis's range.
    lo, hi = GAIN_RANGE
    if not gains:
        claim.verdict, claim.summary = INCONCLUSIVE, "no gain could be computed"
        return claim
    inside = sum(lo <= g <= hi for g in gains)
    mid = median(gains)
    claim.summary = (
        f"median gain {mid:.2f}% over {len(gains)} method x variant x task cells (range "
        f"{min(gains):.2f}% to {max(gains):.2f}%); {inside} of {len(gains)} within {lo:g}-{hi:g}%"
    )
    if not (claim.evidence["min_p"] < ALPHA).any():
        # Means of so few runs per cell are too noisy to place a gain inside a 7-point band.
        claim.summary += (
            f"; with {int(claim.evidence['n_a'].max())} runs per sample no BT vs NBT difference can be "
            "significant"
        )
        claim.verdict = INCONCLUSIVE
        return claim
    claim.verdict = REPRODUCED if lo <= mid <= hi else NOT_REPRODUCED
    return claim


def _td_claims(data: StudyData, perf: pd.DataFrame, td: pd.DataFrame) -> list[Claim]:
    sarsa = (
        [
            Cell(
                f"{task_label(t)} {tr}: SARSA vs Q",
                _values(td, "performance", algorithm="sarsa", task=t, transfer=tr),
                _values(td, "performance", algorithm="q", task=t, transfer=tr),
                {"task": t, "transfer": tr},
                difference(thesis_td_level("sarsa", t, tr), thesis_td_level("q", t, tr)),
            )
            for t in data.tasks
            for tr in ("bt", "nt")
        ]
        if {"sarsa", "q"} <= set(data.algorithms)
        else []
    )
    ne = [
        Cell(
            f"{task_label(t)}: {key_label(f'{m}/{v}')} vs {key_label(a)}",
            _values(perf, "performance", method=m, variant=v, task=t, transfer="bt"),
            _values(td, "performance", algorithm=a, task=t, transfer="bt"),
            {"method": m, "task": t, "algorithm": a, "variant": v},
            difference(thesis_performance(m, v, t, "bt"), thesis_td_level(a, t, "bt")),
        )
        for t in data.tasks
        for m in data.methods
        for v in data.variants
        for a in data.algorithms
    ]
    return [
        _claim(
            "sarsa_beats_q",
            "SARSA(λ) learns better keepaway policies than Q(λ)",
            "Figure 5.1, Table 5.5",
            sarsa,
            +1,
            _Spec(f"{PERFORMANCE}, SARSA(λ) - Q(λ)", "Figure 5.1 (no number)"),
        ),
        _claim(
            "ne_beats_td",
            "Neuro-evolution beats TD learning in task performance",
            "Figures 5.2, 5.3",
            ne,
            +1,
            _Spec(f"{PERFORMANCE} (BT), NE - TD", "Figures 5.2, 5.3 (no number)",
                  pools=(_pool("method", "task", "algorithm"),)),
        ),
    ]


def _harder_tasks_claim(data: StudyData, perf: pd.DataFrame, td: pd.DataFrame) -> Claim:
    cells = []
    tasks = sorted(data.tasks, key=task_key)
    if len(tasks) >= 2:
        easy, hard = tasks[0], tasks[-1]
        for m in data.methods:
            for v in data.variants:
                for tr in ("bt", "nt"):
                    cells.append(
                        Cell(
                            f"{key_label(f'{m}/{v}/{tr}')}: {task_label(easy)} vs {task_label(hard)}",
                            _values(perf, "performance", method=m, variant=v, task=easy, transfer=tr),
                            _values(perf, "performance", method=m, variant=v, task=hard, transfer=tr),
                            {"method": m, "transfer": tr, "variant": v},
                            difference(
                                thesis_performance(m, v, easy, tr), thesis_performance(m, v, hard, tr)
                            ),
                        )
                    )
        for a in data.algorithms:
            for tr in ("bt", "nt"):
                cells.append(
                    Cell(
                        f"{key_label(f'{a}/{tr}')}: {task_label(easy)} vs {task_label(hard)}",
                        _values(td, "performance", algorithm=a, task=easy, transfer=tr),
                        _values(td, "performance", algorithm=a, task=hard, transfer=tr),
                        {"algorithm": a, "transfer": tr},
                        difference(thesis_td_level(a, easy, tr), thesis_td_level(a, hard, tr)),
                    )
                )
    spec = _Spec(f"{PERFORMANCE}, easiest - hardest task", "Table A.1; Table 5.5 threshold for Q(λ) NBT",
                 pools=(_pool("method", "transfer"),))
    return _claim(
        "harder_tasks_lower",
        "Task performance falls as tasks get harder (easiest vs hardest task)",
        "Table A.1, Figure 5.1",
        cells,
        +1,
        spec,
    )


BEYOND = "beyond the thesis: the thesis has no number (§7.2 proposed the search, it did not run it)"
# A question beyond the thesis is not a finding to reproduce: its verdicts say whether the data support it.
QUESTION_VERDICTS = {REPRODUCED: "supported", NOT_REPRODUCED: "contradicted"}


def _question(claim: Claim) -> Claim:
    """``claim`` with its verdicts worded for a question beyond the thesis (same rules)."""
    claim.verdict = QUESTION_VERDICTS.get(claim.verdict, claim.verdict)
    claim.interval_verdict = QUESTION_VERDICTS.get(claim.interval_verdict, claim.interval_verdict)
    for frame in (claim.evidence, claim.pooled):
        if "interval_verdict" in frame and len(frame):
            frame["interval_verdict"] = frame["interval_verdict"].replace(QUESTION_VERDICTS)
    return claim


def _beyond_claims(data: StudyData) -> list[Claim]:
    """Questions about the searches beyond the thesis (§7.2's hypothesis that they improve on its hybrid
    search; none is a claim of the thesis): does each beat ONS, does transfer help it, and does MAP-Elites
    cover more of the behaviour grid than the thesis's searches."""
    perf = measures.ne_task_performance(data)
    qd = measures.ne_qd(data)

    def by_method(keys: dict) -> str:
        return f"{METHOD_LABEL[keys['method']]}: all tasks"

    def cells(frame, column, a: dict, b: dict, what: str, extra: dict | None = None) -> list[Cell]:
        return [
            Cell(f"{METHOD_LABEL[m]} {task_label(t)}: {what}",
                 _values(frame, column, method=m, task=t, **a), _values(frame, column, method=m, task=t, **b),
                 {"method": m, "task": t, **(extra or {})}, math.nan)
            for m in data.methods for t in data.tasks
        ]

    performance = _Spec(f"{PERFORMANCE}, first - second", "", pools=(Pool(("method",), by_method),),
                        no_thesis=BEYOND)
    claims = []
    for v in data.beyond:
        name = VARIANT_LABEL[v]
        if "ons" in data.variants:
            claims.append(_claim(
                f"beyond_{v}_beats_ons", f"Beyond the thesis: {name} evolves better teams than ONS (with "
                "transfer)", "§7.2 (not run by the thesis)",
                cells(perf, "performance", {"variant": v, "transfer": "bt"},
                      {"variant": "ons", "transfer": "bt"}, f"{name} vs ONS (BT)"), +1, performance))
        claims.append(_claim(
            f"beyond_{v}_transfer", f"Beyond the thesis: behaviour transfer gives {name} higher final task "
            "performance", "§7.2 (not run by the thesis)",
            cells(perf, "performance", {"variant": v, "transfer": "bt"}, {"variant": v, "transfer": "nt"},
                  f"{name} BT vs NBT"), +1, performance))
    thesis_searches = [v for v in data.variants if v in THESIS_VARIANTS]
    if "me" in data.beyond and thesis_searches and len(qd):
        coverage = [
            cell
            for o in thesis_searches
            for cell in cells(qd, "qd_coverage", {"variant": "me", "transfer": "bt"},
                              {"variant": o, "transfer": "bt"}, f"{VARIANT_LABEL['me']} vs {VARIANT_LABEL[o]}"
                              " (BT)", {"variant": f"me-{o}"})
        ]
        claims.append(_claim(
            "beyond_me_coverage",
            f"Beyond the thesis: {VARIANT_LABEL['me']} covers more of the behaviour grid than the thesis's "
            "searches", "§7.2 (not run by the thesis)", coverage, +1,
            _Spec("share of the behaviour grid's cells filled (BT), ME - other search", "",
                  pools=(Pool(("method",), by_method),), no_thesis=BEYOND)))
    return [_question(c) for c in claims]


def evaluate_claims(data: StudyData) -> list[Claim]:
    """Every headline claim with its verdict on ``data``; the thesis's claims are tested on its five
    searches only, and a study with searches beyond the thesis adds questions about them."""
    thesis = data.with_variants(THESIS_VARIANTS) if data.beyond else data
    perf = measures.ne_task_performance(thesis)
    eff = measures.ne_efficiency(thesis)
    cx = measures.ne_complexity(thesis)
    td = measures.td_task_performance(thesis)
    claims = [
        _hyperneat_beats_neat(thesis, perf),
        *_transfer_claims(thesis, perf, eff),
        *_variant_claims(thesis, perf, cx),
        _gain_claim(thesis, perf),
        *_td_claims(thesis, perf, td),
        _harder_tasks_claim(thesis, perf, td),
    ]
    return claims + (_beyond_claims(data) if data.beyond else [])


def _number(value: float, digits: int, signed: bool = True) -> str:
    if not math.isfinite(value):
        return "n/a"
    return f"{value:+.{digits}f}" if signed else f"{value:.{digits}f}"


def _interval(low: float, high: float, digits: int) -> str:
    if not (math.isfinite(low) and math.isfinite(high)):
        return "n/a"
    return f"[{_number(low, digits)}, {_number(high, digits)}]"


def _effect_cells(r, digits: int) -> str:
    return (
        f"{_number(r.effect, digits)} | {_interval(r.ci_low, r.ci_high, digits)} | "
        f"{_number(r.thesis_effect, digits)} | {r.interval_verdict} |"
    )


def claims_markdown(claims: list[Claim], context: str = "", learning: pd.DataFrame | None = None,
                    learning_tasks: pd.DataFrame | None = None) -> str:
    """The report: context, the verdict rules, one row per claim (both verdicts, the headline effect
    and interval beside the thesis's), the learning check (when given, see :mod:`kat.analysis.checks`),
    then each claim's comparisons with the effect size they could detect and each cell's and pool's
    effect and interval."""
    lines = ["# The thesis's headline claims at this study's scale", ""]
    if context:
        lines += [context, ""]
    lines += [
        __doc__.split("\n\n", 1)[1].strip(),
        "",
        effects_doc.split("\n\n", 1)[1].strip(),
        "",
        "| claim | verdict (tests) | evidence | effect [95 % CI] beside the thesis's | verdict (interval) "
        "| thesis source |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {c.statement} | **{c.verdict}** | {c.summary} | {c.effect_text()} | **{c.interval_verdict}** "
        f"| {c.source} |"
        for c in claims
    ]
    if any(c.id.startswith("beyond_") for c in claims):
        lines += ["", f"{BEYOND_NOTE} Its questions are tested by the same rules, worded supported / "
                  "contradicted / inconclusive."]
    if learning is not None:
        lines += ["", *learning_markdown(learning, learning_tasks)]
    for c in claims:
        lines += ["", f"## {c.statement}", "", f"Verdict: **{c.verdict}** — {c.summary}.", ""]
        lines += [f"Effect: **{c.interval_verdict}** — {c.effect_text()}.", ""]
        if len(c.evidence):
            power = f"detectable \\|d\\| ({POWER:.0%} power)"
            lines += [
                f"| comparison | n | mean a | mean b | p | d | {power} | effect | 95 % CI | thesis | "
                "verdict (interval) |",
                "|---" * 11 + "|",
            ]
            for r in c.evidence.itertuples(index=False):
                mark = " ✓" if r.supports else (" ✗" if r.contradicts else "")
                lines.append(
                    f"| {r.comparison} | {r.n_a}/{r.n_b} | {r.mean_a:.3f} | {r.mean_b:.3f} | "
                    f"{r.p:.3g}{mark} | {r.d:.2f} | {r.detectable_d:.2f} | {_effect_cells(r, c.digits)}"
                )
        if len(c.pooled):
            lines += [
                "",
                "| pooled (mean of the cells' effects) | cells | runs | effect | 95 % CI | thesis | "
                "verdict (interval) |",
                "|---" * 7 + "|",
            ]
            for r in c.pooled.itertuples(index=False):
                runs = f"{r.runs_a}/{r.runs_b}"
                lines.append(f"| {r.comparison} | {r.cells} | {runs} | {_effect_cells(r, c.digits)}")
    return "\n".join(lines) + "\n"


def claims_table(claims: list[Claim]) -> pd.DataFrame:
    """Every comparison (``scope`` cell) and pool (``scope`` pooled) of every claim, with both verdicts."""
    frames = []
    for c in claims:
        if not len(c.evidence):
            continue
        cells = c.evidence.assign(scope="cell", cells=1, runs_a=c.evidence["n_a"], runs_b=c.evidence["n_b"])
        frames.append(
            pd.concat([cells, c.pooled], ignore_index=True).assign(
                claim=c.id, verdict=c.verdict, unit=c.unit, claim_interval_verdict=c.interval_verdict,
                statement=c.statement,
            )
        )
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def write_claims(
    claims: list[Claim], markdown_path: str | Path, csv_path: str | Path | None = None, context: str = "",
    learning: pd.DataFrame | None = None, learning_tasks: pd.DataFrame | None = None,
) -> list[Path]:
    """Write the claims report (Markdown) and, optionally, every comparison and pool behind it (CSV)."""
    written = []
    with atomic_path(markdown_path) as tmp:
        tmp.write_text(claims_markdown(claims, context, learning, learning_tasks))
    written.append(Path(markdown_path))
    if csv_path is not None:
        with atomic_path(csv_path) as tmp:
            tmp.write_text(claims_table(claims).to_csv(index=False))
        written.append(Path(csv_path))
    return written
