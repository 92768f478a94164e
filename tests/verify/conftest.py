"""Synthetic lessons for testing the checker: real core runs drawn frame by frame with numpy."""

from __future__ import annotations

import pytest
from verify_synth import (
    FAITHFUL,
    Breakage,
    bounce_lesson,
    render_synthetic,
    two_ball_lesson,
    wall_lesson,
)


@pytest.fixture(scope="session")
def synthetic(tmp_path_factory):
    """``make(kind, breakage=Breakage())`` -> (video, track file, params); cached per case."""
    folder = tmp_path_factory.mktemp("synthetic")
    cache: dict = {}

    def make(kind: str, breakage: Breakage = FAITHFUL):
        key = (kind, breakage)
        if key not in cache:
            name = f"{kind}-{len(cache)}"
            if kind == "two-ball":
                run, tracked, params = two_ball_lesson()
                video, track, _ = render_synthetic(folder, name, run, tracked,
                                                   breakage=breakage)
            elif kind == "wall":
                run, tracked, face = wall_lesson()
                params = None
                video, track, _ = render_synthetic(folder, name, run, tracked, face=face,
                                                   breakage=breakage)
            elif kind == "bounce":
                run, tracked, face, params = bounce_lesson()
                video, track, _ = render_synthetic(folder, name, run, tracked, face=face,
                                                   breakage=breakage)
            else:
                raise ValueError(kind)
            cache[key] = (video, track, params)
        return cache[key]

    return make
