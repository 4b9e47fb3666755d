"""sweep and fit_line against cases worked by hand."""

import numpy as np
import pytest

from optdesign.model import GeometryError
from optdesign.model.sweep import fit_line, sweep, vary


def test_fit_line_of_a_zigzag():
    """y = 0, 1, 0, 1 at x = 0..3: least squares K = B = 0.2, residuals
    -0.2, 0.6, -0.6, 0.2, rmse sqrt(0.2)."""
    fit = fit_line([0, 1, 2, 3], [0, 1, 0, 1])
    assert fit["K"] == pytest.approx(0.2, abs=1e-14) and fit["B"] == pytest.approx(0.2, abs=1e-14)
    assert fit["rmse_deg"] == pytest.approx(np.sqrt(0.2), abs=1e-14)
    assert fit["range"] == [0.0, 3.0]


def test_sweep_keeps_its_parameter_and_values_and_varies_k_r_through_r0(table2):
    s = sweep(table2, "k_r", [1.0, 1.5], points=360)
    assert s.param == "k_r"
    np.testing.assert_array_equal(s.values, [1.0, 1.5])
    assert [k.design.r0 for k in s.runs] == [1.0 * 1.2, 1.5 * 1.2]
    # point bearing: stroke 2 k_r exactly
    pb = sweep(table2.with_(r3=0.0), "k_r", [1.0, 1.5], points=360)
    np.testing.assert_allclose(pb.stroke_left, [2.0, 3.0], rtol=0, atol=1e-14)


def test_sweep_names_the_value_that_cannot_close(table2):
    with pytest.raises(GeometryError, match=r"^d = 4: roller and bearing circles touch or overlap"):
        sweep(table2, "d", [10.0, 4.0])
    with pytest.raises(ValueError, match="unknown sweep parameter 'x'; use one of r0, r1, r3, d, L, k_r"):
        vary(table2, "x", 1.0)
