"""Shape and spot checks of the thesis tables transcribed into package data."""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import pandas as pd
import pytest

from kat.analysis.thesis import THESIS_TABLE_IDS, VALUE_FIELDS, load_thesis_tables, thesis_table

ROOT = Path(__file__).resolve().parents[1]
THESIS_TXT = ROOT.parent / "shared" / "thesis" / "thesis.txt"

TASKS = ["4v3", "5v3", "5v4", "6v4", "6v5"]
VARIANTS = ["os", "ns", "ons", "gns", "ogn"]
D_PAIRS = [
    "ns-os",
    "ns-ons",
    "ns-gns",
    "ns-ogn",
    "os-ons",
    "os-gns",
    "os-ogn",
    "ons-gns",
    "ons-ogn",
    "gns-ogn",
]
PRINTED_ORDER = ["os", "ons", "ns", "ogn", "gns"]  # the column order of tables 4.7-4.9
MV = [f"{m}/{v}" for v in ("ns", "os", "ons", "gns", "ogn") for m in ("neat", "hyperneat")]
B_COLUMNS = MV[:8]  # printed N(NS)..HN(GNS): the thesis prints no OGN columns
C_ROWS = MV[2:]  # printed N(OS)..HN(OGN): the thesis prints no NS rows

EXPECTED_IDS = {
    "A.1", "4.5", "4.6", "4.8", "4.9", "5.5", "5.6",
    *(f"B.{i}" for i in range(1, 21)),
    *(f"C.{i}" for i in range(1, 6)),
    *(f"D.{i}" for i in range(1, 13)),
}  # fmt: skip

EXPECTED_LABELS: dict[str, tuple[list[str], list[str]]] = {
    "A.1": ([f"{v}/{m}/{t}" for v in VARIANTS for t in ("bt", "nt") for m in ("neat", "hyperneat")], TASKS),
    "4.5": ([f"{v}/{m}" for v in VARIANTS for m in ("neat", "hyperneat")], TASKS),
    "4.6": (
        [f"{v}/{t}" for v in ("os", "ons", "ns", "gns", "ogn") for t in TASKS],
        ["threshold/neat", "threshold/hyperneat", "neat/nt", "neat/bt", "hyperneat/nt", "hyperneat/bt"],
    ),
    "4.7": (
        [f"{t}/{lv}" for t in TASKS for lv in ("0.45", "0.50", "0.55", "0.60", "0.65", "0.70")],
        [f"generations/{v}" for v in PRINTED_ORDER] + [f"complexity/{v}" for v in PRINTED_ORDER],
    ),
    "4.8": (TASKS, PRINTED_ORDER),
    "4.9": ([*TASKS, "mean"], PRINTED_ORDER),
    "5.5": (TASKS, ["threshold", "q/nt", "q/bt", "sarsa/nt", "sarsa/bt"]),
    "5.6": (["sarsa", "q"], TASKS),
    **{f"B.{i}": (MV, B_COLUMNS) for i in range(1, 21)},
    **{f"C.{i}": (C_ROWS, B_COLUMNS) for i in range(1, 6)},
    **{f"D.{i}": (D_PAIRS, [f"{m}/{t}" for m in ("hyperneat", "neat") for t in TASKS]) for i in (1, 12)},
    **{
        f"D.{i}": (
            ["ns", "os", "ons", "gns", "ogn"],
            [f"{m}/{v}" for m in ("hyperneat", "neat") for v in ("ns", "os", "ons", "gns", "ogn")],
        )
        for i in range(2, 12)
    },
}

