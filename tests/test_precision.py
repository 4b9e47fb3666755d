"""Every written number is rounded at the precision its quantity states
(optdesign/precision.py, docs/outputs.md "Precision")."""

import json

import numpy as np

from optdesign import precision
from optdesign.output import OutputDir


def test_each_name_states_its_unit():
    assert precision.unit_of("x_mm") == "mm" and precision.unit_of("stroke_left_deg") == "deg"
    assert precision.unit_of("stuck_slack_peak_um") == "um" and precision.unit_of("tension_left_N") == "N"
    assert precision.unit_of("r0") == "mm" and precision.unit_of("d_right") == "mm"  # the design's lengths
    assert precision.unit_of("stroke_deg_per_mm") == precision.RATE  # a rate is not a length
    assert precision.unit_of("yield") is None and precision.unit_of("design") is None


def test_values_are_rounded_at_the_stated_decimals_and_never_minus_zero():
    assert precision.text(102.39543796980615, "um") == "102.3954"
    assert precision.text(11.69999999988568, "mm") == "11.7"
    assert precision.text(159.0000000006978, "deg") == "159"
    assert precision.text(-2.6e-11, "mm") == "0"  # solver noise below the precision
    assert precision.text(0.7866666666657607) == "0.78666667"  # 8 significant digits
    assert precision.text(4.674689868541613e-07) == "4.6746899e-07"


def test_a_json_tree_is_rounded_by_its_keys_and_records():
    data = {"design": {"r0": 1.1391845816100632, "L": np.float64(35.69058944971917)},
            "stuck_slack_um": {"p95": 23.971234567},
            "sensitivities": {"d": {"stroke_deg_per_mm": 12.345678901234}},
            "constraints": [{"unit": "mm", "value": 7.499999999260222, "margin": 7.4e-10,
                             "normalised_margin": 9.86e-11, "active": np.bool_(True)}],
            "samples": np.int64(5000), "curve": np.array([0.1234567890123])}
    assert precision.tree(data) == {
        "design": {"r0": 1.139185, "L": 35.690589},
        "stuck_slack_um": {"p95": 23.9712},
        "sensitivities": {"d": {"stroke_deg_per_mm": 12.345679}},
        "constraints": [{"unit": "mm", "value": 7.5, "margin": 0.0, "normalised_margin": 0.0, "active": True}],
        "samples": 5000, "curve": [0.12345679]}


def test_noise_in_the_last_digits_does_not_reach_the_files(tmp_path):
    """The same columns and record, moved by 1e-12 relative (another machine's
    last digits), write the same bytes. (A value flips only if it lies within
    the move of a rounding boundary: odds of |move| / precision, 2e-4 at most here.)"""
    rng = np.random.default_rng(7)
    cols = {"alpha_deg": rng.uniform(0, 360, 500), "x_mm": rng.uniform(-2, 2, 500),
            "stuck_slack_um": rng.uniform(-300, 300, 500), "tension_left_N": rng.uniform(0, 9, 500),
            "yield": rng.uniform(0, 1, 500)}
    texts = []
    for shift in (0.0, 1e-12, -1e-12):
        moved = {k: v * (1 + shift) for k, v in cols.items()}
        with OutputDir(tmp_path / f"run{shift}") as out:
            out.write_csv("t.csv", moved)
            out.write_json("t.json", {k: v[:50] for k, v in moved.items()})
        texts.append([(tmp_path / f"run{shift}" / n).read_bytes() for n in ("t.csv", "t.json")])
    assert texts[0] == texts[1] == texts[2]
    back = json.loads(texts[0][1])
    assert back["x_mm"] == [round(float(v), 6) for v in cols["x_mm"][:50]]


def test_fixed_decimals_for_svg_never_write_minus_zero():
    assert precision.fixed(-1e-9, "mm") == "0.000000" and precision.fixed(1.25, "mm") == "1.250000"
