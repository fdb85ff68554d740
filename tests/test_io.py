"""Atomic artifact writing."""

from __future__ import annotations

import pandas as pd
import pytest

from kat.io import atomic_path, read_parquet_metadata, write_parquet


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
