"""The designs layout on seeded samples of the market catalog: our branch-and-bound beside
HiGHS (``scipy.optimize.milp``, with and without its presolve) on the same model.

One model per sample size (N_a = 4, no payload, flight time, the default hover limit):
one boolean per admissible design. Its LP is integral, so the question is only what each
solver pays for a model with that many columns.

    python benchmarks/designs_layout.py [--sizes 10x10x10 20x20x20 ...] [--time-limit 60]
"""

from __future__ import annotations

import argparse
import sys
import time

from tabulate import tabulate

from milp.bnb import solve
from milp.oracle import solve as oracle_solve
from multicopter.assumptions import load_assumptions
from multicopter.constraints import DesignLimits
from multicopter.designs_layout import build_designs_model
from multicopter.formulation import Spec
from multicopter.market import market_sample

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from market import _highs_without_presolve  # noqa: E402  (the same peer as market.py)

HEADERS = ["sample", "designs", "build s", "ours s", "HiGHS (no presolve) s",
           "HiGHS (presolve) s", "ours / HiGHS (no presolve)", "same pick"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", nargs="+", default=["10x10x10", "20x20x20", "30x40x20",
                                                       "50x60x30"])
    parser.add_argument("--time-limit", type=float, default=60.0)
    args = parser.parse_args(argv)
    assumptions = load_assumptions()
    spec = Spec(4, 0.0, "flight-time", "designs", DesignLimits(max_hover_throttle=1.0))
    rows = []
    for size in args.sizes:
        p, m, b = (int(v) for v in size.split("x"))
        catalog = market_sample(p, m, b, seed=0)
        t0 = time.perf_counter()
        built = build_designs_model(catalog, assumptions, spec)
        t_build = time.perf_counter() - t0
        t0 = time.perf_counter()
        ours = solve(built.model, time_limit=args.time_limit, progress_interval=None)
        t_ours = time.perf_counter() - t0
        t0 = time.perf_counter()
        bare = _highs_without_presolve(built.model, args.time_limit)
        t_bare = time.perf_counter() - t0
        t0 = time.perf_counter()
        full = oracle_solve(built.model, time_limit=args.time_limit)
        t_full = time.perf_counter() - t0
        picks = {built.design_of(r.x) for r in (ours, bare, full) if r.x is not None}
        rows.append([size, len(built.designs), f"{t_build:.2f}",
                     f"{t_ours:.2f} ({ours.status})", f"{t_bare:.2f} ({bare.status})",
                     f"{t_full:.2f} ({full.status})", f"{t_ours / t_bare:.2f}",
                     "yes" if len(picks) == 1 else str(sorted(picks))])
        print(rows[-1], file=sys.stderr, flush=True)
    print(tabulate(rows, headers=HEADERS, tablefmt="github"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
