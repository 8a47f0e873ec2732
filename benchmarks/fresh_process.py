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
import this checkout's packages (``PYTHONPATH`` is set to the project root), with Python's
bytecode cache on (in a temporary ``PYTHONPYCACHEPREFIX``, filled by one unmeasured process
per solver first), as an installed package has it: with ``PYTHONDONTWRITEBYTECODE`` set, as
on the project's VM, every process would compile every module it imports from source, and
the modules a solve imports on first use would be compiled inside its ``seconds``.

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
import tempfile
import time
from pathlib import Path

from tabulate import tabulate

PROJECT_ROOT = Path(__file__).resolve().parents[1]
SOLVERS = ("bnb", "oracle")


def child_env(pycache: str) -> dict[str, str]:
    """The environment of the measured processes: this checkout first on the path, bytecode
    cached under ``pycache``."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(PROJECT_ROOT)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = pycache
    return env


def run_once(case: str, actuators: int, solver: str, env: dict[str, str]
             ) -> tuple[float, float, dict]:
    """One fresh process: (the design's reported seconds, the process's wall time, design)."""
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
    pycache = tempfile.TemporaryDirectory(prefix="fresh-process-pycache-")
    env = child_env(pycache.name)
    for solver in SOLVERS:  # compiles what each solver's process imports, unmeasured
        run_once(args.cases[0], args.actuators[0], solver, env)
    for case in args.cases:
        for na in args.actuators:
            seconds: dict[str, list[float]] = {s: [] for s in SOLVERS}
            walls: dict[str, list[float]] = {s: [] for s in SOLVERS}
            picks: dict[str, tuple] = {}
            values: dict[str, float] = {}
            for _ in range(args.repeat):
                for solver in SOLVERS:
                    s, w, design = run_once(case, na, solver, env)
                    seconds[solver].append(s)
                    walls[solver].append(w)
                    picks[solver] = (design.get("propeller"), design.get("motor"),
                                     design.get("battery"))
                    values[solver] = float(design.get("objective", float("nan")))
            ours, ref = min(seconds["bnb"]), min(seconds["oracle"])
            ratio = ours / max(ref, 1e-6)
            ratios.append(ratio)
            line = [f"{case}-{na}", f"{ours:.3f}", f"{ref:.3f}", f"{ratio:.2f}",
                    f"{min(walls['bnb']):.2f}", f"{min(walls['oracle']):.2f}",
                    _agreement(picks, values)]
            table.append(line)
            print("  " + " | ".join(line), file=sys.stderr, flush=True)
    headers = ["design", "bnb s (best)", "oracle s (best)", "ratio", "bnb process s",
               "oracle process s", "optimum"]
    print(tabulate(table, headers=headers, tablefmt=args.format, disable_numparse=True))
    pycache.cleanup()
    over = [row[0] for row, r in zip(table, ratios, strict=True) if r > 1.0]
    print(f"\nratio at most 1.0 on {len(ratios) - len(over)} of {len(ratios)} designs"
          + (f" (above: {', '.join(over)})" if over else ""))
    return 0


def _agreement(picks: dict[str, tuple], values: dict[str, float]) -> str:
    """Whether the two solvers agree: the same design, a tie (another design of the same
    objective, 1e-6 relative; without --ties each solver reports one of them) or not."""
    a, b = values["bnb"], values["oracle"]
    same_value = abs(a - b) <= 1e-6 * max(1.0, abs(a), abs(b))
    if picks["bnb"] == picks["oracle"]:
        return "same design" if same_value else "same design, other value"
    if same_value:
        return f"tie: {picks['bnb']} / {picks['oracle']}"
    return f"DIFFERENT: {picks['bnb']} {a:.6g} / {picks['oracle']} {b:.6g}"


if __name__ == "__main__":
    sys.exit(main())
