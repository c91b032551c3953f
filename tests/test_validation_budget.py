"""The V&V 20 budget (postproc/validation_budget.py) against analytic cases."""

from __future__ import annotations

import json

import numpy as np
import pytest
from postproc import nobm
from postproc import validation_budget as vb

# Unevenly spaced abscissae like the digitised MRI points (1.5-2.4 mm apart, in m).
X_UNEVEN = np.array([0.84, 2.65, 4.47, 6.46, 8.32, 10.2, 12.0, 14.0, 15.5, 17.9, 19.7, 21.5]) * 1e-3


def test_linear_profile_has_zero_curvature_error() -> None:
    # S = 0.4 + 7 x: a box average equals the point value for any width.
    s = 0.4 + 7.0 * X_UNEVEN
    curvature = vb.profile_curvature(X_UNEVEN, s)
    assert np.allclose(curvature, 0.0, rtol=0, atol=1e-9)
    assert np.allclose(vb.box_average_error(1.9e-3, curvature), 0.0, rtol=0, atol=1e-15)


def test_quadratic_profile_gives_h2_curvature_over_24() -> None:
    # S = a x^2 + b x + c, S'' = 2a everywhere; the exact box average of a quadratic over
    # [x - h/2, x + h/2] is S(x) + a h^2/12 = S(x) + h^2 S''/24.
    a, b, c, h = -350.0, 15.0, 0.5, 1.9e-3
    s = a * X_UNEVEN**2 + b * X_UNEVEN + c
    curvature = vb.profile_curvature(X_UNEVEN, s)
    assert curvature == pytest.approx(np.full(X_UNEVEN.size, 2 * a), rel=1e-9, abs=0)

    def antiderivative(x: np.ndarray) -> np.ndarray:
        return a * x**3 / 3 + b * x**2 / 2 + c * x

    box_average = (antiderivative(X_UNEVEN + h / 2) - antiderivative(X_UNEVEN - h / 2)) / h
    error = vb.box_average_error(h, curvature)
    assert error == pytest.approx(box_average - s, rel=1e-6, abs=0)
    assert error == pytest.approx(np.full(X_UNEVEN.size, h**2 * 2 * a / 24), rel=1e-9, abs=0)


def test_gci_on_exact_p_order_solution_recovers_true_error_within_fs() -> None:
    # f_h = f_exact + C h^p per point, fine h = 1.375 mm, coarse 2.75 mm (r = 2).
    f_exact = np.array([0.55, 0.62, 0.64, -0.08, 0.15])
    const = np.array([40.0, -25.0, 3.0, 60.0, -90.0])
    h_fine, r = 1.375e-3, 2.0
    for p in (1.0, 2.0):
        fine = f_exact + const * h_fine**p
        coarse = f_exact + const * (r * h_fine) ** p
        true_error = fine - f_exact
        estimate = vb.richardson_error_estimate(fine, coarse, r, p)
        assert estimate == pytest.approx(true_error, rel=1e-9, abs=0)
        gci = vb.grid_convergence_index(fine, coarse, r, p)
        assert gci == pytest.approx(3.0 * np.abs(true_error), rel=1e-9, abs=0)
        assert np.all(np.abs(true_error) <= gci)
        assert vb.grid_standard_uncertainty(gci) == pytest.approx(1.5 * np.abs(true_error), rel=1e-9, abs=0)
    # Fs = 3 is Roache's margin for not knowing the order: assume p = 2 when the truth is
    # p = 1.2 and the GCI still covers the error; Fs = 1.25 (the three-grid value) does not.
    fine = f_exact + const * h_fine**1.2
    coarse = f_exact + const * (r * h_fine) ** 1.2
    true_error = np.abs(fine - f_exact)
    assert np.all(true_error <= vb.grid_convergence_index(fine, coarse, r, 2.0, 3.0))
    assert np.all(true_error > vb.grid_convergence_index(fine, coarse, r, 2.0, 1.25))


def test_u_val_is_the_root_sum_square_of_every_term() -> None:
    terms = {
        vb.SAMPLING: [1.0, 0.0], vb.GRID: [2.0, 0.0], "input:friction": [2.0, 3.0],
        "input:restitution": [0.0, 4.0], vb.VOXEL: [4.0, 0.0], vb.DIGITISATION: [0.0, 12.0],
    }
    b = vb.point_budget([0.0, 1.0], [1.0, 1.0], [0.5, 2.0], terms)
    assert b.E == pytest.approx([0.5, -1.0], abs=0)
    assert b.u_num == pytest.approx([np.sqrt(5.0), 0.0], rel=1e-12, abs=0)
    assert b.u_input == pytest.approx([2.0, 5.0], rel=1e-12, abs=0)
    assert b.u_D == pytest.approx([4.0, 12.0], rel=1e-12, abs=0)
    assert b.u_val == pytest.approx([5.0, 13.0], rel=1e-12, abs=0)
    assert b.lower == pytest.approx([0.5 - 10.0, -1.0 - 26.0], rel=1e-12, abs=0)
    assert b.upper == pytest.approx([10.5, 25.0], rel=1e-12, abs=0)


