import math

import numpy as np
import pytest

from optdesign.model import Design, GeometryError, simulate


def test_overlapping_circles_name_the_condition_and_amount():
    with pytest.raises(GeometryError, match=r"r0 \+ r3 \+ r1 = 5 mm >= d = 4.5 mm \(by 0.5 mm\)"):
        Design(r0=2.0, r1=1.0, r3=2.0, d=4.5, L=30)


def test_touching_circles_are_refused():
    with pytest.raises(GeometryError, match="touch or overlap"):
        Design(r0=2.0, r1=1.0, r3=2.0, d=5.0, L=30)


@pytest.mark.parametrize("field", ["r0", "r1", "d", "L"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_non_positive_lengths_are_refused(field, value):
    kw = dict(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)
    kw[field] = value
    with pytest.raises(GeometryError, match=rf"{field} must be > 0 mm, got {value:g}"):
        Design(**kw)


def test_negative_bearing_radius_is_refused():
    with pytest.raises(GeometryError, match="r3 must be >= 0"):
        Design(1.7, 1.2, -0.1, 10.15, 34.7)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_values_are_refused(bad):
    with pytest.raises(GeometryError, match="must be finite"):
        Design(1.7, 1.2, 1.9, bad, 34.7)


def test_a_string_too_short_to_reach_is_refused():
    with pytest.raises(GeometryError, match=r"string too short .* mm short at crank angle 0 deg"):
        Design(1.7, 1.2, 1.9, 10.15, 20.0)


def test_geometry_errors_are_value_errors():
    assert issubclass(GeometryError, ValueError)


def test_near_limit_designs_give_finite_numbers_not_nan():
    d = Design(r0=2.0, r1=1.0, r3=2.0, d=5.0 + 1e-9, L=30)
    k = simulate(d, 720)
    assert np.all(np.isfinite(k.theta_left)) and np.isfinite(k.stroke_left)


@pytest.mark.parametrize("r3", [0.0, 0.5, 1.9])
def test_the_string_is_shortest_of_reach_at_crank_angle_zero(r3):
    """check_closes and string_needed test one angle; the whole turn agrees."""
    from optdesign.model.closure import drive_loop

    design = Design(1.7, 1.2, r3, 10.15, 34.7)
    alpha = np.linspace(0, 2 * np.pi, 7200, endpoint=False)
    spare = drive_loop(alpha, "left", *design.as_vector()).spare
    assert np.argmin(spare) == 0
    # 3.6e-15 mm today: the right roller reaches as far, half a turn later.
    assert spare.min() == pytest.approx(drive_loop(alpha, "right", *design.as_vector()).spare.min(), abs=1.1e-14)


@pytest.mark.parametrize("r3", [0.0, 0.5, 1.9])
def test_string_needed_is_the_loop_rebuilt_with_E_at_the_external_touching_point(r3):
    """Rebuilt by hand at crank angle 0 (bearing at x = r0): both straight
    strands, the bearing's far-side arc, and the crossed strand's wound arc
    from D round to A, where E sits. With a point bearing both strands are
    the one tangent from the pin: 2 sqrt((d + r0)^2 - r1^2). Errors today are
    at most 7.1e-15 mm (r3 = 1.9)."""
    from optdesign.model.symbolic import string_needed
    from tests.model.test_closure import touching_angle

    r0, r1, d = 1.7, 1.2, 10.15
    if r3 == 0.0:
        need = 2 * np.sqrt((d + r0) ** 2 - r1**2)
    else:
        psi_a = touching_angle(-d, 0, r0, 0, r1, r3, -1)
        psi_d = touching_angle(-d, 0, r0, 0, r1, r3, +1)
        A = np.array([-d + r1 * np.cos(psi_a), r1 * np.sin(psi_a)])
        D = np.array([-d + r1 * np.cos(psi_d), r1 * np.sin(psi_d)])
        Bp = np.array([r0 + r3 * np.cos(psi_a), r3 * np.sin(psi_a)])
        Cp = np.array([r0 - r3 * np.cos(psi_d), -r3 * np.sin(psi_d)])
        wrap = (np.arctan2(Bp[1], Bp[0] - r0) - np.arctan2(Cp[1], Cp[0] - r0)) % (2 * np.pi)
        need = np.linalg.norm(Bp - A) + np.linalg.norm(Cp - D) + r3 * wrap + r1 * (psi_a - psi_d)
    assert string_needed(r0, r1, r3, d) == pytest.approx(need, abs=2.2e-14)


def test_string_too_short_names_its_shortfall():
    """Table 2 needs 30.2394 mm (rebuilt by hand in the test above)."""
    with pytest.raises(GeometryError, match=r"L = 20 mm is 10\.24 mm short"):
        Design(1.7, 1.2, 1.9, 10.15, 20.0)
    with pytest.raises(GeometryError, match=r"is 0\.001 mm short"):  # checked where it is shortest
        Design(1.7, 1.2, 1.9, 10.15, 30.239408608822615 - 1e-3)
    Design(1.7, 1.2, 1.9, 10.15, 30.239408608822615 + 1e-9)


def test_crank_grid_needs_eight_points():
    from optdesign.model.kinematics import crank_grid

    with pytest.raises(ValueError, match="points must be >= 8, got 7"):
        crank_grid(7)
    g = crank_grid(8)
    np.testing.assert_allclose(g, np.arange(8) * np.pi / 4, rtol=0, atol=1e-15)  # no 2 pi end point
