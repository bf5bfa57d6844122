"""What the Python package's tests share: the project's folders and the `shoal` binary
the command line's files are made with (`SHOAL_BIN`, or `target/debug/shoal`)."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def shoal_bin() -> str:
    found = os.environ.get("SHOAL_BIN") or str(ROOT / "target" / "debug" / "shoal")
    if not Path(found).exists():
        pytest.fail(f"no shoal binary at {found}: build it (cargo build) or set SHOAL_BIN")
    return found


@pytest.fixture()
def project(tmp_path: Path) -> Path:
    """A scratch copy of the project's species, scenes and assets."""
    for sub in ["species", "assets"]:
        shutil.copytree(ROOT / sub, tmp_path / sub)
    (tmp_path / "shoal.toml").write_text("# project root marker\n")
    return tmp_path


def run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, check=True)
