"""Exact evaluation of one design, and enumeration of all designs (no piecewise-linear step).

A design is one (propeller, motor, battery) triple and a number of actuators N_a, carrying a
payload m_L. :func:`evaluate` computes, with the nonlinear formulas of :mod:`multicopter.physics`,
every quantity the paper's MILP approximates (the x-variables of Table 3); :func:`enumerate_designs`
does so for every triple of a catalog, and :func:`best` picks the optimum of one of Table 1's
objectives together with every design that ties with it. This is the reference the MILP is
checked against.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import drivetrain, physics
from .assumptions import Assumptions
from .catalog import Battery, Catalog, Motor, Propeller
from .design_point import DesignPoint
from .errors import UserInputError
from .problem import OBJECTIVES, Objective, objective  # noqa: F401 (the objectives, re-exported)
from .validate import PAYLOAD_KG, check_actuators

TIE_RELATIVE_TOLERANCE = 1e-9
"""Designs whose objective values agree to this relative tolerance tie (see :func:`best`)."""


@dataclass(frozen=True)
class ModelOptions:
    """Alternative readings of the paper, used only to show that they do not fit its tables.

    The defaults are the readings the project uses (and ``reference/assumptions.toml`` states).

    Attributes
    ----------
    frame_in_time_constant : bool
        False: eq. 32's thrust leaves the frame out, as printed. True: the full hover thrust.
    damping : str
        ``"secant"`` (eq. 34, D_ω = T/ω) or ``"tangent"`` (dT/dω = 2T/ω).
    arm_law : str
        ``"tips-touching"`` (L_f = D / (2 sin(π/N_a))) or ``"proportional"`` (L_f = D,
        whatever N_a; m_F absorbs any constant factor).
    """

    frame_in_time_constant: bool = False
    damping: str = "secant"
    arm_law: str = "tips-touching"

    def __post_init__(self) -> None:
        if self.damping not in ("secant", "tangent"):
            raise ValueError(f"damping must be 'secant' or 'tangent', got {self.damping!r}")
        if self.arm_law not in ("tips-touching", "proportional"):
            raise ValueError(
                f"arm_law must be 'tips-touching' or 'proportional', got {self.arm_law!r}"
            )


PAPER_READING = ModelOptions()
"""The readings the project uses."""


def _check_inputs(n_actuators: int, payload_kg: float) -> None:
    """The rules of :class:`multicopter.problem.Spec`, naming the library's arguments."""
    check_actuators(n_actuators, flag="n_actuators")
    PAYLOAD_KG.check(payload_kg, "payload_kg")


def _hover(p: Any, m: Any, b: Any, na: int, payload_kg: float, a: Assumptions,
           options: ModelOptions) -> tuple[Any, ...]:
    """Eqs. 16–19 and 23–26: actuator mass, arm length, frame mass, total mass [kg], lift
    and thrust per actuator [N].

    ``p``, ``m``, ``b`` are component records, or records of arrays that broadcast against
    each other (:func:`time_constants_s`): the one place these equations are written.
    """
    actuator_mass = na * (p.mass_kg + m.mass_kg)  # eq. 16
    if options.arm_law == "tips-touching":
        arm = physics.frame_arm_length_m(p.diameter_m, na)  # eqs. 23-25
    else:
        arm = p.diameter_m
    frame_mass = physics.frame_mass_kg(a.frame_mass_per_length_kg_m, na, arm)  # eq. 26
    total_mass = actuator_mass + frame_mass + b.mass_kg  # eq. 17
    lift = (total_mass + payload_kg) * a.gravity_m_s2  # eq. 19
    return actuator_mass, arm, frame_mass, total_mass, lift, lift / na


