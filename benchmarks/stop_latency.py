"""How long a ``--time-limit`` takes to stop a large build: from the limit to the command's return.

Usage::

    PYTHONPATH=. .venv/bin/python benchmarks/stop_latency.py [--repeat 3] [--time-limit 5]

Runs ``multicopter export --catalog market --actuators 4 --objective price --layout
consistent`` in this process (the build of 746,900 designs takes longer than the limit), and
prints, per run, when the stop came (the deadline's alarm, relative to the command's start),
when ``main`` returned, and each garbage collection of more than 50 ms in between. The test
``tests/multicopter/test_faults.py::test_the_time_limit_stops_a_long_build_with_nothing_written``
allows 3 s after a 5 s limit.
"""

from __future__ import annotations

import argparse
import gc
import sys
import tempfile
import time
from pathlib import Path


def one_run(time_limit: float) -> dict:
    """One stopped export: the alarm's time, the return's, the long collections."""
    from milp import runcontrol
    from multicopter.cli import build_parser, main

    build_parser()  # the imports, outside the measured time
    start = time.perf_counter()
    seen: dict = {"alarm": None, "collections": []}
    handler = runcontrol._handler

    def timed_handler(signum, frame):
        if seen["alarm"] is None:
            seen["alarm"] = time.perf_counter() - start
        handler(signum, frame)

    def on_collection(phase, info):
        if phase == "start":
            seen["gc_start"] = time.perf_counter()
        elif time.perf_counter() - seen["gc_start"] > 0.05:
            seen["collections"].append(
                (info["generation"], time.perf_counter() - seen["gc_start"],
                 time.perf_counter() - start))

    runcontrol._handler = timed_handler
    gc.callbacks.append(on_collection)
    try:
        with tempfile.TemporaryDirectory() as folder:
            status = main(["export", "--catalog", "market", "--actuators", "4", "--objective",
                           "price", "--layout", "consistent", "-o",
                           str(Path(folder) / "m.mps"), "--time-limit", f"{time_limit:g}",
                           "--quiet"])
    finally:
        runcontrol._handler = handler
        gc.callbacks.remove(on_collection)
    seen["returned"] = time.perf_counter() - start
    seen["status"] = status
    return seen


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs (default 3)")
    ap.add_argument("--time-limit", type=float, default=5.0, help="seconds (default 5)")
    args = ap.parse_args()
    for k in range(args.repeat):
        r = one_run(args.time_limit)
        alarm = "-" if r["alarm"] is None else f"{r['alarm']:.2f} s"
        long = ", ".join(f"gen{g} {d:.2f} s at {t:.2f} s" for g, d, t in r["collections"])
        print(f"run {k + 1}: exit status {r['status']}, stopped at {alarm}, returned at "
              f"{r['returned']:.2f} s ({r['returned'] - args.time_limit:.2f} s after the "
              f"limit); collections over 50 ms: {long or 'none'}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
