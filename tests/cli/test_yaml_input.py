"""Problem files and --set: duplicate keys, deep nesting, booleans, odd numbers."""

import pytest

from optdesign.cli import main
from tests.conftest import PROBLEMS

YE = PROBLEMS / "ye2023.yaml"
DESIGN = "design: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\n"
DEEP = "notes: " + "[" * 1000 + "]" * 1000 + "\n"  # twice the depth the parser's recursion gives out at (500)


def run(tmp_path, capsys, text, *args):
    f = tmp_path / "p.yaml"
    f.write_text(text)
    code = main(["simulate", str(f), "--points", "360", "-o", str(tmp_path / "out"), *args])
    err = capsys.readouterr().err
    return code, err


@pytest.mark.parametrize("text,message", [
    ("name: p\ndesign:\n  r0: 1.7\n  r0: 1.8\n  r1: 1.2\n  r3: 1.9\n  d: 10.15\n  L: 34.7\n",
     "duplicate key 'r0' at line 4"),
    ("name: p\n" + DESIGN + DESIGN, "duplicate key 'design' at line 3"),
    ("name: p\ndesign: {r0: true, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\n", "design.r0: Value error, booleans are not numbers"),
    ("name: p\n" + DESIGN + "solver: {starts: true}\n", "solver.starts: Value error, booleans are not numbers"),
])
def test_bad_problem_files_exit_2_naming_the_key(tmp_path, capsys, text, message):
    code, err = run(tmp_path, capsys, text)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err


def test_deep_nesting_is_one_line_not_a_recursion_traceback(tmp_path, capsys):
    code, err = run(tmp_path, capsys, "name: p\n" + DESIGN + DEEP)
    assert code == 2 and "nested too deeply" in err and len(err.strip().splitlines()) == 1, err


def test_deep_nesting_in_run_all_does_not_stop_later_problems(tmp_path, capsys, monkeypatch):
    import optdesign.pipeline as pipeline

    folder = tmp_path / "problems"
    folder.mkdir()
    (folder / "a.yaml").write_text("name: a\n" + DESIGN + DEEP)
    (folder / "b.yaml").write_text("name: b\n" + DESIGN)
    ran = []
    monkeypatch.setattr(pipeline.runall, "STEPS", [pipeline.Step("note", lambda run: ran.append(run.problem.name) or "")])
    assert main(["run-all", str(folder), "--results", str(tmp_path / "results"), "-j", "1"]) == 2  # in this process
    assert ran == ["b"]
    assert "nested too deeply" in capsys.readouterr().err


