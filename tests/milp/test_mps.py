"""MPS reading and writing: conventions checked against HiGHS, errors, round trips, MIPLIB 3."""

from __future__ import annotations

import gzip
import math
import os
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

from milp import Kind, LinExpr, Model, ModelError, MpsFormatError
from milp.mps import MpsWarning, format_mps, parse_mps, read_mps, write_mps

highspy = pytest.importorskip("highspy")

INF = math.inf
PROJECT_ROOT = Path(__file__).resolve().parents[2]


def miplib3_folder() -> Path:
    env = os.environ.get("MIPLIB3_DIR")
    return Path(env) if env else PROJECT_ROOT.parent / "shared" / "miplib3"


def miplib3_dir() -> Path | None:
    folder = miplib3_folder()
    return folder if folder.is_dir() else None


# ----------------------------------------------------------------------------
# HiGHS as the reference reader
# ----------------------------------------------------------------------------


def highs_lp(path: Path):
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    status = h.readModel(str(path))
    assert status != highspy.HighsStatus.kError, f"HiGHS cannot read {path}"
    return h.getLp(), h.getModel().hessian_


def highs_arrays(path: Path) -> dict:
    lp, hessian = highs_lp(path)
    a = lp.a_matrix_
    shape = (lp.num_row_, lp.num_col_)
    A = sp.csc_matrix((np.array(a.value_), np.array(a.index_), np.array(a.start_)), shape=shape)
    A.eliminate_zeros()
    integrality = np.array([int(v) for v in lp.integrality_] or np.zeros(lp.num_col_), int)
    P = None
    if hessian.dim_:
        tri = sp.csc_matrix(
            (np.array(hessian.value_), np.array(hessian.index_), np.array(hessian.start_)),
            shape=(hessian.dim_, hessian.dim_),
        )
        P = (tri + sp.triu(tri.T, k=1)).tocsr()  # HiGHS keeps the lower triangle of P
        P.eliminate_zeros()
    return {
        "A": A.tocsr(),
        "col_lower": np.array(lp.col_lower_),
        "col_upper": np.array(lp.col_upper_),
        "row_lower": np.array(lp.row_lower_),
        "row_upper": np.array(lp.row_upper_),
        "c": np.array(lp.col_cost_),
        "c0": lp.offset_,
        "integrality": integrality,
        "maximize": lp.sense_ == highspy.ObjSense.kMaximize,
        "col_names": list(lp.col_names_),
        "row_names": list(lp.row_names_),
        "P": P,
    }


def assert_same_as_highs(model: Model, path: Path) -> None:
    """Our reading of ``path`` equals HiGHS's (free rows aside, which HiGHS drops)."""
    mf = model.matrix()
    h = highs_arrays(path)
    keep = ~(np.isinf(mf.row_lower) & np.isinf(mf.row_upper))
    assert mf.A[keep].shape == h["A"].shape
    assert (mf.A[keep] != h["A"]).nnz == 0
    np.testing.assert_array_equal(mf.row_lower[keep], h["row_lower"])
    np.testing.assert_array_equal(mf.row_upper[keep], h["row_upper"])
    np.testing.assert_array_equal(mf.col_lower, h["col_lower"])
    np.testing.assert_array_equal(mf.col_upper, h["col_upper"])
    np.testing.assert_array_equal(mf.integrality, h["integrality"])
    np.testing.assert_array_equal(mf.c, h["c"])
    assert mf.c0 == h["c0"]
    assert mf.maximize == h["maximize"]
    assert mf.col_names == h["col_names"]
    assert [r for r, k in zip(mf.row_names, keep, strict=True) if k] == h["row_names"]
    if mf.Q is None:
        assert h["P"] is None or h["P"].nnz == 0
    else:
        assert h["P"] is not None
        np.testing.assert_array_equal((2 * mf.Q).toarray(), h["P"].toarray())


