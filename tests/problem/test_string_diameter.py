"""string.diameter (issue 24): design radii are part radii; the closure runs at
the pitch radii r + t/2 where the line's centre line wraps."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from optdesign.design.yield_ import draw_parts
from optdesign.errors import UserError
from optdesign.model import simulate
from optdesign.problem import design_of, load_problem, parse_problem
from optdesign.problem.pitch import as_read

from ..conftest import PROBLEMS, TABLE2, problem_file

T_LINE = 0.2


def _by_hand_stroke_deg(r0, r1, r3, d, L, points=200_000):
    """The left loop's taut angle (model notes section 2), written out here:
    roller at (-d, 0), bearing at r0 (cos a, sin a); A on the external common
    tangent, D on the crossed one, both at gamma + acos(offset / distance)."""
    a = np.linspace(0.0, 2.0 * np.pi, points, endpoint=False)
    dx, dy = r0 * np.cos(a) + d, r0 * np.sin(a)
    dist, gamma = np.hypot(dx, dy), np.arctan2(dy, dx)
    phi_a, phi_d = gamma + np.arccos((r1 - r3) / dist), gamma + np.arccos((r1 + r3) / dist)
    free = np.sqrt(dist**2 - (r1 - r3) ** 2) + np.sqrt(dist**2 - (r1 + r3) ** 2) + r3 * (np.pi + phi_a - phi_d)
    theta = 0.5 * (phi_a + phi_d) + (L - free) / (2.0 * r1)
    return np.degrees(theta.max() - theta.min())


def test_stroke_of_a_thick_line_is_the_closure_at_pitch_radii():
    t = 0.2
    p = parse_problem({"name": "t", "design": dict(TABLE2), "string": {"diameter": t}})
    stroke = np.degrees(simulate(design_of(p)).stroke_left)
    # Table 2's parts (r1 1.2, r3 1.9) under a 0.2 mm line wrap at 1.3 and 2.0.
    hand = _by_hand_stroke_deg(1.7, 1.3, 2.0, 10.15, 34.7)
    assert stroke == pytest.approx(hand, abs=1e-6)
    assert stroke == pytest.approx(146.8, abs=0.05)  # the figure
    assert _by_hand_stroke_deg(**TABLE2) == pytest.approx(159.34, abs=0.01)  # and the line of no thickness
    assert as_read(p).design.r1 == 1.2 and p.design.r1 == pytest.approx(1.3)


def test_zero_diameter_is_the_problem_as_before():
    plain = load_problem(PROBLEMS / "ye2023.yaml")
    data = plain.model_dump(exclude_unset=True)
    zero = parse_problem({**data, "string": {"diameter": 0.0}}, "zero")
    assert zero.model_dump(exclude={"string"}) == plain.model_dump(exclude={"string"})
    assert as_read(zero) is zero
    k0, k = simulate(design_of(zero)), simulate(design_of(plain))
    assert np.array_equal(k0.stuck_slack, k.stuck_slack) and k0.stroke_left == k.stroke_left
    left, right = draw_parts(design_of(zero), zero, 50)
    left1, right1 = draw_parts(design_of(plain), plain, 50)
    assert np.array_equal(left, left1) and np.array_equal(right, right1)


@pytest.mark.slow
def test_committed_simulate_result_unchanged_at_zero_diameter(tmp_path):
    f = problem_file(tmp_path, name="ye2023", **{"string.diameter": 0.0})
    run = subprocess.run([sys.executable, "-m", "optdesign", "simulate", str(f), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    committed = Path(PROBLEMS.parent / "results" / "ye2023" / "baseline" / "kinematics.csv")
    assert (tmp_path / "out" / "kinematics.csv").read_bytes() == committed.read_bytes()


def test_line_diameter_tolerance_moves_both_pitch_radii_by_half():
    data = {"name": "t", "design": dict(TABLE2), "string": {"diameter": 0.2, "tolerance": 0.02},
            "tolerances": {"r0": 0, "r1": 0, "r3": 0, "d": 0, "L": 0}}
    p = parse_problem(data)
    left, right = draw_parts(design_of(p), p, 2000, seed=1)
    e1, e3 = left[1] - 1.3, left[2] - 2.0
    assert np.allclose(e1, e3) and np.allclose(right, left)
    assert 0.0095 < np.abs(e1).max() <= 0.01  # half of +-0.02
    assert np.allclose(left[[0, 3, 4]], np.array([[1.7], [10.15], [34.7]]))


def test_line_thicker_than_the_roller_is_one_line():
    with pytest.raises(UserError, match=r"string\.diameter: a 1 mm line is thicker than the roller of design\.r1"):
        parse_problem({"name": "t", "design": dict(TABLE2, r1=0.45), "string": {"diameter": 1.0}}, "f.yaml")


def test_line_thicker_than_the_roller_exits_2(tmp_path, capsys):
    from optdesign.cli import main

    f = problem_file(tmp_path, **{"design.r1": 0.45, "bounds.r1.lower": 0.45, "string.diameter": 1.0})
    assert main(["simulate", str(f), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "string.diameter: a 1 mm line is thicker than the roller" in err, err


def test_a_sweeps_values_are_part_radii_like_the_files():
    from optdesign.pipeline.stages import sweep

    p = parse_problem({"name": "t", "design": dict(TABLE2), "string": {"diameter": T_LINE}})
    s = sweep(p, "r1", [1.2, 1.0], points=720)
    assert s.runs[0].stroke_left == pytest.approx(simulate(design_of(p), 720).stroke_left, abs=1e-12)
    assert list(s.values) == pytest.approx([1.3, 1.1])  # written at pitch, as every result's radii


def test_a_changed_copy_of_a_pitched_problem_keeps_its_change_as_read(tmp_path):
    # pydantic's model_copy keeps the private file copy: as_read must not bring back the old radii
    p = parse_problem({"name": "t", "design": {"r0": 1.7, "r1": 1.2, "r3": 1.9, "d": 10.15, "L": 34.7},
                       "string": {"diameter": 0.2}}, "t.yaml")
    changed = p.model_copy(update={"design": p.design.model_copy(update={"r1": 1.5})})
    assert as_read(changed).design.r1 == pytest.approx(1.4)
    assert as_read(p).design.r1 == 1.2
