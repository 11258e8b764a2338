"""Stage 2: the oriented frame (paper Alg. 2).

A :class:`Frame` is a similarity transform between the input's coordinates and a local,
normalised frame. The oriented bounding box of the section gives the grid frame: its long side
lies along +x and the box's length is 1. Which end is the leading edge is decided later, from
the distance field.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from .polyline import bounds

__all__ = [
    "Frame", "OrientedBox", "chord_frame", "normalising_frame", "oriented_box",
]


@dataclass(frozen=True, eq=False)
class Frame:
    """Similarity transform ``input = origin + scale * local @ axes``.

    Attributes
    ----------
    origin : ndarray, shape (2,)
        Input coordinates of the local origin.
    axes : ndarray, shape (2, 2)
        Rows are the local unit x and y axes, in input coordinates (a proper rotation).
    scale : float
        Input length of one local unit.
    """

    origin: np.ndarray
    axes: np.ndarray
    scale: float

    def to_local(self, points: np.ndarray) -> np.ndarray:
        """Map input coordinates, shape (..., 2), into this frame."""
        return ((np.asarray(points, dtype=float) - self.origin) @ self.axes.T) / self.scale

    def to_input(self, local: np.ndarray) -> np.ndarray:
        """Map local coordinates, shape (..., 2), back to input coordinates."""
        return self.origin + self.scale * (np.asarray(local, dtype=float) @ self.axes)

    def then(self, inner: Frame) -> Frame:
        """The frame given by ``inner`` expressed in this frame's local coordinates."""
        return Frame(
            origin=self.to_input(inner.origin),
            axes=inner.axes @ self.axes,
            scale=self.scale * inner.scale,
        )

    @property
    def angle_deg(self) -> float:
        """Direction of the local +x axis against the input's +x axis, in degrees."""
        return float(np.degrees(np.arctan2(self.axes[0, 1], self.axes[0, 0])))


def _rotation(direction: np.ndarray) -> np.ndarray:
    ux, uy = direction / np.hypot(*direction)
    return np.array([[ux, uy], [-uy, ux]])


def normalising_frame(points: np.ndarray) -> Frame:
    """Frame centred on the bounding box with unit largest extent.

    Everything geometric runs in such a frame, so that chords from 1e-300 to 1e300 see the
    same floating-point arithmetic.

    Parameters
    ----------
    points : ndarray, shape (n, 2)
        Input coordinates.

    Returns
    -------
    Frame
        Axes those of the input; the points span local [-0.5, 0.5] along their longer extent.

    Examples
    --------
    >>> frame = normalising_frame(np.array([[2.0, 1.0], [6.0, 3.0]]))
    >>> frame.origin.tolist(), frame.scale, frame.to_local(np.array([6.0, 3.0])).tolist()
    ([4.0, 2.0], 4.0, [0.5, 0.25])
    """
    lo, hi = bounds(points)
    return Frame(origin=(lo + hi) / 2, axes=np.eye(2), scale=float(np.max(hi - lo)))


_SQUAT = 0.5
"""A box whose short side is over this share of its long side does not tell the chord."""


def _box_sides(ring: np.ndarray) -> np.ndarray:
    """The four sides of the ring's oriented (minimum-area) bounding box, as vectors."""
    # The envelope of the ring's line (a polygon would be built and checked first for nothing).
    box = shapely.get_coordinates(shapely.oriented_envelope(shapely.linestrings(ring)))[:4]
    sides = np.diff(box, axis=0, append=box[:1])
    if len(sides) == 4 and _holds(sides[:2], ring):
        return sides
    # GEOS's box (3.14) can be a sliver of the hull where long runs of points on the hull
    # lie in line (a wedge sampled evenly): the box is then sought along every hull edge.
    return _caliper_sides(ring)


def _holds(sides: np.ndarray, ring: np.ndarray) -> bool:
    """Whether a box of two such sides is as long and wide as the ring across them."""
    squared = np.einsum("ij,ij->i", sides, sides)
    across = sides @ ring.T  # the ring's spans along each side, times its length
    return bool(np.all(squared > 0)
                and np.all(across.max(axis=1) - across.min(axis=1) <= squared * (1.0 + 1e-9)))


