"""A student in a real browser: JupyterLab in Debian's headless Chromium runs every chapter and released lab.

One JupyterLab server (from this environment, on a loopback port, in a temporary copy of ``chapters/`` and
``labs/``) and one browser serve the whole module. Each notebook is opened with *File > Open from Path*
(the first one by URL), run with *Run > Run All Cells* and closed with *File > Close and Shut Down
Notebook*. The checks:

* no error output and every code cell executed;
* every image and widget output the kernel sent is rendered on the page (pixels, widget views);
* each chapter renders at least one figure; notebooks that use ipywidgets show their sliders;
* each released lab renders at least the figures and widgets the same notebook produces when executed
  headless (nbclient), cell by cell, and its ``check()`` table says "not yet done" everywhere;
* in lab 1 (until it is released: the first released lab) the reference solution of one graded function
  is pasted into its cell through the editor and run; the ``check()`` table then shows that function's
  checks passed and every other one not yet done;
* in lab 7 (Roger) every solution is pasted in, the lab runs with all public checks passed, the viewer's
  "place and run" button is pressed and the viewer draws an animation whose last frame differs from its
  first; the screenshot is kept at ``build/artifacts/roger_viewer.png``.

Screenshots of every notebook (and of each failure) and a one-line summary per notebook go to
``build/artifacts/browser/``. Missing Chromium or chromedriver is a failure, never a skip.
"""
from __future__ import annotations

import ast
import contextlib
import os
import re
import shutil
import sys
import time
import warnings
from pathlib import Path

import nbformat
import pytest

from course import nbcells

sys.path.insert(0, str(Path(__file__).resolve().parent))  # lab_driver sits next to this file
from lab_driver import (BrowserTestError, LabServer, NotebookPage, NotebookRun, browser_missing, start_chromium,
                        wait_for)

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "build" / "artifacts"
SHOTS = ARTIFACTS / "browser"
SUMMARY = []  # one line per notebook, written to SHOTS/summary.txt when the server stops


def _notebooks(pattern):
    return sorted(p.relative_to(REPO).as_posix() for p in REPO.glob(pattern)
                  if ".ipynb_checkpoints" not in p.parts)


CHAPTERS = _notebooks("chapters/*.ipynb")
LABS = _notebooks("labs/lab*/*.ipynb")
ROGER_LAB = "labs/lab7/lab7.ipynb"


def _fill_in_lab():
    """lab1 when it is released; until then the first released lab that has its solution notebook."""
    released = [Path(p).parent.name for p in LABS if Path(p).stem == Path(p).parent.name]
    ready = [lab for lab in released if (REPO / "solutions" / lab / f"{lab}.ipynb").exists()]
    ready.sort(key=lambda lab: int(re.sub(r"\D", "", lab) or 0))
    return "lab1" if "lab1" in ready else (ready[0] if ready else "lab1")


FILL_IN_LAB = _fill_in_lab()


# --------------------------------------------------------------------------------------------------------
# fixture notebooks: prove the harness sees figures, widgets and errors before trusting it on the kit
# --------------------------------------------------------------------------------------------------------
def _fixture_notebook(cells):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}
    nb.cells = [nbformat.v4.new_markdown_cell(src) if kind == "md" else nbformat.v4.new_code_cell(src)
                for kind, src in cells]
    return nb


FIXTURES = {
    "fixtures/good.ipynb": _fixture_notebook([
        ("md", "# A healthy notebook: one figure, one slider, one unfinished function"),
        ("code", "import matplotlib.pyplot as plt\n\nfig, ax = plt.subplots()\nax.plot([0, 1], [0, 1])\n"
                 "ax.set(xlabel='t [s]', ylabel='y [1]', title='ramp')\nplt.show()"),
        ("code", "from ipywidgets import interact\n\n@interact(gain=(0.0, 2.0))\ndef show(gain=1.0):\n"
                 "    print(f'gain = {gain:.2f}')"),
        ("code", "def double(x):\n    raise NotImplementedError('double')"),
        ("code", "try:\n    print(double(3))\nexcept NotImplementedError:\n    print('double is not written yet')"),
    ]),
    "fixtures/broken.ipynb": _fixture_notebook([
        ("code", "x = 1"),
        ("code", "raise ValueError('fixture failure on purpose')"),
        ("code", "print('never reached')"),
    ]),
}


