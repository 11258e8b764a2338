"""Reading .dat files and validating outlines."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

import camberline
from camberline.contour import MIN_POINTS
from support.truth import DATA

SELIG = """NACA 0012 test
  1.0  0.0
  0.5  0.06
  0.0  0.0
  0.5 -0.06
  1.0  0.0
"""


def test_read_selig_with_header() -> None:
    points = camberline.read_dat(SELIG)
    assert points.shape == (5, 2)
    assert points[1].tolist() == [0.5, 0.06]


def test_read_lednicer_is_rewritten_in_selig_order() -> None:
    text = ("NACA 0012 LEDNICER\n3.  3.\n\n0.0 0.0\n0.5 0.06\n1.0 0.0\n\n"
            "0.0 0.0\n0.5 -0.06\n1.0 0.0\n")
    points = camberline.read_dat(text)
    assert points.tolist() == [[1.0, 0.0], [0.5, 0.06], [0.0, 0.0], [0.0, 0.0], [0.5, -0.06],
                               [1.0, 0.0]]


@pytest.mark.parametrize(
    "text",
    [
        "name\n1.0\t0.0\t\n0.5\t0.06\n0.0\t0.0\n",  # tabs, trailing tab
        "name\n1.0, 0.0\n0.5,0.06\n0.0 ,0.0\n",  # commas
        "name\n-2 3 -2.6 3.4\n1.0 0.0\n0.5 0.06\n0.0 0.0\n",  # ISES domain line
        "# comment\nname\n1.0 0.0\n! comment\n0.5 0.06\n\n0.0 0.0\nfooter text 1,5\nCL 0.3\n",
        "name\n1.0D+00 0.0d0\n5.0D-01 6.0D-02\n0.0 0.0\n",  # Fortran exponents
        "name\n1.0 0.0 7.5\n0.5 0.06 7.5\n0.0 0.0 7.5\n",  # constant z column
        "name\n1.0 7.5 0.0\n0.5 7.5 0.06\n0.0 7.5 0.0\n",  # constant y column: x, z kept
    ],
)
def test_read_messy_variants(text: str) -> None:
    assert camberline.read_dat(text).tolist() == [[1.0, 0.0], [0.5, 0.06], [0.0, 0.0]]


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("", "the text is empty"),
        ("just a name\nand words\n", "line 1"),
        ("name\n1.0 0.0\n0.5 0.06\nhere be text\n0.0 0.0\n", "line 4"),
        ("name\n1.0 0.0\n0.5 0.06 0.1 0.2\n0.0 0.0\n", "line 3"),
    ],
)
def test_read_errors_name_the_line(text: str, line: str) -> None:
    with pytest.raises(camberline.ContourError, match=line) as info:
        camberline.read_dat(text)
    assert info.value.code == "parse_error"


def test_read_three_varying_columns_is_an_error() -> None:
    with pytest.raises(camberline.ContourError, match="plane"):
        camberline.read_dat("n\n1 0 0\n0.5 0.06 0.1\n0 0 0.2\n")


@pytest.mark.parametrize("name", sorted(p.name for p in DATA.glob("*.dat")))
def test_read_fixture_files(name: str) -> None:
    points = camberline.read_dat((DATA / name).read_text())
    assert len(points) >= 30
    assert np.all(np.isfinite(points))
    # Selig files start and end at the trailing edge, the leading edge in between.
    assert points[0, 0] > 0.9 * points[:, 0].max()
    assert 0 < np.argmin(points[:, 0]) < len(points) - 1


def test_ises_line_and_exponents_in_a_real_file() -> None:
    points = camberline.read_dat((DATA / "tasopt-b.dat").read_text())
    assert points[0].tolist() == [1.0, 0.0004]
    assert len(points) == 160


def _square_cloud() -> np.ndarray:
    t = np.linspace(0, 1, 8, endpoint=False)
    return np.concatenate([np.c_[t, 0 * t], np.c_[1 + 0 * t, t], np.c_[1 - t, 1 + 0 * t],
                           np.c_[0 * t, 1 - t]])


@pytest.mark.parametrize(
    ("points", "code"),
    [
        (np.zeros((0, 2)), "too_few_points"),
        (np.zeros((2, 2)), "too_few_points"),
        (np.ones((5, 3)), "parse_error"),
        (np.array([[0.0, 0.0]] * 20), "zero_area"),
        (np.c_[np.linspace(0, 1, 20), np.linspace(0, 2, 20)], "zero_area"),
        (np.where(np.arange(40)[:, None] == 3, np.nan, camberline.naca("0012", 40)), "non_finite"),
        (np.where(np.arange(40)[:, None] == 3, np.inf, camberline.naca("0012", 40)), "non_finite"),
    ],
)
def test_invalid_outlines(points: np.ndarray, code: str) -> None:
    with pytest.raises(camberline.ContourError) as info:
        camberline.prepare_contour(points)
    assert info.value.code == code


def test_bow_tie_is_self_intersecting() -> None:
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False) + 0.3  # start off the crossing
    figure_eight = np.c_[np.sin(t), np.sin(t) * np.cos(t)]
    with pytest.raises(camberline.ContourError) as info:
        camberline.prepare_contour(figure_eight)
    assert info.value.code == "self_intersecting"


def test_self_touching_outline() -> None:
    square = _square_cloud()
    touching = np.insert(square, 20, [0.5, 0.0], axis=0)  # revisits a vertex mid-way
    with pytest.raises(camberline.ContourError) as info:
        camberline.prepare_contour(touching)
    assert info.value.code == "self_intersecting"


@pytest.mark.parametrize(("code", "n"), [("0004", 400), ("0006", 400), ("0009", 800)])
def test_a_sharp_edge_printed_onto_one_point_is_answered(code: str, n: int) -> None:
    """A thin section's last stations printed to 5 decimals round onto one point on both
    surfaces (on y = 0, 6e-5 before the trailing edge): a zero-width spike, its polygon
    self-touching, not a crossing. Answered: the trailing edge at (1, 0), the line on the
    chord to the digits' step."""
    points = camberline.naca(code, n).round(5)
    assert not shapely.Polygon(points).is_valid
    result = camberline.extract_camber(points)
    assert np.abs(result.trailing_edge - [1.0, 0.0]).max() <= 1e-5
    assert abs(result.max_camber) <= 2e-5
    # A design file still: no more scatter than its digits make (a fit where they round
    # points within a few steps of each other, NACA 0009's from 800 points).
    assert result.noise <= 1e-5


