"""best_offsets (the assembly's phase offset of every cam build) against the
closed form of a weighted 1-D minimax: min_c max_i w_i |m_i - c| equals
max over pairs of w_i w_j (m_i - m_j) / (w_i + w_j)."""

import numpy as np

from optdesign.cam import simulate


def _rows(seed, n=40, pts=60):
    rng = np.random.default_rng(seed)
    a = np.linspace(0, 2 * np.pi, pts, endpoint=False)
    m = 0.05 * np.sin(2 * a + rng.uniform(0, 6, (n, 1))) + 0.02 * rng.standard_normal((n, pts)) + rng.uniform(-2, 2, (n, 1))
    w = 1.6 + 0.3 * np.cos(a + rng.uniform(0, 6, (n, 1)))
    return m, w


def _pair_optimum(m, w):
    d = m[:, :, None] - m[:, None, :]
    ww = w[:, :, None] * w[:, None, :] / (w[:, :, None] + w[:, None, :])
    return np.max(ww * d, axis=(1, 2))


def test_the_offset_reaches_the_minimax_of_every_row():
    m, w = _rows(3)
    c = simulate.best_offsets(m, w)
    peak = np.max(np.abs(w * (m - c[:, None])), axis=1)
    np.testing.assert_allclose(peak, _pair_optimum(m, w), rtol=1e-13, atol=0)


def test_rows_left_unsettled_are_bisected_to_the_same_offset(monkeypatch):
    m, w = _rows(4)
    settled = simulate.best_offsets(m, w)
    monkeypatch.setattr(simulate, "CROSSING_STEPS", 1)  # too few steps: every row falls back to bisection
    assert not simulate._crossing(m, w)[1].all()
    np.testing.assert_allclose(simulate.best_offsets(m, w), settled, rtol=0, atol=1e-14)
