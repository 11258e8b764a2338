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
from scipy.spatial import Delaunay, QhullError

__all__ = ["GAP_RATIO", "closed_loops", "separate_bodies"]

GAP_RATIO = 1.5
"""A gap between bodies is this many times longer than the spacing of the points at both its
ends: the spacing of one outline grows by less from one step to the next (cosine spacing by
a factor 3 at most, at its first steps, where the steps beside are short on both sides)."""
_SAME = 1e-12
"""Points closer than this share of the points' extent are one."""
_CLOSED = 0.3
"""A body's loop closes: the ends of its tree's longest path are nearer each other than this
share of its extent (an open arc's are at its two ends)."""


def separate_bodies(points: np.ndarray, min_points: int = 10) -> list[np.ndarray]:
    """The bodies that ``points`` fall into, as index arrays (each increasing, so that a
    body's points keep the order they came in), front-most first (by their smallest x).

    Parameters
    ----------
    points : ndarray, shape (n, 2)
    min_points : int
        Fewest points a body holds.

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
    extent = float(np.ptp(points, axis=0).max()) if n else 0.0
    if n < 2 * min_points or not extent > 0:
        return whole
    _, first, back = np.unique(np.round(points / (_SAME * extent)), axis=0,
                               return_index=True, return_inverse=True)
    tree = _Tree(points[first])
    if tree.size < 2 * min_points:
        return whole
    labels = tree.bodies(np.bincount(back.ravel(), minlength=tree.size), min_points)
    labels = labels[back.ravel()]
    if labels.max() == 0:
        return whole
    bodies = [np.flatnonzero(labels == label) for label in range(labels.max() + 1)]
    return sorted(bodies, key=lambda body: float(points[body, 0].min()))


class _Tree:
    """The minimum spanning tree of distinct points, over their Delaunay edges."""

    def __init__(self, points: np.ndarray) -> None:
        self.points, self.size = points, len(points)
        try:
            simplices = Delaunay(points).simplices
        except QhullError:  # all on one line: one body, nothing to cut
            self.start = self.end = np.zeros(0, dtype=int)
            self.length = np.zeros(0)
            return
        edges = np.unique(np.sort(np.concatenate([simplices[:, [0, 1]], simplices[:, [1, 2]],
                                                  simplices[:, [0, 2]]]), axis=1), axis=0)
        lengths = np.hypot(*(points[edges[:, 0]] - points[edges[:, 1]]).T)
        tree = minimum_spanning_tree(coo_matrix((lengths, (edges[:, 0], edges[:, 1])),
                                                shape=(self.size, self.size))).tocoo()
        self.start, self.end, self.length = tree.row, tree.col, tree.data

    def gaps(self) -> np.ndarray:
        """Each tree edge's length over the longest other tree edge at either of its ends
        (0 where it has none)."""
        longest, second = np.zeros(self.size), np.zeros(self.size)
        for k in np.argsort(-self.length, kind="stable"):
            for point in (self.start[k], self.end[k]):
                if longest[point] == 0.0:
                    longest[point] = self.length[k]
                elif second[point] == 0.0:
                    second[point] = self.length[k]

        def others(point: np.ndarray) -> np.ndarray:
            return np.where(self.length >= longest[point], second[point], longest[point])

        beside = np.maximum(others(self.start), others(self.end))
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(beside > 0, self.length / beside, 0.0)

    def bodies(self, weight: np.ndarray, min_points: int) -> np.ndarray:
        """A body label per point: the tree cut at its gaps, each piece a closed loop of
        ``min_points`` points (by ``weight``, the points each distinct point stands for)
        or joined again to a neighbour across its weakest gap, another such piece first."""
        ratio = self.gaps()
        cut = ratio > GAP_RATIO
        while True:
            labels = self._labels(~cut)
            bad = np.array([not self._is_body(labels == label, weight, min_points)
                            for label in range(labels.max() + 1)])
            if not bad.any() or len(bad) == 1:
                return labels if not bad.any() else np.zeros(self.size, dtype=int)
            pieces = labels[self.start], labels[self.end]
            for label in np.flatnonzero(bad):
                touching = cut & ((pieces[0] == label) | (pieces[1] == label))
                other = np.where(pieces[0] == label, pieces[1], pieces[0])
                # Two open arcs of one loop are joined before an arc and a body.
                rank = np.where(touching, ratio - np.where(bad[other], np.inf, 0.0), np.inf)
                cut[int(np.argmin(rank))] = False  # each piece has a cut edge: the tree is one

    def _labels(self, kept: np.ndarray) -> np.ndarray:
        graph = coo_matrix((np.ones(int(kept.sum())), (self.start[kept], self.end[kept])),
                           shape=(self.size, self.size))
        return connected_components(graph, directed=False)[1]

    def _is_body(self, members: np.ndarray, weight: np.ndarray, min_points: int) -> bool:
        """Whether the tree's piece over ``members`` is a body: enough points, and closed
        (the ends of its longest path, where a loop's tree leaves out its longest step, lie
        close beside each other, not at the two ends of an arc)."""
        if weight[members].sum() < min_points:
            return False
        inside = members[self.start] & members[self.end]
        index = np.flatnonzero(members)
        local = np.full(self.size, -1)
        local[index] = np.arange(len(index))
        graph = coo_matrix((self.length[inside], (local[self.start[inside]],
                                                  local[self.end[inside]])),
                           shape=(len(index), len(index)))
        far = int(np.argmax(dijkstra(graph, directed=False, indices=0)))
        other = int(np.argmax(dijkstra(graph, directed=False, indices=far)))
        points = self.points[index]
        extent = float(np.ptp(points, axis=0).max())
        return bool(np.hypot(*(points[far] - points[other])) <= _CLOSED * extent)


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
