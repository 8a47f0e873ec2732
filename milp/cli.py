"""The ``python -m milp`` command: solve an MPS file, or print its matrix statistics.

Exit status: 0 when the command ran (whatever the solve's status), 2 for an
unreadable or malformed file or a bad argument (one line on stderr, no
traceback), 1 if the solver itself failed (a point that violates a row, a
backend failure), also as one line.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
from collections.abc import Sequence
from typing import Any

from .atomic import OutputError, discard_stdout, guarded_stdout
from .errors import MilpError, SolutionViolationError, SolverError
from .model import Model
from .result import SolveResult
from .runcontrol import EXIT_INTERRUPTED, Stopped, stop_on_signals

PROG = "python -m milp"

_SOLVE_EPILOG = """\
output:
  status, objective, bound, gap, nodes and seconds, one per line; with --json
  one JSON object with the keys status, objective, bound, gap, nodes, seconds,
  x (column name -> value) and also lp_solves, solver, message. Numbers that
  are not finite (no point found, unbounded) are null in JSON. Nothing a
  solver library prints reaches stdout (it goes to stderr).

--compare:
  solves with both, prints both answers and a verdict: they agree, or which
  is right. The oracle is not ground truth: a disagreement is settled by
  checking each point against every row (absolute tolerance 1e-6, see
  milp.feasibility), a checked point refuting an "infeasible" or a worse
  "optimal", and by an independent solve with highspy called directly (when
  it is installed). With --json: {"bnb": {...}, "oracle": {...},
  "settlement": {"agree", "right", "wrong", "reasons", "referee", "summary"}}.

--tree FILE / --tree-json FILE:
  the branch-and-bound's search tree, as a picture (.png, .pdf or .svg; needs
  matplotlib) and as JSON. Every node appears once with its status: branched,
  pruned (by its LP bound, or by its parent's before its LP), infeasible (its LP,
  or bound propagation without an LP), integer, failed (LP failure) or open (left
  at a time/node limit). JSON: {"file", "format", "sense", "status", "message",
  "counts", "processed", "incumbent": {"node", "source", "objective", "path"},
  "nodes": [{"id", "parent", "depth", "status", "bound", "objective", "lp",
  "processed", "reason", "branched_on", "branch_kind", "branch_group",
  "branch_column", "direction", "change", "fractional", "integral",
  "on_incumbent_path"}]} (see milp.bnb.record); "processed" equals the result's
  "nodes" (but for the feasibility search after an unbounded root relaxation,
  which is not recorded). A large tree is drawn to its first levels with a
  panel of node counts per depth. Both are checked writable before the solve.

--textbook:
  the branch-and-bound of a course (BnbOptions.textbook): best-bound node
  selection, most-fractional branching on one column, and no presolve, cuts,
  heuristics, propagation, reduced-cost fixing, hints or structure detection.
  Same optimum, proven the same way; compare its nodes and seconds with the
  default's.

files written (--log, --tree, --tree-json):
  each whole or not at all: written to a temporary file beside it and renamed
  when complete; a write error (a full disk) leaves the file as it was.

exit status:
  0 the solve ran, whatever its status (optimal, infeasible, unbounded,
    time_limit, node_limit, error);
  1 the solver failed (e.g. its point violates a row: a defect, reported), or
    an output (a file, stdout) could not be written;
  2 the file cannot be read or is malformed, or an argument is bad;
  130 interrupted (Ctrl-C, SIGTERM).
"""

_STATS_EPILOG = """\
warnings (the tolerances are those of the solver, 1e-6):
  dynamic range  a row whose max|a|/min|a| over its nonzeros exceeds
                 1/feas_tol = 1e6: a unit change of the column with the
                 smallest coefficient then moves the row by less than the
                 tolerance times its largest coefficient, so the tolerance
                 and round-off can hide that column's effect.
  big-M          a coefficient |a| >= 1/int_tol = 1e6 on an integer column,
                 or a big-M of that size recorded by a rule: a binary at
                 1e-6 counts as 0 yet still moves the row by |a|*1e-6 >= 1.

