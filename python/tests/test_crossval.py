"""slung.crossval from Python is `slung crossval`: the same verdict and the same report,
byte for byte, on a short ladder of the Ch. 3 swing; a bad ladder is a ValueError."""

import subprocess

import pytest

import slung
from conftest import SCENARIOS

SWING = SCENARIOS / "ch3-open-loop-swing.toml"


def test_crossval_is_the_clis(cli, tmp_path):
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    result = slung.crossval(SWING, py_dir, ladder=[1, 2, 4], horizon=0.5)
    r = subprocess.run([cli, "crossval", str(SWING), "--ladder", "1,2,4", "--horizon", "0.5",
                        "--out", str(cli_dir)], capture_output=True, text=True)
    assert r.returncode in (0, 1), r.stderr
    assert result["pass"] == (r.returncode == 0)
    assert result["quantities"], "the table has rows"
    py_reports = sorted(p.relative_to(py_dir) for p in py_dir.rglob("crossval.md"))
    cli_reports = sorted(p.relative_to(cli_dir) for p in cli_dir.rglob("crossval.md"))
    assert py_reports and len(py_reports) == len(cli_reports)
    for a, b in zip(py_reports, cli_reports):
        assert (py_dir / a).read_bytes() == (cli_dir / b).read_bytes()


def test_a_bad_ladder_is_a_value_error(tmp_path):
    with pytest.raises(ValueError):
        slung.crossval(SWING, tmp_path / "x", ladder=[0, 2])
