"""A reader in a real browser, with no network: the course site in Debian's headless Chromium.

The kit's site is built (chapters from the fingerprint cache that ``tests/test_chapters.py`` fills, so after
the chapter test nothing is executed again) into a temporary folder and served on a loopback port; the small
book of ``tests/site/book_fixture.py`` is built beside it. Chromium runs with every name resolving to nothing
and a dead proxy for anything not on the loopback, and every request a page makes is read from the
browser's network log. The checks:

* the index opens; following the table of contents reaches every chapter of ``chapters/`` (titles in the
  one pattern ``Chapter N — Title``), the Labs page and the appendix;
* on every page: MathJax has rendered the math (no ``$`` left in the text outside code), every image has
  loaded, and no request left the server or failed;
* searching for "phase margin" from the search box lists the chapters whose sources contain the phrase
  (found by reading ``chapters/``, not named here);
* a worked answer is folded away until its toggle is clicked, then shows (in a kit chapter that has one,
  and always in the fixture book, whose answer prints a known value).

Missing Chromium or chromedriver is a failure, never a skip.
"""
from __future__ import annotations

import contextlib
import json
import os
import re
import sys
import urllib.parse
from pathlib import Path

import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))  # lab_driver sits next to this file
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "site"))
from book_fixture import ANSWER_VALUE, write_book  # noqa: E402
from lab_driver import CHROMEDRIVER, CHROMIUM, CHROMIUM_FLAGS, browser_missing, wait_for  # noqa: E402

from course.site import CACHE_DIR, SiteServer, build_site, chapter_paths, chapter_title  # noqa: E402
from course.site.sources import file_number  # noqa: E402

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
SHOTS = REPO / "build" / "artifacts" / "site"
PHRASE = "phase margin"
# Everything but the loopback fails: names resolve to nothing and any other address goes to a closed port.
OFFLINE_FLAGS = ("--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
                 "--proxy-server=http://127.0.0.1:9", "--proxy-bypass-list=127.0.0.1")


def _require_browser():
    problem = browser_missing()
    if problem:
        pytest.fail(problem + (" (CI=true: this is a failure, not a skip)" if os.environ.get("CI") else ""),
                    pytrace=False)


@pytest.fixture(scope="module")
def kit_site(tmp_path_factory):
    # The chapter test runs under COURSE_FAST=1; the same setting finds its executed chapters in the cache.
    old = os.environ.get("COURSE_FAST")
    os.environ["COURSE_FAST"] = "1"
    try:
        out = tmp_path_factory.mktemp("kit") / "site"
        build_site(out, jobs=2, cache_dir=CACHE_DIR)
    finally:
        if old is None:
            os.environ.pop("COURSE_FAST", None)
        else:
            os.environ["COURSE_FAST"] = old
    with SiteServer(out) as server:
        yield server


@pytest.fixture(scope="module")
def fixture_site(tmp_path_factory):
    root = tmp_path_factory.mktemp("book")
    chapters, labs = write_book(root)
    build_site(root / "site", chapters, labs_dir=labs, jobs=1, cache_dir=root / "cache")
    with SiteServer(root / "site") as server:
        yield server


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    _require_browser()
    import psutil
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = str(CHROMIUM)
    for flag in CHROMIUM_FLAGS + OFFLINE_FLAGS:
        opts.add_argument(flag)
    opts.add_argument(f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}")
    opts.add_argument("--window-size=1400,1000")
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=str(CHROMEDRIVER)), options=opts)
    driver.set_page_load_timeout(60)
    driver.set_script_timeout(30)
    service = psutil.Process(driver.service.process.pid)
    driver.get("about:blank")
    driver.get_log("performance")  # the browser's own start-up pages
    yield driver
    procs = [service] + service.children(recursive=True)
    driver.quit()
    _, alive = psutil.wait_procs(procs, timeout=10)
    for p in alive:
        with contextlib.suppress(psutil.Error):
            p.kill()
    assert not alive, f"browser processes outlived driver.quit(): {[p.pid for p in alive]}"