# --------------------------------------------------------------------------------------------------------
# module fixtures: one server, one browser
# --------------------------------------------------------------------------------------------------------
def _require_browser():
    problem = browser_missing()
    if problem:
        pytest.fail(problem + (" (CI=true: this is a failure, not a skip)" if os.environ.get("CI") else ""),
                    pytrace=False)


@pytest.fixture(scope="module")
def lab_root(tmp_path_factory):
    """A throw-away copy of chapters/ and labs/ (running cells never touches the repository) plus fixtures."""
    root = tmp_path_factory.mktemp("lab-root")
    ignore = shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__")
    for folder in ("chapters", "labs"):
        if (REPO / folder).is_dir():
            shutil.copytree(REPO / folder, root / folder, ignore=ignore)
    for rel, nb in FIXTURES.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, root / rel)
    return root


@pytest.fixture(scope="module")
def headless(request, lab_root):
    """Headless runs of the selected released labs, started in the background while the browser works."""
    from concurrent.futures import ThreadPoolExecutor

    wanted = [item.callspec.params["rel"] for item in request.session.items
              if item.originalname == "test_released_lab_in_jupyterlab" and hasattr(item, "callspec")]
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="headless-lab")
    futures = {rel: pool.submit(headless_outputs, lab_root, rel) for rel in wanted}
    yield futures
    for f in futures.values():
        f.cancel()
    pool.shutdown(wait=True)  # a running execution finishes and its kernel is shut down by nbclient


@pytest.fixture(scope="module")
def lab_server(lab_root, headless):
    _require_browser()
    SUMMARY.clear()
    server = LabServer(lab_root, ARTIFACTS / "browser" / "jupyter-server.log", env={"COURSE_FAST": "1"}).start()
    yield server
    SHOTS.mkdir(parents=True, exist_ok=True)
    (SHOTS / "summary.txt").write_text("\n".join(SUMMARY) + "\n")
    leftovers = server.stop()
    assert not leftovers, f"processes outlived the JupyterLab shutdown and had to be killed: {leftovers}"


@pytest.fixture(scope="module")
def browser(tmp_path_factory, lab_server):
    import psutil

    driver = start_chromium(tmp_path_factory.mktemp("chromium-profile"))
    service = psutil.Process(driver.service.process.pid)
    yield driver
    procs = [service] + service.children(recursive=True)  # chromedriver, chromium and its helpers
    with contextlib.suppress(Exception):  # the page's console errors, for diagnosing a failure
        SHOTS.mkdir(parents=True, exist_ok=True)
        (SHOTS / "console.log").write_text("\n".join(f"{e.get('level')} {e.get('message')}"
                                                   for e in driver.get_log("browser")))
    driver.quit()
    _, alive = psutil.wait_procs(procs, timeout=10)
    for p in alive:
        with contextlib.suppress(psutil.Error):
            p.kill()
    assert not alive, f"browser processes outlived driver.quit() and had to be killed: {[p.pid for p in alive]}"


@contextlib.contextmanager
def opened(driver, server, rel):
    """Open ``rel`` in JupyterLab; on failure keep a screenshot; always close it and shut its kernel down."""
    page = NotebookPage(driver, server, rel, SHOTS)
    shot = rel.replace("/", "__").removesuffix(".ipynb")
    try:
        page.open()
        yield page
    except BaseException:
        with contextlib.suppress(Exception):
            print(f"screenshot of the failure: {page.screenshot(f'FAILED-{shot}.png')}")
        raise
    finally:
        try:
            page.close_and_shutdown()
        except Exception as exc:  # the UI did not close it: end the kernel through the API, and say so
            for s in server.sessions():
                if s.get("path") == rel:
                    server.api("DELETE", f"sessions/{s['id']}")
            warnings.warn(f"{rel}: File > Close and Shut Down did not complete ({exc}); kernel ended via the API")


# --------------------------------------------------------------------------------------------------------
# shared assertions
# --------------------------------------------------------------------------------------------------------
def _fmt(items):
    return "\n".join(f"  cell {i} ({head!r}): {msg}" for i, head, msg in items)


def assert_ran_cleanly(run: NotebookRun):
    errors = run.errors()
    assert not errors, f"{run.path}: error output in the browser:\n{_fmt(errors)}"
    skipped = run.not_executed()
    assert not skipped, f"{run.path}: cells not executed by Run All Cells: {skipped[:5]}"
    problems = run.render_problems()
    assert not problems, f"{run.path}: outputs not rendered:\n{_fmt(problems)}"
    for i, head, text in run.stderr_notes():
        warnings.warn(f"{run.path}: cell {i} ({head!r}) wrote to stderr: {text!r}")


