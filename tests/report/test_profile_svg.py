"""profile.svg: the cam's outline as one closed path, in millimetres."""

import re
import xml.etree.ElementTree as ET

import numpy as np

from optdesign.report.cam_report import write_svg

NS = {"svg": "http://www.w3.org/2000/svg"}


def read_svg(path):
    """(root, outline x [mm], outline y [mm], y up as in profile.csv)."""
    root = ET.parse(path).getroot()
    paths = root.findall(".//svg:path", NS)
    assert len(paths) == 1
    d = paths[0].get("d")
    assert d.startswith("M") and d.rstrip().endswith("Z")
    xy = np.array([float(v) for v in re.findall(r"-?\d+\.\d+", d)]).reshape(-1, 2)
    return root, xy[:, 0], -xy[:, 1]  # SVG's y points down


def _ellipse(n=1440):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return 1.3 * np.cos(t) + 0.1, 1.1 * np.sin(t) - 0.05


def test_one_closed_path_in_mm_through_the_outline(tmp_path):
    x, y = _ellipse()
    write_svg(tmp_path / "p.svg", x, y)
    root, sx, sy = read_svg(tmp_path / "p.svg")
    np.testing.assert_allclose(sx, x, rtol=0, atol=1e-6)  # written to 1e-6 mm
    np.testing.assert_allclose(sy, y, rtol=0, atol=1e-6)  # 6 decimals written
    vb = [float(v) for v in root.get("viewBox").split()]
    assert root.get("width") == f"{vb[2]:.6f}mm" and root.get("height") == f"{vb[3]:.6f}mm"
    # the viewBox holds the outline (1 user unit = 1 mm) with its margin
    assert vb[0] < x.min() and vb[0] + vb[2] > x.max()
    assert vb[1] < -y.max() and vb[1] + vb[3] > -y.min()


def test_the_same_outline_gives_the_same_bytes(tmp_path):
    x, y = _ellipse()
    write_svg(tmp_path / "a.svg", x, y)
    write_svg(tmp_path / "b.svg", x, y)
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()