# --------------------------------------------------------------------------------------------------------
# what a page shows and what it asked for
# --------------------------------------------------------------------------------------------------------
def network_problems(driver, server):
    """Requests since the last call that went anywhere but the server, failed, or got an error status."""
    problems, urls = [], {}
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        method, params = msg.get("method"), msg.get("params", {})
        if method == "Network.requestWillBeSent":
            url = params["request"]["url"]
            urls[params["requestId"]] = url
            if not url.startswith((server.url, "data:", "blob:", "about:")):
                problems.append(f"request off the server: {url}")
        elif method == "Network.loadingFailed" and not params.get("canceled"):
            problems.append(f"failed ({params.get('errorText')}): {urls.get(params['requestId'], '?')}")
        elif method == "Network.responseReceived" and params["response"]["status"] >= 400:
            problems.append(f"HTTP {params['response']['status']}: {params['response']['url']}")
    return problems


_MATH_DONE_JS = """
const done = arguments[arguments.length - 1];
if (!window.MathJax) { done('none'); return; }
if (!MathJax.startup || !MathJax.startup.promise) { done('loading'); return; }
MathJax.startup.promise.then(() => done('done'), e => done('error: ' + e));
"""

# Text outside code, rendered math and scripts: where an unrendered `$...$` would show.
_PROSE_TEXT_JS = """
const root = document.querySelector('main') || document.body;
const skip = 'pre, code, script, style, mjx-container, .highlight, .MathJax, mjx-assistive-mml';
const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
const out = [];
for (let n = walker.nextNode(); n; n = walker.nextNode()) {
  if (n.parentElement && !n.parentElement.closest(skip)) out.push(n.textContent);
}
return out.join(' ');
"""

_BROKEN_IMAGES_JS = """
return Array.from(document.querySelectorAll('main img'))
  .filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src'));
"""


def check_page(driver, server, url, expect_math):
    """Open ``url`` (``None``: the page already open) and check its math, images, '$' and requests.

    Returns the number of rendered formulas.
    """
    if url is not None:
        network_problems(driver, server)  # what came before (another page, the browser's start) is not this page's
        driver.get(url)
    url = driver.current_url
    state = wait_for(lambda: driver.execute_async_script(_MATH_DONE_JS) in ("done", "none") and
                     driver.execute_async_script(_MATH_DONE_JS), 60, f"MathJax to finish on {url}")
    rendered = driver.execute_script("return document.querySelectorAll('main mjx-container').length")
    if expect_math:
        assert state == "done" and rendered > 0, f"{url}: no rendered math (MathJax: {state})"
    assert not driver.execute_script("return document.querySelectorAll('mjx-merror').length"), \
        f"{url}: MathJax reported a TeX error"
    prose = driver.execute_script(_PROSE_TEXT_JS)
    # a `$` MyST did not read as math, or a \( \[ delimiter MathJax did not typeset
    dollars = [m.group(0) for m in re.finditer(r".{0,40}(?:\$|\\\(|\\\[).{0,40}", prose)]
    assert not dollars, f"{url}: unrendered math: {dollars[:3]}"
    broken = driver.execute_script(_BROKEN_IMAGES_JS)
    assert not broken, f"{url}: images that did not load: {broken}"
    problems = network_problems(driver, server)
    assert not problems, f"{url}: " + "; ".join(problems)
    return rendered


def _has_math(path):
    nb = nbformat.read(path, as_version=4)
    return any(c.cell_type == "markdown" and "$" in c.source for c in nb.cells)


def _shot(driver, name):
    SHOTS.mkdir(parents=True, exist_ok=True)
    driver.save_screenshot(str(SHOTS / name))


def toc_links(driver):
    """``{link text: absolute href}`` of the left-hand table of contents."""
    anchors = driver.find_elements("css selector", "nav.bd-links a.reference.internal")
    return {a.get_attribute("textContent").strip(): a.get_attribute("href") for a in anchors}


