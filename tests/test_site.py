"""`course build` renders executed chapters into pages that need no network."""
import re

import pytest

from course.notebook_authoring import code, markdown, write_notebook
from course.site import build_site, chapter_paths


@pytest.fixture
def two_chapters(tmp_path):
    src = tmp_path / "chapters"
    write_notebook(src / "01-first.ipynb", [
        markdown("# First chapter\nThe loop gain $G H$ and\n$$\\frac{C}{R} = \\frac{G}{1+GH}$$"),
        code("import matplotlib.pyplot as plt\nfig, ax = plt.subplots()\nax.plot([0, 1], [0, 2])\n"
             "ax.set_xlabel('time (s)'); ax.set_ylabel('angle (rad)'); ax.set_title('A line')\nplt.show()"),
        code("import ipywidgets as w\nw.FloatSlider(description='K')"),
    ])
    write_notebook(src / "02-second.ipynb", [markdown("# Second chapter"), code("print(6 * 7)")])
    return src


def test_site_pages_are_offline_and_complete(two_chapters, tmp_path):
    out = tmp_path / "site"
    index = build_site(out, chapters_dir=two_chapters, jobs=2)
    html = index.read_text()
    assert "First chapter" in html and "Second chapter" in html
    assert html.index("First chapter") < html.index("Second chapter")
    first = (out / "01-first.html").read_text()
    assert first.count("<math") == 2  # inline and display math became MathML
    assert "data:image/png;base64" in first  # the figure is embedded
    assert "interactive widget" in first
    assert not re.search(r"<script[^>]*src=\"https?://", first)
    assert "cdnjs" not in first and "MathJax" not in first
    second = (out / "02-second.html").read_text()
    assert "42" in second and 'href="01-first.html"' in second


def test_chapter_paths_are_sorted(two_chapters):
    names = [p.name for p in chapter_paths(two_chapters)]
    assert names == sorted(names) == ["01-first.ipynb", "02-second.ipynb"]


def test_executed_chapters_are_reused_until_a_source_changes(tmp_path):
    from course.site import execute_notebook

    nb_path = tmp_path / "chapters" / "01-random.ipynb"
    write_notebook(nb_path, [markdown("# Random"), code("import secrets\nprint(secrets.token_hex(8))")])
    cache = tmp_path / "cache"

    def printed():
        nb = execute_notebook(nb_path, cache_dir=cache)
        return nb.cells[1].outputs[0]["text"]

    first = printed()
    assert printed() == first  # same sources: read from the cache, not run again
    write_notebook(nb_path, [markdown("# Random, edited"), code("import secrets\nprint(secrets.token_hex(8))")])
    assert printed() != first  # the notebook changed: executed afresh
