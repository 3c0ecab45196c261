"""Shared pytest fixtures: the rodwear binary and the repository root.

RODWEAR_BIN names the rodwear command-line binary (scripts/test sets it); by default
target/release/rodwear of this checkout.
"""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root."""
    return ROOT


@pytest.fixture(scope="session")
def rodwear_bin() -> Path:
    """Path of the rodwear binary; fails (not skips) when it is missing."""
    path = Path(os.environ.get("RODWEAR_BIN", ROOT / "target/release/rodwear"))
    if not path.is_file():
        pytest.fail(f"rodwear binary not found at {path}: build it (cargo build --release) or set RODWEAR_BIN")
    return path