def _uses_widgets(rel):
    src = "\n".join(c.source for c in nbformat.read(REPO / rel, as_version=4).cells if c.cell_type == "code")
    widgets = re.search(r"\bipywidgets\b|\binteract(ive)?\(|^\s*@interact", src, re.M)
    sliders = re.search(r"Slider\(|\binteract(ive)?\(|^\s*@interact", src, re.M)
    return bool(widgets), bool(sliders)


def assert_widgets_rendered(rel, run):
    widgets, sliders = _uses_widgets(rel)
    if widgets:
        n = sum(c["dom_widgets"] for c in run.cells)
        assert n >= 1, f"{rel} uses ipywidgets but no widget rendered on the page"
    if sliders:
        n = sum(c["dom_sliders"] for c in run.cells)
        assert n >= 1, f"{rel} builds sliders (interact/…Slider) but the page shows no slider element"


def record(rel, run, seconds):
    """One line per notebook in build/artifacts/browser/summary.txt (what the page showed, how long it took)."""
    cells = run.code_cells()
    line = (f"{rel}: {len(cells)} code cells, {run.dom_images()} images, "
            f"{sum(c['dom_widgets'] for c in cells)} widgets, {sum(c['dom_sliders'] for c in cells)} sliders, "
            f"{len(run.errors())} errors, {seconds:.1f} s open+run+close")
    SUMMARY.append(line)
    print(line)


def run_notebook(driver, server, rel, timeout=300):
    start = time.monotonic()
    with opened(driver, server, rel) as page:
        run = page.wait_rendered(page.run_all_from_menu(timeout=timeout))
        errors = run.errors()
        if errors:
            page.scroll_to_cell(errors[0][0])
        else:
            page.scroll_to_first_output()
        page.screenshot(rel.replace("/", "__").removesuffix(".ipynb") + ".png")
    record(rel, run, time.monotonic() - start)
    return run


# --------------------------------------------------------------------------------------------------------
# the harness on its fixtures
# --------------------------------------------------------------------------------------------------------
def test_chromium_and_chromedriver_are_installed():
    problem = browser_missing()
    assert problem is None, problem


def test_harness_sees_figure_slider_text_and_edits(browser, lab_server):
    body = ("def double(x):\n    # pasted, so the indentation must survive as is\n"
            "    if x:\n        return 2 * x\n    return 0")
    with opened(browser, lab_server, "fixtures/good.ipynb") as page:
        run = page.wait_rendered(page.run_all_from_menu())
        assert_ran_cleanly(run)
        cells = run.cells
        assert cells[1]["dom_images"] == 1, f"the figure cell rendered {cells[1]['dom_images']} images"
        assert cells[2]["dom_widgets"] == 1 and cells[2]["dom_sliders"] >= 1, cells[2]
        assert "gain = 1.00" in cells[2]["output_text"], cells[2]["output_text"]
        assert "double is not written yet" in cells[4]["output_text"]
        # a student's edit: paste a function over the stub, run it, run the cell that uses it
        page.replace_cell_source(3, body)
        assert page.editor_text(3) == body
        page.run_cell(3)
        after = page.run_cell(4)
        assert after["outputs"] and after["outputs"][0]["text"].strip() == "6", after
        page.screenshot("fixtures__good.png")


def test_harness_reports_an_error_and_the_cells_it_stopped(browser, lab_server):
    rel = "fixtures/broken.ipynb"
    failure_shot = SHOTS / "FAILED-fixtures__broken.png"
    failure_shot.unlink(missing_ok=True)
    with pytest.raises(AssertionError, match="fixture failure on purpose"):
        with opened(browser, lab_server, rel) as page:
            run = page.run_all_from_menu()
            errors = run.errors()
            assert [i for i, _, _ in errors] == [1], errors
            assert "ValueError: fixture failure on purpose" in errors[0][2]
            assert [i for i, _ in run.not_executed()] == [2]  # Run All stops at the failing cell
            assert_ran_cleanly(run)  # must raise, and the failure must leave a screenshot
    assert failure_shot.exists(), "a failing notebook left no screenshot"
    failure_shot.unlink()  # a deliberate failure: keep FAILED-* for real ones
    assert not [s for s in lab_server.sessions() if s.get("path") == rel], "the failing notebook's kernel lives on"


