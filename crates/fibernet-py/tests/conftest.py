"""Shared fixtures: the repository, the ``fibernet`` binary the command
line tests build (``cargo build --release``), small scenes."""

from __future__ import annotations

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The command line binary; the comparison tests need it (no skip)."""
    exe = pathlib.Path(os.environ.get("FIBERNET_BIN", ROOT / "target" / "release" / "fibernet"))
    if not exe.exists():
        raise RuntimeError(
            f"{exe} is missing: build it with `cargo build --release -p fibernet-cli` "
            "or point FIBERNET_BIN at it"
        )
    return exe


def run_cli(exe: pathlib.Path, *args: str) -> None:
    subprocess.run([os.fspath(exe), *args], check=True, capture_output=True)


# A small AR 4 cell: 60 um box, two elements per segment, 0-10 % in 4 steps.
SMALL_CELL = """
name = "small"
[domain]
width_um = 60.0
height_um = 60.0
[network]
concentration_mg_ml = 3.0
seed = 3
n_el = 2
[cells]
aspect_ratio = 4.0
[contraction]
max = 0.1
step = 0.025
"""

SMALL_SHEAR = """
kind = "shear"
name = "shear"
[domain]
width_um = 100.0
height_um = 100.0
[network]
concentration_mg_ml = 3.0
seed = 1
n_el = 2
[strain]
max = 0.2
step = 0.02
"""


@pytest.fixture
def ctrl_c():
    """Python's own Ctrl-C handler, as at a terminal: a process started in
    the background of a non-interactive shell (a CI job) inherits SIGINT
    ignored, and Python then installs no handler of its own."""
    import signal

    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)