def _time_constant(p: Any, m: Any, b: Any, na: int, payload_kg: float, a: Assumptions,
                   options: ModelOptions, thrust: Any) -> tuple[Any, ...]:
    """Eqs. 27–35: the thrust, speed, damping [N·m·s/rad], rotor inertia [kg·m²] and time
    constant [s] of the actuator model, for records as :func:`_hover` takes them."""
    rho = a.air_density_kg_m3
    # Eqs. 32-35: the thrust of eq. 32 leaves the frame out, as the paper writes it.
    if options.frame_in_time_constant:
        thrust_tau = thrust
    else:
        thrust_tau = (na * (p.mass_kg + m.mass_kg) + b.mass_kg + payload_kg) * a.gravity_m_s2 / na
    n_tau = physics.speed_for_thrust_rps(thrust_tau, p.ct, rho, p.diameter_m)
    damping = physics.damping_secant if options.damping == "secant" else physics.damping_tangent
    d_omega = damping(p.cp, rho, n_tau, p.diameter_m)
    inertia = m.inertia_kg_m2 + p.inertia_kg_m2  # eqs. 27-31
    tau = physics.time_constant_s(m.resistance_ohm, m.kt_nm_per_a, inertia, d_omega)
    return thrust_tau, n_tau, d_omega, inertia, tau


def _hover_motor(p: Any, m: Any, b: Any, na: int, payload_kg: float, a: Assumptions,
                 options: ModelOptions, thrust: Any = None) -> tuple[Any, Any, Any, Any, Any]:
    """Eqs. 19–22 and 3–6 at hover: n² [rev²/s²], the armature current T/K_t [A], the
    holding voltage [V], the throttle (that voltage over the pack's of eq. 67) and the
    drivetrain's hover state (None under the paper's model), for records as :func:`_hover`
    takes them: the one place the hover operating point is written (``thrust``: the thrust per
    actuator of :func:`_hover`, if the caller has it).

    Under the drivetrain model (``a.physics``) the current is T/K_t + I₀, the voltage
    K_e ω + R_a i, and the throttle that voltage over η times the pack's terminal voltage
    (:func:`multicopter.drivetrain.hover_drive`, whose result :func:`_battery` takes too).
    """
    rho = a.air_density_kg_m3
    if thrust is None:
        thrust = _hover(p, m, b, na, payload_kg, a, options)[-1]
    n2 = physics.n_squared_for_thrust(thrust, p.ct, rho, p.diameter_m)  # eqs. 20-22
    if not a.physics.is_paper:
        drive = drivetrain.hover_drive(p, m, b, na, n2, rho, a.physics)
        return n2, drive.motor_current_a, drive.motor_voltage_v, drive.throttle, drive
    n = np.sqrt(n2)
    torque = physics.torque_nm(p.cp, rho, n, p.diameter_m)  # eq. 3
    current = torque / m.kt_nm_per_a  # eq. 6
    voltage = physics.holding_voltage_v(m.kt_nm_per_a, m.resistance_ohm, physics.TWO_PI * n,
                                        torque)
    throttle = voltage / (a.current_voltage_factor * b.voltage_v)
    return n2, current, voltage, throttle, None


def _price(p: Any, m: Any, b: Any, na: int) -> Any:
    """Eq. 18: N_a (propeller + motor) + battery [USD], for records as :func:`_hover` takes."""
    return na * (p.price_usd + m.price_usd) + b.price_usd


def _battery(p: Any, m: Any, b: Any, n2: Any, na: int, a: Assumptions,
             drive: drivetrain.HoverDrive | None = None) -> tuple[Any, ...]:
    """Eqs. 61–74 at hover: power per propeller [W], the current equation's voltage [V], the
    battery current [A], 1/flight time [1/h] and the capacity eq. 70 asks [Ah].

    Under the drivetrain model (``a.physics``): the propeller's shaft power, the pack's
    terminal voltage, the current through the motors' and the ESCs' losses
    (:func:`multicopter.drivetrain.hover_drive`), and only the usable share f of the capacity
    flown (1/flight time = I / (f C), eq. 70 as f C ≥ T_F I); ``drive``: that hover state
    when :func:`_hover_motor` has computed it.
    """
    if a.physics.is_paper:
        power = physics.power_w(p.cp, a.air_density_kg_m3, np.sqrt(n2), p.diameter_m)  # 61-63
        voltage = a.current_voltage_factor * b.voltage_v
        current = physics.battery_current_a(na, power, voltage)  # eqs. 67-69
        usable = 1.0
    else:
        if drive is None:
            drive = drivetrain.hover_drive(p, m, b, na, n2, a.air_density_kg_m3, a.physics)
        power, voltage, current = (drive.shaft_power_w, drive.terminal_voltage_v,
                                   drive.pack_current_a)
        usable = a.physics.usable_capacity
    inverse_flight_time = current / (usable * b.capacity_ah)  # eqs. 72-74 [1/h]
    required_ah = a.required_flight_time_min / 60.0 * current / usable  # eq. 70
    return power, voltage, current, inverse_flight_time, required_ah


