"""Every chapter's exercises come with a worked answer that JupyterLab shows collapsed (issue 16 item 14).

The format (``docs/site.md``): an exercise is a markdown cell tagged ``exercise``; its answer is the cells right
after it tagged ``worked-answer``, collapsed (``jupyter.source_hidden``), with at least one code cell that shows a
result. The rule holds for every chapter but the appendix, so a new chapter is held to it without editing a list.
"""
import json
import re

import nbformat
import pytest

from course.site import chapter_paths, chapter_title

PATHS = [p for p in chapter_paths() if not chapter_title(nbformat.read(p, as_version=4)).startswith("Appendix")]


def _cells(path):
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def _tags(cell):
    return cell.get("metadata", {}).get("tags", [])


def _source(cell):
    return "".join(cell["source"])


def _answers_after(cells, i):
    answers = []
    for c in cells[i + 1:]:
        if "worked-answer" not in _tags(c):
            break
        answers.append(c)
    return answers


def test_the_rule_covers_every_numbered_chapter():
    assert len(PATHS) == len(chapter_paths()) - 1, "exactly one appendix (the errata) is exempt"


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_every_exercise_has_a_collapsed_computed_answer(path):
    cells = _cells(path)
    exercises = [i for i, c in enumerate(cells) if "exercise" in _tags(c)]
    assert exercises, f"{path.name}: no cell tagged 'exercise'"
    for i in exercises:
        assert cells[i]["cell_type"] == "markdown", f"{path.name}: exercise cell {i} is not markdown"
        answers = _answers_after(cells, i)
        assert answers, f"{path.name}: exercise in cell {i} has no worked answer after it"
        assert all(c.get("metadata", {}).get("jupyter", {}).get("source_hidden") for c in answers), \
            f"{path.name}: the worked answer of cell {i} is not collapsed"
        computing = [c for c in answers if c["cell_type"] == "code"]
        assert computing, f"{path.name}: the worked answer of cell {i} computes nothing"
        assert any(word in _source(c) for c in computing for word in ("print(", "plt.", "display(")), \
            f"{path.name}: the worked answer of cell {i} shows no result"


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_exercise_lists_are_split(path):
    """An exercise section holds one exercise per cell: no untagged cell keeps a numbered list after the heading."""
    in_exercises = False
    for i, c in enumerate(_cells(path)):
        src = _source(c)
        if c["cell_type"] == "markdown" and re.search(r"^## Exercises", src, re.MULTILINE):
            in_exercises = True
            src = src.split("## Exercises", 1)[1]
        if in_exercises and c["cell_type"] == "markdown" and not ({"exercise", "worked-answer"} & set(_tags(c))):
            assert not re.search(r"^\d+\. ", src, re.MULTILINE), \
                f"{path.name}: cell {i} still lists numbered exercises in one cell"


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_exercises_are_numbered_in_order(path):
    numbers = [int(m.group(1)) for c in _cells(path) if "exercise" in _tags(c)
               for m in [re.match(r"\*\*Exercise (\d+)\.", _source(c))] if m]
    assert numbers == list(range(1, len(numbers) + 1)), f"{path.name}: exercises numbered {numbers}"
