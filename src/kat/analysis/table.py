"""One result table: tidy values (CSV), a thesis-shaped Markdown rendering, and the side-by-side view
against the thesis's published numbers."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from kat.analysis.stats import ALPHA
from kat.io import atomic_path

NOT_SIGNIFICANT = "∅"
# The fields of a table kind that carry its headline numbers (compared with the thesis).
VALUE_FIELDS = {
    "mean_sd": ("mean", "sd"),
    "p_value": ("p",),
    "percent": ("value",),
    "effect": ("value",),
    "range": ("min", "max"),
    "number": ("value",),
    "efficiency": ("value",),
}


def table_stem(table_id: str) -> str:
    """The file name stem of a table: ``B.11`` -> ``table_B_11``."""
    return "table_" + table_id.replace(".", "_")


@dataclass
class Table:
    """A table in long form: one row per (row label, column label) with the table kind's fields.

    kinds: ``mean_sd`` (mean, sd, n), ``p_value`` (p, d, n_a, n_b), ``percent`` / ``effect`` / ``number``
    (value), ``range`` (min, max), ``efficiency`` (value, censored, n).
    """

    id: str
    title: str
    kind: str
    rows: list[str]
    columns: list[str]
    long: pd.DataFrame
    caption: str = ""
    notes: list[str] = field(default_factory=list)
    labels: dict[str, str] = field(default_factory=dict)

    @property
    def stem(self) -> str:
        return table_stem(self.id)

    def cell(self, row: str, column: str) -> pd.Series | None:
        hit = self.long[(self.long["row"] == row) & (self.long["column"] == column)]
        return None if hit.empty else hit.iloc[0]

    def wide(self) -> pd.DataFrame:
        """The formatted, thesis-shaped grid (row labels down, column labels across)."""
        grid = pd.DataFrame("", index=self.rows, columns=self.columns)
        for record in self.long.to_dict("records"):
            grid.loc[record["row"], record["column"]] = format_cell(self.kind, record)
        grid.index = [self.labels.get(r, r) for r in grid.index]
        grid.columns = [self.labels.get(c, c) for c in grid.columns]
        return grid

    def markdown(self) -> str:
        lines = [f"## Table {self.id}: {self.title}", ""]
        if self.caption:
            lines += [self.caption, ""]
        lines.append(markdown_grid(self.wide()))
        if self.notes:
            lines += ["", *[f"- {note}" for note in self.notes]]
        return "\n".join(lines) + "\n"


def _number(value, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if isinstance(value, float) and math.isinf(value):
        return "∞" if value > 0 else "-∞"
    return f"{value:.{digits}f}"


def format_p(p) -> str:
    """A p-value as the thesis prints it (1.50×10^-3), marked ∅ when not below 0.05."""
    if p is None or not math.isfinite(p):
        return "n/a"
    mantissa, exponent = f"{p:.2e}".split("e")
    text = f"{mantissa}×10^{int(exponent)}" if p < 0.01 else f"{p:.3f}"
    return f"{text} {NOT_SIGNIFICANT}" if p >= ALPHA else text


def format_cell(kind: str, record: dict) -> str:
    if record.get("diagonal"):
        return "–"
    if kind == "mean_sd":
        return f"{_number(record['mean'])} ± {_number(record['sd'])}"
    if kind == "p_value":
        return format_p(record["p"])
    if kind == "percent":
        return "n/a" if not math.isfinite(record["value"]) else f"{record['value']:.2f}%"
    if kind == "effect":
        return _number(record["value"], 2)
    if kind == "range":
        return f"[{_number(record['min'])}, {_number(record['max'])}]"
    if kind == "efficiency":
        censored, n = int(record.get("censored", 0)), int(record.get("n", 0))
        text = _number(record["value"], int(record.get("digits") or 1))
        return f"{text} ({censored}/{n} censored)" if censored else text
    value = record["value"]
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return _number(value, int(record.get("digits") or 3))


def markdown_grid(grid: pd.DataFrame, corner: str = "") -> str:
    header = [corner, *map(str, grid.columns)]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for label, row in grid.iterrows():
        lines.append("| " + " | ".join([str(label), *map(str, row.tolist())]) + " |")
    return "\n".join(lines)


def side_by_side(table: Table, thesis: pd.DataFrame) -> pd.DataFrame:
    """Thesis value, this study's value and their difference for every cell both have.

    For p-value tables the difference of p is not informative; ``same_verdict`` says whether both are
    (not) significant at 0.05 instead."""
    parts = []
    for fieldname in VALUE_FIELDS[table.kind]:
        if fieldname not in thesis.columns:
            raise KeyError(f"thesis table {table.id} has no field {fieldname!r}")
        ours = table.long[["row", "column", fieldname]].rename(columns={fieldname: "kat"})
        theirs = thesis[["row", "column", fieldname]].rename(columns={fieldname: "thesis"})
        part = theirs.merge(ours, on=["row", "column"], how="inner")
        part.insert(2, "field", fieldname)
        parts.append(part)
    merged = pd.concat(parts, ignore_index=True).astype({"thesis": float, "kat": float})
    # Cells the thesis leaves blank (diagonals, gaps) have nothing to compare.
    merged = merged[merged["thesis"].notna()].reset_index(drop=True)
    if table.kind == "p_value":
        merged["same_verdict"] = (merged["thesis"] < ALPHA) == (merged["kat"] < ALPHA)
    else:
        merged["difference"] = merged["kat"] - merged["thesis"]
    return merged


def _short(value: float) -> str:
    if not math.isfinite(value):
        return "n/a"
    return f"{value:.2e}" if 0 < abs(value) < 0.001 else f"{value:.3f}"


def side_by_side_markdown(table: Table, compared: pd.DataFrame, notes: list[str] | None = None) -> str:
    """The side-by-side in the thesis's shape: each cell reads ``thesis → this study (Δ difference)``."""
    fields = VALUE_FIELDS[table.kind]
    both = compared.dropna(subset=["thesis", "kat"])
    rows = [r for r in table.rows if r in set(compared["row"])]
    columns = [c for c in table.columns if c in set(compared["column"])]
    grid = pd.DataFrame("", index=rows, columns=columns)
    by_cell = {(r, c): part for (r, c), part in compared.groupby(["row", "column"], sort=False)}
    for (r, c), part in by_cell.items():
        values = part.set_index("field")
        if table.kind == "p_value":
            grid.loc[r, c] = f"{format_p(values.at['p', 'thesis'])} → {format_p(values.at['p', 'kat'])}"
        elif table.kind == "range":
            grid.loc[r, c] = (
                f"[{_short(values.at['min', 'thesis'])}, {_short(values.at['max', 'thesis'])}] → "
                f"[{_short(values.at['min', 'kat'])}, {_short(values.at['max', 'kat'])}]"
            )
        else:
            head = fields[0]
            theirs, ours = values.at[head, "thesis"], values.at[head, "kat"]
            delta = f" (Δ {ours - theirs:+.3f})" if math.isfinite(theirs) and math.isfinite(ours) else ""
            grid.loc[r, c] = f"{_short(theirs)} → {_short(ours)}{delta}"
    grid.index = [table.labels.get(r, r) for r in grid.index]
    grid.columns = [table.labels.get(c, c) for c in grid.columns]
    if table.kind == "p_value":
        agree = int(both["same_verdict"].sum())
        summary = f"Same verdict at p < 0.05 in {agree} of {len(both)} cells both report."
    else:
        diff = both["difference"].abs()
        summary = (
            f"{len(both)} values in both; mean |difference| {diff.mean():.3f}, largest {diff.max():.3f}."
            if len(both)
            else "No cell has a value in both."
        )
    lines = [
        f"## Table {table.id}: this study vs the thesis — {table.title}",
        "",
        f"Each cell: thesis → this study. {summary} Fields in the CSV: {', '.join(fields)}.",
        "",
        markdown_grid(grid),
    ]
    if notes:
        lines += ["", "Transcription notes (the thesis as printed):", "", *[f"- {n}" for n in notes]]
    return "\n".join(lines) + "\n"


def write_table(table: Table, out_dir: str | Path, thesis: pd.DataFrame | None = None) -> list[Path]:
    """Write ``<stem>.csv``, ``<stem>.md`` and the side-by-side ``<stem>_vs_thesis.csv/.md`` (which
    says so when the thesis published no such table) atomically; returns the paths written."""
    out = Path(out_dir)
    if thesis is not None:
        compared = side_by_side(table, thesis)
        markdown = side_by_side_markdown(table, compared, list(thesis.attrs.get("notes") or []))
    else:
        compared = pd.DataFrame(columns=["row", "column", "field", "thesis", "kat"])
        markdown = f"## Table {table.id}: {table.title}\n\nThe thesis publishes no such table.\n"
    return [
        write_text(out / f"{table.stem}.csv", table.long.to_csv(index=False)),
        write_text(out / f"{table.stem}.md", table.markdown()),
        write_text(out / f"{table.stem}_vs_thesis.csv", compared.to_csv(index=False)),
        write_text(out / f"{table.stem}_vs_thesis.md", markdown),
    ]


def write_text(path: Path, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return path
