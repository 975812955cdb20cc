"""slung.run from Python writes the same files as `slung run` on the command line, to
the last bit; read_trace and diff read them as `slung diff` does."""

import subprocess

import numpy as np
import pytest

import slung
from conftest import DATA, SCENARIOS


@pytest.mark.parametrize("path,plant", [
    (SCENARIOS / "ch3-five-link.toml", "analytic"),
    (DATA / "ch2-attitude-track.toml", "rapier"),
    (SCENARIOS / "ch4-box.toml", "analytic"),
])
def test_trace_csv_is_bit_identical_to_the_cli(cli, tmp_path, path, plant):
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    trace = slung.run(path, plant=plant, out=py_dir)
    r = subprocess.run([cli, "run", str(path), "--plant", plant, "--out", str(cli_dir), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("trace.csv", "control.csv"):
        a, b = (py_dir / name), (cli_dir / name)
        assert a.exists() == b.exists(), name
        if a.exists():
            assert a.read_bytes() == b.read_bytes(), name
    assert (py_dir / "run.json").exists()
    back = slung.read_trace(cli_dir / "trace.csv")
    assert back.columns == trace.columns
    for c in back.columns:
        assert np.array_equal(back[c], trace[c]), c
    d = slung.diff(py_dir / "trace.csv", cli_dir / "trace.csv", atol=0.0)
    assert d["agrees"] and d["first_divergence"] is None


def test_in_memory_trace_equals_the_written_one(tmp_path):
    path = SCENARIOS / "ch3-five-link.toml"
    mem = slung.run(path)
    disk = slung.run(path, out=tmp_path)
    for c in mem.columns:
        assert np.array_equal(mem[c], disk[c]), c
    assert mem.info["steps"] == 10000 and mem.info["real_time_factor"] > 1


def test_diff_finds_a_difference(tmp_path):
    a = slung.run(DATA / "ch2-attitude-track.toml", out=tmp_path / "a")
    slung.run(DATA / "ch2-attitude-track.toml", plant="rapier", out=tmp_path / "b")
    d = slung.diff(tmp_path / "a" / "trace.csv", tmp_path / "b" / "trace.csv")
    assert not d["agrees"] and d["first_divergence"] is not None
    assert d["samples"] == len(a["t"])


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    t = slung.run(DATA / "ch2-attitude-track.toml")
    df = t.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == t.columns
