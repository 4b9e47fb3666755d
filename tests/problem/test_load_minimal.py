"""A problem file with only name: and design: is enough for simulate."""

import pytest

from optdesign.errors import UserError
from optdesign.problem import load_problem


def write(tmp_path, text, name="p.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = "name: t\ndesign: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\n"


def test_minimal_file_loads(tmp_path):
    assert load_problem(write(tmp_path, GOOD)).design.r3 == 1.9


@pytest.mark.parametrize(
    "text,message",
    [
        ("name: t\ndesign: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15}\n", "design.L: required field is missing"),
        ("name: t\ndesign: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7, r2: 1}\n", "design.r2: unknown key"),
        ("name: t\ndesing: {}\n", "did you mean 'design'"),
        ("name: t\ndesign: {r0: .nan, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\n", "design.r0: Input should be a finite number"),
        ("name: t\ndesign: {r0: 1.7, r1: 1.2, r3: 1.9, d: .inf, L: 34.7}\n", "design.d: Input should be a finite number"),
        ("name: t\ndesign: {r0: one, r1: 1.2, r3: 1.9, d: 10, L: 34.7}\n", "design.r0: Input should be a valid number"),
        ("- a\n- b\n", "top level must be a mapping"),
        ("", "top level must be a mapping of keys, got empty"),
        ("name: t\ndesign: [1, 2\n", "YAML syntax error at line"),
        ("name: 't x'\ndesign: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\n", "name: String should match"),
        (GOOD + "tolerances: {tradeoff_yields: [0.9, 0.8]}\n", "tolerances.tradeoff_yields: Value error, yields must rise"),
        (GOOD + "tolerances: {tradeoff_yields: [0.5, 1.0]}\n", "tradeoff_yields: Value error, each yield must lie"),
        (GOOD + "tolerances: {tradeoff_yields: []}\n", "tolerances.tradeoff_yields: Tuple should have at least 1"),
    ],
)
def test_malformed_files_give_one_line(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(UserError) as info:
        load_problem(path)
    msg = str(info.value)
    assert msg.startswith(str(path) + ": ")
    assert message in msg
    assert "\n" not in msg


def test_missing_file(tmp_path):
    with pytest.raises(UserError, match="cannot read problem file: No such file"):
        load_problem(tmp_path / "nope.yaml")


def test_the_tradeoff_traces_the_files_targets(tmp_path):
    """tolerances.tradeoff_yields: the targets of tradeoff.csv, in order (default: seven, 50 to 99.9 %)."""
    from optdesign.design.robust import tradeoff
    from optdesign.problem.schema import TRADEOFF_YIELDS

    class Searcher:  # the robust search, answering each target with its own number
        def __init__(self, problem):
            self.problem = problem

        def smallest_k(self, target, obj_tol):
            return target, None

    mine = load_problem(write(tmp_path, GOOD + "tolerances: {tradeoff_yields: [0.6, 0.9, 0.97]}\n"))
    assert [y for y, _ in tradeoff(Searcher(mine))] == [0.6, 0.9, 0.97]
    assert [y for y, _ in tradeoff(Searcher(load_problem(write(tmp_path, GOOD))))] == list(TRADEOFF_YIELDS)
