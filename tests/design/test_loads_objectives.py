"""The loads objectives reach a design the loads stage itself judges better
than the baseline: the periodic solve at the stage's 360 nodes, checked by
solve_ivp (not the design NLP's own 40-node value)."""

import pytest

from optdesign.design.candidates import baseline_design
from optdesign.design.objectives import _LOADS_JUDGED, objective_value
from optdesign.design.search import search


@pytest.mark.slow
@pytest.mark.parametrize("objective, unit", [("min_peak_tension", "N"), ("min_rms_current", "mA")])
def test_the_optimum_beats_the_baseline_as_the_loads_stage_judges_it(ye2023, objective, unit):
    """From the baseline's start only (one NLP, ~15 iterations): ye2023's judged
    peak tension 3.76 N at the baseline, about 3.3 N at the optimum."""
    one_start = ye2023.model_copy(update={"solver": ye2023.solver.model_copy(update={"starts": 1})})
    result = search(one_start, objective)
    assert result.success, result.message
    assert result.objective["unit"] == unit
    _LOADS_JUDGED.clear()  # the figures below are the loads stage's own, made afresh
    optimum = objective_value(one_start, objective, result.design)
    baseline = objective_value(one_start, objective, baseline_design(one_start))
    assert optimum < 0.97 * baseline