def _constraints(b: Any, required_ah: Any, tau_s: Any, a: Assumptions) -> tuple[Any, Any]:
    """The paper's two constraints: eqs. 70–71 (the capacity covers T_F) and eq. 41 (τ ≤
    τ_max)."""
    return b.capacity_ah >= required_ah, tau_s <= a.max_time_constant_s


def _axis_inertias(actuator_mass_kg: Any, arm_m: Any, roll_d: np.ndarray,
                   pitch_d: np.ndarray, m_f: float) -> tuple[Any, Any, Any, Any]:
    """Eqs. 46–57: the actuators' and the frame's roll and pitch inertias [kg·m²] (one design,
    or one per row of ``roll_d`` and ``pitch_d``)."""
    return (physics.actuator_axis_inertia_kg_m2(actuator_mass_kg, roll_d),  # eqs. 46-48
            physics.actuator_axis_inertia_kg_m2(actuator_mass_kg, pitch_d),  # eqs. 49-51
            physics.frame_axis_inertia_kg_m2(m_f, arm_m, roll_d),  # eqs. 52-54
            physics.frame_axis_inertia_kg_m2(m_f, arm_m, pitch_d))  # eqs. 55-57


class _Stacked:
    """One attribute array per field of a list of components, shaped to broadcast."""

    def __init__(self, components: Sequence[Any], axis: int):
        self._components, self._shape = components, [1, 1, 1]
        self._shape[axis] = len(components)

    def __getattr__(self, name: str) -> np.ndarray:
        values = np.array([getattr(c, name) for c in self._components], dtype=float)
        return values.reshape(self._shape)


def time_constants_s(
    catalog: Catalog,
    assumptions: Assumptions,
    n_actuators: int,
    payload_kg: float,
    *,
    options: ModelOptions = PAPER_READING,
) -> np.ndarray:
    """The time constant of eqs. 32–35 of every design, as one array [s].

    Entry ``[i, j, k]`` is :func:`evaluate`'s ``time_constant_s`` for propeller i + 1,
    motor j + 1 and battery k + 1 (the same equations, on arrays: the formulation needs
    all P·M·B of them).
    """
    table = hover_table(catalog, assumptions, n_actuators, payload_kg, options=options,
                        time_constants=True)
    assert table.time_constant_s is not None
    return table.time_constant_s


@dataclass(frozen=True)
class HoverTable:
    """The hover operating point of every design of a catalog, arrays indexed [p, m, b].

    Attributes
    ----------
    n2_rps2 : numpy.ndarray
        x₅, hover speed squared (eqs. 20–22) [rev²/s²].
    motor_current_a : numpy.ndarray
        Armature current per motor at hover (eqs. 3, 6) [A].
    voltage_v : numpy.ndarray
        The motor voltage that holds hover (eqs. 4–6) [V].
    throttle : numpy.ndarray
        voltage_v over the pack voltage of eq. 67 [1].
    time_constant_s : numpy.ndarray or None
        τ of eqs. 32–35 [s] (:func:`time_constants_s`'s), when asked for
        (``hover_table(..., time_constants=True)``, from the same evaluation of eq. 19).
    """

    n2_rps2: np.ndarray
    motor_current_a: np.ndarray
    voltage_v: np.ndarray
    throttle: np.ndarray
    time_constant_s: np.ndarray | None = None


