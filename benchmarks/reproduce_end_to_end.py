"""`multicopter reproduce` end to end in a fresh process, beside the same with the oracle.

Both run every table (Tables 8-10 with the tie search, Table 4, Tables 11-14), in a fresh
Python process each time, alternately; the median of ``--repeat`` runs is shown.

    python benchmarks/reproduce_end_to_end.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time


def run(solver: str) -> float:
    """Seconds of one ``multicopter reproduce --solver SOLVER`` in a new process."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "multicopter", "reproduce", "--solver", solver,
                    "--quiet"], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5, help="runs per solver (median)")
    args = ap.parse_args(argv)
    ours, peer = [], []
    for _ in range(args.repeat):
        ours.append(run("bnb"))
        peer.append(run("oracle"))
    o, p = statistics.median(ours), statistics.median(peer)
    print("| reproduce end to end | ours (bnb) | oracle (HiGHS) | ratio |")
    print("|---|---|---|---|")
    print(f"| all tables, fresh process, median of {args.repeat} | {o:.1f} s "
          f"(min {min(ours):.1f}, max {max(ours):.1f}) | {p:.1f} s "
          f"(min {min(peer):.1f}, max {max(peer):.1f}) | {o / p:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
