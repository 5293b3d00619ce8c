"""Sphinx configuration of the course site (the generated ``conf.py`` star-imports it).

Everything a page needs is served by the site itself: MathJax 3, as the ``sphinx-mathjax-offline`` package
ships it, is copied into ``_static/mathjax`` (by :func:`setup` here, which does what that extension does but
declares itself safe for Sphinx's parallel reading), the theme's fonts and scripts are in ``_static``, and the ipywidgets scripts that
MyST-NB would fetch from a CDN are switched off (widgets are shown as static figures instead, see
:mod:`course.site.static`).
"""
project = "Feedback control and robotics"
author = "the course kit"
copyright = "the course kit authors"

extensions = [
    "myst_nb",
    "sphinx.ext.mathjax",
    "sphinx_exercise",
    "sphinx_togglebutton",  # solutions with class "dropdown" start collapsed
]

mathjax_path = "mathjax/tex-chtml.js"  # relative to _static: served by the site, no CDN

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
_STATIC = str(__import__("pathlib").Path(__file__).with_name("static"))  # favicon, search_math.js
html_favicon = _STATIC + "/favicon.svg"
html_static_path = [_STATIC]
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


def _mathjax_dir():
    import importlib.util

    spec = importlib.util.find_spec("sphinx-mathjax-offline")  # the package's name has dashes
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("sphinx-mathjax-offline is not installed: the site would have no math (see requirements.lock)")
    from pathlib import Path

    folder = Path(next(iter(spec.submodule_search_locations))) / "static" / "mathjax"
    if not (folder / "tex-chtml.js").exists():
        raise RuntimeError(f"{folder} holds no tex-chtml.js: the site would have no math")
    return folder


def _copy_mathjax(app, exc):
    if exc is None and app.builder.format == "html":
        import os

        from sphinx.util.fileutil import copy_asset

        copy_asset(str(_mathjax_dir()), os.path.join(app.outdir, "_static", "mathjax"))


def _number_by_chapter(app, env):
    """Number figures and exercises within their chapter: Figure 6.2 is chapter 6's second figure.

    Sphinx numbers them through the whole book (its per-section numbering would also renumber the chapters,
    which already carry their numbers); this runs after it and keeps its order within each chapter.
    """
    import re

    for docname, types in env.toc_fignumbers.items():
        match = re.match(r"chapters/(\d+)", docname)
        if not match:
            continue
        for ids in types.values():
            for k, fig_id in enumerate(sorted(ids, key=ids.get), start=1):
                ids[fig_id] = (int(match.group(1)), k)
    return []


def _search_page_math(app, pagename, templatename, context, doctree):
    """The search page has no math of its own, but its result summaries quote the chapters' formulas."""
    if pagename == "search":
        app.add_js_file(app.config.mathjax_path, loading_method="defer")
        app.add_js_file("search_math.js", loading_method="defer")


def setup(app):
    """Copy MathJax into the built site after a successful build; number figures by chapter."""
    _mathjax_dir()  # fail before building, not after
    app.connect("build-finished", _copy_mathjax)
    app.connect("env-get-updated", _number_by_chapter, priority=900)  # after Sphinx's own numbering
    app.connect("html-page-context", _search_page_math)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
