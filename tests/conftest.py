from pathlib import Path

import pytest

from optdesign.model import Design

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"

# Table 2 of Ye et al. 2023, with the string length of its Section 4.
TABLE2 = dict(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)


@pytest.fixture
def table2() -> Design:
    return Design(**TABLE2)


@pytest.fixture(scope="session")
def ye2023():
    from optdesign.problem import load_problem

    return load_problem(PROBLEMS / "ye2023.yaml")


def assert_same_outputs(a, b, clocked=None) -> None:
    """Folders ``a`` and ``b`` hold the same files, byte for byte, every one
    (no clock is written; ``clocked`` is accepted and ignored)."""
    files = lambda f: sorted(str(p.relative_to(f)) for p in f.rglob("*") if p.is_file())  # noqa: E731
    assert files(a) == files(b)
    for name in files(a):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
