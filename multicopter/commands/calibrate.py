"""Fit the constants the paper does not state to its Tables 8-10.

Prints each fitted constant with the range over which every reproduced number still rounds to
the paper's (the other constants held at the fit), the 18 residuals in units of half the printed
step (|r| <= 1: reproduced), the parameter correlations, the exact trade-off between air density
and the current-equation voltage, and the check of design I-6's propeller. The fitted values in
the reference data's assumptions.toml (``multicopter errata`` says where it is installed) are
copied from this output.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from tabulate import tabulate

from ..calibrate import FitResult, fit, i6_check, invariance_check

HELP = "fit the unstated constants (C_p, m_F, voltage) to Tables 8-10"
SIGNIFICANT_DIGITS = 5
"""Digits printed (and copied into assumptions.toml) for each fitted value."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``--json``: one machine-readable object instead of tables."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _g(x: float) -> str:
    return f"{x:.{SIGNIFICANT_DIGITS}g}"


def report(result: FitResult) -> dict[str, Any]:
    """Everything ``calibrate`` shows, as plain data (the ``--json`` object)."""
    a = result.assumptions
    return {
        "targets": "Tables 8-10 at the paper's picks; design I-6 with propeller 4 (printed 3)",
        "fitted": _fitted(result),
        "derived": _derived(result),
        "fixed": {
            "air_density_kg_m3": a.air_density_kg_m3,
            "gravity_m_s2": a.gravity_m_s2,
        },
        "residuals": _residuals(result),
        "all_reproduced": result.all_reproduced,
        "max_abs_residual_half_steps": float(abs(result.residuals).max()),
        "rms_residual_half_steps": float((result.residuals**2).mean() ** 0.5),
        "correlation": {
            "entries": [p.entry for p in result.parameters],
            "matrix": result.correlation.round(6).tolist(),
        },
        "tradeoffs": _tradeoffs(result),
        "i6": _i6(result),
    }


def _fitted(result: FitResult) -> list[dict[str, Any]]:
    """Each fitted constant: its value, as printed, and the range that reproduces every number."""
    return [
        {
            "entry": p.entry,
            "symbol": p.symbol,
            "unit": p.unit,
            "value": float(v),
            "printed": _g(float(v)),
            "reproduces_range": list(r),
        }
        for p, v, r in zip(result.parameters, result.values, result.ranges, strict=True)
    ]


def _derived(result: FitResult) -> dict[str, Any]:
    """The values that follow from the fit: the C_p not fitted, the current-equation voltages."""
    derived = {
        f"propeller_cp.{p.number}": p.cp
        for p in result.catalog.propellers
        if f"propeller_cp.{p.number}" not in {q.entry for q in result.parameters}
    }
    voltages = sorted({b.voltage_v for b in result.catalog.batteries})
    return {
        **derived,
        "current_voltage_v": [result.value("current_voltage_factor") * v for v in voltages],
    }


def _residuals(result: FitResult) -> list[dict[str, Any]]:
    """Each printed number of Tables 8-10 beside the model's, in half printed steps."""
    return [
        {
            "table": t.table,
            "test_case": t.test_case,
            "actuators": t.actuators,
            "propeller": t.propeller,
            "printed_propeller": t.printed_propeller,
            "motor": t.motor,
            "battery": t.battery,
            "quantity": t.quantity,
            "printed": t.printed,
            "model": float(m),
            "residual_half_steps": float(r),
            "reproduced": bool(abs(r) <= 1.0),
        }
        for t, m, r in zip(result.targets, result.model, result.residuals, strict=True)
    ]


def _tradeoffs(result: FitResult) -> list[dict[str, Any]]:
    """The refits at other air densities (:func:`multicopter.calibrate.invariance_check`)."""
    return [
        {
            "air_density_kg_m3": i.air_density_kg_m3,
            "current_voltage_factor": i.voltage_factor,
            "current_voltage_v": i.voltage_v,
            "voltage_times_density": i.v_rho,
            "frame_mass_per_length_kg_m": i.frame_mass_per_length_kg_m,
            "cp": {str(k): v for k, v in i.cp.items()},
            "cp_sqrt_density": {str(k): v for k, v in i.cp_sqrt_rho.items()},
            "max_residual_change_half_steps": i.max_residual_change,
        }
        for i in invariance_check(result)
    ]


def _i6(result: FitResult) -> list[dict[str, Any]]:
    """Design I-6 with each candidate propeller (:func:`multicopter.calibrate.i6_check`)."""
    return [
        {
            "propeller": c.propeller,
            "motor": c.motor,
            "cp": c.cp,
            "time_constant_ms": c.time_constant_ms,
            "flight_time_min": c.flight_time_min,
            "time_constant_sup_ms": c.time_constant_sup_ms,
            "residual_time_constant_half_steps": c.residual_time_constant,
            "residual_flight_time_half_steps": c.residual_flight_time,
        }
        for c in i6_check(result)
    ]


def _table(rows: list[list[Any]], headers: list[str]) -> str:
    """A table of already formatted cells (no number parsing: the cells print as given)."""
    return tabulate(rows, headers=headers, disable_numparse=True)


