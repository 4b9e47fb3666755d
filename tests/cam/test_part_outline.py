"""The outline to machine (issue 24): with a line of diameter t the cam's
profile files carry the part, the pitch curve offset inward by t/2, and the
pitch curve beside it; the certificate and the smallest radius judge the part."""

import csv
import json

import ezdxf
import numpy as np
import pytest

from optdesign.cli import main
from optdesign.geometry.support import FourierSupport
from optdesign.output import OutputDir
from optdesign.report.cam_report import certify_part, part_and_pitch, write_profile

from ..conftest import FAST_CAM, problem_file

T = 0.2
A, B = [1.3, 0.02, 0.03, -0.01], [0.0, 0.01, -0.02, 0.005]  # a convex pitch curve, min radius of curvature ~1.1 mm


def _read(folder):
    with open(folder / "profile.csv") as fh:
        rows = list(csv.DictReader(fh))
    return [np.array([float(r[c]) for r in rows]) for c in ("x_mm", "y_mm", "pitch_x_mm", "pitch_y_mm")]


def _check_offset(x, y, px, py, a, b):
    """The part's points lie on the pitch support function less t/2, each on its own normal."""
    phi = np.linspace(0, 2 * np.pi, len(x), endpoint=False)  # the profile's own normal angles, point by point
    h, dh = _support(a, b, phi)
    pose = np.arctan2(py[0], px[0]) - np.arctan2(dh[0], h[0])  # the export's turn, from its first pitch point
    n = np.array([np.cos(phi + pose), np.sin(phi + pose)])
    tang = np.array([-n[1], n[0]])
    part, pitch = np.array([x, y]), np.array([px, py])
    assert np.max(np.abs((pitch * n).sum(0) - h)) < 1e-6  # the second columns: the pitch curve itself
    assert np.max(np.abs((part * n).sum(0) - (h - T / 2))) < 1e-6  # the part: its support less t/2
    assert np.max(np.abs((part * tang).sum(0) - dh)) < 1e-6  # moved along the normal only
    # and no point of the part reaches further out along any of its normals (it is the support function)
    assert np.max((n.T @ part).max(axis=1) - (h - T / 2)) < 1e-6


def test_written_outline_is_the_pitch_support_function_less_half_the_line(tmp_path):
    part, pitch = part_and_pitch(FourierSupport(np.array(A), np.array(B)), 0.7, T)
    with OutputDir(tmp_path / "o") as out:
        write_profile(out, part, pitch)
    _check_offset(*_read(tmp_path / "o"), A, B)
    doc = ezdxf.readfile(tmp_path / "o" / "profile.dxf")
    assert sorted(e.dxf.layer for e in doc.modelspace().query("LWPOLYLINE")) == ["PART", "PITCH"]


def test_the_certificate_judges_the_part():
    phi = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    k = np.arange(len(A))[:, None]
    roc = ((1 - k**2) * (np.array(A)[:, None] * np.cos(k * phi) + np.array(B)[:, None] * np.sin(k * phi))).sum(0).min()
    part, _ = part_and_pitch(FourierSupport(np.array(A), np.array(B)), 0.0, T)
    # manufacturing's minimum, moved to pitch as problem.pitch moves it: the part's is the pitch curve's less t/2
    assert certify_part(part, roc - 0.01, T).meets_min_radius  # part minimum roc - t/2 - 0.01: met
    assert not certify_part(part, roc + 0.01, T).meets_min_radius  # roc - t/2 + 0.01: the part misses it


@pytest.fixture(scope="module")
def exported(tmp_path_factory):  # a real cam: slow tier (the quick tests above check the writer and certificate)
    tmp = tmp_path_factory.mktemp("part")
    f = problem_file(tmp, "ye2023", **FAST_CAM, **{"string.diameter": T})
    out = tmp / "cam"
    assert main(["cam", str(f), "--design", "baseline", "-o", str(out)]) == 0  # in this process: no fresh imports
    return out


def _support(a, b, phi):
    """h, h' of a Fourier support function, written out here."""
    k = np.arange(len(a))[:, None]
    h = (np.asarray(a)[:, None] * np.cos(k * phi) + np.asarray(b)[:, None] * np.sin(k * phi)).sum(0)
    dh = (-np.asarray(a)[:, None] * k * np.sin(k * phi) + np.asarray(b)[:, None] * k * np.cos(k * phi)).sum(0)
    return h, dh


@pytest.mark.slow
def test_exported_outline_is_the_pitch_support_function_less_half_the_line(exported):
    summary = json.loads((exported / "summary.json").read_text())
    _check_offset(*_read(exported), summary["support_function"]["a"], summary["support_function"]["b"])


@pytest.mark.slow
def test_certificate_and_smallest_radius_judge_the_part(exported):
    summary = json.loads((exported / "summary.json").read_text())
    a, b = summary["support_function"]["a"], summary["support_function"]["b"]
    phi = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    k = np.arange(len(a))[:, None]
    roc_pitch = ((1 - k**2) * (np.asarray(a)[:, None] * np.cos(k * phi) + np.asarray(b)[:, None] * np.sin(k * phi))).sum(0)
    assert summary["min_radius_of_curvature_mm"] == pytest.approx(roc_pitch.min() - T / 2, abs=5e-7)  # written at 1e-6 mm (precision.py)
    assert summary["min_radius_of_curvature_mm"] >= 0.3 * (1 - 1e-3)  # manufacturing's, on the part
    assert summary["certificate"]["convex"] and summary["string_diameter_mm"] == T


@pytest.mark.slow
def test_dxf_and_svg_carry_part_and_pitch(exported):
    doc = ezdxf.readfile(exported / "profile.dxf")
    layers = sorted(e.dxf.layer for e in doc.modelspace().query("LWPOLYLINE"))
    assert layers == ["PART", "PITCH"]
    svg = (exported / "profile.svg").read_text()
    assert 'id="part"' in svg and 'id="pitch"' in svg
