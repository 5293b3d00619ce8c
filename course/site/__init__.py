"""The course site: the executed chapters as a book (Sphinx, MyST-NB and the book theme) that opens offline.

``course build`` runs :func:`build_site`: chapters are executed through the fingerprint cache
(:mod:`course.site.execute`), prepared for a static page (:mod:`course.site.static`: exercises and worked
answers become exercise and solution blocks, a slider's figure is shown at its default values), and
Sphinx writes the book (:mod:`course.site.book`, settings in :mod:`course.site.conf`). MathJax is served
from the site itself; no page loads anything from the network. :class:`SiteServer` serves a built site
on a loopback port.
"""
from course.site.book import SiteBuildError, build_site, write_sources
from course.site.execute import CACHE_DIR, execute_notebook, source_fingerprint
from course.site.serve import SiteServer
from course.site.sources import Lab, chapter_paths, chapter_title, first_heading, natural_key, released_labs
from course.site.static import SiteSourceError, static_notebook, widget_snapshot

__all__ = ["CACHE_DIR", "source_fingerprint", "execute_notebook", "chapter_paths", "chapter_title",
           "first_heading", "natural_key", "Lab", "released_labs", "static_notebook", "widget_snapshot",
           "SiteSourceError", "write_sources", "build_site", "SiteBuildError", "SiteServer"]
