"""stroke.judged: loaded in the co-design (issue 23, Deliver 5): the cam's
loads jet written on its Fourier coefficients against the loads stage's cam
roller (forward simulator, Fourier fits), and the co-design NLP's loaded rows
against the loads stage's own periodic state of its warm cam."""

import casadi as ca
import numpy as np
import pytest

from optdesign.cam.closure import coefficients
from optdesign.design.constraints import kinematic_twin
from optdesign.geometry.support import FourierSupport
from optdesign.loads.cam_term import cam_jet_rows, left_jet_function, taut_start
from optdesign.loads.rollers import CamRoller
from optdesign.pipeline.stages import with_settings
from optdesign.problem import load_problem
from tests.codesign.conftest import ROBUST
from tests.conftest import PROBLEMS

# a cam that is not a circle: ROBUST's r1 with small second and third harmonics (convex: h + h'' > 0.9 r1)
CAM = FourierSupport(np.array([ROBUST.r1, 0.0, 0.012, -0.006]), np.array([0.0, 0.0, 0.008, 0.004]))


def test_cam_jet_against_the_cam_roller(monkeypatch):
    """Every JET row of the symbolic cam (both rollers, their alpha-derivatives,
    the offsets and r3) at the 40 nodes and midpoints against rollers.CamRoller's.
    Its a and b are central differences in theta: at its own 0.01 rad they are
    within 1.1e-4 (relative) of the exact jet, at 0.001 rad within 1e-5 (the
    error falls as the step squared). The right roller comes from the left one
    turned by pi at alpha + pi."""
    from optdesign.loads import rollers

    monkeypatch.setattr(rollers, "DTHETA", 1e-3)
    r = CamRoller(CAM, ROBUST, ROBUST.L)
    angles, Y = taut_start(CAM, ROBUST, 40)
    left = left_jet_function(CAM.order).map(Y.shape[1])(Y, angles.reshape(1, -1), coefficients(CAM),
                                                         [ROBUST.r0, ROBUST.r3, ROBUST.d, ROBUST.L])
    rows = np.asarray(cam_jet_rows(left, (r.theta0["left"], r.theta0["right"]), ROBUST.r3))
    ref = r.jet_values(angles[:80])
    scale = np.maximum(np.max(np.abs(ref), axis=1), 1e-3)
    err = np.max(np.abs(rows - ref), axis=1) / scale
    exact = [0, 1, 6, 7, 8, 9]  # theta_t, its derivative and the pulls: no difference quotient behind them
    assert np.all(err[exact] < 1e-9) and np.all(err[[10 + i for i in exact]] < 1e-9), err
    assert np.all(err < 1e-5), err
    assert np.max(np.abs(rows[2:6] - ref[2:6])) > 1e-10  # a, b really are the roller's difference quotients there


@pytest.fixture
def flight_10hz():
    p = load_problem(PROBLEMS / "ye2023-flight.yaml", {})
    p = with_settings(p, loads={"points": [{"frequency_hz": 10.0}]})
    return p.model_copy(update={"robust": p.robust.model_copy(update={"nodes": 48})})


def test_codesign_nlp_carries_the_loaded_stroke(flight_10hz):
    """Under stroke.judged: loaded the co-design NLP holds a named loaded_stroke
    row per point, and its periodic collocation on the cam's symbolic jets closes
    at the loads stage's periodic state of the warm cam (the same transcription,
    the same model) once its assembly (the pair sums' centre at its 48 nodes,
    2.5e-4 rad from the roller's) is the loads stage's: within 1e-4, and 10^3
    times that with the right roller moved by 0.01 rad more."""
    from optdesign.codesign import nlp as codesign_nlp

    nl = codesign_nlp.build(kinematic_twin(flight_10hz), ROBUST, CAM, loaded=flight_10hz)
    names = [c.name for c in nl.opti.named]
    assert "loaded_stroke at 10 Hz" in names and "loaded_closure" in names and "loaded_jet" in names
    assert len(nl.loaded) == 1 and nl.loaded[0]["name"] == "10 Hz"
    at = nl.opti.initial()

    def worst(name, shift=0.0):
        expr = next(c for c in nl.opti.named if c.name == name).expr
        expr = ca.graph_substitute(expr, [nl.offset], [nl.offset + shift]) if shift else expr
        return float(np.max(np.abs(np.asarray(nl.opti.debug.value(expr, at)))))

    r = CamRoller(CAM, ROBUST, ROBUST.L)
    onto = r.theta0["right"] + r.theta0["left"] - np.pi - float(nl.opti.debug.value(nl.offset, at))
    assert 0.0 < abs(onto) < 1e-3
    assert worst("loaded_closure") < 1e-9
    gap = worst("loaded_collocation_0", onto)
    assert gap < 1e-4, gap
    assert worst("loaded_collocation_0", onto + 0.01) > 1e3 * gap


@pytest.mark.parametrize("band, rows", [("judged", False), ("held", True)])
def test_robust_loaded_band_says_whether_the_nlp_carries_the_loaded_rows(monkeypatch, band, rows):
    """robust.loaded_band: judged (the default: minutes of IPOPT saved) builds the
    co-design NLP on the kinematic twin alone; held gives it the loaded problem."""
    from optdesign.codesign import run

    flight = with_settings(load_problem(PROBLEMS / "ye2023-flight.yaml"), robust={"loaded_band": band})
    seen = {}

    class Stop(Exception):
        pass

    def solve(problem, warm, profile, samples=None, loaded=None):
        seen["loaded"] = loaded
        raise Stop

    monkeypatch.setattr(run, "_solve_nlp", solve)
    monkeypatch.setattr(run, "_judged_route", lambda *a, **k: None)
    with pytest.raises(Stop):
        run.codesign(flight, lambda which: (ROBUST, CAM), samples=10, article=False)
    assert (seen["loaded"] is not None) is rows


def test_a_route_whose_cam_misses_the_loaded_band_is_not_kept(monkeypatch):
    """Under stroke.judged: loaded a co-design route the Monte Carlo prefers is kept
    only if the loads stage puts its loaded stroke in the band at every point."""
    from types import SimpleNamespace

    from optdesign.codesign import run

    flight = load_problem(PROBLEMS / "ye2023-flight.yaml")  # 160 +- 1 deg
    record = [{"point": "9.5 Hz", "stroke_loaded_deg": 160.4}, {"point": "10 Hz", "stroke_loaded_deg": 161.3}]
    monkeypatch.setattr(run, "loaded_record", lambda *a, **k: record)
    route = SimpleNamespace(design=ROBUST, profile=CAM)
    info = {}
    assert not run._in_band(flight, run._loaded_of(flight, route), info)
    assert info["loaded_band_missed"]["point"] == "10 Hz"
    assert info["loaded_band_missed"]["by_deg"] == pytest.approx(0.3)
    record[1]["stroke_loaded_deg"] = 160.9
    assert run._in_band(flight, run._loaded_of(flight, route), {}) and run._in_band(None, None, {})
