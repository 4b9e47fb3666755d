"""What research software carries: a version, a licence, a citation, a changelog."""

from importlib.metadata import version

import pytest
import yaml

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
