"""Admission by cost: what a computation will take, estimated from its grid before any field
is computed on it, and the refusal of what would not finish within the time limit.

A section's work is its grid (cells, and for the heat equation the steps it takes) and its
outline points; :class:`CostModel` turns them into seconds, with coefficients measured by
``bench/cost.py`` on the 2-core reference machine::

    seconds = base + point * n + point_pair * n**2 + fmm_cell * cells
              + heat_cell_step * cells * across**2

``across`` is the grid's count of cells across the section's box: the explicit heat scheme
steps until the cell farthest from the outline warms up, a number of steps that grows as
that distance squared (in cells), and no cell is farther than ``across / 2``. The
refinement compares every camber station with every outline point, hence ``n**2`` for large
outlines. The coefficients are the model's 0.9-expectile fit: it over-estimates rather than
under-estimates, and :data:`SAFETY` covers the rest (the spread between sections, a machine
shared with the HTTP server and the other worker).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import astuple, dataclass

from camberline import RESOLUTION_RANGE, GridPlan, Method

__all__ = [
    "REFERENCE",
    "SAFETY",
    "Budget",
    "CostModel",
    "Work",
    "features",
    "largest_resolution",
    "refusal",
    "surface_refusal",
]

SAFETY = 3.0
"""Admitted work is estimated at no more than the time limit divided by this. On the
reference machine the model under-estimated single runs by up to 1.8 times (a section of
many outline points or at the edge of the caches), and two workers computing at once ran up
to 1.6 times slower each (the heat equation is bound by memory bandwidth)."""

_SPARE = 0.1


@dataclass(frozen=True)
class Work:
    """One computation as the cost model sees it."""

    method: Method
    points: int
    """Distinct outline points."""
    cells: int
    """Grid cells."""
    across: float
    """Cells across the section's oriented box."""

    @classmethod
    def of(cls, plan: GridPlan, method: Method) -> Work:
        """The work of ``plan`` computed by ``method``."""
        return cls(method=method, points=plan.points, cells=plan.cells, across=plan.across)


def features(work: Work) -> tuple[float, ...]:
    """The model's terms for ``work``, in the order of :class:`CostModel`'s coefficients.

    Examples
    --------
    >>> features(Work(Method.HEAT, points=100, cells=1000, across=10.0))
    (1.0, 100.0, 10000.0, 0.0, 100000.0)
    """
    fmm, heat = work.method is Method.FMM, work.method is Method.HEAT
    return (1.0, float(work.points), float(work.points) ** 2, work.cells * float(fmm),
            work.cells * work.across**2 * float(heat))


@dataclass(frozen=True)
class CostModel:
    """Seconds of one computation, as the dot product of its :func:`features` and these
    coefficients (seconds per unit of each term)."""

    base: float
    point: float
    point_pair: float
    fmm_cell: float
    heat_cell_step: float

    def seconds(self, work: Work) -> float:
        """Estimated wall time of ``work`` on one core.

        Examples
        --------
        >>> plan = GridPlan.of_box(thickness=0.12, resolution=2048, points=160)
        >>> round(REFERENCE.seconds(Work.of(plan, Method.HEAT)))
        19
        """
        return math.fsum(c * f for c, f in zip(astuple(self), features(work), strict=True))

    def scaled(self, factor: float) -> CostModel:
        """This model for a machine ``factor`` times slower."""
        return CostModel(*(factor * c for c in astuple(self)))


REFERENCE = CostModel(base=1e-2, point=1.6e-5, point_pair=7e-10, fmm_cell=5e-7,
                      heat_cell_step=6e-10)
"""Measured by ``bench/cost.py`` on the 2-core reference machine."""


@dataclass(frozen=True)
class Budget:
    """What one computation may take."""

    time_limit_s: float
    """The time limit of a computation."""
    cells: int
    """Grid cells at most: memory (a worker holds about 85 bytes per cell)."""

    @property
    def seconds(self) -> float:
        """Estimated seconds at most: the time limit over :data:`SAFETY`."""
        return self.time_limit_s / SAFETY


def _fits(plan: GridPlan, method: Method, budget: Budget, model: CostModel,
          spent_s: float) -> bool:
    return (plan.cells <= budget.cells
            and spent_s + model.seconds(Work.of(plan, method)) <= budget.seconds)


def largest_resolution(plan: GridPlan, method: Method, budget: Budget,
                       model: CostModel = REFERENCE, spent_s: float = 0.0) -> int | None:
    """The largest resolution, up to the plan's, at which this section fits ``budget``;
    None if not even the smallest does.

    Examples
    --------
    >>> budget = Budget(time_limit_s=10.0, cells=4_000_000)
    >>> largest_resolution(GridPlan.of_box(0.12, 2048, 160), Method.HEAT, budget)
    1320
    >>> largest_resolution(GridPlan.of_box(0.12, 4096, 160), Method.FMM, budget)
    4096
    """
    lo, hi = RESOLUTION_RANGE.lo, plan.resolution
    if not _fits(plan.at_resolution(lo), method, budget, model, spent_s):
        return None
    while lo < hi:  # the cost grows with the resolution: bisect for the last that fits
        middle = (lo + hi + 1) // 2
        if _fits(plan.at_resolution(middle), method, budget, model, spent_s):
            lo = middle
        else:
            hi = middle - 1
    return lo


