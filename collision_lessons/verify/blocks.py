"""Find each block (a body drawn as a flat-coloured, axis-aligned rectangle) in a video frame.

The same idea as the discs of :mod:`collision_lessons.verify.detect`, for a rectangle: the
largest blob of the block's colour, its centroid refined at full resolution, is a starting
point; then each of its four faces is located on ``N_LINES`` lines across it, spread over the
middle ``SPAN`` of the face, from the coverage
``alpha = (P - X) . (C - X) / |C - X|^2`` of the sampled colour ``P`` (inside colour ``C``,
outside colour ``X``: background, a ball touching the block, the track; bilinear samples
``STEP_PX`` apart) across the face: where ``alpha`` rises from 0 to 1 the face lies at the inner
end of the profile less the integral of ``alpha`` over it. For a straight face drawn with
area coverage that is exact whatever the sub-pixel phase (the 1/2 crossing of the discs is off
by up to a tenth of a pixel on a straight edge, which averages out round a circle but not
along a face). A line whose profile holds a third colour (farther than ``FACE_MIX_TOLERANCE``
from the segment between ``C`` and ``X``: a label over the face) or too little contrast is masked. A
face with too few clean lines is replaced by the opposite face less the block's expected
half-size along that axis; so is a face the caller says not to measure (``BlockSpec.skip``): the
face a block stands on against the floor, whose drawn line mixes into the block's edge (the
floor's grey reads as 60 % of the block's orange, which would pull the face by a fraction of a
pixel). Each face is the median of its lines, after dropping lines more than
``OUTLIER_PX`` from that median; the centre is the midpoint of opposite faces. With fewer than
``MIN_LINE_FRACTION`` of the lines of a face unmasked the block is **covered** in that frame
(skipped and counted, as a ball is); no pixel of its colour: **missing**.

The block's ``radius`` in the :class:`~collision_lessons.verify.detect.Sighting` is its
half-size along its line of motion (the width for a block moving along x), which is what the
contact checks need.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from collision_lessons.verify.detect import (
    COLOUR_TOLERANCE,
    MIN_BLOB_FRACTION,
    MIN_CONTRAST,
    Sighting,
    _colour_mask,
    _find_blob,
    sample_rgb,
)

__all__ = ["FACE_MIX_TOLERANCE", "MIN_LINE_FRACTION", "N_LINES", "BlockSpec", "detect_blocks"]

#: A profile sample farther than this from the segment inside-outside colour is a third colour.
#: Wider than the discs' (detect.MIX_TOLERANCE, 80): across a straight horizontal face of the
#: ball orange on the background, H.264's 4:2:0 chroma puts samples up to 86 off the segment
#: (measured on the landing lesson at 480p); a white label is farther than 150.
FACE_MIX_TOLERANCE = 110.0

#: Lines across each face, spread over its middle ``SPAN``.
N_LINES = 15
SPAN = 0.7
MIN_LINE_FRACTION = 0.5
OUTLIER_PX = 0.75
STEP_PX = 0.25
#: How far beyond the expected face, and inside it, each line is sampled (pixels).
SEARCH_OUT_PX = 6.0
SEARCH_IN_PX = 6.0
#: How far outside the first sample of the block's colour the outside colour is read, and how
#: far inside it the inside colour (the profile spans both), pixels.
OUTSIDE_PX = 3.0
INSIDE_PX = 2.5


@dataclass(frozen=True)
class BlockSpec:
    """A block to look for: name, colour, expected half-width and half-height in pixels (they
    size the search; the faces come from the pixels) and whether it moves along x."""

    name: str
    colour: tuple[int, int, int]
    half_width_px: float
    half_height_px: float
    along_x: bool = True
    #: The outward normal (pixels, y down) of a face not to measure, or None.
    skip: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if len(self.colour) != 3 or not all(0 <= c <= 255 for c in self.colour):
            raise ValueError(f"colour of {self.name!r} must be 3 values in 0..255, "
                             f"got {self.colour!r}")
        for name in ("half_width_px", "half_height_px"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 2.0):
                raise ValueError(f"{name} of {self.name!r} must be >= 2 px, got {value!r}; a "
                                 "smaller block cannot be measured")


def _face(img: np.ndarray, colour: np.ndarray, centre: tuple[float, float],
          normal: tuple[float, float], half_along: float, half_across: float
          ) -> tuple[float | None, float]:
    """Distance from ``centre`` to the face on the ``normal`` side (pixels), the median over
    the unmasked lines, and the fraction of lines that gave a face (None if too few)."""
    nx, ny = normal
    tx, ty = -ny, nx
    offsets = np.linspace(-SPAN, SPAN, N_LINES) * half_across
    s = np.arange(half_along + SEARCH_OUT_PX, max(half_along - SEARCH_IN_PX - INSIDE_PX, 0.0),
                  -STEP_PX)
    xs = centre[0] + nx * s[None, :] + tx * offsets[:, None]
    ys = centre[1] + ny * s[None, :] + ty * offsets[:, None]
    prof = sample_rgb(img, xs, ys)  # (lines, samples), outside first
    inside = np.sum((prof - colour) ** 2, axis=2) < COLOUR_TOLERANCE**2
    n_out, n_in = round(OUTSIDE_PX / STEP_PX), round(INSIDE_PX / STEP_PX)
    found = []
    for k in range(N_LINES):
        first = np.nonzero(inside[k])[0]
        if len(first) == 0 or first[0] < n_out or first[0] + n_in >= len(s):
            continue
        i = int(first[0])
        seg = prof[k, i - n_out: i + n_in + 1]
        outer, inner = seg[0], seg[-1]
        d = inner - outer
        dd = float(d @ d)
        if dd < MIN_CONTRAST**2 or np.sum((inner - colour) ** 2) >= COLOUR_TOLERANCE**2:
            continue
        alpha = (seg - outer) @ d / dd
        perp = seg - outer - alpha[:, None] * d
        if np.max(np.sum(perp**2, axis=1)) > FACE_MIX_TOLERANCE**2:
            continue  # a third colour across the face: something covers it here
        alpha = np.clip(alpha, 0.0, 1.0)
        area = float(np.sum((alpha[1:] + alpha[:-1]) / 2) * STEP_PX)
        found.append(float(s[i + n_in]) + area)
    if len(found) < MIN_LINE_FRACTION * N_LINES:
        return None, len(found) / N_LINES
    values = np.array(found)
    median = float(np.median(values))
    kept = values[np.abs(values - median) <= OUTLIER_PX]
    return float(np.mean(kept)), len(kept) / N_LINES


def _axis_centre(c: float, plus: float | None, minus: float | None, half: float
                 ) -> tuple[float | None, float]:
    """The centre along one axis and the half-size, from the faces on its two sides
    (distances from ``c``): their midpoint if both are found; if one is not (it touches the
    floor or a body it mixes with), the other face less the expected half-size."""
    if plus is not None and minus is not None:
        return c + (plus - minus) / 2, (plus + minus) / 2
    if plus is not None:
        return c + plus - half, half
    if minus is not None:
        return c - minus + half, half
    return None, half


def _refine_start(img: np.ndarray, colour: np.ndarray, cx: float, cy: float, spec: BlockSpec
                  ) -> tuple[float, float]:
    """The centroid, at full resolution, of the block's colour in a window round the coarse
    blob's: that one samples every quarter of the block's smaller half-size, so a large block
    (84 px half-size at 1080p) can be off by more than the faces' search window."""
    h, w = img.shape[:2]
    margin = max(spec.half_width_px, spec.half_height_px) / 2 + SEARCH_OUT_PX
    x0, x1 = max(0, int(cx - spec.half_width_px - margin)), \
        min(w, math.ceil(cx + spec.half_width_px + margin))
    y0, y1 = max(0, int(cy - spec.half_height_px - margin)), \
        min(h, math.ceil(cy + spec.half_height_px + margin))
    rows, cols = np.nonzero(_colour_mask(img[y0:y1, x0:x1], colour, COLOUR_TOLERANCE))
    if len(rows) == 0:
        return cx, cy
    return x0 + float(cols.mean()) + 0.5, y0 + float(rows.mean()) + 0.5


