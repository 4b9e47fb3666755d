"""One real `optdesign codesign` run (issue 13, item 5) on the smallest settings
that still design: a few starts, 16 NLP nodes, 200 judged builds."""

import json
import re

import numpy as np
import pytest
import yaml

from optdesign.cli import main
from tests.conftest import PROBLEMS


def small_problem(folder):
    data = yaml.safe_load((PROBLEMS / "ye2023.yaml").read_text())
    data.update(name="ye-codesign", plots=[["r1", "r3"]])
    data["solver"].update(starts=1, nodes=30)
    data["tolerances"].update(samples=500)
    data["cam"].update(nodes=48, harmonics=3, march_steps=90)
    data["robust"] = {"nodes": 16, "samples": 200}
    f = folder / "ye-codesign.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


@pytest.mark.slow
def test_codesign_writes_its_folder_and_is_never_worse_than_the_sequential_route(tmp_path, capsys):
    from optdesign.cam.simulate import simulate_cam
    from optdesign.geometry.support import FourierSupport
    from optdesign.model import Design

    f = small_problem(tmp_path)
    assert main(["codesign", str(f), "--results", str(tmp_path / "r")]) == 0, capsys.readouterr().err
    line = capsys.readouterr().out.strip()
    out = tmp_path / "r" / "ye-codesign" / "codesign"
    assert sorted(p.name for p in out.iterdir()) == ["codesign.json", "codesign.pdf", "profile.csv", "profile.dxf",
                                                    "profile.svg", "sequential"]
    rec = json.loads((out / "codesign.json").read_text())
    y, seq = rec["yield"], rec["sequential"]

    def keys(node):  # every key of the record, nested
        if isinstance(node, dict):
            for k, v in node.items():
                yield k
                yield from keys(v)
        elif isinstance(node, list):
            for v in node:
                yield from keys(v)

    # No clock in the record: two runs give the same bytes (solver times go to stdout only).
    assert not [k for k in keys(rec) if "time" in k], [k for k in keys(rec) if "time" in k]
    assert y["samples"] == 200 and seq["yield"]["samples"] == 200
    # The one line says what codesign.json says, and where.
    assert re.fullmatch(rf"ye-codesign codesign: yield {100 * y['yield']:.2f} % .* p95 stuck/slack "
                        rf"{rec['stuck_slack_um']['p95']:.1f} um \(sequential {seq['stuck_slack_um']['p95']:.1f} um"
                        rf" at .*-> {re.escape(str(out))}", line), line
    assert ("below the target yield" in line) == (not rec["meets_target"]), line
    # Never worse than its warm start, as the Monte Carlo judges both.
    assert y["yield"] >= seq["yield"]["yield"] - 0.5 / 200
    assert rec["stuck_slack_um"]["p95"] <= seq["stuck_slack_um"]["p95"]
    # The record's nominal figure is the forward simulator's for the design and support function it names.
    sf = rec["support_function"]
    k = simulate_cam(FourierSupport(np.array(sf["a"]), np.array(sf["b"])), Design(**rec["design"]), 720)
    # (The record holds lengths at 1e-6 mm and the peak at 1e-4 um: 2.8e-5 um apart today.)
    assert 1e3 * k.stuck_slack_peak == pytest.approx(rec["stuck_slack_um"]["nominal"], abs=1e-3)
    # The profile in the cam's conventions: at least 720 points, counter-clockwise.
    xy = np.loadtxt(out / "profile.csv", delimiter=",", skiprows=1)
    assert len(xy) >= 720
    x, y2 = xy[:, 0], xy[:, 1]
    assert 0.5 * np.sum(x * np.roll(y2, -1) - np.roll(x, -1) * y2) > 0
    assert (out / "sequential" / "profile.csv").is_file()


def test_a_design_every_command_refuses_is_exit_2_before_any_work(tmp_path, capsys):
    """The article's route starts from the problem's design: one beyond the
    model (a stroke of a full turn) is refused as simulate refuses it, not
    dropped from the record while the command reports a success."""
    args = ["--set", "r0=3.0", "--set", "r1=0.6", "--set", "r3=0.1"]
    outs = {}
    for cmd in ("simulate", "codesign"):
        assert main([cmd, str(PROBLEMS / "ye2023.yaml"), *args, "-o", str(tmp_path / cmd)]) == 2
        outs[cmd] = capsys.readouterr().err
    assert outs["codesign"] == outs["simulate"] and "full turn" in outs["codesign"], outs
    assert len(outs["codesign"].strip().splitlines()) == 1 and list(tmp_path.iterdir()) == []
