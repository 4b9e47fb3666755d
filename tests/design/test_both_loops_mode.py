"""design.json's mode with both loops taut: the wings in phase, sqrt(K_s / I_w),
on a rigid keeper and on a compliant one (the keeper unstretched), not sqrt 2
times the one-loop mode, which a compliant keeper lowers."""

from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.design.loaded import _both_loops_mode


@pytest.mark.parametrize("keeper", [False, True])
def test_both_loops_mode_is_the_in_phase_mode(keeper):
    k, arm, I_w = 85.5, 2.4, 2.6  # N/mm, mm, g mm^2-scale: any consistent numbers
    model = SimpleNamespace(k=k, I_wing=I_w, keeper=keeper, keeper_stiffness=0.3 * k * arm * arm)
    r = SimpleNamespace(roller=SimpleNamespace(lever_arm=lambda: arm), model=model)
    by_hand = np.sqrt(k * arm * arm / I_w) / (2.0 * np.pi)
    assert _both_loops_mode(r) == pytest.approx(by_hand, rel=1e-12)
