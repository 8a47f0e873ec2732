"""Exact evaluation at the paper's picks, enumeration optima and ties, and the errata they show."""

import dataclasses
import math

import pytest

from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.data import read_table
from multicopter.design import (
    OBJECTIVES,
    ModelOptions,
    best,
    enumerate_designs,
    evaluate,
    time_constants_s,
)
from multicopter.errors import UserInputError

CASES = {"table8": ("I", 0.0), "table9": ("II", 1.5), "table10": ("III", 0.0)}


@pytest.fixture(scope="module")
def cat():
    return paper_catalog()


@pytest.fixture(scope="module")
def asm():
    return paper_assumptions()


def _rows():
    for table, (case, payload) in CASES.items():
        for row in read_table(table):
            yield table, case, payload, row


def _half_unit(printed: str) -> float:
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return 0.5 * 10.0**-decimals


@pytest.mark.parametrize(("table", "case", "payload", "row"), list(_rows()))
def test_paper_picks_reproduce_tables_8_to_10(cat, asm, table, case, payload, row):
    # The committed constants of reference/assumptions.toml, no fitting here. Design I-6 with
    # propeller 4 (erratum: the printed propeller 3 cannot give 165 ms, see below).
    na = int(row["actuators"])
    prop = 4 if (table, na) == ("table8", 6) else int(row["propeller"])
    d = evaluate(cat, asm, prop, int(row["motor"]), int(row["battery"]), na, payload)
    assert abs(d.flight_time_min - float(row["flight_time_min"])) <= 0.05
    assert abs(d.time_constant_ms - float(row["time_constant_ms"])) <= 0.5


def test_i6_printed_propeller_3_misses_the_time_constant(cat, asm):
    d = evaluate(cat, asm, 3, 3, 3, 6, 0.0)
    assert d.time_constant_ms < 120  # printed 165
    # No C_p can lift it: with D_ω -> 0 the time constant tends to R_a J / K_t².
    m = cat.motor(3)
    sup_ms = 1000 * m.resistance_ohm * d.rotor_inertia_kg_m2 / m.kt_nm_per_a**2
    assert sup_ms == pytest.approx(111.5, abs=0.1)
    assert all(
        1000 * mo.resistance_ohm * d.rotor_inertia_kg_m2 / mo.kt_nm_per_a**2 < 164.5
        for mo in cat.motors
    )


@pytest.mark.parametrize(("table", "case", "payload", "row"), list(_rows()))
def test_printed_prices_leave_out_the_propellers(cat, asm, table, case, payload, row):
    na, prop = int(row["actuators"]), int(row["propeller"])
    d = evaluate(cat, asm, prop, int(row["motor"]), int(row["battery"]), na, payload)
    printed = row["price_usd"]
    if (table, na) == ("table10", 6):
        # 6 x 31.36 + 25.5 = 213.66, printed 213.65: a slip of one cent (erratum).
        assert d.price_paper_usd - float(printed) == pytest.approx(0.01)
    else:
        assert abs(d.price_paper_usd - float(printed)) <= _half_unit(printed) + 1e-9
    assert d.price_usd - d.price_paper_usd == pytest.approx(na * cat.propeller(prop).price_usd)
    assert abs(d.price_usd - float(printed)) > 1.0  # eq. 18 does not give the printed price


def test_i4_price_by_hand(cat, asm):
    d = evaluate(cat, asm, 4, 3, 3, 4, 0.0)
    assert d.price_paper_usd == pytest.approx(4 * 31.36 + 102.0)  # 227.44, printed 227.4
    assert d.price_usd == pytest.approx(4 * (31.36 + 7.8) + 102.0)  # 258.64 by eq. 18


