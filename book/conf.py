"""The course book: the executed notebooks rendered by Sphinx with myst-nb (``make book``).

Offline by construction: MathJax is served from the book itself (sphinx-mathjax-offline),
the theme's fonts and icons are bundled by the theme, and notebooks are not re-executed (their
stored outputs, made by ``make notebooks``, are shown).
"""
import os

project = "hydrolab: chemo-mechanics of hydrogels, a course"
author = "the hydrolab authors"
extensions = ["myst_nb", "sphinx-mathjax-offline"]
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
nb_execution_mode = "off"
nb_ipywidgets_js = {}            # the sliders need a kernel: shown as their static output, no CDN
myst_enable_extensions = ["dollarmath", "amsmath"]
html_theme = "sphinx_book_theme"
#: "student" (no answers, no launch button) or "instructor" (set by book/build.py)
EDITION = os.environ.get("HYDROLAB_BOOK_EDITION", "student")
html_title = f"hydrolab course ({EDITION} edition)"
#: the public repository the Binder launch links point at (set HYDROLAB_REPOSITORY to a fork)
REPOSITORY = os.environ.get("HYDROLAB_REPOSITORY", "https://github.com/hydrolab/hydrolab")
BRANCH = "main"
html_theme_options = {
    "repository_url": REPOSITORY,
    "repository_branch": BRANCH,
    "path_to_docs": "notebooks",
    "use_download_button": True,
    "use_repository_button": False,
    "show_toc_level": 2,
}
if EDITION == "instructor":        # Binder opens the repository: the instructor's notebooks
    html_theme_options["launch_buttons"] = {"binderhub_url": "https://mybinder.org",
                                            "notebook_interface": "jupyterlab"}
html_last_updated_fmt = None
html_context = {"default_mode": "light"}
suppress_warnings = ["mystnb.unknown_mime_type"]