def hover_table(
    catalog: Catalog,
    assumptions: Assumptions,
    n_actuators: int,
    payload_kg: float,
    *,
    options: ModelOptions = PAPER_READING,
    time_constants: bool = False,
) -> HoverTable:
    """:func:`evaluate`'s hover quantities for every (propeller, motor, battery), as arrays.

    The formulation needs them for all P·M·B designs at once: the n² values its
    approximations are made exact at, the throttle of the flyability rows and, with
    ``time_constants``, the τ of every triple (eqs. 16–19 evaluated once for both).
    """
    _check_inputs(n_actuators, payload_kg)
    shape = (len(catalog.propellers), len(catalog.motors), len(catalog.batteries))
    p = _Stacked(catalog.propellers, 0)
    m = _Stacked(catalog.motors, 1)
    b = _Stacked(catalog.batteries, 2)
    thrust = _hover(p, m, b, n_actuators, payload_kg, assumptions, options)[-1]
    values = _hover_motor(p, m, b, n_actuators, payload_kg, assumptions, options, thrust)[:4]
    tau = None
    if time_constants:
        tau = _time_constant(p, m, b, n_actuators, payload_kg, assumptions, options, thrust)[-1]
        tau = np.broadcast_to(tau, shape).copy()
    return HoverTable(*(np.broadcast_to(v, shape).copy() for v in values), tau)


class Records:
    """Datasheet values of some components by name, as arrays shaped to broadcast.

    ``Records(catalog.motors, index, axis=1).max_current_a`` has the i_max of the motors
    ``index`` (0-based) along axis 1 of a (propeller, motor, battery) block, size 1 on the
    other two axes (``axis=None``: a 1-D array, one entry per index): the component records
    of :func:`evaluate`, for many designs at once.
    """

    def __init__(self, components: Sequence[Any], index: np.ndarray, axis: int | None,
                 columns: dict[str, np.ndarray] | None = None):
        self._components, self._index = components, np.asarray(index, dtype=np.int64)
        self._shape = [-1] if axis is None else [1, 1, 1]
        if axis is not None:
            self._shape[axis] = -1
        # Whole-catalog columns, shareable between the blocks of one walk over a catalog.
        self._columns = {} if columns is None else columns
        self._cache: dict[str, np.ndarray] = {}

    def __getattr__(self, name: str) -> np.ndarray:
        if name.startswith("_"):
            raise AttributeError(name)
        cache = self._cache
        if name not in cache:
            if name not in self._columns:
                self._columns[name] = np.array([getattr(c, name) for c in self._components],
                                               dtype=float)
            cache[name] = self._columns[name][self._index].reshape(self._shape)
        return cache[name]


