"""A cam's jet at one angle (CamRoller.jet_at, the judge's call at every step) is
its jet_values' column there, for a cam that is not a circle."""

import numpy as np

from optdesign.geometry.support import FourierSupport
from optdesign.loads.model import JET
from optdesign.loads.rollers import CamRoller
from optdesign.model import Design


def test_jet_at_is_the_column_of_jet_values():
    prof = FourierSupport.circle(1.2, 6)
    prof.a[2], prof.b[3] = 0.03, -0.02  # an oval with a lobe: every series has harmonics
    cam = CamRoller(prof, Design(1.7, 1.2, 1.9, 10.15, 34.7), 34.7)
    angles = np.linspace(-1.0, 7.5, 61)
    table = cam.jet_values(angles)
    assert table.shape == (JET, angles.size)
    at = np.column_stack([cam.jet_at(a) for a in angles])
    assert np.max(np.abs(at - table)) < 1e-12 * np.max(np.abs(table))
    assert np.ptp(table[0]) > 0.1  # the angle moves: not a constant row compared with itself
