"""The index layout of the state vector x = [δ₁ … δ_{i₃}, x₁ … x_{j₁₂}]ᵀ (eq. 11, Tables 2–4).

Three layouts:

``paper``
    Table 4 exactly: the block boundaries i₁ … i₃, j₁ … j₁₂ as printed, so the
    model has 1795, 2444 and 3091 columns for N_a = 4, 6, 8. Several of
    Table 4's blocks disagree with the equations that use them (see
    ``reference/ERRATA.md``, "Table 4"); this layout keeps the printed
    boundaries and fits the equations into them as documented in each
    :class:`Block`'s ``fit`` text. Columns that the equations leave unused are
    fixed to 0 and listed by :meth:`Layout.unused_columns`.

``consistent``
    Every block sized by the equations that use it; nothing unused. The
    approximations of eqs. 42–45 and 60 put a breakpoint at every value the
    catalog's designs take, so they are exact at every design (the region
    count grows past the assumed one when a catalog has more values).

``compact``
    Our reformulation, not the paper's: as ``consistent``, but the blocks whose
    size is a product of catalog sizes are replaced by smaller ones with their
    own keys. The time constants take one column per (propeller, motor) pair
    instead of one per triple (eqs. 32–40), and the actuator and frame
    inertias one column per propeller and per motor for each arm and axis
    instead of one per (propeller, motor) pair (eqs. 46–57). n³ (eq. 60) and
    the arm distances² (eqs. 42–45) have no region booleans: tangent rows at
    the catalog's values bound them, exactly at every design. The model then
    grows with P·M instead of P·M·B; it has the same optimum (see each
    block's description and ``reference/ERRATA.md``, "Compact layout").

Every column is named as in the paper (``delta12``, ``x49``) and described in
Table 2/3 words. Indices here are the paper's 1-based numbers within the δ
and x sequences; :meth:`Layout.column_index` maps them to 0-based model
columns (δ's first, then x's, as eq. 11).
"""

from __future__ import annotations

import csv
from collections.abc import Iterable
from dataclasses import dataclass, field

from .data import reference_path
from .errors import UserInputError
from .validate import check_actuators

TABLE4_INDEX_NAMES = ("i1", "i2", "i3") + tuple(f"j{k}" for k in range(1, 13))

LAYOUTS: dict[str, str] = {
    "paper": "Table 4's index map (only for the paper's 4x3x4 catalog)",
    "consistent": "every block sized by its equations",
    "compact": "our reformulation, same optimum: time constants per (propeller, motor) pair "
               "and inertias per component and arm, so the model grows with P·M, not P·M·B",
    "designs": "one boolean per admissible design with its exact objective (the physics "
               "computed outside the matrix, multicopter/designs_layout.py): for large "
               "catalogs; optimize, sweep and pareto only; every limit as an array check",
}
"""The layouts, with a line of help each: :data:`MATRIX_LAYOUTS` are the ones
:func:`multicopter.formulation.build` assembles (eqs. 12–74 as rows); ``designs`` is solved by
:mod:`multicopter.designs_layout`."""

MATRIX_LAYOUTS = ("paper", "consistent", "compact")
"""The layouts written as the paper's rows (export, explain, audit, approximation take these)."""

PAPER_COUNTS = {4: 1795, 6: 2444, 8: 3091}
"""Total column counts stated in the paper's text (section 3)."""


def equation_ranges(numbers: Iterable[int]) -> str:
    """``[13, 14, 32, 33, 34]`` → ``"13–14, 32–34"``."""
    nums = sorted(set(numbers))
    parts: list[str] = []
    k = 0
    while k < len(nums):
        j = k
        while j + 1 < len(nums) and nums[j + 1] == nums[j] + 1:
            j += 1
        parts.append(str(nums[k]) if j == k else f"{nums[k]}–{nums[j]}")
        k = j + 1
    return ", ".join(parts)


def cite(numbers: Iterable[int]) -> str:
    """Equation numbers as a citation: ``(13,)`` → ``"eq. 13"``, ``(27, 28, 31)`` →
    ``"eqs. 27–28, 31"``."""
    nums = sorted(set(numbers))
    return f"eq{'s' if len(nums) > 1 else ''}. {equation_ranges(nums)}"


