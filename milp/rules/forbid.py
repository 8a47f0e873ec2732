r"""[δ₁ ∧ … ∧ δₖ] → [Σ_{j∈S} δⱼ = 0] for booleans S of which at most one is 1: one row, no big-M.

The row of :data:`TABLE`, Σᵢ δᵢ + Σ_{j∈S} δⱼ ≤ k: with all k required booleans on it forces
every δⱼ of S off; with one of them off it reads Σ_S δⱼ ≤ 1 (or less), which holds since S
lies in one at-most-one group (a one-hot row, say the batteries of eq. 14). It is exact at
every boolean point.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..errors import ModelError
from ..model import Model, Var
from .common import check_deltas, check_label, write_row
from .table import Constant, Slot, Table

required = Slot("required", "Σδᵢ", "sum")
forbidden = Slot("forbidden", "Σ_S δⱼ", "sum")
k = Constant("k", "k")

TABLE = Table("forbidden combination", "[δ₁ ∧ … ∧ δₖ] → [Σ_{j∈S} δⱼ = 0], S at most one on", [
    required + forbidden <= k,
])
"""The row (k: the number of required booleans)."""


def forbid_combination(
    model: Model,
    required: Sequence[Var],
    forbidden: Sequence[Var],
    *,
    label: str,
    provenance: str = "",
    meta: Mapping[str, Any] | None = None,
) -> int:
    r"""[δ₁ ∧ … ∧ δₖ] → [Σ_{j∈S} δⱼ = 0] for booleans S of which at most one is 1.

    The row of :data:`TABLE` (see the module docstring). With S empty it reads Σᵢ δᵢ ≤ k,
    which always holds, so nothing is written and −1 is returned.

    Parameters
    ----------
    model : Model
    required : sequence of Var
        δ₁ … δₖ, k ≥ 1 distinct binary columns.
    forbidden : sequence of Var
        S: binary columns of which at most one can be 1, distinct from the required ones.
    label : str
        The row's label (a plain label: the row is ``label`` itself).
    provenance : str
        The row's provenance.
    meta : dict, optional
        More for the row's meta.

    Returns
    -------
    int
        The row's index, or −1 when S is empty.
    """
    check_label(label)
    required, forbidden = list(required), list(forbidden)
    if not required:
        raise ModelError(f"{label}: at least one required boolean is needed")
    check_deltas(model, required, "required")
    if not forbidden:
        return -1
    check_deltas(model, forbidden, "forbidden")
    if len({v.index for v in (*required, *forbidden)}) != len(required) + len(forbidden):
        raise ModelError(f"{label}: required and forbidden booleans must be distinct")
    return write_row(model, TABLE, {"required": [v.index for v in required],
                                    "forbidden": [v.index for v in forbidden]},
                     {"k": float(len(required))}, label=label, provenance=provenance,
                     meta={**(meta or {}), "rule": TABLE.rule, "row": "1 of 1"})
