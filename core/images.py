"""Diagnostic PNG images of a camber extraction: distance field, gradient magnitude, ridge.

Every image shows the grid of ``result.fields`` in the grid frame, whose x axis runs along the
chord: row 0 is at the top and the leading edge on the left, so the section is drawn neither
upside down nor back to front. Images are palette PNGs, small enough to embed in a JSON
response.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from PIL import Image, ImageDraw

from .errors import OptionError
from .options import ImageKind

if TYPE_CHECKING:
    from .camber import CamberResult
    from .grid import Grid

__all__ = ["RIDGE_LEGEND", "render_images", "viridis_lut"]

MIN_WIDTH = 400  # px: small grids are upscaled to at least this width ...
MAX_SIDE = 1000  # px: ... but no side exceeds this

# matplotlib's viridis at t = 0, 0.1, ..., 1; linear interpolation between these 11 anchors
# stays within a few RGB levels of the full map.
_VIRIDIS_ANCHORS = np.array(
    [
        [68, 1, 84], [72, 36, 117], [65, 68, 135], [53, 95, 141], [42, 120, 142],
        [33, 145, 140], [34, 168, 132], [68, 191, 112], [122, 209, 81], [189, 223, 38],
        [253, 231, 37],
    ],
    dtype=float,
)

# Scalar images use palette indices 0..254 for the colour map and 255 for the outside, which
# is transparent (neutral grey for viewers that ignore transparency).
_LEVELS = 255
_BACKGROUND = 255
_GREY = (128, 128, 128)

# Okabe-Ito colours for the overlay, distinguishable with colour-vision deficiencies.
RIDGE_LEGEND: dict[str, tuple[int, int, int]] = {
    "outside": _GREY,  # transparent
    "inside": (224, 224, 224),
    "ridge": (64, 64, 64),
    "contour": (0, 114, 178),
    "camber": (213, 94, 0),
    "leading_edge": (0, 158, 115),
    "trailing_edge": (204, 121, 167),
}
_INDEX = {name: i for i, name in enumerate(RIDGE_LEGEND)}  # palette index of each colour


def viridis_lut(n: int = 256) -> np.ndarray:
    """Viridis-like colour table.

    Parameters
    ----------
    n : int
        Number of entries.

    Returns
    -------
    ndarray of uint8, shape (n, 3)
        RGB colours from dark purple (low) to yellow (high), close to perceptually uniform.

    Examples
    --------
    >>> viridis_lut(3).tolist(), viridis_lut().shape
    ([[68, 1, 84], [33, 145, 140], [253, 231, 37]], (256, 3))
    """
    t = np.linspace(0.0, 1.0, n)
    knots = np.linspace(0.0, 1.0, len(_VIRIDIS_ANCHORS))
    channels = [np.interp(t, knots, _VIRIDIS_ANCHORS[:, c]) for c in range(3)]
    return np.rint(np.stack(channels, axis=1)).astype(np.uint8)


class _View(NamedTuple):
    """How the grid maps onto the image."""

    size: tuple[int, int]  # (width, height) in pixels
    turned: bool  # the grid frame runs trailing -> leading edge: the image is turned by 180 deg


def _output_size(shape: tuple[int, int]) -> tuple[int, int]:
    """Image size (width, height) for a grid of ``shape`` (ny, nx), keeping square cells.

    Small grids are enlarged, by an integer factor where ``MAX_SIDE`` allows so that cells
    stay crisp; large ones shrink to ``MAX_SIDE``.
    """
    ny, nx = shape
    scale = min(max(1, math.ceil(MIN_WIDTH / nx)), MAX_SIDE / max(nx, ny))
    return max(1, round(nx * scale)), max(1, round(ny * scale))


def _view(result: CamberResult) -> _View:
    grid = result.fields.grid
    # The oriented box frame may point either way along the chord; show the leading edge on
    # the left, as the section is usually drawn. A turn, unlike a flip, never mirrors it.
    le, te = grid.frame.to_local(np.stack([result.leading_edge, result.trailing_edge]))
    return _View(_output_size(grid.shape), bool(te[0] < le[0]))


def _orient(array: np.ndarray, view: _View) -> np.ndarray:
    """A (ny, nx) grid array in image order: row 0 at the top, leading edge on the left."""
    # Grid rows grow upwards and image rows downwards; turning reverses the columns too.
    return np.ascontiguousarray(array[:, ::-1] if view.turned else array[::-1])


def _resample(field: np.ndarray, view: _View) -> np.ndarray:
    """Bilinear resampling of a (ny, nx) grid array to the image."""
    image = Image.fromarray(_orient(field, view).astype(np.float32))
    return np.asarray(image.resize(view.size, Image.Resampling.BILINEAR))


def _resample_mask(mask: np.ndarray, view: _View) -> np.ndarray:
    """Resample a boolean grid mask to the image without losing thin features."""
    image = Image.fromarray(_orient(mask, view).astype(np.uint8) * 255)
    # Shrinking with a box filter keeps any image pixel that covers a set cell.
    shrink = view.size[0] < mask.shape[1]
    resample = Image.Resampling.BOX if shrink else Image.Resampling.NEAREST
    return np.asarray(image.resize(view.size, resample)) > 0


def _palette_image(indices: np.ndarray, palette: np.ndarray, transparent: int) -> Image.Image:
    image = Image.fromarray(indices.astype(np.uint8))
    image.putpalette(palette.astype(np.uint8).tobytes())
    image.info["transparency"] = transparent  # written to the PNG as a tRNS chunk
    return image


def _scalar_image(values: np.ndarray, inside: np.ndarray, vmax: float) -> Image.Image:
    """Colour-map ``values`` in [0, vmax] on the ``inside`` pixels; the rest is background."""
    inside = inside & np.isfinite(values)
    scaled = np.clip(np.where(inside, values, 0.0) / vmax, 0.0, 1.0) * (_LEVELS - 1)
    indices = np.where(inside, np.rint(scaled), _BACKGROUND)
    palette = np.vstack([viridis_lut(_LEVELS), _GREY])
    return _palette_image(indices, palette, _BACKGROUND)


def _distance_image(result: CamberResult, view: _View) -> Image.Image:
    distance = _resample(result.fields.distance, view)
    inside = distance > 0
    vmax = float(distance[inside].max()) if inside.any() else 1.0
    return _scalar_image(distance, inside, vmax)


def _gradient_image(result: CamberResult, view: _View) -> Image.Image:
    # |grad d| = 1 for an exact distance field (eikonal equation) and drops on the ridge, so a
    # fixed [0, 1] scale makes images of different sections comparable.
    fields = result.fields
    magnitude = np.hypot(fields.gradient[0], fields.gradient[1])
    inside = _resample(fields.distance, view) > 0
    return _scalar_image(_resample(magnitude, view), inside, 1.0)


def _to_pixels(points: np.ndarray, grid: Grid, view: _View) -> np.ndarray:
    """Input coordinates, shape (n, 2), to image pixel coordinates (column, row)."""
    (ny, nx), (width, height) = grid.shape, view.size
    cells = (grid.frame.to_local(points) - grid.origin) / grid.spacing
    # Cell centre c spans pixels [c*s, (c+1)*s); PIL puts pixel centres on integers.
    col = (cells[:, 0] + 0.5) * (width / nx) - 0.5
    row = (ny - cells[:, 1] - 0.5) * (height / ny) - 0.5
    if view.turned:
        col, row = width - 1 - col, height - 1 - row
    # PIL would truncate fractions; round to the nearest pixel instead.
    return np.rint(np.column_stack([col, row]))


def _ridge_image(result: CamberResult, view: _View) -> Image.Image:
    fields, grid = result.fields, result.fields.grid
    indices = np.full(view.size[::-1], _INDEX["outside"], dtype=np.uint8)
    indices[_resample(fields.distance, view) > 0] = _INDEX["inside"]
    indices[_resample_mask(fields.ridge_mask, view)] = _INDEX["ridge"]
    image = _palette_image(indices, np.array(list(RIDGE_LEGEND.values())), _INDEX["outside"])

    draw = ImageDraw.Draw(image)
    # Odd widths keep a line centred on its pixels; thin lines leave the ridge cells visible.
    width = 2 * int(view.size[0] / grid.shape[1] // 4) + 1
    contour = _to_pixels(np.vstack([result.contour, result.contour[:1]]), grid, view)
    draw.line(contour.ravel().tolist(), fill=_INDEX["contour"], width=width)
    camber = _to_pixels(result.camber, grid, view)
    draw.line(camber.ravel().tolist(), fill=_INDEX["camber"], width=width, joint="curve")
    radius = width + 3
    for name in ("leading_edge", "trailing_edge"):
        (x, y), = _to_pixels(np.atleast_2d(getattr(result, name)), grid, view)
        draw.ellipse([x - radius, y - radius, x + radius, y + radius], fill=_INDEX[name])
    return image


_RENDERERS = {ImageKind.DISTANCE: _distance_image, ImageKind.GRADIENT: _gradient_image,
              ImageKind.RIDGE: _ridge_image}


def _png(image: Image.Image) -> bytes:
    buffer = io.BytesIO()
    image.save(buffer, format="PNG", optimize=True)
    return buffer.getvalue()


def render_images(result: CamberResult, kinds: Sequence[ImageKind | str]
                  ) -> dict[ImageKind, bytes]:
    """Render diagnostic images of a camber extraction as PNG files.

    Parameters
    ----------
    result : CamberResult
        Output of :func:`camberline.extract_camber`; its ``fields`` hold the grid arrays.
    kinds : sequence of ImageKind or str
        Images to render, each an :class:`~camberline.ImageKind`:

        ``"distance"``
            The distance field inside the section, viridis colour map from 0 (contour) to the
            largest inscribed radius.
        ``"gradient"``
            The magnitude of the central-difference gradient of the distance field inside the
            section, viridis from 0 to 1; the ridge shows as a dark line.
        ``"ridge"``
            The ridge cells with the contour, the extracted camber line and the leading and
            trailing edges drawn over them, in the colours of ``RIDGE_LEGEND``.

    Returns
    -------
    dict of str to bytes
        PNG bytes for each distinct requested kind. Outside the section the images are
        transparent.

    Raises
    ------
    OptionError
        If a kind is not an :class:`~camberline.ImageKind`.
    ValueError
        If the result's fields were dropped (:meth:`~camberline.CamberResult.without_fields`).

    Examples
    --------
    >>> import camberline
    >>> pngs = render_images(camberline.extract_camber(camberline.naca("0012")), ["ridge"])
    >>> list(pngs), pngs[camberline.ImageKind.RIDGE][:4]
    ([<ImageKind.RIDGE: 'ridge'>], b'\x89PNG')
    """
    unknown = [kind for kind in kinds if kind not in _RENDERERS]
    if unknown:
        raise OptionError(
            f"unknown image kind {unknown[0]!r}; expected one of {', '.join(ImageKind)}"
        )
    if result.fields is None:
        raise ValueError("the result's grid fields were dropped: images need them")
    view = _view(result)
    return {ImageKind(kind): _png(_RENDERERS[ImageKind(kind)](result, view)) for kind in kinds}
