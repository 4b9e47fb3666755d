"""The cam keeps the design's stroke centre (issue 13 item 6)."""

import numpy as np
import pytest

from optdesign.cam.simulate import simulate_cam
from optdesign.cam.transcription import STROKE_HOLD, CamSpec, synthesise
from optdesign.model import Design, simulate
from tests.conftest import TABLE2


@pytest.mark.slow
def test_the_cam_holds_the_designs_stroke_not_just_the_tolerance():
    design = Design(**TABLE2)
    spec = CamSpec(nodes=72, harmonics=3, stroke_tolerance=np.radians(0.5), roundness=1.0)
    sol = synthesise(design, spec)
    assert sol.success
    judged = simulate_cam(sol.profile, design, 720).stroke_left  # the forward simulator, not the NLP
    circle = simulate(design, 720).stroke_left
    # within the hold (0.02 deg) plus what 72 nodes' parabolas leave, far inside the 0.5 deg tolerance
    assert abs(np.degrees(judged - circle)) < np.degrees(STROKE_HOLD) + 0.03