def test_design_quantities_are_consistent(cat, asm):
    d = evaluate(cat, asm, 4, 2, 3, 8, 1.5)
    p, m, b = cat.propeller(4), cat.motor(2), cat.battery(3)
    assert d.actuator_mass_kg == pytest.approx(8 * (p.mass_kg + m.mass_kg))
    assert d.total_mass_kg == pytest.approx(d.actuator_mass_kg + d.frame_mass_kg + b.mass_kg)
    assert d.lift_force_n == pytest.approx((d.total_mass_kg + 1.5) * asm.gravity_m_s2)
    hover = asm.air_density_kg_m3 * p.ct * d.n2_rps2 * p.diameter_m**4
    assert 8 * hover == pytest.approx(d.lift_force_n)
    assert d.n3_rps3 == pytest.approx(d.n2_rps2**1.5)
    assert d.current_a == pytest.approx(8 * d.power_per_propeller_w / d.current_voltage_v)
    assert d.flight_time_min == pytest.approx(60 * b.capacity_ah / d.current_a)
    assert d.roll_inertia_kg_m2 == pytest.approx(
        d.actuator_roll_inertia_kg_m2 + d.frame_roll_inertia_kg_m2
    )
    assert d.roll_inertia_kg_m2 == pytest.approx(d.pitch_inertia_kg_m2)
    assert len(d.roll_distances_m) == 4  # N_a / 2 arms
    assert d.rotor_inertia_kg_m2 == pytest.approx(m.inertia_kg_m2 + p.inertia_kg_m2)


def test_time_constant_thrust_leaves_out_the_frame(cat, asm):
    # Eq. 32 as printed: F_req = (N_a (m_p + m_m) + m_b + m_L) g / N_a, no frame.
    d = evaluate(cat, asm, 1, 1, 1, 8, 0.0)
    gap = (d.thrust_per_actuator_n - d.time_constant_thrust_n) * 8
    assert gap == pytest.approx(d.frame_mass_kg * asm.gravity_m_s2)
    full = evaluate(cat, asm, 1, 1, 1, 8, 0.0, options=ModelOptions(frame_in_time_constant=True))
    assert full.time_constant_s < d.time_constant_s


@pytest.mark.parametrize("payload", [0.0, 1.5])
@pytest.mark.parametrize("na", [4, 6, 8])
def test_flight_time_optimum_motors_tie(cat, asm, na, payload):
    designs = enumerate_designs(cat, asm, na, payload)
    opt, ties = best(designs, "flight-time")
    optimal = {opt.components, *(t.components for t in ties)}
    assert optimal == {(4, 1, 3), (4, 2, 3), (4, 3, 3)}
    # The tie is exact (same mass, same price, flight time independent of the motor), but the
    # reported time constant depends on the arbitrary tie-break.
    taus = sorted(d.time_constant_ms for d in [opt, *ties])
    assert taus[-1] - taus[0] > 20
    assert len({d.flight_time_min for d in [opt, *ties]}) == 1


@pytest.mark.parametrize("na", [4, 6, 8])
def test_test_case_iii_battery_1_is_not_the_min_time_constant(cat, asm, na):
    designs = enumerate_designs(cat, asm, na, 0.0)
    opt, ties = best(designs, "time-constant")
    assert opt.components == (1, 1, 3) and not ties  # the paper prints (1, 1, 1)
    tau = {d.battery: d.time_constant_ms for d in designs if d.components[:2] == (1, 1)}
    assert tau[3] < tau[2] < tau[1]  # heavier battery: more thrust, more damping, smaller τ
    # Visible at the printed rounding only at N_a = 4 (38 against the printed 39 ms).
    assert (round(tau[3]) < round(tau[1])) == (na == 4)


def test_propeller_3_cannot_win_at_six_without_winning_at_eight(cat, asm):
    # Flight time is ∝ 1/C_p of the chosen propeller, so propeller 3 beats propeller 4 at N_a
    # exactly when C_p,3 < C_p,3 · t₃(N_a) / t₄(N_a). That threshold grows with N_a.
    def threshold(na):
        t3 = evaluate(cat, asm, 3, 1, 3, na, 0.0).flight_time_min
        t4 = evaluate(cat, asm, 4, 1, 3, na, 0.0).flight_time_min
        return cat.propeller(3).cp * t3 / t4

    thresholds = [threshold(na) for na in (4, 6, 8)]
    assert thresholds[0] < thresholds[1] < thresholds[2]
    # The threshold at N_a = 6 is below the assumed C_p,3, so the enumeration picks propeller 4.
    assert thresholds[1] < cat.propeller(3).cp


