"""Pieces of the render benchmark: the project copy, the encode-only bound, the stage probe."""

from __future__ import annotations

from pathlib import Path

import pytest

from benchmarks.encode_bound import conversion_cost, encode_only
from benchmarks.render_runs import ROOT, ProjectCopy


def test_the_encode_only_bound_writes_the_requested_frames(tmp_path: Path) -> None:
    import av

    got = encode_only(64, 48, 15, 12)
    assert got["frames"] == 12 and got["bytes"] > 0 and got["seconds"] > 0
    cost = conversion_cost(64, 48, frames=3)
    assert cost["wrap_per_frame"] > 0 and cost["convert_per_frame"] > 0
    assert av.codec.Codec("libx264", "w").name == "libx264"


def test_the_project_copy_leaves_the_real_tree_alone(tmp_path: Path) -> None:
    copy = ProjectCopy(tmp_path)
    assert (copy.root / "scenes" / "lessons.toml").is_file()
    assert not (copy.root / ".git").exists() and not (copy.root / "media").exists()
    original = (ROOT / "collision_core" / "bounce.py").read_text()
    assert copy.edit("collision_core/bounce.py", "import", "import")
    assert not copy.edit("collision_core/bounce.py", "no such text anywhere", "x")
    assert (ROOT / "collision_core" / "bounce.py").read_text() == original
    listed = copy.cli("list", "--quality", "preview")
    assert listed.ok, listed.tail()
    assert "lessons at preview" in listed.stdout


@pytest.mark.render
def test_the_probe_times_every_stage_of_a_preview_render(tmp_path: Path) -> None:
    copy = ProjectCopy(tmp_path)
    result, run = copy.probe("heavy-on-light-twice-u", "preview", "--preset", "ultrafast")
    assert result is not None, run.tail()
    stages = result["stages"]
    for stage in ("imports: manim", "rasterisation: cairo", "encoding: x264 (encoder thread)",
                  "concatenation", "animations and updaters (per frame)"):
        assert stages[stage] > 0, stage
    assert result["frames"] > 100 and result["bytes"] > 0
    # Stills encoded once, as the pipeline renders: fewer pictures than frames.
    assert 0 < result["encoded_frames"] < result["frames"]
    assert result["mobjects_drawn_per_frame"] > 0


def test_the_narration_benchmark_times_synthesis_against_the_speech_it_makes() -> None:
    from benchmarks.narration_bench import SAMPLE_SENTENCES, synthesis_rtf

    got = synthesis_rtf(SAMPLE_SENTENCES[:1])
    assert got["sentences"] == 1 and got["speech_seconds"] > 1.0
    assert got["rtf"] == got["synthesis_seconds"] / got["speech_seconds"] > 0
    assert got["load_seconds"] > 0


def test_the_narration_breakdown_shows_each_lessons_parts_from_the_manifests() -> None:
    from benchmarks.narration_bench import _breakdown
    from benchmarks.report import fmt_time

    parts = {"synthesis": 6.5, "sound": 1.2}
    runs = {"silent": {"duration": 60.0, "render_seconds": 20.0, "seconds": {}},
            "narrated, empty speech cache": {"duration": 74.0, "render_seconds": 40.0,
                                             "seconds": parts},
            "narrated, speech cached": {"duration": 74.0, "render_seconds": 31.0,
                                        "seconds": {**parts, "synthesis": 0.0}}}
    table = _breakdown("preview", {"a": runs, "partial": {"silent": runs["silent"]}})
    assert len(table.rows) == 1 and table.rows[0][0] == "a"
    assert table.rows[0] == ["a", f"{fmt_time(60.0)} / {fmt_time(74.0)}", fmt_time(20.0),
                             fmt_time(40.0), fmt_time(6.5), fmt_time(1.2),
                             fmt_time(31.0)]
