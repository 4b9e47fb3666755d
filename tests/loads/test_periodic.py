"""The periodic steady state: its judge, energy, symmetry and derivatives."""

import casadi as ca
import numpy as np
import pytest
from numpy.testing import assert_allclose

from optdesign.loads.model import FIELDS, JET, MOTOR_FIELDS, OUTPUTS, as_vector, jets, loads_node_function
from optdesign.loads.periodic import collocation, integrate, judge


@pytest.fixture(scope="module", params=["frequency", "voltage"])
def solved(request, circle, model):
    m = model.with_(drive=request.param, voltage=2.0)
    p = collocation(circle, m, 360)
    return m, p, judge(circle, m, p, 3)


def test_collocation_agrees_with_solve_ivp(solved):
    """The issue's targets: 0.1 deg of beta and 1 % of peak tension (measured
    ~0.001 deg and 0.02 %: the targets are far above the error)."""
    m, p, j = solved
    assert p.success
    assert j.beta_error_deg < 0.1
    assert j.tension_error < 0.01


def test_crank_work_is_the_dissipated_energy(solved):
    """Over a turn, crank work = dissipated + change of stored energy, to 1e-6
    relative; on the periodic state that change is small."""
    m, p, j = solved
    assert abs(j.work - j.dissipated - j.energy_change) < 1e-6 * abs(j.work)
    assert j.dissipated > 0
    assert abs(j.energy_change) < 1e-3 * j.dissipated


def test_without_losses_and_air_the_crank_does_no_work(circle, model):
    """Lossless with inertia: the crank's work over a turn is only the change
    of the stored energy (1e-6 of the energy it moves); zero once periodic."""
    m = model.lossless()
    p = collocation(circle, m, 360)
    res, f = integrate(circle, m, p.x[:, 0], 1)
    n = p.x.shape[0]
    work = res.y[n, -1]
    e = lambda y: float(f(y[0], y[1][:n])[OUTPUTS.index("energy"), 0])  # noqa: E731
    dE = e((2 * np.pi, res.y[:, -1])) - e((0.0, res.y[:, 0]))
    moved = np.max(res.y[n]) - np.min(res.y[n])
    assert moved > 1.0  # mJ moved back and forth within the turn
    assert abs(work - dE) < 1e-6 * moved
    assert abs(res.y[n + 1, -1]) < 1e-12  # nothing dissipated
    assert abs(work) < 1e-3 * moved  # and the collocation's state is periodic


def test_point_symmetry_tensions_shift_by_half_a_turn(solved):
    m, p, j = solved
    half = j.alpha.size // 2
    T_l, T_r = j.series("T_left"), j.series("T_right")
    assert_allclose(np.roll(T_r, -half), T_l, rtol=0, atol=2e-3 * T_l.max())


def test_nlp_derivatives_match_finite_differences(circle, model):
    """The node function's CasADi Jacobian (what IPOPT gets) against central differences."""
    rng = np.random.default_rng(1)
    for drive, x in (("frequency", [0.3, 40.0]), ("voltage", [0.3, 40.0, 60.0])):
        f = loads_node_function(drive)
        jet = np.asarray(jets(circle, np.array([1.1])))[:, 0]
        P = np.asarray(as_vector(model.with_(drive=drive)), float)
        xs, js, Ps = ca.SX.sym("x", len(x)), ca.SX.sym("j", JET), ca.SX.sym("P", len(FIELDS) + len(MOTOR_FIELDS))
        J = ca.Function("J", [xs, js, Ps], [ca.jacobian(f(xs, js, Ps)[0], xs)])
        x = np.array(x) * (1 + 0.1 * rng.standard_normal(len(x)))
        exact = np.asarray(J(x, jet, P))
        fd = np.zeros_like(exact)
        for i in range(len(x)):
            h = 1e-6 * max(abs(x[i]), 1.0)
            e = np.zeros(len(x))
            e[i] = h
            fd[:, i] = (np.asarray(f(x + e, jet, P)[0]) - np.asarray(f(x - e, jet, P)[0])).ravel() / (2 * h)
        assert_allclose(exact, fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(exact)))


def test_jets_match_the_roller(circle):
    """The NLP's per-node jet is the roller's taut angle and its alpha-derivative."""
    a = np.array([0.7])
    j = np.asarray(jets(circle, a))[:, 0]
    h = 1e-6
    th = lambda x: float(np.asarray(circle.taut(np.array([x]), "left")[0])[0])  # noqa: E731
    assert j[0] == pytest.approx(th(0.7), abs=1e-13)
    assert j[1] == pytest.approx((th(0.7 + h) - th(0.7 - h)) / (2 * h), rel=1e-7)


def test_every_integration_stops_at_the_stated_number_of_evaluations(circle, model, monkeypatch):
    """solve_ivp had no step or time limit: smoothing_um 1e-300 kept loads running past 600 s (issue 27 item 6)."""
    from optdesign import limits
    from optdesign.loads.periodic import warm_start

    monkeypatch.setattr(limits, "ODE_EVALUATIONS", 50)
    x0 = warm_start(circle, model, np.linspace(0, 2 * np.pi, 16, endpoint=False))[:, 0]
    with pytest.raises(RuntimeError, match=r"more than 50 evaluations of the right-hand side \(limits.ODE_EVALUATIONS\)"):
        integrate(circle, model, x0, 1)
