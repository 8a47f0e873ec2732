"""The non-dominated designs of two objectives, by ε-constraint MILPs, checked by enumeration.

For each N_a: minimise the first objective subject to the second ≤ ε, then the second at that
first (a lexicographic step), and tighten ε below the point found until the MILP is
infeasible (see :mod:`multicopter.sweep`). The front is compared with the exact non-dominated
set of the enumerated designs under the same limits; a difference is printed (it can only come
from the piecewise-linear approximations). "flight-time" is maximised (min x21).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from tabulate import tabulate

from milp.runcontrol import shielded

from ..assumptions import Assumptions
from ..catalog import Catalog
from ..constraints import DesignLimits
from ..errors import UserInputError
from ..parallel import Failed, Problem, Results, Unfinished, run_all
from ..problem import OBJECTIVES
from ..sweep import ParetoFront, pareto_front, plot_pareto
from ..validate import PAYLOAD_KG
from . import deadline_of, reporter_of, stop_status
from ._args import add_common_arguments, parallel_options
from .optimize import (
    component_legend,
    physics_and_ratings_json,
    physics_and_ratings_lines,
    resolved_limits,
)
from .sweep import check_common_arguments, load

HELP = "non-dominated designs of two objectives (ε-constraint MILPs checked by enumeration)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """--objectives, --payload and the common flags."""
    parser.add_argument("--objectives", nargs=2, required=True, choices=list(OBJECTIVES),
                        metavar="OBJ", help=f"two of {', '.join(OBJECTIVES)}")
    parser.add_argument("--payload", type=float, default=0.0, metavar="KG",
                        help=f"payload m_L, {PAYLOAD_KG.describe()} (default 0)")
    add_common_arguments(parser, [4])


def run(args: argparse.Namespace) -> int:
    """Find, check and print the fronts."""
    if args.objectives[0] == args.objectives[1]:
        raise UserInputError(f"--objectives: two different objectives, got "
                             f"{args.objectives[0]} twice")
    PAYLOAD_KG.check(args.payload, "--payload")
    limits, options = check_common_arguments(args)
    parallel = parallel_options(args)
    reporter = reporter_of(args)
    reporter.phase("reading the catalog")
    catalog, assumptions, layout, actuators = load(args)
    limits = resolved_limits(args, catalog, assumptions, limits)
    serial = parallel["jobs"] == 1 and parallel["dask_address"] is None

    def progress(k: int, line: str) -> None:
        reporter.line(f"[solve {k}] {line}")

    def finished(k: int, total: int, elapsed: float, front) -> None:
        if not args.quiet and not serial:
            what = (f"N_a {front.n_actuators}: {len(front.points)} designs"
                    if isinstance(front, ParetoFront) else f"failed: {front.error}")
            print(f"[{k}/{total}, {elapsed:.1f} s] {what}", file=sys.stderr, flush=True)

    # one front per problem (a worker's with --jobs/--dask: a line per finished front)
    extra = (("progress", progress),) if serial and not args.quiet else ()
    problems = [Problem(pareto_front, (catalog, assumptions, tuple(args.objectives), na,
                                       args.payload),
                        (("layout", layout), ("solver", args.solver), ("limits", limits),
                         ("deadline", deadline_of(args)), *extra, *options.items()))
                for na in actuators]
    fronts = run_all(problems, **parallel, progress=finished, reporter=reporter,
                     describe=lambda k: f"the front of N_a {actuators[k]}",
                     deadline=deadline_of(args))
    with shielded():
        _print_fronts(args, fronts, actuators, catalog, assumptions, layout, limits)
    return stop_status(args, fronts)


def _print_fronts(args: argparse.Namespace, results: Results, actuators: list[int],
                  catalog: Catalog, assumptions: Assumptions, layout: str,
                  limits: DesignLimits | None) -> None:
    """The fronts as JSON or text (and the plot), with the N_a that failed or did not finish."""
    fronts, failed, unfinished = _sorted_results(results, actuators)
    if args.plot:
        plot_pareto(fronts, args.plot)
    if args.json:
        out = _fronts_json(args, fronts, failed, unfinished, catalog, assumptions, layout,
                           limits)
        print(json.dumps(out, indent=2, allow_nan=False))
        return
    print("\n".join(physics_and_ratings_lines(args, catalog, assumptions)))
    if limits:
        print("limits: " + "; ".join(limits.describe()))
    for f in fronts:
        _print_front(args, f, catalog)
    for na, f in failed.items():
        print(f"N_a {na}: failed: {f.error}")
    for na, f in unfinished.items():
        print(f"N_a {na}: {f.reason}: not finished")
    if args.plot:
        print(f"plot: {args.plot}")


def _sorted_results(results: Results, actuators: list[int]
                    ) -> tuple[list[ParetoFront], dict[int, Failed], dict[int, Unfinished]]:
    """The fronts found, and the problems that failed or did not finish, by N_a."""
    found: list = list(results)
    failed = {na: f for na, f in zip(actuators, found, strict=True) if isinstance(f, Failed)}
    unfinished = {na: f for na, f in zip(actuators, found, strict=True)
                  if isinstance(f, Unfinished)}
    return [f for f in found if isinstance(f, ParetoFront)], failed, unfinished


def _fronts_json(args: argparse.Namespace, fronts: list[ParetoFront], failed: dict[int, Failed],
                 unfinished: dict[int, Unfinished], catalog: Catalog, assumptions: Assumptions,
                 layout: str, limits: DesignLimits | None) -> dict[str, Any]:
    """The ``--json`` object."""
    out = {
        "objectives": list(args.objectives),
        "payload_kg": args.payload,
        "layout": layout,
        "solver": args.solver,
        "limits": limits.to_json() if limits else {},
        **physics_and_ratings_json(args, catalog, assumptions),
        "fronts": [f.to_json() for f in fronts],
        "failed": [{"actuators": na, "status": "error", "message": f.error}
                   for na, f in failed.items()]
        + [{"actuators": na, "status": f.reason, "message": "not finished"}
           for na, f in unfinished.items()],
        "agrees": all(f.agrees for f in fronts) and not failed and not unfinished,
    }
    if args.plot:
        out["plot"] = args.plot
    return out


def _print_front(args: argparse.Namespace, f: ParetoFront, catalog: Catalog) -> None:
    """One front: its designs, their components and how it compares with enumeration."""
    s1, s2 = OBJECTIVES[args.objectives[0]].display, OBJECTIVES[args.objectives[1]].display
    print(f"N_a {f.n_actuators}, payload {f.payload_kg:g} kg: {len(f.points)} non-dominated "
          f"designs ({f.solves} MILP solves, {f.seconds:.1f} s; "
          f"{f.exhaustive.admissible:,} admissible designs enumerated)")
    rows = [[*p.design, s1.of(p.point), s2.of(p.point), len(f.ties_of(p)),
             p.certificate.gap if p.certificate else None] for p in f.points]
    print(tabulate(rows, headers=["propeller", "motor", "battery", s1.label, s2.label,
                                  "ties", f"gap ({args.objectives[0]})"],
                   floatfmt=["g", "g", "g", s1.floatfmt, s2.floatfmt, "g", ".1e"],
                   missingval="-"))
    if f.points:
        print("components:")
        print("\n".join(component_legend(catalog, [p.design for p in f.points])))
    if f.stopped:
        print(f"stopped at the time limit after {len(f.points)} of the "
              f"{len(f.exact)} non-dominated designs enumeration finds")
    elif f.agrees:
        print(f"enumeration: the same {len(f.exact)} non-dominated designs")
    else:
        print("enumeration differs (piecewise-linear approximation):")
        for line in f.differences():
            print(f"  {line}")
    print()
