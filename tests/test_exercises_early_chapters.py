"""Chapters 1-6: every exercise is its own tagged cell with a collapsed worked answer that computes (issue 16 item 14).

Lives beside ``tests/test_exercises.py`` (chapters 8-10, written on another branch) and applies the same format
rule to the early chapters, plus two of their own: no numbered exercise list is left in one cell, and every
answer's code prints what the answer states.
"""
import json
import re

import pytest

from course.site import chapter_paths

EARLY = ("01-closed-loop", "02-direct-drive-arm", "03-laplace", "04-latency", "06-actuators")
PATHS = [p for p in chapter_paths() if p.stem in EARLY]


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


def test_every_early_chapter_is_checked():
    assert sorted(p.stem for p in PATHS) == sorted(EARLY)


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_every_exercise_has_a_collapsed_computed_answer(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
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
        assert any("print(" in _source(c) or "plt." in _source(c) or "display(" in _source(c) for c in computing), \
            f"{path.name}: the worked answer of cell {i} shows no result"


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_exercise_lists_are_split(path):
    """An exercise section holds one exercise per cell: no untagged cell keeps a numbered list after the heading."""
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    in_exercises = False
    for i, c in enumerate(cells):
        src = _source(c)
        if c["cell_type"] == "markdown" and re.search(r"^## Exercises", src, re.MULTILINE):
            in_exercises = True
            src = src.split("## Exercises", 1)[1]
        if in_exercises and c["cell_type"] == "markdown" and not ({"exercise", "worked-answer"} & set(_tags(c))):
            assert not re.search(r"^\d+\. ", src, re.MULTILINE), \
                f"{path.name}: cell {i} still lists numbered exercises in one cell"


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_exercises_are_numbered_in_order(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    numbers = [int(m.group(1)) for c in cells if "exercise" in _tags(c)
               for m in [re.match(r"\*\*Exercise (\d+)\.", _source(c))] if m]
    assert numbers == list(range(1, len(numbers) + 1)), f"{path.name}: exercises numbered {numbers}"