@dataclass(frozen=True)
class Block:
    """A contiguous block of δ's or x's.

    Attributes
    ----------
    key : str
        Short identifier used by the formulation (``"prop_select"``, ``"n3_z"``).
    kind : str
        ``"delta"`` or ``"x"``.
    first, last : int
        The paper's 1-based indices of the block's first and last entries.
    needed : int
        How many entries the equations that use the block need.
    used : int
        How many entries this layout actually uses (``<= size``).
    description : str
        The block's meaning in Table 2/3 words.
    equation_numbers : tuple of int
        The equations that define or use it (:attr:`equations` cites them).
    fit : str
        For the paper layout: how the equations were fitted into the printed
        block when ``size != needed`` ("" when they agree).
    """

    key: str
    kind: str
    first: int
    last: int
    needed: int
    used: int
    description: str
    equation_numbers: tuple[int, ...]
    fit: str = ""

    @property
    def equations(self) -> str:
        """The equations that define or use the block, cited (``"eqs. 27–28, 31"``)."""
        return cite(self.equation_numbers)

    @property
    def size(self) -> int:
        """Number of entries in the block."""
        return self.last - self.first + 1

    @property
    def symbol(self) -> str:
        """The paper's notation for the block, e.g. ``x97…x98``."""
        letter = "δ" if self.kind == "delta" else "x"
        if self.size == 1:
            return f"{letter}{self.first}"
        return f"{letter}{self.first}…{letter}{self.last}"

    def names(self) -> list[str]:
        """The column names of the block, in order."""
        prefix = "delta" if self.kind == "delta" else "x"
        return [f"{prefix}{k}" for k in range(self.first, self.last + 1)]


@dataclass(frozen=True)
class Sizes:
    """The sizes that determine a layout.

    Attributes
    ----------
    n_propellers, n_motors, n_batteries : int
        Catalog sizes (4, 3, 4 in the paper).
    n_actuators : int
        N_a.
    n3_regions : int
        Regions of the piecewise-linear approximation of n³ = (n²)^1.5 (eq. 60).
    arm_regions : int
        Regions of each arm's distance² approximation (eqs. 42–45), per arm.
    """

    n_propellers: int
    n_motors: int
    n_batteries: int
    n_actuators: int
    n3_regions: int
    arm_regions: int

    @property
    def n_arms(self) -> int:
        """Arms through the centre, two actuators each: N_a / 2 (the factor 2 of eq. 48)."""
        return self.n_actuators // 2


@dataclass
class Layout:
    """A complete index map: the blocks of δ's and x's and the Table 4 indices.

    Build with :func:`paper_layout`, :func:`consistent_layout` or :func:`compact_layout`.
    """

    name: str
    sizes: Sizes
    blocks: dict[str, Block]
    region_counts: dict[str, int]
    """Regions of each piecewise-linear approximation: ``{"n3", "roll", "pitch"}`` (per arm)."""
    indices: dict[str, int] = field(default_factory=dict)

    # -- counts ---------------------------------------------------------------

    @property
    def n_delta(self) -> int:
        """Number of booleans, i₃."""
        return max(b.last for b in self.blocks.values() if b.kind == "delta")

    @property
    def n_x(self) -> int:
        """Number of continuous variables, j₁₂."""
        return max(b.last for b in self.blocks.values() if b.kind == "x")

    @property
    def n_columns(self) -> int:
        """Total columns, i₃ + j₁₂."""
        return self.n_delta + self.n_x

    # -- names and indices ------------------------------------------------------

    def column_index(self, name: str) -> int:
        """0-based model column of a paper name (``"delta12"`` → 11, ``"x1"`` → i₃)."""
        if name.startswith("delta"):
            k = int(name[5:])
            if 1 <= k <= self.n_delta:
                return k - 1
        elif name.startswith("x"):
            k = int(name[1:])
            if 1 <= k <= self.n_x:
                return self.n_delta + k - 1
        raise UserInputError(f"no column {name!r} in the {self.name} layout")

    def column_name(self, index: int) -> str:
        """Paper name of a 0-based model column."""
        if 0 <= index < self.n_delta:
            return f"delta{index + 1}"
        if index < self.n_columns:
            return f"x{index - self.n_delta + 1}"
        raise UserInputError(f"column index {index} outside 0..{self.n_columns - 1}")

    def block_of(self, name: str) -> Block:
        """The block holding a paper column name."""
        kind = "delta" if name.startswith("delta") else "x"
        k = int(name[5:] if kind == "delta" else name[1:])
        for b in self.blocks.values():
            if b.kind == kind and b.first <= k <= b.last:
                return b
        raise UserInputError(f"no column {name!r} in the {self.name} layout")

    def unused_columns(self) -> list[str]:
        """Every column that the equations leave unused (fixed to 0 in the model)."""
        out: list[str] = []
        for b in self.blocks.values():
            out += b.names()[b.used :]
        return out

    def short_blocks(self) -> list[Block]:
        """Every block that is too small for the equations that use it."""
        return [b for b in self.blocks.values() if b.size < b.needed]


