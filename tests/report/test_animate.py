"""mechanism.gif: deterministic, one turn, and drawn from the closure code."""

import numpy as np
import pytest
from PIL import Image

from optdesign.cam.frames import FRAMES, mechanism_frames
from optdesign.cli import main
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from optdesign.report.animate import DPI, SIZE_IN, loop_polyline, write_animation

from ..conftest import PROBLEMS, TABLE2


@pytest.mark.slow
def test_cli_writes_one_turn_of_frames_at_the_stated_size(tmp_path):
    assert main(["animate", str(PROBLEMS / "ye2023.yaml"), "-o", str(tmp_path)]) == 0
    with Image.open(tmp_path / "mechanism.gif") as im:
        assert im.n_frames == FRAMES
        assert im.size == (round(SIZE_IN[0] * DPI), round(SIZE_IN[1] * DPI))


@pytest.mark.slow
def test_two_runs_give_identical_bytes(tmp_path):
    design = Design(**TABLE2)
    for name in ("a.gif", "b.gif"):
        write_animation(tmp_path / name, mechanism_frames(design, 65.0, frames=12), "t",
                        tension=np.linspace(0.1, 0.3, 12))
    assert (tmp_path / "a.gif").read_bytes() == (tmp_path / "b.gif").read_bytes()
    with Image.open(tmp_path / "a.gif") as im:
        assert im.n_frames == 12


def _check_tangent(f, i, side):
    """The drawn external strand leaves the roller and meets the bearing at
    right angles to both radii (a common tangent), and ends on the bearing."""
    d = f.design
    x, y = loop_polyline(f, side, i, n=40)
    a, b = np.array([x[39], y[39]]), np.array([x[40], y[40]])  # A (on the roller), B (on the bearing)
    centre = d.r0 * np.array([np.cos(f.alpha[i]), np.sin(f.alpha[i])])
    assert np.hypot(*(b - centre)) == pytest.approx(d.r3, abs=1e-12)
    u = (b - a) / np.hypot(*(b - a))
    normal = np.array([np.cos(f.poses[side][1, i]), np.sin(f.poses[side][1, i])])
    assert abs(u @ normal) < 1e-9  # the strand is perpendicular to the contact normal
    assert abs(u @ (b - centre)) < 1e-9 * d.r3


def test_circle_strings_are_common_tangents_of_roller_and_bearing():
    f = mechanism_frames(Design(**TABLE2), 65.0, frames=16)
    for i in range(16):
        for side in ("left", "right"):
            _check_tangent(f, i, side)
            x, y = loop_polyline(f, side, i)
            assert (x[0], y[0]) == pytest.approx((x[-1], y[-1]), abs=1e-12)  # both ends at E


def test_cam_strings_are_tangent_to_the_cam_and_the_bearing():
    cam = FourierSupport.circle(1.25, 4, dx=0.06, dy=0.03)  # an eccentric circle, closed by the cam closure
    f = mechanism_frames(Design(**TABLE2), 65.0, cam, frames=16)
    assert f.roller == "cam"
    for i in range(0, 16, 3):
        for side in ("left", "right"):
            _check_tangent(f, i, side)


def test_a_tension_array_of_the_wrong_shape_is_refused(tmp_path):
    f = mechanism_frames(Design(**TABLE2), 65.0, frames=8)
    with pytest.raises(ValueError, match="tension must have shape"):
        write_animation(tmp_path / "x.gif", f, "t", tension=np.ones((8, 3)))