def refusal(plan: GridPlan, method: Method, budget: Budget,
            model: CostModel = REFERENCE, spent_s: float = 0.0) -> str | None:
    """Why this computation is refused, naming what to lower; None to admit it.

    ``spent_s`` is what the computation has taken already (reading the outline).

    Examples
    --------
    >>> budget = Budget(time_limit_s=10.0, cells=4_000_000)
    >>> refusal(GridPlan.of_box(0.12, 1024, 160), Method.HEAT, budget) is None
    True
    >>> reason = refusal(GridPlan.of_box(0.12, 2048, 160), Method.HEAT, budget)
    >>> print(reason)  # doctest: +NORMALIZE_WHITESPACE
    the computation would take about 19 s (the heat equation on a grid of 519,915 cells),
    over the 3.3 s this service admits per section (1/3 of its 10 s time limit): ask for a
    resolution of at most 1286, or method fmm
    """
    work = Work.of(plan, method)
    seconds = spent_s + model.seconds(work)
    if plan.cells > budget.cells:
        problem = (f"the grid would have {plan.cells:,} cells, over the {budget.cells:,} this "
                   "service admits per section")
    elif seconds > budget.seconds:
        solver = "fast marching" if method is Method.FMM else "the heat equation"
        problem = (f"the computation would take about {seconds:.2g} s ({solver} on a grid of "
                   f"{plan.cells:,} cells), over the {budget.seconds:.2g} s this service "
                   f"admits per section (1/{SAFETY:g} of its {budget.time_limit_s:g} s time "
                   "limit)")
    else:
        return None
    # Named with a tenth of the budget to spare: asked again, a remedy is admitted although
    # the time the outline takes to read varies.
    spare_s = spent_s + _SPARE * budget.seconds
    remedies = []
    resolution = largest_resolution(plan, method, budget, model, spare_s)
    if resolution is not None:
        remedies.append(f"a resolution of at most {resolution}")
    if method is Method.HEAT and _fits(plan, Method.FMM, budget, model, spare_s):
        remedies.append("method fmm")
    if not remedies:
        remedies.append("fewer outline points")
    return f"{problem}: ask for {', or '.join(remedies)}"


def surface_refusal(plans: Sequence[GridPlan], method: Method, budget: Budget, lanes: int,
                    model: CostModel = REFERENCE, spent_s: float = 0.0) -> str | None:
    """Why a whole surface is refused, naming what to lower; None to admit it.

    Its stations' estimated work, spread over the ``lanes`` workers it holds, after the
    ``spent_s`` its cut took, must end within the time limit: each station is admitted as a
    section (:func:`refusal`), but many stations within a section's budget each can hold
    workers for minutes. (A sum of many estimates errs less than each: the whole time limit
    is the bound, not the share :data:`SAFETY` leaves a section.)

    Examples
    --------
    >>> budget = Budget(time_limit_s=10.0, cells=4_000_000)
    >>> plans = [GridPlan.of_box(0.12, 1024, 300)] * 20
    >>> surface_refusal(plans, Method.FMM, budget, lanes=1) is None
    True
    >>> print(surface_refusal(plans * 10, Method.FMM, budget, lanes=1))
    ... # doctest: +NORMALIZE_WHITESPACE
    the surface's 200 stations would take about 16.4 s on 1 worker, over the 10 s time limit
    of this service: ask for at most 109 stations, or a resolution of at most 677
    """
    def wall_s(each: Sequence[GridPlan]) -> float:
        work = math.fsum(model.seconds(Work.of(plan, method)) for plan in each)
        return spent_s + work / lanes

    seconds = wall_s(plans)
    if seconds <= budget.time_limit_s:
        return None
    # Named with a tenth of the limit to spare, as a section's remedies are.
    fits = (1.0 - _SPARE) * budget.time_limit_s
    remedies = []
    per_station = (seconds - spent_s) * lanes / len(plans)
    if (count := math.floor((fits - spent_s) * lanes / per_station)) >= 1:
        remedies.append(f"at most {count} stations")
    lo, hi = RESOLUTION_RANGE.lo, max(plan.resolution for plan in plans)
    if wall_s([plan.at_resolution(lo) for plan in plans]) <= fits:
        while lo < hi:  # the cost grows with the resolution: bisect for the last that fits
            middle = (lo + hi + 1) // 2
            if wall_s([plan.at_resolution(middle) for plan in plans]) <= fits:
                lo = middle
            else:
                hi = middle - 1
        remedies.append(f"a resolution of at most {lo}")
    if method is Method.HEAT and surface_refusal(plans, Method.FMM, budget, lanes, model,
                                                 spent_s + _SPARE * budget.time_limit_s) is None:
        remedies.append("method fmm")
    if not remedies:
        remedies.append("fewer outline points")
    workers = f"{lanes} worker{'s' if lanes > 1 else ''}"
    return (f"the surface's {len(plans)} stations would take about {seconds:.3g} s on "
            f"{workers}, over the {budget.time_limit_s:g} s time limit of this service: ask "
            f"for {', or '.join(remedies)}")
