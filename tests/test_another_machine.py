"""Another machine, emulated: a run whose inputs, or whose solver starts, move
by 1e-12 relative (the last digits another machine's libraries change) writes
the same bytes (precision.py: written precision, solved designs at 1e-9 mm)."""

import json

import yaml

from optdesign import precision
from optdesign.cli import main
from optdesign.design import candidates
from optdesign.design import search as search_module
from optdesign.problem import load_problem

from .conftest import problem_file

MOVES = (0.0, 1e-12, -1e-12)


def _moved(node, rel):
    """Every float of a YAML tree times (1 + rel); integers and text kept."""
    if isinstance(node, dict):
        return {k: _moved(v, rel) for k, v in node.items()}
    if isinstance(node, list):
        return [_moved(v, rel) for v in node]
    return node * (1 + rel) if isinstance(node, float) else node


def _file(folder, rel, **changes):
    f = problem_file(folder, **changes)
    f.write_text(yaml.safe_dump(_moved(yaml.safe_load(f.read_text()), rel)))
    return f


def test_simulate_with_its_inputs_moved_writes_the_same_bytes(tmp_path):
    files = []
    for i, rel in enumerate(MOVES):
        (tmp_path / str(i)).mkdir()
        f = _file(tmp_path / str(i), rel)
        assert main(["simulate", str(f), "--points", "720", "-o", str(tmp_path / str(i) / "out")]) == 0
        files.append([(tmp_path / str(i) / "out" / n).read_bytes() for n in ("kinematics.csv", "summary.json")])
    assert files[0] == files[1] == files[2]


def _record(result) -> str:
    return json.dumps(precision.tree({"design": result.design.as_dict(), "objective": result.objective,
                                      "constraints": result.constraints, "message": result.message}))


def test_the_design_search_with_its_starts_or_inputs_moved_finds_the_same_design(tmp_path, monkeypatch):
    """The optimum every later stage starts from is the same bits, and its record the same bytes."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    problem = load_problem(_file(tmp_path / "a", 0.0))
    base = search_module.search(problem)
    moved_inputs = search_module.search(load_problem(_file(tmp_path / "b", 1e-12)))
    monkeypatch.setattr(search_module, "starts", lambda p: [
        {k: v * (1 - 1e-12) for k, v in s.items()} for s in candidates.starts(p)])
    moved_starts = search_module.search(problem)
    assert base.success and base.design.as_dict() == moved_inputs.design.as_dict() == moved_starts.design.as_dict()
    assert _record(base) == _record(moved_inputs) == _record(moved_starts)