def read_text(tmp_path: Path, text: str, name: str = "t.mps", **kw) -> tuple[Model, Path]:
    path = tmp_path / name
    path.write_text(text)
    return read_mps(path, **kw), path


# ----------------------------------------------------------------------------
# Conventions, each compared with HiGHS on the same file
# ----------------------------------------------------------------------------

CONVENTIONS = """\
* every row type, ranges of every sign, RHS on the objective, integer defaults
NAME conventions
ROWS
 N obj
 L c1
 G c2
 E c3
 E c4
 E c5
 G c6
COLUMNS
    MARKER  'MARKER'  'INTORG'
    i1  obj  1  c1  1
    i2  obj  2  c1  1
    i3  obj  3  c2  1
    i4  obj  4  c2  1
    i5  obj  5  c2  1
    MARKER  'MARKER'  'INTEND'
    x1  obj  -1  c3  1
    x1  c4  1  c5  1
    x2  obj  1.5  c3  1
    x3  c6  2.5  c1  1
RHS
    rhs  obj  7  c1  4
    rhs  c2  1  c3  2
    rhs  c4  3  c5  -1
RANGES
    rng  c3  5  c4  -5
    rng  c1  2  c2  -3
    rng  c5  0  c6  4
BOUNDS
 UP bnd i2 5
 LO bnd i3 2
 MI bnd i4
 PL bnd i5
 UP bnd x2 1e30
 LO bnd x3 -1e25
ENDATA
"""


def test_conventions_match_highs(tmp_path):
    model, path = read_text(tmp_path, CONVENTIONS)
    assert_same_as_highs(model, path)
    mf = model.matrix()
    # RHS on the objective row is minus the constant.
    assert mf.c0 == -7.0
    # Ranges: L [rhs-|R|, rhs], G [rhs, rhs+|R|], E by the sign of R.
    rows = {r.label: (r.lower, r.upper) for r in model.rows()}
    assert rows == {
        "c1": (2.0, 4.0),
        "c2": (1.0, 4.0),
        "c3": (2.0, 7.0),
        "c4": (-2.0, 3.0),
        "c5": (-1.0, -1.0),
        "c6": (0.0, 4.0),
    }
    # An integer without any bound is binary; with any bound its upper default is +inf.
    cols = {c.name: (c.lower, c.upper, c.kind) for c in model.columns()}
    assert cols["i1"] == (0.0, 1.0, Kind.BINARY)
    assert cols["i2"] == (0.0, 5.0, Kind.INTEGER)
    assert cols["i3"] == (2.0, INF, Kind.INTEGER)
    assert cols["i4"] == (-INF, INF, Kind.INTEGER)
    assert cols["i5"] == (0.0, INF, Kind.INTEGER)
    # |value| >= 1e20 is infinite.
    assert cols["x2"][:2] == (0.0, INF)
    assert cols["x3"][:2] == (-INF, INF)


BOUND_TYPES = """\
NAME bounds
OBJSENSE
    MAX
ROWS
 N obj
 L c1
COLUMNS
    x1  obj  1  c1  1
    x2  obj  2  c1  1
    x3  c1  1
    x4  c1  1
    x5  c1  1
    x6  c1  1
    x7  c1  1
    x8  c1  1
    x9  c1  1
RHS
    rhs  c1  4
BOUNDS
 MI bnd x1
 BV bnd x2
 LI bnd x3 -2
 UI bnd x4 7
 FR bnd x5
 PL bnd x6
 FX bnd x7 3.5
 UP bnd x8 6
 LO bnd x9 -1
 UP bnd x9 1
QUADOBJ
    x1 x1 2
    x2 x1 3
    x3 x3 4
ENDATA
"""


