"""Sphinx configuration of the elastoslide documentation (`make docs` builds it into build/docs/html
with warnings as errors)."""

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")

import elastoslide  # noqa: E402

project = "elastoslide"
author = "the elastoslide authors"
copyright = "2026, the elastoslide authors"
release = version = elastoslide.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "generated_tables",  # docs/_ext: configuration reference, validation and performance tables
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_generated/*", "gallery_scripts/*", "**/*.ipynb", "**/*.py.md5", "**/*.codeobj.json"]

myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

sphinx_gallery_conf = {
    "examples_dirs": "gallery_scripts",
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "within_subsection_order": "FileNameSortKey",
    "remove_config_comments": True,
    "show_memory": False,
    "image_scrapers": ("matplotlib",),
}

html_theme = "furo"
html_title = "elastoslide"
html_static_path = ["_static"]