# ----------------------------------------------------------------------------
# Building layouts
# ----------------------------------------------------------------------------

_SCALARS = [
    # (paper index, description and unit, equation that defines it)
    (1, "total weight [kg]", (17,)),
    (2, "weight of actuators, motors + propellers [kg]", (16,)),
    (3, "total price [USD]", (18,)),
    (4, "force to lift, total weight incl. payload times g [N]", (19,)),
    (5, "n², square of hover speed [1/s²]", (22,)),
    (6, "n³, cube of hover speed [1/s³]", (60,)),
    (7, "length of frame arm L_f [m]", (25,)),
    (8, "weight of frame [kg]", (26,)),
    (9, "actuator roll inertia [kg·cm²]", (48,)),
    (10, "actuator pitch inertia [kg·cm²]", (51,)),
    (11, "frame roll inertia [kg·cm²]", (54,)),
    (12, "frame pitch inertia [kg·cm²]", (57,)),
    (13, "total roll inertia [kg·cm²]", (58,)),
    (14, "total pitch inertia [kg·cm²]", (59,)),
    (15, "actuator rotational inertia J_m + J_p [kg·cm²]", (31,)),
    (16, "actuator rise-time constant [ms]", (40,)),
    (17, "propeller power, per propeller [W]", (63,)),
    (18, "current consumption, all actuators [A]", (69,)),
    (19, "required capacity for the flight time T_F [Ah]", (70,)),
    (20, "battery capacity [Ah]", (66,)),
    (21, "1 / flight time [1/h]", (74,)),
]
SCALAR_DESCRIPTIONS = {k: (d, cite(e)) for k, d, e in _SCALARS}
"""x₁ … x₂₁: Table 3's descriptions (with units) and defining equations, cited."""
SCALAR_EQUATIONS = {k: e for k, _, e in _SCALARS}
"""x₁ … x₂₁: the equation that defines each."""


def _fixed_blocks(s: Sizes) -> list[tuple[str, str, int, str, tuple[int, ...]]]:
    """The blocks whose size Table 4 does not vary: (key, kind, size, description, equations)."""
    P, M, B = s.n_propellers, s.n_motors, s.n_batteries
    return [
        ("prop_select", "delta", P, "propeller selection", (13,)),
        ("motor_select", "delta", M, "motor selection", (13,)),
        ("battery_select", "delta", B, "battery selection", (14,)),
    ], [
        ("scalars", "x", 21, "x₁…x₂₁ (Table 3)", tuple(range(16, 75))),
        ("n2_per_prop", "x", P, "n² for each propeller type [1/s²]", (20, 21, 22)),
        ("motor_inertia", "x", M, "set of motor inertias J_m [kg·cm²]", (27, 28, 31)),
        ("prop_inertia", "x", P, "set of propeller inertias J_p [kg·cm²]", (29, 30, 31)),
        ("battery_ah", "x", B, "set of battery capacities [Ah]", (64, 65, 66)),
        ("power", "x", P, "set of power values, per propeller [W]", (61, 62, 63)),
        ("current", "x", B, "set of current values [A]", (67, 68, 69)),
        ("inv_flight_time", "x", B, "set of 1 / flight times [1/h]", (72, 73, 74)),
        ("time_constant", "x", P * M * B, "set of time constants [ms]", tuple(range(32, 41))),
    ]