def _print(rep: dict[str, Any]) -> None:
    """The report as text: the fit, the residuals, the correlations, the trade-off, I-6."""
    print(f"Fit of the unstated constants to {rep['targets']}.")
    print("Residuals in half printed steps (0.05 min, 0.5 ms): |r| <= 1 means reproduced.\n")
    _print_fitted(rep)
    _print_residuals(rep)
    _print_correlations(rep)
    _print_tradeoffs(rep)
    _print_i6(rep)


def _print_fitted(rep: dict[str, Any]) -> None:
    """The fitted constants with their ranges, the derived values and the fixed ones."""
    rows = []
    for f in rep["fitted"]:
        lo, hi = f["reproduces_range"]
        rows.append([f["entry"], f["symbol"], f["printed"], f["unit"], f"{lo:.6g} .. {hi:.6g}"])
    print(_table(rows, ["entry", "symbol", "value", "unit", "every number reproduced for"]))
    derived = rep["derived"]
    print("\nDerived (assumption, not pinned by any printed number):")
    for k, v in derived.items():
        if k.startswith("propeller_cp."):
            print(f"  {k} = {_g(v)}  (C_t/C_p interpolated linearly in diameter)")
    for v in derived["current_voltage_v"]:
        print(f"  voltage in eqs. 67-68 = {v:.4g} V (battery datasheet 11.1 V)")
    fixed = rep["fixed"]
    print(f"Fixed: air density {fixed['air_density_kg_m3']} kg/m^3, g {fixed['gravity_m_s2']}.\n")


def _print_residuals(rep: dict[str, Any]) -> None:
    """One row per printed number, then how many are reproduced."""
    rows = []
    for r in rep["residuals"]:
        pick = f"{r['propeller']}/{r['motor']}/{r['battery']}"
        if r["propeller"] != r["printed_propeller"]:
            pick += f" (printed prop {r['printed_propeller']})"
        rows.append([r["table"], r["test_case"], r["actuators"], pick, r["quantity"],
                     r["printed"], f"{r['model']:.3f}", f"{r['residual_half_steps']:+.2f}",
                     "yes" if r["reproduced"] else "NO"])
    print(_table(rows, ["table", "test", "N_a", "prop/motor/batt", "quantity", "paper", "model",
                        "residual", "reproduced"]))
    n_ok = sum(r["reproduced"] for r in rep["residuals"])
    print(
        f"\n{n_ok} of {len(rep['residuals'])} printed numbers reproduced; max |residual| "
        f"{rep['max_abs_residual_half_steps']:.2f}, rms {rep['rms_residual_half_steps']:.2f} "
        "half steps.\n"
    )


def _print_correlations(rep: dict[str, Any]) -> None:
    """The correlation matrix of the fitted constants."""
    corr = rep["correlation"]
    print("Correlations of the fitted constants (from the Jacobian):")
    rows = [[e, *(f"{x:+.2f}" for x in row)]
            for e, row in zip(corr["entries"], corr["matrix"], strict=True)]
    print(_table(rows, ["", *corr["entries"]]))


def _print_tradeoffs(rep: dict[str, Any]) -> None:
    """The refits at other air densities: what the printed numbers identify."""
    print("\nTrade-off: refit at other air densities (rho and V trade exactly; only V*rho*C_t")
    print("and C_p*sqrt(rho) are identified, m_F is unaffected):")
    rows = [
        [
            f"{t['air_density_kg_m3']:.4g}",
            f"{t['current_voltage_v']:.4g}",
            f"{t['voltage_times_density']:.6g}",
            f"{t['frame_mass_per_length_kg_m']:.5g}",
            *(f"{t['cp_sqrt_density'][k]:.6g}" for k in sorted(t["cp_sqrt_density"])),
            f"{t['max_residual_change_half_steps']:.1e}",
        ]
        for t in rep["tradeoffs"]
    ]
    keys = sorted(rep["tradeoffs"][0]["cp_sqrt_density"])
    print(_table(rows, ["rho", "V", "V*rho", "m_F", *(f"C_p{k}*sqrt(rho)" for k in keys),
                        "residual change"]))


def _print_i6(rep: dict[str, Any]) -> None:
    """Design I-6 with each propeller: why Table 8's printed propeller 3 is read as 4."""
    print("\nDesign I-6 (Table 8, N_a = 6, printed 165 ms, 60.0 min):")
    rows = [
        [
            c["propeller"],
            c["motor"],
            f"{c['cp']:.5g}",
            f"{c['time_constant_ms']:.1f}",
            f"{c['flight_time_min']:.2f}",
            f"{c['time_constant_sup_ms']:.1f}",
        ]
        for c in rep["i6"]
    ]
    print(_table(rows, ["propeller", "motor", "C_p", "tau (ms)", "flight (min)",
                        "largest tau at any C_p (ms)"]))
    print("Propeller 3 cannot reach 165 ms at any C_p, air density, frame mass or voltage;")
    print("propeller 4 gives both printed numbers ('multicopter errata C3').")


def run(args: argparse.Namespace) -> int:
    """Fit and print."""
    rep = report(fit())
    if args.json:
        print(json.dumps(rep, indent=2))
    else:
        _print(rep)
    return 0
