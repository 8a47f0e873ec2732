"""Write a template catalog, check a catalog folder, write a synthetic one, build the market one.

A catalog is a folder with ``propellers.csv``, ``motors.csv`` and ``batteries.csv`` (units in
the column names; see the README.txt that ``--template`` writes), or the name of a catalog
installed with the package (``market``: public datasheets; ``example``: 25 invented
components). ``--check`` validates every file, row and field and prints the counts and value
ranges; the first error names the file, the row and the field and exits with status 2.
``--build-market`` rebuilds ``reference/catalogs/market`` from the raw market data
(``../shared/market-data`` or ``$MARKET_DATA_DIR``, or ``--data DIR``) and prints what it kept
and left out. A user catalog is optimized with ``--catalog DIR`` (exhaustive evaluation, the
default) or ``--catalog DIR --layout consistent`` (a MILP; the paper layout of Table 4 fits
only the paper's 4 × 3 × 4 catalog).
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path

from .. import physics
from ..catalog import INCH_M, PROPELLER_COLUMNS, Battery, Catalog, Motor, Propeller, load_catalog
from ..data import reference_dir
from ..errors import UserInputError
from ..market import build_market_catalog, write_market_catalog
from ..synthetic import CATALOG_FILES, synthetic_catalog, write_catalog
from ..validate import MAX_CATALOG_FILE_BYTES, MAX_CATALOG_ROWS, check_output_folder
from . import reporter_of

HELP = ("write a template catalog (--template), check one (--check), write a synthetic one "
        "(--synthetic) or rebuild the market catalog (--build-market)")

SYNTHETIC_SIZE = (10, 8, 6)
"""--synthetic's numbers of propellers, motors and batteries unless --size says otherwise."""

TEMPLATE_README = """\
Component catalog for `multicopter optimize|sweep|pareto --catalog DIR`
=======================================================================

Three CSV files, one component per row. The first row is the header; units are part of the
column names. Components are numbered 1, 2, 3, ... in file order (the `number` column);
results name them by these numbers. Empty cells are allowed only in optional columns.
Each file is UTF-8 text (with or without a byte-order mark), its cells separated by commas,
at most {max_bytes} bytes and {max_rows} rows. Every value must lie in its column's
plausible range, which `--check` names when one does not
(mass_g, for instance: {mass_range}).
Check a folder with `multicopter catalog --check DIR`.

propellers.csv
  number          1, 2, 3, ... in file order                                    required
  name            free text, e.g. 10x4.7                                        optional
  mass_g          propeller mass [g]                                            required
  diameter_m      diameter D [m]                                                required
  diameter_in     diameter [in]; if given it must agree with diameter_m         optional
  pitch_in        pitch [in] (reported only; no formula uses it)                optional
  ct              thrust coefficient C_t of F = C_t rho n^2 D^4, n in rev/s     required
  cp              power coefficient C_p of W = C_p rho n^3 D^5, n in rev/s      required
                  (the model takes this power as the battery's electric power,
                  eq. 67: a C_p measured on a thrust stand from electric power
                  fits best)
  price_usd       price of one propeller [USD]                                  required

motors.csv
  number          1, 2, 3, ... in file order                                    required
  name            free text                                                     optional
  kv_rpm_per_v    KV rating [rpm/V]; K_t = K_e = 60 / (2 pi KV)                 required
  resistance_ohm  winding resistance R_a [ohm]                                  required
  mass_g          motor mass [g]                                                required
  max_current_a   i_max [A]; used by --motor-current-limit; empty = no limit    optional
  max_power_w     P_max [W]; used by --motor-power-limit; empty = no limit      optional
  inertia_kg_m2   rotor inertia J_m [kg m^2] ...                                one of
  rotor_diameter_m, rotor_length_m, rotor_wall_m, rotor_density_kg_m3
                  ... or the rotor bell as a tube (outer diameter, length,      these two
                  wall thickness [m], density [kg/m^3]), not both
  price_usd       price of one motor [USD]                                      required

batteries.csv
  number          1, 2, 3, ... in file order                                    required
  name            free text                                                     optional
  mass_g          pack mass [g]                                                 required
  capacity_mah    capacity [mAh]                                                required
  voltage_v       nominal voltage B_V [V] (3.7 V per LiPo cell)                 required
  max_current_a   B_max [A] (C rating x capacity); used by
                  --battery-current-limit; empty = no limit                     optional
  price_usd       price of one pack [USD]                                       required

The example rows are the paper's Table 5-7 components (C_p as calibrated by
`multicopter calibrate`) and two plausible others; replace them with your datasheets.
"""


