"""`make bench`: every benchmark, one after the other (see benchmarks/README.md)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCHMARKS = [
    ["paper_models.py", "--repeat", "5"],
    ["reproduce_end_to_end.py"],
    ["textbook.py", "--time-limit", "60"],
    ["scale.py", "--sizes", "4x3x4", "8x6x6", "12x10x8", "20x15x10", "30x30x15",
     "--time-limit", "60", "--plot", str(HERE.parent / "out" / "bench" / "scale.png")],
    ["miplib.py", "--time-limit", "60"],
]


def main() -> int:
    status = 0
    for script, *args in BENCHMARKS:
        print(f"\n## {script} {' '.join(args)}\n", flush=True)
        status |= subprocess.call([sys.executable, str(HERE / script), *args])
    return status


if __name__ == "__main__":
    sys.exit(main())