# --------------------------------------------------------------------------------------------------------
# the kit's site
# --------------------------------------------------------------------------------------------------------
def test_table_of_contents_reaches_every_chapter_offline(browser, kit_site):
    check_page(browser, kit_site, kit_site.url + "index.html", expect_math=False)
    links = toc_links(browser)
    _shot(browser, "index.png")
    chapters = chapter_paths()
    assert chapters, "chapters/ holds no notebook"
    for path in chapters:
        title = chapter_title(nbformat.read(path, as_version=4), path.stem, file_number(path))
        assert title.startswith(("Chapter ", "Appendix")), f"{path.name}: title {title!r} is not in the pattern"
        assert title in links, f"{title!r} is not in the table of contents: {sorted(links)}"
        assert links[title].endswith(f"chapters/{path.stem}.html"), links[title]
        # the link is followed from the page, as a reader would
        browser.get(kit_site.url + "index.html")
        network_problems(browser, kit_site)
        browser.find_element("link text", title).click()
        wait_for(lambda: browser.current_url.split("#")[0].endswith(f"chapters/{path.stem}.html"), 30,
                 f"the page of {path.name}")
        check_page(browser, kit_site, None, expect_math=_has_math(path))
        heading = browser.find_element("css selector", "main article h1").text.replace("#", "").strip()
        assert heading == title
        assert browser.find_elements("css selector", ".dropdown-download-buttons a[href$='.ipynb']"), \
            f"{path.name}: no download button for the notebook"
        _shot(browser, f"{path.stem}.png")
    assert "Labs" in links
    check_page(browser, kit_site, links["Labs"], expect_math=False)


def test_search_for_phase_margin_finds_its_chapter(browser, kit_site):
    expected = {p.stem for p in chapter_paths()
                if any(PHRASE in c.source.lower() for c in nbformat.read(p, as_version=4).cells)}
    assert expected, f"no chapter's sources contain {PHRASE!r}: nothing to search for"
    browser.get(kit_site.url + "index.html")
    network_problems(browser, kit_site)
    button = [e for e in browser.find_elements("css selector", "button.search-button-field") if e.is_displayed()][0]
    button.click()  # the theme's search button opens a dialog with the search box
    box = wait_for(lambda: [e for e in browser.find_elements("css selector", "input[name='q']") if e.is_displayed()],
                   20, "a visible search box")[0]
    box.send_keys(PHRASE + "\n")
    wait_for(lambda: "search.html" in browser.current_url, 20, "the search page")
    wait_for(lambda: browser.find_elements("css selector", "#search-results ul.search li"), 60, "search results")
    hits = [a.get_attribute("href") for a in browser.find_elements("css selector", "#search-results ul.search li a")]
    found = {Path(urllib.parse.urlparse(h).path).stem for h in hits}
    _shot(browser, "search.png")
    assert expected <= found, f"searching {PHRASE!r} did not list {sorted(expected - found)}; got {sorted(found)}"
    check_page(browser, kit_site, None, expect_math=False)


def _reveal_first_answer(driver):
    solution = driver.find_element("css selector", ".solution.dropdown")
    body = solution.find_element("css selector", "section, .solution-content, div.cell, p:not(.admonition-title)")
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", solution)
    assert not body.is_displayed(), "the worked answer is shown before it is asked for"
    solution.find_element("css selector", "button.toggle-button").click()
    wait_for(body.is_displayed, 10, "the worked answer to open")
    return solution


def test_a_worked_answer_opens_on_request_in_a_kit_chapter(browser, kit_site):
    with_answers = [p for p in chapter_paths()
                    if any("worked-answer" in c.metadata.get("tags", []) for c in nbformat.read(p, 4).cells)]
    if not with_answers:
        pytest.skip("no kit chapter has a worked answer yet; the fixture book's test covers the behaviour")
    check_page(browser, kit_site, kit_site.url + f"chapters/{with_answers[0].stem}.html", expect_math=False)
    _reveal_first_answer(browser)
    _shot(browser, "worked-answer.png")


# --------------------------------------------------------------------------------------------------------
# the fixture book: what the kit's chapters may not have yet
# --------------------------------------------------------------------------------------------------------
def test_fixture_book_answer_figure_and_slider(browser, fixture_site):
    check_page(browser, fixture_site, fixture_site.url + "chapters/01-first.html", expect_math=True)
    solution = _reveal_first_answer(browser)
    assert ANSWER_VALUE in solution.text, solution.text
    figure = browser.find_element("css selector", "figure#fig-01-line, #fig-01-line")
    assert "Figure 1.1" in figure.text and "A line of slope" in figure.text
    note = browser.find_element("css selector", ".static-widget-note")
    assert "K [1/s] = 2" in note.text and "JupyterLab" in note.text
    _shot(browser, "fixture-chapter.png")
    labs = toc_links(browser)["Labs"]
    check_page(browser, fixture_site, labs, expect_math=True)
    headings = [h.text.replace("#", "").strip() for h in browser.find_elements("css selector", "main article h2")]
    assert headings == ["Lab 2 — Sums", "Lab 10 — Observers"]
