"""The thesis's headline claims, each tested against this study's data with a computed verdict.

A claim is a set of two-sample comparisons with a claimed direction. Verdict rules (docs/analysis.md):
``reproduced`` when at least half of the comparisons are significant (p < 0.05) in the claimed direction
and at most a tenth are significant against it; ``not reproduced`` when significant comparisons against
the claim are at least a tenth of all and at least as many as those for it (and there is at least one,
so one chance result among many does not refute a claim); otherwise ``inconclusive``,
which is also the verdict when no comparison could reach p < 0.05 at these sample sizes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from statistics import median

import numpy as np
import pandas as pd

from kat.analysis import measures
from kat.analysis.checks import learning_markdown
from kat.analysis.data import METHOD_LABEL, StudyData, task_key
from kat.analysis.labels import key_label, task_label
from kat.analysis.stats import ALPHA, POWER, compare, detectable_effect
from kat.io import atomic_path

REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"
GAIN_RANGE = (4.0, 11.0)


@dataclass
class Claim:
    """One headline claim: its comparisons (``evidence``), the verdict and a one-line summary."""

    id: str
    statement: str
    source: str
    verdict: str
    summary: str
    evidence: pd.DataFrame = field(default_factory=pd.DataFrame)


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


def _claim(claim_id: str, statement: str, source: str, rows: list[dict]) -> Claim:
    evidence = pd.DataFrame(
        rows,
        columns=[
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
        ],
    )
    verdict, summary = verdict_of(evidence)
    return Claim(claim_id, statement, source, verdict, summary, evidence)


def _values(frame: pd.DataFrame, column: str, **where) -> list[float]:
    mask = np.ones(len(frame), dtype=bool)
    for key, value in where.items():
        mask &= (frame[key] == value).to_numpy()
    return frame.loc[mask, column].tolist()


def _hyperneat_beats_neat(data: StudyData, perf: pd.DataFrame) -> Claim:
    rows = [
        _comparison(
            f"{v.upper()} {task_label(t)} {tr}: HyperNEAT vs NEAT",
            _values(perf, "performance", method="hyperneat", variant=v, task=t, transfer=tr),
            _values(perf, "performance", method="neat", variant=v, task=t, transfer=tr),
            +1,
        )
        for v in data.variants
        for t in data.tasks
        for tr in ("bt", "nt")
    ]
    return _claim(
        "hyperneat_beats_neat",
        "HyperNEAT evolves better keepaway teams than NEAT",
        "Table A.1, B.11-B.15",
        rows,
    )


def _transfer_claims(data: StudyData, perf: pd.DataFrame, eff: pd.DataFrame) -> list[Claim]:
    cells = [(m, v, t) for m in data.methods for v in data.variants for t in data.tasks]
    effective = [
        _comparison(
            f"{key_label(f'{m}/{v}')} {task_label(t)}: BT vs NBT",
            _values(perf, "performance", method=m, variant=v, task=t, transfer="bt"),
            _values(perf, "performance", method=m, variant=v, task=t, transfer="nt"),
            +1,
        )
        for m, v, t in cells
    ]
    efficient = [
        _comparison(
            f"{key_label(f'{m}/{v}')} {task_label(t)}: BT vs NBT generations",
            _values(eff, "generations", method=m, variant=v, task=t, transfer="bt"),
            _values(eff, "generations", method=m, variant=v, task=t, transfer="nt"),
            -1,
        )
        for m, v, t in cells
    ]
    return [
        _claim(
            "transfer_effectiveness",
            "Behaviour transfer gives higher final task performance than evolving from scratch",
            "Table A.1, B.16-B.20",
            effective,
        ),
        _claim(
            "transfer_efficiency",
            "Behaviour transfer reaches the task-performance threshold in fewer generations",
            "Table 4.6, B.6-B.10",
            efficient,
        ),
    ]


def _variant_claims(data: StudyData, perf: pd.DataFrame, cx: pd.DataFrame) -> list[Claim]:
    def versus(frame, column, best, others, claimed, what):
        return [
            _comparison(
                f"{METHOD_LABEL[m]} {task_label(t)}: {best.upper()} vs {o.upper()} {what}",
                _values(frame, column, method=m, variant=best, task=t, transfer="bt"),
                _values(frame, column, method=m, variant=o, task=t, transfer="bt"),
                claimed,
            )
            for m in data.methods
            for t in data.tasks
            for o in others
            if o in data.variants
        ]

    present = set(data.variants)
    ons = (
        versus(perf, "performance", "ons", [v for v in data.variants if v != "ons"], +1, "performance")
        if "ons" in present
        else []
    )
    worst = []
    for bad in ("gns", "ogn"):
        if bad in present:
            worst += versus(perf, "performance", bad, ["os", "ns", "ons"], -1, "performance")
    simple = []
    for lean in ("ns", "ons"):
        if lean in present:
            simple += versus(cx, "normalised", lean, ["os", "gns", "ogn"], -1, "complexity")
    complex_ = (
        versus(cx, "normalised", "gns", ["os", "ns", "ons", "ogn"], +1, "complexity")
        if "gns" in present
        else []
    )
    return [
        _claim(
            "ons_best", "ONS is the best search variant (highest task performance)", "Table A.1, D.1", ons
        ),
        _claim(
            "gns_ogn_worst",
            "GNS and OGN are the worst variants (lowest task performance)",
            "Table A.1, D.1",
            worst,
        ),
        _claim("ns_ons_simplest", "NS and ONS evolve the simplest networks", "Table 4.8, C.1-C.5", simple),
        _claim("gns_most_complex", "GNS evolves the most complex networks", "Table 4.8, C.1-C.5", complex_),
    ]


def _gain_claim(data: StudyData, perf: pd.DataFrame) -> Claim:
    gains, rows = [], []
    for m in data.methods:
        for v in data.variants:
            for t in data.tasks:
                bt = _values(perf, "performance", method=m, variant=v, task=t, transfer="bt")
                nt = _values(perf, "performance", method=m, variant=v, task=t, transfer="nt")
                gain = measures.performance_gain(bt, nt)
                rows.append(
                    _comparison(f"{key_label(f'{m}/{v}')} {task_label(t)}: gain {gain:.2f}%", bt, nt, +1)
                )
                if math.isfinite(gain):
                    gains.append(gain)
    evidence = pd.DataFrame(rows)
    lo, hi = GAIN_RANGE
    statement = "Behaviour transfer improves task performance by about 4-11% (eq. 4.2)"
    if not gains:
        return Claim(
            "gain_4_to_11", statement, "Table 4.5", INCONCLUSIVE, "no gain could be computed", evidence
        )
    inside = sum(lo <= g <= hi for g in gains)
    mid = median(gains)
    summary = (
        f"median gain {mid:.2f}% over {len(gains)} method x variant x task cells (range "
        f"{min(gains):.2f}% to {max(gains):.2f}%); {inside} of {len(gains)} within {lo:g}-{hi:g}%"
    )
    if not (evidence["min_p"] < ALPHA).any():
        # Means of so few runs per cell are too noisy to place a gain inside a 7-point band.
        summary += (
            f"; with {int(evidence['n_a'].max())} runs per sample no BT vs NBT difference can be significant"
        )
        return Claim("gain_4_to_11", statement, "Table 4.5", INCONCLUSIVE, summary, evidence)
    verdict = REPRODUCED if lo <= mid <= hi else NOT_REPRODUCED
    return Claim("gain_4_to_11", statement, "Table 4.5", verdict, summary, evidence)


def _td_claims(data: StudyData, perf: pd.DataFrame, td: pd.DataFrame) -> list[Claim]:
    sarsa = (
        [
            _comparison(
                f"{task_label(t)} {tr}: SARSA vs Q",
                _values(td, "performance", algorithm="sarsa", task=t, transfer=tr),
                _values(td, "performance", algorithm="q", task=t, transfer=tr),
                +1,
            )
            for t in data.tasks
            for tr in ("bt", "nt")
        ]
        if {"sarsa", "q"} <= set(data.algorithms)
        else []
    )
    ne = [
        _comparison(
            f"{task_label(t)}: {key_label(f'{m}/{v}')} vs {key_label(a)}",
            _values(perf, "performance", method=m, variant=v, task=t, transfer="bt"),
            _values(td, "performance", algorithm=a, task=t, transfer="bt"),
            +1,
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
        ),
        _claim(
            "ne_beats_td", "Neuro-evolution beats TD learning in task performance", "Figures 5.2, 5.3", ne
        ),
    ]


def _harder_tasks_claim(data: StudyData, perf: pd.DataFrame, td: pd.DataFrame) -> Claim:
    rows = []
    tasks = sorted(data.tasks, key=task_key)
    if len(tasks) >= 2:
        easy, hard = tasks[0], tasks[-1]
        for m in data.methods:
            for v in data.variants:
                for tr in ("bt", "nt"):
                    rows.append(
                        _comparison(
                            f"{key_label(f'{m}/{v}/{tr}')}: {task_label(easy)} vs {task_label(hard)}",
                            _values(perf, "performance", method=m, variant=v, task=easy, transfer=tr),
                            _values(perf, "performance", method=m, variant=v, task=hard, transfer=tr),
                            +1,
                        )
                    )
        for a in data.algorithms:
            for tr in ("bt", "nt"):
                rows.append(
                    _comparison(
                        f"{key_label(f'{a}/{tr}')}: {task_label(easy)} vs {task_label(hard)}",
                        _values(td, "performance", algorithm=a, task=easy, transfer=tr),
                        _values(td, "performance", algorithm=a, task=hard, transfer=tr),
                        +1,
                    )
                )
    return _claim(
        "harder_tasks_lower",
        "Task performance falls as tasks get harder (easiest vs hardest task)",
        "Table A.1, Figure 5.1",
        rows,
    )


def evaluate_claims(data: StudyData) -> list[Claim]:
    """Every headline claim with its verdict on ``data``."""
    perf = measures.ne_task_performance(data)
    eff = measures.ne_efficiency(data)
    cx = measures.ne_complexity(data)
    td = measures.td_task_performance(data)
    return [
        _hyperneat_beats_neat(data, perf),
        *_transfer_claims(data, perf, eff),
        *_variant_claims(data, perf, cx),
        _gain_claim(data, perf),
        *_td_claims(data, perf, td),
        _harder_tasks_claim(data, perf, td),
    ]


def claims_markdown(claims: list[Claim], context: str = "", learning: pd.DataFrame | None = None,
                    learning_tasks: pd.DataFrame | None = None) -> str:
    """The report: context, the verdict rules, one row per claim, the learning check (when given, see
    :mod:`kat.analysis.checks`), then each claim's comparisons with the effect size they could detect."""
    lines = ["# The thesis's headline claims at this study's scale", ""]
    if context:
        lines += [context, ""]
    lines += [
        __doc__.split("\n\n", 1)[1].strip(),
        "",
        "| claim | verdict | evidence | thesis source |",
        "|---|---|---|---|",
    ]
    lines += [f"| {c.statement} | **{c.verdict}** | {c.summary} | {c.source} |" for c in claims]
    if learning is not None:
        lines += ["", *learning_markdown(learning, learning_tasks)]
    for c in claims:
        lines += ["", f"## {c.statement}", "", f"Verdict: **{c.verdict}** — {c.summary}.", ""]
        if len(c.evidence):
            power = f"detectable \\|d\\| ({POWER:.0%} power)"
            lines += [f"| comparison | n | mean a | mean b | p | d | {power} |", "|---" * 7 + "|"]
            for r in c.evidence.itertuples(index=False):
                mark = " ✓" if r.supports else (" ✗" if r.contradicts else "")
                lines.append(
                    f"| {r.comparison} | {r.n_a}/{r.n_b} | {r.mean_a:.3f} | {r.mean_b:.3f} | "
                    f"{r.p:.3g}{mark} | {r.d:.2f} | {r.detectable_d:.2f} |"
                )
    return "\n".join(lines) + "\n"


def write_claims(
    claims: list[Claim], markdown_path: str | Path, csv_path: str | Path | None = None, context: str = "",
    learning: pd.DataFrame | None = None, learning_tasks: pd.DataFrame | None = None,
) -> list[Path]:
    """Write the claims report (Markdown) and, optionally, every comparison behind it (CSV)."""
    written = []
    with atomic_path(markdown_path) as tmp:
        tmp.write_text(claims_markdown(claims, context, learning, learning_tasks))
    written.append(Path(markdown_path))
    if csv_path is not None:
        frames = [c.evidence.assign(claim=c.id, verdict=c.verdict) for c in claims if len(c.evidence)]
        table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
        with atomic_path(csv_path) as tmp:
            tmp.write_text(table.to_csv(index=False))
        written.append(Path(csv_path))
    return written
