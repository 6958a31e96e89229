"""mkdocs hooks: tell the tutorials' code where the page being built goes.

Before each page's Markdown is converted (markdown-exec runs its code blocks then), the
directory of the page's HTML in the site is put in ``ROCKING_DOCS_PAGE_DIR``; a tutorial saves
its figures there and links them by file name, so they land in the built site next to the page.
"""

import os


def on_config(config):
    os.environ.setdefault("MPLBACKEND", "Agg")       # figures to files, no display
    return config


def on_page_markdown(markdown, page, config, files):
    os.environ["ROCKING_DOCS_PAGE_DIR"] = os.path.dirname(page.file.abs_dest_path)
    return markdown
