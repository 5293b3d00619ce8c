"""autograder.sandbox.zygote: which warm-ups a lab's zygote runs."""
from pathlib import Path

from autograder.sandbox import zygote

ROOT = Path(__file__).resolve().parents[2]


def test_the_sympy_warm_up_runs_for_the_labs_whose_text_uses_sympy(tmp_path):
    assert zygote._lab_mentions(ROOT / "labs" / "lab2", "sympy")
    assert not zygote._lab_mentions(ROOT / "labs" / "lab1", "sympy")
    # no lab folder given: everything is warmed; a folder without notebooks mentions nothing
    assert zygote._lab_mentions(None, "sympy") and zygote._lab_mentions(tmp_path / "missing", "sympy") is False
    (tmp_path / "x.ipynb").write_text('{"cells": [{"source": "import sympy"}]}')
    assert zygote._lab_mentions(tmp_path, "sympy")


def test_sympy_is_kept_out_of_the_zygote_only_in_the_labs_that_never_mention_it():
    assert zygote._kept_out(ROOT / "labs" / "lab1") == ("sympy",)
    assert zygote._kept_out(ROOT / "labs" / "lab2") == () and zygote._kept_out(None) == ()


def test_the_user_s_matplotlib_font_list_is_bound_read_only_into_the_zygote(tmp_path, monkeypatch):
    from autograder.sandbox import bwrap

    monkeypatch.setenv("MPLCONFIGDIR", str(tmp_path))
    cmd = bwrap._bwrap_command("/usr/bin/python3", [], [], None)
    assert "--ro-bind" in cmd and not any("fontlist" in a for a in cmd)  # none yet: matplotlib scans
    (tmp_path / "fontlist-v390.json").write_text("{}")
    cmd = bwrap._bwrap_command("/usr/bin/python3", [], [], None)
    i = cmd.index(str(tmp_path / "fontlist-v390.json"))
    assert cmd[i - 1] == "--ro-bind" and cmd[i + 1] == "/tmp/.mpl/fontlist-v390.json"
    assert cmd.index("--tmpfs") < cmd.index("--dir") < i  # on the private /tmp, in a folder made for it
    assert bwrap._zygote_env()["MPLCONFIGDIR"] == "/tmp/.mpl"


def test_the_zygote_imports_what_the_lab_s_cells_import_at_their_top_level(tmp_path):
    assert "sim.roger" in zygote._lab_imports(ROOT / "labs" / "lab7")
    assert "numpy" in zygote._lab_imports(ROOT / "labs" / "lab1")  # after the cell's %matplotlib line
    cell = {"cell_type": "code", "source": ["%matplotlib inline\n", "import json.decoder\n",
                                            "from os import path, sep\n", "if False:\n", "    import tkinter\n"]}
    (tmp_path / "lab.ipynb").write_text(__import__("json").dumps({"cells": [cell, {"cell_type": "code",
                                                                                    "source": "x = (\n"}]}))
    assert zygote._lab_imports(tmp_path) == ["json.decoder", "os", "os.path", "os.sep"]
    assert zygote._lab_imports(None) == []