def detect_blocks(img: np.ndarray, specs: Sequence[BlockSpec]) -> list[Sighting]:
    """Measure every block of ``specs`` in the RGB frame ``img`` (see the module docstring)."""
    colours = [s.colour for s in specs]
    if len(set(colours)) != len(colours):
        raise ValueError(f"every block needs its own colour to be found by colour, got {colours}")
    out = []
    for spec in specs:
        colour = np.asarray(spec.colour, dtype=np.float64)
        size = min(spec.half_width_px, spec.half_height_px)
        start = _find_blob(img, colour, size, COLOUR_TOLERANCE)
        if start is None:
            out.append(Sighting(spec.name, "missing"))
            continue
        cx, cy, area = start
        if area < MIN_BLOB_FRACTION * 4 * spec.half_width_px * spec.half_height_px:
            out.append(Sighting(spec.name, "covered"))
            continue
        cx, cy = _refine_start(img, colour, cx, cy, spec)
        faces: dict[tuple[float, float], float | None] = {}
        fractions: list[float] = []
        half_w = half_h = math.nan
        centre_x: float | None = None
        centre_y: float | None = None
        for _ in range(2):  # measure from the blob's centroid, then from the measured centre
            faces, fractions = {}, []
            for normal in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)):
                horizontal = normal[1] == 0.0
                half_along = spec.half_width_px if horizontal else spec.half_height_px
                half_across = spec.half_height_px if horizontal else spec.half_width_px
                if normal == spec.skip:
                    faces[normal] = None
                    continue
                faces[normal], fraction = _face(img, colour, (cx, cy), normal, half_along,
                                                half_across)
                fractions.append(fraction)
            centre_x, half_w = _axis_centre(cx, faces[(1.0, 0.0)], faces[(-1.0, 0.0)],
                                            spec.half_width_px)
            centre_y, half_h = _axis_centre(cy, faces[(0.0, 1.0)], faces[(0.0, -1.0)],
                                            spec.half_height_px)
            if centre_x is None or centre_y is None:
                break
            cx, cy = centre_x, centre_y
        if centre_x is None or centre_y is None:
            out.append(Sighting(spec.name, "covered", edge_fraction=min(fractions)))
            continue
        radius = half_w if spec.along_x else half_h
        out.append(Sighting(spec.name, "seen", cx, cy, radius, min(fractions), 0.0))
    return out
