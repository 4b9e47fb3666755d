"""The report's page of the stroke in flight: each design's judged loaded
stroke against frequency, the band, the wingtip limit and each mode / n in view."""

from optdesign.model import Design
from optdesign.problem import load_problem
from optdesign.report.flight_report import flight_page
from tests.conftest import PROBLEMS, TABLE2


def test_the_page_shows_the_band_the_limit_and_the_modes():
    problem = load_problem(PROBLEMS / "ye2023-flight.yaml")
    f = [2.0, 10.0, 25.0]
    flight = {"Table 2": {"frequency_hz": f, "stroke_loaded_deg": [164.8, 165.5, 171.7], "judged_ok": [True] * 3,
                          "stroke_kinematic_deg": 159.3, "mode_hz": 148.8},
              "loaded optimum": {"frequency_hz": f, "stroke_loaded_deg": [158.0, 160.1, 169.2],
                                 "judged_ok": [True, True, False], "stroke_kinematic_deg": 155.9, "mode_hz": 99.2}}
    figs = []

    class Pages(list):
        savefig = figs.append

    flight_page(Pages(), problem, flight, Design(**TABLE2))
    (ax,) = figs[0].axes
    assert ax.get_xlabel() == "crank frequency [Hz]" and "[deg]" in ax.get_ylabel()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0] == "band 159-161 deg" and labels[1].startswith("wingtip limit 197.6 deg")
    assert any("mode 99.2 Hz" in t for t in labels) and any("mode 149 Hz" in t for t in labels)
    # mode / n between 2 and 25 Hz for n = 1..8: 99.2 / 4..8 (5 lines) and 148.8 / 6..8 (3 lines)
    assert len([ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]) == 8