def _assemble(
    name: str,
    sizes: Sizes,
    entries: list[tuple[str, str, int, int, int, str, tuple[int, ...], str]],
    region_counts: dict[str, int],
) -> Layout:
    """Lay out blocks in order; entries are (key, kind, size, needed, used, desc, eqs, fit)."""
    nxt = {"delta": 1, "x": 1}
    blocks: dict[str, Block] = {}
    for key, kind, size, needed, used, desc, eqs, fit in entries:
        first = nxt[kind]
        blocks[key] = Block(key, kind, first, first + size - 1, needed, used, desc, eqs, fit)
        nxt[kind] = first + size
    layout = Layout(name, sizes, blocks, region_counts)
    layout.indices = _table4_indices(layout)
    return layout


_VARIABLE_BLOCKS = [
    # Table 4 index that ends the block, key, kind, description, equations
    ("i1", "n3_regions", "delta", "regions of the n³ approximation", (60,)),
    ("i2", "roll_regions", "delta", "regions of the roll distance² approximations", (42, 43)),
    ("i3", "pitch_regions", "delta", "regions of the pitch distance² approximations", (44, 45)),
    ("j1", "roll_dist", "x", "distance from cg perp. to roll axis, per arm [m]", (42, 43)),
    ("j2", "pitch_dist", "x", "distance from cg perp. to pitch axis, per arm [m]", (44, 45)),
    ("j3", "roll_dist2", "x", "distance² from cg perp. to roll axis, per arm [m²]", (42, 43)),
    ("j4", "pitch_dist2", "x", "distance² from cg perp. to pitch axis, per arm [m²]", (44, 45)),
    ("j5", "act_roll_inertia", "x", "set of actuator roll inertias [kg·cm²]", (46, 47, 48)),
    ("j6", "act_pitch_inertia", "x", "set of actuator pitch inertias [kg·cm²]", (49, 50, 51)),
    ("j7", "frame_roll_inertia", "x", "set of frame roll inertias [kg·cm²]", (52, 53, 54)),
    ("j8", "frame_pitch_inertia", "x", "set of frame pitch inertias [kg·cm²]", (55, 56, 57)),
    ("j9", "frame_length", "x", "set of frame lengths, per propeller [m]", (23, 24, 25)),
    ("j10", "roll_z", "x", "actuator distance² roll z-set", (42, 43)),
    ("j11", "pitch_z", "x", "actuator distance² pitch z-set", (44, 45)),
    ("j12", "n3_z", "x", "RPM z-set for n³, calculated from n²", (60,)),
]


def _needed(s: Sizes) -> dict[str, int]:
    """How many entries the equations need in each variable-size block."""
    P, M, arms = s.n_propellers, s.n_motors, s.n_arms
    return {
        "n3_regions": s.n3_regions,
        "roll_regions": s.arm_regions * arms,
        "pitch_regions": s.arm_regions * arms,
        "roll_dist": arms,
        "pitch_dist": arms,
        "roll_dist2": arms,
        "pitch_dist2": arms,
        # eqs. 46–51: one product δ_p δ_m (m_p + m_m) d²_k per (propeller, motor, arm)
        "act_roll_inertia": P * M * arms,
        "act_pitch_inertia": P * M * arms,
        # eqs. 52–57: one product δ_p L_f(D_p) m_F d²_k / 3 per (propeller, arm)
        "frame_roll_inertia": P * arms,
        "frame_pitch_inertia": P * arms,
        "frame_length": P,  # eqs. 23–24: one per propeller
        "roll_z": s.arm_regions * arms,
        "pitch_z": s.arm_regions * arms,
        "n3_z": s.n3_regions,
    }


def _table4_indices(layout: Layout) -> dict[str, int]:
    # The compact layout has no j5…j8 blocks (its inertia blocks have other meanings).
    return {idx: layout.blocks[key].last for idx, key, *_ in _VARIABLE_BLOCKS
            if key in layout.blocks}


