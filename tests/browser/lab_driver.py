"""Drive JupyterLab in Debian's headless Chromium: start a server, open notebooks, run them from the menu.

The browser test (``tests/browser/test_jupyterlab.py``) uses three pieces from here:

* :class:`LabServer` starts ``python -m jupyter lab`` from the kit's environment on a free loopback port
  with a token, in a throw-away root folder and with fresh user settings, and stops it (kernels included).
* :func:`start_chromium` starts ``/usr/bin/chromium`` through ``/usr/bin/chromedriver`` with selenium;
  it never downloads a browser.
* :class:`NotebookPage` is one open notebook: run all cells from the menu, wait for the kernel, read the
  outputs (from the notebook model, which JupyterLab exposes when ``expose_app_in_browser`` is on) and
  check what the page rendered (from the DOM), replace a cell's source through its editor, close and shut down.

Actions go through the user interface (menus, clicks, keys, the clipboard); the notebook model is only
read, to know when execution is over and which output each cell received.
"""
from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
from contextlib import suppress
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["CHROMIUM", "CHROMEDRIVER", "CHROMIUM_FLAGS", "browser_missing", "LabServer", "start_chromium",
           "NotebookPage", "NotebookRun", "BrowserTestError", "wait_for"]

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--disable-quic", "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync")

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


class BrowserTestError(AssertionError):
    """A wait ran out or the page did not do what the test asked."""


class _GiveUp(BrowserTestError):
    """Raised inside a wait when waiting longer cannot help (e.g. the server process died)."""