@pytest.mark.parametrize("payload", [0.0, 1.5])
@pytest.mark.parametrize("na", [4, 6, 8])
def test_no_limit_or_constraint_binds(cat, asm, na, payload):
    for d in enumerate_designs(cat, asm, na, payload):
        assert d.feasible  # T_F and τ_max do not bind
        assert d.within_motor_current and d.within_motor_power and d.within_battery_current


def test_every_objective_has_an_optimum_and_ties_are_other_designs(cat, asm):
    designs = enumerate_designs(cat, asm, 4, 0.0)
    assert len(designs) == 4 * 3 * 4
    for name in OBJECTIVES:
        opt, ties = best(designs, name)
        value = OBJECTIVES[name].value(opt)
        assert all(OBJECTIVES[name].value(d) >= value * (1 - 1e-9) for d in designs)
        assert opt not in ties
    opt, ties = best(designs, "roll-inertia")  # battery and motor do not change the inertia
    assert opt.propeller == 1 and len(ties) == 11


def test_best_errors(cat, asm):
    designs = enumerate_designs(cat, asm, 4, 0.0)
    with pytest.raises(UserInputError, match="unknown objective 'speed'"):
        best(designs, "speed")
    strict = asm.replace(required_flight_time_min=1000.0)
    with pytest.raises(UserInputError, match="no feasible design"):
        best(enumerate_designs(cat, strict, 4, 0.0), "price")


@pytest.mark.parametrize(
    ("na", "payload", "message"),
    [
        (5, 0.0, "even number"),
        (2, 0.0, "even number"),
        (4, -1.0, "payload_kg"),
        (4, math.nan, "payload_kg"),
    ],
)
def test_evaluate_rejects_bad_input(cat, asm, na, payload, message):
    with pytest.raises(UserInputError, match=message):
        evaluate(cat, asm, 1, 1, 1, na, payload)


def test_model_options_validate():
    with pytest.raises(ValueError, match="damping"):
        ModelOptions(damping="quadratic")
    with pytest.raises(ValueError, match="arm_law"):
        ModelOptions(arm_law="square")


def test_literal_table7_reading_is_absurd(cat, asm):
    # Taken literally, C_t = 4.7 and C_p = 0.1027: design I-4 would fly for days.
    literal = dataclasses.replace(
        cat,
        propellers=tuple(dataclasses.replace(p, ct=4.7, cp=p.ct) for p in cat.propellers),
    )
    d = evaluate(literal, asm, 4, 3, 3, 4, 0.0)
    assert d.flight_time_min > 5000


@pytest.mark.parametrize("options", [
    ModelOptions(),
    ModelOptions(frame_in_time_constant=True, damping="tangent", arm_law="proportional"),
])
@pytest.mark.parametrize("na, payload", [(4, 0.0), (8, 0.7)])
def test_time_constant_table_is_evaluate_of_every_triple(cat, asm, options, na, payload):
    # The formulation's rule-4 constants come from the table; the reports from evaluate.
    table = time_constants_s(cat, asm, na, payload, options=options)
    assert table.shape == (len(cat.propellers), len(cat.motors), len(cat.batteries))
    for p in cat.propellers:
        for m in cat.motors:
            for b in cat.batteries:
                tau = evaluate(cat, asm, p.number, m.number, b.number, na, payload,
                               options=options).time_constant_s
                assert table[p.number - 1, m.number - 1, b.number - 1] == tau  # bit for bit
    with pytest.raises(UserInputError, match="n_actuators"):
        time_constants_s(cat, asm, 5, 0.0)