exit status: 0 it ran; 1 stdout could not be written; 2 the file cannot be read
or is malformed; 130 interrupted (Ctrl-C, SIGTERM).
"""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # exit status 2, like argparse, one line
        self.exit(2, f"{self.prog}: error: {message}\n")


def _non_negative_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not v >= 0 or math.isinf(v):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text!r}")
    return v


def _non_negative_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
    return v


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m milp``."""
    parser = _Parser(
        prog=PROG,
        description=(
            "Solve a mixed-integer program read from an MPS file with the project's own "
            "branch-and-bound (or the scipy/HiGHS oracle), or print its matrix statistics."
        ),
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    _add_solve_command(sub)
    _add_stats_command(sub)
    return parser


def _add_solve_command(sub: Any) -> None:
    """The ``solve`` subcommand; its arguments in the order ``--help`` lists them."""
    solve = sub.add_parser(
        "solve",
        help="solve an MPS file",
        description=(
            "Read FILE (MPS, fixed or free format, optionally .gz) and solve it by "
            "branch-and-bound (milp.bnb), or with --oracle by scipy.optimize.milp."
        ),
        epilog=_SOLVE_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    solve.add_argument("file", metavar="FILE", help="the MPS file (.mps or .mps.gz)")
    solve.add_argument(
        "--json", action="store_true", help="print one JSON object instead of text lines"
    )
    _add_limit_arguments(solve)
    _add_solver_arguments(solve)
    _add_output_arguments(solve)
    solve.add_argument(
        "--textbook",
        action="store_true",
        help="the textbook branch-and-bound: best-bound, most-fractional, no presolve, "
        "cuts, heuristics or propagation (see below); with --compare, for its "
        "branch-and-bound; not available with --oracle",
    )
    solve.set_defaults(run=_run_solve)


def _add_limit_arguments(solve: argparse.ArgumentParser) -> None:
    """``--time-limit``, ``--node-limit`` and ``--gap``: when the solve stops."""
    solve.add_argument(
        "--time-limit",
        metavar="S",
        type=_non_negative_float,
        default=None,
        help="stop after S seconds of wall-clock time (status time_limit); default: none",
    )
    solve.add_argument(
        "--node-limit",
        metavar="N",
        type=_non_negative_int,
        default=None,
        help="stop after N branch-and-bound nodes (status node_limit); default: none; "
        "not available with --oracle",
    )
    solve.add_argument(
        "--gap",
        metavar="REL",
        type=_non_negative_float,
        default=0.0,
        help="stop once |objective - bound| <= REL * max(1, |objective|); "
        "default 0: prove optimality",
    )


def _add_solver_arguments(solve: argparse.ArgumentParser) -> None:
    """``--oracle`` and ``--compare``: which solver answers."""
    solve.add_argument(
        "--oracle",
        action="store_true",
        help="solve with scipy.optimize.milp (HiGHS) instead of the branch-and-bound "
        "(linear objectives only)",
    )
    solve.add_argument(
        "--compare",
        action="store_true",
        help="solve with both the branch-and-bound and the oracle and say whether they "
        "agree, or which is right (see below)",
    )


def _add_output_arguments(solve: argparse.ArgumentParser) -> None:
    """``--log``, ``--tree`` and ``--tree-json``: the files a solve can write."""
    solve.add_argument(
        "--log",
        metavar="FILE",
        default=None,
        help="write the branch-and-bound node-event log to FILE, one tab-separated line "
        "per event (format: see milp.bnb); not available with --oracle",
    )
    solve.add_argument(
        "--tree",
        metavar="FILE",
        default=None,
        help="draw the search tree to FILE (.png, .pdf, .svg; needs matplotlib); "
        "not available with --oracle or --compare",
    )
    solve.add_argument(
        "--tree-json",
        metavar="FILE",
        default=None,
        help="write the search tree's nodes to FILE as JSON (keys below); not available "
        "with --oracle or --compare",
    )


def _add_stats_command(sub: Any) -> None:
    """The ``stats`` subcommand."""
    stats = sub.add_parser(
        "stats",
        help="print an MPS file's matrix statistics and numerical warnings",
        description=(
            "Read FILE and print rows, columns, integers (binary / general), nonzeros, the "
            "range of nonzero magnitudes of A, b, the column bounds, g and Q, and warnings "
            "for big-M values and dynamic ranges that threaten a 1e-6 tolerance."
        ),
        epilog=_STATS_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    stats.add_argument("file", metavar="FILE", help="the MPS file (.mps or .mps.gz)")
    stats.add_argument("--json", action="store_true", help="print one JSON object")
    stats.set_defaults(run=_run_stats)


def _read(path: str) -> Model:
    from .mps import read_mps

    return read_mps(path)


def _fmt(v: float | None) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f"{v:.10g}"


def solve_file(
    path: str,
    *,
    oracle: bool = False,
    time_limit: float | None = None,
    node_limit: int | None = None,
    gap: float = 0.0,
    log: str | None = None,
    **options: Any,
) -> tuple[Model, SolveResult]:
    """Read an MPS file and solve it as ``python -m milp solve`` does.

    Parameters
    ----------
    path : str
        The MPS file (fixed or free, optionally ``.gz``).
    oracle : bool
        Solve with :func:`milp.oracle.solve` (scipy/HiGHS) instead of :func:`milp.bnb.solve`.
    time_limit, node_limit, gap, log
        As the command's ``--time-limit``, ``--node-limit``, ``--gap`` and ``--log``.
    **options
        Further :class:`milp.bnb.BnbOptions` fields (the branch-and-bound only).

    Returns
    -------
    (Model, SolveResult)
        The model read and the result. The solvers' own printing goes to stderr.
    """
    model = _read(path)
    # stdout carries only the answer (one JSON object with --json); OSQP 1.1 prints
    # "Polishing not needed ..." through Python's stdout even with verbose=False.
    with contextlib.redirect_stdout(sys.stderr):
        if oracle:
            from .oracle import solve as oracle_solve

            result = oracle_solve(model, time_limit=time_limit, rel_gap=gap)
        else:
            from .bnb import solve

            result = solve(model, time_limit=time_limit, node_limit=node_limit,
                           rel_gap=gap, log=log, **options)
    return model, result


def _run_solve(args: argparse.Namespace) -> int:
    _refuse_bad_combinations(args)
    tree_wanted = args.tree is not None or args.tree_json is not None
    textbook: dict[str, Any] = {}
    if args.textbook:
        from .bnb.options import TEXTBOOK

        textbook = dict(TEXTBOOK)
    _check_output_paths(args)
    with _log_file(args.log) as log:
        return _solve_and_print(args, textbook, tree_wanted, log)


def _refuse_bad_combinations(args: argparse.Namespace) -> None:
    """Raise a :class:`_UsageError` for flags that exclude each other."""
    if args.oracle and args.compare:
        raise _UsageError("--oracle and --compare exclude each other (--compare runs both)")
    if args.oracle and args.node_limit is not None:
        raise _UsageError("--node-limit is not available with --oracle")
    if args.oracle and args.log is not None:
        raise _UsageError("--log is not available with --oracle (it logs the branch-and-bound)")
    for flag, given in (("--tree", args.tree), ("--tree-json", args.tree_json)):
        if given is not None and (args.oracle or args.compare):
            raise _UsageError(f"{flag} is not available with "
                              f"{'--oracle' if args.oracle else '--compare'} "
                              "(it draws the branch-and-bound's tree of a single solve)")
    if args.textbook and args.oracle:
        raise _UsageError("--textbook is not available with --oracle (it configures the "
                          "branch-and-bound)")


def _check_output_paths(args: argparse.Namespace) -> None:
    """Check the files to write before the solve: a bad path found after a long solve loses
    the solve."""
    if args.tree is not None:
        from .treeplot import IMAGE_ENDINGS, check_output_path, require_matplotlib

        check_output_path(args.tree, "--tree", IMAGE_ENDINGS)
        require_matplotlib("--tree")
    if args.tree_json is not None:
        from .treeplot import check_output_path

        check_output_path(args.tree_json, "--tree-json")
    if args.log is not None:
        from .treeplot import check_output_path

        check_output_path(args.log, "--log")


@contextlib.contextmanager
def _log_file(path: str | None) -> Any:
    """The --log stream: a temporary file renamed to ``path`` when the solve is done."""
    if path is None:
        yield None
        return
    from .atomic import atomic_output

    with atomic_output(path, text=True) as fh:
        yield fh


def _solve_and_print(args: argparse.Namespace, textbook: dict[str, Any], tree_wanted: bool,
                     log: Any) -> int:
    if not args.compare:
        extra = dict(textbook, record_tree=True) if tree_wanted else textbook
        model, result = solve_file(args.file, oracle=args.oracle, time_limit=args.time_limit,
                                   node_limit=args.node_limit, gap=args.gap, log=log,
                                   **extra)
        if tree_wanted:
            _write_tree(args, result)
    else:
        model = _read(args.file)
        # stdout carries only the answer (one JSON object with --json); OSQP 1.1 prints
        # "Polishing not needed ..." through Python's stdout even with verbose=False, and
        # HiGHS's C++ code writes to file descriptor 1 (milp.oracle redirects that).
        with contextlib.redirect_stdout(sys.stderr):
            from .bnb import solve
            from .oracle import settle
            from .oracle import solve as oracle_solve

            results = {
                "bnb": solve(model, time_limit=args.time_limit, node_limit=args.node_limit,
                             rel_gap=args.gap, log=log, **textbook),
                # The oracle's point is checked by the settlement, not here.
                "oracle": oracle_solve(model, time_limit=args.time_limit, rel_gap=args.gap,
                                       check=False),
            }
            settlement = settle(model, results, rel_tol=max(args.gap, 1e-6),
                                time_limit=args.time_limit)
        return _print_comparison(model, results, settlement, args.json)
    if args.json:
        print(json.dumps(result.to_json(model.column_names), allow_nan=False))
        return 0
    for key, value in _lines(result, "oracle" if args.oracle else "bnb"):
        print(f"{key:<10} {value}")
    return 0


def _write_tree(args: argparse.Namespace, result: SolveResult) -> None:
    """The picture and the JSON of the search tree (paths checked before the solve)."""
    from pathlib import Path

    from .treeplot import draw_tree, write_tree_json

    if args.tree_json is not None:
        write_tree_json(result.tree, args.tree_json, file=str(args.file))
    if args.tree is not None:
        how = "textbook branch-and-bound" if args.textbook else "branch-and-bound"
        draw_tree(result.tree, args.tree, title=f"{Path(args.file).name}: {how}")


def _lines(result: Any, solver: str) -> list[tuple[str, str]]:
    lines = [
        ("status", result.status),
        ("objective", _fmt(result.objective)),
        ("bound", _fmt(result.bound)),
        ("gap", _fmt(result.gap)),
        ("nodes", str(result.nodes)),
        ("seconds", f"{result.seconds:.3f}"),
        ("solver", result.solver or solver),
    ]
    if result.message:
        lines.append(("message", result.message))
    return lines


def _print_comparison(model: Model, results: dict, settlement: Any, as_json: bool) -> int:
    if as_json:
        out = {name: r.to_json(model.column_names) for name, r in results.items()}
        out["settlement"] = settlement.to_json()
        print(json.dumps(out, allow_nan=False))
        return 0
    for name, result in results.items():
        print(f"[{name}]")
        for key, value in _lines(result, name):
            print(f"{key:<10} {value}")
    print(f"verdict    {settlement.describe()}")
    return 0


def _run_stats(args: argparse.Namespace) -> int:
    from .stats import matrix_stats

    model = _read(args.file)
    s = matrix_stats(model)
    if args.json:
        print(json.dumps(s.to_json(), allow_nan=False))
        return 0
    print(f"model         {s.name}  ({args.file})")
    print(
        f"rows          {s.rows}  (== {s.equality_rows}, <= {s.less_rows}, >= {s.greater_rows}, "
        f"range {s.range_rows}, free {s.free_rows})"
    )
    print(
        f"columns       {s.columns}  (integer {s.integers}: binary {s.binaries}, "
        f"general {s.general_integers}; continuous {s.continuous})"
    )
    density = s.nonzeros / (s.rows * s.columns) if s.rows and s.columns else 0.0
    print(f"nonzeros      {s.nonzeros}  (density {100 * density:.3g} %)")
    print("nonzero magnitudes     count       min |v|       max |v|     max/min")
    for label, r in (
        ("A (coefficients)", s.coefficients),
        ("b (row sides)", s.rhs),
        ("column bounds", s.bounds),
        ("g (objective)", s.objective),
        ("Q (quadratic)", s.quadratic),
    ):
        ratio = r.ratio
        print(
            f"  {label:<18} {r.count:>7}  {_fmt(r.min_abs):>12}  {_fmt(r.max_abs):>12}  "
            f"{'-' if ratio is None else f'{ratio:.3g}':>10}"
        )
    if s.worst_row is not None:
        print(f"worst row     {s.worst_row}: max|a|/min|a| = {s.worst_row_ratio:.3g}")
    _print_warnings(s)
    return 0


def _print_warnings(s: Any, shown: int = 10) -> None:
    by_rule: dict[str, list] = {"dynamic_range": [], "big_m": []}
    for w in s.warnings:
        by_rule[w.rule].append(w)
    if not s.warnings:
        print(
            f"warnings      none (no row max|a|/min|a| > {s.dynamic_range_limit:.0e}, no "
            f"integer coefficient or big-M >= {s.big_m_limit:.0e})"
        )
        return
    titles = {
        "dynamic_range": f"rows with max|a|/min|a| > {s.dynamic_range_limit:.0e}",
        "big_m": f"big-M values >= {s.big_m_limit:.0e} on integer columns",
    }
    for rule, items in by_rule.items():
        if not items:
            continue
        print(f"warning: {len(items)} {titles[rule]} (threatens a 1e-6 tolerance):")
        for w in items[:shown]:
            print(f"  {w.describe()}")
        if len(items) > shown:
            print(f"  ... and {len(items) - shown} more (--json lists all)")


class _UsageError(Exception):
    """A combination of arguments that argparse cannot check by itself."""


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``python -m milp``; return the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    where = f"{PROG} {args.command}"
    try:
        with guarded_stdout(), stop_on_signals():
            return int(args.run(args))
    except OutputError as exc:  # before MilpError: a write error is not the input's fault
        print(f"{where}: error: {exc}", file=sys.stderr)
        discard_stdout()
        return 1
    except (Stopped, KeyboardInterrupt) as exc:
        how = f" by {exc.detail}" if isinstance(exc, Stopped) and exc.detail else ""
        print(f"{where}: interrupted{how}; nothing written", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (SolutionViolationError, SolverError) as exc:
        print(f"{where}: solver failure: {exc}", file=sys.stderr)
        return 1
    except _UsageError as exc:
        print(f"{where}: error: {exc}", file=sys.stderr)
        return 2
    except MilpError as exc:
        print(f"{where}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head and closed: not an error
        discard_stdout()
        return 0
    except OSError as exc:  # reading the input (writes are OutputError)
        name = exc.filename if exc.filename is not None else args.file
        print(f"{where}: error: {name}: {exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
