"""A new lesson is one scene file and one table in lessons.toml: nothing else is registered.

In a copy of the rendered repository, a new module subclasses an existing scene and a new table
names it; the real command then lists it, renders it (and only it), verifies its video against
the physics and puts it on the page. Deleting the table again deletes its outputs.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from pipeline_helpers import copy_rendered, run_cli

pytestmark = pytest.mark.render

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

[lessons.heavier-on-light.params]
m1 = 20.0
m2 = 0.1
u1 = 1.5
'''
NEW = "heavier-on-light"


def add_lesson(root: Path) -> None:
    (root / "scenes" / "heavier_on_light.py").write_text(SCENE_FILE, encoding="utf-8")
    lessons = root / "scenes" / "lessons.toml"
    lessons.write_text(lessons.read_text(encoding="utf-8") + TABLE, encoding="utf-8")


def test_a_scene_file_and_a_table_make_a_lesson_that_renders_and_verifies(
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
    lessons.write_text(lessons.read_text(encoding="utf-8").replace(TABLE, ""), encoding="utf-8")
    listed = run_cli(root, "list", "--quality", "preview")
    assert re.search(rf"^{NEW} +\[not in lessons.toml", listed.out, re.M)
    again = run_cli(root, "render", "--quality", "preview")
    assert again.code == 0, again.out + again.err
    assert f"removed {NEW}: it is no longer in lessons.toml" in again.out
    assert not (root / "media" / "lessons" / NEW).exists()
    manifest = json.loads((root / "media" / "manifest.json").read_text(encoding="utf-8"))
    assert NEW not in manifest["lessons"]