def _sized_by_equations(
    name: str,
    sizes: Sizes,
    replacements: dict[str, list[tuple[str, str, int, str, tuple[int, ...]]]] | None = None,
) -> Layout:
    """Every block sized by its equations; ``replacements`` maps a block key to the blocks
    (key, kind, size, description, equations) laid out in its place ([] drops it)."""
    _check_sizes(sizes)
    replacements = replacements or {}
    fixed_d, fixed_x = _fixed_blocks(sizes)
    needed = _needed(sizes)
    var = {key: (kind, d, e) for _, key, kind, d, e in _VARIABLE_BLOCKS}
    blocks = list(fixed_d)
    blocks += [(key, var[key][0], needed[key], *var[key][1:])
               for key in ("n3_regions", "roll_regions", "pitch_regions")]
    blocks += fixed_x
    blocks += [(key, kind, needed[key], d, e) for _, key, kind, d, e in _VARIABLE_BLOCKS[3:]]
    entries = []
    for key, kind, n, d, e in blocks:
        for k, kd, size, desc, eqs in replacements.get(key, [(key, kind, n, d, e)]):
            entries.append((k, kd, size, size, size, desc, eqs, ""))
    counts = {"n3": sizes.n3_regions, "roll": sizes.arm_regions, "pitch": sizes.arm_regions}
    return _assemble(name, sizes, entries, counts)


def consistent_layout(sizes: Sizes) -> Layout:
    """Every block sized by the equations that use it; nothing unused."""
    return _sized_by_equations("consistent", sizes)


COMPACT_TIME_CONSTANT = (
    "time_constant_pm", "x",
    "time constants per (propeller, motor), (δ_p ∧ δ_m)·Σ_b τ_pmb δ_b [ms]; replaces the "
    "per-triple set of eqs. 32–39",
    tuple(range(32, 41)),
)
"""The compact layout's time-constant block: (key, kind, description, equations)."""


def _compact_inertia_blocks(s: Sizes) -> list[tuple[str, str, int, str, tuple[int, ...]]]:
    """The compact layout's inertia blocks, in place of j5…j8: (key, kind, size, desc, eqs).

    Per arm k and axis: u_pk = δ_p·d²_k and v_mk = δ_m·d²_k; the arm's actuator inertia is
    Σ_p m_p u_pk + Σ_m m_m v_mk and its frame inertia Σ_p (L_f(D_p) m_F / 3)·u_pk.
    """
    P, M, arms = s.n_propellers, s.n_motors, s.n_arms
    out = []
    for axis, act, frame in (("roll", (46, 48), (52, 54)), ("pitch", (49, 51), (55, 57))):
        out += [
            (f"{axis}_prop_dist2", "x", P * arms,
             f"δ_p·d²_k per (arm, propeller), {axis} [m²]; with δ_m·d²_k replaces the "
             f"products of eqs. {act[0]}–{act[0] + 1} and {frame[0]}–{frame[0] + 1}",
             (*range(act[0], act[1] + 1), *range(frame[0], frame[1] + 1))),
            (f"{axis}_motor_dist2", "x", M * arms,
             f"δ_m·d²_k per (arm, motor), {axis} [m²]; with δ_p·d²_k replaces the "
             f"products of eqs. {act[0]}–{act[0] + 1}",
             tuple(range(act[0], act[1] + 1))),
        ]
    return out


def compact_layout(sizes: Sizes) -> Layout:
    """The consistent layout with the time-constant and inertia blocks of the compact model.

    The time constants take P·M columns (``time_constant_pm``) instead of P·M·B, and
    the actuator and frame inertias (P + M)·N_a/2 columns per axis (``roll_prop_dist2``,
    ``roll_motor_dist2``, ``pitch_prop_dist2``, ``pitch_motor_dist2``) instead of
    (P·M + P)·N_a/2; every other block is the consistent layout's, in its order, and each
    replacement stands where the block it replaces stood.
    """
    key, kind, desc, eqs = COMPACT_TIME_CONSTANT
    pm = sizes.n_propellers * sizes.n_motors
    replacements = {
        "time_constant": [(key, kind, pm, desc, eqs)],
        "act_roll_inertia": _compact_inertia_blocks(sizes),
        "act_pitch_inertia": [],
        "frame_roll_inertia": [],
        "frame_pitch_inertia": [],
        # n³ and the distances² are bounded by tangent rows at the catalog's values (exact at
        # every design, no region booleans): the approximations' blocks are not laid out.
        **{key: [] for key in ("n3_regions", "roll_regions", "pitch_regions", "roll_z",
                               "pitch_z", "n3_z")},
    }
    layout = _sized_by_equations("compact", sizes, replacements)
    layout.region_counts = {"n3": 0, "roll": 0, "pitch": 0}
    return layout


