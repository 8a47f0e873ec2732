"""Build a formulation whose every row has a reworded provenance (no equation number left):
what explain, audit and diagnose report by equation must not change."""

from __future__ import annotations

from typing import Any

import pytest

from milp.model import Model
from multicopter.formulation import Formulation, Spec, build

REWORDED = "reworded: the words of this row were changed"


def reworded_build(monkeypatch: pytest.MonkeyPatch, catalog: Any, assumptions: Any,
                   spec: Spec) -> Formulation:
    """:func:`multicopter.formulation.build` with every provenance replaced by
    :data:`REWORDED` as the rows are written."""
    add_row, add_rows, add_rule_rows = Model.add_row, Model.add_rows, Model.add_rule_rows

    def one(self, expr, sense, rhs=0.0, *, label, provenance="", meta=None):
        return add_row(self, expr, sense, rhs, label=label, provenance=REWORDED, meta=meta)

    def many(self, cols, vals, lower, upper, *, labels, provenances, metas, positions=None):
        return add_rows(self, cols, vals, lower, upper, labels=labels,
                        provenances=[REWORDED] * len(labels), metas=metas, positions=positions)

    def items(self, rules, labels, counts, provenances, metas, rows):
        return add_rule_rows(self, rules, labels, counts, [REWORDED] * len(labels), metas, rows)

    with monkeypatch.context() as patch:
        patch.setattr(Model, "add_row", one)
        patch.setattr(Model, "add_rows", many)
        patch.setattr(Model, "add_rule_rows", items)
        form = build(catalog, assumptions, spec)
    assert {r.provenance.split(";")[0] for r in form.model.rows()} == {REWORDED}
    return form
