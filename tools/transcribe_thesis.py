"""Transcribe the thesis's published numeric tables into package data (run by hand, once).

    python tools/transcribe_thesis.py [THESIS_TXT] [OUT_JSON]

Defaults: ../shared/thesis/thesis.txt -> src/kat/analysis/published/thesis_tables.json (paths relative to the
repository root). The JSON is the committed artefact; CI never sees the thesis text. Every cell is
transcribed as printed (typos included); the script only adds notes that point the typos out.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_THESIS = ROOT.parent / "shared" / "thesis" / "thesis.txt"
DEFAULT_OUT = ROOT / "src" / "kat" / "analysis" / "published" / "thesis_tables.json"

SOURCE = {
    "title": "Neuro-Evolution Behavior Transfer for Collective Behavior Tasks",
    "kind": "Doctoral thesis (PhD in Computer Science), University of Cape Town",
    "file": "thesis.txt (plain-text extraction of the thesis)",
}

TASKS = ("4v3", "5v3", "5v4", "6v4", "6v5")
METHODS = {"N": "neat", "HN": "hyperneat", "NEAT": "neat", "HyperNEAT": "hyperneat"}
VARIANTS = ("os", "ns", "ons", "gns", "ogn")
NO_VALUE = {"", "-", "--", "–", "—"}
SIGNIFICANCE = 0.05

CAPTION = re.compile(r"^TABLE ([A-Z0-9]+\.\d+): (.*)$")
SCI = re.compile(r"^(\d+(?:\.\d+)?)\s*(?:×|\\times)\s*10\^\{(-?\d+)\}$")
MEAN_SD = re.compile(r"^(\d+(?:\.\d+)?)\s*±\s*(\d+(?:\.\d+)?)$")
RANGE = re.compile(r"^\[\s*(\d+(?:\.\d+)?)\s*,\s*(\d+(?:\.\d+)?)\s*\]$")
PERCENT = re.compile(r"^(\d+(?:\.\d+)?)\s*%$")
PLAIN = re.compile(r"^-?\d+(?:\.\d+)?$")
THRESHOLDS = re.compile(r"^N\s*:\s*(\d+(?:\.\d+)?)\s*/\s*HN\s*:\s*(\d+(?:\.\d+)?)$")
METHOD_VARIANT = re.compile(r"^(N|HN)\((\w+)\)$")


# --- cells -------------------------------------------------------------------------------------------


def _cell(text: str, pattern: re.Pattern, what: str) -> re.Match | None:
    """The match of a printed cell, None for an empty cell; anything else stops the transcription."""
    text = text.strip()
    if text in NO_VALUE:
        return None
    m = pattern.match(text)
    if not m:
        raise ValueError(f"not {what}: {text!r}")
    return m


def plain(text: str) -> int | float | None:
    m = _cell(text, PLAIN, "a plain number")
    return None if m is None else (int(m[0]) if "." not in m[0] else float(m[0]))


def percent(text: str) -> float | None:
    m = _cell(text, PERCENT, "a percentage")
    return None if m is None else float(m[1])


def mean_sd(text: str) -> dict | None:
    m = _cell(text, MEAN_SD, "mean ± sd")
    return None if m is None else {"mean": float(m[1]), "sd": float(m[2])}


def value_range(text: str) -> dict | None:
    m = _cell(text, RANGE, "a [min,max] range")
    return None if m is None else {"min": float(m[1]), "max": float(m[2])}


def p_value(text: str) -> dict | None:
    text = text.strip()
    if text in NO_VALUE:
        return None
    flagged = "\\emptyset" in text or "∅" in text
    bare = text.replace("$", "").replace("\\emptyset", "").replace("∅", "").strip()
    m = SCI.match(bare)
    if m:
        # Through the decimal string, so 1.93×10^{-2} is exactly float("1.93e-2").
        p = float(f"{m[1]}e{m[2]}")
    elif PLAIN.match(bare):
        p = float(bare)
    else:
        raise ValueError(f"not a p-value: {text!r}")
    return {"p": p, "not_significant": flagged}


# --- labels ------------------------------------------------------------------------------------------


def task(text: str) -> str:
    m = re.match(r"^(\d)\s*vs\s*(\d)", text.strip())
    if not m:
        raise ValueError(f"not a task: {text!r}")
    label = f"{m[1]}v{m[2]}"
    if label not in TASKS:
        raise ValueError(f"unexpected task {label!r}")
    return label


def variant(text: str) -> str:
    label = text.strip().lower()
    if label not in VARIANTS:
        raise ValueError(f"not a variant: {text!r}")
    return label


def method_variant(text: str) -> str:
    m = METHOD_VARIANT.match(text.strip())
    if not m:
        raise ValueError(f"not a method(variant) label: {text!r}")
    return f"{METHODS[m[1]]}/{variant(m[2])}"


# --- blocks ------------------------------------------------------------------------------------------


def table_blocks(lines: list[str]) -> dict[str, tuple[str, list[list[str]]]]:
    """Caption and tab-split lines of every table (the non-blank lines just above its caption)."""
    found = {}
    for i, line in enumerate(lines):
        m = CAPTION.match(line)
        if not m:
            continue
        j = i - 1
        while j >= 0 and not lines[j].strip():
            j -= 1
        end = j + 1
        while j >= 0 and lines[j].strip():
            j -= 1
        found[m[1]] = (m[2].strip(), [ln.split("\t") for ln in lines[j + 1 : end]])
    return found


def fields(line: list[str], n: int) -> list[str]:
    """The first n fields after the label, padding missing trailing fields with empty text."""
    values = [f.strip() for f in line[1:]]
    if any(values[n:]):
        raise ValueError(f"more than {n} values in {line!r}")
    return (values + [""] * n)[:n]


def table(
    caption: str, kind: str, rows: list[str], columns: list[str], cells: list, raw: list, **extra
) -> dict:
    if len(cells) != len(rows) or any(len(r) != len(columns) for r in cells):
        raise ValueError(f"cells do not match {len(rows)} rows × {len(columns)} columns: {caption[:40]}")
    if len(set(rows)) != len(rows) or len(set(columns)) != len(columns):
        raise ValueError(f"duplicate labels: {caption[:40]}")
    out = {"caption": caption, "kind": kind}
    out.update({k: v for k, v in extra.items() if k not in ("notes",)})
    out.update({"rows": rows, "columns": columns, "cells": cells, "raw": raw})
    out["notes"] = list(extra.get("notes", []))
    return out


# --- chapter 4 and 5 tables --------------------------------------------------------------------------

A1_ROWS = {
    "NEAT": ("neat", "bt"),
    "HyperNEAT": ("hyperneat", "bt"),
    "NEAT (NBT)": ("neat", "nt"),
    "HyperNEAT (NBT)": ("hyperneat", "nt"),
}


def grouped_by_variant(body: list[list[str]], row_labels: dict, n: int, parse) -> tuple:
    """Tables printed as a variant heading line followed by one line per method (A.1, 4.5)."""
    rows, cells, raw, current = [], [], [], None
    for line in body:
        label = line[0].strip()
        values = fields(line, n)
        if label.lower() in VARIANTS and not any(values):
            current = variant(label)
            continue
        if current is None or label not in row_labels:
            raise ValueError(f"unexpected line {line!r}")
        rows.append("/".join((current, *row_labels[label])))
        cells.append([parse(v) for v in values])
        raw.append([v or None for v in values])
    return rows, cells, raw


def table_a1(caption: str, block: list[list[str]]) -> dict:
    header, *body = block
    columns = [task(h) for h in header[1:]]
    rows, cells, raw = grouped_by_variant(body, A1_ROWS, len(columns), mean_sd)
    return table(
        caption,
        "mean_sd",
        rows,
        columns,
        cells,
        raw,
        measure="task_performance",
        row_keys=["variant", "method", "transfer"],
        column_keys=["task"],
        notes=[
            "Rows printed 'NEAT'/'HyperNEAT' are with behaviour transfer (bt); '(NBT)' rows are no "
            "transfer (nt).",
            "Cells are the average normalised maximum task performance, mean ± sd over 20 runs.",
        ],
    )


def table_4_5(caption: str, block: list[list[str]]) -> dict:
    _, header, *body = block
    columns = [task(h) for h in header[1:]]
    labels = {"NEAT": ("neat",), "HyperNEAT": ("hyperneat",)}
    rows, cells, raw = grouped_by_variant(body, labels, len(columns), percent)
    return table(
        caption,
        "percent",
        rows,
        columns,
        cells,
        raw,
        measure="performance_gain",
        row_keys=["variant", "method"],
        column_keys=["task"],
        notes=["Percentages stored in percent (6.59 means 6.59%): transfer gain of equation 4.2, bt vs nt."],
    )


def table_4_6(caption: str, block: list[list[str]]) -> dict:
    columns = ["threshold/neat", "threshold/hyperneat", "neat/nt", "neat/bt", "hyperneat/nt", "hyperneat/bt"]
    rows, cells, raw, current = [], [], [], None
    for line in block:
        label = line[0].strip()
        if label == "Task":
            current = variant(line[1].split()[0])
            continue
        if not label:  # the "No BT / BT" sub-header
            if [f.strip() for f in line[2:6]] != ["No BT", "BT", "No BT", "BT"]:
                raise ValueError(f"unexpected sub-header {line!r}")
            continue
        values = fields(line, 5)
        m = THRESHOLDS.match(values[0])
        if current is None or not m:
            raise ValueError(f"unexpected line {line!r}")
        rows.append(f"{current}/{task(label)}")
        cells.append([float(m[1]), float(m[2]), *(plain(v) for v in values[1:])])
        raw.append([m[1], m[2], *values[1:]])
    return table(
        caption,
        "number",
        rows,
        columns,
        cells,
        raw,
        measure="efficiency",
        row_keys=["variant", "task"],
        column_keys=["quantity", "qualifier"],
        labels=(
            "Printed as five sub-tables (OS, ONS, NS, GNS, OGN), one per variant. Columns "
            "'threshold/<method>' are the task performance thresholds printed as 'N: x / HN : y'; "
            "'<method>/<transfer>' are the average generations to reach that threshold ('No BT' = nt)."
        ),
        notes=["Row order follows the print: variants OS, ONS, NS, GNS, OGN."],
    )


def table_4_7(caption: str, block: list[list[str]]) -> dict:
    order = None
    rows, cells, raw, current = [], [], [], None
    for line in block:
        label = line[0].strip()
        values = [f.strip() for f in line[1:]]
        if label == "Task Performance":
            current = task(values[0].replace("Keep-Away", "").strip())
            continue
        if not label:
            if values[0] == "Generations":
                continue
            order = [variant(v) for v in values[:10]]
            continue
        values = fields(line, 10)
        rows.append(f"{current}/{label}")
        cells.append([plain(v) for v in values])
        raw.append([v or None for v in values])
    if order is None or order[:5] != order[5:]:
        raise ValueError("table 4.7 header")
    columns = [f"generations/{v}" for v in order[:5]] + [f"complexity/{v}" for v in order[5:]]
    notes = [
        "Rows '<task>/<level>': the 5-percentile task performance group printed in the left column.",
        "'generations/<variant>': average generations to evolve the fittest behaviours of that group; "
        "'complexity/<variant>': their average normalised CPPN complexity (HyperNEAT, with transfer).",
    ]
    for r, row in zip(rows, cells):
        for v in order[:5]:
            gen, cplx = row[columns.index(f"generations/{v}")], row[columns.index(f"complexity/{v}")]
            if (gen is None) != (cplx is None):
                notes.append(
                    f"Thesis inconsistency: row {r} prints generations/{v} = {gen} but "
                    f"complexity/{v} = {cplx} (one of the pair is '-'); kept as printed."
                )
    notes.append(
        "Prose (section 4.5.6) says the fittest 6vs5 OS behaviours in [0.65, 0.70] took 80 generations; "
        "the table prints 86 (row 6v5/0.65). Table value kept."
    )
    return table(
        caption,
        "number",
        rows,
        columns,
        cells,
        raw,
        measure="complexity_by_performance_level",
        row_keys=["task", "performance_level"],
        column_keys=["quantity", "variant"],
        notes=notes,
    )


def table_4_8(caption: str, block: list[list[str]]) -> dict:
    _, header, *body = block
    columns = [variant(h) for h in header[1:]]
    rows = [task(line[0]) for line in body]
    raw = [[v or None for v in fields(line, len(columns))] for line in body]
    cells = [[mean_sd(v or "") for v in r] for r in raw]
    return table(
        caption,
        "mean_sd",
        rows,
        columns,
        cells,
        raw,
        measure="solution_complexity",
        method="hyperneat",
        transfer="bt",
        row_keys=["task"],
        column_keys=["variant"],
        notes=[
            "Average normalised network complexity of HyperNEAT variants with transfer, mean ± sd.",
            "5vs3 GNS prints '0.771 ± 0.42' (sd one order of magnitude above every other sd; likely a typo "
            "for 0.042). Kept as printed: sd = 0.42.",
        ],
    )


def table_4_9(caption: str, block: list[list[str]]) -> dict:
    _, header, _minmax, *body = block
    columns = [variant(h) for h in header[1:]]
    rows, cells, raw = [], [], []
    for line in body:
        label = line[0].strip()
        values = fields(line, len(columns))
        if not label and values[0] == "Mean Network Complexity":
            continue
        rows.append(task(label) if label else "mean")
        cells.append([value_range(v) for v in values])
        raw.append([v or None for v in values])
    if rows[-1] != "mean" or rows.count("mean") != 1:
        raise ValueError("table 4.9 mean row")
    notes = [
        "Cells are [average minimum, average maximum] normalised network complexity at generation 100 "
        "over 20 runs (HyperNEAT, with transfer).",
        "Row 'mean' is the printed 'Mean Network Complexity' row (the thesis's mean over the five tasks).",
        "Prose (section 4.5.6) quotes 5vs3 NS as [0.447, 0.538] and ONS as [0.466, 0.538]; the table prints "
        "[0.447,0.539] and [0.466,0.548]. Table values kept.",
        "Prose quotes 5vs4 GNS as [0.457, 0.527] (a copy of the NS range); the table prints [0.663,0.907].",
    ]
    for j, col in enumerate(columns):
        for key in ("min", "max"):
            mean = sum(cells[i][j][key] for i in range(len(rows) - 1)) / (len(rows) - 1)
            printed = cells[-1][j][key]
            if abs(mean - printed) > 0.0005 + 1e-9:
                notes.append(
                    f"Mean row {col} {key} prints {printed} but the five task rows average {mean:.4f}."
                )
    return table(
        caption,
        "range",
        rows,
        columns,
        cells,
        raw,
        measure="solution_complexity_range",
        method="hyperneat",
        transfer="bt",
        row_keys=["task"],
        column_keys=["variant"],
        notes=notes,
    )


def table_5_5(caption: str, block: list[list[str]]) -> dict:
    _, sub, *body = block
    if [f.strip() for f in sub[2:6]] != ["No BT", "BT", "No BT", "BT"]:
        raise ValueError("table 5.5 sub-header")
    columns = ["threshold", "q/nt", "q/bt", "sarsa/nt", "sarsa/bt"]
    rows, cells, raw = [], [], []
    first = [f.strip() for f in body[0]]
    # The 4vs3 line is broken in the text extraction: "<tab><tab>4 vs 3<tab>0.418<tab>35<tab>19".
    if first != ["", "", "4 vs 3", "0.418", "35", "19"]:
        raise ValueError(f"table 5.5 first line changed: {first!r}")
    rows.append("4v3")
    cells.append([0.418, 35, 19, 10, 6])
    raw.append(["0.418", "35", "19", None, None])
    for line in body[1:]:
        values = fields(line, 5)
        rows.append(task(line[0]))
        cells.append([plain(v) for v in values])
        raw.append([v or None for v in values])
    return table(
        caption,
        "number",
        rows,
        columns,
        cells,
        raw,
        measure="efficiency",
        row_keys=["task"],
        column_keys=None,
        labels="'threshold' = task performance threshold; '<algorithm>/<transfer>' with q = Q-Learning(λ), "
        "sarsa = SARSA(λ), nt = 'No BT', bt = 'BT'.",
        units="episodes / 150 (as printed: 'Search Efficiency Episodes x 150'); threshold is normalised",
        reconstructed=[["4v3", "sarsa/nt"], ["4v3", "sarsa/bt"]],
        notes=[
            "Efficiency values are printed in units of 150 episodes (35 means 35 × 150 = 5250 episodes).",
            "Row 4v3 is garbled in the text extraction: the line reads '4 vs 3  0.418  35  19' shifted two "
            "columns right, and the SARSA cells are missing. Reconstructed from the prose (section 5.5.2): "
            "Q-Learning nt 5250 = 35 × 150 and bt 2850 = 19 × 150 (agreeing with the printed 35 and 19), "
            "SARSA nt 1500 = 10 × 150 and bt 900 = 6 × 150. raw holds null for the two reconstructed SARSA "
            "cells.",
            "Section 5.5.3 restates the 4vs3 numbers as '1500 and 900 for SARSA with and without behavior "
            "transfer, respectively' (the reverse order of section 5.5.2); the reconstruction follows 5.5.2 "
            "(900 with transfer), which is also the order of every other task (bt < nt).",
            "Prose confirms row 6v5: SARSA 1200/1800 and Q-Learning 2100/6300 episodes (bt/nt) = 8/12 and "
            "14/42.",
        ],
    )


def table_5_6(caption: str, block: list[list[str]]) -> dict:
    _, header, *body = block
    columns = [task(h) for h in header[1:]]
    labels = {"SARSA(λ)": "sarsa", "Q-Learning(λ)": "q"}
    rows = [labels[line[0].strip()] for line in body]
    raw = [[v or None for v in fields(line, len(columns))] for line in body]
    cells = [[percent(v or "") for v in r] for r in raw]
    return table(
        caption,
        "percent",
        rows,
        columns,
        cells,
        raw,
        measure="performance_gain",
        row_keys=["algorithm"],
        column_keys=["task"],
        notes=[
            "Rows: sarsa = SARSA(λ), q = Q-Learning(λ). Percentages stored in percent; jump-start benefit of "
            "equation 5.4, bt over nt."
        ],
    )


# --- appendix B and C: Mann-Whitney p-values ---------------------------------------------------------

B_MEASURE = {
    **{f"B.{i}": ("efficiency", "bt") for i in range(1, 6)},
    **{f"B.{i}": ("efficiency", "nt") for i in range(6, 11)},
    **{f"B.{i}": ("task_performance", "bt") for i in range(11, 16)},
    **{f"B.{i}": ("task_performance", "nt") for i in range(16, 21)},
    **{f"C.{i}": ("solution_complexity", "bt") for i in range(1, 6)},
}


def table_p(tid: str, caption: str, block: list[list[str]]) -> dict:
    header, *body = block
    if header[0].strip() != "Method":
        raise ValueError(f"{tid} header {header!r}")
    columns = [method_variant(h) for h in header[1:]]
    rows = [method_variant(line[0]) for line in body]
    raw = [[v or None for v in fields(line, len(columns))] for line in body]
    cells = [[p_value(v or "") for v in r] for r in raw]
    measure, column_transfer = B_MEASURE[tid]
    symmetric = column_transfer == "bt"
    notes = [
        "Cells are Mann-Whitney u test p-values; not_significant is true where the thesis printed ∅ "
        f"(not significantly different at p < {SIGNIFICANCE}). Dashes are null.",
        "Rows are methods/variants with transfer (bt); columns are with "
        + ("transfer (bt)." if symmetric else "no transfer (nt)."),
    ]
    no_column = [r for r in rows if r not in columns]
    no_row = [c for c in columns if c not in rows]
    if no_column or no_row:
        parts = [f"{len(rows)} rows × {len(columns)} columns"]
        if no_column:
            parts.append(f"the header has no column for {', '.join(no_column)} though those rows are printed")
        if no_row:
            parts.append(f"no row is printed for {', '.join(no_row)} although those columns are")
        notes.append("As printed: " + "; ".join(parts) + ".")
    notes.extend(p_table_findings(rows, columns, cells, raw, symmetric))
    return table(
        caption,
        "p_value",
        rows,
        columns,
        cells,
        raw,
        measure=measure,
        task=task(re.search(r"(\dvs\d) Keep-Away", caption)[1]),
        test="mann_whitney_u",
        row_transfer="bt",
        column_transfer=column_transfer,
        row_keys=["method", "variant"],
        column_keys=["method", "variant"],
        notes=notes,
    )


def p_table_findings(rows, columns, cells, raw, symmetric: bool) -> list[str]:
    """Notes on where the printed p-values contradict their own ∅ flags, diagonal or mirror cells."""
    notes = []
    for r, row_cells, row_raw in zip(rows, cells, raw):
        for c, cell, printed in zip(columns, row_cells, row_raw):
            diagonal = symmetric and r == c
            if cell is None:
                if not diagonal:
                    notes.append(f"Thesis inconsistency: ({r}, {c}) prints {printed!r}, no value for a pair.")
                continue
            if diagonal:
                notes.append(f"Thesis inconsistency: diagonal ({r}, {c}) prints a value {printed!r}.")
            if cell["not_significant"] and cell["p"] < SIGNIFICANCE:
                notes.append(
                    f"Thesis inconsistency: ({r}, {c}) = {printed} is marked ∅ but p < {SIGNIFICANCE}."
                )
            if not cell["not_significant"] and cell["p"] >= SIGNIFICANCE:
                notes.append(
                    f"Thesis inconsistency: ({r}, {c}) = {printed} has p ≥ {SIGNIFICANCE} but no ∅ mark."
                )
    if symmetric:
        index = {(r, c): cells[i][j] for i, r in enumerate(rows) for j, c in enumerate(columns)}
        for i, r in enumerate(rows):
            for j, c in enumerate(columns):
                mirror = (c, r)
                if r >= c or mirror not in index:
                    continue
                a, b = cells[i][j], index[mirror]
                if a is None or b is None:
                    continue
                if a["p"] != b["p"] or a["not_significant"] != b["not_significant"]:
                    notes.append(
                        f"Thesis inconsistency: ({r}, {c}) = {raw[i][j]} but its mirror ({c}, {r}) = "
                        f"{raw[rows.index(c)][columns.index(r)]}."
                    )
    return notes


# --- appendix D: Cohen's d ---------------------------------------------------------------------------


def table_d_pairs(tid: str, caption: str, block: list[list[str]]) -> dict:
    top, header, *body = block
    if top[1].strip() != "HyperNEAT" or top[6].strip() != "NEAT":
        raise ValueError(f"{tid} header {top!r}")
    tasks = [task(h) for h in header[1:]]
    columns = [f"hyperneat/{t}" for t in tasks[:5]] + [f"neat/{t}" for t in tasks[5:]]
    rows = []
    for line in body:
        a, b = line[0].strip().split("-")
        rows.append(f"{variant(a)}-{variant(b)}")
    raw = [[v or None for v in fields(line, len(columns))] for line in body]
    cells = [[plain(v or "") for v in r] for r in raw]
    measure = "task_performance" if tid == "D.1" else "efficiency"
    notes = [
        "Cells are Cohen's d effect sizes between the two variants of the row pair (as printed, e.g. "
        "'ns-os' = NS vs OS), for the method and task of the column, both with transfer.",
    ]
    if tid == "D.1":
        notes += [
            "hyperneat/5v4 of os-ons prints '0.1' with one decimal (every other cell has two); kept as 0.1.",
            "Prose says HyperNEAT GNS vs OGN averages d < 0.33; the printed HyperNEAT gns-ogn row averages "
            "0.53.",
        ]
    else:
        notes += [
            "Caption says 'HyperNEAT variants' but the table prints both HyperNEAT and NEAT columns.",
            "Prose (appendix D) attributes GNS vs OGN 6vs4/6vs5 d = 0.13/0.12 to NEAT and ONS vs OS 5vs3 "
            "d = 0.12 to NEAT and 6vs4 d = 0.14 to HyperNEAT; the table prints those values in the other "
            "method's columns (hyperneat/6v4, hyperneat/6v5, hyperneat/5v3, neat/6v4).",
        ]
    return table(
        caption,
        "effect_size",
        rows,
        columns,
        cells,
        raw,
        measure=measure,
        test="cohens_d",
        transfer="bt",
        row_keys=["pair"],
        column_keys=["method", "task"],
        notes=notes,
    )


def table_d_transfer(tid: str, caption: str, block: list[list[str]]) -> dict:
    top, header, *body = block
    if top[1].strip() != "HyperNEAT" or top[6].strip() != "NEAT":
        raise ValueError(f"{tid} header {top!r}")
    variants = [variant(h) for h in header[1:]]
    columns = [f"hyperneat/{v}" for v in variants[:5]] + [f"neat/{v}" for v in variants[5:]]
    rows = [variant(line[0]) for line in body]
    raw = [[v or None for v in fields(line, len(columns))] for line in body]
    cells = [[plain(v or "") for v in r] for r in raw]
    number = int(tid.split(".")[1])
    measure = "task_performance" if number <= 6 else "efficiency"
    notes = [
        "Cells are Cohen's d effect sizes: row variant with transfer (bt) vs column method/variant without "
        "transfer (nt); HyperNEAT columns compare HyperNEAT rows, NEAT columns NEAT rows.",
    ]
    for i, r in enumerate(rows):
        empty = [c for c, v in zip(columns, cells[i]) if v is None]
        if empty:
            notes.append(f"Row {r} prints no value for {', '.join(empty)} (empty cells in the thesis); null.")
    for i in range(len(rows)):
        for k in range(i + 1, len(rows)):
            for half in ("hyperneat", "neat"):
                idx = [j for j, c in enumerate(columns) if c.startswith(half + "/")]
                a, b = [cells[i][j] for j in idx], [cells[k][j] for j in idx]
                if None not in a and a == b:
                    notes.append(
                        f"Rows {rows[i]} and {rows[k]} print identical {half} halves ({a}); likely a copy "
                        "error in the thesis, kept as printed."
                    )
    if tid == "D.6":
        notes.append(
            "Prose cites 'NEAT and HyperNEAT ONS variants in 6vs5 ... d=0.83 and d=1.15, respectively'; "
            "the table prints hyperneat/ons = 0.83 and neat/ons = 1.15 for row ons (methods swapped in the "
            "prose)."
        )
    if tid == "D.11":
        notes.append(
            "Prose cites 'NEAT and HyperNEAT ONS variants in 6vs5 ... d=0.87 and d=0.40, respectively'; "
            "the table prints hyperneat/ons = 0.87 and neat/ons = 0.40 for row ons (methods swapped in the "
            "prose)."
        )
    return table(
        caption,
        "effect_size",
        rows,
        columns,
        cells,
        raw,
        measure=measure,
        task=task(re.search(r"in (\dvs\d) keep-away", caption)[1]),
        test="cohens_d",
        row_transfer="bt",
        column_transfer="nt",
        row_keys=["variant"],
        column_keys=["method", "variant"],
        notes=notes,
    )


# --- main --------------------------------------------------------------------------------------------


def transcribe(text: str) -> dict:
    blocks = table_blocks(text.splitlines())
    builders = {
        "A.1": table_a1,
        "4.5": table_4_5,
        "4.6": table_4_6,
        "4.7": table_4_7,
        "4.8": table_4_8,
        "4.9": table_4_9,
        "5.5": table_5_5,
        "5.6": table_5_6,
    }
    tables = {}
    for tid, build in builders.items():
        tables[tid] = build(*blocks[tid])
    for tid in [f"B.{i}" for i in range(1, 21)] + [f"C.{i}" for i in range(1, 6)]:
        tables[tid] = table_p(tid, *blocks[tid])
    for i in range(1, 13):
        tid = f"D.{i}"
        build = table_d_pairs if i in (1, 12) else table_d_transfer
        tables[tid] = build(tid, *blocks[tid])
    copied = (
        "Row neat/ogn of B.1 (bt vs bt) repeats B.6's row neat/ogn (bt vs nt) in its first six cells "
        "(3.04×10^{-4}, 2.20 vs 2.21×10^{-7}, 5.88×10^{-5}, 6.78×10^{-8}, 5.50×10^{-3}, 6.79×10^{-8}); "
        "possibly copied between the tables in the thesis. Kept as printed."
    )
    tables["B.1"]["notes"].append(copied)
    tables["B.6"]["notes"].append(copied)
    return {
        "source": SOURCE,
        "format": {
            "labels": "tasks 4v3..6v5; methods neat, hyperneat; variants os, ns, ons, gns, ogn; transfer bt "
            "(behaviour transfer) / nt (no transfer: the thesis's 'NBT' and 'No BT'); algorithms sarsa, q. "
            "Multi-key labels join their parts with '/' in the order given by row_keys / column_keys.",
            "cells": "cells[i][j] belongs to rows[i], columns[j]; null where nothing (or a dash) was "
            "printed. mean_sd: {mean, sd}; p_value: {p, not_significant} (not_significant = ∅ printed); "
            "range: {min, max}; percent: number in percent; number, effect_size: number.",
            "raw": "raw[i][j] is the cell text as printed (null when empty), kept for significant digits.",
        },
        "tables": tables,
    }


def pretty(obj, depth: int = 0) -> str:
    """JSON with one line per table row, so the committed file reads (and diffs) like the tables."""
    pad, inner = " " * depth, " " * (depth + 1)
    flat = json.dumps(obj, ensure_ascii=False)
    if not isinstance(obj, (dict, list)) or len(flat) <= 100 or _is_row(obj):
        return flat
    if isinstance(obj, list):
        return "[\n" + ",\n".join(inner + pretty(v, depth + 1) for v in obj) + "\n" + pad + "]"
    items = (inner + json.dumps(k) + ": " + pretty(v, depth + 1) for k, v in obj.items())
    return "{\n" + ",\n".join(items) + "\n" + pad + "}"


def _is_row(obj) -> bool:
    def flat(v) -> bool:
        return not isinstance(v, (dict, list))

    return isinstance(obj, list) and all(
        flat(v) or (isinstance(v, dict) and all(map(flat, v.values()))) for v in obj
    )


def main(argv: list[str]) -> None:
    thesis = Path(argv[1]) if len(argv) > 1 else DEFAULT_THESIS
    out = Path(argv[2]) if len(argv) > 2 else DEFAULT_OUT
    data = transcribe(thesis.read_text(encoding="utf-8"))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(pretty(data) + "\n", encoding="utf-8")
    print(f"wrote {len(data['tables'])} tables to {out}")


if __name__ == "__main__":
    main(sys.argv)