def test_every_bound_type_and_quadobj_match_highs(tmp_path):
    model, path = read_text(tmp_path, BOUND_TYPES)
    assert_same_as_highs(model, path)
    cols = {c.name: (c.lower, c.upper, c.kind) for c in model.columns()}
    assert cols == {
        "x1": (-INF, INF, Kind.CONTINUOUS),
        "x2": (0.0, 1.0, Kind.BINARY),
        "x3": (-2.0, INF, Kind.INTEGER),
        "x4": (0.0, 7.0, Kind.INTEGER),
        "x5": (-INF, INF, Kind.CONTINUOUS),
        "x6": (0.0, INF, Kind.CONTINUOUS),
        "x7": (3.5, 3.5, Kind.CONTINUOUS),
        "x8": (0.0, 6.0, Kind.CONTINUOUS),
        "x9": (-1.0, 1.0, Kind.CONTINUOUS),
    }
    assert model.maximize


def test_quadobj_half_convention(tmp_path):
    """QUADOBJ means ½ xᵀPx: the model's xᵀQx must give the same value at any point."""
    model, _ = read_text(tmp_path, BOUND_TYPES)
    P = np.zeros((9, 9))
    P[0, 0], P[1, 0], P[0, 1], P[2, 2] = 2, 3, 3, 4
    g = np.array([1, 2, 0, 0, 0, 0, 0, 0, 0.0])
    rng = np.random.default_rng(0)
    for _ in range(5):
        x = rng.normal(size=9)
        assert model.objective_value(x) == pytest.approx(0.5 * x @ P @ x + g @ x, rel=1e-14)


def test_qmatrix_equals_quadobj(tmp_path):
    qmatrix = BOUND_TYPES.replace(
        "QUADOBJ\n    x1 x1 2\n    x2 x1 3\n",
        "QMATRIX\n    x1 x1 2\n    x2 x1 3\n    x1 x2 3\n",
    )
    a, path = read_text(tmp_path, qmatrix)
    b = parse_mps(BOUND_TYPES)
    assert (a.matrix().Q != b.matrix().Q).nnz == 0
    assert_same_as_highs(a, path)


def test_qmatrix_must_be_symmetric():
    bad = BOUND_TYPES.replace("QUADOBJ\n    x1 x1 2\n    x2 x1 3\n", "QMATRIX\n    x2 x1 3\n")
    with pytest.raises(MpsFormatError, match="not symmetric"):
        parse_mps(bad)


def test_quadobj_entry_and_mirror_is_a_duplicate():
    bad = BOUND_TYPES.replace("    x3 x3 4\n", "    x1 x2 3\n")
    with pytest.raises(MpsFormatError, match=r"<string>:\d+: duplicate QUADOBJ"):
        parse_mps(bad)


@pytest.mark.parametrize(
    "header",
    [
        "OBJSENSE\n    MAX",
        "OBJSENSE\n    MAXIMIZE",
        "OBJSENSE\n  MAXIMISE",
        "OBJSENSE MAX",
        "OBJSENSE    MAXIMIZE",  # HiGHS 1.16 minimises this one silently; we do not
        "OBJSENSE MAXIMISE",
    ],
)
def test_objsense_forms(header):
    text = BOUND_TYPES.replace("OBJSENSE\n    MAX", header)
    assert parse_mps(text).maximize


@pytest.mark.parametrize("header", ["OBJSENSE\n    MIN", "OBJSENSE MINIMIZE", ""])
def test_objsense_min(header):
    assert not parse_mps(BOUND_TYPES.replace("OBJSENSE\n    MAX", header)).maximize


def test_negative_upper_bound_with_default_lower_follows_classic_rule():
    text = CONVENTIONS.replace(" UP bnd x2 1e30", " UP bnd x2 -4")
    with pytest.warns(MpsWarning, match="lower bound set to -inf"):
        model = parse_mps(text)
    assert model.bounds("x2") == (-INF, -4.0)


def test_negative_upper_bound_after_explicit_lower_is_an_error():
    text = CONVENTIONS.replace(" UP bnd x2 1e30", " LO bnd x2 0\n UP bnd x2 -4")
    with pytest.raises(MpsFormatError, match=r"<string>:\d+: column 'x2': lower bound 0 above"):
        parse_mps(text)


