"""Shared fixtures: the repository root (tests run from anywhere) and the `uam` binary the
Python results are checked against (``UAM_BIN``, else ``target/release/uam``)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def uam_bin() -> Path:
    path = Path(os.environ.get("UAM_BIN", ROOT / "target" / "release" / "uam"))
    if not path.is_file():
        raise FileNotFoundError(
            f"{path}: the uam binary is needed to check the Python package against it "
            "(cargo build --release, or set UAM_BIN)"
        )
    return path


@pytest.fixture(scope="session")
def cli(uam_bin):
    """``cli(*args)``: runs the binary from the repository root; its JSON stdout, parsed."""

    def call(*args: str, check: bool = True):
        p = subprocess.run(
            [str(uam_bin), *args], cwd=ROOT, capture_output=True, text=True, check=False
        )
        if check and p.returncode != 0:
            raise AssertionError(f"uam {' '.join(args)} failed ({p.returncode}): {p.stderr}")
        return p

    return call


@pytest.fixture()
def in_root(monkeypatch):
    """Runs the test from the repository root (scene paths as the README gives them)."""
    monkeypatch.chdir(ROOT)
    return ROOT


def load_json(text: str):
    return json.loads(text)