def load_table4() -> dict[int, dict[str, int]]:
    """Table 4 as printed, from ``reference/paper/table4.csv``: ``{N_a: {"i1": 241, ...}}``."""
    with reference_path("paper", "table4.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {
        na: {row["index"]: int(row[f"na_{na}"]) for row in rows} for na in sorted(PAPER_COUNTS)
    }


def paper_layout(n_actuators: int, table4: dict[str, int] | None = None) -> Layout:
    """Table 4's printed boundaries, with the equations fitted into them.

    Parameters
    ----------
    n_actuators : int
        4, 6 or 8 (the columns of Table 4).
    table4 : dict, optional
        The printed indices ``{"i1": 241, ..., "j12": 914}`` for this N_a;
        by default read from ``reference/paper/table4.csv``.

    Notes
    -----
    The fits, where Table 4's sizes and the equations disagree:

    - n³ (eq. 60): 230 region booleans (δ₁₂…δ₂₄₁) but a z-set of
      320/480/640; the approximation uses 230 regions and the first 230 z's;
      the rest of the z-set is unused.
    - Roll distance² (eqs. 42–43): 160·N_a/2 booleans but a z-set of only
      160. Each arm gets ⌊160 / (N_a/2)⌋ regions (80, 53, 40), so that its
      booleans and z's both fit; the remaining booleans (and, for N_a = 6,
      one z) are unused.
    - Pitch distance² (eqs. 44–45): 160·N_a/2 booleans and as many z's:
      160 regions per arm, as sized.
    - Frame lengths (eqs. 23–25): the block has 2/3/2 entries where eqs. 23–24
      need one per propeller (4). Each product L_f(D_p, N_a)·δ_p is a
      constant times a boolean, so eqs. 23–24 are substituted into eq. 25
      (x₇ = Σ_p L_f(D_p, N_a) δ_p) and the block is unused.
    - Actuator and frame inertias (eqs. 46–57): the blocks have N_a/2 entries
      (one per arm) where the equations range over (propeller, motor) or
      propeller products. Each arm's single column carries the product by
      conditional equalities: [δ_p ∧ δ_m] → [x = (m_p + m_m) d²_k]
      (resp. [δ_p] → [x = L_f(D_p) m_F d²_k / 3]), two big-M rows per pair
      and no auxiliary column (``milp.rules.conditional_equality``).
    """
    check_actuators(n_actuators, "paper")
    if table4 is None:
        table4 = load_table4()[n_actuators]
    missing = [k for k in TABLE4_INDEX_NAMES if k not in table4]
    if missing:
        raise UserInputError(f"Table 4 data lacks the indices {', '.join(missing)}")
    arms = n_actuators // 2
    n3 = table4["i1"] - 11
    roll_bool = table4["i2"] - table4["i1"]
    arm_regions_paper = roll_bool // arms  # 160: booleans per arm as printed
    sizes = Sizes(4, 3, 4, n_actuators, n3, arm_regions_paper)
    size = _printed_sizes(table4)
    needed = _needed(sizes)
    region_used, region_fits, counts = _fit_regions(size, arms)
    product_used, product_fits = _fit_products(size, needed, sizes.n_propellers, arms)
    used = {**needed, **region_used, **product_used}
    fits = {**region_fits, **product_fits}
    layout = _assemble("paper", sizes, _paper_entries(sizes, size, needed, used, fits), counts)
    if layout.indices != {k: table4[k] for k in layout.indices}:
        raise AssertionError("paper layout does not reproduce Table 4")  # a bug, not user input
    return layout


def _printed_sizes(table4: dict[str, int]) -> dict[str, int]:
    """Each variable block's size as Table 4 prints it: its last index less the one before
    (the first δ block starts after the 11 selection booleans, the first x block after the
    96 x's of the fixed blocks)."""
    order = list(TABLE4_INDEX_NAMES)

    def size_of(idx: str) -> int:
        k = order.index(idx)
        if idx == "i1":
            return table4["i1"] - 11
        if idx == "j1":
            return table4["j1"] - 96
        return table4[idx] - table4[order[k - 1]]

    return {key: size_of(idx) for idx, key, *_ in _VARIABLE_BLOCKS}