def wait_for(predicate, timeout, what, interval=0.2):
    """Poll ``predicate()`` until it returns a truthy value; raise :class:`BrowserTestError` after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    last_exc = None
    while True:
        try:
            value = predicate()
            if value:
                return value
        except _GiveUp:
            raise
        except Exception as exc:  # the page may be re-rendering; keep polling and report the last problem
            last_exc = exc
        if time.monotonic() > deadline:
            detail = f" (last error: {type(last_exc).__name__}: {last_exc})" if last_exc else ""
            raise BrowserTestError(f"timed out after {timeout:g} s waiting for {what}{detail}")
        time.sleep(interval)


def browser_missing():
    """Return a sentence naming what is missing for the browser test, or ``None`` when all is there."""
    missing = [str(p) for p in (CHROMIUM, CHROMEDRIVER) if not (p.exists() and os.access(p, os.X_OK))]
    try:
        import selenium  # noqa: F401
    except ImportError:
        missing.append("the selenium package in this environment")
    if not missing:
        return None
    return ("the JupyterLab browser test needs Debian's Chromium and its driver: missing "
            + ", ".join(missing) + ". Install them with `tools/system-deps.sh test` (apt-get install chromium chromium-driver) "
            "(and `pip install selenium`); the test never downloads a browser.")


def _free_loopback_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# User settings for a fresh JupyterLab: no news or update checks (they open toasts and try the network),
# every cell attached to the DOM (so each cell's outputs can be inspected), no autosave racing the test.
_LAB_SETTINGS = {
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {"fetchNews": "false",
                                                                         "checkForUpdates": False},
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {"autosave": False},
}


class LabServer:
    """A JupyterLab server from this Python environment, on ``127.0.0.1`` with a random token.

    Parameters
    ----------
    root_dir : Path
        Folder served (notebooks are opened relative to it).
    log_path : Path
        Where the server's output goes (kept for failure reports).
    env : dict, optional
        Extra environment variables for the server and its kernels.
    """

    def __init__(self, root_dir, log_path, env=None):
        self.root_dir = Path(root_dir)
        self.log_path = Path(log_path)
        self.extra_env = dict(env or {})
        self.token = secrets.token_hex(16)
        self.port = None
        self.proc = None
        self._home = None

    @property
    def base_url(self):
        return f"http://127.0.0.1:{self.port}"

    def url(self, path, **query):
        query = {"token": self.token, **query}
        return f"{self.base_url}/{path.lstrip('/')}?" + urllib.parse.urlencode(query)

    def api(self, method, path, body=None, timeout=10):
        """Call the server's REST API; returns the decoded JSON (or ``None`` for an empty reply)."""
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(f"{self.base_url}/api/{path.lstrip('/')}", data=data, method=method,
                                     headers={"Authorization": f"token {self.token}",
                                              "Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=timeout) as resp:
            raw = resp.read()
        return json.loads(raw) if raw else None

    def log_tail(self, lines=40):
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-lines:])
        except OSError:
            return "(no server log)"

    def start(self, timeout=90):
        self._home = Path(tempfile.mkdtemp(prefix="lab-home-"))
        settings = self._home / "settings"
        for rel, values in _LAB_SETTINGS.items():
            target = settings / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(json.dumps(values))
        env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}  # the kernel picks the inline backend
        env.update({
            "JUPYTER_CONFIG_DIR": str(self._home / "config"),
            "JUPYTER_RUNTIME_DIR": str(self._home / "runtime"),
            "JUPYTERLAB_SETTINGS_DIR": str(settings),
            "JUPYTERLAB_WORKSPACES_DIR": str(self._home / "workspaces"),
            "IPYTHONDIR": str(self._home / "ipython"),
            "PYTHONDONTWRITEBYTECODE": "1",
        })
        env.update(self.extra_env)
        for attempt in range(3):  # another process may grab the free port before the server binds it
            try:
                return self._launch(env, timeout)
            except BrowserTestError as exc:
                if attempt == 2 or "already in use" not in str(exc):
                    raise

    def _launch(self, env, timeout):
        self.port = _free_loopback_port()
        cmd = [sys.executable, "-m", "jupyter", "lab", "--no-browser",
               "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={self.port}", "--ServerApp.port_retries=0",
               f"--IdentityProvider.token={self.token}", f"--ServerApp.root_dir={self.root_dir}",
               "--ServerApp.open_browser=False", "--LabApp.expose_app_in_browser=True",
               "--LabApp.news_url=", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
               "--ServerApp.terminals_enabled=False"]
        if hasattr(os, "geteuid") and os.geteuid() == 0:
            cmd.append("--allow-root")  # containers and CI runners often run as root
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        log = open(self.log_path, "wb")
        # Own session: at shutdown the whole group (server, kernels it forgot) can be signalled.
        self.proc = subprocess.Popen(cmd, cwd=self.root_dir, env=env, stdout=log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, start_new_session=True)
        log.close()

        def ready():
            if self.proc.poll() is not None:
                raise _GiveUp(f"jupyter lab exited with code {self.proc.returncode}:\n{self.log_tail()}")
            try:
                return self.api("GET", "status", timeout=2) is not None
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                return False

        try:
            wait_for(ready, timeout, "jupyter lab to answer on its port", interval=0.3)
        except BrowserTestError:
            self.stop(keep_home=True)
            raise
        return self

    def kernels(self):
        return self.api("GET", "kernels") or []

    def sessions(self):
        return self.api("GET", "sessions") or []

    def stop(self, timeout=20, keep_home=False):
        """Shut down kernels and the server; returns the pids that had to be killed (ideally none)."""
        killed = []
        if self.proc is None:
            return killed
        import psutil

        try:
            procs = [psutil.Process(self.proc.pid)]
            procs += procs[0].children(recursive=True)
        except psutil.NoSuchProcess:
            procs = []
        if self.proc.poll() is None:
            try:
                for s in self.sessions():
                    self.api("DELETE", f"sessions/{s['id']}")
                for k in self.kernels():
                    self.api("DELETE", f"kernels/{k['id']}")
                self.api("POST", "shutdown")
            except (urllib.error.URLError, ConnectionError, TimeoutError, OSError):
                pass
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                with suppress(ProcessLookupError, PermissionError):
                    os.killpg(self.proc.pid, signal.SIGTERM)
                try:
                    self.proc.wait(5)
                except subprocess.TimeoutExpired:
                    with suppress(ProcessLookupError, PermissionError):
                        os.killpg(self.proc.pid, signal.SIGKILL)
                    self.proc.wait(5)
        _, alive = psutil.wait_procs(procs, timeout=5)
        for p in alive:
            with suppress(psutil.Error):
                p.kill()
                killed.append(p.pid)
        if self._home and not keep_home:
            shutil.rmtree(self._home, ignore_errors=True)
        self.proc = None
        return killed


