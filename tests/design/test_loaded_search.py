"""The loaded design search on ye2023-flight (issue 23): its optimum holds
160 +- 1 deg loaded at every point as the loads stage judges it (360 nodes,
solve_ivp), with no crank harmonic near the string-wing mode; a band that the
mechanism cannot hold at one point fails naming the point."""

import pytest

from optdesign.design.loaded import judged_points
from optdesign.design.search import search
from optdesign.pipeline.stages import with_settings
from optdesign.problem import load_problem
from tests.conftest import PROBLEMS


@pytest.mark.slow
def test_the_optimum_holds_the_loaded_band_at_every_point(flight_choices):
    """The optimum optimize ships: the best bearing's loaded design search (the session's
    choose(ye2023-flight), which tests/design/test_choices.py checks is that search alone)."""
    _, table = flight_choices
    problem, r = table.best.problem, table.best.result
    assert r.success, r.message
    pts = judged_points(problem, r.design)
    assert len(pts) == 5
    for p in pts:
        assert 159.0 <= p["stroke"] <= 161.0, p
        assert p["stroke"] - p["stroke_kinematic"] > 3.0  # the kinematic stroke alone would miss the band
        assert not p["near_resonance"] and p["judge_beta_deg"] < 0.01
    rows = {row["name"]: row for row in r.constraints}
    assert not any(row["violated"] for row in r.constraints)
    assert rows["loaded_stroke"]["point"] in [p["name"] for p in pts]


@pytest.mark.slow
def test_a_band_no_design_holds_fails_naming_the_point():
    """A 0.2 deg band: the strokes of the five points spread by 1 deg at any design.
    At 30 IPOPT iterations, not the file's 300: the least-violating search does
    not converge at 30, 60 or 300 (the same message: loaded_stroke at 10 Hz, 1.25 k
    at 30 and 60; 23, 31 and 41 CPU-s)."""
    problem = with_settings(load_problem(PROBLEMS / "ye2023-flight.yaml"), stroke={"tolerance_deg": 0.1},
                            solver={"max_iter": 30})
    r = search(problem)
    assert not r.success
    assert "loaded_stroke" in r.message and " at 10 Hz" in r.message, r.message
    # the band it can hold: the points' spread at the kinematic optimum (164.02-164.80 deg with the file's two
    # bearings and keeper strings; 163.80-164.43 without, docs/validation.md)
    assert "a band narrower than 0.786 deg (stroke.tolerance_deg below 0.393) is not held there" in r.message
