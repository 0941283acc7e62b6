import os
import shutil
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def wakesim_bin():
    """The `wakesim` binary to compare against: $WAKESIM_BIN, target/debug/wakesim, or PATH."""
    env = os.environ.get("WAKESIM_BIN")
    if env:
        return env
    root = Path(__file__).resolve().parents[3]
    for profile in ("debug", "release"):
        p = root / "target" / profile / "wakesim"
        if p.is_file():
            return str(p)
    found = shutil.which("wakesim")
    if found:
        return found
    pytest.fail("no wakesim binary: set WAKESIM_BIN or build it (cargo build --workspace)")