@dataclass(frozen=True)
class DesignArrays:
    """What :func:`evaluate` gives each design, for a block of designs at once: arrays that
    broadcast to :attr:`shape`, named as the fields of :class:`DesignPoint` they equal.

    A block is every (propeller, motor, battery) of three index lists (:func:`design_block`);
    :meth:`take` turns any selection of its designs into 1-D arrays.

    Attributes
    ----------
    shape : tuple of int
        The block's (propellers, motors, batteries) sizes, or (n,) for 1-D arrays.
    flat : numpy.ndarray of int
        Each design's index among the catalog's P·M·B designs (propeller-major, the order of
        :func:`enumerate_designs`), full shape.
    propeller, motor, battery : numpy.ndarray of int
        1-based component numbers (broadcasting).
    n_actuators : int
    payload_kg : float
    components : tuple of Records
        The (propeller, motor, battery) datasheet records (values by name, broadcasting).
    total_mass_kg, price_usd, lift_force_n, n2_rps2, power_per_propeller_w, current_a,
    inverse_flight_time_per_h, flight_time_min, required_ah, time_constant_s,
    roll_inertia_kg_m2, pitch_inertia_kg_m2, motor_current_a, hover_throttle : numpy.ndarray
        As in :class:`DesignPoint` (SI units).
    meets_flight_time, meets_time_constant, feasible : numpy.ndarray of bool
        Eqs. 70–71, eq. 41, and both.
    """

    shape: tuple[int, ...]
    flat: np.ndarray
    propeller: np.ndarray
    motor: np.ndarray
    battery: np.ndarray
    n_actuators: int
    payload_kg: float
    components: tuple[Records, Records, Records]
    total_mass_kg: np.ndarray
    price_usd: np.ndarray
    lift_force_n: np.ndarray
    n2_rps2: np.ndarray
    power_per_propeller_w: np.ndarray
    current_a: np.ndarray
    inverse_flight_time_per_h: np.ndarray
    flight_time_min: np.ndarray
    required_ah: np.ndarray
    time_constant_s: np.ndarray
    roll_inertia_kg_m2: np.ndarray
    pitch_inertia_kg_m2: np.ndarray
    motor_current_a: np.ndarray
    hover_throttle: np.ndarray
    meets_flight_time: np.ndarray
    meets_time_constant: np.ndarray
    feasible: np.ndarray

    def __len__(self) -> int:
        return int(np.prod(self.shape))

    def full(self, values: Any) -> np.ndarray:
        """``values`` (a field, or any array that broadcasts with them) at full shape."""
        return np.broadcast_to(values, self.shape)

    def objective(self, name: str) -> np.ndarray:
        """The minimised value of objective ``name`` for every design (SI units, broadcasting)."""
        return getattr(self, objective(name).attribute)

    def take(self, keep: np.ndarray) -> DesignArrays:
        """The designs where the full-shape boolean ``keep`` is true, as 1-D arrays."""
        fields = {k: self.full(v)[keep] if isinstance(v, np.ndarray) else v
                  for k, v in self.__dict__.items() if k not in ("components", "shape")}
        numbers = fields["propeller"], fields["motor"], fields["battery"]
        comps = tuple(Records(c._components, n - 1, None, c._columns)
                      for c, n in zip(self.components, numbers, strict=True))
        return DesignArrays(shape=(len(fields["flat"]),), components=comps,  # type: ignore[arg-type]
                            **fields)


