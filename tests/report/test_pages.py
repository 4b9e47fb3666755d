"""Report pages: one page into several PDFs, and the notebook's Figure."""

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
