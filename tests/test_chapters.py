"""Every chapter notebook executes top to bottom, headless, without an error output, and draws."""
import pytest

from course.site import CACHE_DIR, chapter_paths, execute_notebook

CHAPTERS = chapter_paths()


@pytest.mark.parametrize("path", CHAPTERS, ids=[p.stem for p in CHAPTERS])
def test_chapter_executes(path, monkeypatch):
    monkeypatch.setenv("COURSE_FAST", "1")  # chapters may shorten long sweeps under test
    # A clean run is kept in the build cache under the fingerprint of the chapter, the kit's sources, the lock
    # and COURSE_FAST: the demo's site build and this test execute each chapter once between them (a fresh
    # clone, as CI runs, starts with an empty cache; a failing run is never cached).
    nb = execute_notebook(path, timeout=180, cache_dir=CACHE_DIR)
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.output_type == "error"]
    assert not errors, f"{path.name}: {errors[0]['ename']}: {errors[0]['evalue']}"
    figures = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
               if o.output_type in ("display_data", "execute_result") and "image/png" in o.get("data", {})]
    assert figures, f"{path.name} drew no figure"