def test_free_rows_are_kept_and_objname_selects_the_objective(tmp_path):
    text = """\
NAME freerows
ROWS
 N cost
 N other
 L c1
COLUMNS
    x  cost  1  other  5
    x  c1  1
RHS
    rhs  c1  2
ENDATA
"""
    model, path = read_text(tmp_path, text)
    assert model.row_labels == ["other", "c1"]
    assert model.row("other").sense == "free"
    assert model.row("other").coefficients == {0: 5.0}
    assert_same_as_highs(model, path)  # HiGHS drops the free row; the rest agrees
    chosen = parse_mps(text.replace("ROWS", "OBJNAME other\nROWS"))
    assert chosen.row_labels == ["cost", "c1"]
    assert chosen.matrix().c.tolist() == [5.0]


def test_second_rhs_set_is_ignored_with_a_warning():
    text = CONVENTIONS.replace(
        "    rhs  c4  3  c5  -1\n", "    rhs  c4  3  c5  -1\n    rhs2  c4  9\n"
    )
    with pytest.warns(MpsWarning, match="RHS set 'rhs2' ignored"):
        model = parse_mps(text)
    assert model.row("c4").upper == 3.0


# ----------------------------------------------------------------------------
# Fixed format
# ----------------------------------------------------------------------------

FIXED = """\
NAME          FIXEDEX
ROWS
 N  COST
 L  LIM 1
 G  LIM 2
COLUMNS
    MARKER                 'MARKER'                 'INTORG'
    X ONE     COST               1.5   LIM 1                1
    X ONE     LIM 2                1
    MARKER                 'MARKER'                 'INTEND'
    Y         COST                -2   LIM 1                1
RHS
    RHS       LIM 1                4   LIM 2                1
BOUNDS
 UP BND       X ONE                3
 UP BND       Y                  2.5
ENDATA
"""


def test_fixed_format_names_with_spaces(tmp_path):
    with pytest.warns(MpsWarning, match="renamed"):
        model, path = read_text(tmp_path, FIXED, fmt="fixed")
    assert model.column_names == ["X_ONE", "Y"]
    assert model.row_labels == ["LIM_1", "LIM_2"]
    assert model.bounds("X_ONE") == (0.0, 3.0)
    assert model.column("X_ONE").kind is Kind.INTEGER
    assert model.row("LIM_1").upper == 4.0
    np.testing.assert_array_equal(model.matrix().A.toarray(), [[1, 1], [1, 0]])
    with pytest.warns(MpsWarning, match="renamed"):
        auto = parse_mps(FIXED)  # free reading fails, auto falls back to fixed
    assert auto.column_names == model.column_names


def test_renamed_names_stay_unique():
    text = FIXED.replace("    Y         COST", "    X_ONE     COST").replace(
        " UP BND       Y    ", " UP BND       X_ONE"
    )
    with pytest.warns(MpsWarning):
        model = parse_mps(text, fmt="fixed")
    assert model.column_names == ["X_ONE", "X_ONE_2"]  # first come keeps the name


def test_fixed_format_rejects_text_between_fields():
    old = "    Y         COST                -2   LIM 1"
    assert old in FIXED
    bad = FIXED.replace(old, "    Y         COST                 -2  LIM 1")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MpsWarning)
        with pytest.raises(MpsFormatError, match=r"<string>:11: text at column 37"):
            parse_mps(bad, fmt="fixed")


# ----------------------------------------------------------------------------
# Errors: file name and line number
# ----------------------------------------------------------------------------

SMALL = """\
NAME small
ROWS
 N obj
 L c1
COLUMNS
    x  obj  1  c1  1
    y  c1  2
RHS
    rhs  c1  4
BOUNDS
 UP bnd x 3
ENDATA
"""


