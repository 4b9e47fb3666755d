"""mechanism.gif: deterministic, one turn, and drawn from the closure code."""

import numpy as np
import pytest
from PIL import Image

from optdesign.cam.frames import FRAMES, mechanism_frames
from optdesign.cli import main
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from optdesign.model.closure import roller_centre_x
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



def _drawn(f, i):
    """The plot's artists after frame i is drawn (nothing rendered)."""
    from matplotlib.figure import Figure

    from optdesign.report.animate import MechanismPlot

    ax, wing_ax = Figure().subplots(1, 2)
    plot = MechanismPlot(ax, wing_ax, f)
    plot.draw_frame(i)
    return plot


T = 0.2  # a 0.2 mm line: the parts lie t/2 inside the string's centre line


@pytest.mark.parametrize("cam", [None, FourierSupport.circle(1.25, 4, dx=0.06, dy=0.03)])
def test_a_thick_line_is_drawn_on_the_parts_as_made(cam):
    # Table 2's radii read as pitch radii: the roller (or the cam, an eccentric circle
    # of radius R about (dx, dy) in its frame) and the bearing are made t/2 smaller
    f = mechanism_frames(Design(**TABLE2), 65.0, cam, frames=8, string_diameter=T)
    R, (dx, dy) = (TABLE2["r1"], (0.0, 0.0)) if cam is None else (1.25, (0.06, 0.03))
    for i in (0, 3):
        plot = _drawn(f, i)
        a = f.alpha[i]
        bearing = TABLE2["r0"] * np.array([np.cos(a), np.sin(a)])
        assert plot.bearing.get_radius() == pytest.approx(TABLE2["r3"] - T / 2, abs=1e-12)
        assert plot.bearing.get_center() == pytest.approx(tuple(bearing), abs=1e-12)
        for side in ("left", "right"):
            theta = f.poses[side][0, i]
            c = np.array([roller_centre_x(side, TABLE2["d"]), 0.0]) + np.array(
                [np.cos(theta) * dx - np.sin(theta) * dy, np.sin(theta) * dx + np.cos(theta) * dy])
            outline = plot.rollers[side].get_xy()
            assert np.hypot(*(outline - c).T) == pytest.approx(R - T / 2, abs=1e-9)  # the part
            x, y = loop_polyline(f, side, i, n=40)
            wound = np.r_[0:40, 80:120]  # E -> A and D -> E: the centre line on the roller
            assert np.hypot(x[wound] - c[0], y[wound] - c[1]) == pytest.approx(R, abs=1e-9)  # at pitch
            assert np.hypot(x[40:80] - bearing[0], y[40:80] - bearing[1]) == pytest.approx(TABLE2["r3"], abs=1e-12)


def test_the_studys_animation_carries_the_files_line(tmp_path):
    from optdesign.pipeline import Study
    from optdesign.problem import load_problem

    from ..conftest import problem_file

    frames = Study(load_problem(problem_file(tmp_path, **{"string.diameter": T}))).animation().frames
    assert frames.string_diameter == T
    assert frames.design.r3 == pytest.approx(1.9 + T / 2, abs=1e-12)  # ye2023's part r3 = 1.9 mm, at pitch
    assert frames.part_r3 == pytest.approx(1.9, abs=1e-12)
