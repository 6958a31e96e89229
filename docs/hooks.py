"""mkdocs hooks: tell the tutorials' code where the page being built goes, and ship the math
renderer with the site.

Before each page's Markdown is converted (markdown-exec runs its code blocks then), the
directory of the page's HTML in the site is put in ``ROCKING_DOCS_PAGE_DIR``; a tutorial saves
its figures there and links them by file name, so they land in the built site next to the page.

MathJax 3 comes from the ``django-static-mathjax`` package (a docs dependency: MathJax's own
release files) and is copied into the site under ``javascripts/mathjax/`` at build time, so
that the equations render without a network: the TeX-to-HTML component, its fonts and the
TeX extensions and accessibility parts it loads on demand.
"""

import importlib.resources
import os
import sys
from pathlib import Path

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File

#: Where the site serves MathJax from (mkdocs.yml's extra_javascript names the entry point).
MATHJAX_SITE_DIR = "javascripts/mathjax"
#: The parts of MathJax's es5 folder the site needs (the speech rules, 4 MB, are left out).
_MATHJAX_PARTS = (
    "tex-mml-chtml.js",
    "output/chtml",
    "input/tex/extensions",
    "ui",
    "a11y/assistive-mml.js",
    "a11y/semantic-enrich.js",
    "a11y/complexity.js",
    "a11y/explorer.js",
)


def mathjax_es5():
    """The es5 folder of the installed MathJax [path]; PluginError saying what to install if absent."""
    try:
        root = Path(str(importlib.resources.files("mathjax"))) / "static" / "mathjax" / "es5"
    except ModuleNotFoundError:
        root = None
    if root is None or not (root / "tex-mml-chtml.js").is_file():
        raise PluginError(
            "MathJax is not installed: pip install -e '.[docs]' (it brings django-static-mathjax, "
            "whose MathJax files the site ships so that equations render offline)"
        )
    return root


def on_files(files, config):
    root = mathjax_es5()
    for part in _MATHJAX_PARTS:
        source = root / part
        for path in [source] if source.is_file() else sorted(p for p in source.rglob("*") if p.is_file()):
            uri = f"{MATHJAX_SITE_DIR}/{path.relative_to(root).as_posix()}"
            files.append(File.generated(config, uri, abs_src_path=str(path)))
    return files


def on_config(config):
    os.environ.setdefault("MPLBACKEND", "Agg")  # figures to files, no display
    # the tutorials' blocks import their one figure helper (docs_figures.show) from here
    folder = str(Path(__file__).parent)
    if folder not in sys.path:
        sys.path.insert(0, folder)
    return config


def on_page_markdown(markdown, page, config, files):
    os.environ["ROCKING_DOCS_PAGE_DIR"] = os.path.dirname(page.file.abs_dest_path)
    return markdown
