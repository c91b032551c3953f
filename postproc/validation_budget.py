"""ASME V&V 20 validation uncertainty budget per profile point (issue 19).

The comparison error and the validation uncertainty of ASME V&V 20-2009, "Standard for
Verification and Validation in Computational Fluid Dynamics and Heat Transfer":

    E = S - D                                       V&V 20-2009 section 1-5, eq. (1-5-1)
    delta_model = E - (delta_num + delta_input - delta_D)       section 1-5
    u_val = sqrt(u_num^2 + u_input^2 + u_D^2)       section 1-5, eq. (1-5-10)

with S the simulated and D the measured value at a point. u_num is the numerical
uncertainty (here: the sampling of a time mean over a finite record, and the grid),
u_input the uncertainty that the inputs' uncertainties carry into S (section 4, the
sensitivity-coefficient method), u_D the experimental one. The three are independent by
construction of the sums (V&V 20 section 1-5 assumes them uncorrelated; correlated
inputs are not handled here). When |E| > 2 u_val the budget cannot explain the
difference: delta_model is then E to within u_val, the model-form error that validation
is after (V&V 20's interpretation of E against u_val; 2 u_val is the ~95 % interval when
the error distribution is near Gaussian, k = 2).

Section and equation numbers are those of the 2009 edition as this module's author
recalls them; no copy of the standard is available to this project to check them
against, so check them before quoting them elsewhere.

The grid term is Roache's Grid Convergence Index (Roache 1994, J. Fluids Eng. 116:405;
Roache 1998, "Verification and Validation in Computational Science and Engineering",
Hermosa, ch. 5) for a two-grid study: with two grids the observed order cannot be
computed (that needs three), so the formal order p of the scheme is assumed and stated,
and the factor of safety is Fs = 3, Roache's value for two-grid studies (Fs = 1.25 is for
three or more grids with an observed order). The GCI is read as an expanded uncertainty
at about 95 % (Roache 1998 ch. 5; V&V 20 section 2-4 reads it so) and turned into a
standard uncertainty u_grid = GCI / k with the coverage factor k = 2 that this budget's
own E +/- 2 u_val uses (GRID_COVERAGE_FACTOR). That choice is stated and can be changed:
k = Fs returns u_grid = GCI / Fs, the Richardson error estimate itself, which is less
conservative by Fs / 2 = 1.5.

Every function is pure and vectorised over points (last axis = point); a missing value is
nan and stays nan in what depends on it. The per-profile figures are in ProfileSummary.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

FloatArray = NDArray[np.float64]

CONFIDENCE = 0.95
# The budget's interval E +/- k u_val and the |E| > k u_val count (V&V 20 section 1-5: k = 2
# gives about 95 % for a near-Gaussian error distribution).
VALIDATION_COVERAGE_FACTOR = 2.0
# Roache 1998 ch. 5 (and Roache 1994): factor of safety of the GCI for a two-grid study.
TWO_GRID_SAFETY_FACTOR = 3.0
# GCI (an expanded ~95 % uncertainty) -> standard uncertainty: same k as the budget's interval.
GRID_COVERAGE_FACTOR = 2.0
# The order p assumed for this project's solver in a two-grid study: 1. The schemes it writes
# (harness/run_folder/foamcase.py, fv_schemes) are second order in space (Gauss linear)
# except the gas momentum convection, limitedLinearV, which falls to upwind (first order) at
# steep gradients and extrema, and implicit Euler (first order) in time, whose step follows
# the mesh through the Courant limit; so the lowest order of the parts, 1, is the formal
# order of the whole. With p = 1, r = 2 and Fs = 3: GCI = 3 |f_fine - f_coarse|.
# Caveat, stated with it: in unresolved CFD-DEM a finer mesh also changes the model (the
# void fraction is a cell average over fewer particles; dx/d_p = 1.15 on the base mesh,
# 2.3 on the coarse one), so the two-grid difference measures mesh sensitivity, not only a
# discretisation error in Roache's asymptotic range.
SOLVER_FORMAL_ORDER = 1.0

SAMPLING = "sampling"
GRID = "grid"
VOXEL = "voxel"
DIGITISATION = "digitisation"


def _arr(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=float)


# --- u_num: sampling ----------------------------------------------------------------------


def sampling_standard_uncertainty(ci95: ArrayLike, n_batches: ArrayLike) -> FloatArray:
    """Standard uncertainty of a batch-means time average from its 95 % CI half-width.

    postproc/nobm.py gives c = t(0.975, B - 1) s_B / sqrt(B); the standard uncertainty of
    the mean is s_B / sqrt(B) = c / t(0.975, B - 1) (GUM, JCGM 100:2008, G.3: a Student-t
    interval is k u with k = t_p(nu)). A point with fewer than 2 batches has none (nan)."""
    c = _arr(ci95)
    b = _arr(n_batches)
    with np.errstate(invalid="ignore"):
        t = np.where(b >= 2, stats.t.ppf(0.5 + CONFIDENCE / 2.0, np.maximum(b - 1.0, 1.0)), np.nan)
    return c / t


# --- u_num: grid ---------------------------------------------------------------------------


def richardson_error_estimate(fine: ArrayLike, coarse: ArrayLike, refinement_ratio: float,
                              order: float) -> FloatArray:
    """Estimated error of the fine-grid value, f_fine - f_exact, from two grids.

    Richardson extrapolation with an assumed order p (Roache 1998 ch. 5, the generalised
    Richardson extrapolation behind the GCI): if f_h = f_exact + C h^p, then
    f_fine - f_exact = (f_coarse - f_fine) / (r^p - 1), r = h_coarse / h_fine > 1
    (f_fine - f_coarse = C h^p (1 - r^p)).
    Exact for a solution whose error is exactly C h^p."""
    if not refinement_ratio > 1.0:
        raise ValueError(f"refinement ratio h_coarse/h_fine must be > 1, got {refinement_ratio}")
    if not order > 0.0:
        raise ValueError(f"the assumed order of the scheme must be > 0, got {order}")
    return (_arr(coarse) - _arr(fine)) / (refinement_ratio**order - 1.0)


def grid_convergence_index(fine: ArrayLike, coarse: ArrayLike, refinement_ratio: float, order: float,
                           safety_factor: float = TWO_GRID_SAFETY_FACTOR) -> FloatArray:
    """Roache's GCI of the fine grid, in the units of f: Fs |f_fine - f_coarse| / (r^p - 1).

    Roache 1998 ch. 5 (Roache 1994 eq. for GCI_fine) writes it with the relative difference
    eps = (f_coarse - f_fine) / f_fine and reads GCI |f_fine| as the band; this is that
    band directly, so that profiles crossing zero (a particle velocity) have no division
    by f. Fs = 3 for two grids (the observed order is then unknown; Roache's value)."""
    return safety_factor * np.abs(richardson_error_estimate(fine, coarse, refinement_ratio, order))


def grid_standard_uncertainty(gci: ArrayLike, coverage_factor: float = GRID_COVERAGE_FACTOR) -> FloatArray:
    """u_grid = GCI / k: the GCI as an expanded (~95 %) uncertainty, k = 2 by default
    (module docstring; k = Fs gives the Richardson estimate |f_fine - f_exact|)."""
    return _arr(gci) / coverage_factor


# --- u_input ---------------------------------------------------------------------------------


def sensitivity_coefficient(variant: ArrayLike, base: ArrayLike, input_change: float) -> FloatArray:
    """dS/dX by a one-sided (forward) finite difference: (S(X + dX) - S(X)) / dX.

    V&V 20-2009 section 4 (sensitivity-coefficient method) allows the coefficients from
    finite differences of two runs; one-sided, because the study runs one variant per
    input. Its truncation error is O(dX) (the curvature of S in X is not seen), and it
    carries the sampling noise of both runs: see coefficient_standard_error."""
    if input_change == 0.0 or not np.isfinite(input_change):
        raise ValueError(f"the input change of a sensitivity coefficient must be finite and non-zero, got {input_change}")
    return (_arr(variant) - _arr(base)) / input_change


def coefficient_standard_error(u_variant: ArrayLike, u_base: ArrayLike, input_change: float) -> FloatArray:
    """Standard error of the finite-difference coefficient from the two runs' independent
    sampling uncertainties: sqrt(u_v^2 + u_b^2) / |dX|. A coefficient within about 2 of
    these of zero is sampling noise, and its u_input term is then an upper bound."""
    return np.hypot(_arr(u_variant), _arr(u_base)) / abs(input_change)


def input_standard_uncertainty(coefficient: ArrayLike, input_uncertainty: float) -> FloatArray:
    """One input's share of u_input: |dS/dX| u_X (V&V 20-2009 section 4, first-order
    Taylor propagation: u_input^2 = sum_i (dS/dX_i u_Xi)^2 for uncorrelated X_i)."""
    return np.abs(_arr(coefficient)) * abs(float(input_uncertainty))


# --- u_D ------------------------------------------------------------------------------------


def box_average_error(width: float | ArrayLike, curvature: ArrayLike) -> FloatArray:
    """The error of a box average of width h against the point value: h^2 S'' / 24.

    (1/h) int_{x-h/2}^{x+h/2} S = S(x) + S''(x) h^2 / 24 + S''''(x) h^4 / 1920 + ...:
    Taylor-expand S about x; the odd terms integrate to zero over the symmetric box and
    (1/h) int t^2/2 dt over [-h/2, h/2] = h^2/24. It is the midpoint rule's error term
    (Burden & Faires, Numerical Analysis, sec. 4.3, open Newton-Cotes n = 0:
    int_{x-a}^{x+a} f = 2a f(x) + (a^3/3) f''(xi), here a = h/2), exact for a quadratic."""
    h = _arr(width)
    return h**2 * _arr(curvature) / 24.0


def profile_slope(x: ArrayLike, y: ArrayLike) -> FloatArray:
    """dS/dx of a profile on unevenly spaced points (second-order central differences
    inside, one-sided at the ends: numpy.gradient with coordinates)."""
    xs, ys = _arr(x), _arr(y)
    if xs.size < 2:
        return np.full(xs.shape, np.nan)
    return np.gradient(ys, xs)


def profile_curvature(x: ArrayLike, y: ArrayLike) -> FloatArray:
    """d^2S/dx^2 of a profile on unevenly spaced points, x increasing.

    Three-point formula on a non-uniform grid, exact for a quadratic:
    S''_i = 2 [(S_{i+1} - S_i)/(x_{i+1} - x_i) - (S_i - S_{i-1})/(x_i - x_{i-1})] / (x_{i+1} - x_{i-1}).
    At each end the neighbouring interior value is used (the one-sided second difference
    there is first-order and amplifies the digitisation noise of the end points more)."""
    xs, ys = _arr(x), _arr(y)
    if xs.size < 3:
        return np.full(xs.shape, np.nan)
    if np.any(np.diff(xs) <= 0.0):
        raise ValueError("profile abscissae must be strictly increasing")
    dl = np.diff(xs)
    slope = np.diff(ys) / dl
    inner = 2.0 * np.diff(slope) / (xs[2:] - xs[:-2])
    return np.concatenate([inner[:1], inner, inner[-1:]])


def digitisation_standard_uncertainty(slope: ArrayLike, u_x: float, u_value: float) -> FloatArray:
    """A digitised point's standard uncertainty in the value: the value error itself and the
    abscissa error carried through the profile's slope, sqrt((S' u_x)^2 + u_v^2)
    (first-order propagation, GUM JCGM 100:2008 eq. (10), independent x and value errors)."""
    return np.hypot(_arr(slope) * u_x, u_value)


# --- the budget -------------------------------------------------------------------------------


def root_sum_square(terms: Sequence[ArrayLike]) -> FloatArray:
    """sqrt(sum of squares) per point (V&V 20-2009 eq. (1-5-10) and its parts)."""
    if not terms:
        raise ValueError("root_sum_square needs at least one term")
    return np.sqrt(np.sum([np.square(_arr(t)) for t in terms], axis=0))


@dataclass(frozen=True)
class PointBudget:
    """The V&V 20 budget of one profile at its comparison points (the experiment's).

    ``terms`` holds every standard uncertainty that was computed, by name: sampling, grid,
    voxel, digitisation, and one per input (``input:<name>``). ``missing`` names the terms
    the budget should have but could not compute (no study run yet, no coefficient for an
    input), so a reader sees that u_val is a lower bound."""

    x: FloatArray
    simulated: FloatArray
    measured: FloatArray
    terms: Mapping[str, FloatArray]
    missing: tuple[str, ...] = ()
    coverage_factor: float = VALIDATION_COVERAGE_FACTOR
    u_num: FloatArray = field(init=False)
    u_input: FloatArray = field(init=False)
    u_D: FloatArray = field(init=False)
    u_val: FloatArray = field(init=False)
    E: FloatArray = field(init=False)

    def __post_init__(self) -> None:
        zero = np.zeros_like(self.simulated, dtype=float)

        def group(names: Sequence[str]) -> FloatArray:
            present = [self.terms[n] for n in names if n in self.terms]
            return root_sum_square(present) if present else zero

        num = group([SAMPLING, GRID])
        inp = group([n for n in self.terms if n.startswith("input:")])
        exp = group([VOXEL, DIGITISATION])
        object.__setattr__(self, "E", self.simulated - self.measured)  # eq. (1-5-1)
        object.__setattr__(self, "u_num", num)
        object.__setattr__(self, "u_input", inp)
        object.__setattr__(self, "u_D", exp)
        object.__setattr__(self, "u_val", root_sum_square([num, inp, exp]))  # eq. (1-5-10)

    @property
    def lower(self) -> FloatArray:
        """E - k u_val: with E +/- k u_val the interval that holds delta_model at ~95 %."""
        return self.E - self.coverage_factor * self.u_val

    @property
    def upper(self) -> FloatArray:
        return self.E + self.coverage_factor * self.u_val

    @property
    def unexplained(self) -> NDArray[np.bool_]:
        """|E| > k u_val: the points where the budget cannot explain the difference."""
        return np.abs(self.E) > self.coverage_factor * self.u_val


def point_budget(x: ArrayLike, simulated: ArrayLike, measured: ArrayLike, terms: Mapping[str, ArrayLike],
                 missing: Sequence[str] = (), coverage_factor: float = VALIDATION_COVERAGE_FACTOR) -> PointBudget:
    """Build a PointBudget; every term must have one value per point."""
    xs, s, d = _arr(x), _arr(simulated), _arr(measured)
    if not (xs.shape == s.shape == d.shape):
        raise ValueError(f"x, simulated and measured must have one shape, got {xs.shape}, {s.shape}, {d.shape}")
    arrays = {name: np.broadcast_to(_arr(t), s.shape).copy() for name, t in terms.items()}
    bad = [name for name, t in arrays.items() if np.any(t < 0.0)]
    if bad:
        raise ValueError(f"standard uncertainties must be >= 0: {bad}")
    return PointBudget(xs, s, d, arrays, tuple(missing), coverage_factor)


@dataclass(frozen=True)
class ProfileSummary:
    n_points: int
    rms_E: float
    mean_E: float
    share_unexplained: float  # share of points with |E| > k u_val
    n_unexplained: int
    dominant_term: str  # the term with the largest share of sum over points of u_val^2
    dominant_share: float
    term_shares: Mapping[str, float]  # each term's share of sum over points of u_val^2
    rms_u_val: float
    missing: tuple[str, ...]


def profile_summary(budget: PointBudget) -> ProfileSummary:
    """Per profile: RMS E, share of points with |E| > k u_val, and which term dominates.

    A term's share is sum_points u_term^2 / sum_points u_val^2 (the squares add, eq.
    (1-5-10), so the shares of all terms add to 1). Points with nan E or u_val are left out."""
    ok = np.isfinite(budget.E) & np.isfinite(budget.u_val)
    n = int(ok.sum())
    if n == 0:
        return ProfileSummary(0, float("nan"), float("nan"), float("nan"), 0, "", float("nan"), {},
                              float("nan"), budget.missing)
    e = budget.E[ok]
    total = float(np.sum(budget.u_val[ok] ** 2))
    shares = {name: (float(np.sum(t[ok] ** 2)) / total if total > 0 else float("nan"))
              for name, t in budget.terms.items()}
    dominant = max(shares, key=lambda k: shares[k]) if shares and total > 0 else ""
    unexplained = budget.unexplained[ok]
    return ProfileSummary(
        n_points=n,
        rms_E=float(np.sqrt(np.mean(e**2))),
        mean_E=float(np.mean(e)),
        share_unexplained=float(np.mean(unexplained)),
        n_unexplained=int(unexplained.sum()),
        dominant_term=dominant,
        dominant_share=shares.get(dominant, float("nan")),
        term_shares=shares,
        rms_u_val=float(np.sqrt(np.mean(budget.u_val[ok] ** 2))),
        missing=budget.missing,
    )


# --- tables (renderer-independent: rows as plain dicts) -----------------------------------------


def _num(v: Any) -> float | None:
    f = float(v)
    return f if np.isfinite(f) else None


def point_rows(budget: PointBudget) -> list[dict[str, Any]]:
    """One plain dict per point: x, S, D, E, every term, u_num, u_input, u_D, u_val, the
    interval E +/- k u_val and whether |E| > k u_val (nan -> None)."""
    rows = []
    for i in range(budget.E.size):
        row: dict[str, Any] = {
            "x": _num(budget.x[i]), "S": _num(budget.simulated[i]), "D": _num(budget.measured[i]),
            "E": _num(budget.E[i]),
        }
        row.update({f"u_{name}": _num(t[i]) for name, t in budget.terms.items()})
        row.update(u_num=_num(budget.u_num[i]), u_input=_num(budget.u_input[i]), u_D=_num(budget.u_D[i]),
                   u_val=_num(budget.u_val[i]), E_lower=_num(budget.lower[i]), E_upper=_num(budget.upper[i]),
                   unexplained=bool(budget.unexplained[i]))
        rows.append(row)
    return rows


def summary_row(label: Mapping[str, Any], summary: ProfileSummary) -> dict[str, Any]:
    """One plain dict per profile: the caller's label keys (run, quantity, ...) then the figures."""
    row = dict(label)
    row.update(
        n_points=summary.n_points,
        rms_E=_num(summary.rms_E),
        mean_E=_num(summary.mean_E),
        rms_u_val=_num(summary.rms_u_val),
        share_unexplained=_num(summary.share_unexplained),
        n_unexplained=summary.n_unexplained,
        dominant_term=summary.dominant_term,
        dominant_share=_num(summary.dominant_share),
        term_shares={k: _num(v) for k, v in summary.term_shares.items()},
        missing_terms=list(summary.missing),
    )
    return row


def regular_pitch_scatter(x: ArrayLike) -> float:
    """Scatter of points that should lie on a regular pitch about the best straight line
    x_i = x_0 + i dx (least squares in the index i; sample standard deviation of the
    residuals with n - 2 degrees of freedom). For digitised MRI profiles, whose values sit
    on the voxel pitch, it is the digitiser's x error."""
    xs = _arr(x)
    if xs.size < 3:
        return float("nan")
    i = np.arange(xs.size, dtype=float)
    coef = np.polyfit(i, xs, 1)
    resid = xs - np.polyval(coef, i)
    return float(np.sqrt(np.sum(resid**2) / (xs.size - 2)))
