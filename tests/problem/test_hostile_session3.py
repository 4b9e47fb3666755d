"""What issue 27 still left after the last hostile pass: an axle wall the cam
has room for but whose stroke it cannot make, ... Each test failed before its fix."""

import numpy as np
import pytest

from optdesign.cam.run import cam_spec
from optdesign.errors import UserError
from optdesign.model import JUDGE_POINTS, Design, simulate
from optdesign.pipeline import with_settings

from ..conftest import problem_file
from .test_hostile_leftovers import _one_line


def _no_nlp(monkeypatch):
    import optdesign.cam.run as cam_run

    def refuse(*a, **k):
        raise AssertionError("the cam NLP ran")
    monkeypatch.setattr(cam_run, "synthesise", refuse)


# --- 1. cam.axle_wall inside the envelope but beyond the roller: the stroke is out of reach ---

TABLE2 = Design(1.7, 1.2, 1.9, 10.15, 34.7)


def test_a_circles_judged_stroke_times_its_radius_is_the_same_for_every_radius():
    # the claim check_axle_stroke stands on: the string paid out over a half-turn
    # does not depend on the roller's radius (to 1e-4), so stroke ~ 1/radius
    paid = [R * simulate(TABLE2.with_(r1=R), JUDGE_POINTS).stroke_left for R in (1.0, 1.2, 1.4, 1.6)]
    assert np.ptp(paid) < 1e-3 * np.mean(paid), paid


def test_an_axle_wall_beyond_the_roller_names_the_wall_and_the_degrees_short(ye2023):
    # baseline r1 = 1.2 mm, envelope 1.8 mm: the axle 0.5 + wall 0.9 = 1.4 mm fits the
    # envelope, but a circle of 1.4 mm turns 136.6 deg against the roller's 159.3 deg
    p = with_settings(ye2023, cam={"axle_wall": 0.9})
    with pytest.raises(UserError, match=r"^cam\.axle_wall: 0\.9 mm leaves the cam no room for its stroke: "
                                        r".* 1\.4 mm .* 136\.6 deg .* 159\.3 \+- 0\.5 deg .*: 22\.3 deg short$"):
        cam_spec(p, TABLE2)


def test_an_axle_wall_beyond_the_roller_is_one_line_exit_2_before_the_nlp(tmp_path, capsys, monkeypatch):
    _no_nlp(monkeypatch)
    f = problem_file(tmp_path, **{"cam.axle_wall": 0.9})
    err = _one_line(capsys, ["cam", str(f), "--design", "baseline", "-o", str(tmp_path / "o")], 2)
    assert "cam.axle_wall: 0.9 mm" in err and "22.3 deg short" in err, err
    assert not (tmp_path / "o").exists()


def test_an_axle_wall_a_little_beyond_the_roller_within_the_tolerance_is_no_error(ye2023):
    # 1.202 mm: the circle of 1.202 mm is 0.27 deg short of 159.3, inside +-0.5 deg
    p = with_settings(ye2023, cam={"axle_wall": 0.702})
    assert cam_spec(p, TABLE2).axle_min == pytest.approx(1.202)
