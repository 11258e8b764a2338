"""Several bodies in one set of points: where a gap between them stands out of the spacing.

A section's points are spaced along its outline, closely where it bends and sparsely where
it is straight, but never with a sudden stretch far longer than the spacing on both sides of
it; the points of two bodies are joined only across the gap between them. The bodies are
found on the minimum spanning tree of the points (the Delaunay triangulation's edges): an
edge of the tree that is :data:`GAP_RATIO` times longer than every other tree edge at both
its ends is a gap, and the trees left are the bodies. An outline given in order is a path
through its points, whose longest step is no gap on a closed loop (the tree leaves it out);
two or more such gaps on one loop would cut it into open arcs, which is why a body must also
hold :data:`camberline.contour.MIN_POINTS` points at least.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra, minimum_spanning_tree
from scipy.spatial import Delaunay, QhullError, cKDTree

from .polyline import extent

__all__ = ["GAP_RATIO", "NEAREST", "closed_loops", "nearest_neighbours", "renumbered",
           "separate_bodies", "triangulate"]

GAP_RATIO = 1.5
"""A gap between bodies is this many times longer than the spacing of the points at both its
ends: the spacing of one outline grows by less from one step to the next (cosine spacing by
a factor 3 at most, at its first steps, where the steps beside are short on both sides)."""
_SAME = 1e-12
"""Points closer than this share of the points' extent are one."""
_CLOSED = 0.3
"""A body's loop closes: the ends of its tree's longest path are nearer each other than this
share of its extent (an open arc's are at its two ends)..."""
_CLOSED_EDGES = 100.0
"""... and than this many of its long tree edges (:data:`_LONG_EDGE`): a section cut across
at one station is a U whose ends are its thickness apart (a UIUC sample file's ends are
50 such edges apart at most)."""
_FACING = 4.0
"""A piece whose two ends each face one same other piece across less than their distance
apart over this is an arc of a loop that goes on through the other: scattered points whose
spanning tree has gaps by chance on both surfaces at one station."""
NEAREST = 16
"""A cloud's points nearest each (itself among them) that it is read against: their spacing
is the spacing about it (:meth:`_Tree._around`), their line the line through it
(:func:`camberline.measured.order_cloud`); queried once for both
(:func:`nearest_neighbours`)."""
_LONG_EDGE = 0.9
"""The quantile of a piece's tree edges that measures its spacing where it is sparse."""


def separate_bodies(points: np.ndarray, min_points: int = 10,
                    triangulation: Delaunay | None = None,
                    nearest: np.ndarray | None = None) -> list[np.ndarray]:
    """The bodies that ``points`` fall into, as index arrays (each increasing, so that a
    body's points keep the order they came in), front-most first (by their smallest x).

    Parameters
    ----------
    points : ndarray, shape (n, 2)
    min_points : int
        Fewest points a body holds.
    triangulation : scipy.spatial.Delaunay, optional
        The points' own (:func:`triangulate`), where the caller has made one: used unless
        two of the points coincide.
    nearest : ndarray of int, shape (n, k), optional
        The points' own nearest points (:func:`nearest_neighbours`' indices), where the caller
        has them: used likewise.

    Returns
    -------
    list of ndarray of int
        One array of all the indices when the points make one body.

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 40, endpoint=False)
    >>> ellipse = np.column_stack([0.5 + 0.5 * np.cos(t), 0.06 * np.sin(t)])
    >>> points = np.random.default_rng(0).permutation(np.vstack([ellipse, ellipse + [1.2, 0]]))
    >>> [len(body) for body in separate_bodies(points)]
    [40, 40]
    >>> len(separate_bodies(ellipse))
    1
    """
    points = np.asarray(points, dtype=float)
    n = len(points)
    whole = [np.arange(n)]
    span = extent(points)
    if n < 2 * min_points or not span > 0:
        return whole
    _, first, back = np.unique(np.round(points / (_SAME * span)), axis=0,
                               return_index=True, return_inverse=True)
    back = back.ravel()
    distinct = points[first]
    if len(first) < n:
        triangulation = nearest = None
    elif nearest is not None:  # numbered as the points came, as the triangulation is
        nearest = renumbered(nearest, first)
    edges = _edges(triangulate(distinct), None) if triangulation is None else _edges(
        triangulation, back)
    tree = _Tree(distinct, edges, nearest)
    if tree.size < 2 * min_points:
        return whole
    labels = tree.bodies(np.bincount(back, minlength=tree.size), min_points)
    labels = labels[back]
    if labels.max() == 0:
        return whole
    bodies = [np.flatnonzero(labels == label) for label in range(labels.max() + 1)]
    return sorted(bodies, key=lambda body: float(points[body, 0].min()))


