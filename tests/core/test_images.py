"""Tests for camberline.images: a capsule whose distance field is known exactly, and a NACA 4412."""

from __future__ import annotations

import io
from types import SimpleNamespace

import numpy as np
import pytest
from PIL import Image

import camberline
from camberline import RIDGE_LEGEND, ImageKind, render_images
from camberline.errors import OptionError
from camberline.images import viridis_lut

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
RADIUS = 0.06  # capsule half-thickness, grid-frame units (chord 1)


def capsule_result(
    nx: int = 160, ny: int = 30, angle_deg: float = 15.0, *, reverse: bool = False
) -> SimpleNamespace:
    """A CamberResult stand-in for a capsule (stadium) of chord 1 in the grid frame.

    Its signed distance is exact: ``RADIUS - distance to the segment [RADIUS, 1 - RADIUS]``
    on y = 0, which is the ridge. The grid frame is rotated, scaled and shifted against the
    input coordinates, and the section lies in the upper part of the grid (y from -0.12 up).
    The leading edge is at grid x = 0, or at x = 1 with ``reverse``. Only the attributes that
    the images use are set; the grid and fields are the real classes.
    """
    h = 1.1 / nx
    origin = np.array([-0.05 + h / 2, -0.12])
    x, y = np.meshgrid(origin[0] + h * np.arange(nx), origin[1] + h * np.arange(ny))
    a, b = RADIUS, 1 - RADIUS
    distance = RADIUS - np.hypot(x - np.clip(x, a, b), y)
    ddy, ddx = np.gradient(distance, h)
    ridge_mask = (np.abs(y) <= h / 2) & (x >= a) & (x <= b)

    t = np.radians(angle_deg)
    frame = camberline.Frame(
        origin=np.array([3.0, -1.0]),
        axes=np.array([[np.cos(t), np.sin(t)], [-np.sin(t), np.cos(t)]]),
        scale=2.0,
    )
    s = np.linspace(0.0, 1.0, 101)
    camber = np.column_stack([s[::-1] if reverse else s, np.zeros_like(s)])
    arc = np.linspace(0.0, np.pi, 31)[1:-1]
    upper = np.column_stack([np.linspace(a, b, 50), np.full(50, RADIUS)])
    contour = np.vstack([
        upper,
        np.column_stack([b + RADIUS * np.sin(arc), RADIUS * np.cos(arc)]),
        upper[::-1] * [1, -1],
        np.column_stack([a - RADIUS * np.sin(arc), -RADIUS * np.cos(arc)]),
    ])

    grid = camberline.Grid(origin=origin, spacing=h, shape=(ny, nx), frame=frame)
    fields = camberline.Fields(
        grid=grid,
        distance=distance,
        gradient=np.stack([ddx, ddy]),
        ridge_mask=ridge_mask,
        ridge=camber[(camber[:, 0] >= a) & (camber[:, 0] <= b)],
    )
    return SimpleNamespace(
        camber=frame.to_input(camber),
        contour=frame.to_input(contour),
        leading_edge=frame.to_input(camber[0]),
        trailing_edge=frame.to_input(camber[-1]),
        fields=fields,
    )


@pytest.fixture(scope="module")
def result() -> SimpleNamespace:
    return capsule_result()


@pytest.fixture(scope="module")
def images(result) -> dict[str, bytes]:
    return render_images(result, list(ImageKind))


def rgba(png: bytes) -> np.ndarray:
    """Decoded image, shape (height, width, 4)."""
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def pixel(result, shape: tuple[int, ...], local) -> tuple[int, int]:
    """(row, column) of the image pixel showing the grid-frame point ``local``."""
    grid = result.fields.grid
    ny, nx = grid.shape
    col, row = (np.asarray(local, dtype=float) - grid.origin) / grid.spacing
    scale = shape[1] / nx
    r, c = round((ny - row - 0.5) * scale - 0.5), round((col + 0.5) * scale - 0.5)
    le, te = grid.frame.to_local(np.stack([result.leading_edge, result.trailing_edge]))
    # A grid frame running from the trailing edge is shown turned by 180 degrees.
    return (shape[0] - 1 - r, shape[1] - 1 - c) if te[0] < le[0] else (r, c)


