"""Sphinx configuration of the course's website (tools/build_site.py stages the pages; `make site`)."""

import html
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from build_notebooks import BRANCH, REPO  # noqa: E402  (one place names the repository)
from tested_with import STAMP, sentence  # noqa: E402  (the versions the tests last passed with)

project = "qlearn-course"
author = "the qlearn-course authors"
html_title = "Tabular Q-learning, hands-on"
root_doc = "index"

# myst-nb reads the notebooks with their committed outputs and never runs them.
extensions = ["myst_nb", "sphinx-mathjax-offline"]
nb_execution_mode = "off"
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
# The glossary's entries are raw HTML anchors (<a id="greedy"></a>, which GitHub and Jupyter show
# too). Sphinx cannot see them, so it warns about links such as glossary.ipynb#greedy, yet writes
# them as working links (glossary.html#greedy). tests/test_site.py opens every link and anchor
# of the built site in Chromium, so a really broken one still fails.
suppress_warnings = ["myst.xref_missing"]
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
# MathJax 3 is copied into the site (sphinx-mathjax-offline): pages render math with no CDN.

html_theme = "sphinx_book_theme"
# Our own fixes to the theme (the menu buttons, page width, the top bar) and a favicon drawn in SVG.
html_static_path = ["_static"]
html_css_files = ["course.css"]
html_js_files = ["course.js"]
html_favicon = "_static/favicon.svg"
html_theme_options = {
    "repository_url": f"https://github.com/{REPO}",
    "repository_branch": BRANCH,
    "path_to_docs": "",  # pages sit where the notebooks sit in the repository
    "use_repository_button": True,
    "launch_buttons": {
        "colab_url": "https://colab.research.google.com",
        "binderhub_url": "https://mybinder.org",
        "notebook_interface": "jupyterlab",
    },
    "show_toc_level": 2,
    # An empty top bar: the theme's default puts a second search box there (the sidebar has one).
    "navbar_persistent": [],
    # Every page names the versions the course was last tested with (tools/tested_with.py).
    "extra_footer": f'<p class="qc-tested-with">{html.escape(sentence(json.loads(STAMP.read_text())))}</p>',
}
html_last_updated_fmt = None
# The colour mode a first visit starts in (light or dark as the reader's system prefers). Left
# unset, the theme's page script reads an empty mode and logs "Got invalid theme mode" on every page.
html_context = {"default_mode": "auto"}
