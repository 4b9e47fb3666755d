"""pair_figures takes a twin build's right grid from its left one (PR is PL):
the figures must be those of solving the right roller on its own copy."""

import numpy as np

from optdesign.model.batch import pair_figures


def test_twin_shortcut_gives_the_two_grid_figures(table2):
    rng = np.random.default_rng(5)
    P = np.asarray(table2.as_vector(), float)[:, None] + 0.01 * rng.standard_normal((5, 64))
    twin, apart = pair_figures(P, P, 180), pair_figures(P, P.copy(), 180)
    for name in ("stroke_left", "stroke_right", "s_hi", "s_lo", "arm"):
        np.testing.assert_array_equal(getattr(twin, name), getattr(apart, name))
    np.testing.assert_allclose(twin.stroke_right, twin.stroke_left, rtol=0, atol=1e-15)
