"""docs/architecture.md stays true: every path it names exists in the repository."""
import re

from course.layout import KIT_ROOT

DOC = KIT_ROOT / "docs" / "architecture.md"
#: Generated or per-run places the page names on purpose (they exist after a command runs, not in git).
GENERATED = ("build/", "dist/", "DIR/", "submitted/")
_TOP = ("course/", "coursekit/", "autograder/", "sim/", "chapters/", "solutions/", "labs/", "tests/",
        "benchmarks/", "docs/")


def named_paths(text):
    """Backticked words that are repository paths (start with a top-level folder), placeholders as globs."""
    out = set()
    for token in re.findall(r"`([^`\s]+)`", text):
        for part in token.split("+"):
            if part.startswith(_TOP) and not part.startswith(GENERATED):
                out.add(part)
    return sorted(out)


def _as_glob(path):
    path = path.rstrip("/")
    path = path.replace("labN", "lab*").replace("NN", "[0-9][0-9]")
    return re.sub(r"<[^>]+>", "*", path)


def test_the_page_names_paths():
    assert len(named_paths(DOC.read_text(encoding="utf-8"))) > 30


def test_every_path_named_exists():
    missing = [p for p in named_paths(DOC.read_text(encoding="utf-8")) if not any(KIT_ROOT.glob(_as_glob(p)))]
    assert not missing, f"docs/architecture.md names paths that do not exist: {missing}"


def test_every_kit_module_is_on_the_page():
    """A new top-level module or package of the kit gets a line on the page."""
    text = DOC.read_text(encoding="utf-8")
    missing = []
    for package in ("course", "autograder", "coursekit"):
        for path in sorted((KIT_ROOT / package).iterdir()):
            if path.name.startswith(("_", ".")) or path.name in ("__pycache__",):
                continue
            if path.suffix == ".py" or (path.is_dir() and (path / "__init__.py").exists()):
                rel = f"{package}/{path.name}" + ("/" if path.is_dir() else "")
                if rel not in text:
                    missing.append(rel)
    assert not missing, f"docs/architecture.md does not mention {missing}"


def test_the_models_row_lists_exactly_the_model_modules():
    row = next(line for line in DOC.read_text(encoding="utf-8").splitlines() if line.startswith("| `course/models/`"))
    named = set(re.findall(r"`(\w+)\.py`", row))
    present = {p.stem for p in (KIT_ROOT / "course" / "models").glob("*.py") if not p.name.startswith("_")}
    assert named == present, f"named but missing: {named - present}; present but not named: {present - named}"
