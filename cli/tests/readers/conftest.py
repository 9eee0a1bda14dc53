"""Shared fixtures of the reader tests: the `islets` binary and a runner for it."""

import os
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
DATA = ROOT / "cli" / "data"


def binary() -> str:
    path = os.environ.get("ISLETS_BIN", str(ROOT / "target" / "release" / "islets"))
    if not Path(path).exists():
        raise RuntimeError(f"{path} is missing: run `cargo build --release -p islets-cli`")
    return path


def islets(*args, ok=True):
    """Runs `islets ARGS`; returns the completed process. With ok, a failure fails."""
    p = subprocess.run([binary(), *map(str, args)], capture_output=True, text=True)
    if ok and p.returncode != 0:
        raise AssertionError(f"islets {' '.join(map(str, args))} failed: {p.stderr}")
    return p


@pytest.fixture
def run():
    return islets