def start_chromium(user_data_dir, width=1400, height=1000):
    """Start headless Chromium (Debian's package) under chromedriver; returns a selenium WebDriver."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = str(CHROMIUM)
    for flag in CHROMIUM_FLAGS:
        opts.add_argument(flag)
    opts.add_argument(f"--user-data-dir={user_data_dir}")
    opts.add_argument(f"--window-size={width},{height}")
    opts.set_capability("unhandledPromptBehavior", "accept")
    opts.set_capability("goog:loggingPrefs", {"browser": "SEVERE"})
    service = Service(executable_path=str(CHROMEDRIVER))
    driver = webdriver.Chrome(service=service, options=opts)
    driver.set_page_load_timeout(60)
    driver.set_script_timeout(30)
    return driver


@dataclass
class NotebookRun:
    """What one notebook produced after *Run All Cells*, as read from the page."""

    path: str
    cells: list = field(default_factory=list)  # one dict per cell, see _CELLS_JS

    def code_cells(self):
        return [c for c in self.cells if c["type"] == "code"]

    def errors(self):
        """(cell index, first source line, message) for every error output and every traceback on stderr."""
        found = []
        for c in self.code_cells():
            for o in c["outputs"]:
                if o["output_type"] == "error":
                    tb = _ANSI.sub("", "\n".join(o.get("traceback") or []))
                    found.append((c["index"], c["head"], f"{o.get('ename')}: {o.get('evalue')}\n{tb[-1500:]}"))
                elif o["output_type"] == "stream" and o.get("name") == "stderr" and _looks_like_error(o["text"]):
                    found.append((c["index"], c["head"], "stderr: " + o["text"][-1500:]))
        return found

    def stderr_notes(self):
        return [(c["index"], c["head"], o["text"][-300:]) for c in self.code_cells() for o in c["outputs"]
                if o["output_type"] == "stream" and o.get("name") == "stderr" and not _looks_like_error(o["text"])]

    def not_executed(self):
        return [(c["index"], c["head"]) for c in self.code_cells() if c["source"].strip() and c["count"] is None]

    def model_images(self):
        return sum(c["model_images"] for c in self.cells)

    def dom_images(self):
        return sum(c["dom_images"] for c in self.cells)

    def render_problems(self):
        """Cells whose outputs the page did not render: images without pixels, widgets that did not show."""
        problems = []
        for c in self.code_cells():
            if c["dom_images"] < c["model_images"]:
                problems.append((c["index"], c["head"], f"{c['model_images']} image output(s) in the model but "
                                 f"{c['dom_images']} rendered <img> with pixels"))
            if c["dom_widgets"] < c["model_widgets"]:
                problems.append((c["index"], c["head"], f"{c['model_widgets']} widget view(s) in the model but "
                                 f"{c['dom_widgets']} rendered .jupyter-widgets view(s); page text: "
                                 f"{c['output_text'][:300]!r}"))
            if "Error displaying widget" in c["output_text"]:
                problems.append((c["index"], c["head"], "the widget manager reported: "
                                 + c["output_text"][:300]))
        return problems


def _looks_like_error(text):
    return bool(re.search(r"Traceback \(most recent call last\)|^\w*(Error|Exception)\b", text, re.M))


# Reads every cell of the notebook panel showing `path`: source, execution count and state, the outputs
# in the model, and what the DOM of the cell shows (images with pixels, widget views, sliders, text).
_CELLS_JS = r"""
const path = arguments[0];
const app = window.jupyterapp;
if (!app) { return {error: 'window.jupyterapp is missing (expose_app_in_browser off?)'}; }
const panel = Array.from(app.shell.widgets('main')).find(w => w.context && w.context.path === path);
if (!panel) { return {error: 'no open panel for ' + path}; }
const nb = panel.content;
const kernel = panel.sessionContext.session && panel.sessionContext.session.kernel;
const cells = [];
for (let i = 0; i < nb.widgets.length; i++) {
  const w = nb.widgets[i];
  const m = w.model;
  const src = m.sharedModel.getSource();
  const c = {index: i, type: m.type, source: src, head: src.split('\n')[0].slice(0, 80),
             count: null, state: null, outputs: [], model_images: 0, model_widgets: 0,
             dom_images: 0, dom_widgets: 0, dom_sliders: 0, dom_canvases: 0, output_text: ''};
  if (m.type === 'code') {
    c.count = m.executionCount;
    c.state = m.executionState || null;
    for (let j = 0; j < m.outputs.length; j++) {
      const o = m.outputs.get(j).toJSON();
      const data = o.data || {};
      if (o.output_type === 'stream') { o.text = Array.isArray(o.text) ? o.text.join('') : o.text; }
      if (data['image/png'] || data['image/jpeg'] || data['image/svg+xml']) { c.model_images++; }
      if (data['application/vnd.jupyter.widget-view+json']) { c.model_widgets++; }
      c.outputs.push({output_type: o.output_type, name: o.name, text: o.text, ename: o.ename,
                      evalue: o.evalue, traceback: o.traceback, mimes: Object.keys(data)});
    }
    const area = w.node.querySelector('.jp-OutputArea');
    if (area) {
      c.dom_images = Array.from(area.querySelectorAll('img'))
        .filter(img => img.complete && img.naturalWidth > 0 && img.naturalHeight > 0).length
        + area.querySelectorAll('.jp-RenderedSVG svg').length;
      // top-level widget views only (a VBox of sliders counts once)
      c.dom_widgets = area.querySelectorAll(
        '.jp-OutputArea-output .jupyter-widgets:not(.jupyter-widgets .jupyter-widgets)').length;
      c.dom_sliders = area.querySelectorAll('.widget-slider, .jupyter-widget-slider, input[type=range]').length;
      c.dom_canvases = Array.from(area.querySelectorAll('canvas'))
        .filter(cv => cv.width > 0 && cv.height > 0).length;
      c.output_text = area.innerText || '';
    }
  }
  cells.push(c);
}
return {kernel: kernel ? kernel.status : null, busy: panel.sessionContext.isReady ? false : true,
        dirty: panel.context.model.dirty, cells: cells};
