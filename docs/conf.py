# Sphinx configuration of the LubContact documentation (LAMMPS-style pages).
project = "LubContact"
author = "LubContact developers"
copyright = "2026, LubContact developers"
extensions = ["sphinx.ext.mathjax", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
master_doc = "index"
# the pages: every .rst and .md file of docs/ (tests/python/test_docs.py
# builds them all with warnings as errors) and the images they show
include_patterns = ["*.rst", "*.md", "images/*"]
exclude_patterns = ["_build", "**/README.md"]
html_theme = "alabaster"
html_static_path = []
