"""The cam's re-targets under stroke.judged: loaded (design.loaded.cam_in_band):
a round whose probe point misses the band's centre re-targets on it alone; the
cam it keeps is judged at every point, and its loaded record is that judgement."""

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.cam import run as cam_run
from optdesign.design import loaded
from optdesign.errors import SolveFailed
from optdesign.loads import rollers
from optdesign.loads.params import operating_points
from optdesign.problem import load_problem

FLIGHT = Path(__file__).resolve().parents[2] / "problems" / "ye2023-flight.yaml"
OFFSET = {"9.5 Hz": 0.35, "10 Hz": 0.40, "10.5 Hz": 0.46, "10 Hz, 0.8 k": 0.48, "10 Hz, 1.25 k": 0.33}  # loaded - kinematic


@dataclass
class Spec:  # cam.run.CamSpec's stroke: the kinematic stroke target [rad] (None: the circle's)
    stroke: float | None = None


@pytest.fixture(scope="module")
def flight():
    return load_problem(FLIGHT)


def staged(monkeypatch, flight, gain=1.0):
    """transcribe and the loads replaced: a cam's kinematic stroke is its target; its loaded
    stroke at a point is gain x kinematic + OFFSET[point] - (gain - 1) x 160 deg."""
    judged = []

    def transcribe(problem, design, spec, tol=None):
        kin = 156.0 if spec.stroke is None else np.degrees(spec.stroke)
        return SimpleNamespace(transcription=SimpleNamespace(stroke_left=np.radians(kin), L=34.7),
                               solution=SimpleNamespace(profile=kin), design=design)

    def roller_points(problem, roller, points=None):
        points = operating_points(problem) if points is None else points
        judged.append((roller, [name for name, _ in points]))
        return tuple({"name": name, "stroke": gain * roller + OFFSET[name] - (gain - 1) * 160.0, "upper": 0, "lower": 0,
                      "frequency": m.frequency, "mode_hz": 0, "mode_both_hz": 0, "near_resonance": False,
                      "stroke_kinematic": roller, "judge_beta_deg": 0.0, "nodes": 360} for name, m in points)

    monkeypatch.setattr(cam_run, "transcribe", transcribe)
    monkeypatch.setattr(rollers, "CamRoller", lambda profile, design, L: profile)  # the roller: its kinematic stroke
    monkeypatch.setattr(loaded, "roller_points", roller_points)
    return judged


def test_a_missed_probe_re_targets_alone_and_the_kept_cam_is_judged_everywhere(monkeypatch, flight):
    judged = staged(monkeypatch, flight)
    assert loaded.probe_point(flight)[0] == "10 Hz"  # the file's operating point
    spec = Spec()
    o = loaded.cam_in_band(flight, None, spec)
    every = list(OFFSET)
    # round 0: 156 + 0.40 misses 160 by 3.6 deg at the probe; round 1 at 159.6: the probe and then every point
    assert judged == [(156.0, ["10 Hz"]), (pytest.approx(159.6), ["10 Hz"]), (pytest.approx(159.6), every)]
    centre = 159.6 + 0.5 * (max(OFFSET.values()) + min(OFFSET.values()))
    assert abs(centre - 160.0) <= 0.2  # within a tenth of the 2 deg band: kept
    assert [p["point"] for p in o.loaded] == every
    assert [p["stroke_loaded_deg"] for p in o.loaded] == pytest.approx([159.6 + v for v in OFFSET.values()])


def test_a_probe_in_the_centre_with_a_centre_off_it_re_targets_on_every_point(monkeypatch, flight):
    monkeypatch.setitem(OFFSET, "10 Hz, 0.8 k", 0.95)  # the points' centre 0.24 deg above the probe's
    judged = staged(monkeypatch, flight)
    loaded.cam_in_band(flight, None, Spec(np.radians(159.6)))
    every = list(OFFSET)
    # round 0: the probe at 160.0, the centre at 160.24; round 1 reads the probe with that 0.24 offset, so
    # the two do not undo each other's re-target: in the band, every point judged once more, kept
    assert [names for _, names in judged] == [["10 Hz"], every, ["10 Hz"], every]
    assert judged[2][0] == pytest.approx(159.6 + 160.0 - (159.6 + 0.5 * (0.95 + 0.33)))


def test_after_the_last_round_a_missed_band_names_its_point(monkeypatch, flight):
    judged = staged(monkeypatch, flight, gain=-1.0)  # re-targeting moves the loaded stroke the wrong way
    with pytest.raises(SolveFailed, match="misses the band .* at "):
        loaded.cam_in_band(flight, None, Spec())
    assert len([r for r, names in judged if len(names) == 1]) == loaded.CAM_ROUNDS + 1
    assert judged[-1][1] == list(OFFSET)  # the last round judges every point