def design_block(
    catalog: Catalog,
    assumptions: Assumptions,
    n_actuators: int,
    payload_kg: float,
    propellers: np.ndarray,
    motors: np.ndarray,
    batteries: np.ndarray,
    *,
    options: ModelOptions = PAPER_READING,
    columns: tuple[dict[str, np.ndarray], ...] | None = None,
) -> DesignArrays:
    """:func:`evaluate` for every (propeller, motor, battery) of three 0-based index lists,
    as arrays over the block.

    The same equations (the helpers :func:`evaluate` calls) on arrays shaped to broadcast
    over the block's three axes, so that a quantity of the propeller alone is computed once
    per propeller, one of a (propeller, motor) pair once per pair: a few hundred bytes and a
    fraction of a µs per design. A caller that walks a large catalog does it block by block
    (:mod:`multicopter.exhaustive`), with one ``columns`` (three empty dicts to start) for
    all blocks, so that each datasheet column is read from the catalog once.
    """
    _check_inputs(n_actuators, payload_kg)
    a, na = assumptions, n_actuators
    index = [np.asarray(i, dtype=np.int64) for i in (propellers, motors, batteries)]
    shape = tuple(len(i) for i in index)
    cols = columns if columns is not None else ({}, {}, {})
    p = Records(catalog.propellers, index[0], 0, cols[0])
    m = Records(catalog.motors, index[1], 1, cols[1])
    b = Records(catalog.batteries, index[2], 2, cols[2])
    numbers = [(i + 1).reshape(r._shape) for i, r in zip(index, (p, m, b), strict=True)]
    sizes = (len(catalog.propellers), len(catalog.motors), len(catalog.batteries))
    flat = ((numbers[0] - 1) * sizes[1] + numbers[1] - 1) * sizes[2] + numbers[2] - 1
    _, arm, _, total_mass, lift, thrust = _hover(p, m, b, na, payload_kg, a, options)
    n2, motor_current, _, throttle, drive = _hover_motor(p, m, b, na, payload_kg, a, options,
                                                         thrust)
    power, _, current, inverse_flight_time, required_ah = _battery(p, m, b, n2, na, a, drive)
    tau = _time_constant(p, m, b, na, payload_kg, a, options, thrust)[-1]
    roll_d, pitch_d = physics.arm_distances(arm, na, a.arm_angle_offset)  # eqs. 42-45
    act_roll, act_pitch, frame_roll, frame_pitch = _axis_inertias(
        p.mass_kg + m.mass_kg, arm, roll_d, pitch_d, a.frame_mass_per_length_kg_m)
    meets_flight_time, meets_time_constant = _constraints(b, required_ah, tau, a)
    return DesignArrays(
        shape=shape, flat=np.broadcast_to(flat, shape), propeller=numbers[0],
        motor=numbers[1], battery=numbers[2], n_actuators=na, payload_kg=float(payload_kg),
        components=(p, m, b), total_mass_kg=total_mass, price_usd=_price(p, m, b, na),
        lift_force_n=lift, n2_rps2=n2, power_per_propeller_w=power, current_a=current,
        inverse_flight_time_per_h=inverse_flight_time,
        flight_time_min=60.0 / inverse_flight_time, required_ah=required_ah,
        time_constant_s=tau,
        roll_inertia_kg_m2=act_roll + frame_roll,  # eq. 58
        pitch_inertia_kg_m2=act_pitch + frame_pitch,  # eq. 59
        motor_current_a=motor_current, hover_throttle=throttle,
        meets_flight_time=meets_flight_time, meets_time_constant=meets_time_constant,
        feasible=meets_flight_time & meets_time_constant)


@dataclass(frozen=True)
class DesignTable:
    """What :func:`evaluate` gives each design, for every design of a catalog at once: arrays
    indexed [p, m, b] (0-based) of the fields of :class:`DesignPoint` named alike.

    Attributes
    ----------
    inverse_flight_time_per_h, time_constant_s, power_per_propeller_w, price_usd,
    roll_inertia_kg_m2, pitch_inertia_kg_m2 : numpy.ndarray
        The six objectives of Table 1, in SI units (the :attr:`Objective.attribute` names).
    hover_throttle : numpy.ndarray
        Hover voltage over the pack's [1].
    feasible : numpy.ndarray of bool
        :attr:`DesignPoint.feasible`: eqs. 41 and 70–71 hold.
    """

    inverse_flight_time_per_h: np.ndarray
    time_constant_s: np.ndarray
    power_per_propeller_w: np.ndarray
    price_usd: np.ndarray
    roll_inertia_kg_m2: np.ndarray
    pitch_inertia_kg_m2: np.ndarray
    hover_throttle: np.ndarray
    feasible: np.ndarray

    def objective(self, name: str) -> np.ndarray:
        """The minimised value of objective ``name`` for every design (SI units)."""
        return getattr(self, objective(name).attribute)


def design_table(
    catalog: Catalog,
    assumptions: Assumptions,
    n_actuators: int,
    payload_kg: float,
    *,
    options: ModelOptions = PAPER_READING,
) -> DesignTable:
    """:func:`evaluate` for every (propeller, motor, battery) of ``catalog``, as arrays
    indexed [p, m, b] (:func:`design_block` over the whole catalog)."""
    arrays = design_block(catalog, assumptions, n_actuators, payload_kg,
                          *(np.arange(len(c)) for c in (catalog.propellers, catalog.motors,
                                                        catalog.batteries)), options=options)
    return DesignTable(*(arrays.full(getattr(arrays, f)).copy() for f in (
        "inverse_flight_time_per_h", "time_constant_s", "power_per_propeller_w", "price_usd",
        "roll_inertia_kg_m2", "pitch_inertia_kg_m2", "hover_throttle", "feasible")))