def template_catalog() -> Catalog:
    """The example rows of ``--template``: two of each kind (they load and optimize)."""
    props = (
        Propeller(1, "10x4.7", 0.012, 10 * INCH_M, 4.7 * INCH_M, 0.1222, 0.0806, 4.7),
        Propeller(2, "14x4.7", 0.025, 14 * INCH_M, 4.7 * INCH_M, 0.1027, 0.0638, 7.8),
    )
    motors = (
        Motor(1, "4108-380KV", 380.0, float(physics.kt_from_kv(380.0)), 0.222, 0.111, 17.0,
              360.0, 2.056e-05, 31.36),
        Motor(2, "2814-700KV", 700.0, float(physics.kt_from_kv(700.0)), 0.079, 0.098, 28.0,
              340.0, 1.67e-05, 28.8),
    )
    batteries = (
        Battery(1, "4000 mAh 3S 25C", 0.309, 4.0, 11.1, 100.0, 25.5),
        Battery(2, "5000 mAh 4S 30C", 0.510, 5.0, 14.8, 150.0, 45.0),
    )
    return Catalog(props, motors, batteries, "template")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``--template DIR`` | ``--check DIR`` | ``--synthetic DIR --size P M B --seed S`` |
    ``--build-market [--data DIR] [--out DIR]``."""
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--template", metavar="DIR",
                      help="write the three CSV files with example rows and a README.txt")
    what.add_argument("--check", metavar="DIR",
                      help="validate a catalog folder (or an installed one by name: 'market', "
                      "'example'), print a summary and where it is")
    what.add_argument("--synthetic", metavar="DIR",
                      help="write a seeded synthetic catalog (multicopter.synthetic)")
    what.add_argument("--build-market", action="store_true",
                      help="rebuild the market catalog from the raw market data "
                      "(multicopter.market)")
    parser.add_argument("--data", metavar="DIR", default=None,
                        help="--build-market: the raw market data folder (default: "
                        "$MARKET_DATA_DIR or ../shared/market-data from the project root)")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="--build-market: where to write (default: "
                        "reference/catalogs/market)")
    parser.add_argument("--size", type=int, nargs=3, metavar=("P", "M", "B"), default=None,
                        help="--synthetic: numbers of propellers, motors, batteries, each from "
                        f"1 to {MAX_CATALOG_ROWS} (default {' '.join(map(str, SYNTHETIC_SIZE))})")
    parser.add_argument("--seed", type=int, default=None,
                        help="--synthetic: the seed, an integer >= 0 (default 0)")
    parser.add_argument("--force", action="store_true",
                        help="--template/--synthetic: overwrite existing catalog files")


def _range(values: Sequence[float]) -> str:
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return "not given"
    lo, hi = min(finite), max(finite)
    text = f"{lo:.4g}" if lo == hi else f"{lo:.4g} – {hi:.4g}"
    missing = len(values) - len(finite)
    return text + (f" ({missing} of {len(values)} not given: no limit)" if missing else "")


def summary(catalog: Catalog) -> list[str]:
    """The lines ``--check`` prints: counts and the range of every quantity."""
    P, M, B = catalog.propellers, catalog.motors, catalog.batteries
    lines = [f"{catalog.source}: {len(P)} propellers, {len(M)} motors, {len(B)} batteries "
             f"({len(P) * len(M) * len(B)} designs per N_a)"]
    rows = [
        ("propeller diameter [in]", [p.diameter_m / INCH_M for p in P]),
        ("propeller mass [g]", [p.mass_kg * 1000 for p in P]),
        ("propeller C_t", [p.ct for p in P]),
        ("propeller C_p", [p.cp for p in P]),
        ("propeller price [USD]", [p.price_usd for p in P]),
        ("motor KV [rpm/V]", [m.kv_rpm_per_v for m in M]),
        ("motor R_a [ohm]", [m.resistance_ohm for m in M]),
        ("motor mass [g]", [m.mass_kg * 1000 for m in M]),
        ("motor i_max [A]", [m.max_current_a for m in M]),
        ("motor P_max [W]", [m.max_power_w for m in M]),
        ("motor inertia [kg m^2]", [m.inertia_kg_m2 for m in M]),
        ("motor price [USD]", [m.price_usd for m in M]),
        ("battery capacity [mAh]", [b.capacity_ah * 1000 for b in B]),
        ("battery voltage [V]", [b.voltage_v for b in B]),
        ("battery mass [g]", [b.mass_kg * 1000 for b in B]),
        ("battery max current [A]", [b.max_current_a for b in B]),
        ("battery price [USD]", [b.price_usd for b in B]),
    ]
    width = max(len(name) for name, _ in rows)
    lines += [f"  {name:<{width}}  {_range(values)}" for name, values in rows]
    lines.append("  " + layout_advice(len(P) * len(M) * len(B),
                                      (len(P), len(M), len(B)) == (4, 3, 4)))
    return lines


WITHIN_A_MINUTE = {"consistent": 1_000, "compact": 3_000}
"""The most designs per N_a for which each MILP layout proved the optimum within a minute in
``benchmarks/README.md`` (solve time against catalog size; the market catalog): the consistent
layout at 12x10x8 (960 designs, 43 s) but not at 20x15x10, the compact one at 20x15x10 (3,000
designs, 11 s) but not at 30x30x15. The designs layout answers the whole market catalog in
11-26 s per N_a; the exhaustive solver (the default) in a tenth of a second, and 7.5 million
designs in seconds (benchmarks/exhaustive.py)."""


def layout_advice(designs: int, paper_sized: bool) -> str:
    """The line ``--check`` prints on how to solve a catalog of ``designs`` per N_a: the default
    (exhaustive evaluation), and the MILP layouts that answer within a minute for it
    (:data:`WITHIN_A_MINUTE`)."""
    fast = [f"--layout {name}" for name in ("consistent", "compact")
            if designs <= WITHIN_A_MINUTE[name]]
    fast.append("--layout designs")
    paper = "the paper layout (Table 4), " if paper_sized else ""
    return ("optimize, sweep and pareto answer this catalog exactly by exhaustive evaluation "
            "(the default; --solver enumerate); within a minute per N_a (as measured in the "
            "source repository's benchmarks/README.md) "
            f"the MILP layouts {paper}" + ", ".join(fast) + " answer it too")


def _refuse_existing(folder: Path, names: Sequence[str], force: bool) -> None:
    """Before anything is written: an existing catalog file is kept unless --force."""
    if force:
        return
    for name in names:
        if (folder / name).exists():
            raise UserInputError(f"{folder / name}: already exists (choose an empty folder or "
                                 "--force)")


def run(args: argparse.Namespace) -> int:
    """Write or check a catalog; 2 for a malformed one (one line naming file, row, field)."""
    _check_flags(args)
    if args.build_market:
        return _build_market(args)
    if args.check is not None:
        catalog = load_catalog(args.check)
        print("\n".join(summary(catalog)))
        print("ok")
        return 0
    if args.template is not None:
        return _write_template(args)
    return _write_synthetic(args)


def _check_flags(args: argparse.Namespace) -> None:
    """Each option that belongs to one action given only with that action."""
    if (args.data is not None or args.out is not None) and not args.build_market:
        raise UserInputError("--data and --out go with --build-market")
    if (args.size is not None or args.seed is not None) and args.synthetic is None:
        raise UserInputError("--size and --seed go with --synthetic")
    if args.force and args.template is None and args.synthetic is None:
        raise UserInputError("--force goes with --template or --synthetic")


def _build_market(args: argparse.Namespace) -> int:
    """``--build-market``: the market catalog rebuilt from the raw data, and what it kept."""
    if args.out is not None:
        check_output_folder(args.out, "--out")
    reporter_of(args).phase("building the market catalog from the raw data")
    build = build_market_catalog(args.data)
    print("\n".join(build.report()))
    out = args.out if args.out is not None else reference_dir() / "catalogs" / "market"
    for path in write_market_catalog(build, out):
        print(f"wrote {path}")
    return 0


def _write_template(args: argparse.Namespace) -> int:
    """``--template DIR``: the three CSV files with example rows, and the README."""
    folder = check_output_folder(args.template, "--template")
    readme = folder / "README.txt"
    _refuse_existing(folder, [*CATALOG_FILES, readme.name], args.force)
    text = TEMPLATE_README.format(
        max_bytes=MAX_CATALOG_FILE_BYTES, max_rows=MAX_CATALOG_ROWS,
        mass_range=PROPELLER_COLUMNS["mass_g"].range.describe())
    for path in write_catalog(template_catalog(), folder, overwrite=args.force,
                              extra={readme.name: text}):
        print(f"wrote {path}")
    return 0


def _write_synthetic(args: argparse.Namespace) -> int:
    """``--synthetic DIR``: a seeded synthetic catalog of ``--size`` components."""
    size = SYNTHETIC_SIZE if args.size is None else tuple(args.size)
    seed = 0 if args.seed is None else args.seed
    if any(not 1 <= n <= MAX_CATALOG_ROWS for n in size):
        raise UserInputError(f"--size {' '.join(map(str, size))}: each count must be from 1 to "
                             f"{MAX_CATALOG_ROWS} (the most rows a catalog file may have)")
    if seed < 0:
        raise UserInputError(f"--seed {seed}: must be >= 0")
    folder = check_output_folder(args.synthetic, "--synthetic")
    _refuse_existing(folder, CATALOG_FILES, args.force)
    catalog = synthetic_catalog(*size, seed=seed)
    for path in write_catalog(catalog, args.synthetic, overwrite=args.force):
        print(f"wrote {path}")
    return 0
