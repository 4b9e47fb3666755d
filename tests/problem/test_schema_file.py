"""Editors validate problem files while typing: problems/schema.json is the
schema `optdesign schema` prints, and each problem file points at it."""

from optdesign.cli import main

from ..conftest import PROBLEMS

FIRST_LINE = "# yaml-language-server: $schema=schema.json"


def test_schema_json_equals_what_optdesign_schema_prints(capsys):
    assert main(["schema"]) == 0
    printed = capsys.readouterr().out
    stored = (PROBLEMS / "schema.json").read_text(encoding="utf-8")
    assert stored == printed, "problems/schema.json is stale: run `make schema` and commit it"


def test_every_problem_file_names_the_schema_on_its_first_line():
    files = sorted(PROBLEMS.glob("*.yaml"))
    assert files
    for f in files:
        first = f.read_text(encoding="utf-8").splitlines()[0]
        assert first == FIRST_LINE, f"{f.name}: first line must be {FIRST_LINE!r}"
