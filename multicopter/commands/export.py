"""Write the assembled MILP (A, b, g, bounds, integrality) to a file another solver can read.

The format follows the file name: ``.mps`` or ``.mps.gz`` (free MPS, readable by any MILP
solver; the paper's column names, each row's provenance and each column's description as
comments), ``.lp`` or ``.lp.gz`` (CPLEX LP, the same model as algebra a person can read) or
``.npz`` (numpy arrays: A in CSR parts, row bounds, g, column bounds, integrality, names, and
the pure A x <= b form of eq. 10).

A file holds the rows, not the hints the in-process model hands our branch-and-bound (the
branching priorities on the component booleans and the records of the piecewise-linear
approximations). ``python -m milp solve FILE.mps`` finds that structure in the rows themselves
(one-hot groups ranked for branching, implications found by probing: milp/bnb/structure.py)
and proves the optimum of every paper model from its file alone, the 9 designs and the other
objectives, in each layout (``benchmarks/paper_from_mps.py``, recorded in
``benchmarks/README.md`` of the source repository).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from milp.lpformat import write_lp
from milp.mps import write_mps
from milp.npzformat import write_npz
from milp.runcontrol import shielded

from ..assumptions import Assumptions
from ..catalog import Catalog
from ..constraints import DesignLimits
from ..errors import UserInputError
from ..formulation import Formulation, build
from ..problem import OBJECTIVES
from ..validate import check_output_file, file_ending
from . import reporter_of
from ._args import add_model_arguments
from .optimize import (
    check_problem_arguments,
    load_inputs,
    make_spec,
    resolved_limits,
)

HELP = "write the MILP as .mps, .mps.gz, .lp or .npz for another solver"

FORMATS = {".mps.gz": "mps", ".mps": "mps", ".lp.gz": "lp", ".lp": "lp", ".npz": "npz"}
"""File name endings and the format each one selects."""


def check_model_arguments(args: argparse.Namespace, *, require_problem: bool
                          ) -> DesignLimits | None:
    """Check the arguments of :func:`~multicopter.commands._args.add_model_arguments` before
    anything is read or built; the designer's limits they give."""
    if require_problem and not args.case and not args.objective:
        raise UserInputError("give --case I|II|III or --objective "
                             f"{{{','.join(OBJECTIVES)}}} [--payload KG]")
    return check_problem_arguments(args)


def formulation_from_args(args: argparse.Namespace, *, require_problem: bool,
                          check_inputs: Callable[[Catalog, Assumptions], None] | None = None
                          ) -> Formulation:
    """Build the one MILP the arguments of :func:`add_model_arguments` describe;
    ``check_inputs(catalog, assumptions)`` checks a command's own arguments against them
    before the build."""
    limits = check_model_arguments(args, require_problem=require_problem)
    reporter = reporter_of(args)
    reporter.phase("reading the catalog")
    catalog, assumptions, layout = load_inputs(args)
    if check_inputs is not None:
        check_inputs(catalog, assumptions)
    designs = len(catalog.propellers) * len(catalog.motors) * len(catalog.batteries)
    reporter.phase(f"building the MILP (N_a {args.actuators}, {layout} layout, {designs:,} "
                   "designs)")
    limits = resolved_limits(args, catalog, assumptions, limits)
    return build(catalog, assumptions, make_spec(args, args.actuators, layout, limits))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Flags of ``multicopter export``."""
    add_model_arguments(parser)
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="the file to write; its ending chooses the format: "
                        + ", ".join(FORMATS))


def run(args: argparse.Namespace) -> int:
    """Build the MILP and write it."""
    path = check_output_file(args.output, "-o", list(FORMATS))
    fmt = FORMATS[file_ending(path, list(FORMATS))]
    form = formulation_from_args(args, require_problem=True)
    reporter_of(args).phase(f"writing {path}")
    with shielded():  # written whole (milp.atomic), or not at all
        if fmt == "mps":
            write_mps(form.model, path)
        elif fmt == "lp":
            write_lp(form.model, path)
        else:
            write_npz(form.model, path)
    mf = form.model.matrix()
    spec = form.spec
    print(f"wrote {path} ({fmt}): {mf.n} columns ({int(mf.integrality.sum())} integer), "
          f"{mf.m} rows, {mf.A.nnz} nonzeros; objective {form.objective_column} "
          f"({OBJECTIVES[spec.objective].label}), N_a = {spec.n_actuators}, payload "
          f"{spec.payload_kg:g} kg, {spec.layout} layout")
    return 0