@pytest.mark.parametrize("item,message", [
    ("r0=1_7", "--set 'r0=1_7': '1_7' is not a number"),  # Python's float() reads 17
    ("r0=nan", "--set 'r0=nan': 'nan' is not a number"),
    ("r0=-1", "--set r0: Input should be greater than or equal to 0.000001"),
    ("r0=8", "--set r0: baseline 8 lies outside bounds.r0"),
])
def test_set_errors_name_the_option(tmp_path, capsys, item, message):
    code = main(["simulate", str(YE), "--set", item, "-o", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err


def test_set_reads_plain_decimal_numbers(tmp_path):
    from optdesign.problem import parse_overrides

    assert parse_overrides(["r0=1.7", "d=1e1", "L=+34.", "r3=.5"]) == {"r0": 1.7, "d": 10.0, "L": 34.0, "r3": 0.5}


@pytest.mark.parametrize("text, value", [("012", 12), ("0o17", 15), ("0x1F", 31), ("20", 20)])
def test_integers_read_as_yaml_1_2_reads_them(tmp_path, text, value):
    """Found by a hostile user: YAML 1.1 (PyYAML) read d: 012 as octal, 10 mm,
    while --set d=012 gave 12; YAML 1.2 and the JSON Schema read twelve."""
    from optdesign.problem import load_problem

    f = tmp_path / "p.yaml"
    f.write_text(f"name: p\ndesign: {{r0: 1.7, r1: 1.2, r3: 1.9, d: 010.15, L: 34.7}}\nsolver: {{starts: {text}}}\n")
    p = load_problem(f)
    assert p.solver.starts == value and p.design.d == 10.15


def test_an_explicit_int_tag_on_text_is_one_line(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("name: p\ndesign: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\nsolver: {starts: !!int 0b11}\n")
    assert main(["simulate", str(f), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'0b11' is not a YAML 1.2 integer" in err, err


@pytest.mark.parametrize("text", ["1:30", "0b11", "1_7"])
def test_yaml_1_1_number_forms_are_refused_not_converted(tmp_path, capsys, text):
    """r0: 1:30 was 90 (base 60) and 0b11 was 3 mm to YAML 1.1: text to YAML 1.2, so one line, exit 2."""
    f = tmp_path / "p.yaml"
    f.write_text(f"name: p\ndesign: {{r0: {text}, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}}\n")
    assert main(["simulate", str(f), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "design.r0" in err and text in err, err


def test_an_exponent_without_a_dot_is_a_number_as_in_yaml_1_2(tmp_path):
    """5e-3 and 2E1 are numbers to YAML 1.2 and to the JSON Schema the files
    name; PyYAML (YAML 1.1) would read them as text and the schema refuse them."""
    from optdesign.errors import UserError
    from optdesign.problem import load_problem

    f = tmp_path / "p.yaml"
    f.write_text("name: p\ndesign: {r0: 17e-1, r1: 1.2, r3: 1.9, d: 1015E-2, L: 34.7}\n"
                 "tolerances: {r0: 5e-3}\n")
    p = load_problem(f)
    assert (p.design.r0, p.design.d, p.tolerances.r0) == (1.7, 10.15, 0.005)
    f.write_text("name: p\ndesign: {r0: '17e-1', r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\n")  # quoted: still text
    with pytest.raises(UserError, match="remove the quotes"):
        load_problem(f)


@pytest.mark.parametrize("path, message", [
    ("/dev/zero", "cannot read problem file: not a regular file"),  # read without end: 24 GB, then the OOM killer
    (".", "cannot read problem file: a folder"),
])
def test_a_problem_file_that_is_not_a_file_is_refused_before_it_is_read(tmp_path, capsys, path, message):
    """Found by a hostile user: `simulate /dev/zero` read until the machine ran out of memory."""
    assert main(["simulate", path, "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err


def test_a_problem_file_larger_than_the_limit_is_one_line(tmp_path, capsys):
    from optdesign.limits import INPUT_FILE_BYTES

    f = tmp_path / "big.yaml"
    f.write_text("name: big\n" + "#" * INPUT_FILE_BYTES + "\n")
    assert main(["simulate", str(f), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"more than the {INPUT_FILE_BYTES}" in err, err


def test_an_output_path_the_file_system_refuses_is_one_line_exit_2(tmp_path, capsys):
    """A folder name longer than the file system allows (found by a hostile user: a traceback, exit 1)."""
    from tests.conftest import minimal_file

    out = tmp_path / ("a" * 300)
    assert main(["simulate", str(minimal_file(tmp_path)), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "File name too long" in err and "Traceback" not in err, err


def test_a_waveform_that_is_not_a_file_is_refused_before_it_is_read():
    from optdesign.cam.waveform import load_waveform
    from optdesign.errors import UserError

    with pytest.raises(UserError, match="/dev/zero: cannot read waveform: not a regular file"):
        load_waveform("/dev/zero")


@pytest.mark.parametrize("args, message", [
    (["sweep", "{f}", "--param", "r0", "--values", "1:2:3", "--set", "r0=1.5"], "--set r0: the sweep sets r0"),
    (["simulate", "{f}", "-o", "{t}/x", "--results", "{t}/y"], "argument --results: not allowed with argument -o"),
])
def test_options_that_would_be_ignored_are_refused(tmp_path, capsys, args, message):
    """Found by a hostile user: --set of the swept field, and --results beside -o, were silently ignored."""
    from tests.conftest import minimal_file

    f = minimal_file(tmp_path)
    try:
        code = main([a.format(f=f, t=tmp_path) for a in args])
    except SystemExit as exc:  # argparse's own errors exit from parse_args, as in a real process
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()


@pytest.mark.parametrize("value, message", [
    ("!!float abc", "'abc' is not a YAML 1.2 float"),
    ("!!float ''", "'' is not a YAML 1.2 float"),
    ("!!float '1:30'", "'1:30' is not a YAML 1.2 float"),  # YAML 1.1: 90 (base 60)
    ("!!int 1_0", "'1_0' is not a YAML 1.2 integer"),  # Python's int(): 10
    ("!!bool maybe", "'maybe' is not a YAML 1.2 boolean"),
    ("!!bool yes", "'yes' is not a YAML 1.2 boolean"),
    ("!!timestamp 'x'", "'x' is not a YAML 1.2 value"),
])
def test_explicit_tags_read_only_what_yaml_1_2_reads(tmp_path, capsys, value, message):
    """Found by a hostile user (issue 27, items 7 and 15): explicit tags crashed
    the loader (exit 1) or read YAML 1.1 forms (!!float '1:30' was 90)."""
    code, err = run(tmp_path, capsys, f"name: p\n{DESIGN}solver: {{seed: {value}}}\n")
    assert code == 2 and message in err and "line 3" in err and err.count("\n") == 1, err


def test_yes_is_text_not_true_as_in_yaml_1_2(tmp_path, capsys):
    """regenerative: yes was read as true (YAML 1.1); YAML 1.2 reads text, which the schema refuses."""
    code, err = run(tmp_path, capsys, f"name: p\n{DESIGN}loads: {{motor: {{regenerative: yes}}}}\n")
    assert code == 2 and "loads.motor.regenerative" in err and err.count("\n") == 1, err


def test_merge_keys_give_defaults_the_mapping_overrides(tmp_path):
    """YAML merge keys got 'could not determine a constructor' (issue 27's leftovers)."""
    from optdesign.problem import load_problem

    f = tmp_path / "p.yaml"
    f.write_text("name: p\ndesign:\n  <<: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}\n  d: 10.2\n")
    p = load_problem(f)
    assert (p.design.r0, p.design.d) == (1.7, 10.2)
