"""Segregation index of a bi-disperse bed (Goldschmidt case, report chapter 5).

s = (S - 1) / (S_max - 1)          report eq. (3)
S = ybar_small / ybar_large        mean height of small over mean height of large particles
S_max = (2 - X_1) / (1 - X_1)      report eq. (4), X_1 the mass fraction of small particles

S_max is S for the fully segregated bed (all small particles in a layer on top of all
large ones, equal packing), so s = 0 for a well-mixed bed and s = 1 for a fully
segregated one.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def max_segregation_ratio(small_mass_fraction: float) -> float:
    """S_max = (2 - X_1) / (1 - X_1), report eq. (4)."""
    x1 = float(small_mass_fraction)
    if not 0.0 < x1 < 1.0:
        raise ValueError(f"small-particle mass fraction X_1 must be in (0, 1), got {x1}")
    return (2.0 - x1) / (1.0 - x1)


def segregation_index(
    mean_height_small: ArrayLike, mean_height_large: ArrayLike, small_mass_fraction: float
) -> FloatArray:
    """s = (S - 1)/(S_max - 1) with S = ybar_small / ybar_large (report eqs. 3-4).

    Heights are measured from the distributor (bed bottom, y = 0). Works elementwise on
    time series; a nan height (no particle of that type) gives nan.
    """
    y_small = np.asarray(mean_height_small, dtype=float)
    y_large = np.asarray(mean_height_large, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = y_small / y_large
    return (ratio - 1.0) / (max_segregation_ratio(small_mass_fraction) - 1.0)


def small_mass_fraction(
    counts: dict[int, float], diameters: dict[int, float], densities: dict[int, float], small_type: int
) -> float:
    """X_1 = m_small / (m_small + m_large) from particle counts, diameters and densities."""
    mass = {t: counts[t] * densities[t] * np.pi / 6.0 * diameters[t] ** 3 for t in counts}
    total = sum(mass.values())
    if total <= 0.0:
        raise ValueError("no particle mass: cannot compute the small-particle mass fraction")
    return float(mass[small_type] / total)


def mean_heights_by_type(y: ArrayLike, types: ArrayLike) -> dict[int, float]:
    """Mean height per particle type of one particle arrangement (as the particleTypeHeight monitor)."""
    y = np.asarray(y, dtype=float)
    types = np.asarray(types)
    return {int(t): float(y[types == t].mean()) for t in np.unique(types)}
