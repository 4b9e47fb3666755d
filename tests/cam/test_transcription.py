"""The transcription, checked against manufactured solutions."""

import numpy as np
import pytest

from optdesign.cam.simulate import simulate_cam, solve_taut
from optdesign.cam.transcription import CamSpec, synthesise
from optdesign.geometry.support import FourierSupport, fit_support
from optdesign.model import Design


def ellipse(a=1.3, b=1.12):
    t = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    return fit_support(a * np.cos(t), b * np.sin(t), 60)


def contact_curve(profile, design, alpha):
    """Where the external strand touches the profile, in the world, and the
    roller angle: what the string sees of a profile, free of its gauge (a
    turn of the profile traded against the free part between contact and E)."""
    x = solve_taut(profile, alpha, "left", design.r0, design.r3, design.d, design.L)
    theta = x[0]
    px, py = profile.point(x[1] - theta)
    c, s = np.cos(theta), np.sin(theta)
    return c * px - s * py, s * px + c * py, theta


def recover(truth, design, nodes, harmonics, tolerance=1e-10):
    """Prescribe the kinematics of ``truth``; return the errors of the solved
    profile: contact curve [mm] and re-simulated waveform [rad]."""
    ck = simulate_cam(truth, design, nodes)
    spec = CamSpec(nodes=nodes, harmonics=harmonics, min_radius=0.3, max_radius=2.5,
                   min_radius_of_curvature=0.05, smoothing=0.0, roundness=0.0, waveform=ck.flap_left,
                   tolerance=tolerance)
    sol = synthesise(design, spec)
    assert sol.success
    alpha = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    tx, ty, tt = contact_curve(truth, design, alpha)
    rx, ry, rt = contact_curve(sol.profile, design, alpha)
    wave = np.max(np.abs((rt - rt.mean()) - (tt - tt.mean())))
    return float(np.max(np.hypot(rx - tx, ry - ty))), float(wave)


