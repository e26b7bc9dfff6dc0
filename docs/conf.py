"""Sphinx configuration of the companion's site: ``sphinx-build -W docs site`` from the repository root.

Sphinx + MyST-NB (the engine of Jupyter Book) in ``sphinx-book-theme``, cards by ``sphinx-design``.  The
pages show the notebooks' stored outputs (``docs/notebooks`` links to ``notebooks/``); those are what strict
nbval has just compared with a fresh run in CI, so nothing is executed twice.  To execute every notebook
anew while building: ``sphinx-build -W -D nb_execution_mode=force docs site``.  Math is converted to MathML at
build time (``_ext/companion_site.py``): no MathJax, nothing fetched from a CDN.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

project = "16-811 Assignment 3 — a notebook companion"
author = "the companion's authors (MIT License)"
copyright = ""
language = "en"

extensions = ["myst_nb", "sphinx_design", "companion_site"]
exclude_patterns = ["**.ipynb_checkpoints", "_ext"]
suppress_warnings = ["myst.header"]  # a notebook may skip a heading level (e.g. # then ###)

# --- markdown and notebooks (MyST-NB) -------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_dmath_double_inline = True  # $$…$$ inside a paragraph, as Jupyter allows
myst_heading_anchors = 3
nb_execution_mode = "off"  # the stored outputs, proved current by strict nbval (-D nb_execution_mode=force re-runs)
nb_execution_timeout = 600  # seconds per cell, when executing
nb_execution_raise_on_error = True
nb_execution_in_temp = False  # the notebook's own folder is the working directory (it reads ../data)
nb_merge_streams = True
nb_render_markdown_format = "myst"  # Markdown outputs (helpers.display tables) may hold math and tables

# --- HTML -----------------------------------------------------------------------------------------
html_theme = "sphinx_book_theme"
html_title = "16-811 Assignment 3 companion"
html_math_renderer = "mathml"  # companion_site: TeX → MathML at build time
html_static_path = ["_static"]
html_css_files = ["companion.css"]
html_copy_source = True  # the .ipynb download button serves the committed notebook
html_sourcelink_suffix = ""
html_show_sphinx = False
html_use_index = False  # no index of terms: the notebooks define none
# One search (the header's button, not the sidebar's field too); the page's own contents in the left sidebar
# under the chapters, so that the text takes the width of the theme's right sidebar.
html_sidebars = {"**": ["navbar-logo.html", "sbt-sidebar-nav.html", "page-toc.html"]}
html_theme_options = {
    "secondary_sidebar_items": [],
    "use_download_button": True,
    "use_fullscreen_button": False,
    "home_page_in_toc": True,
    "show_toc_level": 2,
    "show_prev_next": True,
    "search_bar_text": "Search the companion…",
}
