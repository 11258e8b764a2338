"""Tests for camberline.chain: the longest path through the largest 8-connected part of a mask."""

from __future__ import annotations

import numpy as np

from camberline.chain import longest_chain

# A main line advancing one column per step (so it never touches itself): a diagonal run,
# a curve (rising then falling) and a straight run.
MOVES = [1] * 8 + [0] * 3 + [-1] * 6 + [0] * 2 + [1] * 4 + [1] * 5 + [0] * 10
START = (3, 2)


def main_line() -> np.ndarray:
    """Cells (row, col) of the main line, in order."""
    rows = START[0] + np.concatenate([[0], np.cumsum(MOVES)])
    cols = START[1] + np.arange(len(MOVES) + 1)
    return np.column_stack([rows, cols])


def paint(shape: tuple[int, int], *cell_lists: np.ndarray) -> np.ndarray:
    mask = np.zeros(shape, dtype=bool)
    for cells in cell_lists:
        mask[cells[:, 0], cells[:, 1]] = True
    return mask


def as_cells(rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    return np.column_stack([rows, cols])


def assert_is_main_line(rows: np.ndarray, cols: np.ndarray, step: np.ndarray,
                        line: np.ndarray) -> None:
    got = as_cells(rows, cols)
    if not np.array_equal(got[0], line[0]):  # either end may come first
        line = line[::-1]
    np.testing.assert_array_equal(got, line)
    np.testing.assert_array_equal(step, np.arange(len(line)))


def test_main_line_alone() -> None:
    line = main_line()
    rows, cols, step = longest_chain(paint((30, 50), line))
    assert_is_main_line(rows, cols, step, line)
    # Consecutive cells are 8-neighbours.
    assert np.all(np.max(np.abs(np.diff(as_cells(rows, cols), axis=0)), axis=1) == 1)


def test_fork_and_blob_are_dropped() -> None:
    """A 3-cell fork leaving the diagonal run perpendicularly (it touches the line at one
    cell only) and a separate 2 x 3 blob: the chain is the main line, in order."""
    line = main_line()
    junction = line[4]  # on the first diagonal run: (7, 6)
    fork = junction + np.array([[-1, 1], [-2, 2], [-3, 3]])
    blob = np.array([[25, 40], [25, 41], [25, 42], [26, 40], [26, 41], [26, 42]])
    mask = paint((30, 50), line, fork, blob)
    rows, cols, step = longest_chain(mask)
    assert_is_main_line(rows, cols, step, line)
    got = {tuple(c) for c in as_cells(rows, cols)}
    assert not got & {tuple(c) for c in fork}
    assert not got & {tuple(c) for c in blob}


def test_fork_on_straight_run_keeps_only_its_root() -> None:
    """A fork leaving a straight run: its first cell touches three line cells, so it lies on
    an equally short path and shares the step of the cell it stands on (documented: cells
    side by side share a step); the rest of the fork is dropped, the steps never fall."""
    line = main_line()
    junction = line[-5]  # on the final straight run
    fork = junction + np.array([[1, 0], [2, 0], [3, 0], [4, 1]])
    rows, cols, step = longest_chain(paint((30, 50), line, fork))
    got = as_cells(rows, cols)
    cells = {tuple(c) for c in got}
    assert {tuple(c) for c in line} <= cells
    assert cells - {tuple(c) for c in line} == {tuple(fork[0])}
    assert np.all(np.diff(step) >= 0)
    assert step.max() == len(line) - 1  # still the main line's length
    root_step = step[np.all(got == fork[0], axis=1)][0]
    junction_step = step[np.all(got == junction, axis=1)][0]
    assert root_step == junction_step


def test_two_cell_wide_band_shares_steps() -> None:
    """A band two rows tall, columns 1..12: the path runs from a corner at one end to a
    corner at the other (11 king steps); both cells of every column in between lie on a
    shortest path and share its step, the end columns contribute only their corner."""
    mask = np.zeros((6, 14), dtype=bool)
    mask[2:4, 1:13] = True
    rows, cols, step = longest_chain(mask)
    np.testing.assert_array_equal(np.bincount(step), [1] + [2] * 10 + [1])
    assert len(rows) == 22
    # Step k is the column k away from the first end, columns in order.
    start = cols[0]
    np.testing.assert_array_equal(np.abs(cols - start), step)
    assert {start, cols[-1]} == {1, 12}
    assert set(rows.tolist()) == {2, 3}


def test_largest_component_wins() -> None:
    """Two separate lines: the longer one (more cells) is returned."""
    mask = np.zeros((10, 30), dtype=bool)
    mask[2, 3:25] = True  # 22 cells
    mask[7, 3:10] = True  # 7 cells
    rows, cols, step = longest_chain(mask)
    assert np.all(rows == 2)
    assert sorted(cols) == list(range(3, 25))
    np.testing.assert_array_equal(step, np.arange(22))


def test_empty_and_single_cell_masks() -> None:
    rows, cols, step = longest_chain(np.zeros((5, 5), dtype=bool))
    assert len(rows) == len(cols) == len(step) == 0
    one = np.zeros((5, 5), dtype=bool)
    one[3, 1] = True
    rows, cols, step = longest_chain(one)
    assert rows.tolist() == [3] and cols.tolist() == [1] and step.tolist() == [0]


def test_mask_touching_the_border() -> None:
    """Cells in the last row and column, and neighbours across the diagonal at the edges."""
    mask = np.zeros((4, 4), dtype=bool)
    mask[np.arange(4), np.arange(4)] = True  # the main diagonal, corner to corner
    rows, cols, step = longest_chain(mask)
    np.testing.assert_array_equal(np.sort(rows), np.arange(4))
    np.testing.assert_array_equal(rows, cols)
    assert abs(rows[0] - rows[-1]) == 3
    np.testing.assert_array_equal(step, np.arange(4))


def test_equally_large_components_the_first_cell_wins() -> None:
    """Two lines of eight cells: the one holding the first cell in row-major order is kept,
    the top one, whichever columns it takes."""
    for top, bottom in ((slice(4, 12), slice(0, 8)), (slice(0, 8), slice(4, 12))):
        mask = np.zeros((5, 12), dtype=bool)
        mask[0, top] = mask[4, bottom] = True
        rows, cols, _ = longest_chain(mask)
        assert set(rows.tolist()) == {0}
        assert sorted(cols.tolist()) == list(range(12))[top]