def evaluate(
    catalog: Catalog,
    assumptions: Assumptions,
    propeller: Propeller | int,
    motor: Motor | int,
    battery: Battery | int,
    n_actuators: int,
    payload_kg: float,
    *,
    options: ModelOptions = PAPER_READING,
) -> DesignPoint:
    """Evaluate one design with the exact nonlinear physics.

    Parameters
    ----------
    catalog : Catalog
        Where component numbers are looked up.
    assumptions : Assumptions
        ρ, g, m_F, the current-equation voltage factor, T_F, τ_max, arm angles.
    propeller, motor, battery : component or int
        The components, or their 1-based numbers in ``catalog``.
    n_actuators : int
        N_a, an even number >= 4.
    payload_kg : float
        m_L >= 0.
    options : ModelOptions, optional
        Alternative readings (only to show they do not fit); default the paper's.

    Returns
    -------
    DesignPoint

    Raises
    ------
    UserInputError
        Bad ``n_actuators`` or ``payload_kg``; KeyError for an unknown component number.
    """
    _check_inputs(n_actuators, payload_kg)
    p = catalog.propeller(propeller) if isinstance(propeller, int) else propeller
    m = catalog.motor(motor) if isinstance(motor, int) else motor
    b = catalog.battery(battery) if isinstance(battery, int) else battery
    a = assumptions
    na, m_f = n_actuators, a.frame_mass_per_length_kg_m

    hover = _hover(p, m, b, na, payload_kg, a, options)
    actuator_mass, arm, frame_mass, total_mass, lift, thrust = (float(v) for v in hover)
    price = _price(p, m, b, na)
    price_paper = na * m.price_usd + b.price_usd

    n2, motor_current, hover_voltage, hover_throttle = (  # eqs. 20-22, 3-6
        float(v) for v in _hover_motor(p, m, b, na, payload_kg, a, options, hover[-1])[:4])
    n3 = n2**1.5  # eq. 60
    power, voltage, current, inverse_flight_time, required_ah = (
        float(v) for v in _battery(p, m, b, n2, na, a))

    thrust_tau, n_tau, d_omega, inertia, tau = (
        float(v) for v in _time_constant(p, m, b, na, payload_kg, a, options, thrust))
    meets_flight_time, meets_time_constant = _constraints(b, required_ah, tau, a)

    roll_d, pitch_d = physics.arm_distances(arm, na, a.arm_angle_offset)  # eqs. 42-45
    act_roll, act_pitch, frame_roll, frame_pitch = (float(v) for v in _axis_inertias(
        p.mass_kg + m.mass_kg, arm, roll_d, pitch_d, m_f))

    return DesignPoint(  # in the order of its fields, the quantities of one stage together
        propeller=p.number, motor=m.number, battery=b.number, n_actuators=na,
        payload_kg=float(payload_kg),
        actuator_mass_kg=actuator_mass, frame_arm_length_m=arm, frame_mass_kg=frame_mass,
        total_mass_kg=total_mass, price_usd=price, price_paper_usd=price_paper,
        lift_force_n=lift, thrust_per_actuator_n=thrust, n2_rps2=n2, n3_rps3=n3,
        power_per_propeller_w=power, current_voltage_v=voltage, current_a=current,
        capacity_ah=b.capacity_ah, required_ah=required_ah,
        inverse_flight_time_per_h=inverse_flight_time, flight_time_min=60.0 / inverse_flight_time,
        time_constant_thrust_n=thrust_tau, time_constant_speed_rps=n_tau, damping_nms=d_omega,
        rotor_inertia_kg_m2=inertia, time_constant_s=tau,
        roll_distances_m=tuple(float(x) for x in roll_d),
        pitch_distances_m=tuple(float(x) for x in pitch_d),
        actuator_roll_inertia_kg_m2=act_roll, actuator_pitch_inertia_kg_m2=act_pitch,
        frame_roll_inertia_kg_m2=frame_roll, frame_pitch_inertia_kg_m2=frame_pitch,
        roll_inertia_kg_m2=act_roll + frame_roll,  # eq. 58
        pitch_inertia_kg_m2=act_pitch + frame_pitch,  # eq. 59
        motor_current_a=motor_current, hover_voltage_v=hover_voltage,
        hover_throttle=hover_throttle,
        meets_flight_time=bool(meets_flight_time),
        meets_time_constant=bool(meets_time_constant),
        within_motor_current=motor_current <= m.max_current_a,
        within_motor_power=power <= m.max_power_w,
        within_battery_current=current <= b.max_current_a,
        physics=a.physics.name,
    )


