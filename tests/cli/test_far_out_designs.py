"""Designs far from any prototype: the model says where it stops being valid,
and no NaN reaches a solver."""

import numpy as np
import pytest

from optdesign.cli import main
from optdesign.model import Design, GeometryError, simulate
from optdesign.model.dimensions import ModelValidityError

TABLE2 = dict(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)


def write(tmp_path, **design):
    f = tmp_path / "p.yaml"
    f.write_text("name: p\ndesign: {" + ", ".join(f"{k}: {v}" for k, v in design.items()) + "}\n"
                 "solver: {starts: 2}\n")
    return f


def test_a_stroke_of_a_full_turn_or_more_is_outside_the_model():
    """r1 = 0.01 mm under r0 = 1.7 mm turns the roller 53 times: the string
    would wrap onto itself on the roller, which the closure model cannot hold."""
    with pytest.raises(ModelValidityError, match="full turn"):
        simulate(Design(**{**TABLE2, "r1": 0.01}), 720)
    assert issubclass(ModelValidityError, GeometryError)
    assert np.degrees(simulate(Design(**TABLE2), 720).stroke_left) < 360


def test_simulate_of_a_roller_that_turns_53_times_exits_2_in_one_line(tmp_path, capsys):
    f = write(tmp_path, **{**TABLE2, "r1": 0.01})  # was exit 0 with a 19126 deg stroke
    assert main(["simulate", str(f), "--points", "720", "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "full turn" in err and "wrap onto itself" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("design", [
    {**TABLE2, "d": 1000, "L": 2034.7},  # the roller 1000 mm out
    {k: v * 1e5 for k, v in TABLE2.items()},  # every length x1e5
], ids=["d1000", "x1e5"])
def test_far_out_baselines_give_no_nan_to_a_solver(tmp_path, capsys, design):
    """Both were a ValueError traceback from cvxpy (NaN in the tolerance LP)."""
    f = write(tmp_path, **design)
    code = main(["optimize", str(f), "-o", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code in (0, 2, 3), err
    assert code == 0 or len(err.strip().splitlines()) == 1, err


def test_a_nan_in_the_tolerance_lp_is_a_numerical_error_naming_the_constraint(ye2023, table2, monkeypatch):
    import optdesign.design.tolerance as tolerance
    from optdesign.errors import NumericalError, SolveFailed

    real = tolerance._margin_function

    def with_nan(*args):
        fn, names = real(*args)
        return (lambda x: [np.where(np.arange(len(names)) == 1, np.nan, 0.0), np.asarray(fn(x)[1])]), names

    monkeypatch.setattr(tolerance, "_margin_function", with_nan)
    with pytest.raises(NumericalError, match="constraint roller_width or its gradient is not finite"):
        tolerance.tolerance_at(ye2023, table2)
    assert issubclass(NumericalError, SolveFailed)  # exit 3


@pytest.mark.parametrize("item, message", [
    ("r0=1e-200", "--set r0: Input should be greater than or equal to 0.000001"),  # was NaN figures, exit 0
    ("r1=1e-320", "--set r1: Input should be greater than or equal to 0.000001"),  # was seven lines of stderr
    ("d=1e200", "--set d: Input should be less than or equal to 1000000000"),  # was 'inf mm short'
])
def test_lengths_beyond_the_stated_limit_are_one_line(tmp_path, capsys, item, message):
    """Found by a hostile user; the limit (limits.DESIGN_LENGTH, 1 nm to 1000 km)
    is where the lengths' squares neither underflow nor overflow."""
    f = write(tmp_path, **TABLE2)
    assert main(["simulate", str(f), "--set", item, "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()
