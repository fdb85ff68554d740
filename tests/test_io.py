"""Atomic artifact writing."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from kat.io import atomic_path, columns_of_rows, read_parquet_metadata, write_columns, write_parquet


def test_parquet_round_trip_with_metadata(tmp_path):
    frame = pd.DataFrame({"a": [1, 2, 3], "b": [0.5, 1.5, 2.5]})
    path = write_parquet(frame, tmp_path / "sub" / "x.parquet", {"seed": 3, "task": "3v2"})
    pd.testing.assert_frame_equal(pd.read_parquet(path), frame)
    assert read_parquet_metadata(path) == {"seed": 3, "task": "3v2"}


def test_identical_inputs_give_identical_bytes(tmp_path):
    frame = pd.DataFrame({"a": range(100)})
    one = write_parquet(frame, tmp_path / "one.parquet", {"k": 1}).read_bytes()
    two = write_parquet(frame, tmp_path / "two.parquet", {"k": 1}).read_bytes()
    assert one == two


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "done.txt"
    target.write_text("finished artifact")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half writ")
        raise RuntimeError("killed mid-write")
    assert target.read_text() == "finished artifact"
    assert [p.name for p in tmp_path.iterdir()] == ["done.txt"]


def test_artifacts_get_ordinary_file_permissions(tmp_path):
    import os

    path = write_parquet(pd.DataFrame({"a": [1]}), tmp_path / "p.parquet")
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask


def test_write_columns_writes_the_bytes_pandas_writes(tmp_path):
    """The pandas-free writer of the NE artifacts: the same file as write_parquet of the same DataFrame
    (schema, NaN stored as null, pandas' schema metadata, kat metadata)."""
    rows = [{"generation": g, "mean": 0.5 * g, "novelty": float("nan") if g else 1.0, "pruning": g % 2 == 0,
             "small": np.float32(g) / 3, "count": np.int32(g), "none": float("nan"),
             "task": ["3v2", "4v3", "ä"][g % 3]} for g in range(11)]
    meta = {"run": {"seed": 3}, "kat_version": "x"}
    for metadata in (meta, None):
        write_parquet(pd.DataFrame(rows), tmp_path / "pandas.parquet", metadata)
        write_columns(columns_of_rows(rows), tmp_path / "columns.parquet", metadata)
        assert (tmp_path / "pandas.parquet").read_bytes() == (tmp_path / "columns.parquet").read_bytes()
    with pytest.raises(ValueError, match="different columns"):
        columns_of_rows([{"a": 1}, {"b": 2}])
    with pytest.raises(TypeError, match="only bool, integer, float and string"):
        write_columns({"when": np.array(["2026-01-01"], dtype="datetime64[D]")}, tmp_path / "t.parquet")
