"""The assembly model: one phase rule and one first-order p95 for every Monte Carlo (model notes, section 8)."""

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.stats import norm

from optdesign.model import assembly


def exact_p95(sigma, swing):
    """q with P(sigma Z + swing U <= q) = 0.95, U uniform on [0, 1], by the closed-form integral of Phi."""
    G = lambda t: t * norm.cdf(t) + norm.pdf(t)  # noqa: E731 (the antiderivative of Phi)
    f = lambda q: sigma / swing * (G(q / sigma) - G((q - swing) / sigma)) - 0.95  # noqa: E731
    return brentq(f, -10 * sigma, swing + 10 * sigma)


@pytest.mark.parametrize("ratio", [0.1, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0])
def test_p95_of_a_normal_plus_a_uniform_phase_error(ratio):
    got = assembly.p95(0.0, 1.0, ratio)
    assert got == pytest.approx(exact_p95(1.0, ratio), rel=0.012)


def test_p95_limits_are_exact():
    assert assembly.p95(3.0, 2.0, 0) == pytest.approx(3.0 + norm.ppf(0.95) * 2.0, rel=1e-12)
    assert assembly.p95(3.0, 0.0, 10.0) == pytest.approx(3.0 + 9.5, abs=1e-8)


def test_centres_aim_then_err():
    best, err = np.array([0.1, 0.2]), np.array([0.01, -0.02])
    assert np.allclose(assembly.centres("adjusted", best, 0.5, err), [0.11, 0.18])
    assert np.allclose(assembly.centres("fixed", best, 0.5, err), [0.51, 0.48])


def test_phase_errors_fill_the_band_and_vanish_at_zero():
    class A:
        precision_deg = 1.0
    e = assembly.phase_errors(A, 4000, 0)
    assert np.degrees(e.max()) > 0.99 and np.degrees(e.min()) < -0.99 and np.degrees(np.abs(e).max()) <= 1.0
    A.precision_deg = 0.0
    assert not assembly.phase_errors(A, 10, 0).any()


def test_phase_errors_at_another_precision_are_the_same_builds_scaled():
    class A:
        precision_deg = 1.0
    e = assembly.phase_errors(A, 200, 3)
    assert np.allclose(assembly.phase_errors(A, 200, 3, 0.5), 0.5 * e)  # a sweep over P: the same builds
    assert not assembly.phase_errors(A, 10, 3, 0.0).any()
