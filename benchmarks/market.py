"""The market catalog (reference/catalogs/market, 97 x 140 x 55 = 746,900 designs per N_a):
`multicopter optimize`'s own solve beside HiGHS on the same model and beside enumeration.

For each objective at one N_a and payload, in the compact layout with the default hover limit
(what `multicopter optimize --catalog market --layout compact` solves):

- ours: `multicopter.optimize.solve_design` (build, branch-and-bound, refinement, certificate),
  without the tie search, with `--time-limit` per solve;
- HiGHS: `scipy.optimize.milp` on the same built model (`milp.oracle.solve`), same time limit;
- enumeration: every design evaluated once (`multicopter.limit_checks.admissible_designs`, what
  `--solver enumerate` does), then the best of each objective (`multicopter.design.best`).

"= exact": the pick is enumeration's optimum or one of its ties.

    python benchmarks/market.py [--actuators 4] [--payload 0] [--objectives ...]
                                [--time-limit 60] [--no-enumeration]
"""

from __future__ import annotations

import argparse
import sys
import time

from tabulate import tabulate

from milp.oracle import solve as oracle_solve
from multicopter.assumptions import load_assumptions
from multicopter.catalog import load_catalog
from multicopter.constraints import DesignLimits
from multicopter.design import best
from multicopter.formulation import OBJECTIVES, Spec, build
from multicopter.limit_checks import admissible_designs
from multicopter.optimize import solve_design

HEADERS = ["objective", "columns x rows", "build s", "our status", "our nodes", "our s",
           "certified", "HiGHS status", "HiGHS s", "ours / HiGHS", "enumeration s",
           "= exact (ours, HiGHS)"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--actuators", type=int, default=4)
    parser.add_argument("--payload", type=float, default=0.0)
    parser.add_argument("--objectives", nargs="+", default=list(OBJECTIVES),
                        choices=list(OBJECTIVES))
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--no-enumeration", action="store_true")
    args = parser.parse_args(argv)
    catalog, assumptions = load_catalog("market"), load_assumptions()
    limits = DesignLimits(max_hover_throttle=1.0)
    admissible, t_enum = None, float("nan")
    if not args.no_enumeration:
        t0 = time.perf_counter()
        admissible = admissible_designs(catalog, assumptions, args.actuators, args.payload,
                                        limits)
        t_enum = time.perf_counter() - t0
        print(f"enumeration: {len(admissible)} admissible designs in {t_enum:.1f} s",
              file=sys.stderr, flush=True)
    rows = []
    for name in args.objectives:
        spec = Spec(args.actuators, args.payload, name, "compact", limits)
        t0 = time.perf_counter()
        form = build(catalog, assumptions, spec)
        t_build = time.perf_counter() - t0
        mf = form.model.matrix()
        shape = (mf.m, mf.n)
        t0 = time.perf_counter()
        ours = solve_design(catalog, assumptions, spec, "bnb", find_ties=False,
                            time_limit=args.time_limit, progress_interval=None)
        t_ours = time.perf_counter() - t0
        t0 = time.perf_counter()
        peer = oracle_solve(form.model, time_limit=args.time_limit)
        t_peer = time.perf_counter() - t0
        optima: set[tuple[int, int, int]] = set()
        if admissible:
            optimum, ties = best(admissible, name)
            optima = {optimum.components, *(t.components for t in ties)}

        def mark(design, optima=optima):
            if design is None:
                return "-"
            if not optima:
                return str(design)
            return "yes" if design in optima else str(design)

        peer_pick = form.design_of(peer.x) if peer.x is not None else None
        rows.append([name, f"{shape[1]} x {shape[0]}", f"{t_build:.1f}", ours.status,
                     ours.nodes, f"{t_ours:.1f}",
                     "yes" if ours.certificate and ours.certificate.certified else "no",
                     peer.status, f"{t_peer:.1f}", f"{t_ours / t_peer:.2f}", f"{t_enum:.1f}",
                     f"{mark(ours.design)}, {mark(peer_pick)}"])
        print(f"{name}: {rows[-1]}", file=sys.stderr, flush=True)
        del form
    print(tabulate(rows, headers=HEADERS, tablefmt="github"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
