"""``collision-lessons verify`` on the pipeline's own preview renders of every real lesson.

Lives here to reuse the session's ``rendered_repo`` (every lesson rendered once at preview by
``collision-lessons render``); the checker itself is tested in ``tests/verify``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pipeline_helpers import run_cli

pytestmark = pytest.mark.render


def test_every_preview_render_shows_what_the_physics_says(rendered_repo: Path) -> None:
    figures = rendered_repo / "verify-preview.json"
    outcome = run_cli(rendered_repo, "verify", "--quality", "preview", "--json", str(figures))
    print(outcome.out)
    assert outcome.code == 0, outcome.out + outcome.err
    results = json.loads(figures.read_text())
    lessons = json.loads((rendered_repo / "media" / "manifest.json").read_text())["lessons"]
    assert sorted(r["lesson"] for r in results) == sorted(lessons)
    for r in results:
        assert r["ok"], r["failures"]
        bounds, positions = r["bounds"], r["positions"]
        assert (r["width"], r["height"]) == (854, 480)
        assert positions["n_seen"] > 0 and positions["n_missing"] == 0
        assert positions["max_px"] <= bounds["position_px"]
        timed = [c for c in r["collisions"] if c["frame_seen"] is not None]
        assert timed, f"{r['lesson']}: no collision timed"
        assert all(abs(c["gap_px"]) <= bounds["contact_px"] for c in timed)
        assert r["physics"]["max_dx_m"] <= 1e-9
    bounce = next(r for r in results if r["lesson"] == "rebound-height-derivation")
    read = [a for a in bounce["apexes"] if a["diff_px"] is not None]
    assert [a["n"] for a in read][:5] == [0, 1, 2, 3, 4]
    # The stacked balls: in each column both contacts of the landing (the floor, then the two
    # balls, at one instant) are timed from the video, in their own frame.
    stack = next(r for r in results if r["lesson"] == "ball-stack-drop")
    landings = [c for c in stack["collisions"] if c["event"] in (0, 1)]
    assert len(landings) == 4 and all(c["timed"] and c["right_frame"] for c in landings)
    # The energy-transfer plot's dot is tracked in every frame it is shown and counted by the
    # checker with the balls above it.
    transfer = next(r for r in results if r["lesson"] == "energy-transfer")
    track = json.loads((rendered_repo / "media" / "lessons" / "energy-transfer" / "preview"
                        / "energy-transfer.track.json").read_text())
    assert track["plots"]["fraction"]["function"] == "energy_transfer_fraction"
    dots = sum(len(f["markers"]) for f in track["frames"])
    bodies = sum(len(s["bodies"]) for f in track["frames"] for s in f["shown"])
    assert dots > 100 and transfer["positions"]["n_tracked"] == dots + bodies
