"""Waveform CSV files as editors write them."""

import numpy as np

from optdesign.cam.waveform import load_waveform


def _csv(prefix: str) -> str:
    rows = [f"{a},{10 * np.sin(np.radians(a)):.6f}" for a in range(0, 360, 10)]
    return prefix + "alpha_deg,flap_deg\n" + "\n".join(rows) + "\n"


def test_a_csv_with_a_utf8_bom_loads_as_without(tmp_path):
    plain, bom = tmp_path / "plain.csv", tmp_path / "bom.csv"
    plain.write_text(_csv(""), encoding="utf-8")
    bom.write_bytes(b"\xef\xbb\xbf" + _csv("").encode())  # as Excel's "CSV UTF-8" saves it
    a0, f0 = load_waveform(plain)
    a1, f1 = load_waveform(bom)
    np.testing.assert_array_equal(a1, a0)
    np.testing.assert_array_equal(f1, f0)
    assert a0.size == 36
