"""A wing and a rotor blade whose section parameters are known at every span position.

Both come as stacked sections and as a closed triangle mesh lofted through the same sections
(neighbouring sections joined point to point, the ends closed by caps), so that a cut of the
mesh at a generating section gives that section back, and a cut between two gives their
blend, which the exact values here describe to far better than the tests' tolerances.

- :class:`Wing`: along +z, its sections in planes ``z = const`` drawn in (x, y) as an airfoil
  file is; NACA 4-digit sections blended from root to tip (camber and thickness), tapered,
  twisted, swept and with dihedral.
- :class:`RotorBlade`: about the z axis, its sections designed on cylinders ``r = const`` in
  the unrolled plane (axial position z, arc length ``r * theta``): circular-arc camber lines
  with known inlet and outlet metal angles, NACA thickness, stacked with lean and sweep.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from camberline.naca import cosine_spacing, naca_surfaces

__all__ = ["RotorBlade", "Wing", "loft"]


def _blend(root: np.ndarray, tip: np.ndarray, share: np.ndarray | float) -> np.ndarray:
    return root + (tip - root) * share


def _rotate(points: np.ndarray, angle_deg: float) -> np.ndarray:
    """Counter-clockwise rotation of 2D points."""
    c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
    return points @ np.array([[c, s], [-s, c]])


def _outline(upper: np.ndarray, lower: np.ndarray) -> np.ndarray:
    """Closed outline from surfaces sharing both ends (LE -> TE each): upper TE -> LE, then
    lower LE -> TE, each shared point listed once but the trailing edge, listed at both ends
    as an airfoil file lists a closed trailing edge."""
    return np.concatenate([upper[::-1], lower[1:]])


def loft(outlines: np.ndarray) -> trimesh.Trimesh:
    """Watertight mesh through stacked outlines with corresponding points.

    Parameters
    ----------
    outlines : ndarray, shape (k, 2m - 1, 3)
        Each as :func:`_outline` lays them out (m points per surface), root to tip.

    Returns
    -------
    trimesh.Trimesh
        Neighbouring outlines joined point to point, both ends capped by strips between the
        upper and lower surface points of each chord station, outward normals.
    """
    outlines = outlines[:, :-1]  # the trailing edge once
    k, n, _ = outlines.shape
    m = (n + 2) // 2
    ring = np.arange(n)
    row = (np.arange(k - 1) * n)[:, None]
    a, b = row + ring, row + np.roll(ring, -1)
    sides = np.concatenate([np.stack([a, b, b + n], axis=-1), np.stack([a, b + n, a + n], axis=-1)],
                           axis=1).reshape(-1, 3)
    station = np.arange(m)
    upper = m - 1 - station
    lower = np.where(station == m - 1, 0, m - 1 + station)
    strips = np.concatenate([np.column_stack([upper[:-1], upper[1:], lower[1:]]),
                             np.column_stack([upper[:-1], lower[1:], lower[:-1]])])
    strips = strips[(strips[:, 0] != strips[:, 1]) & (strips[:, 1] != strips[:, 2])
                    & (strips[:, 0] != strips[:, 2])]
    faces = np.concatenate([sides, strips, strips[:, ::-1] + (k - 1) * n])
    mesh = trimesh.Trimesh(outlines.reshape(-1, 3), faces, process=False)
    if mesh.volume < 0:
        mesh.invert()
    return mesh


@dataclass(frozen=True)
class Wing:
    """A wing along +z from its root (z = 0) to its tip (z = ``span``).

    Every quantity varies linearly with ``z / span``: the chord, the chord angle (the
    direction of leading -> trailing edge in the (x, y) view, counter-clockwise: the tip turns
    ``twist_deg`` nose down from the root's ``root_angle_deg``), and the section, blended
    point by point from the root's to the tip's NACA section (same camber position, so the
    blend's mean line is the NACA mean line of the blended maximum camber, at that position).
    Sections rotate about their quarter-chord point, which runs swept back (+x) by
    ``sweep_deg`` and rising (+y) by ``dihedral_deg``.
    """

    span: float = 5.0
    root_chord: float = 1.0
    tip_chord: float = 0.4
    root_code: str = "4415"
    tip_code: str = "2410"
    root_angle_deg: float = -2.0
    twist_deg: float = 10.0
    sweep_deg: float = 25.0
    dihedral_deg: float = 5.0
    n_chord: int = 121
    n_sections: int = 26

    def share(self, z: np.ndarray | float) -> np.ndarray:
        return np.asarray(z, dtype=float) / self.span

    def chord(self, z: np.ndarray | float) -> np.ndarray:
        return _blend(self.root_chord, self.tip_chord, self.share(z))

    def chord_angle_deg(self, z: np.ndarray | float) -> np.ndarray:
        return self.root_angle_deg + self.twist_deg * self.share(z)

    def max_camber(self, z: np.ndarray | float) -> np.ndarray:
        """Largest camber, fraction of the chord (the NACA mean line's)."""
        root, tip = (int(code[0]) / 100 for code in (self.root_code, self.tip_code))
        return _blend(root, tip, self.share(z))

    @property
    def max_camber_at(self) -> float:
        return int(self.root_code[1]) / 10

    def max_thickness(self, z: np.ndarray | float) -> np.ndarray:
        """Largest thickness normal to the mean line, fraction of the chord."""
        root, tip = (int(code[2:]) / 100 for code in (self.root_code, self.tip_code))
        return _blend(root, tip, self.share(z))

    def quarter_chord(self, z: float) -> np.ndarray:
        return np.array([0.25 * self.root_chord + z * np.tan(np.radians(self.sweep_deg)),
                         z * np.tan(np.radians(self.dihedral_deg)), z])

    def _place(self, z: float, local: np.ndarray) -> np.ndarray:
        """Section coordinates (fractions of chord, LE at 0) to 3D at span position z."""
        flat = _rotate((local - [0.25, 0.0]) * self.chord(z), self.chord_angle_deg(z))
        return np.column_stack([flat, np.zeros(len(flat))]) + self.quarter_chord(z)

    def surfaces(self, z: float, x: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Upper and lower surfaces at span position z, each (n, 3), leading -> trailing edge,
        at chord stations x (default ``n_chord`` cosine-spaced)."""
        x = cosine_spacing(self.n_chord) if x is None else x
        root, tip = (naca_surfaces(code, x) for code in (self.root_code, self.tip_code))
        share = self.share(z)
        return (self._place(z, _blend(root[0], tip[0], share)),
                self._place(z, _blend(root[1], tip[1], share)))

    def leading_edge(self, z: float) -> np.ndarray:
        return self._place(z, np.array([[0.0, 0.0]]))[0]

    def trailing_edge(self, z: float) -> np.ndarray:
        return self._place(z, np.array([[1.0, 0.0]]))[0]

    @property
    def section_z(self) -> np.ndarray:
        return np.linspace(0.0, self.span, self.n_sections)

    def sections(self) -> list[np.ndarray]:
        """The generating sections, root to tip, as closed outlines (n, 3): upper surface
        trailing -> leading edge, then lower surface back to the trailing edge."""
        return [_outline(*self.surfaces(z)) for z in self.section_z]

    def mesh(self) -> trimesh.Trimesh:
        return loft(np.array(self.sections()))


@dataclass(frozen=True)
class RotorBlade:
    """A rotor blade about the z axis, from ``hub`` to ``tip`` radius.

    In the unrolled plane of radius r (first coordinate: axial position z, second: arc length
    ``r * theta``, theta counter-clockwise from +x seen from +z), each section's camber line is
    a circular arc leaving the leading edge at the inlet metal angle and reaching the trailing
    edge at the outlet metal angle, both measured counter-clockwise from the axial direction;
    its chord is the mean of the two. Thickness is a NACA 4-digit distribution normal to the
    arc. Chord, metal angles and thickness vary linearly with radius; each section's camber
    midpoint is displaced axially by ``(r - hub) tan(sweep)`` and tangentially by
    ``(r - hub) tan(lean)``.
    """

    hub: float = 0.5
    tip: float = 1.0
    hub_chord: float = 0.25
    tip_chord: float = 0.18
    hub_inlet_deg: float = 40.0
    tip_inlet_deg: float = 55.0
    hub_outlet_deg: float = -25.0
    tip_outlet_deg: float = 5.0
    hub_thickness: str = "0012"
    tip_thickness: str = "0008"
    sweep_deg: float = 10.0
    lean_deg: float = 15.0
    n_chord: int = 121
    n_sections: int = 11

    def share(self, r: np.ndarray | float) -> np.ndarray:
        return (np.asarray(r, dtype=float) - self.hub) / (self.tip - self.hub)

    def chord(self, r: np.ndarray | float) -> np.ndarray:
        return _blend(self.hub_chord, self.tip_chord, self.share(r))

    def inlet_deg(self, r: np.ndarray | float) -> np.ndarray:
        return _blend(self.hub_inlet_deg, self.tip_inlet_deg, self.share(r))

    def outlet_deg(self, r: np.ndarray | float) -> np.ndarray:
        return _blend(self.hub_outlet_deg, self.tip_outlet_deg, self.share(r))

    def stagger_deg(self, r: np.ndarray | float) -> np.ndarray:
        return (self.inlet_deg(r) + self.outlet_deg(r)) / 2

    def camber_line(self, r: float, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points (n, 2) of the unrolled camber line at arc-length fractions s, and their
        direction angles (radians)."""
        inlet, outlet = np.radians(self.inlet_deg(r)), np.radians(self.outlet_deg(r))
        turn = outlet - inlet
        length = self.chord(r) * (turn / 2) / np.sin(turn / 2)
        angle = inlet + turn * s
        line = length / turn * np.column_stack([np.sin(angle) - np.sin(inlet),
                                                np.cos(inlet) - np.cos(angle)])
        middle = length / turn * np.array([np.sin(inlet + turn / 2) - np.sin(inlet),
                                           np.cos(inlet) - np.cos(inlet + turn / 2)])
        shift = (r - self.hub) * np.tan(np.radians([self.sweep_deg, self.lean_deg]))
        return line - middle + shift, angle

    def unrolled_surfaces(self, r: float) -> tuple[np.ndarray, np.ndarray]:
        """Left and right surfaces (n, 2) in the unrolled plane, leading -> trailing edge."""
        s = cosine_spacing(self.n_chord)
        line, angle = self.camber_line(r, s)
        half = _blend(naca_surfaces(self.hub_thickness, s)[0][:, 1],
                      naca_surfaces(self.tip_thickness, s)[0][:, 1], self.share(r))
        normal = np.column_stack([-np.sin(angle), np.cos(angle)]) * (half * self.chord(r))[:, None]
        return line + normal, line - normal

    def wrap(self, r: float, unrolled: np.ndarray) -> np.ndarray:
        """Unrolled points (axial, r theta) on the cylinder of radius r, in 3D."""
        theta = unrolled[:, 1] / r
        return np.column_stack([r * np.cos(theta), r * np.sin(theta), unrolled[:, 0]])

    @property
    def section_r(self) -> np.ndarray:
        return np.linspace(self.hub, self.tip, self.n_sections)

    def sections(self) -> list[np.ndarray]:
        """The generating sections, hub to tip, as closed outlines (n, 3) on their cylinders."""
        return [self.wrap(r, _outline(*self.unrolled_surfaces(r))) for r in self.section_r]

    def mesh(self) -> trimesh.Trimesh:
        return loft(np.array(self.sections()))
