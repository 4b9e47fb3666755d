"""What research software carries: a version, a licence, a citation, a changelog."""

from importlib.metadata import version

import pytest
import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

import optdesign
from optdesign.cli import main

from .conftest import ROOT


def test_version_option_prints_the_package_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.strip() == f"optdesign {optdesign.__version__}"
    assert version("optdesign") == optdesign.__version__  # pyproject.toml and the package agree


def test_citation_cites_this_version_and_the_article():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["cff-version"] == "1.2.0" and cff["version"] == optdesign.__version__
    assert cff["license"] == "MIT"
    (article,) = cff["references"]
    assert article["doi"] == "10.3390/app132413209"  # as the article's own text gives it
    assert [a["family-names"] for a in article["authors"]] == ["Ye", "Liu", "Cui", "Wang", "Wu"]


def test_licence_and_changelog():
    assert (ROOT / "LICENSE").read_text(encoding="utf-8").startswith("MIT License")
    log = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    assert "## [Unreleased]" in log and f"## [{optdesign.__version__}]" in log


def _pins() -> dict[str, str]:
    """{normalised name: version} of requirements.lock."""
    out = {}
    for line in (ROOT / "requirements.lock").read_text(encoding="utf-8").splitlines():
        if line and not line.startswith((" ", "#")):
            name, _, pinned = line.partition("==")
            out[canonicalize_name(name)] = pinned.strip()
    return out


def test_the_lock_pins_every_dependency_within_pyprojects_ranges():
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    pins = _pins()
    for text in project["dependencies"] + project["optional-dependencies"]["test"]:
        req = Requirement(text)
        name = canonicalize_name(req.name)
        assert name in pins, f"requirements.lock does not pin {name}"
        assert req.specifier.contains(pins[name]), f"{name}=={pins[name]} is outside {req.specifier}"


def test_the_venv_is_installed_from_the_lock_and_readme_names_its_versions():
    make = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert "-r requirements.lock" in make and "--no-deps -e ." in make
    readme, pins = (ROOT / "README.md").read_text(encoding="utf-8"), _pins()
    for name in ("casadi", "numpy", "scipy", "cvxpy", "clarabel", "matplotlib", "ezdxf", "pydantic"):
        assert f"{name} {pins[name]}" in readme, f"README.md does not say {name} {pins[name]}"