# Cells where the thesis prints p >= 0.05 without the ∅ "not significant" mark. These are the thesis's own
# inconsistencies (transcribed as printed), not transcription errors; none is marked ∅ with p < 0.05.
KNOWN_UNFLAGGED = {
    ("B.1", "hyperneat/ogn", "neat/ns"),  # 5.29e-2
    ("B.2", "hyperneat/ons", "hyperneat/ns"),  # 5.70e-2 (its mirror prints 5.07e-2 ∅)
    ("B.6", "neat/ons", "neat/os"),  # 9.46e-2
    ("B.6", "neat/gns", "neat/gns"),  # 4.73e-1
    ("B.7", "neat/os", "neat/os"),  # 9.24e-2
    ("B.7", "neat/ogn", "neat/gns"),  # 6.75e-2
    ("B.8", "neat/gns", "neat/gns"),  # 8.38e-2
    ("B.8", "hyperneat/gns", "hyperneat/gns"),  # 9.46e-2
    ("B.13", "neat/ogn", "neat/gns"),  # 1.34e-1
    ("B.14", "neat/ns", "neat/ons"),  # 7.19e-2 (its mirror prints 7.19e-2 ∅)
    ("B.14", "neat/ons", "hyperneat/gns"),  # 7.71e-2 (its mirror prints 7.71e-2 ∅)
    ("B.15", "hyperneat/gns", "neat/ns"),  # 5.92e-2 (its mirror prints 5.92e-2 ∅)
    ("B.16", "hyperneat/gns", "neat/ns"),  # 5.97e-1
    ("B.19", "hyperneat/os", "hyperneat/ns"),  # 7.80e-1
}


@pytest.fixture(scope="module")
def tables() -> dict:
    return load_thesis_tables()["tables"]


def cell(tables: dict, table_id: str, row: str, column: str):
    table = tables[table_id]
    return table["cells"][table["rows"].index(row)][table["columns"].index(column)]


def test_every_table_is_present(tables):
    assert set(tables) == set(THESIS_TABLE_IDS)
    assert set(tables) >= EXPECTED_IDS
    assert set(EXPECTED_LABELS) == set(tables)


@pytest.mark.parametrize("table_id", sorted(EXPECTED_LABELS))
def test_labels_and_shape(tables, table_id):
    table = tables[table_id]
    rows, columns = EXPECTED_LABELS[table_id]
    assert table["rows"] == rows
    assert table["columns"] == columns
    assert len(table["cells"]) == len(rows) == len(table["raw"])
    assert all(len(r) == len(columns) for r in table["cells"])
    assert all(len(r) == len(columns) for r in table["raw"])
    assert table["caption"] and table["kind"] in VALUE_FIELDS
    assert isinstance(table["notes"], list)


@pytest.mark.parametrize("table_id", sorted(EXPECTED_LABELS))
def test_cells_match_their_kind(tables, table_id):
    table = tables[table_id]
    fields = VALUE_FIELDS[table["kind"]]
    for row in table["cells"]:
        for value in row:
            if value is None:
                continue
            if fields == ("value",):
                assert isinstance(value, (int, float)) and not isinstance(value, bool)
            else:
                assert set(value) == set(fields)


def test_label_keys_are_documented(tables):
    for table_id, table in tables.items():
        for axis, labels in (("row_keys", table["rows"]), ("column_keys", table["columns"])):
            keys = table.get(axis)
            if keys:
                assert all(len(label.split("/")) == len(keys) for label in labels), (table_id, axis)
            else:
                assert table.get("labels"), f"{table_id}: irregular {axis} need a 'labels' description"


