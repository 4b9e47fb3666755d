"""stroke.judged: kinematic (the default) keeps the article's problems as they
are: ye2023's design.json figures, written with the explicit setting, are the
committed bytes of results/ye2023/design.json (baseline and optimum)."""

import json

from optdesign import precision
from optdesign.design.candidates import baseline_design
from optdesign.design.optimize import assess
from optdesign.design.search import search
from optdesign.pipeline.stages import with_settings
from optdesign.problem import load_problem
from tests.conftest import PROBLEMS, ROOT


def _text(x) -> str:
    """As design.json writes it: each figure at its stated precision (optdesign/precision.py)."""
    return json.dumps(precision.tree(x), indent=2, default=float)


def test_kinematic_gives_the_committed_bytes():
    committed = json.loads((ROOT / "results" / "ye2023" / "design.json").read_text())
    base = load_problem(PROBLEMS / "ye2023.yaml")
    problem = with_settings(base, stroke={"judged": "kinematic"})
    assert problem.stroke.judged == "kinematic"
    figures = assess(problem, baseline_design(problem), problem.objective).figures()
    assert "loaded" not in figures
    assert _text(figures) == _text(committed["baseline"])
    r = search(problem)
    assert _text(r.design.as_dict()) == _text(committed["design"])
    assert _text(r.constraints) == _text(committed["constraints"])
