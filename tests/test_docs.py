"""The README a newcomer reads: short, its minimal problem file works, and
its links lead somewhere (the reference lives in docs/)."""

import re

import numpy as np
import pytest
import yaml

from optdesign.model import simulate
from optdesign.problem import design_of, load_problem

from .conftest import ROOT, TABLE2

README = (ROOT / "README.md").read_text(encoding="utf-8")
DOCS = ("cli.md", "outputs.md", "methods.md", "problem-file.md", "validation.md", "model.md")


def test_the_readme_is_short():
    assert len(README.splitlines()) <= 200


def test_the_readmes_minimal_problem_file_is_docs_minimal_yaml_and_simulates(tmp_path):
    (block,) = re.findall(r"```yaml\n(.*?)```", README, re.S)
    shown = tmp_path / "shown.yaml"
    shown.write_text(block)
    f = ROOT / "docs" / "minimal.yaml"
    assert yaml.safe_load(block) == yaml.safe_load(f.read_text())
    problem = load_problem(f)
    assert load_problem(shown) == problem and problem.design.model_dump() == TABLE2
    k = simulate(design_of(problem), 720)
    assert np.degrees(k.stroke_left) == pytest.approx(159.338, abs=5e-3)  # Table 2's stroke (docs/validation.md)


def test_every_local_link_of_the_readme_and_docs_exists():
    for page in [ROOT / "README.md", *(ROOT / "docs" / n for n in DOCS)]:
        text = page.read_text(encoding="utf-8")
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", text):
            assert (page.parent / target).exists(), f"{page.name}: broken link {target}"


def test_the_code_cites_model_notes_sections_that_docs_model_md_has():
    model = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    cited = set()
    for f in (ROOT / "optdesign").rglob("*.py"):
        cited |= set(re.findall(r"model notes,? section (\d+)", f.read_text(encoding="utf-8")))
    assert cited, "no citation found: the pattern is stale"
    for n in sorted(cited):
        assert re.search(rf"^## {n}\. ", model, re.M), f"docs/model.md has no section {n}"