@pytest.mark.parametrize(
    ("table_id", "row", "column", "expected"),
    [
        ("A.1", "ons/hyperneat/bt", "5v3", {"mean": 0.748, "sd": 0.038}),
        ("A.1", "os/neat/bt", "4v3", {"mean": 0.501, "sd": 0.019}),
        ("A.1", "ogn/neat/nt", "6v5", {"mean": 0.395, "sd": 0.005}),
        ("A.1", "ns/hyperneat/nt", "6v4", {"mean": 0.559, "sd": 0.140}),
        ("4.5", "os/neat", "6v5", 10.86),
        ("4.5", "ogn/hyperneat", "4v3", 8.20),
        ("4.6", "os/4v3", "threshold/neat", 0.467),
        ("4.6", "os/4v3", "threshold/hyperneat", 0.662),
        ("4.6", "os/6v5", "hyperneat/nt", 90),
        ("4.6", "ogn/6v5", "hyperneat/bt", 21),
        ("4.6", "ns/5v3", "neat/bt", 54),
        ("4.7", "6v5/0.65", "generations/ons", 61),
        ("4.7", "4v3/0.50", "complexity/gns", 0.726),
        ("4.7", "6v4/0.70", "generations/os", None),
        ("4.8", "4v3", "gns", {"mean": 0.795, "sd": 0.039}),
        ("4.8", "5v3", "gns", {"mean": 0.771, "sd": 0.42}),  # printed so; likely 0.042
        ("4.9", "4v3", "os", {"min": 0.472, "max": 0.526}),
        ("4.9", "mean", "gns", {"min": 0.639, "max": 0.901}),
        ("5.5", "4v3", "q/nt", 35),
        ("5.5", "4v3", "sarsa/bt", 6),
        ("5.5", "6v5", "threshold", 0.405),
        ("5.5", "5v4", "q/nt", 43),
        ("5.6", "q", "4v3", 10.68),
        ("5.6", "sarsa", "6v5", 7.07),
        ("B.1", "hyperneat/os", "hyperneat/ons", {"p": 5.99e-2, "not_significant": True}),
        ("B.1", "neat/ns", "hyperneat/ns", {"p": 1.5e-3, "not_significant": False}),
        ("B.1", "hyperneat/ogn", "hyperneat/gns", {"p": 1.98e-1, "not_significant": True}),
        ("B.1", "neat/ns", "neat/ns", None),
        ("B.1", "neat/ogn", "neat/gns", None),  # printed "--"
        ("B.2", "neat/ns", "hyperneat/ns", {"p": 3.60e-2, "not_significant": False}),
        ("B.2", "hyperneat/ns", "neat/ns", {"p": 3.60e-3, "not_significant": False}),
        ("B.6", "neat/ns", "neat/ns", {"p": 1.93e-2, "not_significant": False}),
        ("B.11", "neat/ns", "hyperneat/os", {"p": 5.55e-10, "not_significant": False}),
        ("B.12", "neat/gns", "hyperneat/gns", None),  # printed "–"
        ("B.20", "hyperneat/ogn", "hyperneat/gns", {"p": 8.60e-1, "not_significant": True}),
        ("C.1", "neat/os", "hyperneat/ns", {"p": 9.20e-1, "not_significant": True}),
        ("C.5", "hyperneat/ogn", "hyperneat/ons", {"p": 8.4e-3, "not_significant": False}),
        ("D.1", "ons-ogn", "hyperneat/6v4", 5.55),
        ("D.1", "os-ons", "hyperneat/4v3", 0.64),
        ("D.1", "os-ons", "hyperneat/5v4", 0.1),  # printed with one decimal
        ("D.1", "gns-ogn", "neat/6v5", 0.57),
        ("D.2", "gns", "neat/os", 10.63),
        ("D.6", "gns", "neat/os", 14.22),
        ("D.8", "ons", "hyperneat/ns", None),
        ("D.8", "ons", "neat/ns", 0.40),
        ("D.12", "gns-ogn", "hyperneat/6v5", 0.12),
        ("D.12", "ns-os", "neat/6v5", 1.13),
    ],
)
def test_spot_values(tables, table_id, row, column, expected):
    assert cell(tables, table_id, row, column) == expected


def test_p_values_are_probabilities(tables):
    count = 0
    for table_id in THESIS_TABLE_IDS:
        table = tables[table_id]
        if table["kind"] != "p_value":
            continue
        for row in table["cells"]:
            for value in row:
                if value is not None:
                    assert 0 < value["p"] <= 1, (table_id, value)
                    assert isinstance(value["not_significant"], bool)
                    count += 1
    # All B and C cells minus the dashes: eight diagonal ones in each of the ten bt-vs-bt B tables, six in
    # each C table, and the two stray ones of B.1 and B.12.
    assert count == 20 * 80 + 5 * 64 - 10 * 8 - 5 * 6 - 2


