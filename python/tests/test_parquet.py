"""Parquet traces between slung and the Python data stack: pyarrow reads the
trace.parquet that `slung run --format parquet` writes as the same table as trace.csv,
and slung reads what pyarrow writes (its defaults: OPTIONAL columns, dictionary pages,
Snappy) to the same bits."""

import subprocess

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import slung
from conftest import SCENARIOS


def run(cli, out, fmt):
    r = subprocess.run([cli, "run", str(SCENARIOS / "ch3-five-link.toml"), "--format", fmt,
                        "--out", str(out), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_pyarrow_reads_slungs_parquet_as_the_csv(cli, tmp_path):
    run(cli, tmp_path / "csv", "csv")
    run(cli, tmp_path / "pq", "parquet")
    for stem in ("trace", "control"):
        csv = slung.read_trace(tmp_path / "csv" / f"{stem}.csv")
        table = pq.read_table(tmp_path / "pq" / f"{stem}.parquet")
        assert table.column_names == csv.columns, stem
        for c in csv.columns:
            col = table.column(c).to_numpy()
            assert col.dtype == np.float64, c
            # The same bits, NaNs (the controller's undefined diagnostics) included.
            assert np.array_equal(col.view(np.uint64), csv[c].view(np.uint64)), c


def test_slung_reads_what_pyarrow_writes(cli, tmp_path):
    run(cli, tmp_path / "csv", "csv")
    csv = slung.read_trace(tmp_path / "csv" / "trace.csv")
    table = pa.table({c: csv[c] for c in csv.columns})
    path = tmp_path / "from-pyarrow.parquet"
    pq.write_table(table, path, row_group_size=300)  # pyarrow's defaults otherwise
    meta = pq.ParquetFile(path).metadata
    assert meta.num_row_groups > 1 and meta.row_group(0).column(1).compression == "SNAPPY"
    back = slung.read_trace(path)
    assert back.columns == csv.columns
    for c in csv.columns:
        assert np.array_equal(back[c].view(np.uint64), csv[c].view(np.uint64)), c
    d = slung.diff(tmp_path / "csv" / "trace.csv", path, atol=0.0)
    assert d["agrees"] and d["first_divergence"] is None


def test_a_pyarrow_table_that_is_not_a_trace_is_an_error(tmp_path):
    path = tmp_path / "nulls.parquet"
    pq.write_table(pa.table({"t": [0.0, 0.1, 0.2], "x": [1.0, None, 3.0]}), path)
    with pytest.raises(ValueError, match=r"row 2, column `x`: null"):
        slung.read_trace(path)
    path = tmp_path / "ints.parquet"
    pq.write_table(pa.table({"t": [0.0, 0.1], "n": pa.array([1, 2], pa.int64())}), path)
    with pytest.raises(ValueError, match=r"column `n` holds INT64, not DOUBLE"):
        slung.read_trace(path)


def test_slung_run_writes_parquet_as_the_cli_does(cli, tmp_path):
    run(cli, tmp_path / "cli", "parquet")
    trace = slung.run(SCENARIOS / "ch3-five-link.toml", out=tmp_path / "py", format="parquet")
    for name in ("trace.parquet", "control.parquet"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert not (tmp_path / "py" / "trace.csv").exists()
    back = slung.read_trace(tmp_path / "py" / "trace.parquet")
    for c in trace.columns:
        assert np.array_equal(back[c].view(np.uint64), trace[c].view(np.uint64)), c
    with pytest.raises(ValueError, match="format: expected"):
        slung.run(SCENARIOS / "ch3-five-link.toml", out=tmp_path / "x", format="xlsx")