def _caliper_sides(ring: np.ndarray) -> np.ndarray:
    """The least-area box's sides with one along an edge of the ring's convex hull, all
    edges tried at once (rotating calipers)."""
    hull = shapely.get_coordinates(shapely.convex_hull(shapely.multipoints(ring)))
    if len(hull) < 4:  # all the points in line: the box is the segment
        side = hull[-1] - hull[0]
        return np.array([side, [0.0, 0.0], -side, [0.0, 0.0]])
    edges = np.diff(hull, axis=0)
    size = np.hypot(*edges.T)
    along = edges[size > 0] / size[size > 0, None]
    across = np.column_stack([-along[:, 1], along[:, 0]])
    vertices = hull[:-1]
    span_along = np.ptp(vertices @ along.T, axis=0)
    span_across = np.ptp(vertices @ across.T, axis=0)
    best = int(np.argmin(span_along * span_across))
    first, second = along[best] * span_along[best], across[best] * span_across[best]
    return np.array([first, second, -first, -second])


def _diameter(ring: np.ndarray) -> np.ndarray:
    """The vector between the ring's two farthest points, to within a quarter degree: the
    farthest of the pairs extreme along 360 directions (all pairs of a dense ring would cost
    its square)."""
    angles = np.linspace(0.0, np.pi, 360, endpoint=False)
    along = ring @ np.stack([np.cos(angles), np.sin(angles)])
    apart = ring[along.argmax(axis=0)] - ring[along.argmin(axis=0)]
    return apart[np.argmax(np.hypot(apart[:, 0], apart[:, 1]))]


@dataclass(frozen=True, eq=False)
class OrientedBox:
    """A ring's grid frame and its oriented (minimum-area) bounding box, measured once.

    Attributes
    ----------
    frame : Frame
        The grid frame, in which the ring spans local x in [0, 1].
    length : float
        The box's long side in the frame's units: 1 where the box gives the frame (to
        rounding), less where the ring's diameter does.
    """

    frame: Frame
    length: float


def oriented_box(ring: np.ndarray) -> OrientedBox:
    """Grid frame from the oriented (minimum-area) bounding box of a closed ring; for a box
    more than half as wide as it is long, the ring's diameter (its two farthest points) gives
    the long axis instead.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Outline vertices in a normalised frame.

    Returns
    -------
    OrientedBox
        The frame: local +x along the box's long side, the ring spanning local x in [0, 1] and
        y from 0; and the box's long side in it.

    Examples
    --------
    A 2 x 0.5 rectangle turned by 45 degrees, first corner at the origin:

    >>> ring = np.array([[0.0, 0.0], [2.0, 2.0], [1.5, 2.5], [-0.5, 0.5]]) / np.sqrt(2)
    >>> frame = oriented_box(ring).frame
    >>> round(frame.angle_deg, 6), round(frame.scale, 6), frame.to_local(ring[2]).round(6).tolist()
    (45.0, 2.0, [1.0, 0.25])

    A square's diameter, its diagonal, gives the frame; its box is the square itself:

    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> box = oriented_box(square)
    >>> round(abs(box.frame.angle_deg), 6), round(box.frame.scale**2, 6), round(box.length**2, 6)
    (45.0, 2.0, 0.5)
    """
    sides = _box_sides(ring)
    lengths = np.hypot(sides[:, 0], sides[:, 1])
    long_side = sides[np.argmax(lengths)]
    if lengths.min() > _SQUAT * lengths.max():
        # A box this square may lie across the chord (a teardrop's does), and the ridge,
        # found column by column, would run diagonally: the diameter is the chord there.
        long_side = _diameter(ring)
    axes = _rotation(long_side)
    local = ring @ axes.T
    lo, hi = bounds(local)
    extent = float(hi[0] - lo[0])
    return OrientedBox(frame=Frame(origin=lo @ axes, axes=axes, scale=extent),
                       length=float(lengths.max()) / extent)


def chord_frame(leading_edge: np.ndarray, trailing_edge: np.ndarray) -> Frame:
    """Frame with the leading edge at (0, 0) and the trailing edge at (1, 0).

    Examples
    --------
    >>> frame = chord_frame(np.array([1.0, 1.0]), np.array([1.0, 3.0]))
    >>> frame.angle_deg, frame.scale, frame.to_local(np.array([1.0, 2.0])).tolist()
    (90.0, 2.0, [0.5, 0.0])
    """
    chord = trailing_edge - leading_edge
    return Frame(origin=leading_edge, axes=_rotation(chord), scale=float(np.hypot(*chord)))

