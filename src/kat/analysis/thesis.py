"""The thesis's published tables, transcribed as printed (see tools/transcribe_thesis.py)."""

from __future__ import annotations

import json
from functools import cache
from importlib.resources import files

import pandas as pd

DATA_FILE = "thesis_tables.json"

THESIS_TABLE_IDS: tuple[str, ...] = (
    "A.1",
    "4.5",
    "4.6",
    "4.7",
    "4.8",
    "4.9",
    "5.5",
    "5.6",
    *(f"B.{i}" for i in range(1, 21)),
    *(f"C.{i}" for i in range(1, 6)),
    *(f"D.{i}" for i in range(1, 13)),
)

# The value columns of the long frame, by table kind.
VALUE_FIELDS: dict[str, tuple[str, ...]] = {
    "mean_sd": ("mean", "sd"),
    "p_value": ("p", "not_significant"),
    "range": ("min", "max"),
    "percent": ("value",),
    "number": ("value",),
    "effect_size": ("value",),
}


@cache
def _load() -> dict:
    text = files("kat.analysis").joinpath("published", DATA_FILE).read_text(encoding="utf-8")
    return json.loads(text)


def load_thesis_tables() -> dict:
    """The whole transcription: {"source", "format", "tables": {table_id: table}} (cached; do not mutate)."""
    return _load()


def _table(table_id: str) -> dict:
    tables = _load()["tables"]
    if table_id not in tables:
        raise KeyError(f"no thesis table {table_id!r}; known: {', '.join(tables)}")
    return tables[table_id]


def _key_columns(table: dict) -> list[tuple[str, str, int]]:
    """(frame column, axis, part index) for each key a row/column label is made of."""
    row_keys, column_keys = table.get("row_keys") or [], table.get("column_keys") or []
    shared = set(row_keys) & set(column_keys)
    out = []
    for axis, keys in (("row", row_keys), ("column", column_keys)):
        labels = table["rows"] if axis == "row" else table["columns"]
        # An axis whose labels do not all split into its keys (5.5's "threshold") gets no key columns.
        if not keys or any(len(label.split("/")) != len(keys) for label in labels):
            continue
        out += [(f"{axis}_{k}" if k in shared else k, axis, i) for i, k in enumerate(keys)]
    return out


def thesis_table(table_id: str) -> pd.DataFrame:
    """One thesis table in long format: one line per printed cell, empty cells included as missing values.

    Columns: ``row``, ``column`` (the labels), one column per label key (``row_keys`` / ``column_keys``;
    prefixed ``row_`` / ``column_`` when both axes share a key, as in the B and C tables), the value fields of
    the table's kind (mean/sd, p/not_significant, min/max or value) and ``raw`` (the printed text).
    ``attrs`` carries the table's caption, kind and notes.
    """
    table = _table(table_id)
    kind = table["kind"]
    value_fields = VALUE_FIELDS[kind]
    keys = _key_columns(table)
    records = []
    for row, cells, raws in zip(table["rows"], table["cells"], table["raw"]):
        for column, cell, raw in zip(table["columns"], cells, raws):
            record = {"row": row, "column": column}
            for name, axis, part in keys:
                record[name] = (row if axis == "row" else column).split("/")[part]
            if len(value_fields) == 1:
                record["value"] = cell
            else:
                record.update({f: (cell or {}).get(f) for f in value_fields})
            record["raw"] = raw
            records.append(record)
    frame = pd.DataFrame.from_records(
        records, columns=["row", "column", *(k[0] for k in keys), *value_fields, "raw"]
    )
    for field in value_fields:
        frame[field] = frame[field].astype("boolean" if field == "not_significant" else "float64")
    frame.attrs.update(table_id=table_id, caption=table["caption"], kind=kind, notes=list(table["notes"]))
    return frame
