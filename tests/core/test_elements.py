"""Multi-element sections: each element as a section of its own, the configuration's angles,
gaps and overlaps, from separate arrays, one multi-block .dat file or one cloud; and the
single-section pipeline refusing several bodies."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import shapely

import camberline
from camberline.bodies import separate_bodies
from support import shapes
from support.configurations import SLAT_MAIN_FLAP, as_dat, outline, slat_main_flap
from support.truth import SAMPLE

NAMES = [element.name for element in SLAT_MAIN_FLAP]
CHORD = 2e-3  # share of each chord
LEADING_EDGE = 3e-3  # share of each chord
CAMBER = 1e-3  # chords
ANGLE = 0.1  # degrees
GAP = 1e-4  # main chords


def sources(n: int) -> dict[str, object]:
    """The configuration as every kind of input: the arrays in another order, .dat files
    with a block per element, closed loops one after the other, a shuffled cloud."""
    outlines = slat_main_flap(n)
    return {
        "arrays": [outlines[2], outlines[0], outlines[1]],
        "dat": as_dat(outlines, NAMES),
        "dat, blank lines": as_dat(outlines, NAMES, separator="blank"),
        "dat, mses": as_dat(outlines, NAMES, separator="mses"),
        "loops": np.vstack(outlines),
        "cloud": np.random.default_rng(24).permutation(np.vstack(outlines)),
    }


def true_gaps() -> tuple[np.ndarray, np.ndarray]:
    """Each gap and overlap from the analytic elements, densely sampled."""
    dense = [shapely.LinearRing(outline(element, 20001)) for element in SLAT_MAIN_FLAP]
    along = np.array([1.0, 0.0])  # the main element's chord
    gaps, overlaps = [], []
    for k in range(len(SLAT_MAIN_FLAP) - 1):
        trailing = SLAT_MAIN_FLAP[k].trailing_edge
        gaps.append(dense[k + 1].distance(shapely.Point(trailing)))
        overlaps.append(float((trailing - np.asarray(SLAT_MAIN_FLAP[k + 1].leading_edge))
                              @ along))
    return np.array(gaps), np.array(overlaps)


@pytest.mark.parametrize("n", [160, 300])
@pytest.mark.parametrize("kind", list(sources(160)))
def test_slat_main_flap(kind: str, n: int) -> None:
    """Slat, main element and flap (chords 0.15, 1, 0.3; turned +30, 0, -30 degrees),
    however they are sent: each chord within 0.2 %, leading edge within 0.3 % of its chord,
    max camber within 1e-3, angle within 0.1 degree; the gaps and overlaps within 1e-4."""
    found = camberline.extract_elements(sources(n)[kind])
    assert len(found.elements) == 3
    assert found.main == 1
    worst = np.zeros(4)
    for element, truth in zip(found.elements, SLAT_MAIN_FLAP, strict=True):
        errors = (abs(element.chord / truth.chord - 1.0),
                  np.hypot(*(element.leading_edge - truth.leading_edge)) / truth.chord,
                  abs(element.max_camber - truth.max_camber),
                  abs(element.angle_deg - truth.angle_deg))
        worst = np.maximum(worst, errors)
    angles = found.angle_deg - [truth.angle_deg for truth in SLAT_MAIN_FLAP]
    gaps, overlaps = true_gaps()
    print(f"{kind}, {n} points an element: chords within {worst[0]:.1e}, leading edges "
          f"{worst[1]:.1e} of their chords, max camber {worst[2]:.1e}, angles "
          f"{np.abs(angles).max():.1e} deg, gaps {np.abs(found.gap - gaps).max():.1e}")
    assert worst[0] <= CHORD and worst[1] <= LEADING_EDGE and worst[2] <= CAMBER
    assert np.abs(angles).max() <= ANGLE and worst[3] <= ANGLE
    assert found.gap == pytest.approx(gaps, abs=GAP)
    assert found.overlap == pytest.approx(overlaps, abs=GAP)
    assert np.hypot(*(found.gap_points[:, 1] - found.gap_points[:, 0]).T) == pytest.approx(
        found.gap)
    assert found.names == (tuple(NAMES) if kind == "dat" else ("", "", ""))


@pytest.mark.parametrize("kind", ["cloud", "loops"])
def test_one_section_never_merges_several_bodies(kind: str) -> None:
    """The configuration sent to the single-section pipeline is refused, the detail naming
    where it is read; before, the cloud was answered as one section with a chord of 1.53."""
    with pytest.raises(camberline.ContourError) as refusal:
        camberline.extract_camber(sources(160)[kind])
    assert refusal.value.code == "multiple_loops"
    assert "extract_elements" in refusal.value.message
    assert "/v1/camber/elements" in refusal.value.message


def test_points_thinned_across_both_surfaces_stay_one_section() -> None:
    """Three points dropped on each surface at the same station cut the spanning tree in
    two; in order, the pieces interleave along the path: one outline, once refused."""
    points = np.delete(camberline.naca("4412", 128), [12, 13, 14, 113, 114, 115], axis=0)
    result = camberline.extract_camber(points, outline="polygon")
    assert result.max_camber == pytest.approx(0.04, abs=1e-3)


@pytest.mark.parametrize("sigma", [2e-5, 5e-4])
def test_a_dense_scattered_cloud_is_one_body(sigma: float) -> None:
    """Measured points scattered about one section, 20,000 in no order: the spacing of the
    spanning tree varies with the scatter, and once cut such a section into a front and a
    back (whose ends lie a thickness apart) or split off the dense cluster at its tail."""
    rng = np.random.default_rng(0)
    points = camberline.naca("4412", 20000) + rng.normal(0.0, sigma, (20000, 2))
    assert len(separate_bodies(rng.permutation(points))) == 1


@pytest.mark.parametrize("code", ["23012", "2412"])
def test_a_scattered_cloud_cut_at_one_station_is_one_body(code: str) -> None:
    """2,000 points scattered by 5e-4, in no order, whose spanning tree has gaps by chance
    on both surfaces at 0.82 chord: they were refused as two bodies of 1,429 and 571 points,
    a C and a U whose ends face each other across a spacing or two."""
    rng = np.random.default_rng(101)
    points = camberline.naca(code, 2000) + rng.normal(0.0, 5e-4, (2000, 2))
    assert len(separate_bodies(rng.permutation(points))) == 1


@pytest.mark.parametrize("pair", [(0, 1), (1, 2)])
def test_two_elements_as_a_cloud_are_refused(pair: tuple[int, int]) -> None:
    outlines = slat_main_flap(160)
    cloud = np.random.default_rng(1).permutation(np.vstack([outlines[k] for k in pair]))
    with pytest.raises(camberline.ContourError, match="2 separate bodies"):
        camberline.extract_camber(cloud)


def test_two_ellipses_far_apart_are_two_bodies() -> None:
    """Two ellipses three chords apart were answered as one section of chord 4.2."""
    t = np.linspace(0.0, 2 * np.pi, 80, endpoint=False)
    ellipse = np.column_stack([0.5 + 0.5 * np.cos(t), 0.06 * np.sin(t)])
    both = np.vstack([ellipse, ellipse + np.array([4.0, 0.0])])
    for points in (both, np.random.default_rng(2).permutation(both)):
        with pytest.raises(camberline.ContourError, match="2 separate bodies"):
            camberline.extract_camber(points)
        found = camberline.extract_elements(points)
        assert [e.chord for e in found.elements] == pytest.approx([1.0, 1.0], abs=1e-5)
        assert found.gap[0] == pytest.approx(3.0, abs=1e-5)
        assert found.overlap[0] == pytest.approx(-3.0, abs=1e-5)


def test_a_multi_block_file_is_refused_by_read_dat() -> None:
    text = as_dat(slat_main_flap(100), NAMES, separator="mses")
    with pytest.raises(camberline.ContourError, match="3 blocks") as refusal:
        camberline.read_dat(text)
    assert refusal.value.code == "multiple_loops"


def test_a_refused_element_is_named() -> None:
    outlines = slat_main_flap(100)
    flap = outlines[2].copy()
    flap[flap[:, 0] > flap[:, 0].mean(), 1] *= -1.0  # its aft surfaces swapped: crossing
    text = as_dat([outlines[0], outlines[1], flap], NAMES)
    with pytest.raises(camberline.ContourError, match=r"^element 3 of 3 \(flap\): ") as refusal:
        camberline.extract_elements(text)
    assert refusal.value.code == "self_intersecting"


def test_one_section_is_one_element() -> None:
    found = camberline.extract_elements(camberline.naca("4412"))
    assert len(found.elements) == 1 and found.main == 0
    assert found.gap.shape == (0,) and found.gap_points.shape == (0, 2, 2)
    assert found.elements[0].max_camber == pytest.approx(0.04, abs=1e-3)


def test_a_result_travels_without_its_fields() -> None:
    found = camberline.extract_elements(slat_main_flap(100)).without_fields()
    copy = pickle.loads(pickle.dumps(found))
    assert all(element.fields is None for element in copy.elements)
    assert np.array_equal(copy.gap, found.gap) and dict(copy.timings_ms) == dict(
        found.timings_ms)


def test_read_dat_elements_keeps_one_file_one_element() -> None:
    """Every sample file, a Lednicer file (blank lines between its surfaces) included, is one
    element, its points those read_dat reads."""
    lednicer = ("NACA 0012\n   3.0   3.0\n\n0.0 0.0\n0.5 0.06\n1.0 0.0\n\n"
                "0.0 0.0\n0.5 -0.06\n1.0 0.0\n")
    (name, points), = camberline.read_dat_elements(lednicer)
    assert name == "NACA 0012" and np.array_equal(points, camberline.read_dat(lednicer))
    files = sorted(SAMPLE.glob("*.dat")) if SAMPLE.is_dir() else []
    for path in files:
        text = camberline.decode_text(path.read_bytes())
        (_, points), = camberline.read_dat_elements(text)
        assert np.array_equal(points, camberline.read_dat(text)), path.name


def test_read_dat_elements_names_the_bad_line() -> None:
    text = "slat\n0 0\n1 0\n1 1\n0 0\nmain\n0 0\n1 0 0 5\n1 1\n"
    with pytest.raises(camberline.ContourError, match="line 8: 4 numbers"):
        camberline.read_dat_elements(text)


def test_a_four_column_file_is_told_in_its_terms() -> None:
    """Every line of numbers holds four: not 'line 1 is not a coordinate line'."""
    text = "x y z w\n" + "".join(f"{x} {y} 0 1\n" for x, y in camberline.naca("0012", 40))
    with pytest.raises(camberline.ContourError, match="hold 4 numbers each") as refusal:
        camberline.read_dat(text)
    assert "two numbers a line" in refusal.value.message


def test_no_sample_section_falls_apart() -> None:
    """The 250 sample files (in order and shuffled), NACA sections of 12 to 1000 points,
    plates, wedges and lenses are one body each."""
    rng = np.random.default_rng(3)
    sections = [camberline.naca(code, n) for code in ("0006", "4412", "0060")
                for n in (12, 20, 40, 100, 400, 1000)]
    sections += [make(t, n) for t in (0.005, 0.05) for n in (20, 300)
                 for make in (shapes.round_plate, shapes.square_plate, shapes.double_wedge,
                              shapes.biconvex)]
    files = sorted(SAMPLE.glob("*.dat")) if SAMPLE.is_dir() else []
    sections += [camberline.read_dat(camberline.decode_text(path.read_bytes()))
                 for path in files]
    split = [k for k, points in enumerate(sections)
             for sent in (points, rng.permutation(points)) if len(separate_bodies(sent)) > 1]
    assert split == []


@pytest.mark.parametrize("n", [80, 160, 400])
def test_a_shuffled_figure_of_eight_is_refused(n: int) -> None:
    """A lemniscate's points, shuffled, were joined into an hourglass and answered 200 with
    no warning: its outline pinches to a few per cent of the thickness between two lobes,
    each with a medial axis of its own. In order it crosses itself."""
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    eight = np.column_stack([np.cos(t), 0.2 * np.sin(2 * t)])
    with pytest.raises(camberline.ContourError, match=r"pinch to|second medial axis") as refusal:
        camberline.extract_camber(np.random.default_rng(n).permutation(eight))
    assert refusal.value.code == "cloud_ambiguous"
    with pytest.raises(camberline.ContourError) as refusal:
        camberline.extract_camber(eight)
    assert refusal.value.code == "self_intersecting"


@pytest.mark.parametrize(("pair", "seeds"), [((0, 1), (0, 6, 9, 15, 18, 5, 25, 38, 39)),
                                            ((1, 2), (8, 11, 13, 21, 28))])
def test_sparse_scattered_elements_joined_into_one_are_refused(
        pair: tuple[int, int], seeds: tuple[int, ...]) -> None:
    """160 points an element scattered by 5e-4, shuffled together: on these seeds the slat and
    the main element, or the main element and the flap, were separated as one body and
    answered 200 as one section of 1.01-1.16 chords. The slat's tail on the main element's
    nose pinches the outline between a lobe a sixth as thick as the other (the waist), or
    the slat hangs on the nose ahead of the leading edge, which the camber line does not
    enter (the overhang); a flap joined beside the main element's trailing edge leaves its
    medial axis apart from the chain's (a stray ridge). Either way the cloud is refused, or
    its elements found."""
    outlines = slat_main_flap(160)
    for seed in seeds:
        rng = np.random.default_rng(seed)
        cloud = rng.permutation(np.vstack([outlines[k] for k in pair])
                                + rng.normal(0.0, 5e-4, (320, 2)))
        try:
            found = camberline.extract_elements(cloud)
        except camberline.ContourError as refusal:
            assert refusal.code == "cloud_ambiguous", (seed, refusal.message)
            continue
        assert [round(e.chord, 1) for e in found.elements] == [
            round(SLAT_MAIN_FLAP[k].chord, 1) for k in pair], seed
