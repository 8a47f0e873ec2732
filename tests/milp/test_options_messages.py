"""BnbOptions.validate: each option's message, word for word, and the first bad option wins."""

from __future__ import annotations

import math

import pytest

from milp.bnb.options import BnbOptions

#: (option, a bad value, the message), in the order validate checks the options.
BAD = [
    ("time_limit", -1.0,
     "BnbOptions.time_limit must be a non-negative number of seconds or None, got -1.0"),
    ("time_limit", math.nan,
     "BnbOptions.time_limit must be a non-negative number of seconds or None, got nan"),
    ("node_limit", 2.5, "BnbOptions.node_limit must be a non-negative integer or None, got 2.5"),
    ("node_limit", -1, "BnbOptions.node_limit must be a non-negative integer or None, got -1"),
    ("rel_gap", -0.1, "BnbOptions.rel_gap must be a non-negative number, got -0.1"),
    ("abs_gap", "x", "BnbOptions.abs_gap must be a non-negative number, got 'x'"),
    ("int_tol", 0.5, "BnbOptions.int_tol must be a number in [0, 0.5), got 0.5"),
    ("feas_tol", -1e-9, "BnbOptions.feas_tol must be a number in [0, 0.5), got -1e-09"),
    ("obj_tol", None, "BnbOptions.obj_tol must be a number in [0, 0.5), got None"),
    ("qp_eps", 0.7, "BnbOptions.qp_eps must be a number in [0, 0.5), got 0.7"),
    ("node_selection", "widest", "BnbOptions.node_selection must be one of ('best-bound', "
     "'depth-first', 'hybrid'), got 'widest'"),
    ("branching", "random",
     "BnbOptions.branching must be one of ('most-fractional', 'pseudo-cost'), got 'random'"),
    ("pool_rel_tol", math.inf,
     "BnbOptions.pool_rel_tol must be None or a finite number >= 0, got inf"),
    ("pool_rel_tol", -1.0,
     "BnbOptions.pool_rel_tol must be None or a finite number >= 0, got -1.0"),
    ("backend", "cplex",
     "BnbOptions.backend must be one of ('highspy', 'linprog'), got 'cplex'"),
    ("record_tree", 1, "BnbOptions.record_tree must be True or False, got 1"),
    ("progress_interval", 0.0,
     "BnbOptions.progress_interval must be a positive number of seconds or None, got 0.0"),
    ("progress_interval", math.nan,
     "BnbOptions.progress_interval must be a positive number of seconds or None, got nan"),
]


@pytest.mark.parametrize(("name", "value", "message"), BAD)
def test_each_bad_option_has_its_message(name: str, value: object, message: str) -> None:
    with pytest.raises(ValueError) as caught:
        BnbOptions(**{name: value})  # type: ignore[arg-type]
    assert str(caught.value) == message


@pytest.mark.parametrize("k", range(len(BAD) - 1))
def test_the_first_bad_option_is_named(k: int) -> None:
    (first, v1, message), (second, v2, _) = BAD[k], BAD[k + 1]
    if first == second:
        return
    with pytest.raises(ValueError) as caught:
        BnbOptions(**{first: v1, second: v2})  # type: ignore[arg-type]
    assert str(caught.value) == message


def test_good_edges_are_accepted() -> None:
    BnbOptions(time_limit=0.0, node_limit=0, rel_gap=0, abs_gap=0.0, int_tol=0.0,
               pool_rel_tol=0.0, progress_interval=None, record_tree=True)


def test_a_time_limit_that_is_not_a_number_is_a_type_error() -> None:
    with pytest.raises(TypeError):
        BnbOptions(time_limit="10")  # type: ignore[arg-type]