@pytest.mark.parametrize(
    ("old", "new", "line", "message"),
    [
        ("ROWS\n", "ROWZ\n", 2, "unknown section 'ROWZ'"),
        (" L c1\n", " X c1\n", 4, "unknown row type 'X'"),
        (" L c1\n", " L c1\n L c1\n", 5, "duplicate row 'c1'"),
        ("    y  c1  2\n", "    y  c9  2\n", 7, "column 'y' refers to unknown row 'c9'"),
        ("    y  c1  2\n", "    y  c1  two\n", 7, "bad number 'two'"),
        ("    y  c1  2\n", "    y  c1\n", 7, "COLUMNS line needs"),
        ("    y  c1  2\n", "    y  c1  2\n    x  c1  1\n", 8, "column 'x' appears again"),
        ("    x  obj  1  c1  1\n", "    x  obj  1  obj  1\n", 6, "duplicate entry"),
        ("    rhs  c1  4\n", "    rhs  c7  4\n", 9, "RHS refers to unknown row 'c7'"),
        (" UP bnd x 3\n", " UX bnd x 3\n", 11, "unknown bound type 'UX'"),
        (" UP bnd x 3\n", " UP bnd z 3\n", 11, "bound on unknown column 'z'"),
        (" UP bnd x 3\n", " UP bnd x\n", 11, "UP bound on column 'x' needs a value"),
        (" UP bnd x 3\n", " SC bnd x 3\n", 11, "semi-continuous"),
        (" UP bnd x 3\n", " UP bnd x nan\n", 11, "bad number 'nan'"),
        ("ENDATA\n", "", 11, "no ENDATA"),
        ("ENDATA\n", "SOS\n S1 SOS\nENDATA\n", 12, "section SOS is not supported"),
        ("RHS\n    rhs  c1  4\n", "BOUNDS\n UP bnd y 1\n", 10, "section BOUNDS appears twice"),
        ("ROWS\n", "OBJSENSE\n    UPWARDS\nROWS\n", 3, "OBJSENSE 'UPWARDS'"),
        ("    x  obj  1  c1  1\n", "x  obj  1  c1  1\n", 6, "data lines must start with a space"),
        # issue 24 item 3: an objective lost, infinities pointing the wrong way, oddities
        ("ROWS\n", "OBJNAME\n    cost\nROWS\n", 3, "OBJNAME 'cost' names no N row"),
        ("ROWS\n", "OBJNAME c1\nROWS\n", 2, "(it is an L row)"),
        (" UP bnd x 3\n", " UP bnd x -1e30\n", 11, "infinite upper bound"),
        (" UP bnd x 3\n", " MI bnd x\n UP bnd x -1e30\n", 12, "infinite upper bound"),
        (" UP bnd x 3\n", " LO bnd x 1e30\n", 11, "infinite lower bound"),
        (" UP bnd x 3\n", " LI bnd x 1e21\n", 11, "infinite lower bound"),
        ("    rhs  c1  4\n", "    rhs  c1  -1e30\n", 9, "no activity meets a side of -inf"),
        ("    x  obj  1  c1  1\n", "    M  'MARKER'  'INTORG'\n    x  obj  1  c1  1\n", 9,
         "has no INTEND marker before RHS"),
        ("    rhs  c1  4\n", "    rhs  c1  4  c1\n", 9, "leaves row 'c1' without a value"),
    ],
)
def test_malformed_files_name_file_and_line(tmp_path, old, new, line, message):
    assert old in SMALL
    path = tmp_path / "bad.mps"
    path.write_text(SMALL.replace(old, new, 1))
    with pytest.raises(MpsFormatError) as info:
        read_mps(path, fmt="free")
    err = info.value
    assert err.line == line, str(err)
    assert str(err).startswith(f"{path}:{line}: ")
    assert message in str(err)


def test_an_infinite_side_pointing_away_from_its_row_is_an_error(tmp_path):
    path = tmp_path / "bad.mps"
    path.write_text(SMALL.replace(" L c1\n", " G c1\n").replace("    rhs  c1  4\n",
                                                                   "    rhs  c1  1e30\n"))
    with pytest.raises(MpsFormatError, match=r"bad\.mps:9: RHS 1e30 of the G row 'c1'"):
        read_mps(path, fmt="free")


