"""`course build`: the book (Sphinx + MyST-NB + the book theme) from executed chapters, offline.

One small book (``tests/site/book_fixture.py``: two chapters, two labs) is executed and built once for the
module; the checks read the HTML Sphinx wrote. The browser test (``tests/browser/test_site.py``) opens the
kit's own site with the network disabled.
"""
import re
import sys
from pathlib import Path

import nbformat
import pytest

from course.notebook_authoring import code, markdown, write_notebook
from course.site import (SiteBuildError, SiteSourceError, build_site, chapter_paths, chapter_title,
                         execute_notebook, natural_key, released_labs, static_notebook)
from course.site.sources import file_number

sys.path.insert(0, str(Path(__file__).resolve().parent / "site"))
from book_fixture import ANSWER_VALUE, FIGURE_NAME, write_book  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def book(tmp_path_factory):
    root = tmp_path_factory.mktemp("book")
    chapters, labs = write_book(root)
    index = build_site(root / "site", chapters, labs_dir=labs, jobs=1, cache_dir=root / "cache")
    return {"root": root, "chapters": chapters, "labs": labs, "site": index.parent, "index": index}


def _main(html):
    return html[html.index("<main"):html.index("</main>")]


def test_pages_load_nothing_from_the_network(book):
    for page in book["site"].rglob("*.html"):
        html = page.read_text(encoding="utf-8")
        remote = re.findall(r"<(?:script|link|img|iframe)\b[^>]*(?:src|href)=\"(?:https?:)?//[^\"]*\"", html)
        assert not remote, f"{page.name} loads {remote[:2]}"
    for css in book["site"].rglob("*.css"):
        assert not re.search(r"url\(\s*['\"]?(?:https?:)?//|@import\s+['\"]?(?:url\()?\s*['\"]?https?:",
                             css.read_text(encoding="utf-8")), f"{css.name} fetches from the network"
    first = (book["site"] / "chapters" / "01-first.html").read_text(encoding="utf-8")
    script = re.search(r"<script[^>]*src=\"([^\"]*mathjax[^\"]*tex-chtml\.js)\"", first)
    assert script, "the chapter does not load MathJax from the site"
    served = (book["site"] / "chapters" / script.group(1)).resolve()
    assert served.exists() and served.stat().st_size > 100_000  # MathJax itself, not a stub
    assert (served.parent / "output" / "chtml" / "fonts" / "woff-v2").is_dir()  # its fonts, beside it


def test_math_figures_and_cross_references(book):
    main = _main((book["site"] / "chapters" / "01-first.html").read_text(encoding="utf-8"))
    assert re.search(r"class=\"math notranslate nohighlight\">\\\(G H\\\)", main)  # inline, for MathJax
    assert "\\frac{C}{R}" in main and "\\[" in main  # display math
    figure = re.search(rf"<figure[^>]*id=\"{FIGURE_NAME}\".*?</figure>", main, re.S)
    assert figure and "Figure 1.1" in figure.group(0) and "A line of slope" in figure.group(0)
    assert re.search(r"<img[^>]*src=\"\.\./_images/[^\"]+\.png\"", figure.group(0))
    assert f'href="#{FIGURE_NAME}"' in main  # the reference in the text points at the figure


def test_exercise_and_collapsed_solution(book):
    main = _main((book["site"] / "chapters" / "01-first.html").read_text(encoding="utf-8"))
    exercise = re.search(r"<div class=\"exercise admonition\"[^>]*id=\"ex-01-first-1\"", main)
    assert exercise, "the exercise block is missing"
    solution = main[main.index('class="solution dropdown admonition"'):]
    assert "Exercise 1.1" in main[main.index("ex-01-first-1"):][:600]  # numbered within its chapter
    assert "Solution to" in solution[:800] and 'href="#ex-01-first-1"' in solution[:800]
    # both worked-answer cells are inside the solution, before the next section
    inside = solution[:solution.index('id="after-the-exercise"')]
    assert "K a = 3 \\times 1.5" in inside and ANSWER_VALUE in inside
    assert "{exercise}" not in main and "solution-start" not in main  # no directive left as text


def test_slider_is_shown_at_its_default_with_a_note(book):
    main = _main((book["site"] / "chapters" / "01-first.html").read_text(encoding="utf-8"))
    note = re.search(r"<p class=\"static-widget-note\">(.*?)</p>", main, re.S)
    assert note and "K [1/s] = 2" in note.group(1) and "JupyterLab" in note.group(1)
    before = main[:note.start()]
    last_cell = before[before.rindex("<div class=\"cell docutils container\""):]  # the slider's cell
    assert re.search(r"<img[^>]*\.png", last_cell), "the slider's figure is not on the page"
    assert "application/vnd.jupyter.widget" not in main and "require.min.js" not in main


