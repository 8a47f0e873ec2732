"""Helpers for the MILP tests: where MIPLIB 3 lives, and its table of optima."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import pytest

PROJECT_ROOT = Path(__file__).resolve().parents[2]


def miplib3_folder() -> Path:
    """``$MIPLIB3_DIR`` if set, else ``<project root>/../shared/miplib3``."""
    env = os.environ.get("MIPLIB3_DIR")
    return Path(env) if env else PROJECT_ROOT.parent / "shared" / "miplib3"


@dataclass(frozen=True)
class Instance:
    """One line of ``solutions.txt``."""

    name: str
    optimum: float
    rows: int
    cols: int
    tier: str


def read_solutions(folder: Path) -> dict[str, Instance]:
    """Parse ``solutions.txt``: ``name optimum rows cols tier`` per line, ``#`` comments."""
    out = {}
    for line in (folder / "solutions.txt").read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        name, opt, rows, cols, tier = line.split()
        out[name] = Instance(name, float(opt), int(rows), int(cols), tier)
    return out


@dataclass(frozen=True)
class Miplib3:
    folder: Path
    solutions: dict[str, Instance]

    def path(self, name: str) -> Path:
        return self.folder / f"{name}.mps.gz"


@pytest.fixture(scope="session")
def miplib3() -> Miplib3:
    """The MIPLIB 3 folder and its optima; skips (saying where it looked) when absent."""
    folder = miplib3_folder()
    if not (folder / "solutions.txt").is_file():
        pytest.skip(
            f"MIPLIB 3 not found at {folder} (expected ../shared/miplib3 from the project "
            "root, or set MIPLIB3_DIR)"
        )
    return Miplib3(folder, read_solutions(folder))