def _fit_regions(size: dict[str, int], arms: int
                 ) -> tuple[dict[str, int], dict[str, str], dict[str, int]]:
    """The region booleans and their z-sets (eqs. 60, 42–45) fitted into Table 4's sizes:
    each approximation gets as many regions as both its booleans and its z's hold.

    Returns
    -------
    used : dict of str to int
        The entries used of each region and z block.
    fits : dict of str to str
        Why, for each block whose printed size the equations do not fill.
    counts : dict of str to int
        The regions of n³ and per arm of the roll and pitch distances².
    """
    used: dict[str, int] = {}
    fits: dict[str, str] = {}
    used["n3_regions"] = used["n3_z"] = min(size["n3_regions"], size["n3_z"])
    if size["n3_z"] != size["n3_regions"]:
        fits["n3_z"] = (
            f"{size['n3_z']} z's for {size['n3_regions']} region booleans: the approximation "
            f"uses {used['n3_z']} regions; {size['n3_z'] - used['n3_z']} z's unused"
        )
    roll_regions = min(size["roll_regions"], size["roll_z"]) // arms
    used["roll_regions"] = used["roll_z"] = roll_regions * arms
    fits["roll_z"] = fits["roll_regions"] = (
        f"{size['roll_regions']} booleans but {size['roll_z']} z's for {arms} arms: "
        f"{roll_regions} regions per arm so that both fit"
    )
    pitch_regions = min(size["pitch_regions"], size["pitch_z"]) // arms
    used["pitch_regions"] = used["pitch_z"] = pitch_regions * arms
    return used, fits, {"n3": used["n3_z"], "roll": roll_regions, "pitch": pitch_regions}


def _fit_products(size: dict[str, int], needed: dict[str, int], n_propellers: int, arms: int
                  ) -> tuple[dict[str, int], dict[str, str]]:
    """The frame lengths (eqs. 23–25) and the inertias (eqs. 46–57) fitted into Table 4's
    sizes: the lengths substituted into eq. 25, one inertia column per arm set by conditional
    equalities. Returns the entries used of each block and why."""
    used = {"frame_length": 0}
    fits = {"frame_length": (
        f"{size['frame_length']} entries where eqs. 23–24 need {n_propellers}: "
        "eqs. 23–24 substituted into eq. 25, block unused"
    )}
    for key, words in (
        ("act_roll_inertia", "[δ_p ∧ δ_m] → x = (m_p + m_m)·d²"),
        ("act_pitch_inertia", "[δ_p ∧ δ_m] → x = (m_p + m_m)·d²"),
        ("frame_roll_inertia", "[δ_p] → x = L_f(D_p)·m_F·d²/3"),
        ("frame_pitch_inertia", "[δ_p] → x = L_f(D_p)·m_F·d²/3"),
    ):
        used[key] = min(arms, size[key])
        fits[key] = (
            f"{size[key]} entries (one per arm) where the equations range over "
            f"{needed[key]} products: one column per arm, set by conditional equalities {words}"
        )
    return used, fits


def _paper_entries(sizes: Sizes, size: dict[str, int], needed: dict[str, int],
                   used: dict[str, int], fits: dict[str, str]
                   ) -> list[tuple[str, str, int, int, int, str, tuple[int, ...], str]]:
    """The blocks in Table 4's order, as :func:`_assemble` takes them: the selections, the
    region booleans, the fixed x blocks, then the variable x blocks at their printed sizes."""
    fixed_d, fixed_x = _fixed_blocks(sizes)
    entries = [(k, kind, n, n, n, d, e, "") for k, kind, n, d, e in fixed_d]
    var = {key: (kind, d, e) for _, key, kind, d, e in _VARIABLE_BLOCKS}
    for key in ("n3_regions", "roll_regions", "pitch_regions"):
        kind, d, e = var[key]
        entries.append((key, kind, size[key], needed[key], used[key], d, e, fits.get(key, "")))
    entries += [(k, kind, n, n, n, d, e, "") for k, kind, n, d, e in fixed_x]
    for _, key, kind, d, e in _VARIABLE_BLOCKS[3:]:
        entries.append((key, kind, size[key], needed[key], used[key], d, e, fits.get(key, "")))
    return entries


def _check_sizes(s: Sizes) -> None:
    check_actuators(s.n_actuators)
    for name in ("n_propellers", "n_motors", "n_batteries", "n3_regions", "arm_regions"):
        if getattr(s, name) < 1:
            raise UserInputError(f"{name} must be at least 1, not {getattr(s, name)}")
