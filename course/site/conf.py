"""Sphinx configuration of the course site (the generated ``conf.py`` star-imports it).

Everything a page needs is served by the site itself: MathJax 3 comes from ``sphinx-mathjax-offline`` into
``_static/mathjax``, the theme's fonts and scripts are in ``_static``, and the ipywidgets scripts that
MyST-NB would fetch from a CDN are switched off (widgets are shown as static figures instead, see
:mod:`course.site.static`).
"""
project = "Feedback control and robotics"
author = "the course kit"
copyright = "the course kit authors"

extensions = [
    "myst_nb",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax 3.2.2 copied into the site; sets mathjax_path
    "sphinx_exercise",
    "sphinx_togglebutton",  # solutions with class "dropdown" start collapsed
]

# Chapters are executed before Sphinx sees them, through the kit's fingerprint cache.
nb_execution_mode = "off"
nb_ipywidgets_js = {}  # no require.js / html-manager from a CDN
nb_merge_streams = True
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

numfig = True
numfig_format = {"figure": "Figure %s", "table": "Table %s", "code-block": "Listing %s"}
exclude_patterns = ["downloads/**", "**.ipynb_checkpoints"]

html_theme = "sphinx_book_theme"
html_title = project
html_copy_source = True  # the theme's download button offers _sources/<chapter>.ipynb
html_sourcelink_suffix = ""
html_last_updated_fmt = None
html_static_path = []
html_css_files = []
html_theme_options = {
    "use_download_button": True,
    "use_fullscreen_button": False,
    "use_repository_button": False,
    "home_page_in_toc": True,
    "show_toc_level": 2,
    "show_navbar_depth": 1,
    "navigation_with_keys": False,
}
html_context = {"default_mode": "light"}
