"""Which builder and which layout a spec asks for, and the build itself."""

from __future__ import annotations

from milp import rules
from milp.model import bulk_assembly
from milp.runcontrol import no_grace

from ..assumptions import Assumptions
from ..catalog import Catalog
from ..design import HoverTable, hover_table
from ..errors import UserInputError
from ..layout import Layout, Sizes, compact_layout, consistent_layout, paper_layout
from ..problem import Spec
from ..validate import check_layout_fits
from .builder import Builder
from .compact import CompactBuilder
from .consistent import ConsistentBuilder
from .paper import PaperBuilder
from .result import Formulation

BUILDERS: dict[str, type[Builder]] = {
    "paper": PaperBuilder,
    "consistent": ConsistentBuilder,
    "compact": CompactBuilder,
}
"""The builder of each layout (:data:`multicopter.layout.LAYOUTS`)."""


def layout_for(spec: Spec, catalog: Catalog, assumptions: Assumptions,
               hover: HoverTable | None = None) -> Layout:
    """The layout a spec asks for (the paper layout needs the paper's 4 × 3 × 4 catalog);
    ``hover``, the designs' hover table if the caller has it (the consistent layout's region
    counts come from its n²)."""
    sizes = (len(catalog.propellers), len(catalog.motors), len(catalog.batteries))
    check_layout_fits(spec.layout, sizes)
    if spec.layout == "paper":
        return paper_layout(spec.n_actuators)
    if spec.layout == "compact":  # no region booleans: tangent rows (CompactBuilder)
        return compact_layout(Sizes(*sizes, spec.n_actuators, assumptions.pwl_regions_n3,
                                    assumptions.pwl_regions_arm_distance))
    # Exact at every design: each design's n² and each propeller's arm distance is a
    # breakpoint, so the regions are at least as many as the distinct values need.
    if hover is None:
        hover = hover_table(catalog, assumptions, spec.n_actuators, spec.payload_kg)
    n2 = hover.n2_rps2
    return consistent_layout(
        Sizes(
            *sizes,
            spec.n_actuators,
            max(assumptions.pwl_regions_n3, len(rules.tangent_points(n2))),
            max(assumptions.pwl_regions_arm_distance, sizes[0] + 1),
        )
    )


def build(catalog: Catalog, assumptions: Assumptions, spec: Spec) -> Formulation:
    """Assemble the MILP of eqs. 12–74 for one spec.

    Parameters
    ----------
    catalog : Catalog
        Propellers, motors, batteries (Tables 5–7 or a user's).
    assumptions : Assumptions
        The constants the paper leaves unstated.
    spec : Spec
        N_a, payload, objective, layout.

    Returns
    -------
    Formulation
    """
    if spec.layout not in BUILDERS:
        raise UserInputError(f"--layout {spec.layout}: has no rows of eqs. 12–74 to build; "
                             f"it is solved by optimize, sweep and pareto (choose one of "
                             f"{', '.join(BUILDERS)} here)")
    if not assumptions.physics.is_paper:
        raise UserInputError(
            f"--layout {spec.layout} writes the paper's current equation (eqs. 61-74: C_p as "
            "electric power) as rows; the drivetrain model's losses are not linear in them. "
            "Give --physics paper for this layout, or solve --physics drivetrain with "
            "--solver enumerate or --layout designs")
    hover = hover_table(catalog, assumptions, spec.n_actuators, spec.payload_kg,
                        time_constants=True)
    layout = layout_for(spec, catalog, assumptions, hover)
    # A build does not stop by itself: a --time-limit stops it at the limit itself.
    with no_grace(), bulk_assembly():
        return BUILDERS[spec.layout](catalog, assumptions, spec, layout, hover).build()
