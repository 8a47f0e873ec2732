"""The paper's models from their MPS files alone: `python -m milp solve` beside HiGHS.

Each model is exported by `multicopter export` (run in this process) into a temporary
folder; an MPS file carries no branching priorities and no piecewise-linear records, so
the branch-and-bound sees only the rows. Ours is `milp.cli.solve_file`, the code path of
`python -m milp solve FILE` (read the file, then `milp.bnb.solve` with the command's
defaults); HiGHS is `highspy` reading the same file (`readModel` + `run`, `mip_rel_gap`
0, as our oracle sets it). Both times include reading the file. The 9 designs (Tests
I-III x N_a = 4, 6, 8) and the other objectives of Table 1 at N_a = 4, 6, 8 (the
time-constant objective at no payload is Test III's model, so it is not repeated), each
solved `--repeat` times per solver, alternately (median reported).

    python benchmarks/paper_from_mps.py [--repeat 3] [--layout paper] [--quick]
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import sys
import tempfile
import time
from pathlib import Path

from tabulate import tabulate

from milp.cli import solve_file
from multicopter.cli import main as multicopter_main

#: The models: (name, arguments of `multicopter export` that choose the problem).
MODELS: list[tuple[str, list[str]]] = (
    [(f"{case}-{na}", ["--case", case, "--actuators", str(na)])
     for case in ("I", "II", "III") for na in (4, 6, 8)]
    + [(f"{objective}-{na}", ["--objective", objective, "--actuators", str(na)])
       for objective in ("power", "price", "roll-inertia", "pitch-inertia")
       for na in (4, 6, 8)]
)


def export(args: list[str], layout: str, path: Path) -> None:
    """Write one model with `multicopter export` (its report line goes to stderr)."""
    with contextlib.redirect_stdout(sys.stderr):
        status = multicopter_main(["export", *args, "--layout", layout, "-o", str(path)])
    if status != 0:
        raise SystemExit(f"multicopter export {' '.join(args)} failed with status {status}")


def ours(path: Path, time_limit: float) -> tuple[float, dict]:
    """`python -m milp solve` on the file, in this process: seconds and the result."""
    start = time.perf_counter()
    _, result = solve_file(str(path), time_limit=time_limit)
    seconds = time.perf_counter() - start
    return seconds, {"status": result.status, "objective": result.objective,
                     "bound": result.bound, "nodes": result.nodes}


def highs(path: Path, time_limit: float) -> tuple[float, dict]:
    """HiGHS reading and solving the same file: seconds and the result."""
    import highspy

    start = time.perf_counter()
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("mip_rel_gap", 0.0)
    h.setOptionValue("time_limit", float(time_limit))
    h.readModel(str(path))
    h.run()
    seconds = time.perf_counter() - start
    info = h.getInfo()
    status = h.modelStatusToString(h.getModelStatus())
    return seconds, {"status": status, "objective": info.objective_function_value,
                     "bound": info.mip_dual_bound, "nodes": info.mip_node_count}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="solves per solver and model (median)")
    ap.add_argument("--layout", default="paper", help="the layout to export (default paper)")
    ap.add_argument("--time-limit", type=float, default=120.0, help="seconds per solve")
    ap.add_argument("--quick", action="store_true", help="only I-4, II-4 and III-4")
    ap.add_argument("--format", default="github", help="tabulate table format")
    args = ap.parse_args(argv)
    models = [m for m in MODELS if m[0] in ("I-4", "II-4", "III-4")] if args.quick else MODELS
    rows, ratios, proven = [], [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, model_args in models:
            path = Path(tmp) / f"{name}.mps"
            export(model_args, args.layout, path)
            t_ours, t_highs = [], []
            for _ in range(args.repeat):  # alternately, so both meet the same machine
                t, r_ours = ours(path, args.time_limit)
                t_ours.append(t)
                t, r_highs = highs(path, args.time_limit)
                t_highs.append(t)
            a, b = statistics.median(t_ours), statistics.median(t_highs)
            same = abs(r_ours["objective"] - r_highs["objective"]) <= 1e-6 * max(
                1.0, abs(r_highs["objective"]))
            proven += r_ours["status"] == "optimal"
            ratios.append(a / b)
            rows.append([name, r_ours["status"], r_ours["nodes"], f"{a:.2f}",
                         r_highs["status"], r_highs["nodes"], f"{b:.2f}", f"{a / b:.2f}",
                         f"{r_ours['objective']:.10g}", "yes" if same else "NO"])
            print(f"{name}: ours {a:.2f} s ({r_ours['status']}, {r_ours['nodes']} nodes), "
                  f"HiGHS {b:.2f} s", file=sys.stderr)
    print(tabulate(rows, headers=["model", "our status", "our nodes", "our s", "HiGHS status",
                                  "HiGHS nodes", "HiGHS s", "ours / HiGHS", "our objective",
                                  "same optimum"], tablefmt=args.format))
    print(f"\n{proven} of {len(rows)} proven optimal from the file; ratio ours / HiGHS: median "
          f"{statistics.median(ratios):.2f}, worst {max(ratios):.2f}, best {min(ratios):.2f} "
          f"({args.layout} layout, {args.repeat} repetitions each, file read included)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