def test_auto_reports_a_free_format_error(tmp_path):
    path = tmp_path / "bad.mps"
    path.write_text(SMALL.replace("    y  c1  2\n", "    y  c9  2\n"))
    with pytest.raises(MpsFormatError, match=r"bad\.mps:7: column 'y' refers to unknown row 'c9'"):
        read_mps(path)


def test_corrupt_gzip_is_a_format_error(tmp_path):
    path = tmp_path / "t.mps.gz"
    path.write_bytes(gzip.compress(SMALL.encode())[:30])
    with pytest.raises(MpsFormatError, match="cannot decompress"):
        read_mps(path)


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        read_mps(tmp_path / "absent.mps")


# ----------------------------------------------------------------------------
# Writing and round trips
# ----------------------------------------------------------------------------


def assert_same_model(a: Model, b: Model, *, kinds: bool = True, range_ulps: int = 0) -> None:
    """Same arrays, exactly; ``range_ulps`` allows that many ulps on the sides of range rows."""
    ma, mb = a.matrix(), b.matrix()
    assert ma.A.shape == mb.A.shape
    assert (ma.A != mb.A).nnz == 0
    for name in ("c", "col_lower", "col_upper", "integrality"):
        np.testing.assert_array_equal(getattr(ma, name), getattr(mb, name), err_msg=name)
    ranged = np.isfinite(ma.row_lower) & np.isfinite(ma.row_upper) & (ma.row_lower < ma.row_upper)
    for name in ("row_lower", "row_upper"):
        va, vb = getattr(ma, name), getattr(mb, name)
        np.testing.assert_array_equal(va[~ranged], vb[~ranged], err_msg=name)
        np.testing.assert_array_max_ulp(va[ranged], vb[ranged], maxulp=max(range_ulps, 0))
    assert ma.c0 == mb.c0
    assert ma.maximize == mb.maximize
    assert ma.col_names == mb.col_names
    assert ma.row_names == mb.row_names
    if ma.Q is None:
        assert mb.Q is None
    else:
        assert mb.Q is not None and (ma.Q != mb.Q).nnz == 0
    if kinds:
        assert [c.kind for c in a.columns()] == [c.kind for c in b.columns()]


def showcase(rng_sides: tuple[float, float] = (0.1, 0.3)) -> Model:
    """Every row type, ranges, every bound shape, kinds, a constant, Q, maximised.

    ``rng_sides`` default (0.1, 0.3) has no short exact range (0.3 - 0.1 is
    0.19999999999999998), which free format must still reproduce exactly.
    """
    m = Model("showcase")
    x = m.add_column("x", 0, 10, description="a length [m]", group="x..y")
    y = m.add_column("y", -3, 4, kind="integer", description="a count, δ₁₂ style", group="x..y")
    z = m.add_column("z", -INF, INF)
    d = m.add_binary("d", description="switch")
    k = m.add_column("k", 0, INF, kind="integer")
    f = m.add_column("f", 2, 2)
    w = m.add_column("w", -INF, -1.5)
    v = m.add_column("v", 1.25, INF)
    u = m.add_column("u", -2, INF, kind="integer")
    t = m.add_column("t", -INF, 5, kind="integer")
    m.add_column("idle", 0, 1)
    m.add_row(x - 10 * d, "<=", 0, label="x_off", provenance="rule 1, row 3 of 4")
    m.add_row(x + y + z, "==", 1.5, label="eq", provenance="eq. 35")
    m.add_range(x + k + 0.1 * f, *rng_sides, label="rng")
    m.add_range(w + v + u + t, -7.25, 1e3, label="rng2")
    m.add_row(z - k, ">=", -7, label="ge")
    m.set_objective(2 * x - y + 0.3 * w + 3, "maximize", quadratic={(0, 0): -1.0, (0, 1): 0.5})
    return m


