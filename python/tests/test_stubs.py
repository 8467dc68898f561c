"""The type stubs say what the native module has: mypy's stubtest compares them with it."""

import subprocess
import sys

import pytest


def test_the_stubs_match_the_native_module(tmp_path):
    pytest.importorskip("mypy")
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "uam._uam"],
        cwd=tmp_path,  # the installed package, not a source folder
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stdout + p.stderr
