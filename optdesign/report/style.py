"""Shared plot settings: deterministic PDFs from plain Figure objects.

No pyplot: importing optdesign leaves matplotlib's backend (and a notebook's
inline figures) alone, and no figure lingers in pyplot's registry.
"""

import numpy as np
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure
from matplotlib.layout_engine import PlaceHolderLayoutEngine

PDF_METADATA = {"Creator": "optdesign", "Producer": "optdesign", "CreationDate": None}
CRANK_TICKS = np.arange(0, 361, 60)


def pdf_pages(path) -> PdfPages:
    """A multi-page PDF whose bytes depend only on what is drawn."""
    return PdfPages(path, metadata=PDF_METADATA)


def crank_axis(ax) -> None:
    ax.set_xlabel("crank angle α [deg]")
    ax.set_xlim(0, 360)
    ax.set_xticks(CRANK_TICKS)
    ax.grid(True, alpha=0.3)


# Fixed margins (figure fractions) of every report page. A layout engine
# (constrained layout) made each savefig draw the page twice and lay it out
# each time: half of the cost of writing the PDFs.
MARGINS = dict(left=0.1, right=0.97, bottom=0.09, top=0.92, hspace=0.35, wspace=0.28)


def new_figure(rows=1, cols=1, **kw):
    """(Figure, axes) like pyplot.subplots, without pyplot, at MARGINS
    (``constrained_layout=False``: the caller places the axes itself)."""
    figsize = kw.pop("figsize", (8.27, 5.8))
    ours = kw.pop("constrained_layout", True)
    fig = Figure(figsize=figsize)
    if ours:
        fig.subplots_adjust(**MARGINS)
    sub = {k: kw.pop(k) for k in ("height_ratios", "width_ratios") if k in kw}
    return fig, fig.subplots(rows, cols, gridspec_kw=sub or None, **kw)


def save(pages, fig) -> None:
    """Save ``fig`` as the next page of ``pages``: anything with a savefig
    (a PdfPages), or a tuple of them (the same page in each). A figure with a
    layout engine is laid out once and then frozen: left on, the engine makes
    every savefig draw the figure twice and lay it out again."""
    engine = fig.get_layout_engine()
    if engine is not None and not isinstance(engine, PlaceHolderLayoutEngine):
        engine.execute(fig)
        fig.set_layout_engine("none")
    for p in pages if isinstance(pages, tuple) else (pages,):
        p.savefig(fig)