@pytest.mark.parametrize("fmt", ["free", "fixed"])
@pytest.mark.parametrize("suffix", [".mps", ".mps.gz"])
def test_round_trip_showcase(tmp_path, fmt, suffix):
    # Fixed format holds 12 characters per number: 0.19999999999999998 does not fit.
    model = showcase() if fmt == "free" else showcase((0.125, 0.5))
    path = tmp_path / f"showcase{suffix}"
    write_mps(model, path, fmt=fmt)
    if suffix.endswith(".gz"):
        assert path.read_bytes()[:2] == b"\x1f\x8b"
    back = read_mps(path, fmt=fmt)
    assert_same_model(model, back)
    assert [c.description for c in back.columns()] == [c.description for c in model.columns()]
    assert [c.group for c in back.columns()] == [c.group for c in model.columns()]
    assert [r.provenance for r in back.rows()] == [r.provenance for r in model.rows()]
    assert_same_as_highs(back, path)


def test_written_file_explains_itself():
    text = format_mps(showcase())
    lines = text.splitlines()
    assert "*   x: a length [m]" in lines
    assert "*   x_off: rule 1, row 3 of 4" in lines
    assert lines.index("*   x_off: rule 1, row 3 of 4") < lines.index("ROWS")
    assert lines.index("*   x: a length [m]") < lines.index("COLUMNS")


def test_objective_name_avoids_a_row_called_obj():
    m = Model("clash")
    x = m.add_column("x", 0, 1)
    m.add_row(x, "<=", 1, label="obj")
    m.set_objective(x + 1)
    back = parse_mps(format_mps(m))
    assert_same_model(m, back)


def test_fixed_format_limits():
    m = Model("long")
    m.add_column("a_very_long_name", 0, 1)
    with pytest.raises(ModelError, match="fixed MPS allows 8"):
        format_mps(m, fmt="fixed")
    m = Model("digits")
    x = m.add_column("x", 0, 1)
    m.set_objective(x * (1 / 3))
    with pytest.warns(MpsWarning, match="1 numbers rounded"):
        text = format_mps(m, fmt="fixed")
    assert "    x         obj       .33333333333" in text  # 11 decimals in 12 characters
    assert abs(parse_mps(text).matrix().c[0] - 1 / 3) <= 0.5e-11
    assert format_mps(parse_mps(format_mps(m)), fmt="free") == format_mps(m)


# -- random models (hypothesis) -------------------------------------------------

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False, allow_subnormal=False)
short = st.integers(-9999, 9999).map(lambda k: k / 8)  # exact in 12 characters
# HiGHS drops matrix entries with |a| <= 1e-9 (its small_matrix_value); this reader keeps them.
moderate = st.one_of(st.just(0.0), st.floats(1e-6, 1e6), st.floats(-1e6, -1e-6))
bound_shapes = st.sampled_from(["default", "free", "mi", "up", "lo", "both", "fixed"])