def nearest_neighbours(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distances to and indices of each point's :data:`NEAREST` nearest points (all of
    them if fewer), itself first, nearest first.

    Examples
    --------
    >>> distance, index = nearest_neighbours(np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]]))
    >>> index.tolist(), distance[2].tolist()
    ([[0, 1, 2], [1, 0, 2], [2, 1, 0]], [0.0, 2.0, 3.0])
    """
    count = min(NEAREST, len(points))
    distance, index = cKDTree(points).query(points, k=count)
    return distance.reshape(len(points), count), index.reshape(len(points), count)


def renumbered(index: np.ndarray, order: np.ndarray) -> np.ndarray:
    """The nearest points' indices (:func:`nearest_neighbours`) of ``points[order]``, from
    those of ``points``: ``order`` a permutation of them.

    Examples
    --------
    >>> points = np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]])
    >>> order = np.array([2, 0, 1])
    >>> renumbered(nearest_neighbours(points)[1], order).tolist()
    [[0, 2, 1], [1, 2, 0], [2, 1, 0]]
    >>> nearest_neighbours(points[order])[1].tolist()
    [[0, 2, 1], [1, 2, 0], [2, 1, 0]]
    """
    inverse = np.empty_like(order)
    inverse[order] = np.arange(len(order))
    return inverse[index[order]]


def triangulate(points: np.ndarray) -> Delaunay | None:
    """The points' Delaunay triangulation (Qhull's), None where they all lie on one line.

    Examples
    --------
    >>> triangulate(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])).simplices.shape
    (1, 3)
    >>> triangulate(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])) is None
    True
    """
    try:
        return Delaunay(points)
    except QhullError:
        return None


def _edges(triangulation: Delaunay | None, number: np.ndarray | None) -> np.ndarray:
    """The triangulation's edges, each once, as pairs of point numbers (``number``, each
    triangulated point's, else its own), shape (m, 2). Qhull leaves out the points it finds
    coplanar (within its precision of another, at a dense nose): each is joined to its
    nearest vertex."""
    if triangulation is None:
        return np.zeros((0, 2), dtype=np.int64)
    simplices, coplanar = triangulation.simplices, triangulation.coplanar
    pairs = np.concatenate([simplices[:, [0, 1]], simplices[:, [1, 2]], simplices[:, [0, 2]],
                            coplanar[:, [0, 2]]]).astype(np.int64)
    if number is not None:
        pairs = number[pairs]
    pairs.sort(axis=1)
    # Each edge once, by one number for its pair (rows' np.unique sorts records).
    size = int(pairs.max()) + 1
    return np.column_stack(np.divmod(np.unique(pairs[:, 0] * size + pairs[:, 1]), size))


class _Tree:
    """The minimum spanning tree of distinct points, over the candidate ``edges`` (their
    Delaunay triangulation's, :func:`_edges`; none where they all lie on one line)."""

    def __init__(self, points: np.ndarray, edges: np.ndarray,
                 nearest: np.ndarray | None = None) -> None:
        self.points, self.size, self._nearest = points, len(points), nearest
        if not len(edges):  # one body, nothing to cut
            self.start = self.end = np.zeros(0, dtype=int)
            self.length = np.zeros(0)
            self.edges, self.edge_length = edges, np.zeros(0)
            return
        lengths = np.hypot(*(points[edges[:, 0]] - points[edges[:, 1]]).T)
        tree = minimum_spanning_tree(coo_matrix((lengths, (edges[:, 0], edges[:, 1])),
                                                shape=(self.size, self.size))).tocoo()
        self.start, self.end, self.length = tree.row, tree.col, tree.data
        self.edges, self.edge_length = edges, lengths

    def gaps(self) -> np.ndarray:
        """Each tree edge's length over the longest other tree edge at either of its ends
        (0 where it has none)."""
        longest, second = self._longest(np.ones(len(self.length), dtype=bool), 2)

        def others(point: np.ndarray) -> np.ndarray:
            return np.where(self.length >= longest[point], second[point], longest[point])

        beside = np.maximum(others(self.start), others(self.end))
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(beside > 0, self.length / beside, 0.0)

    def spacing(self, cut: np.ndarray) -> np.ndarray:
        """Each triangulation edge's spacing: the longest tree edge other than a gap
        (``cut``) at either of its ends."""
        longest, = self._longest(~cut, 1)
        return np.maximum(longest[self.edges[:, 0]], longest[self.edges[:, 1]])

    def _longest(self, kept: np.ndarray, count: int) -> list[np.ndarray]:
        """The longest (then the second longest, ...) ``kept`` tree edge at each point."""
        ends = np.concatenate([self.start[kept], self.end[kept]])
        lengths = np.concatenate([self.length[kept], self.length[kept]])
        order = np.lexsort((-lengths, ends))
        ends, lengths = ends[order], lengths[order]
        first = np.flatnonzero(np.r_[True, ends[1:] != ends[:-1]])
        runs = np.r_[first[1:], len(ends)] - first
        found = []
        for rank in range(count):
            value, has = np.zeros(self.size), runs > rank
            value[ends[first[has]]] = lengths[first[has] + rank]
            found.append(value)
        return found

    def bodies(self, weight: np.ndarray, min_points: int) -> np.ndarray:
        """A body label per point: the tree cut at its gaps, each piece a closed loop of
        ``min_points`` points (by ``weight``, the points each distinct point stands for),
        no arc of a loop through another piece (:data:`_FACING`), or joined again to a
        neighbour across its weakest gap, another such piece first."""
        ratio = self.gaps()
        # A gap is one beside the spacing about both its ends too (a dense cluster of
        # scattered points at a sharp edge stands out of its own).
        around = self._around()
        cut = (ratio > GAP_RATIO) & (
            self.length > GAP_RATIO * np.maximum(around[self.start], around[self.end]))
        spacing = self.spacing(cut)
        while True:
            labels = self._labels(~cut)
            count = int(labels.max()) + 1
            if count == 1:
                return labels
            typical = self._typical(labels, count, ~cut)
            # A piece joined to another by an edge that is no gap (the tree passes round
            # it, as round every loop) is part of one body with it.
            sides = labels[self.edges]
            joined = self.edges[(sides[:, 0] != sides[:, 1]) & (
                self.edge_length <= GAP_RATIO * np.maximum(spacing, typical[sides].max(axis=1)))]
            joined = joined.ravel()
            ends = self._path_ends(labels, count, ~cut)
            bad = ((np.bincount(labels, weights=weight, minlength=count) < min_points)
                   | ~self._closed(labels, count, ~cut, ends)
                   | (np.bincount(labels[joined], minlength=count) > 0))
            if not bad.any():
                bad = self._arcs(labels, count, ends)
            if not bad.any():
                return labels
            # Every piece that is no body joins a neighbour at once, across its weakest cut.
            edges = np.flatnonzero(cut)
            here = np.concatenate([labels[self.start[edges]], labels[self.end[edges]]])
            there = np.concatenate([labels[self.end[edges]], labels[self.start[edges]]])
            edges = np.concatenate([edges, edges])
            keep = bad[here]
            here, there, edges = here[keep], there[keep], edges[keep]
            order = np.lexsort((ratio[edges], ~bad[there], here))
            first = order[np.r_[True, here[order][1:] != here[order][:-1]]]
            cut[edges[first]] = False

    def _around(self) -> np.ndarray:
        """The spacing about each point: the median of the longest tree edges at its
        :data:`NEAREST` nearest points."""
        longest, = self._longest(np.ones(len(self.length), dtype=bool), 1)
        nearest = (nearest_neighbours(self.points)[1] if self._nearest is None
                   else self._nearest)
        return np.median(longest[nearest], axis=1)

    def _typical(self, labels: np.ndarray, count: int, kept: np.ndarray, share: float = 0.5
                 ) -> np.ndarray:
        """The ``share`` quantile (by default the median) of the lengths of each piece's
        ``kept`` tree edges (0 for a single point)."""
        label = labels[self.start[kept]]
        order = np.lexsort((self.length[kept], label))
        runs = np.bincount(label, minlength=count)
        starts = np.r_[0, np.cumsum(runs)[:-1]]
        typical = np.zeros(count)
        has = runs > 0
        rank = np.floor(share * (runs[has] - 1)).astype(int)
        typical[has] = self.length[kept][order][starts[has] + rank]
        return typical

    def _labels(self, kept: np.ndarray) -> np.ndarray:
        graph = coo_matrix((np.ones(int(kept.sum())), (self.start[kept], self.end[kept])),
                           shape=(self.size, self.size))
        return connected_components(graph, directed=False)[1]

    def _path_ends(self, labels: np.ndarray, count: int, kept: np.ndarray) -> np.ndarray:
        """The two ends of each piece's longest path (``labels``, the ``kept`` edges), shape
        (2, count). Every piece at once: two sweeps of the forest from one point of each
        piece, then from the farthest point found."""
        graph = coo_matrix((self.length[kept], (self.start[kept], self.end[kept])),
                           shape=(self.size, self.size)).tocsr()
        order = np.argsort(labels, kind="stable")
        starts = np.searchsorted(labels[order], np.arange(count))
        sizes = np.diff(np.append(starts, len(order)))

        def farthest(sources: np.ndarray) -> np.ndarray:
            """Each piece's point farthest from its source, the first in number of ties."""
            reach = dijkstra(graph, directed=False, indices=sources, min_only=True)[order]
            at = np.flatnonzero(reach == np.repeat(np.maximum.reduceat(reach, starts), sizes))
            return order[at[np.searchsorted(at, starts)]]

        far = farthest(order[starts])
        return np.stack([far, farthest(far)])

    def _closed(self, labels: np.ndarray, count: int, kept: np.ndarray, ends: np.ndarray
                ) -> np.ndarray:
        """Whether each piece of the tree is closed: the ``ends`` of its longest path, where
        a loop's tree leaves out its longest step, lie close beside each other, not at the
        two ends of an arc."""
        order = np.argsort(labels, kind="stable")
        starts = np.searchsorted(labels[order], np.arange(count))
        grouped = self.points[order]
        spans = np.maximum(*(np.maximum.reduceat(grouped, starts) - np.minimum.reduceat(
            grouped, starts)).T)
        apart = np.hypot(*(self.points[ends[0]] - self.points[ends[1]]).T)
        long_edge = self._typical(labels, count, kept, _LONG_EDGE)
        return apart <= np.minimum(_CLOSED * spans, _CLOSED_EDGES * long_edge)

    def _arcs(self, labels: np.ndarray, count: int, ends: np.ndarray) -> np.ndarray:
        """Whether each piece is an arc (:data:`_FACING`): the larger of its ends' distances
        to another piece, the nearest such piece, against their distance apart."""
        facing = np.full((count, count), np.inf)
        for label in range(count):
            reach, _ = cKDTree(self.points[labels == label]).query(self.points[ends.T])
            facing[:, label] = reach.max(axis=1)
        np.fill_diagonal(facing, np.inf)
        apart = np.hypot(*(self.points[ends[0]] - self.points[ends[1]]).T)
        return _FACING * facing.min(axis=1) < apart


def closed_loops(path: np.ndarray, same: float) -> list[np.ndarray] | None:
    """An ordered path cut into the closed loops it is made of, each returning to its first
    point (within ``same``) before the next begins, as index arrays; None unless there are
    two loops at least, every point in one.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]])
    >>> [loop.tolist() for loop in closed_loops(np.vstack([square, square + 2]), 1e-12)]
    [[0, 1, 2, 3, 4], [5, 6, 7, 8, 9]]
    >>> closed_loops(square, 1e-12) is None
    True
    """
    loops, begin, n = [], 0, len(path)
    while begin < n:
        back = np.flatnonzero(np.hypot(*(path[begin + 2:] - path[begin]).T) <= same)
        if not len(back):
            return None
        end = begin + 2 + int(back[0])
        loops.append(np.arange(begin, end + 1))
        begin = end + 1
    return loops if len(loops) >= 2 else None
