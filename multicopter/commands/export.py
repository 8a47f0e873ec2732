"""Write the assembled MILP (A, b, g, bounds, integrality) to a file another solver can read.

The format follows the file name: ``.mps`` or ``.mps.gz`` (free MPS, readable by any MILP
solver; the paper's column names, each row's provenance and each column's description as
comments), ``.lp`` or ``.lp.gz`` (CPLEX LP, the same model as algebra a person can read) or
``.npz`` (numpy arrays: A in CSR parts, row bounds, g, column bounds, integrality, names, and
the pure A x <= b form of eq. 10).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from milp.lpformat import write_lp
from milp.mps import write_mps
from milp.npzformat import write_npz

from ..constraints import add_limit_arguments
from ..errors import UserInputError
from ..formulation import OBJECTIVES, TEST_CASES, Formulation, build
from .optimize import add_design_arguments, load_inputs, make_spec

HELP = "write the MILP as .mps, .mps.gz, .lp or .npz for another solver"

FORMATS = {".mps.gz": "mps", ".mps": "mps", ".lp.gz": "lp", ".lp": "lp", ".npz": "npz"}
"""File name endings and the format each one selects."""


def add_model_arguments(parser: argparse.ArgumentParser) -> None:
    """--actuators N, --case / --objective / --payload, --catalog, --layout (and limits).

    Shared by ``export``, ``explain`` and ``audit``: each builds one MILP.
    """
    parser.add_argument("--actuators", type=int, required=True, metavar="N",
                        help="number of actuators N_a (Table 4 has 4, 6 and 8)")
    parser.add_argument("--case", choices=list(TEST_CASES),
                        help="a test case of the paper: "
                        + "; ".join(f"{k}: {v[2]}" for k, v in TEST_CASES.items()))
    parser.add_argument("--objective", choices=list(OBJECTIVES), default=None,
                        help="the criterion of Table 1 (instead of --case)")
    parser.add_argument("--payload", type=float, default=None, metavar="KG",
                        help="payload m_L in kg, with --objective (default 0)")
    add_design_arguments(parser, several_actuators=False)
    add_limit_arguments(parser)


def formulation_from_args(args: argparse.Namespace, *, require_problem: bool) -> Formulation:
    """Build the one MILP the arguments of :func:`add_model_arguments` describe."""
    if require_problem and not args.case and not args.objective:
        raise UserInputError("give --case I|II|III or --objective "
                             f"{{{','.join(OBJECTIVES)}}} [--payload KG]")
    catalog, assumptions, layout = load_inputs(args)
    return build(catalog, assumptions, make_spec(args, args.actuators, layout))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Flags of ``multicopter export``."""
    add_model_arguments(parser)
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="the file to write; its ending chooses the format: "
                        + ", ".join(FORMATS))


def format_of(path: str | Path) -> str:
    """``"mps"``, ``"lp"`` or ``"npz"`` for a file name (a UserInputError for anything else)."""
    name = Path(path).name.lower()
    for ending, fmt in FORMATS.items():
        if name.endswith(ending) and len(name) > len(ending):
            return fmt
    suffix = "".join(Path(path).suffixes) or "(none)"
    raise UserInputError(f"-o {path}: unknown file extension {suffix}; use one of "
                         f"{', '.join(FORMATS)}")


def run(args: argparse.Namespace) -> int:
    """Build the MILP and write it."""
    path = Path(args.output)
    fmt = format_of(path)
    form = formulation_from_args(args, require_problem=True)
    try:
        if fmt == "mps":
            write_mps(form.model, path)
        elif fmt == "lp":
            write_lp(form.model, path)
        else:
            write_npz(form.model, path)
    except OSError as exc:
        raise UserInputError(f"-o {path}: cannot write: {exc.strerror or exc}") from None
    mf = form.model.matrix()
    spec = form.spec
    print(f"wrote {path} ({fmt}): {mf.n} columns ({int(mf.integrality.sum())} integer), "
          f"{mf.m} rows, {mf.A.nnz} nonzeros; objective {form.objective_column} "
          f"({OBJECTIVES[spec.objective][2]}), N_a = {spec.n_actuators}, payload "
          f"{spec.payload_kg:g} kg, {spec.layout} layout")
    return 0