@st.composite
def random_models(draw, numbers=finite):
    n = draw(st.integers(1, 6))
    m = draw(st.integers(0, 5))
    model = Model("random")
    for j in range(n):
        kind = draw(st.sampled_from(list(Kind)))
        shape = draw(bound_shapes)
        a, b = sorted([draw(numbers), draw(numbers)])
        lo, hi = {
            "default": (0.0, INF),
            "free": (-INF, INF),
            "mi": (-INF, b),
            "up": (0.0, abs(b)),
            "lo": (a, INF),
            "both": (a, b),
            "fixed": (a, a),
        }[shape]
        if kind is Kind.BINARY:
            lo, hi = 0.0, 1.0
        model.add_column(f"c{j}", lo, hi, kind)
    for i in range(m):
        cols = draw(st.lists(st.integers(0, n - 1), unique=True, max_size=n))
        terms = {j: draw(numbers.filter(bool)) for j in cols}
        sense = draw(st.sampled_from(["<=", ">=", "==", "range", "free"]))
        a, b = sorted([draw(numbers), draw(numbers)])
        lo, hi = {
            "<=": (-INF, b),
            ">=": (a, INF),
            "==": (a, a),
            "range": (a, b),
            "free": (-INF, INF),
        }[sense]
        model.add_range(LinExpr(terms), lo, hi, label=f"r{i}")
    g = {j: draw(numbers) for j in range(n) if draw(st.booleans())}
    quadratic = None
    if draw(st.booleans()):
        quadratic = {(draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1))): draw(numbers)}
    model.set_objective(
        LinExpr(g, draw(numbers)),
        draw(st.sampled_from(["minimize", "maximize"])),
        quadratic=quadratic,
    )
    return model


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_models())
def test_round_trip_random_free(model):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MpsWarning)
        text = format_mps(model, fmt="free")
    inexact = [w for w in caught if "cannot be written exactly" in str(w.message)]
    assert len(caught) == len(inexact)  # nothing else is ever rounded in free format
    back = parse_mps(text, fmt="free")
    assert_same_model(model, back, range_ulps=2 if inexact else 0)


def test_range_row_without_exact_encoding_warns_and_stays_within_2_ulps():
    m = Model("ulp")
    x = m.add_column("x", 0, 1)
    lo, hi = -488509.0, 560067.3424716162  # found by hypothesis: no R gives lo + R == hi
    m.add_range(x, lo, hi, label="r")
    with pytest.warns(MpsWarning, match="1 range rows"):
        text = format_mps(m)
    back = parse_mps(text).row("r")
    assert back.lower == lo  # the side of smaller magnitude is exact
    np.testing.assert_array_max_ulp(back.upper, hi, maxulp=2)


def test_writer_warnings_point_at_the_caller():
    # The line a warning names is the caller's (of format_mps), not one inside milp.mps.
    m = Model("where")
    x = m.add_column("x", 0, 1)
    m.add_range(x, -488509.0, 560067.3424716162, label="r")  # no exact R
    m.set_objective(x * (1 / 3))  # rounded in fixed format
    for fmt, count in (("free", 1), ("fixed", 2)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", MpsWarning)
            format_mps(m, fmt=fmt)
        assert len(caught) == count
        assert all(w.filename == __file__ for w in caught), [w.filename for w in caught]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_models(numbers=short))
def test_round_trip_random_fixed(model):
    with warnings.catch_warnings():
        warnings.simplefilter("error", MpsWarning)  # no number may be rounded here
        text = format_mps(model, fmt="fixed")
    assert_same_model(model, parse_mps(text, fmt="fixed"))
    assert_same_model(model, parse_mps(text))  # auto reads fixed files written by us


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_models(numbers=moderate))
def test_random_models_read_the_same_in_highs(model):
    """Written models read back by HiGHS: the writer speaks HiGHS's dialect."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "r.mps"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MpsWarning)  # the free round trip test checks them
            write_mps(model, path)
        note(path.read_text())
        assert_same_as_highs(read_mps(path), path)


# ----------------------------------------------------------------------------
# MIPLIB 3: every instance reads as HiGHS reads it
# ----------------------------------------------------------------------------


@pytest.mark.skipif(
    miplib3_dir() is None,
    reason=f"MIPLIB 3 folder {miplib3_folder()} not found (it is ../shared/miplib3 from the "
    "project root, or the folder named by MIPLIB3_DIR)",
)
@pytest.mark.parametrize("fmt", ["auto", "fixed"])
def test_miplib3_matches_highs(fmt):
    folder = miplib3_dir()
    assert folder is not None
    files = sorted(folder.glob("*.mps.gz"))
    assert len(files) == 36
    for path in files:
        with warnings.catch_warnings():
            warnings.simplefilter("error", MpsWarning)  # no convention needed beyond HiGHS's
            model = read_mps(path, fmt=fmt)
        assert_same_as_highs(model, path)
