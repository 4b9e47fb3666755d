"""The exported outline marks the string's anchor and the spar's direction (issue 26)."""

import ezdxf
import numpy as np
import pytest

from optdesign.cam.simulate import simulate_cam
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from optdesign.report.cam_report import marks, outline, write_dxf
from tests.conftest import TABLE2

A = np.array([1.2, -0.03, 0.012, 0.05, -0.01, -0.0015, -0.001])
B = np.array([0.0, 0.013, 0.06, -0.022, -0.0055, -0.01, 0.0027])


def test_anchor_is_the_first_outline_point_and_the_spar_sweeps_the_stroke_about_outward(tmp_path):
    prof, design = FourierSupport(A, B), Design(**TABLE2)
    k = simulate_cam(prof, design, 720)
    x, y = outline(prof, float(k.theta_left[0]))
    m = marks(prof, k)
    assert m["ANCHOR"] == pytest.approx((x[0], y[0]), abs=1e-12)  # profile.csv's first row
    # the spar turns with the roller: from its crank-0 direction, by theta(alpha) - theta(0). Over the turn it
    # sweeps the left wing's stroke, centred on -x (outward from the gear), as the wingtip rule reads it
    (x0, y0), (x1, y1) = m["SPAR"]
    spar0 = np.arctan2(y1 - y0, x1 - x0) % (2 * np.pi)
    sweep = spar0 + (k.theta_left - k.theta_left[0])
    assert 0.5 * (sweep.max() + sweep.min()) == pytest.approx(np.pi, abs=1e-3)
    assert np.ptp(sweep) == pytest.approx(k.stroke_left, abs=1e-4)
    path = tmp_path / "p.dxf"
    write_dxf(path, x, y, marks=m)
    doc = ezdxf.readfile(path)
    assert not doc.audit().has_errors
    (pt,) = doc.modelspace().query("POINT")
    (line,) = doc.modelspace().query("LINE")
    assert pt.dxf.layer == "ANCHOR" and line.dxf.layer == "SPAR"
    assert tuple(pt.dxf.location)[:2] == pytest.approx(m["ANCHOR"], abs=5e-7)  # DXF coordinates at 1e-6 mm (precision.py)


def test_a_cam_inside_its_axle_is_not_exported():
    from types import SimpleNamespace

    from optdesign.errors import SolveFailed
    from optdesign.report.cam_report import write_cam

    prof = FourierSupport(A, B)
    k = simulate_cam(prof, Design(**TABLE2), 360)
    least = float(np.min(prof.h(np.linspace(0, 2 * np.pi, 7200, endpoint=False))))
    spec = SimpleNamespace(min_radius_of_curvature=0.3, axle_min=least + 0.01)
    o = SimpleNamespace(profile=lambda m: prof, kinematics=lambda m: k, spec=spec, march_failure=None, string_diameter=0.0)
    with pytest.raises(SolveFailed, match="mm from its axis, inside the"):
        write_cam(None, o, "transcription", "t", "t")  # raises before it writes anything
