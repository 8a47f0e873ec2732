"""The market catalog (reference/catalogs/market, 97 x 140 x 55 = 746,900 designs per N_a):
`multicopter optimize`'s own solve beside HiGHS on the same model and beside enumeration.

For each objective at one N_a and payload, in one layout (``compact``, the paper's rows; or
``designs``, one boolean per admissible design, what `multicopter optimize --catalog market`
solves by default) with the default hover limit:

- ours: `multicopter.optimize.solve_design` (build, branch-and-bound, refinement, certificate),
  without the tie search, with `--time-limit` per solve;
- HiGHS: `scipy.optimize.milp` on the same built model (`milp.oracle.solve`), same time limit;
  for the designs layout with HiGHS's presolve off (``--highs-presolve`` to keep it): on a
  one-hot row over hundreds of thousands of columns its presolve alone runs for minutes,
  past the time limit;
- enumeration: every design evaluated once (`multicopter.limit_checks.admissible_designs`, what
  `--solver enumerate` does), then the best of each objective (`multicopter.design.best`).

"= exact": the pick is enumeration's optimum or one of its ties. Enumeration takes minutes
at this size: ``--save-exact FILE`` keeps its optima (JSON: objective → [optimum, ties]) and
``--exact FILE`` reads them back instead of enumerating again.

    python benchmarks/market.py [--layout compact|designs] [--actuators 4] [--payload 0]
                                [--objectives ...] [--time-limit 60] [--no-enumeration]
                                [--save-exact FILE | --exact FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

from tabulate import tabulate

from milp.oracle import solve as oracle_solve
from multicopter.assumptions import load_assumptions
from multicopter.catalog import load_catalog
from multicopter.constraints import DesignLimits
from multicopter.design import best
from multicopter.designs_layout import build_designs_model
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
    parser.add_argument("--layout", choices=["compact", "designs"], default="compact")
    parser.add_argument("--save-exact", metavar="FILE")
    parser.add_argument("--exact", metavar="FILE")
    parser.add_argument("--highs-presolve", action="store_true",
                        help="keep HiGHS's presolve on the designs layout")
    parser.add_argument("--no-highs", action="store_true",
                        help="leave HiGHS out (on the full designs layout it does not finish: "
                        "benchmarks/README.md)")
    args = parser.parse_args(argv)
    catalog, assumptions = load_catalog("market"), load_assumptions()
    limits = DesignLimits(max_hover_throttle=1.0)
    exact: dict[str, set[tuple[int, int, int]]] = {}
    t_enum = float("nan")
    if args.exact:
        saved = json.loads(open(args.exact, encoding="utf-8").read())
        t_enum = float(saved.get("seconds", float("nan")))
        exact = {name: {tuple(saved[name][0]), *(tuple(t) for t in saved[name][1])}
                 for name in OBJECTIVES if name in saved}
    elif not args.no_enumeration:
        t0 = time.perf_counter()
        admissible = admissible_designs(catalog, assumptions, args.actuators, args.payload,
                                        limits)
        t_enum = time.perf_counter() - t0
        print(f"enumeration: {len(admissible)} admissible designs in {t_enum:.1f} s",
              file=sys.stderr, flush=True)
        saved = {"seconds": t_enum, "admissible": len(admissible)}
        for name in OBJECTIVES:
            optimum, ties = best(admissible, name)
            saved[name] = [list(optimum.components), [list(t.components) for t in ties]]
            exact[name] = {optimum.components, *(t.components for t in ties)}
        if args.save_exact:
            with open(args.save_exact, "w", encoding="utf-8") as f:
                json.dump(saved, f)
    rows = []
    for name in args.objectives:
        spec = Spec(args.actuators, args.payload, name, args.layout, limits)
        t0 = time.perf_counter()
        if args.layout == "designs":
            built = build_designs_model(catalog, assumptions, spec)
            model, design_of = built.model, built.design_of
        else:
            form = build(catalog, assumptions, spec)
            model, design_of = form.model, form.design_of
        t_build = time.perf_counter() - t0
        mf = model.matrix()
        shape = (mf.m, mf.n)
        t0 = time.perf_counter()
        ours = solve_design(catalog, assumptions, spec, "bnb", find_ties=False,
                            time_limit=args.time_limit, progress_interval=None)
        t_ours = time.perf_counter() - t0
        t0 = time.perf_counter()
        if args.no_highs:
            peer = None
        elif args.layout == "designs" and not args.highs_presolve:
            peer = _highs_without_presolve(model, args.time_limit)
        else:
            peer = oracle_solve(model, time_limit=args.time_limit)
        t_peer = time.perf_counter() - t0
        optima = exact.get(name, set())

        def mark(design, optima=optima):
            if design is None:
                return "-"
            if not optima:
                return str(design)
            return "yes" if design in optima else str(design)

        peer_pick = design_of(peer.x) if peer is not None and peer.x is not None else None
        rows.append([name, f"{shape[1]} x {shape[0]}", f"{t_build:.1f}", ours.status,
                     ours.nodes, f"{t_ours:.1f}",
                     "yes" if ours.certificate and ours.certificate.certified else "no",
                     *((peer.status, f"{t_peer:.1f}", f"{t_ours / t_peer:.2f}") if peer
                       else ("-", "-", "-")), f"{t_enum:.1f}",
                     f"{mark(ours.design)}, {mark(peer_pick)}"])
        print(f"{name}: {rows[-1]}", file=sys.stderr, flush=True)
        del model, mf
    print(tabulate(rows, headers=HEADERS, tablefmt="github"))
    return 0


def _highs_without_presolve(model, time_limit: float):
    """``scipy.optimize.milp`` (HiGHS) with its presolve off, ``mip_rel_gap = 0``: what
    :func:`milp.oracle.solve` does, less the presolve."""
    from scipy.optimize import Bounds, LinearConstraint, milp

    from milp import SolveResult

    mf = model.matrix()
    r = milp(mf.c, constraints=LinearConstraint(mf.A, mf.row_lower, mf.row_upper),
             bounds=Bounds(mf.col_lower, mf.col_upper), integrality=mf.integrality,
             options={"presolve": False, "time_limit": time_limit, "mip_rel_gap": 0.0})
    status = {0: "optimal", 1: "time_limit", 2: "infeasible"}.get(r.status, "error")
    return SolveResult(status, x=r.x, objective=float(r.fun) if r.x is not None else math.nan,
                       solver="oracle", message=r.message)


if __name__ == "__main__":
    sys.exit(main())
