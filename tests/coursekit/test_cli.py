"""Tests of the command line (coursekit): lazy start-up, every command listed, import errors not hidden."""
import subprocess
import sys
import types

import pytest

from coursekit import cli

HEAVY = ("pymunk", "control", "sympy", "numpy", "scipy", "matplotlib", "nbformat", "nbgrader")


def test_help_imports_no_heavy_package():
    code = ("import contextlib, io, sys\n"
            "from coursekit.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
            "    try:\n"
            "        main(['--help'])\n"
            "    except SystemExit:\n"
            "        pass\n"
            f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))\n"
            "print('sim' in out.getvalue() and 'grade' in out.getvalue())\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    loaded, listed = done.stdout.split("\n")[:2]
    assert loaded == "[]", f"course --help imported {loaded}"
    assert listed == "True"


def test_every_command_module_is_listed():
    names = set(cli.available_commands())
    assert {"build", "check", "demo", "errata", "grade", "release", "sim"} <= names


def test_a_command_that_does_not_import_is_an_error(tmp_path, monkeypatch):
    pkg = tmp_path / "fakecommands"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "good.py").write_text("HELP = 'ok'\ndef add_arguments(p): pass\ndef run(args): return 0\n")
    (pkg / "broken.py").write_text("import no_such_module_anywhere\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import importlib

    fake = importlib.import_module("fakecommands")
    with pytest.raises(ImportError, match="no_such_module_anywhere"):
        cli.available_commands(fake)
    (pkg / "broken.py").write_text("HELP = 'no run'\n")
    sys.modules.pop("fakecommands.broken", None)
    with pytest.raises(TypeError, match="lacks add_arguments, run"):
        cli.available_commands(fake)


def test_only_the_chosen_commands_arguments_are_built(monkeypatch):
    built = []

    def command(name):
        mod = types.SimpleNamespace(HELP=name, run=lambda args: 7)
        mod.add_arguments = lambda p: built.append(name) or p.add_argument("--x", type=int, default=1)
        return mod

    monkeypatch.setattr(cli, "available_commands", lambda: {"one": command("one"), "two": command("two")})
    assert cli.main(["two", "--x", "3"]) == 7
    assert built == ["two"]


def test_no_command_prints_help_and_exits_2(capsys):
    assert cli.main([]) == 2
    assert "COMMAND" in capsys.readouterr().out


def test_python_dash_m_course_still_runs_the_cli():
    done = subprocess.run([sys.executable, "-m", "course", "--help"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "release" in done.stdout