# --------------------------------------------------------------------------------------------------------
# the kit
# --------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("rel", CHAPTERS, ids=[Path(p).stem for p in CHAPTERS])
def test_chapter_in_jupyterlab(browser, lab_server, rel):
    run = run_notebook(browser, lab_server, rel)
    assert_ran_cleanly(run)
    assert run.dom_images() >= 1, f"{rel}: no figure rendered on the page (the kernel sent {run.model_images()})"
    assert_widgets_rendered(rel, run)


def headless_outputs(root, rel, timeout=300):
    """Execute the notebook without a browser (nbclient, inline figures): per cell, images and widget views."""
    from nbclient import NotebookClient

    path = root / rel
    nb = nbformat.read(path, as_version=4)
    # The same environment as the JupyterLab kernels: inline figures (no MPLBACKEND), COURSE_FAST.
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    env["COURSE_FAST"] = "1"
    NotebookClient(nb, timeout=timeout, kernel_name="python3", allow_errors=True,
                   resources={"metadata": {"path": str(path.parent)}}).execute(env=env)
    counts = []
    for cell in nb.cells:
        outs = cell.get("outputs", []) if cell.cell_type == "code" else []
        data = [o.get("data", {}) for o in outs]
        counts.append((sum(1 for d in data if {"image/png", "image/jpeg", "image/svg+xml"} & set(d)),
                       sum(1 for d in data if "application/vnd.jupyter.widget-view+json" in d)))
    return counts


@pytest.mark.parametrize("rel", LABS, ids=[Path(p).parent.name + "-" + Path(p).stem for p in LABS])
def test_released_lab_in_jupyterlab(browser, lab_server, lab_root, headless, rel):
    run = run_notebook(browser, lab_server, rel)
    assert_ran_cleanly(run)
    released = nbformat.read(REPO / rel, as_version=4)
    for i in _check_cells(released):  # nothing is written yet: every public check says so
        rows = parse_check_table(run.cells[i]["output_text"])
        assert rows, f"{rel}: cell {i} `check()` printed no table: {run.cells[i]['output_text'][:500]!r}"
        wrong = [r for r in rows if r[3] != "not yet done"]
        assert not wrong, f"{rel}: in the released lab every check should be 'not yet done', got {wrong}"
    expected = headless[rel].result(timeout=600) if rel in headless else headless_outputs(lab_root, rel)
    short = []
    for cell, (images, widgets) in zip(run.cells, expected):
        if cell["dom_images"] < images or cell["dom_widgets"] < widgets:
            short.append((cell["index"], cell["head"], f"headless: {images} image(s), {widgets} widget(s); "
                          f"browser: {cell['dom_images']} image(s), {cell['dom_widgets']} widget(s)"))
    assert not short, f"{rel}: the browser shows less than the headless run:\n{_fmt(short)}"
    assert_widgets_rendered(rel, run)


# --------------------------------------------------------------------------------------------------------
# a student fills in one function and reads check()
# --------------------------------------------------------------------------------------------------------
_SOLUTION_MARK = re.compile(r"^\s*### (BEGIN|END) SOLUTION\s*$")


def _student_version(source):
    """The solution cell as a student who got it right would type it: the markers removed."""
    return "\n".join(line for line in source.splitlines() if not _SOLUTION_MARK.match(line)).strip("\n")


def parse_check_table(text):
    """Rows of the ``check()`` table as (check, functions, points, result); the header and rule skipped."""
    rows = []
    lines = text.splitlines()
    for line in lines:
        if line.startswith("public checks:") or not line.strip():
            break
        parts = re.split(r"\s{2,}", line.strip())
        if len(parts) != 4 or set(line.strip()) <= {"-", " "} or parts[0] == "check":
            continue
        rows.append((parts[0], {f.strip() for f in parts[1].split(",")}, parts[2], parts[3]))
    return rows


def _check_cells(nb):
    return [i for i, c in enumerate(nb.cells)
            if c.cell_type == "code" and re.fullmatch(r"\s*check\(\s*\)\s*", c.source)]


def _fill_in_candidate(solution_nb, released_nb, public_functions):
    """First solution cell that defines one public-checked function and uses no other graded function."""
    released_ids = {nbcells.grade_id(c): i for i, c in enumerate(released_nb.cells)}
    for cell in solution_nb.cells:
        if cell.cell_type != "code" or not nbcells.is_solution(cell) or "### BEGIN SOLUTION" not in cell.source:
            continue
        src = _student_version(cell.source)
        try:
            tree = ast.parse(src)
        except SyntaxError:
            continue
        defs = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
        if len(defs) != 1 or defs[0] not in public_functions or nbcells.grade_id(cell) not in released_ids:
            continue
        used = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
        if used & (public_functions - {defs[0]}):
            continue
        return defs[0], src, released_ids[nbcells.grade_id(cell)]
    return None