def test_not_significant_marks_follow_p_except_known_thesis_inconsistencies(tables):
    mismatched = set()
    for table_id, table in tables.items():
        if table["kind"] != "p_value":
            continue
        for row, cells in zip(table["rows"], table["cells"]):
            for column, value in zip(table["columns"], cells):
                if value is not None and value["not_significant"] != (value["p"] >= 0.05):
                    assert not value["not_significant"], "a ∅ mark on p < 0.05 would be new"
                    mismatched.add((table_id, row, column))
    assert mismatched == KNOWN_UNFLAGGED
    for table_id, row, column in KNOWN_UNFLAGGED:
        assert any(f"({row}, {column})" in note for note in tables[table_id]["notes"])


def test_known_typos_are_recorded(tables):
    assert any("0.42" in note for note in tables["4.8"]["notes"])
    assert any("reconstruct" in note.lower() for note in tables["5.5"]["notes"])
    assert tables["5.5"]["reconstructed"] == [["4v3", "sarsa/nt"], ["4v3", "sarsa/bt"]]
    assert tables["5.5"]["raw"][0] == ["0.418", "35", "19", None, None]
    assert any("mirror" in note for note in tables["B.2"]["notes"])
    assert any("identical" in note for note in tables["D.2"]["notes"])
    assert any("no value" in note for note in tables["D.8"]["notes"])
    for table_id in [f"B.{i}" for i in range(1, 21)] + [f"C.{i}" for i in range(1, 6)]:
        assert any(note.startswith("As printed:") for note in tables[table_id]["notes"])


def test_long_frame_mean_sd():
    frame = thesis_table("A.1")
    assert isinstance(frame, pd.DataFrame)
    assert len(frame) == 20 * 5
    assert list(frame.columns) == [
        "row",
        "column",
        "variant",
        "method",
        "transfer",
        "task",
        "mean",
        "sd",
        "raw",
    ]
    hit = frame[(frame["row"] == "ons/hyperneat/bt") & (frame["column"] == "5v3")].iloc[0]
    assert (hit["mean"], hit["sd"], hit["variant"], hit["transfer"]) == (0.748, 0.038, "ons", "bt")
    assert frame.attrs["kind"] == "mean_sd" and frame.attrs["caption"]


def test_long_frame_p_values():
    frame = thesis_table("B.1")
    assert len(frame) == 10 * 8
    for name in ("row_method", "row_variant", "column_method", "column_variant", "p", "not_significant"):
        assert name in frame.columns
    assert str(frame["not_significant"].dtype) == "boolean"
    hit = frame[(frame["row"] == "hyperneat/os") & (frame["column"] == "hyperneat/ons")].iloc[0]
    assert math.isclose(hit["p"], 5.99e-2) and bool(hit["not_significant"])
    assert frame["p"].isna().sum() == 9  # eight diagonal dashes and the stray one at (neat/ogn, neat/gns)


@pytest.mark.parametrize("table_id", THESIS_TABLE_IDS)
def test_long_frame_every_table(table_id):
    frame = thesis_table(table_id)
    table = load_thesis_tables()["tables"][table_id]
    assert len(frame) == len(table["rows"]) * len(table["columns"])
    assert {"row", "column", "raw", *VALUE_FIELDS[table["kind"]]} <= set(frame.columns)


def test_unknown_table():
    with pytest.raises(KeyError):
        thesis_table("Z.9")


@pytest.mark.skipif(not THESIS_TXT.exists(), reason="the thesis text is not available (as in CI)")
def test_transcription_is_reproducible():
    spec = importlib.util.spec_from_file_location(
        "transcribe_thesis", ROOT / "tools" / "transcribe_thesis.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    fresh = module.transcribe(THESIS_TXT.read_text(encoding="utf-8"))
    assert json.loads(json.dumps(fresh, ensure_ascii=False)) == load_thesis_tables()
