"""Shared paths for the tests of the Python package."""

import os
import pathlib
import shutil
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(__file__).resolve().parent / "data"
SCENARIOS = ROOT / "scenarios"
MODELS = ROOT / "models"
sys.path.insert(0, str(ROOT / "python" / "examples"))


def slung_binary():
    """The `slung` CLI: $SLUNG_BIN, or the one `cargo test` / `cargo build` left in the
    target directory, or on PATH."""
    candidates = [os.environ.get("SLUNG_BIN")]
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    candidates += [target / "debug" / "slung", target / "release" / "slung", shutil.which("slung")]
    for c in candidates:
        if c and pathlib.Path(c).is_file() and os.access(c, os.X_OK):
            return str(c)
    return None


@pytest.fixture
def cli():
    b = slung_binary()
    if b is None:
        if os.environ.get("CI") == "true":
            pytest.fail("the slung binary is missing (build it: cargo build -p slung-harness --bin slung)")
        pytest.skip("the slung binary is not built (cargo build -p slung-harness --bin slung)")
    return b
