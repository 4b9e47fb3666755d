"""Loaded only by `make mutants` (pyproject's [tool.mutmut] pytest_add_cli_args).

mutmut forks each mutant's run from a process that has already run the
tests, so CasADi Functions built once and cached (model/symbolic.py,
design/tolerance.py, loads/model.py, codesign/nlp.py) would keep the
unmutated code and hide every mutant in the code that builds them. Clear
those caches before each test."""

import pytest


@pytest.fixture(autouse=True)
def _fresh_casadi_functions():
    from optdesign.design import tolerance
    from optdesign.loads import model, periodic
    from optdesign.model import symbolic

    fns = [symbolic.theta_function, symbolic.pair_sum_function, symbolic.pair_sum_parts_function,
           symbolic.stroke_function, symbolic.peak_gradient_function, symbolic.peak_parts_gradient_function,
           tolerance._margin_function, model.loads_node_function, periodic._transcription]
    try:  # the co-design NLP's sensitivities (camnlp may move them into a shared builder)
        from optdesign.codesign import nlp
        fns.append(nlp.sensitivity_function)
    except (ImportError, AttributeError):
        pass
    for fn in fns:
        fn.cache_clear()
    yield
