"""Seeded random catalogs unlike the paper's: wide ranges, heavy packs, exact ties.

Propellers of 5–18 in with C_t 0.08–0.16 (C_p 0.35–0.75 of C_t), motors of 300–2500 KV and
0.02–0.5 Ω, 2S–6S packs of 1–10 Ah. Some components are copied under a new number (the same
mass, price and coefficients), so that exact ties occur. Not a model of the market: inputs the
project was not tuned on (``multicopter.synthetic`` draws 8–18 in, 200–1000 KV, 3S/4S only).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from multicopter import physics
from multicopter.catalog import INCH_M, Battery, Catalog, Motor, Propeller


def _log_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def _propeller(rng: np.random.Generator, number: int, diameter_in: float) -> Propeller:
    ct = float(rng.uniform(0.08, 0.16))
    return Propeller(
        number=number, name=f"wide-prop-{number}", mass_kg=0.11e-3 * diameter_in**2
        * float(rng.uniform(0.7, 1.4)), diameter_m=diameter_in * INCH_M, pitch_m=None, ct=ct,
        cp=ct * float(rng.uniform(0.35, 0.75)), price_usd=round(float(rng.uniform(1, 30)), 2))


def _motor(rng: np.random.Generator, number: int) -> Motor:
    kv = _log_uniform(rng, 300, 2500)
    mass = 0.111 * (600.0 / kv) ** 0.7 * float(rng.uniform(0.6, 1.6))
    return Motor(
        number=number, name=f"wide-motor-{number}", kv_rpm_per_v=kv,
        kt_nm_per_a=float(physics.kt_from_kv(kv)),
        resistance_ohm=_log_uniform(rng, 0.02, 0.5), mass_kg=mass,
        max_current_a=float(rng.uniform(10, 60)), max_power_w=float(rng.uniform(150, 1500)),
        inertia_kg_m2=2.06e-5 * (mass / 0.111) ** (5 / 3),
        price_usd=round(float(rng.uniform(10, 80)), 2))


def _battery(rng: np.random.Generator, number: int) -> Battery:
    cells = int(rng.integers(2, 7))
    capacity = _log_uniform(rng, 1.0, 10.0)
    energy_wh = 3.7 * cells * capacity
    return Battery(
        number=number, name=f"wide-{cells}S-{number}", mass_kg=0.01 + energy_wh / 150.0,
        capacity_ah=capacity, voltage_v=3.7 * cells, max_current_a=25.0 * capacity,
        price_usd=round(3.0 + 0.5 * energy_wh * float(rng.uniform(0.7, 1.3)), 2))


def _renumbered(items: list, copy_from: int, number: int):
    return dataclasses.replace(items[copy_from], number=number,
                               name=f"{items[copy_from].name}-copy")


def wide_catalog(seed: int, n_propellers: int, n_motors: int, n_batteries: int,
                 *, ties: bool = True) -> Catalog:
    """A random catalog of the given size; with ``ties`` the last motor and the last battery
    copy an earlier one (so that some designs tie exactly)."""
    rng = np.random.default_rng(seed)
    # The smallest and the largest propeller are always 5 and 18 in: one catalog, both ends.
    diameters = [5.0, 18.0] + [float(rng.uniform(5, 18)) for _ in range(n_propellers - 2)]
    props = [_propeller(rng, i + 1, d) for i, d in enumerate(diameters[:n_propellers])]
    motors = [_motor(rng, i + 1) for i in range(n_motors)]
    batteries = [_battery(rng, i + 1) for i in range(n_batteries)]
    if ties and n_motors >= 2:
        motors[-1] = _renumbered(motors, 0, n_motors)
    if ties and n_batteries >= 3:
        batteries[-1] = _renumbered(batteries, 1, n_batteries)
    return Catalog(tuple(props), tuple(motors), tuple(batteries), f"wide catalog seed {seed}")
