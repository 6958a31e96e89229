"""The tutorials' one way to put a figure on their page (imported by their code blocks; docs/hooks.py
puts this folder on the path): saved next to the page in the built site, linked with its
caption, and held to the house style of rocking's figures (a departure fails the build)."""

import os
import pathlib

from rocking.plots.base import house_style_findings


def shower(page):
    """The page's ``show(fig, name, caption)``, printing with the ``print`` of ``page`` (the
    globals of the page's code) at each call: markdown-exec gives each block a ``print`` that
    puts its output on the page (the builtin one would print to the build's terminal)."""

    def show(fig, name, caption):
        """Save ``fig`` next to the page being built as ``name`` [file name] and print its
        ``<figure>`` with ``caption``; ValueError (a failed block, a failed strict build) if
        the figure breaks the house style (:func:`rocking.plots.base.house_style_findings`)."""
        import matplotlib.pyplot as plt

        findings = house_style_findings(fig)
        if findings:
            raise ValueError(f"{name} breaks the house style of figures: " + "; ".join(findings))
        path = pathlib.Path(os.environ["ROCKING_DOCS_PAGE_DIR"]) / name
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        page["print"](f'<figure><img src="{name}" alt="{caption}"><figcaption>{caption}</figcaption></figure>')

    return show
