# Sphinx configuration of the LubContact documentation (LAMMPS-style pages).
project = "LubContact"
author = "LubContact developers"
copyright = "2026, LubContact developers"
extensions = ["sphinx.ext.mathjax", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
master_doc = "index"
# the pages: every .rst and the Markdown pages listed here (other .md files
# in docs/ are notes outside the documentation)
include_patterns = ["*.rst", "install.md"]
exclude_patterns = ["_build", "**/README.md"]
html_theme = "alabaster"
html_static_path = []
