"""The manifest is always whole: old or new, never half-written."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from collision_lessons.pipeline import manifest as manifest_module
from collision_lessons.pipeline.manifest import empty_manifest, read_manifest, write_json_atomic


def test_a_written_manifest_reads_back_the_same(tmp_path: Path) -> None:
    data = empty_manifest()
    data["lessons"]["a"] = {"preview": {"title": "Ünïcode − minus"}}
    write_json_atomic(tmp_path / "manifest.json", data)
    assert read_manifest(tmp_path / "manifest.json") == (data, None)
    assert stat.S_IMODE((tmp_path / "manifest.json").stat().st_mode) == 0o644


def test_a_write_that_fails_leaves_the_old_manifest_and_no_temporary_file(
        tmp_path: Path) -> None:
    path = tmp_path / "manifest.json"
    write_json_atomic(path, empty_manifest())
    before = path.read_bytes()
    with pytest.raises(TypeError):
        write_json_atomic(path, {"schema": 1, "lessons": {"a": object()}})
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["manifest.json"]


def test_a_crash_before_the_rename_leaves_the_old_manifest(tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch
                                                           ) -> None:
    path = tmp_path / "manifest.json"
    write_json_atomic(path, empty_manifest())
    before = path.read_bytes()

    def crash(src: str, dst: str) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(manifest_module.os, "replace", crash)
    with pytest.raises(KeyboardInterrupt):
        write_json_atomic(path, {**empty_manifest(), "lessons": {"new": {}}})
    monkeypatch.setattr(manifest_module.os, "replace", os.replace)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["manifest.json"]


def test_a_missing_manifest_is_empty(tmp_path: Path) -> None:
    assert read_manifest(tmp_path / "manifest.json") == (empty_manifest(), None)


def test_an_unreadable_manifest_is_reported_and_everything_renders(tmp_path: Path) -> None:
    path = tmp_path / "manifest.json"
    path.write_text("{not json", encoding="utf-8")
    data, warning = read_manifest(path)
    assert data == empty_manifest()
    assert warning is not None and "not valid JSON" in warning
    path.write_text(json.dumps({"schema": 99}), encoding="utf-8")
    assert "schema" in (read_manifest(path)[1] or "")