def test_recovers_an_eccentric_circle(table2):
    truth = FourierSupport.circle(1.25, 4, dx=0.06, dy=0.03)
    contact, wave = recover(truth, table2, 72, 4)
    # 4.3e-8 mm and 2.0e-11 rad today (IPOPT's tolerance 1e-10): about 3x.
    assert contact < 1.3e-7 and wave < 6e-11


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_error_falls_geometrically_with_nodes():
    """Claim: with K = N / 12 harmonics the error falls geometrically in N, as
    the ellipse's Fourier coefficients do (by ((a - b)/(a + b))^2 per two
    harmonics), until IPOPT's tolerance: the re-simulated waveform more than
    tenfold per doubling of N, the contact curve more than threefold. Today
    at N = 48 / 96: contact 1.1e-3 / 1.5e-4 mm (7.6x), waveform 3.2e-7 /
    1.6e-9 rad (200x); the N = 96 bounds are about 3x those. (The contact curve converges less cleanly, and beyond K ~ 12
    not at all: the waveform pins the profile down only where the string
    touches it, so the inverse problem is ill-conditioned.)"""
    design = Design(1.7, 1.2, 1.9, 10.15, 34.7)
    truth = ellipse()
    # IPOPT's tolerance 1e-9: at 1e-10 the ill-conditioned N = 96 case ends in
    # Restoration_Failed with casadi 3.8.2 (it converged with earlier builds).
    (c48, w48), (c96, w96) = (recover(truth, design, n, n // 12, tolerance=1e-9) for n in (48, 96))
    assert c96 < c48 / 3 and w96 < w48 / 10
    assert c96 < 4.5e-4 and w96 < 4.3e-9


def test_cam_beats_the_circle_at_equal_stroke(table2):
    spec = CamSpec(nodes=120, harmonics=4, min_radius=0.6, max_radius=1.8, roundness=0.0)
    sol = synthesise(table2, spec)
    assert sol.success
    cam, circle = simulate_cam(sol.profile, table2, 720), simulate_cam(FourierSupport.circle(1.2), table2, 720)
    # held at the nodes, 3 degrees apart: the true turning points may add O(h^2)
    assert abs(np.degrees(cam.stroke_left - circle.stroke_left)) <= 0.55
    assert cam.stuck_slack_peak < 0.3 * circle.stuck_slack_peak
    phi = np.linspace(0, 2 * np.pi, 5000)
    assert sol.profile.radius_of_curvature(phi).min() >= 0.3 * (1 - 1e-3)
    assert np.max(np.hypot(*sol.profile.point(phi))) <= 1.8 + 1e-6
    # The NLP's own peak and the simulator's agree (nodes are 3 deg apart here).
    assert 1e3 * cam.stuck_slack_peak == pytest.approx(sol.peak_nlp_um, rel=0.02)


def test_roundness_keeps_the_untouched_part_on_the_circle(table2):
    from optdesign.cam.transcription import circle_nodes, untouched
    from optdesign.model.kinematics import crank_grid

    phi = np.linspace(0, 2 * np.pi, 1440, endpoint=False)
    X0 = circle_nodes(table2, crank_grid(120))
    free = untouched(X0, phi)
    # no contact of either strand, and not the wound stretch up to E at 0
    contacts = np.concatenate([X0[1] - X0[0], X0[2] - X0[0]]) % (2 * np.pi)
    near = np.min(np.abs(np.angle(np.exp(1j * (phi[free][:, None] - contacts[None, :])))), axis=1)
    assert 0 < free.mean() < 0.5 and near.min() > np.radians(29)
    devs = []
    for weight in (0.0, 1.0):
        spec = CamSpec(nodes=120, harmonics=4, min_radius=0.6, max_radius=1.8, roundness=weight)
        sol = synthesise(table2, spec)
        assert sol.success
        devs.append(np.max(np.abs(sol.profile.h(phi[free]) - table2.r1)))
    assert devs[1] < devs[0] / 3


def test_a_reused_nlp_gives_a_fresh_ones_numbers():
    """A cam of a shape already solved reuses that NLP (its numbers are
    parameters): the same profile, bit for bit, as a freshly made one, and a
    failed or other design in between leaves nothing behind."""
    from optdesign.cam import transcription

    a, b = Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7), Design(r0=1.65, r1=1.25, r3=1.7, d=10.3, L=34.9)
    spec = CamSpec(nodes=40, harmonics=3)  # few nodes: the reuse is what is checked
    transcription._transcription.cache_clear()
    fresh = synthesise(a, spec)
    synthesise(b, spec)
    assert not synthesise(a, spec, max_iter=5).success  # stopped early: another solver setting
    synthesise(a, CamSpec(nodes=40, harmonics=3, max_radius=1.25, smoothing=0.1))  # other bounds and weights
    reused = synthesise(a, spec)
    info = transcription._transcription.cache_info()
    assert info.misses == 1 and info.hits == 4  # one shape, made once
    assert fresh.success and reused.success
    assert np.array_equal(fresh.profile.a, reused.profile.a) and np.array_equal(fresh.profile.b, reused.profile.b)
    assert np.array_equal(fresh.theta, reused.theta) and fresh.peak_nlp_um == reused.peak_nlp_um


def test_a_failures_node_is_a_crank_node_and_a_waveform_fits_the_nodes():
    """The NLP numbers its nodes from the circle's top turning node; what a
    failure names is numbered by crank node (closure: three rows a node)."""
    from optdesign.cam.transcription import _in_crank_order
    from optdesign.solvers.opti import Violation

    turn = np.roll(np.arange(10), -7)  # NLP node j is crank node turn[j]
    assert _in_crank_order(Violation("closure", 0.1, 3 * 2 + 1), turn).at == 3 * 9 + 1
    assert _in_crank_order(Violation("stroke_window_hi", 0.1, 4), turn).at == 1
    assert _in_crank_order(Violation("envelope_outer", 0.1, 4), turn).at == 4  # per profile angle: as it was
    design = Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)
    with pytest.raises(ValueError, match="the waveform has 41 values for 40 nodes"):
        synthesise(design, CamSpec(nodes=40, harmonics=3, waveform=np.zeros(41)))


def test_camspec_and_the_schema_share_one_roundness_default():
    from optdesign.problem.schema import Cam

    assert CamSpec().roundness == Cam().roundness == 1.0  # what users get
