"""Shared test data: the article's Table 2, problem-file variants, and the
expensive results that many tests read (computed once per session).

Tiers: ``make quick`` runs everything not marked ``slow`` (a real process, a
PDF or a full pipeline run); ``make test`` runs all of it. Where each slow
test's claim is checked in the quick tier: docs/validation.md, "Test tiers"."""

from pathlib import Path

import pytest
import yaml

from optdesign.model import Design

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"

# Table 2 of Ye et al. 2023, with the string length of its Section 4.
TABLE2 = dict(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)

# Monte Carlo builds of a test variant (the shipped files: 20000; the robust
# search judges its rounds on a quarter, at least 1000).
TEST_SAMPLES = 4000

# The trade-off of a test variant: two targets (the shipped files and the
# session's ye-fast, whose trade-off tests/cli/test_optimize_cli.py checks: all seven).
TEST_TRADEOFF = [0.8, 0.99]

# The cam of a quick ye2023 variant: a small transcription and march.
FAST_CAM = {"cam.nodes": 72, "cam.harmonics": 3, "cam.march_steps": 90}


# The session's expensive results, by the xdist group of their readers: under
# pytest-xdist (make test, make quick: -n 2 --dist loadgroup) every test that
# reads one runs on one worker, so each is computed once, not once per worker.
SHARED = {"ye_fast": "ye-fast", "run_all_folder": "ye-fast", "record": "ye-fast",
          "flight_choices": "flight-choices", "shipped_study": "shipped-studies",
          "max_tolerance_study": "max-tolerance"}


def pytest_configure(config):
    config.addinivalue_line("markers", "xdist_group(name): run on one pytest-xdist worker (loadgroup)")


def pytest_collection_modifyitems(items):
    """The readers of SHARED go to one worker; so do the tests of a module
    with a module-scoped fixture (a cam synthesis, a robust search), which
    each worker would otherwise compute again. The groups and the slow
    tests run first: xdist hands out the groups (largest first), then single
    tests in this order, so the two workers end on quick tests, together (a
    group keeps its file order: its module fixture is made once)."""
    for item in items:
        defs = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})  # pytest's, not public API
        shared = sorted({SHARED[f] for f in item.fixturenames if f in SHARED})
        if shared:
            item.add_marker(pytest.mark.xdist_group(shared[0]))
        elif any(d[-1].scope == "module" for d in defs.values()):
            item.add_marker(pytest.mark.xdist_group(item.module.__name__))
    items.sort(key=lambda item: not (item.get_closest_marker("slow") or item.get_closest_marker("xdist_group")))


def problem_file(folder, name="ye-fast", base="ye2023.yaml", **changes) -> Path:
    """Write FOLDER/NAME.yaml: problems/BASE renamed NAME, two starts, a
    Monte Carlo of TEST_SAMPLES builds, the TEST_TRADEOFF targets, and
    ``changes`` by dotted path (``**{"cam.nodes": 72}``; a missing section is
    made). The one way tests write a variant of a problem file."""
    data = yaml.safe_load((PROBLEMS / base).read_text())
    data["name"] = name
    data.setdefault("solver", {})["starts"] = 2
    if "tolerances" in data:
        data["tolerances"]["samples"] = TEST_SAMPLES
        data["tolerances"]["tradeoff_yields"] = TEST_TRADEOFF
    for path, value in changes.items():
        node = data
        *parents, last = path.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[last] = value
    f = Path(folder) / f"{name}.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


def minimal_file(folder, text: str | None = None, name="p.yaml") -> Path:
    """A problem file with only name: and design: (Table 2), or ``text``."""
    f = Path(folder) / name
    f.write_text(text if text is not None else "name: p\ndesign: {" + ", ".join(f"{k}: {v}" for k, v in TABLE2.items()) + "}\n")
    return f


@pytest.fixture
def table2() -> Design:
    return Design(**TABLE2)


@pytest.fixture(scope="session")
def ye2023():
    from optdesign.problem import load_problem

    return load_problem(PROBLEMS / "ye2023.yaml")


@pytest.fixture(scope="session")
def ye_fast(tmp_path_factory):
    """(problem file, Outcome): the optimize stage of ye2023 with two starts
    (and the quick cam of FAST_CAM, for run-all), in the library: no files."""
    from optdesign import pipeline
    from optdesign.problem import load_problem
    from optdesign.problem.schema import TRADEOFF_YIELDS

    f = problem_file(tmp_path_factory.mktemp("ye-fast"), **FAST_CAM,
                     **{"cam.designs": ["optimum"], "tolerances.tradeoff_yields": list(TRADEOFF_YIELDS)})
    return f, pipeline.optimize(load_problem(f))


@pytest.fixture(scope="session")
def run_all_folder(tmp_path_factory, ye_fast):
    """(problems folder, results/ye-fast, the problem names optimize searched):
    ONE run-all of the ye-fast problem. Read it, never write into it."""
    import optdesign.design.optimize as opt
    from optdesign import pipeline

    tmp = tmp_path_factory.mktemp("run-all")
    folder = tmp / "problems"
    folder.mkdir()
    (folder / "ye-fast.yaml").write_bytes(ye_fast[0].read_bytes())
    searched = []
    real = opt.search
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(opt, "search", lambda *a, **k: searched.append(a[0].name) or real(*a, **k))
        outcomes = pipeline.run_all(folder, tmp / "results", echo=lambda line: None,
                                    stages="optimize,cam,loads")  # the co-design: tests/cli/test_codesign_*.py
    assert [exc for _, exc in outcomes] == [None]
    return folder, tmp / "results" / "ye-fast", searched


@pytest.fixture(scope="session")
def flight_choices():
    """(problem, Choices): ye2023-flight, the shipped prototype, and its ranked catalogue
    search (design.optimize.choose: one design search per bearing), what its optimize ships."""
    from optdesign.design.optimize import choose
    from optdesign.problem import load_problem

    problem = load_problem(PROBLEMS / "ye2023-flight.yaml")
    return problem, choose(problem)


@pytest.fixture(scope="session")
def shipped_study():
    """name -> the session's od.Study of problems/NAME.yaml, made on first use: each result a
    shipped problem's tests share (its baseline cam, its loads) is computed once."""
    from optdesign.pipeline import Study
    from optdesign.problem import load_problem

    studies = {}

    def study(name: str) -> Study:
        if name not in studies:
            studies[name] = Study(load_problem(PROBLEMS / f"{name}.yaml"))
        return studies[name]

    return study


@pytest.fixture(scope="session")
def max_tolerance_study(tmp_path_factory):
    """The od.Study of a test variant of ye2023 (problem_file: two starts) under
    objective max_tolerance: its optimize outcome and its optimum's cam, each made once."""
    from optdesign.pipeline import Study
    from optdesign.problem import load_problem

    f = problem_file(tmp_path_factory.mktemp("max-tolerance"), objective="max_tolerance", **FAST_CAM)
    return Study(load_problem(f))


def tree(folder) -> dict:
    """relative path -> bytes of every file under ``folder``."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(Path(folder).rglob("*")) if p.is_file()}


def assert_same_outputs(a, b, clocked=None) -> None:
    """Folders ``a`` and ``b`` hold the same files, byte for byte, every one
    (no clock is written; ``clocked`` is accepted and ignored)."""
    files = lambda f: sorted(str(p.relative_to(f)) for p in f.rglob("*") if p.is_file())  # noqa: E731
    assert files(a) == files(b)
    for name in files(a):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
