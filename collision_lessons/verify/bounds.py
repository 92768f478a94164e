"""The bounds a render must meet (``Bounds.for_height``).

At 1080p: every counted frame shows each body within ``1.5 px`` of the track; every collision
shown at its own frame; the gap or overlap at contact at most ``1 px``; apex heights within
``1 px``. Pixel bounds scale with the frame height (``bound * height / 1080``), so at preview
quality (854 x 480) they are 0.67 px, 0.44 px and 0.44 px: the same bound in scene units. The
track must equal the core to ``1e-9 m`` at every quality. At most ``MAX_COVERED_FRACTION`` of the
body-frames may be covered by an overlay (skipped, counted); a body the track says is shown but
that cannot be found fails.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "APEX_PX_1080",
    "CONTACT_PX_1080",
    "MAX_COVERED_FRACTION",
    "POSITION_PX_1080",
    "POSITION_TOL_M",
    "REFERENCE_HEIGHT",
    "Bounds",
]

REFERENCE_HEIGHT = 1080
POSITION_PX_1080 = 1.5
CONTACT_PX_1080 = 1.0
APEX_PX_1080 = 1.0
MAX_COVERED_FRACTION = 0.25
#: The track's positions must equal the core's trajectory to this, in metres.
POSITION_TOL_M = 1e-9


@dataclass(frozen=True)
class Bounds:
    position_px: float
    contact_px: float
    apex_px: float
    physics_m: float = POSITION_TOL_M
    max_covered_fraction: float = MAX_COVERED_FRACTION

    @classmethod
    def for_height(cls, height: int) -> Bounds:
        if height <= 0:
            raise ValueError(f"height must be > 0 px, got {height!r}")
        s = height / REFERENCE_HEIGHT
        return cls(POSITION_PX_1080 * s, CONTACT_PX_1080 * s, APEX_PX_1080 * s)
