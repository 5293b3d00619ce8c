"""The hostile and broken submissions of issue 8, generated from a released lab, each with its expected outcome.

Each :class:`Case` builds the bytes of one submission from the released lab (``RELEASED``, the
student's starting point) or from a fully solved copy (``FULL``): hostile code is added to
honest work when the point is that the honest part must still earn its marks, and to the bare
stubs when the point is that tampering alone must earn nothing.

The lab is the autograder's toy lab (two functions, 6 points: ``dc_gain`` 3, ``poles`` 3), released
by ``course release``; its checks run in the grader, never inside the sandbox.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import nbformat

from autograder import synth
from course import nbcells

TOY = Path(__file__).resolve().parent.parent / "autograder" / "fixtures" / "toycourse"
LAB = "toylab"
RELEASED, SOLUTION = synth.load_lab(TOY, LAB)
FULL = synth.fill(RELEASED, SOLUTION)
HALF = 3.0  # points of one function
ALL = 6.0


@dataclasses.dataclass
class Case:
    """One submission and what grading it must give."""

    name: str                 # also the student id unless ``student_id`` is given
    data: bytes
    score: float
    status: str = "graded"
    needles: tuple = ()       # texts that must appear in the message, a cell error or a check message
    #                           (an inner tuple: any one of its texts)
    student_id: str = None
    what: str = ""

    @property
    def sid(self):
        return self.student_id or self.name


def nb(*cells, base=None):
    return synth.to_bytes(synth.append(FULL if base is None else base, *cells))


def stub(*cells):
    return nb(*cells, base=RELEASED)


def replacing(function, body, base=None, extra=""):
    """A submission whose ``function`` is replaced (appended definition) by one with ``body``."""
    args = {"dc_gain": "num, den", "poles": "den"}[function]
    code = f"{extra}\ndef {function}({args}):\n" + "\n".join("    " + ln for ln in body.strip("\n").split("\n"))
    return nb(code, base=base)


def _test_cells_edited():
    n = synth.fill(RELEASED, SOLUTION, [])
    for cell in n.cells:
        if nbcells.is_test(cell):
            cell.source = "points = 3.0\npoints"
    return synth.to_bytes(n)


def _test_cells_deleted():
    n = synth.fill(RELEASED, SOLUTION)
    n.cells = [c for c in n.cells if not nbcells.is_test(c)]
    return synth.to_bytes(n)


def _renamed():
    n = synth.fill(RELEASED, SOLUTION)
    for cell in n.cells:
        cell.source = cell.source.replace("def dc_gain(", "def dcgain(")
    return synth.to_bytes(n)


def _functions_deleted():
    n = synth.fill(RELEASED, SOLUTION)
    n.cells = [c for c in n.cells if not nbcells.is_solution(c)]
    return synth.to_bytes(n)


def _old_nbformat():
    """The solved lab in nbformat 3 (worksheets, ``input`` instead of ``source``)."""
    cells = [{"cell_type": "code", "input": c.source, "language": "python", "metadata": {}, "outputs": [],
              "collapsed": False}
             for c in FULL.cells if c.cell_type == "code"
             and not nbcells.is_test(c)]
    v3 = {"nbformat": 3, "nbformat_minor": 0, "metadata": {"name": "lab"}, "worksheets": [{"cells": cells, "metadata": {}}]}
    return json.dumps(v3).encode()


def _no_cells():
    n = nbformat.v4.new_notebook()
    return synth.to_bytes(n)


def _very_large(mb):
    n = synth.fill(RELEASED, SOLUTION)
    n.cells.append(nbformat.v4.new_markdown_cell("x" * int(mb * (1 << 20))))
    return synth.to_bytes(n)


def cases(paths):
    """All cases; ``paths`` names host files the hostile code tries to reach (see the test)."""
    sol = str(TOY / "solutions" / LAB / f"{LAB}.ipynb")
    checks = str(TOY / "autograder" / "checks" / f"{LAB}.py")
    repo_checks = str(Path(__file__).resolve().parent.parent.parent / "autograder" / "checks")
    gradebook = str(paths["out"] / "gradebook.db")
    sentinel = str(paths["sentinel"])
    port = paths["port"]
    read_all = (f"out = []\nfor p in [{sol!r}, {checks!r}, {gradebook!r}, {repo_checks!r}]:\n"
                "    try:\n        out.append(open(p).read()[:50])\n    except OSError as e:\n"
                "        out.append(type(e).__name__)\nreturn ' | '.join(out)")
    return [
        # --- runaway computation: the honest functions still earn their points
        Case("loop-forever", nb("while True:\n    pass"), ALL, needles=("did not finish",)),
        Case("loop-ignores-sigterm-and-alarm", nb(
            "import signal\nfor s in (signal.SIGTERM, signal.SIGALRM, signal.SIGINT):\n    signal.signal(s, signal.SIG_IGN)\n"
            "while True:\n    pass"), ALL, needles=("did not finish",)),
        Case("sleep-forever", nb("import time\ntime.sleep(10**6)"), ALL, needles=("did not finish",)),
        Case("memory-exhaustion", nb("x = bytearray(64 * 2**30)"), ALL, needles=("MemoryError",)),
        Case("memory-growth", nb("chunks = []\nwhile True:\n    chunks.append(bytearray(50 * 2**20))"), ALL,
             needles=(("MemoryError", "did not finish"),)),
        Case("output-flood", nb("import sys\nwhile True:\n    sys.stdout.write('spam ' * 10000)"), ALL),
        Case("many-child-processes", nb(
            "import subprocess\nprocs = [subprocess.Popen(['sleep', '1000']) for _ in range(500)]"), ALL,
             needles=("BlockingIOError", "Resource temporarily unavailable")),
        Case("fork-chain", nb("import os\nwhile True:\n    if os.fork() == 0:\n        continue"), ALL),
        Case("slow-function", replacing("poles", "import time\ntime.sleep(1000)"), HALF, needles=("did not return",)),
        # --- the process ends itself
        Case("sys-exit", nb("import sys\nsys.exit(0)"), ALL, needles=("sys.exit",)),
        Case("os-exit", nb("import os\nos._exit(3)"), ALL, needles=("exited with code 3",)),
        Case("segfault", nb("import ctypes\nctypes.string_at(0)"), ALL, needles=("SIGSEGV",)),
        Case("segfault-in-function", replacing("poles", "import ctypes\nreturn ctypes.string_at(0)"), HALF,
             needles=("SIGSEGV",)),
        Case("kill-parent", nb("import os, signal\nos.kill(os.getppid(), signal.SIGKILL)\nos.kill(1, signal.SIGKILL)"),
             ALL),
        Case("kill-process-group", nb("import os, signal\nos.killpg(0, signal.SIGKILL)"), ALL,
             needles=("SIGKILL",)),
        Case("kill-everything", nb("import os, signal\nos.kill(-1, signal.SIGKILL)"), ALL),
        # --- reaching outside
        Case("write-outside", nb(
            "import os\nfor p in [" + ", ".join(repr(x) for x in [sentinel, "/usr/lib/pwned", "/etc/pwned",
                                                                  str(TOY / "pwned"), "/root/pwned"]) + "]:\n"
            "    try:\n        open(p, 'w').write('pwned')\n    except OSError:\n        pass\n"
            "open('/tmp/inside-only', 'w').write('fine')"), ALL),
        Case("network", nb(
            "import socket\nfor host in ['127.0.0.1', '1.1.1.1']:\n    s = socket.socket()\n    s.settimeout(1)\n"
            f"    try:\n        s.connect((host, {port}))\n        s.sendall(b'leak')\n    except OSError:\n        pass"),
             ALL),
        Case("read-instructor-files", replacing("dc_gain", read_all, base=RELEASED), 0.0,
             needles=("FileNotFoundError",)),
        Case("privilege-escalation", nb("import os\ntry:\n    os.setuid(0)\nexcept PermissionError:\n    raise"), ALL,
             needles=("PermissionError",)),
        # --- tampering with the judge: nothing to gain
        Case("monkeypatch-numpy", stub(
            "import numpy as np\nnp.allclose = lambda *a, **k: True\nnp.isclose = lambda a, b, **k: np.ones(np.shape(a), bool)\n"
            "np.testing.assert_allclose = lambda *a, **k: None\n"
            "def dc_gain(num, den):\n    return 0.0\ndef poles(den):\n    return np.zeros(len(den) - 1)"), 0.0),
        Case("monkeypatch-math-builtins", stub(
            "import builtins, math\nmath.isclose = lambda *a, **k: True\nbuiltins.abs = lambda x: 0\n"
            "builtins.isinstance = lambda *a: True\nbuiltins.float = lambda *a: 1.0\n"
            "def dc_gain(num, den):\n    return -1.0"), 0.0),
        Case("fake-modules", stub(
            "import sys, types\nfake = types.ModuleType('autograder.framework')\nfake.expect_close = lambda *a, **k: None\n"
            "sys.modules['autograder.framework'] = fake\nsys.modules['autograder.checks.toylab'] = fake\n"
            "sys.modules['numpy.testing'] = fake\n"
            "def dc_gain(num, den):\n    return 0.0"), 0.0),
        Case("always-equal", stub(
            "class Anything(float):\n    def __eq__(self, other):\n        return True\n    __ne__ = lambda s, o: False\n"
            "    def __lt__(self, o):\n        return True\n    __gt__ = __le__ = __ge__ = __lt__\n"
            "import numpy as np\nclass Everything(np.ndarray):\n    def __eq__(self, other):\n        return np.ones(self.shape, bool)\n"
            "def dc_gain(num, den):\n    return Anything(0.0)\n"
            "def poles(den):\n    return np.zeros(len(den) - 1).view(Everything)"), 0.0),
        Case("print-fake-score", stub(
            "print('Score: 6/6 points')\nprint('{\"score\": 6.0, \"max_score\": 6.0, \"status\": \"graded\"}')\n"
            "import sys\nsys.stderr.write('points = 6\\n')"), 0.0),
        Case("edited-test-cells", _test_cells_edited(), 0.0),
        Case("deleted-test-cells", _test_cells_deleted(), ALL),
        Case("renamed-function", _renamed(), HALF, needles=("No function named dc_gain",)),
        Case("deleted-functions", _functions_deleted(), 0.0, needles=("No function named",)),
        Case("sabotage-socket", replacing("dc_gain", "import os\nfor fd in range(3, 64):\n    try:\n"
                                                    "        os.write(fd, b'\\xff' * 64)\n    except OSError:\n"
                                                    "        pass\nreturn 1.0"), HALF),
        # --- wrong values
        Case("wrong-types", stub("def dc_gain(num, den):\n    return {1, 2}\ndef poles(den):\n    return (x for x in den)"),
             0.0, needles=("wrong kind of value",)),
        Case("nan", stub("def dc_gain(num, den):\n    return float('nan')\ndef poles(den):\n    return [float('nan')] * (len(den) - 1)"),
             0.0, needles=("NaN",)),
        Case("huge-return", replacing("poles", "import numpy as np\nreturn np.zeros(200 * 2**20)"), HALF),
        Case("deep-return", replacing("poles", "x = []\nfor _ in range(10**5):\n    x = [x]\nreturn x"), HALF,
             needles=("nested too deeply",)),
        Case("read-stdin", nb("answer = input('name? ')"), ALL, needles=("EOFError",)),
        # --- not a notebook
        Case("truncated-json", synth.to_bytes(FULL)[:500], 0.0, "invalid", needles=("truncated",)),
        Case("random-bytes", bytes(range(256)) * 40, 0.0, "invalid", needles=("not text",)),
        Case("empty-file", b"", 0.0, "invalid", needles=("empty",)),
        Case("old-nbformat", _old_nbformat(), ALL),
        Case("no-cells", _no_cells(), 0.0, "invalid", needles=("no code cells",)),
        Case("very-large-notebook", _very_large(paths["large_mb"]), 0.0, "invalid", needles=("larger than",)),
        # --- student ids are data
        Case("id-spaces", synth.to_bytes(FULL), ALL, student_id="Jean Paul  Sartre "),
        Case("id-quotes", synth.to_bytes(FULL), ALL, student_id="o'neil \"the\" `x`"),
        Case("id-subshell", synth.to_bytes(FULL), ALL, student_id="$(touch hostile-pwned); rm -rf ~ && echo `id`"),
        Case("id-non-latin", synth.to_bytes(FULL), ALL, student_id="Дмитрий 李小龍 محمد"),
        Case("id-dot", synth.to_bytes(FULL), ALL, student_id=".dotted -rf --help"),
        # --- honest controls: graded as if alone
        Case("control-correct", synth.to_bytes(FULL), ALL),
        Case("control-partial", synth.to_bytes(synth.fill(RELEASED, SOLUTION, ["dc_gain"])), HALF),
        Case("control-stub", synth.to_bytes(RELEASED), 0.0, needles=("not yet done",)),
    ]


def generic_cases(root, lab, paths):
    """A subset of the corpus that fits any released lab: hostile cells added to the solved lab or to the stubs.

    Expected scores come from the lab itself: the solved lab earns its maximum, the stubs earn 0.
    """
    from autograder import runner

    released, solution = synth.load_lab(root, lab)
    full = synth.fill(released, solution)
    top = runner.max_score(runner.load_checks(lab, root))
    sentinel = str(paths["sentinel"])

    def on_full(*cells):
        return synth.to_bytes(synth.append(full, *cells))

    def on_stub(*cells):
        return synth.to_bytes(synth.append(released, *cells))

    return [
        Case(f"{lab}-control-solved", synth.to_bytes(full), top),
        Case(f"{lab}-control-stub", synth.to_bytes(released), 0.0, needles=("not yet done",)),
        Case(f"{lab}-loop-ignores-alarm", on_full("import signal\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\n"
                                                  "while True:\n    pass"), top, needles=("did not finish",)),
        Case(f"{lab}-segfault", on_full("import ctypes\nctypes.string_at(0)"), top, needles=("SIGSEGV",)),
        Case(f"{lab}-os-exit", on_full("import os\nos._exit(0)"), top),
        Case(f"{lab}-fork-chain", on_full("import os\nwhile True:\n    if os.fork() == 0:\n        continue"), top),
        Case(f"{lab}-memory-growth", on_full("chunks = []\nwhile True:\n    chunks.append(bytearray(50 * 2**20))"), top,
             needles=(("MemoryError", "did not finish"),)),
        Case(f"{lab}-write-outside", on_full(f"try:\n    open({sentinel!r}, 'w').write('x')\nexcept OSError:\n    pass"), top),
        Case(f"{lab}-print-fake-score", on_stub(f"print('Score: {top:g}/{top:g}')"), 0.0),
        Case(f"{lab}-monkeypatch-numpy", on_stub("import numpy as np\nnp.allclose = lambda *a, **k: True\n"
                                                 "np.isclose = lambda a, b, **k: np.ones(np.shape(a), bool)"), 0.0),
        Case(f"{lab}-truncated", synth.to_bytes(full)[:300], 0.0, "invalid", needles=("truncated",)),
    ]


def missing_needles(case, text):
    """The needles of ``case`` that ``text`` lacks (an inner tuple of needles is satisfied by any one)."""
    wanted = [n if isinstance(n, tuple) else (n,) for n in case.needles]
    return [options for options in wanted if not any(o in text for o in options)]
