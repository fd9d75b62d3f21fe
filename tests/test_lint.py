"""The code lints clean with ruff and type-checks clean with mypy, under pyproject.toml's settings
(the CI runs these tests, so a finding fails the build)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _run_clean(tool: str, *args: str) -> None:
    """Run ``python -m tool args`` in the repository root; fail, with its output, unless it exits 0."""
    if importlib.util.find_spec(tool) is None:
        pytest.skip(f"{tool} is not installed (it is in the test extra: pip install -e '.[test]')")
    result = subprocess.run([sys.executable, "-m", tool, *args], cwd=ROOT, capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, f"{' '.join((tool, *args))} exited {result.returncode}:\n{result.stdout}{result.stderr}"


def test_ruff_finds_nothing():
    _run_clean("ruff", "check", "pygl_lighting", "tests", "benchmarks", "demos")


def test_mypy_finds_nothing():
    _run_clean("mypy")  # its files and options: [tool.mypy] in pyproject.toml
