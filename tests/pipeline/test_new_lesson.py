"""A new lesson is one scene file, one table in lessons.toml and one oracle: nothing else.

In a copy of the rendered repository, a new module subclasses an existing scene, a new table
names it (placed after the lesson whose idea it uses) and a new oracle says what it must
show. Then, with no other edit, the suite's tests of the lessons (the lessons file, every
number and formula each lesson shows, its frame track) pass there, the new lesson among them;
the real command lists it, renders it (and only it), verifies its video against the physics
and puts it on the page. Deleting the table again deletes its outputs.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from pipeline_helpers import REPO, copy_rendered, copy_tree, run_cli

pytestmark = pytest.mark.render
#: Each test is a unit of its own (tests/xdist_groups.py): the first needs no shared render.
ONE_UNIT_PER_TEST = True

SCENE_FILE = '''"""A heavier ball on a light one: the heavy-on-light lesson as a scene of its own.
"""

from __future__ import annotations

from scenes.heavy_on_light_twice_u import HeavyOnLightTwiceU

__all__ = ["HeavierOnLight"]


class HeavierOnLight(HeavyOnLightTwiceU):
    """The same drawing; its own name, so a lessons table can choose it."""
'''
TABLE = '''
[lessons.heavier-on-light]
scene = "HeavierOnLight"
title = "A much heavier ball on a light one"
description = "The heavy-on-light lesson with a ball two hundred times heavier."
section = "9"
teaches = ["a much heavier ball"]
uses = ["elastic velocities", "heavy on light"]

[lessons.heavier-on-light.params]
m1 = 20.0
m2 = 0.1
u1 = 1.5

'''
ORACLE = '''"""What the heavier-on-light lesson shows: what the heavy-on-light lesson shows."""

from oracles.heavy_on_light_twice_u import BAD, CHANGED, expected

__all__ = ["BAD", "CHANGED", "DEFAULTS", "expected"]

DEFAULTS = {"heavier-on-light": {"m1": 20.0, "m2": 0.1, "u1": 1.5}}
'''
NEW = "heavier-on-light"
#: The table goes where the order of ideas puts it: after the heavy-on-light lesson, whose idea
#: it uses, before the next lesson's table (and the comment above that table).
AFTER = "# Section 10, the last example"


def add_lesson(root: Path) -> None:
    (root / "scenes" / "heavier_on_light.py").write_text(SCENE_FILE, encoding="utf-8")
    lessons = root / "scenes" / "lessons.toml"
    text = lessons.read_text(encoding="utf-8")
    assert AFTER in text
    lessons.write_text(text.replace(AFTER, TABLE.lstrip() + AFTER, 1), encoding="utf-8")
    (root / "tests" / "scenes" / "oracles" / "heavier_on_light.py").write_text(
        ORACLE, encoding="utf-8")


#: The suite's tests of the lessons that need no render of every lesson: run in the copy.
LESSON_TESTS = ("tests/scenes/test_lessons_file.py", "tests/scenes/test_scene_shown_numbers.py",
                "tests/scenes/test_scene_track.py")


def test_a_scene_file_a_table_and_an_oracle_make_a_lesson_the_suites_lesson_tests_pass_on(
    tmp_path: Path
) -> None:
    root = copy_tree(REPO, tmp_path / "repo")
    add_lesson(root)
    # Every test of those files that concerns one lesson, run for the new one, and every test
    # of them that concerns all lessons (the lessons file, the order, the oracles' defaults).
    collected = subprocess.run(
        [sys.executable, "-m", "pytest", "-n", "0", "-p", "no:cacheprovider", "-q",
         "--collect-only", *LESSON_TESTS], cwd=root, capture_output=True, text=True,
        check=False, timeout=600)
    assert collected.returncode == 0, collected.stdout + collected.stderr
    ids = [line for line in collected.stdout.splitlines() if "::" in line]
    chosen = [i for i in ids if "[" not in i or NEW in i or "HeavierOnLight" in i]
    assert any(NEW in i for i in chosen), "no test of the suite ran for the new lesson"
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-n", "0", "-p", "no:cacheprovider", "-q", *chosen],
        cwd=root, capture_output=True, text=True, check=False, timeout=900)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
    assert f"{len(chosen)} passed" in done.stdout


def test_a_scene_file_a_table_and_an_oracle_make_a_lesson_that_renders_and_verifies(
    rendered_repo: Path, tmp_path: Path
) -> None:
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    add_lesson(root)

    listed = run_cli(root, "list", "--quality", "preview")
    assert listed.code == 0, listed.out + listed.err
    assert "1 to render: 1 new;" in listed.out
    assert re.search(rf"^{NEW} +HeavierOnLight +\[to render: new\]$", listed.out, re.M)

    rendered = run_cli(root, "render", "--quality", "preview")
    assert rendered.code == 0, rendered.out + rendered.err
    assert "rendered 1," in rendered.out

    checked = run_cli(root, "verify", NEW, "--quality", "preview")
    assert checked.code == 0, checked.out + checked.err
    assert f"{NEW} (preview" in checked.out and "PASS" in checked.out

    manifest = json.loads((root / "media" / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["lessons"][NEW]["preview"]["scene"] == "HeavierOnLight"
    assert manifest["lessons"][NEW]["preview"]["parameters"] == {"m1": 20.0, "m2": 0.1, "u1": 1.5}
    assert "A much heavier ball on a light one" in (root / "media" / "index.html").read_text(
        encoding="utf-8")

    # The table gone, the next render deletes the lesson's outputs and says so.
    lessons = root / "scenes" / "lessons.toml"
    lessons.write_text(lessons.read_text(encoding="utf-8").replace(TABLE.lstrip(), ""),
                       encoding="utf-8")
    listed = run_cli(root, "list", "--quality", "preview")
    assert re.search(rf"^{NEW} +\[not in lessons.toml", listed.out, re.M)
    again = run_cli(root, "render", "--quality", "preview")
    assert again.code == 0, again.out + again.err
    assert f"removed {NEW}: it is no longer in lessons.toml" in again.out
    assert not (root / "media" / "lessons" / NEW).exists()
    manifest = json.loads((root / "media" / "manifest.json").read_text(encoding="utf-8"))
    assert NEW not in manifest["lessons"]
