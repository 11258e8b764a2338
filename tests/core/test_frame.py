"""Tests for camberline.frame: similarity transforms, the oriented box frame and the chord frame."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from camberline.frame import Frame, chord_frame, normalising_frame, oriented_box
from camberline.naca import naca
from support import shapes

# Round trips and compositions are a handful of multiply-adds on O(1..100) numbers; 1e-12
# leaves three orders of magnitude above double rounding (~1e-14 at these sizes).
EXACT = 1e-12


def rotation(angle_deg: float) -> np.ndarray:
    """Rows are the rotated unit x and y axes."""
    t = np.radians(angle_deg)
    return np.array([[np.cos(t), np.sin(t)], [-np.sin(t), np.cos(t)]])


def random_frame(rng: np.random.Generator) -> Frame:
    """A frame with random origin (|origin| <= 50), angle and scale in [0.1, 100].

    ``to_local`` subtracts the origin before dividing by the scale, so its rounding error is
    about eps * |origin| / scale <= 2.2e-16 * 50 / 0.1 ~ 1e-13: inside :data:`EXACT`.
    """
    return Frame(origin=rng.uniform(-50, 50, 2), axes=rotation(rng.uniform(-180, 180)),
                 scale=float(10 ** rng.uniform(-1, 2)))


def rectangle(length: float, width: float, angle_deg: float, centre: np.ndarray) -> np.ndarray:
    """Corners (counter-clockwise) of a rectangle whose long side points at ``angle_deg``."""
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [length / 2, width / 2]
    return centre + corners @ rotation(angle_deg)


def angle_mod_180(a: float, b: float) -> float:
    """Signed difference of two directions of undirected lines, in (-90, 90]."""
    return -((90.0 - (a - b)) % 180.0 - 90.0)


def test_round_trip_is_exact() -> None:
    rng = np.random.default_rng(1)
    for _ in range(20):
        frame = random_frame(rng)
        points = rng.uniform(-100, 100, (50, 2))
        back = frame.to_input(frame.to_local(points))
        assert np.max(np.abs(back - points)) <= EXACT * 100  # relative to |points| ~ 100
        local = rng.uniform(-2, 2, (50, 2))
        assert np.max(np.abs(frame.to_local(frame.to_input(local)) - local)) <= EXACT


def test_to_input_definition() -> None:
    """``input = origin + scale * local @ axes``: the local unit x axis maps to axes[0]."""
    frame = Frame(origin=np.array([3.0, -1.0]), axes=rotation(30.0), scale=2.0)
    got = frame.to_input(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    expected = np.array([[3.0, -1.0], [3.0 + 2 * c, -1.0 + 2 * s], [3.0 - 2 * s, -1.0 + 2 * c]])
    np.testing.assert_allclose(got, expected, rtol=0, atol=EXACT)
    assert frame.angle_deg == pytest.approx(30.0, abs=1e-12)


def test_to_local_broadcasts_over_leading_axes() -> None:
    frame = Frame(origin=np.array([1.0, 2.0]), axes=rotation(-70.0), scale=0.5)
    points = np.random.default_rng(2).normal(size=(3, 4, 2))
    flat = frame.to_local(points.reshape(-1, 2)).reshape(3, 4, 2)
    np.testing.assert_array_equal(frame.to_local(points), flat)


def test_then_composes_transforms() -> None:
    """``outer.then(inner)`` maps inner-local points to outer's input in one step."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        outer, inner = random_frame(rng), random_frame(rng)
        both = outer.then(inner)
        local = rng.uniform(-1, 1, (30, 2))
        expected = outer.to_input(inner.to_input(local))
        size = np.max(np.abs(expected)) + 1.0
        assert np.max(np.abs(both.to_input(local) - expected)) <= EXACT * size
        # Inverse direction: local values reach ~(10 + 50) / 0.1 / 0.1 = 6e3, and each
        # subtraction of an origin loses ~eps * |origin| / scale, so compare relatively.
        points = rng.uniform(-10, 10, (30, 2))
        np.testing.assert_allclose(both.to_local(points), inner.to_local(outer.to_local(points)),
                                   rtol=1e-9, atol=1e-9)
        assert both.scale == pytest.approx(outer.scale * inner.scale, rel=1e-15)
        # Still a proper rotation.
        np.testing.assert_allclose(both.axes @ both.axes.T, np.eye(2), atol=EXACT)
        assert np.linalg.det(both.axes) == pytest.approx(1.0, abs=EXACT)
        # Rotations add: the composite turns by the sum of the two angles.
        np.testing.assert_allclose(both.axes, rotation(outer.angle_deg + inner.angle_deg),
                                   atol=EXACT)

@pytest.mark.parametrize("angle", [0.0, 17.0, 45.0, 89.0, 90.0, 135.0, -170.0, 179.9])
def test_oriented_frame_of_rotated_rectangle(angle: float) -> None:
    """Long side along local +x (angle recovered mod 180 degrees), box length 1, ring in
    [0, 1] x [0, width / length]."""
    length, width = 2.0, 0.5
    ring = rectangle(length, width, angle, np.array([3.0, -1.0]))
    frame = oriented_box(ring).frame
    assert angle_mod_180(frame.angle_deg, angle) == pytest.approx(0.0, abs=1e-9)
    assert frame.scale == pytest.approx(length, rel=1e-12)
    local = frame.to_local(ring)
    np.testing.assert_allclose(local.min(axis=0), [0.0, 0.0], atol=EXACT)
    np.testing.assert_allclose(local.max(axis=0), [1.0, width / length], atol=EXACT)
    np.testing.assert_allclose(frame.axes @ frame.axes.T, np.eye(2), atol=EXACT)
    assert np.linalg.det(frame.axes) == pytest.approx(1.0, abs=EXACT)


