"""Find each ball in a video frame from the frame's pixels alone, by its drawn colour.

Method
------
The theme reserves one colour per ball (``scenes.kit.theme.BALL_COLOURS``) and draws balls without
an outline, so a ball is a disc of one flat colour. For each ball:

1. **Find the blob.** On a subsampled frame, the pixels within ``colour_tolerance`` (Euclidean
   distance in 8-bit RGB) of the ball's colour are labelled into connected blobs; the largest blob
   is the ball (no pixel of its colour: the ball is **missing**; a blob under
   ``MIN_BLOB_FRACTION`` of the expected disc area: **covered**). Its centroid is only a
   starting point.
2. **Find the edge.** ``n_rays`` rays leave the starting point. Along each ray, walking inward
   from well outside the ball, the first sample of the ball's colour marks the edge region. There
   the colour profile is a mix of the ball's colour ``C`` (inside) and whatever lies outside it
   ``X`` (background, track line, the other ball, an arrow); the coverage
   ``alpha = (P - X) . (C - X) / |C - X|^2`` of the sampled colour ``P`` falls from 1 to 0 across
   the edge and the edge is where it crosses 1/2 (linear interpolation between samples 1/4 px
   apart, bilinear interpolation between pixels). This is the anti-aliased edge of the disc to a
   small fraction of a pixel, whatever the neighbour colour is.
3. **Fit the circle.** RANSAC over triples of edge points picks the circle most points agree with
   (within ``OUTLIER_PX``), then an algebraic (Kasa) least-squares fit through those points; the
   rays are cast again from the new centre (``REFINE_PASSES`` times).

The overlay rule (documented, never silent)
-------------------------------------------
An edge sample is **masked** when the profile across it contains a third colour (a sample farther
than ``mix_tolerance`` from the segment between ``C`` and ``X``), when the outside colour is too
close to the ball's colour to give an edge (``MIN_CONTRAST``), or when it is an outlier of the
fit (a label or arrow covering the ball's edge there). The circle is fitted to the unmasked edge
points. If fewer than ``min_edge_fraction`` of the rays give an unmasked edge point, the ball is
**covered** in that frame: it is skipped, and the report counts it. A ball of whose colour no
pixel is found is **missing** (counted too, and a failure when the track says it is shown).

Pixel coordinates
-----------------
``x`` to the right, ``y`` down, in Cairo's device coordinates: pixel ``(col, row)`` covers
``[col, col + 1] x [row, row + 1]``, so its centre is ``(col + 0.5, row + 0.5)``. Manim's camera
maps a scene point ``(X, Y)`` to ``(pw/2 + (X - cx) pw/fw, ph/2 - (Y - cy) ph/fh)`` in the same
coordinates, which is what the frame track records.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import av
import numpy as np
from scipy import ndimage

__all__ = [
    "COLOUR_TOLERANCE",
    "MIN_EDGE_FRACTION",
    "MIX_TOLERANCE",
    "N_RAYS",
    "DiscSpec",
    "Sighting",
    "detect_discs",
    "hex_to_rgb",
    "iter_frames",
    "sample_rgb",
]

#: A pixel within this RGB distance of a ball's colour belongs to the ball (H.264 at crf 23 moves
#: flat colours by < 15 levels; anti-aliased edge pixels are farther and are handled in step 2).
COLOUR_TOLERANCE = 40.0
#: A profile sample farther than this from the segment inside-outside colour is a third colour
#: (4:2:0 chroma blur puts a clean orange-on-background edge up to ~60 off the segment).
MIX_TOLERANCE = 80.0
#: Below this RGB distance between inside and outside colour there is no edge to measure.
MIN_CONTRAST = 60.0
N_RAYS = 72
#: A ball with fewer unmasked edge rays than this fraction is covered in that frame (skipped).
MIN_EDGE_FRACTION = 0.5
#: Smallest blob, as a fraction of the expected disc area, that can be the ball.
MIN_BLOB_FRACTION = 0.2
#: Edge points farther than this from the fitted circle are outliers (a label's or arrow's outline).
OUTLIER_PX = 0.75
RANSAC_TRIALS = 200
REFINE_PASSES = 1
#: The rays are not cast again once the centre moves less than this between passes.
CONVERGED_PX = 0.01
#: Ray sampling steps (the walk to the edge, the profile across it) and the extent of the
#: profile inside and outside the outermost sample of the ball's colour, in pixels.
COARSE_STEP_PX = 0.5
STEP_PX = 0.25
PROFILE_IN_PX = 1.5
PROFILE_OUT_PX = 3.5


@dataclass(frozen=True)
class DiscSpec:
    """A ball to look for: its name, drawn colour (8-bit sRGB) and expected drawn radius in px.

    The radius only sizes the search (blob size, ray length); the centre and the radius the
    detector reports come from the pixels.
    """

    name: str
    colour: tuple[int, int, int]
    radius_px: float

    def __post_init__(self) -> None:
        if len(self.colour) != 3 or not all(0 <= c <= 255 for c in self.colour):
            raise ValueError(f"colour of {self.name!r} must be 3 values in 0..255, "
                             f"got {self.colour!r}")
        if not (math.isfinite(self.radius_px) and self.radius_px >= 2.0):
            raise ValueError(f"radius_px of {self.name!r} must be >= 2 px, "
                             f"got {self.radius_px!r}; a smaller ball cannot be measured")


@dataclass(frozen=True)
class Sighting:
    """Where a ball was seen in one frame.

    ``status`` is ``"seen"`` (``x``, ``y``, ``radius`` are measured), ``"covered"`` (too few
    unmasked edge rays: skipped and counted) or ``"missing"`` (no blob of its colour).
    """

    name: str
    status: str
    x: float = math.nan
    y: float = math.nan
    radius: float = math.nan
    edge_fraction: float = 0.0
    rms_px: float = math.nan


def hex_to_rgb(colour: str) -> tuple[int, int, int]:
    """``"#E69F00"`` -> ``(230, 159, 0)``."""
    s = colour.strip().lstrip("#")
    if len(s) != 6:
        raise ValueError(f"colour must be '#RRGGBB', got {colour!r}")
    return (int(s[0:2], 16), int(s[2:4], 16), int(s[4:6], 16))


def iter_frames(path: Path | str, wanted: set[int] | None = None, *, fps: float | None = None
                ) -> Iterator[tuple[int, float, np.ndarray]]:
    """Decode ``path`` and yield ``(index, pts_seconds, rgb uint8 HxWx3)`` for every frame.

    ``index`` is the frame of the scene's timeline: with ``fps`` (the nominal rate) each picture
    is yielded for every frame instant ``k / fps`` it is shown at, from its own timestamp to the
    next picture's (a still encoded once, in a variable-frame-rate video, stands for all the
    frames of its hold; a constant-rate video has one picture per frame); without ``fps``,
    pictures are counted in decode order. Only frames in ``wanted`` are yielded and converted
    to RGB (all are decoded, as H.264 needs); ``None`` means every frame.
    """
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        stream.thread_type = "AUTO"
        last = max(wanted) if wanted else None
        end = None
        if fps is not None and stream.duration is not None and stream.time_base:
            end = round(float(stream.duration * stream.time_base) * fps)
        previous: tuple[int, float, Any] | None = None

        def shown(first: int, until: int | None, pts: float, frame: Any
                  ) -> Iterator[tuple[int, float, np.ndarray]]:
            indices = range(first, first + 1 if until is None else max(until, first + 1))
            picked = [k for k in indices if wanted is None or k in wanted]
            if picked:
                image = frame.to_ndarray(format="rgb24")
                for k in picked:
                    yield k, pts + (k - first) / fps if fps else pts, image

        for count, frame in enumerate(container.decode(stream)):
            base = frame.time_base
            pts = float(frame.pts * base) if frame.pts is not None and base else math.nan
            index = round(pts * fps) if fps is not None and math.isfinite(pts) else count
            if previous is not None:
                yield from shown(previous[0], index, previous[1], previous[2])
                if last is not None and index > last:
                    previous = None
                    break
            previous = (index, pts, frame)
        if previous is not None:
            yield from shown(previous[0], end if fps is not None else None, previous[1],
                             previous[2])


def sample_rgb(img: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Bilinear RGB samples at device coordinates (pixel centres at +0.5), edges clamped."""
    h, w = img.shape[:2]
    fx = np.clip(xs - 0.5, 0.0, w - 1.0)
    fy = np.clip(ys - 0.5, 0.0, h - 1.0)
    x0 = np.minimum(fx.astype(np.intp), w - 2)
    y0 = np.minimum(fy.astype(np.intp), h - 2)
    ax = (fx - x0)[..., None]
    ay = (fy - y0)[..., None]
    top = img[y0, x0] * (1 - ax) + img[y0, x0 + 1] * ax
    bottom = img[y0 + 1, x0] * (1 - ax) + img[y0 + 1, x0 + 1] * ax
    out: np.ndarray = top * (1 - ay) + bottom * ay
    return out


