"""Sphinx configuration of the companion's site (built by ``python docs/build.py``).

Sphinx + MyST-NB (the engine of Jupyter Book 1) with ``sphinx-book-theme``.  The notebooks are executed
by MyST-NB in a fresh kernel; math is converted to MathML at build time by the ``companion_site``
extension (``docs/_ext/``), so a page needs no network: no MathJax, no CDN fonts or scripts.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

project = "16-811 Assignment 3 — a notebook companion"
author = "the companion's authors (MIT License)"
copyright = ""
language = "en"

extensions = ["myst_nb", "companion_site"]
root_doc = "index"
exclude_patterns = ["**.ipynb_checkpoints", "jupyter_execute"]
suppress_warnings = ["myst.header"]  # a notebook may skip a heading level (e.g. # then ###)

# --- markdown and notebooks (MyST-NB) -------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_dmath_double_inline = True  # $$…$$ inside a paragraph, as Jupyter allows
myst_heading_anchors = 3
nb_execution_mode = "force"  # every build runs every notebook top to bottom in a fresh kernel
nb_execution_timeout = 600  # seconds per cell
nb_execution_raise_on_error = True  # a cell error fails the build
nb_execution_show_tb = True
nb_execution_in_temp = False  # the notebook's own folder is the working directory (it reads ../data)
nb_merge_streams = True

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
html_last_updated_fmt = None
html_theme_options = {
    "use_download_button": True,
    "use_fullscreen_button": False,
    "use_repository_button": False,
    "home_page_in_toc": True,
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "show_prev_next": True,
    "search_bar_text": "Search the companion…",
}