@pytest.mark.skipif(f"labs/{FILL_IN_LAB}/{FILL_IN_LAB}.ipynb" not in LABS,
                    reason=f"labs/{FILL_IN_LAB}/{FILL_IN_LAB}.ipynb is not released yet")
def test_student_fills_in_one_function_and_runs_check(browser, lab_server):
    rel = f"labs/{FILL_IN_LAB}/{FILL_IN_LAB}.ipynb"
    released = nbformat.read(REPO / rel, as_version=4)
    solution = nbformat.read(REPO / "solutions" / FILL_IN_LAB / f"{FILL_IN_LAB}.ipynb", as_version=4)
    check_cells = _check_cells(released)
    assert check_cells, f"{rel} has no cell that is just `check()`"
    check_index = check_cells[-1]

    with opened(browser, lab_server, rel) as page:
        run = page.run_all_from_menu()
        assert_ran_cleanly(run)
        before = parse_check_table(page.cell_output_text(check_index))
        assert before, f"{rel}: the check() cell printed no table:\n{page.cell_output_text(check_index)}"
        not_done = [r for r in before if r[3] != "not yet done"]
        assert not not_done, f"{rel}: with every function a stub, check() should say 'not yet done': {not_done}"

        public = set().union(*(r[1] for r in before))
        candidate = _fill_in_candidate(solution, released, public)
        assert candidate, f"no solution cell of {FILL_IN_LAB} defines exactly one function with public checks"
        function, source, cell_index = candidate

        page.replace_cell_source(cell_index, source)
        filled = page.run_cell(cell_index)
        errors = NotebookRun(rel, [filled]).errors()
        assert not errors, f"{rel}: the pasted solution of {function} failed:\n{_fmt(errors)}"

        page.run_cell(check_index)
        table_text = page.cell_output_text(check_index)
        page.screenshot(f"{FILL_IN_LAB}-check-after-{function}.png")

    after = parse_check_table(table_text)
    mine = [r for r in after if r[1] == {function}]
    others = [r for r in after if function not in r[1]]
    assert mine, f"check() lists no check of {function} alone:\n{table_text}"
    assert all(r[3] == "passed" for r in mine), f"{function}'s checks should pass:\n{table_text}"
    assert all(r[3] == "not yet done" for r in others), f"the other functions should be 'not yet done':\n{table_text}"
    earned = re.search(r"public checks: ([\d.]+)/([\d.]+) points", table_text)
    assert earned, f"no points line under the table:\n{table_text}"
    mine_points = sum(float(r[2].split("/")[0]) for r in mine)
    assert float(earned.group(1)) == pytest.approx(mine_points), table_text


# --------------------------------------------------------------------------------------------------------
# Roger's viewer
# --------------------------------------------------------------------------------------------------------
_INK_JS = r"""
// Distinct colours on a coarse grid over the element's largest canvas or image: a drawing has several.
const root = arguments[0];
const cands = Array.from(root.querySelectorAll('canvas, img'))
  .filter(e => (e.tagName === 'CANVAS' ? e.width * e.height : (e.complete ? e.naturalWidth * e.naturalHeight : 0)) > 0);
if (!cands.length) { return {found: 0, colours: 0}; }
cands.sort((a, b) => (b.width * b.height) - (a.width * a.height));
const src = cands[0];
const w = src.tagName === 'CANVAS' ? src.width : src.naturalWidth;
const h = src.tagName === 'CANVAS' ? src.height : src.naturalHeight;
const c = document.createElement('canvas'); c.width = w; c.height = h;
const ctx = c.getContext('2d'); ctx.drawImage(src, 0, 0);
const px = ctx.getImageData(0, 0, w, h).data;
const seen = new Set();
for (let y = 0; y < h; y += Math.max(1, Math.floor(h / 60)))
  for (let x = 0; x < w; x += Math.max(1, Math.floor(w / 60))) {
    const k = 4 * (y * w + x); seen.add(px[k] + ',' + px[k + 1] + ',' + px[k + 2]);
  }
return {found: cands.length, colours: seen.size, tag: src.tagName, width: w, height: h};
"""