def test_two_loops() -> None:
    first = camberline.naca("0012", 40)
    second = first + np.array([2.0, 0.0])
    with pytest.raises(camberline.ContourError) as info:
        camberline.prepare_contour(np.concatenate([first, second]))
    assert info.value.code == "multiple_loops"


def test_ordered_outline_is_counter_clockwise_and_open_gap_detected() -> None:
    points = camberline.naca("2412", 60, closed_te=False)
    contour = camberline.prepare_contour(points[::-1])
    x, y = contour.ring.T
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0
    assert contour.kind == "ordered" and contour.open_gap
    assert contour.frame.to_input(contour.ring) == pytest.approx(points, abs=1e-15)
    assert len(contour.ring) == 60


def test_closed_outline_drops_its_closing_copy() -> None:
    points = camberline.naca("2412", 60)  # closed: first and last points coincide
    contour = camberline.prepare_contour(points)
    assert not contour.open_gap
    assert len(contour.ring) == 59 >= MIN_POINTS


@pytest.mark.parametrize("n", [80, 20000])
def test_shuffled_points_are_read_as_a_cloud_and_reordered(n: int) -> None:
    """The outline's own order comes back, 20,000 points too: Qhull leaves two of those out
    of its triangulation (within its precision of a vertex, 2.5e-8 of the chord from it),
    and they are put back beside their vertices."""
    points = camberline.naca("4412", n)[:-1]
    shuffled = points[np.random.default_rng(0).permutation(len(points))]
    contour = camberline.prepare_contour(shuffled)
    assert contour.kind == "point_cloud"
    ring = contour.frame.to_input(contour.ring)
    # Same cyclic sequence as the outline, up to start and direction.
    start = int(np.argmin(np.hypot(*(ring - points[0]).T)))
    rolled = np.roll(ring, -start, axis=0)
    if np.hypot(*(rolled[1] - points[1])) > 1e-12:
        rolled = np.roll(rolled[::-1], 1, axis=0)
    assert rolled == pytest.approx(points, abs=1e-12)


