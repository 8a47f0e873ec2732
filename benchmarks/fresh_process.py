"""The paper's designs as a user meets them: one fresh ``multicopter optimize`` process each.

For each of the 9 designs (Tests I-III x N_a = 4, 6, 8) this runs
``python -m multicopter optimize --case C --actuators N --no-ties --json --solver S`` for
``S`` = ``bnb`` and ``oracle`` (scipy.optimize.milp, HiGHS), ``--repeat`` fresh processes
each, the two solvers alternating so that a change in the machine's load hits both alike.
It reads the ``seconds`` the command reports for the design (model build, solve and the
exact-physics certificate, in that process: what the first solve of a process costs,
first-call costs included) and gives the best of the repetitions per solver, their ratio
(ours over HiGHS's; issue 14 asks for at most 1.0 on each design), and the processes'
wall-clock times (interpreter start and imports included) for reference. The processes
import this checkout's packages (``PYTHONPATH`` is set to the project root).

    python benchmarks/fresh_process.py [--repeat 3] [--cases I II III] [--actuators 4 6 8]
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

from tabulate import tabulate

PROJECT_ROOT = Path(__file__).resolve().parents[1]
SOLVERS = ("bnb", "oracle")


def run_once(case: str, actuators: int, solver: str) -> tuple[float, float, dict]:
    """One fresh process: (the design's reported seconds, the process's wall time, design)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(PROJECT_ROOT)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    cmd = [sys.executable, "-m", "multicopter", "optimize", "--case", case, "--actuators",
           str(actuators), "--no-ties", "--json", "--solver", solver]
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=PROJECT_ROOT)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr[-2000:]}")
    try:
        design = json.loads(done.stdout)["designs"][0]
    except (json.JSONDecodeError, KeyError, IndexError) as exc:
        raise RuntimeError(f"{' '.join(cmd)}: no design in its --json output ({exc}); "
                           f"stdout begins {done.stdout[:200]!r}") from exc
    return float(design["seconds"]), wall, design


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="fresh processes per solver")
    ap.add_argument("--cases", nargs="+", default=["I", "II", "III"], choices=["I", "II", "III"])
    ap.add_argument("--actuators", nargs="+", type=int, default=[4, 6, 8])
    ap.add_argument("--format", default="github", help="tabulate table format")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")

    print(f"# fresh processes: {args.repeat} per solver and design; {platform.node()} "
          f"({os.cpu_count()} cores), Python {platform.python_version()}, "
          f"{datetime.date.today()}", flush=True)
    table, ratios = [], []
    for case in args.cases:
        for na in args.actuators:
            seconds: dict[str, list[float]] = {s: [] for s in SOLVERS}
            walls: dict[str, list[float]] = {s: [] for s in SOLVERS}
            picks: dict[str, tuple] = {}
            for _ in range(args.repeat):
                for solver in SOLVERS:
                    s, w, design = run_once(case, na, solver)
                    seconds[solver].append(s)
                    walls[solver].append(w)
                    picks[solver] = (design.get("propeller"), design.get("motor"),
                                     design.get("battery"), design.get("status"))
            ours, ref = min(seconds["bnb"]), min(seconds["oracle"])
            ratio = ours / max(ref, 1e-6)
            ratios.append(ratio)
            line = [f"{case}-{na}", f"{ours:.3f}", f"{ref:.3f}", f"{ratio:.2f}",
                    f"{min(walls['bnb']):.2f}", f"{min(walls['oracle']):.2f}",
                    "yes" if picks["bnb"] == picks["oracle"] else
                    f"NO: {picks['bnb']} vs {picks['oracle']}"]
            table.append(line)
            print("  " + " | ".join(line), file=sys.stderr, flush=True)
    headers = ["design", "bnb s (best)", "oracle s (best)", "ratio", "bnb process s",
               "oracle process s", "same design"]
    print(tabulate(table, headers=headers, tablefmt=args.format, disable_numparse=True))
    over = [row[0] for row, r in zip(table, ratios, strict=True) if r > 1.0]
    print(f"\nratio at most 1.0 on {len(ratios) - len(over)} of {len(ratios)} designs"
          + (f" (above: {', '.join(over)})" if over else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
