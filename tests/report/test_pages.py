"""Report pages: one page into several PDFs, and the notebook's Figure."""

import pytest

from optdesign import pipeline
from optdesign.model import Design, simulate
from optdesign.report.style import new_figure, pdf_pages, save

from ..conftest import TABLE2


def test_plot_kinematics_returns_the_page_as_a_figure():
    fig = pipeline.plot_kinematics(simulate(Design(**TABLE2), 360), "t")
    assert len(fig.axes) == 3 and fig.axes[0].get_title().startswith("t: stroke")


def test_one_page_saved_into_two_pdfs_is_a_page_of_each(tmp_path):
    with pdf_pages(tmp_path / "a.pdf") as a, pdf_pages(tmp_path / "b.pdf") as b:
        fig, ax = new_figure()
        ax.plot([0, 1], [0, 1])
        save((a, b), fig)
        assert a.get_pagecount() == b.get_pagecount() == 1


@pytest.mark.parametrize("frequencies", [[12.0, 21.0, 30.0], [30.0, 21.0, 12.0]])
def test_the_sweeps_mode_lines_are_marked_in_either_order(frequencies):
    """Issue 27 item 17: a reversed --sweep-frequency 30:12:3 lost the mode's lines on sweep.pdf.
    A mode at 30 Hz: 30 and 15 Hz lie in [12, 30]; 10 and 7.5 Hz do not."""
    from optdesign.report.loads_report import mode_marks

    assert mode_marks(30.0, frequencies) == [1, 2]