def test_titles_toc_labs_and_downloads(book):
    index = book["index"].read_text(encoding="utf-8")
    toc = index[index.index('class="bd-links'):]
    assert toc.index("Chapter 1 — First loops") < toc.index("Chapter 2 — Second thoughts") < toc.index(">Labs<")
    labs_page = _main((book["site"] / "labs.html").read_text(encoding="utf-8"))
    assert labs_page.index("Lab 2 — Sums") < labs_page.index("Lab 10 — Observers")
    assert "a function of" in labs_page and "Conventions" not in labs_page
    for lab in ("lab2", "lab10"):
        link = re.search(rf"href=\"(_downloads/[^\"]+/{lab}\.ipynb)\"", labs_page)
        assert link, f"no download link for {lab}"
        assert (book["site"] / link.group(1)).read_bytes() == (book["labs"] / lab / f"{lab}.ipynb").read_bytes()
    page = (book["site"] / "chapters" / "02-second.html").read_text(encoding="utf-8")
    button = re.search(r"href=\"([^\"]*_sources/chapters/02-second\.ipynb)\"", page)
    assert button, "no download button for the chapter notebook"
    offered = (book["site"] / "chapters" / button.group(1)).resolve()
    assert offered.read_bytes() == (book["chapters"] / "02-second.ipynb").read_bytes()  # as stored, no outputs
    assert 'rel="prev"' in page and 'href="01-first.html"' in page and 'href="../labs.html"' in page


def test_second_build_rewrites_no_source_and_reuses_the_cache(book, monkeypatch):
    src = book["site"].with_name("site-sphinx") / "src" / "chapters" / "01-first.ipynb"
    before = src.stat().st_mtime_ns

    def no_kernel(*args, **kwargs):
        raise AssertionError("a cached chapter was executed again")

    monkeypatch.setattr("nbclient.NotebookClient.execute", no_kernel)
    build_site(book["site"], book["chapters"], labs_dir=book["labs"], jobs=1, cache_dir=book["root"] / "cache")
    assert src.stat().st_mtime_ns == before  # Sphinx sees an unchanged chapter and does not read it again


def test_a_broken_reference_fails_the_build(tmp_path):
    write_notebook(tmp_path / "chapters" / "01-x.ipynb",
                   [markdown("# Chapter 1 — X\n\nSee {numref}`fig-nowhere`.")])
    with pytest.raises(SiteBuildError, match="fig-nowhere"):
        build_site(tmp_path / "site", tmp_path / "chapters", execute=False, jobs=1, labs_dir=tmp_path / "labs")


def test_a_worked_answer_without_exercise_is_an_error():
    answer = nbformat.v4.new_markdown_cell("42")
    answer.metadata.tags = ["worked-answer"]
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Chapter 1 — X"), answer])
    with pytest.raises(SiteSourceError, match="follows no cell tagged 'exercise'"):
        static_notebook(nb, "01-x")


def test_an_exercise_heading_becomes_its_title_and_answers_close_before_the_next_cell():
    ex = nbformat.v4.new_markdown_cell("### Exercise 2: Gains\n\nPick $K$.")
    ex.metadata.tags = ["exercise"]
    ans = nbformat.v4.new_markdown_cell("$K = 1$")
    ans.metadata.tags = ["worked-answer"]
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Chapter 3 — Y"), ex, ans,
                                         nbformat.v4.new_markdown_cell("More.")])
    cells = [c.source for c in static_notebook(nb, "03-y").cells]
    assert cells[1].startswith("::::::{exercise} Gains\n:label: ex-03-y-1\n") and "###" not in cells[1]
    assert cells[2].startswith("```{solution-start} ex-03-y-1\n:class: dropdown")
    assert cells[3] == "$K = 1$" and cells[4] == "```{solution-end}\n```" and cells[5] == "More."


def test_kit_chapter_headings_follow_the_pattern():
    for path in chapter_paths():
        nb = nbformat.read(path, as_version=4)
        title = chapter_title(nb, None, file_number(path))
        match = re.match(r"^Chapter (\d+) — \S", title)
        assert match or title.startswith("Appendix — "), f"{path.name}: {title!r}"
        if match:
            assert int(match.group(1)) == file_number(path), f"{path.name} is titled {title!r}"


def test_labs_are_listed_in_natural_order():
    names = [lab.name for lab in released_labs(REPO / "labs")]
    assert names == sorted(names, key=natural_key)
    assert sorted(["lab10", "lab9", "lab1", "lab2"], key=natural_key) == ["lab1", "lab2", "lab9", "lab10"]


def test_chapter_paths_are_sorted(tmp_path):
    for name in ("10-late.ipynb", "02-early.ipynb", "01-first.ipynb"):
        write_notebook(tmp_path / name, [markdown("# x")])
    assert [p.name for p in chapter_paths(tmp_path)] == ["01-first.ipynb", "02-early.ipynb", "10-late.ipynb"]


def test_executed_chapters_are_reused_until_a_source_changes(tmp_path):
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


def test_two_builds_of_the_same_chapter_execute_it_once(tmp_path):
    """The demo's site build and the chapter test may reach a chapter at the same time: one runs it."""
    import multiprocessing

    runs = tmp_path / "runs.txt"
    nb_path = tmp_path / "chapters" / "01-slow.ipynb"
    write_notebook(nb_path, [markdown("# Slow"), code(f"import time\nopen({str(runs)!r}, 'a').write('ran\\n')\n"
                                                      "time.sleep(1.0)\nprint(time.time())")])
    cache = tmp_path / "cache"
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(2) as pool:
        outs = pool.starmap(_printed, [(nb_path, cache)] * 2)
    assert runs.read_text().count("ran") == 1, "both builds executed the chapter"
    assert outs[0] == outs[1]
    assert execute_notebook(nb_path, cache_dir=cache, refresh=True).cells[1].outputs[0]["text"] != outs[0]
    assert runs.read_text().count("ran") == 2  # refresh still executes


def _printed(nb_path, cache):
    return execute_notebook(nb_path, cache_dir=cache).cells[1].outputs[0]["text"]