NACA_LINES = [(1.0, 0.0013), (0.5, 0.0529), (0.0, 0.0), (0.5, -0.0529), (1.0, -0.0013)]


def _dat(lines: list[str]) -> str:
    return "NACA 0012 (coarse)\n" + "\n".join(lines) + "\n"


@pytest.mark.parametrize("minus", ["\u2212", "\u2013", "\u2014", "\u2012", "\u2010", "\uff0d"])
def test_unicode_minus_signs_and_dashes_are_minus(minus: str) -> None:
    """Text copied from a PDF writes the lower surface with a minus sign or a dash: it is
    read, not dropped as a footer (which left the upper surface alone)."""
    lines = [f"{x}\u00a0\u00a0{y}".replace("-", minus) for x, y in NACA_LINES]  # NBSP too
    assert camberline.read_dat(_dat(lines)).tolist() == [list(p) for p in NACA_LINES]


def test_decimal_commas_on_one_side() -> None:
    lines = [f"{x} {y}" for x, y in NACA_LINES[:3]]
    lines += [f"{x} {y}".replace(".", ",") for x, y in NACA_LINES[3:]]
    assert camberline.read_dat(_dat(lines)).tolist() == [list(p) for p in NACA_LINES]


@pytest.mark.parametrize("encoding", ["utf-8-sig", "utf-16", "utf-16-be", "utf-32",
                                      "utf-32-be", "cp1252"])
def test_decode_text_reads_byte_order_marks(encoding: str) -> None:
    text = _dat([f"{x}\u00a0{y}".replace("-", "\u2013") for x, y in NACA_LINES])
    data = text.encode(encoding)
    if encoding.endswith("-be"):  # the codec writes no mark of its own
        data = ("\ufeff" + text).encode(encoding)
    decoded = camberline.decode_text(data)
    assert decoded == text
    assert camberline.read_dat(decoded).tolist() == [list(p) for p in NACA_LINES]


def test_decode_text_keeps_undecodable_bytes_visible() -> None:
    """A byte that no encoding tried defines becomes U+FFFD: its line is named, not lost."""
    data = _dat([f"{x} {y}" for x, y in NACA_LINES]).encode().replace(b"0.0529", b"0.0\x81529")
    with pytest.raises(camberline.ContourError, match="line 3") as info:
        camberline.read_dat(camberline.decode_text(data))
    assert info.value.code == "parse_error"


def test_lednicer_counts_must_match_the_lines_that_follow() -> None:
    text = ("NACA 0012 LEDNICER\n3.  4.\n\n0.0 0.0\n0.5 0.06\n1.0 0.0\n\n"
            "0.0 0.0\n0.5 -0.06\n1.0 0.0\n")
    with pytest.raises(camberline.ContourError, match=r"line 2: Lednicer counts 3 \+ 4") as info:
        camberline.read_dat(text)
    assert info.value.code == "parse_error"
    # Whole numbers that are coordinates (an outline in millimetres) are a point, not counts.
    millimetres = "mm\n100 2\n50 6\n0 0\n50 -6\n100 -2\n"
    assert camberline.read_dat(millimetres)[0].tolist() == [100.0, 2.0]


@pytest.mark.parametrize(
    ("footer", "line"),
    [("0.25 0.03 0.01 0.2", "line 7"), ("0.5", "line 7"),
     ("0.5 0.0529\nCL 0.3\n1 2 3 4", "line 9")],
)
def test_numbers_after_the_coordinates_are_never_dropped(footer: str, line: str) -> None:
    text = _dat([f"{x} {y}" for x, y in NACA_LINES]) + footer + "\n"
    with pytest.raises(camberline.ContourError, match=line) as info:
        camberline.read_dat(text)
    assert info.value.code == "parse_error"


def test_text_footers_with_numbers_in_them_are_footers() -> None:
    footers = ["0.00000     0.00102 -> 0.00001     0.00102", "28/12/2005", "Re 100000",
               "Profildicke(d): 8,05 %", "p= 8 alfa0= -4.8 Cm0= -0.12"]
    text = _dat([f"{x} {y}" for x, y in NACA_LINES]) + "\n".join(footers) + "\n"
    assert len(camberline.read_dat(text)) == len(NACA_LINES)