"""


# A cheap poll while cells run: kernel status, and per code cell its execution count and state.
_STATUS_JS = r"""
const p = Array.from(window.jupyterapp.shell.widgets('main'))
  .find(w => w.context && w.context.path === arguments[0]);
if (!p) { return null; }
const k = p.sessionContext.session && p.sessionContext.session.kernel;
const cells = p.content.widgets.map(w => w.model.type !== 'code' ? null :
  {count: w.model.executionCount, state: w.model.executionState || null,
   empty: !w.model.sharedModel.getSource().trim()});
return {kernel: k ? k.status : null, cells: cells};
"""


class NotebookPage:
    """One notebook opened in JupyterLab in the given browser.

    Parameters
    ----------
    driver : selenium WebDriver
    server : LabServer
    path : str
        Notebook path relative to the server root, with forward slashes.
    artifacts : Path
        Folder for screenshots.
    """

    def __init__(self, driver, server, path, artifacts):
        self.driver = driver
        self.server = server
        self.path = path
        self.artifacts = Path(artifacts)

    # -- page plumbing -------------------------------------------------------------------------
    def _js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def snapshot(self):
        state = self._js(_CELLS_JS, self.path)
        if state is None or "error" in state:
            raise BrowserTestError(f"{self.path}: cannot read the notebook: {state and state.get('error')}")
        return state

    def screenshot(self, name):
        self.artifacts.mkdir(parents=True, exist_ok=True)
        target = self.artifacts / name
        self.driver.save_screenshot(str(target))
        return target

    def _find(self, css):
        from selenium.webdriver.common.by import By

        return self.driver.find_elements(By.CSS_SELECTOR, css)

    def _panel_css(self):
        return "#" + self._js(
            "const p = Array.from(window.jupyterapp.shell.widgets('main'))"
            ".find(w => w.context && w.context.path === arguments[0]); return p ? p.id : null;", self.path)

    # -- open, run, close ----------------------------------------------------------------------
    def _lab_loaded(self):
        with suppress(Exception):
            return bool(self._js("return !!(window.jupyterapp && window.jupyterapp.shell"
                                 " && document.querySelector('#jp-menu-panel'));"))
        return False

    def open(self, timeout=90):
        """Open this notebook and wait until its kernel is idle.

        When JupyterLab is already loaded and clean, File > Open from Path... (as a student would, and without
        reloading the app); otherwise load JupyterLab at the notebook's URL with a fresh workspace.
        """
        if self._lab_loaded() and not self._find(".jp-Dialog"):
            from selenium.webdriver.common.keys import Keys

            self.menu("File", "Open from Path")
            field = wait_for(lambda: [i for i in self._find(".jp-Dialog input") if i.is_displayed()], 10,
                             "the Open from Path dialog")[0]
            field.send_keys(self.path, Keys.ENTER)
        else:
            self.driver.get(self.server.url(f"lab/tree/{urllib.parse.quote(self.path)}", reset=""))
            wait_for(self._lab_loaded, timeout, f"JupyterLab to start in the browser for {self.path}")
        wait_for(lambda: self._js(
            "const p = Array.from(window.jupyterapp.shell.widgets('main'))"
            ".find(w => w.context && w.context.path === arguments[0]);"
            "return !!(p && p.context.isReady && p.content.widgets.length > 0);", self.path),
            timeout, f"{self.path} to open in a notebook panel")
        self.wait_kernel_idle(timeout)
        self.dismiss_dialogs()
        return self

    def kernel_status(self):
        return self._js(
            "const p = Array.from(window.jupyterapp.shell.widgets('main'))"
            ".find(w => w.context && w.context.path === arguments[0]);"
            "const k = p && p.sessionContext.session && p.sessionContext.session.kernel;"
            "return k ? k.status : null;", self.path)

    def wait_kernel_idle(self, timeout=60):
        wait_for(lambda: self.kernel_status() == "idle", timeout, f"the kernel of {self.path} to be idle")

    def dismiss_dialogs(self):
        """Close stray dialogs (kernel selection, toasts) that would swallow clicks."""
        for button in self._find(".jp-Dialog .jp-mod-accept"):
            with suppress(Exception):  # it may have closed by itself meanwhile
                button.click()

    def menu(self, top, item, timeout=10):
        """Click ``top`` in the menu bar, then ``item`` in the menu that opens (labels as shown)."""
        from selenium.webdriver.common.by import By

        def top_item():
            for el in self._find("#jp-menu-panel .lm-MenuBar-item, .lm-MenuBar-item"):
                if el.text.strip() == top:
                    return el
            return None

        def menu_item():
            for el in self._find(".lm-Menu:not(.lm-MenuBar) .lm-Menu-item"):
                label = el.find_elements(By.CSS_SELECTOR, ".lm-Menu-itemLabel")
                if label and label[0].text.strip().rstrip("…").strip() == item and el.is_displayed():
                    return el
            return None

        from selenium.common.exceptions import WebDriverException
        from selenium.webdriver.common.keys import Keys

        for attempt in range(3):
            try:
                wait_for(top_item, timeout, f"the menu bar entry {top!r}").click()
                entry = wait_for(menu_item, timeout, f"the menu entry {top} > {item}")
                if "lm-mod-disabled" in (entry.get_attribute("class") or ""):
                    raise BrowserTestError(f"the menu entry {top} > {item} is disabled")
                entry.click()
                return
            except (WebDriverException, BrowserTestError):
                if attempt == 2:
                    raise
                # a re-render swallowed the click or the wrong panel had focus: close the menu, refocus, retry
                with suppress(WebDriverException):
                    self.driver.switch_to.active_element.send_keys(Keys.ESCAPE)
                time.sleep(0.5)
                with suppress(Exception):
                    self.focus_notebook()

    def run_all_from_menu(self, timeout=300):
        """Run > Run All Cells, then wait until nothing is queued or running; returns a :class:`NotebookRun`."""
        self.wait_kernel_idle()
        self.focus_notebook()
        before = self._counts()
        self.menu("Run", "Run All Cells")
        # Execution has begun once some cell is queued/running or some cell's count changed (a notebook
        # that fails in its first cell is idle again before the first poll, its later cells without counts)
        wait_for(lambda: self._started(before), 30, f"Run All Cells to start in {self.path}")
        return self.wait_execution_done(timeout)

    def status(self):
        state = self._js(_STATUS_JS, self.path)
        if state is None:
            raise BrowserTestError(f"{self.path}: no open notebook panel")
        return state

    def _counts(self):
        return [c["count"] if c else None for c in self.status()["cells"]]

    def _started(self, before):
        s = self.status()
        code = [c for c in s["cells"] if c and not c["empty"]]
        return (s["kernel"] != "idle" or any(c["state"] == "running" for c in code)
                or [c["count"] if c else None for c in s["cells"]] != before)

    def wait_execution_done(self, timeout=300):
        stable = {"n": 0}

        def done():
            s = self.status()
            running = [c for c in s["cells"] if c and c["state"] == "running"]
            if s["kernel"] == "idle" and not running:
                stable["n"] += 1
            else:
                stable["n"] = 0
            return s if stable["n"] >= 3 else None  # idle across three polls: not between two cells

        try:
            state = wait_for(done, timeout, f"all cells of {self.path} to finish", interval=0.3)
        except BrowserTestError as exc:
            s = self.snapshot()
            busy = [(c["index"], c["head"]) for c in s["cells"] if c["type"] == "code" and c["state"] == "running"]
            raise BrowserTestError(f"{exc}; kernel {s['kernel']!r}, still running/queued: {busy[:3]}") from None
        # Let late renderers (images decoding, widget views) catch up before reading the DOM.
        time.sleep(0.5)
        return NotebookRun(self.path, self.snapshot()["cells"])

    def wait_rendered(self, run, timeout=20):
        """Re-read the page until every image and widget output has rendered (or ``timeout``)."""
        def settled():
            r = NotebookRun(self.path, self.snapshot()["cells"])
            return r if not r.render_problems() else None

        try:
            return wait_for(settled, timeout, f"the outputs of {self.path} to render", interval=0.5)
        except BrowserTestError:
            return NotebookRun(self.path, self.snapshot()["cells"])

    def scroll_to_first_output(self):
        """Bring the first figure (else the first widget) into view, for a screenshot that shows something."""
        self._js("""
            const p = Array.from(window.jupyterapp.shell.widgets('main'))
              .find(w => w.context && w.context.path === arguments[0]);
            if (!p) { return; }
            const el = p.node.querySelector('.jp-OutputArea img, .jp-OutputArea canvas')
              || p.node.querySelector('.jp-OutputArea .jupyter-widgets');
            if (el) { el.scrollIntoView({block: 'center'}); }
        """, self.path)
        time.sleep(0.2)

    def scroll_to_cell(self, index):
        self._js("arguments[0].scrollIntoView({block: 'start'});", self.cell_element(index))
        time.sleep(0.2)

    def focus_notebook(self):
        """Click the notebook's tab so menu commands act on it."""
        tabs = [t for t in self._find(".lm-DockPanel-tabBar .lm-TabBar-tab")
                if t.get_attribute("data-id") == self._panel_css().lstrip("#")]
        if tabs:
            tabs[0].click()

    def close_and_shutdown(self, timeout=30):
        """File > Close and Shut Down Notebook, confirm, and wait until the server has no session for it."""
        self.focus_notebook()
        self.menu("File", "Close and Shut Down Notebook")

        def confirm():
            # "Shut down the notebook?" -> Ok; should a save prompt come, discard (the folder is a copy).
            buttons = [b for b in self._find(".jp-Dialog button") if b.is_displayed()]
            for b in buttons:
                if b.text.strip() in ("Discard", "Don't Save"):
                    b.click()
                    return False
            for b in buttons:
                if "jp-mod-accept" in (b.get_attribute("class") or ""):
                    b.click()
                    return False
            return not self._find(".jp-Dialog") and self._js(
                "return !Array.from(window.jupyterapp.shell.widgets('main'))"
                ".some(w => w.context && w.context.path === arguments[0]);", self.path)

        wait_for(confirm, timeout, f"the close-and-shut-down dialog of {self.path}")
        wait_for(lambda: not any(s.get("path") == self.path for s in self.server.sessions()), timeout,
                 f"the server to end the kernel session of {self.path}")

    # -- cells -----------------------------------------------------------------------------------
    def cell_element(self, index):
        node = self._js(
            "const p = Array.from(window.jupyterapp.shell.widgets('main'))"
            ".find(w => w.context && w.context.path === arguments[0]);"
            "const w = p && p.content.widgets[arguments[1]]; return w ? w.node : null;", self.path, index)
        if node is None:
            raise BrowserTestError(f"{self.path}: cell {index} requested, the page has no such cell")
        return node

    def editor_text(self, index):
        return self._js("const w = arguments[0].querySelector('.cm-content');"
                        "return Array.from(w.querySelectorAll('.cm-line')).map(l => l.textContent).join('\\n');",
                        self.cell_element(index))

    def replace_cell_source(self, index, text, timeout=10):
        """Select cell ``index``, put the cursor in its editor, select all, and paste ``text`` over it."""
        from selenium.webdriver.common.action_chains import ActionChains
        from selenium.webdriver.common.by import By
        from selenium.webdriver.common.keys import Keys

        cell = self.cell_element(index)
        self._js("arguments[0].scrollIntoView({block: 'center'});", cell)
        editor = cell.find_element(By.CSS_SELECTOR, ".cm-content")
        editor.click()  # edit mode, cursor in this cell's CodeMirror
        ActionChains(self.driver).key_down(Keys.CONTROL).send_keys("a").key_up(Keys.CONTROL).perform()
        # A paste event carrying the text: CodeMirror inserts it verbatim (no auto-indent, no bracket closing),
        # as when a student pastes code from elsewhere.
        self._js("""
            const target = arguments[0], text = arguments[1];
            const dt = new DataTransfer();
            dt.setData('text/plain', text);
            target.dispatchEvent(new ClipboardEvent('paste', {clipboardData: dt, bubbles: true, cancelable: true}));
        """, editor, text)
        wait_for(lambda: self.editor_text(index) == text, timeout,
                 f"cell {index} of {self.path} to show the pasted source")

    def run_cell(self, index, timeout=120):
        """Select cell ``index``, run it with Run > Run Selected Cell and Do not Advance, wait for it and the kernel."""
        from selenium.webdriver.common.by import By

        cell = self.cell_element(index)
        self._js("arguments[0].scrollIntoView({block: 'center'});", cell)
        before = self.status()["cells"][index]["count"]
        prompt = cell.find_elements(By.CSS_SELECTOR, ".jp-InputPrompt")
        (prompt[0] if prompt else cell).click()  # command mode, this cell selected
        self.menu("Run", "Run Selected Cell and Do not Advance")

        def finished():
            c = self.status()["cells"][index]
            return c["count"] is not None and c["count"] != before and c["state"] != "running"

        wait_for(finished, timeout, f"cell {index} of {self.path} to run")
        self.wait_kernel_idle(timeout)
        time.sleep(0.3)
        return self.snapshot()["cells"][index]

    def cell_output_text(self, index):
        """The text the page shows in cell ``index``'s output area."""
        from selenium.webdriver.common.by import By

        areas = self.cell_element(index).find_elements(By.CSS_SELECTOR, ".jp-OutputArea")
        return areas[0].text if areas else ""