def enumerate_designs(
    catalog: Catalog,
    assumptions: Assumptions,
    n_actuators: int,
    payload_kg: float,
    *,
    options: ModelOptions = PAPER_READING,
) -> list[DesignPoint]:
    """Every (propeller, motor, battery) of ``catalog`` evaluated by :func:`evaluate`.

    Ordered by propeller, then motor, then battery (catalog order), infeasible designs included
    (see :attr:`DesignPoint.feasible`).
    """
    return [
        evaluate(catalog, assumptions, p, m, b, n_actuators, payload_kg, options=options)
        for p in catalog.propellers
        for m in catalog.motors
        for b in catalog.batteries
    ]


def best(
    designs: Iterable[DesignPoint], objective_name: str
) -> tuple[DesignPoint, list[DesignPoint]]:
    """The optimum of one objective over the feasible designs, and the designs that tie with it.

    Parameters
    ----------
    designs : iterable of DesignPoint
        Usually :func:`enumerate_designs`; infeasible ones are skipped.
    objective_name : str
        One of :data:`OBJECTIVES` (Table 1).

    Returns
    -------
    (optimum, ties)
        ``optimum``: the first design (in the given order) with the least objective value;
        ``ties``: every *other* feasible design whose value equals the optimum's to a relative
        :data:`TIE_RELATIVE_TOLERANCE`.

    Raises
    ------
    UserInputError
        Unknown objective, or no feasible design.
    """
    obj = objective(objective_name)
    feasible: Sequence[DesignPoint] = [d for d in designs if d.feasible]
    if not feasible:
        raise UserInputError("no feasible design (eq. 41 or eqs. 70-71 exclude every design)")
    values = [obj.value(d) for d in feasible]
    low = min(values)
    k = values.index(low)
    ties = [
        d
        for i, (d, v) in enumerate(zip(feasible, values, strict=True))
        if i != k and math.isclose(v, low, rel_tol=TIE_RELATIVE_TOLERANCE, abs_tol=0.0)
    ]
    return feasible[k], ties


def full_throttle_point(propeller: Any, motor: Any, battery: Any, assumptions: Assumptions,
                        n_actuators: int | None = None) -> physics.FullThrottle:
    """The full-throttle point of a (propeller, motor, battery), or of records of many: at the
    battery voltage of eq. 67 (:func:`multicopter.physics.full_throttle`), or under the
    drivetrain model (``assumptions.physics``) at η times the pack's terminal voltage with the
    no-load current (:func:`multicopter.drivetrain.full_throttle_drive`, which needs N_a: the
    pack's internal resistance is shared by the N_a motors)."""
    if not assumptions.physics.is_paper:
        if n_actuators is None:
            raise ValueError("the drivetrain model's full throttle needs n_actuators")
        return drivetrain.full_throttle_drive(propeller, motor, battery, n_actuators,
                                              assumptions.air_density_kg_m3, assumptions.physics)
    return physics.full_throttle(propeller.ct, propeller.cp, propeller.diameter_m,
                                 motor.kt_nm_per_a, motor.resistance_ohm,
                                 assumptions.current_voltage_factor * battery.voltage_v,
                                 assumptions.air_density_kg_m3)
