"""Choose the best propeller, motor and battery for one objective, for each N_a.

Builds the paper's MILP (eqs. 12-74) for each number of actuators, solves it (our
branch-and-bound by default), lists every tie, and evaluates the optimum with the exact
nonlinear physics. The best design over all N_a is the one with the lowest objective value
(the paper's rule, section 3). With --catalog DIR, your own propellers.csv, motors.csv and
batteries.csv are used (see `multicopter catalog --template DIR`).
"""

from __future__ import annotations

import argparse
import json
import math

from tabulate import tabulate

from ..assumptions import load_assumptions
from ..catalog import load_catalog
from ..constraints import add_limit_arguments, limits_from_args
from ..errors import UserInputError
from ..formulation import OBJECTIVE_UNITS, OBJECTIVES, TEST_CASES, Spec
from ..layout import LAYOUTS
from ..optimize import SOLVERS, DesignResult, solve_design

HELP = "choose the best propeller, motor and battery for an objective"


def add_design_arguments(parser: argparse.ArgumentParser, *, several_actuators: bool) -> None:
    """The flags that say what to design (shared with `export`, `sweep`, `pareto`)."""
    if several_actuators:
        parser.add_argument("--actuators", type=int, nargs="+", default=[4, 6, 8], metavar="N",
                            help="numbers of actuators N_a, one MILP each (default: 4 6 8)")
    parser.add_argument("--catalog", metavar="DIR",
                        help="folder with propellers.csv, motors.csv, batteries.csv "
                        "(default: the paper's Tables 5-7)")
    parser.add_argument("--layout", choices=list(LAYOUTS), default=None,
                        help="; ".join(f"{k}: {v}" for k, v in LAYOUTS.items())
                        + ". Default: paper for the paper's catalog, consistent otherwise")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Flags of ``multicopter optimize``."""
    parser.add_argument("--objective", choices=list(OBJECTIVES), default=None,
                        help="the criterion of Table 1 (default: flight-time): "
                        + "; ".join(f"{k}: {v[2]}" for k, v in OBJECTIVES.items()))
    parser.add_argument("--case", choices=list(TEST_CASES),
                        help="a test case of the paper instead of --objective/--payload: "
                        + "; ".join(f"{k}: {v[2]}" for k, v in TEST_CASES.items()))
    parser.add_argument("--payload", type=float, default=None, metavar="KG",
                        help="payload m_L in kg (default 0)")
    add_design_arguments(parser, several_actuators=True)
    parser.add_argument("--solver", choices=SOLVERS, default="bnb",
                        help="bnb: our branch-and-bound (default); oracle: scipy.optimize.milp "
                        "(HiGHS); enumerate: every design evaluated with the exact physics")
    parser.add_argument("--time-limit", type=float, default=None, metavar="S",
                        help="time limit per MILP solve, seconds")
    parser.add_argument("--no-ties", action="store_true",
                        help="do not search for other optimal designs")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_limit_arguments(parser)


def resolve_design_problem(args: argparse.Namespace) -> tuple[str, float]:
    """(objective, payload) from --case or --objective/--payload."""
    if args.case:
        if args.objective is not None or args.payload is not None:
            raise UserInputError("--case sets the objective and payload: leave out "
                                 "--objective and --payload")
        objective, payload, _ = TEST_CASES[args.case]
        return objective, payload
    return args.objective or "flight-time", 0.0 if args.payload is None else args.payload


def load_inputs(args: argparse.Namespace):
    """The catalog, the assumptions and the layout the arguments ask for."""
    catalog = load_catalog(args.catalog)
    layout = args.layout
    if layout is None:
        sizes = (len(catalog.propellers), len(catalog.motors), len(catalog.batteries))
        layout = "paper" if args.catalog is None and sizes == (4, 3, 4) else "consistent"
    return catalog, load_assumptions(), layout


def limits_of(args: argparse.Namespace):
    """The designer limits given on the command line (None when none is given)."""
    return limits_from_args(args)


def make_spec(args: argparse.Namespace, n_actuators: int, layout: str) -> Spec:
    """The Spec for one N_a."""
    objective, payload = resolve_design_problem(args)
    limits = limits_of(args)
    if limits is not None:
        return Spec(n_actuators, payload, objective, layout, limits=limits)
    return Spec(n_actuators, payload, objective, layout)


def run(args: argparse.Namespace) -> int:
    """Solve one MILP per N_a and print the designs."""
    catalog, assumptions, layout = load_inputs(args)
    options = {} if args.time_limit is None else {"time_limit": args.time_limit}
    results: list[DesignResult] = []
    for na in args.actuators:
        spec = make_spec(args, na, layout)
        res = solve_design(catalog, assumptions, spec, args.solver,
                           find_ties=not args.no_ties, **options)
        if res.status == "infeasible":
            res.message = _diagnosis(catalog, assumptions, spec)
        results.append(res)
    best = _best(results)
    if args.json:
        print(json.dumps({
            "objective": results[0].spec.objective if results else None,
            "payload_kg": results[0].spec.payload_kg if results else None,
            "solver": args.solver,
            "layout": layout,
            "catalog": catalog.source,
            "designs": [r.to_json() for r in results],
            "best": None if best is None else best.to_json(),
        }, indent=2))
        return 0
    print(format_results(results, best))
    return 0


def _best(results: list[DesignResult]) -> DesignResult | None:
    """The best design over all N_a: the lowest exact objective (for power, the lowest total
    power N_a × x17: the paper's x17 is per propeller, see reference/ERRATA.md)."""
    solved = [r for r in results if r.design is not None and math.isfinite(r.comparison_value)]
    return min(solved, key=lambda r: r.comparison_value, default=None)


def _diagnosis(catalog, assumptions, spec) -> str:
    from ..diagnose import diagnose
    from ..formulation import build
    from ..limit_checks import hover_diagnosis

    hover = hover_diagnosis(catalog, assumptions, spec)
    if hover is not None:  # solve_design's own reason
        return f"N_a = {spec.n_actuators}: infeasible: {hover}"
    return f"N_a = {spec.n_actuators}: " + diagnose(build(catalog, assumptions, spec)).message


def format_results(results: list[DesignResult], best: DesignResult | None) -> str:
    """A table: one row per N_a."""
    rows = []
    for r in results:
        p = r.point
        rows.append([
            r.spec.n_actuators, r.status,
            *(r.design if r.design else ("-", "-", "-")),
            f"{p.flight_time_min:.2f}" if p else "-",
            f"{p.time_constant_ms:.1f}" if p else "-",
            f"{p.price_usd:.2f}" if p else "-",
            f"{100 * p.hover_throttle:.0f}" if p else "-",
            f"{r.objective:.6g}" if math.isfinite(r.objective) else "-",
            (f"{r.certificate.exact_objective:.6g}" if r.certificate else "-"),
            (f"{r.certificate.gap:.1e}" if r.certificate else "-"),
            f"{len(r.ties)}: " + ", ".join(str(list(t)) for t in r.ties) if r.ties else "-",
            r.nodes, f"{r.seconds:.2f}",
        ])
    spec = results[0].spec if results else None
    unit = OBJECTIVE_UNITS[spec.objective][1] if spec else ""
    head = ["N_a", "status", "propeller", "motor", "battery", "flight time (min)",
            "time constant (ms)", "price eq. 18 (USD)", "hover throttle (%)",
            f"MILP objective ({unit})", f"exact objective ({unit})", "gap", "ties", "nodes", "s"]
    title = ""
    if spec:
        title = (f"objective {spec.objective} ({OBJECTIVES[spec.objective][2]}), payload "
                 f"{spec.payload_kg:g} kg, {spec.layout} layout, {results[0].solver}\n")
    out = title + tabulate(rows, headers=head, tablefmt="simple")
    notes = [f"N_a = {r.spec.n_actuators}: {r.certificate.describe()}" for r in results
             if r.certificate is not None]
    notes += [r.message for r in results if r.message]
    if notes:
        out += "\n\n" + "\n".join(notes)
    if best is not None:
        what = (f"lowest total power {best.total_power_w:.6g} W" if best.spec.objective == "power"
                else f"lowest exact objective {best.comparison_value:.6g} {unit}")
        out += (f"\n\nbest: N_a = {best.spec.n_actuators}, propeller {best.design[0]}, motor "
                f"{best.design[1]}, battery {best.design[2]} ({what})")
    return out