def _colour_mask(img: np.ndarray, colour: np.ndarray, tol: float) -> np.ndarray:
    """Where the pixels of ``img`` lie within ``tol`` (RGB distance) of ``colour``."""
    sub = img.astype(np.int32) - colour.astype(np.int32)
    mask: np.ndarray = np.einsum("ijk,ijk->ij", sub, sub) < tol * tol
    return mask


def _find_blob(img: np.ndarray, colour: np.ndarray, radius_px: float,
               tol: float) -> tuple[float, float, float] | None:
    """Centroid (device coords) and area (px) of the largest blob of ``colour``, or None."""
    stride = max(1, int(radius_px // 4))
    mask = _colour_mask(img[::stride, ::stride], colour, tol)
    labels, n = ndimage.label(mask)
    if n == 0:
        return None
    areas = np.bincount(labels.ravel())[1:] * stride * stride
    k = int(np.argmax(areas))
    rows, cols = np.nonzero(labels == k + 1)
    return (float(cols.mean()) * stride + 0.5, float(rows.mean()) * stride + 0.5,
            float(areas[k]))


def _edge_points(img: np.ndarray, colour: np.ndarray, cx: float, cy: float, reach: float,
                 n_rays: int, tol: float, mix_tol: float) -> np.ndarray:
    """One edge point per ray where the edge is clean; NaN rows where it is masked."""
    theta = np.arange(n_rays) * (2 * math.pi / n_rays)
    c, s = np.cos(theta), np.sin(theta)
    h, w = img.shape[:2]
    # Coarse walk (nearest pixel, every COARSE_STEP_PX) from a third of the expected radius
    # outward: the outermost sample of the ball's colour.
    radii = np.arange(reach / 5, reach, COARSE_STEP_PX)
    cols = np.clip((cx + np.outer(c, radii)).astype(np.intp), 0, w - 1)
    rows = np.clip((cy + np.outer(s, radii)).astype(np.intp), 0, h - 1)
    inside = np.sum((img[rows, cols].astype(np.float64) - colour) ** 2, axis=2) < tol * tol
    any_in = inside.any(axis=1)
    j = len(radii) - 1 - np.argmax(inside[:, ::-1], axis=1)
    n_in, n_out = round(PROFILE_IN_PX / STEP_PX), round(PROFILE_OUT_PX / STEP_PX)
    offsets = np.arange(-n_in, n_out + 1)
    edge_ok = (radii[j] - PROFILE_IN_PX >= 0) & (radii[j] + PROFILE_OUT_PX < reach)
    # Fine profile (bilinear) across the edge region of every ray at once.
    r_prof = radii[j, None] + offsets * STEP_PX
    seg = sample_rgb(img, cx + c[:, None] * r_prof, cy + s[:, None] * r_prof)
    inner, outer = seg[:, 0], seg[:, -1]
    d = inner - outer
    dd = np.sum(d * d, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.einsum("kij,kj->ki", seg - outer[:, None], d) / dd[:, None]
    perp = seg - outer[:, None] - alpha[..., None] * d[:, None]
    clean_mix = np.max(np.sum(perp**2, axis=2), axis=1) <= mix_tol**2
    inner_ok = np.sum((inner - colour) ** 2, axis=1) < tol * tol
    below = alpha < 0.5
    i = np.argmax(below, axis=1)
    ok = (any_in & edge_ok & inner_ok
          & (dd >= MIN_CONTRAST**2) & clean_mix & below.any(axis=1) & (i > 0))
    k = np.nonzero(ok)[0]
    a0, a1 = alpha[k, i[k] - 1], alpha[k, i[k]]
    r_edge = r_prof[k, i[k] - 1] + STEP_PX * (a0 - 0.5) / (a0 - a1)
    out = np.full((n_rays, 2), np.nan)
    out[k, 0] = cx + c[k] * r_edge
    out[k, 1] = cy + s[k] * r_edge
    return out


def _kasa(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Algebraic least-squares circle through points (Kasa 1976)."""
    a = np.column_stack([x, y, np.ones_like(x)])
    sol, *_ = np.linalg.lstsq(a, x * x + y * y, rcond=None)
    cx, cy = sol[0] / 2, sol[1] / 2
    return float(cx), float(cy), math.sqrt(max(float(sol[2] + cx * cx + cy * cy), 0.0))


_TRIPLES: dict[int, np.ndarray] = {}


def _triples(n: int) -> np.ndarray:
    """``RANSAC_TRIALS`` distinct index triples in ``range(n)``, the same for every call."""
    if n not in _TRIPLES:
        rng = np.random.default_rng(n)
        _TRIPLES[n] = np.argsort(rng.random((RANSAC_TRIALS, n)), axis=1)[:, :3]
    return _TRIPLES[n]


def _fit_circle(pts: np.ndarray, radius_px: float) -> tuple[float, float, float, np.ndarray]:
    """Robust circle fit: RANSAC on point triples, then least squares on the inliers.

    A label or arrow over the ball gives edge points on its own outline, not on the circle; they
    can be many (a third of the rays), so a plain least-squares fit would be dragged. RANSAC keeps
    the circle that most edge points agree with to ``OUTLIER_PX``, among circles of radius within
    a factor 2 of the expected one. Deterministic: the triples come from a fixed seed.
    Returns (cx, cy, r, mask of points kept); NaNs when fewer than 6 points agree.
    """
    finite = np.all(np.isfinite(pts), axis=1)
    idx = np.nonzero(finite)[0]
    nan_fit = (math.nan, math.nan, math.nan, np.zeros(len(pts), dtype=bool))
    if len(idx) < 6:
        return nan_fit
    tri = idx[_triples(len(idx))]
    p1, p2, p3 = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    # Circumcentre of each triple.
    ax, ay = p1[:, 0], p1[:, 1]
    bx, by = p2[:, 0], p2[:, 1]
    qx, qy = p3[:, 0], p3[:, 1]
    d = 2 * (ax * (by - qy) + bx * (qy - ay) + qx * (ay - by))
    with np.errstate(divide="ignore", invalid="ignore"):
        ux = ((ax**2 + ay**2) * (by - qy) + (bx**2 + by**2) * (qy - ay)
              + (qx**2 + qy**2) * (ay - by)) / d
        uy = ((ax**2 + ay**2) * (qx - bx) + (bx**2 + by**2) * (ax - qx)
              + (qx**2 + qy**2) * (bx - ax)) / d
    rr = np.hypot(ax - ux, ay - uy)
    ok = np.isfinite(rr) & (rr > 0.5 * radius_px) & (rr < 2.0 * radius_px)
    if not ok.any():
        return nan_fit
    pf = pts[idx]
    res = np.abs(np.hypot(pf[None, :, 0] - ux[ok, None], pf[None, :, 1] - uy[ok, None])
                 - rr[ok, None])
    best = int(np.argmax((res <= OUTLIER_PX).sum(axis=1)))
    cx, cy, r = float(ux[ok][best]), float(uy[ok][best]), float(rr[ok][best])
    keep = np.zeros(len(pts), dtype=bool)
    for _ in range(3):  # least squares on the inliers, then re-select the inliers
        new_keep = finite.copy()
        new_keep[finite] = np.abs(np.hypot(pf[:, 0] - cx, pf[:, 1] - cy) - r) <= OUTLIER_PX
        if new_keep.sum() < 6:
            return nan_fit
        if np.array_equal(new_keep, keep):
            break
        keep = new_keep
        cx, cy, r = _kasa(pts[keep, 0], pts[keep, 1])
    return cx, cy, r, keep


def detect_discs(img: np.ndarray, specs: Sequence[DiscSpec], *,
                 colour_tolerance: float = COLOUR_TOLERANCE,
                 mix_tolerance: float = MIX_TOLERANCE,
                 n_rays: int = N_RAYS,
                 min_edge_fraction: float = MIN_EDGE_FRACTION) -> list[Sighting]:
    """Measure every ball of ``specs`` in the RGB frame ``img`` (see the module docstring).

    Raises
    ------
    ValueError
        If two specs share a colour: balls are told apart by colour alone.
    """
    colours = [s.colour for s in specs]
    if len(set(colours)) != len(colours):
        raise ValueError(f"every ball needs its own colour to be found by colour, got {colours}")
    result = []
    for spec in specs:
        colour = np.asarray(spec.colour, dtype=np.float64)
        start = _find_blob(img, colour, spec.radius_px, colour_tolerance)
        if start is None:
            result.append(Sighting(spec.name, "missing"))
            continue
        cx, cy, area = start
        if area < MIN_BLOB_FRACTION * math.pi * spec.radius_px**2:
            result.append(Sighting(spec.name, "covered"))  # too little of it shows
            continue
        reach = 1.6 * spec.radius_px + PROFILE_OUT_PX + 4.0
        fit: tuple[float, float, float, np.ndarray] | None = None
        for _ in range(REFINE_PASSES + 1):
            pts = _edge_points(img, colour, cx, cy, reach, n_rays, colour_tolerance,
                               mix_tolerance)
            fit = _fit_circle(pts, spec.radius_px)
            if not math.isfinite(fit[0]):
                break
            moved = math.hypot(fit[0] - cx, fit[1] - cy)
            cx, cy = fit[0], fit[1]
            if moved < CONVERGED_PX:
                break
        assert fit is not None
        fx, fy, fr, keep = fit
        fraction = float(keep.sum()) / n_rays
        if not math.isfinite(fx) or fraction < min_edge_fraction:
            result.append(Sighting(spec.name, "covered", edge_fraction=fraction))
            continue
        res = np.hypot(pts[keep, 0] - fx, pts[keep, 1] - fy) - fr
        result.append(Sighting(spec.name, "seen", fx, fy, fr, fraction,
                               float(np.sqrt(np.mean(res**2)))))
    return result