def where(image: np.ndarray, colour: tuple[int, int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of the pixels of ``colour``."""
    return np.nonzero((image[..., :3] == colour).all(axis=-1))


def test_renders_each_requested_kind_as_small_png(result, images):
    assert set(images) == set(list(ImageKind))
    ny, nx = result.fields.grid.shape
    for png in images.values():
        assert png.startswith(PNG_SIGNATURE)
        assert len(png) < 60_000
        image = Image.open(io.BytesIO(png))
        assert image.mode == "P"
        assert 400 <= image.width <= 1000
        assert image.height == pytest.approx(image.width * ny / nx, abs=1)


def test_renders_only_requested_kinds(result):
    assert set(render_images(result, ["ridge", "ridge"])) == {"ridge"}
    assert render_images(result, []) == {}


def test_rendering_is_deterministic(result, images):
    assert render_images(result, ["distance"])["distance"] == images["distance"]


def test_unknown_kind_raises_option_error(result):
    with pytest.raises(OptionError, match="'contour'") as info:
        render_images(result, ["distance", "contour"])
    assert info.value.code == "invalid_option"


@pytest.mark.parametrize(("nx", "ny", "width"), [(40, 8, 400), (160, 30, 480), (2000, 375, 1000)])
def test_small_grids_are_enlarged_and_large_ones_capped(nx, ny, width):
    png = render_images(capsule_result(nx=nx, ny=ny), ["distance"])["distance"]
    assert rgba(png).shape[:2] == (round(width * ny / nx), width)


def test_outside_is_transparent_inside_opaque(result, images):
    for png in images.values():
        image = rgba(png)
        assert image[0, 0, 3] == 0
        assert image[pixel(result, image.shape, (0.5, 0.0))][3] == 255


def test_image_is_not_upside_down(images):
    # The section lies in the upper part of the grid, so it must be drawn in the upper half.
    opaque_rows = np.nonzero(rgba(images["distance"])[..., 3].any(axis=1))[0]
    assert opaque_rows.mean() < rgba(images["distance"]).shape[0] / 2


def test_distance_is_brightest_on_the_ridge_and_dark_near_the_contour(result, images):
    image = rgba(images["distance"])
    h = result.fields.grid.spacing
    thickest = image[pixel(result, image.shape, (0.5, 0.0))][:3]
    near_contour = image[pixel(result, image.shape, (0.5, RADIUS - h))][:3]
    lut = viridis_lut().astype(int)
    assert np.abs(thickest.astype(int) - lut[-1]).max() <= 3
    assert np.abs(near_contour.astype(int) - lut[:64]).sum(axis=1).min() <= 9


def test_gradient_magnitude_drops_on_the_ridge(result, images):
    image = rgba(images["gradient"]).astype(int)
    ridge = image[pixel(result, image.shape, (0.5, 0.0))][:3]
    flank = image[pixel(result, image.shape, (0.5, RADIUS / 2))][:3]
    assert np.abs(flank - viridis_lut()[-1]).max() <= 3  # |grad d| = 1 off the ridge
    assert ridge.sum() < flank.sum() - 100


def test_ridge_image_draws_camber_contour_and_edges_in_place(result, images):
    image = rgba(images["ridge"])

    def colour_at(local):
        return tuple(image[pixel(result, image.shape, local)][:3])

    for x in np.linspace(0.1, 0.9, 17):
        assert colour_at((x, 0.0)) == RIDGE_LEGEND["camber"]
        assert colour_at((x, RADIUS)) == RIDGE_LEGEND["contour"]
        assert colour_at((x, -RADIUS)) == RIDGE_LEGEND["contour"]
        assert colour_at((x, RADIUS / 2)) == RIDGE_LEGEND["inside"]
    assert colour_at((0.0, 0.0)) == RIDGE_LEGEND["leading_edge"]
    assert colour_at((1.0, 0.0)) == RIDGE_LEGEND["trailing_edge"]
    assert where(image, RIDGE_LEGEND["ridge"])[0].size > 100


def test_grid_frame_pointing_to_the_leading_edge_is_turned_not_mirrored(images):
    turned = render_images(capsule_result(reverse=True), list(ImageKind))
    for kind in ("distance", "gradient"):
        np.testing.assert_array_equal(rgba(turned[kind]), rgba(images[kind])[::-1, ::-1])
    ridge = rgba(turned["ridge"])
    assert where(ridge, RIDGE_LEGEND["leading_edge"])[1].max() < 40
    assert where(ridge, RIDGE_LEGEND["trailing_edge"])[1].min() > ridge.shape[1] - 40


def test_viridis_lut_runs_from_purple_to_yellow_with_rising_lightness():
    lut = viridis_lut(256)
    assert lut.shape == (256, 3)
    assert lut.dtype == np.uint8
    assert tuple(lut[0]) == (68, 1, 84)
    assert tuple(lut[-1]) == (253, 231, 37)
    luma = lut @ np.array([0.299, 0.587, 0.114])
    assert np.all(np.diff(luma) >= 0)
    assert luma[-1] - luma[0] > 150


# --- a real extraction ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def naca4412():
    return camberline.extract_camber(camberline.naca("4412"))


def test_real_result_renders_small_pngs(naca4412):
    for png in render_images(naca4412, list(ImageKind)).values():
        assert png.startswith(PNG_SIGNATURE)
        assert len(png) < 60_000
        assert 400 <= Image.open(io.BytesIO(png)).width <= 1000


def test_real_camber_line_is_drawn_where_it_was_extracted(naca4412):
    image = rgba(render_images(naca4412, ["ridge"])["ridge"])
    to_local = naca4412.fields.grid.frame.to_local
    middle = (naca4412.chord_fraction > 0.1) & (naca4412.chord_fraction < 0.9)
    for point in to_local(naca4412.camber[middle]):
        assert tuple(image[pixel(naca4412, image.shape, point)][:3]) == RIDGE_LEGEND["camber"]


def test_real_section_is_drawn_leading_edge_left_and_cambered_upwards(naca4412):
    # The oriented grid frame of this section runs from the trailing edge, so this also checks
    # that the image is turned back.
    image = rgba(render_images(naca4412, ["ridge"])["ridge"])
    le_rows, le_cols = where(image, RIDGE_LEGEND["leading_edge"])
    te_rows, te_cols = where(image, RIDGE_LEGEND["trailing_edge"])
    assert le_cols.mean() < te_cols.mean()
    rows, cols = where(image, RIDGE_LEGEND["camber"])
    chord_rows = np.interp(cols, [le_cols.mean(), te_cols.mean()], [le_rows.mean(), te_rows.mean()])
    middle = (cols > np.percentile(cols, 20)) & (cols < np.percentile(cols, 80))
    assert np.all(rows[middle] < chord_rows[middle] - 2)  # 4 % camber: ~8 px above the chord