def test_oriented_frame_of_dense_tilted_ellipse() -> None:
    """The minimum-area box of an ellipse is aligned with its axes (for a 3:1 ellipse)."""
    t = np.linspace(0, 2 * np.pi, 721)[:-1]
    a, b, angle = 0.5, 1 / 6, 25.0
    ring = np.column_stack([a * np.cos(t), b * np.sin(t)]) @ rotation(angle) + [0.2, 0.1]
    frame = oriented_box(ring).frame
    # The minimum-area box is flush with a polygon edge. The edge from the end of the minor
    # axis (t = 90 deg) to the next vertex (t + dt, dt = 0.5 deg) is tilted by
    # atan((b / a) tan(dt / 2)) = 0.0833 deg against the ellipse's axis; the box length is
    # then 2a to within 1 - cos(0.0833 deg) + (1 - cos(dt / 2)) ~ 1e-5.
    tilt = np.degrees(np.arctan(b / a * np.tan(np.radians(0.25))))
    assert abs(angle_mod_180(frame.angle_deg, angle)) <= tilt + 1e-9
    assert frame.scale == pytest.approx(2 * a, rel=1e-5)


def regular_polygon(sides: int) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, sides, endpoint=False) + 0.3
    return np.column_stack([np.cos(t), np.sin(t)])


@pytest.mark.parametrize(
    ("ring", "length"),
    [
        (rectangle(2.0, 0.5, 17.0, np.array([3.0, -1.0])), 1.0),
        (rectangle(1.0, 1.0, 30.0, np.zeros(2)), 1 / np.sqrt(2)),  # the frame is the diagonal
        (regular_polygon(6), 1.0),  # the box (2 x sqrt 3) is as long as the diameter
        (naca("4412", 120)[:-1], 1.0),
        (naca("0080", 120)[:-1], None),  # squat: the diameter's frame
    ],
    ids=["rectangle", "square", "hexagon", "naca4412", "naca0080"],
)
def test_oriented_box_length_is_the_box_measured_in_its_frame(ring: np.ndarray,
                                                              length: float | None) -> None:
    """The box's long side in the grid frame, as if measured on the ring mapped into it."""
    box = oriented_box(ring)
    local = box.frame.to_local(ring)
    corners = np.asarray(shapely.oriented_envelope(shapely.Polygon(local)).exterior.coords)
    measured = np.hypot(*np.diff(corners, axis=0).T).max()
    assert box.length == pytest.approx(measured, rel=1e-14)
    if length is not None:
        assert box.length == pytest.approx(length, rel=1e-12)


def test_oriented_box_of_points_in_line() -> None:
    """A wedge sampled evenly has long runs of its hull's points in line, where GEOS's own
    box (3.14) is a sliver: the box is the wedge's."""
    points = shapes.evenly(shapes.wedge_with_base(0.1), 200)
    ring = normalising_frame(points).to_local(points)
    box = oriented_box(ring)
    local = box.frame.to_local(ring)
    assert box.length == pytest.approx(1.0, rel=1e-12)
    assert 0.099 <= np.ptp(local[:, 1]) <= 0.1  # along a side: a tenth as wide as long


def test_chord_frame_maps_edges() -> None:
    rng = np.random.default_rng(4)
    for _ in range(20):
        le, te = rng.uniform(-10, 10, 2), rng.uniform(-10, 10, 2)
        frame = chord_frame(le, te)
        np.testing.assert_allclose(frame.to_local(np.stack([le, te])), [[0, 0], [1, 0]],
                                   atol=EXACT)
        assert frame.scale == pytest.approx(np.hypot(*(te - le)), rel=1e-15)
        expected = np.degrees(np.arctan2(te[1] - le[1], te[0] - le[0]))
        assert frame.angle_deg == pytest.approx(expected, abs=1e-9)
        # A point to the left of LE -> TE has positive local y.
        left = le + 0.5 * (te - le) + 0.1 * np.array([-(te - le)[1], (te - le)[0]])
        np.testing.assert_allclose(frame.to_local(left), [0.5, 0.1], atol=EXACT)


def test_normalising_frame_centres_and_scales() -> None:
    points = np.array([[2.0, 1.0], [6.0, 2.0], [4.0, 3.0], [3.0, 1.5]])
    frame = normalising_frame(points)
    np.testing.assert_array_equal(frame.origin, [4.0, 2.0])
    assert frame.scale == 4.0
    local = frame.to_local(points)
    np.testing.assert_allclose(local.min(axis=0), [-0.5, -0.25], atol=EXACT)
    np.testing.assert_allclose(local.max(axis=0), [0.5, 0.25], atol=EXACT)


def test_normalising_frame_is_scale_free() -> None:
    """Scaling by a power of two is exact, so the local coordinates must be bit-identical
    at chords around 1e-270 and 1e+270."""
    points = np.random.default_rng(5).uniform(-1, 3, (40, 2))
    reference = normalising_frame(points).to_local(points)
    for k in (-900, 900):
        scaled = points * 2.0**k
        np.testing.assert_array_equal(normalising_frame(scaled).to_local(scaled), reference)