def paste_solutions(page, released, solution):
    """Paste the student version of every solution cell into the released lab's matching cell (by grade id)."""
    released_ids = {nbcells.grade_id(c): i for i, c in enumerate(released.cells)}
    pasted = []
    for cell in solution.cells:
        grade_id = nbcells.grade_id(cell)
        if cell.cell_type == "code" and "### BEGIN SOLUTION" in cell.source and grade_id in released_ids:
            page.replace_cell_source(released_ids[grade_id], _student_version(cell.source))
            pasted.append(grade_id)
    return pasted


def viewer_cells(nb):
    """Code cells that start the viewer (they construct it or say so)."""
    return [i for i, c in enumerate(nb.cells)
            if c.cell_type == "code" and re.search(r"BallPlacer|[Vv]iewer|show_run", c.source)]


def drive_viewer(page, cells, timeout=180):
    """Find the viewer's widget, press its button (place and run) and wait until it draws; returns (cell, ink)."""
    from selenium.webdriver.common.by import By

    def controls():
        for i in cells:
            buttons = [b for b in page.cell_element(i).find_elements(By.CSS_SELECTOR, ".jupyter-widgets button")
                       if b.is_displayed() and b.text.strip()]
            if buttons:
                return i, buttons[0]
        return None

    index, button = wait_for(controls, 30, "the viewer's widget (sliders and a button) to render")
    page._js("arguments[0].scrollIntoView({block: 'start'});", page.cell_element(index))
    button.click()

    def drawing():
        ink = page._js(_INK_JS, page.cell_element(index))
        return ink if ink["found"] and ink["colours"] >= 3 else None

    try:
        ink = wait_for(drawing, timeout / 3, "the viewer to draw after 'place and run' (an image or canvas)",
                       interval=0.5)
    except BrowserTestError:
        # A click that reaches the widget before its comm is live is dropped silently: press once more.
        index, button = wait_for(controls, 30, "the viewer's widget (sliders and a button) to render")
        button.click()
        ink = wait_for(drawing, 2 * timeout / 3, "the viewer to draw after pressing 'place and run' twice",
                       interval=0.5)
    # The drawing is an animation player: jump to its last frame and see that the picture moved.
    frame_src = "const i = arguments[0].querySelector('img[id^=\"_anim_img\"]'); return i ? i.src : null;"
    first = page._js(frame_src, page.cell_element(index))
    last = [b for b in page.cell_element(index).find_elements(By.CSS_SELECTOR, 'button[title="Last frame"]')
            if b.is_displayed()]
    ink["animated"] = None
    if first and last:
        last[0].click()
        wait_for(lambda: page._js(frame_src, page.cell_element(index)) != first, 10,
                 "the viewer's animation to show another frame after 'Last frame'")
        ink["animated"] = True
    return index, ink


@pytest.mark.skipif(ROGER_LAB not in LABS, reason=f"{ROGER_LAB} is not released yet")
def test_roger_viewer_draws(browser, lab_server):
    """Complete lab 7 through the editor, run it, press the viewer's button and watch Roger reach."""
    released = nbformat.read(REPO / ROGER_LAB, as_version=4)
    solution = nbformat.read(REPO / "solutions" / "lab7" / "lab7.ipynb", as_version=4)
    cells = viewer_cells(released)
    assert cells, f"{ROGER_LAB} has no code cell that starts the viewer"
    with opened(browser, lab_server, ROGER_LAB) as page:
        pasted = paste_solutions(page, released, solution)
        assert pasted, f"no solution cell of solutions/lab7 matches a cell of {ROGER_LAB}"
        run = page.wait_rendered(page.run_all_from_menu())
        assert_ran_cleanly(run)
        for i in _check_cells(released):  # every function written: every public check passes
            rows = parse_check_table(run.cells[i]["output_text"])
            assert rows and all(r[3] == "passed" for r in rows), run.cells[i]["output_text"]
        index, ink = drive_viewer(page, cells)
        time.sleep(1.0)  # let the player and the error plot settle for the picture
        page._js("arguments[0].scrollIntoView({block: 'start'});", page.cell_element(index))
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        page.driver.save_screenshot(str(ARTIFACTS / "roger_viewer.png"))
    print(f"Roger viewer: cell {index} drew a {ink['tag']} of {ink['width']}x{ink['height']} px with "
          f"{ink['colours']} colours on a 60x60 grid (animation frames differ: {ink['animated']}); "
          f"pasted {len(pasted)} solution cells")
    assert (ARTIFACTS / "roger_viewer.png").stat().st_size > 10_000
