"""Sphinx configuration: MyST Markdown pages, API reference from numpydoc docstrings."""

from __future__ import annotations

project = "ltlcomm"
author = "ltlcomm developers"
copyright = "2026, ltlcomm developers"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
]
source_suffix = {".md": "markdown"}
myst_enable_extensions = ["dollarmath", "colon_fence"]
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": True}
exclude_patterns = ["_build", "conftest.py"]
html_theme = "alabaster"
suppress_warnings = ["myst.header"]