def test_point_beyond_two_u_val_is_counted() -> None:
    # u_val = 0.01 at every point; |E| = 0.015, 0.03 (negative), exactly 0.02, 0.025.
    e = np.array([0.015, -0.03, 0.02, 0.025])
    b = vb.point_budget(np.arange(4.0), e, np.zeros(4), {vb.SAMPLING: np.full(4, 0.01)})
    assert b.unexplained.tolist() == [False, True, False, True]
    s = vb.profile_summary(b)
    assert (s.n_points, s.n_unexplained, s.share_unexplained) == (4, 2, 0.5)
    assert s.rms_E == pytest.approx(np.sqrt(np.mean(e**2)), rel=1e-12, abs=0)


def test_sampling_uncertainty_is_the_standard_error_behind_the_nobm_ci() -> None:
    rng = np.random.default_rng(7)
    batch_means = rng.normal(0.6, 0.02, size=(10, 5))
    _, ci, n = nobm.mean_and_half_width(batch_means)
    u = vb.sampling_standard_uncertainty(ci, n)
    expected = batch_means.std(axis=0, ddof=1) / np.sqrt(10)
    assert u == pytest.approx(expected, rel=1e-9, abs=0)
    assert np.isnan(vb.sampling_standard_uncertainty([0.01], [1]))[0]


def test_sensitivity_coefficient_is_the_one_sided_difference_quotient() -> None:
    # restitution 0.95 -> 0.85: dX = -0.1; the profile rises by 0.02 -> dS/dX = -0.2
    base, variant = np.array([0.60, 0.50]), np.array([0.62, 0.49])
    theta = vb.sensitivity_coefficient(variant, base, 0.85 - 0.95)
    assert theta == pytest.approx([-0.2, 0.1], rel=1e-9, abs=0)
    assert vb.input_standard_uncertainty(theta, 0.05) == pytest.approx([0.01, 0.005], rel=1e-9, abs=0)
    assert vb.coefficient_standard_error([0.003], [0.004], -0.1) == pytest.approx([0.05], rel=1e-12, abs=0)
    with pytest.raises(ValueError, match="non-zero"):
        vb.sensitivity_coefficient(variant, base, 0.0)


def test_dominant_term_and_shares_of_u_val_squared() -> None:
    b = vb.point_budget([0.0, 1.0], [0.0, 0.0], [0.0, 0.0],
                        {vb.SAMPLING: [0.01, 0.01], vb.VOXEL: [0.03, 0.0]}, missing=[vb.GRID])
    s = vb.profile_summary(b)
    # sum u_s^2 = 2e-4, sum u_voxel^2 = 9e-4: voxel 9/11, sampling 2/11
    assert s.dominant_term == vb.VOXEL
    assert s.dominant_share == pytest.approx(9 / 11, rel=1e-12, abs=0)
    assert sum(s.term_shares.values()) == pytest.approx(1.0, rel=1e-12, abs=0)
    assert s.missing == (vb.GRID,)


def test_digitisation_carries_the_abscissa_error_through_the_slope() -> None:
    slope = vb.profile_slope(X_UNEVEN, 0.4 + 7.0 * X_UNEVEN)
    u = vb.digitisation_standard_uncertainty(slope, 1e-4, 2e-3)
    assert u == pytest.approx(np.full(X_UNEVEN.size, np.hypot(7e-4, 2e-3)), rel=1e-9, abs=0)


def test_rows_are_plain_json_dicts() -> None:
    b = vb.point_budget([0.0, 1.0], [0.5, np.nan], [0.4, 0.4], {vb.SAMPLING: [0.01, 0.02]})
    rows = vb.point_rows(b)
    assert rows[0]["E"] == pytest.approx(0.1) and rows[0]["u_sampling"] == 0.01 and rows[0]["unexplained"]
    assert rows[1]["E"] is None
    summary = vb.summary_row({"run": "U0.9"}, vb.profile_summary(b))
    assert summary["run"] == "U0.9" and summary["n_points"] == 1
    json.dumps(rows + [summary], allow_nan=False)


def test_regular_pitch_scatter_measures_the_digitisers_x_error() -> None:
    # points on a 1.9 mm pitch with N(0, 0.1 mm) errors: the scatter estimates 0.1 mm
    rng = np.random.default_rng(3)
    pitch = 1.9e-3 * np.arange(2000) + 0.9e-3
    assert vb.regular_pitch_scatter(pitch) == pytest.approx(0.0, abs=1e-12)
    scatter = vb.regular_pitch_scatter(pitch + rng.normal(0.0, 1e-4, pitch.size))
    assert scatter == pytest.approx(1e-4, rel=0.05)
