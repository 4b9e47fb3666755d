import numpy as np
import pytest

from optdesign.model import Design, simulate
from optdesign.model.batch import strokes, stuck_slack_peaks


def test_batch_equals_one_design_at_a_time():
    rng = np.random.default_rng(3)
    designs = []
    while len(designs) < 40:
        r0, r1, r3, d = rng.uniform([0.8, 0.6, 0.0, 4.0], [3.0, 2.5, 2.5, 15.0])
        try:
            design = Design(r0, r1, r3, d, 2 * d + 20)
            simulate(design, 8)  # within the model's validity (a stroke under a full turn)
        except ValueError:
            continue
        designs.append(design)
    P = np.array([d.as_vector() for d in designs]).T
    got_stroke, got_peak = strokes(P, 90), stuck_slack_peaks(P, 90)
    for i, design in enumerate(designs):
        k = simulate(design, 720)
        assert got_stroke[i] == pytest.approx(k.stroke_left, abs=1e-11)
        assert got_peak[i] == pytest.approx(k.stuck_slack_peak, abs=1e-11)
