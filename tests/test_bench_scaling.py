"""`harness bench --ranks 1,2,4,...`: the processor grids it chooses, the scaling
figures it derives from each leg's timing.json, and the marking of oversubscribed
rank counts. Unit tests on constructed leg results (the legs themselves are run by
`harness bench`; tests/test_decomposition_grids.py runs the 2-D and 3-D grids)."""

from __future__ import annotations

import argparse

import pytest

from harness.benchmark.legs import LegResult, processor_grid
from harness.benchmark.scaling import CORRECTNESS_ONLY, format_table, same_bed, scaling_row
from harness.commands.bench import _rank_counts
from harness.run_folder.generate import decomposition
from harness.spec.case_spec import spec_path
from harness.spec.derived import runs_of_tier
from harness.spec.loader import load_spec


def _leg(np_: int, wall: float, heights: dict[str, float] | None = None, repeats: list[float] | None = None) -> LegResult:
    timing = {"wall_time_s": wall - 1.0, "dem_s": 0.6 * wall, "gas_s": 0.3 * wall, "coupling_s": 0.05 * wall,
              "io_s": 0.01, "n_dem_steps": 1000, "n_gas_steps": 50, "peak_rss_mb": [100.0 + k for k in range(np_)]}
    extra: dict[str, object] = {"timing": timing, "grid": processor_grid(np_, 32, 8),
                                "final_heights": heights or {}, "cpu_utilisation": 0.95}
    if repeats:
        extra["wall_s_repeats"] = repeats
    return LegResult("coupled", np_, 0.05, wall, 1000, 50, extra)


def test_grid_splits_width_then_depth_and_divides_the_cells() -> None:
    assert processor_grid(1, 32, 8) == (1, 1, 1)
    assert processor_grid(2, 32, 8) == (2, 1, 1)
    assert processor_grid(8, 32, 8) == (8, 1, 1)
    assert processor_grid(16, 40, 4) == (8, 1, 2)
    for impossible in (6, 7):  # no px | 40 with (n / px) | 4
        with pytest.raises(ValueError):
            processor_grid(impossible, 40, 4)


def test_generate_decomposition_of_goldschmidt_on_a_16_core_node_divides_its_cells() -> None:
    run = runs_of_tier(load_spec(spec_path("goldschmidt")), "release")[0]
    assert decomposition(8, run) == (8, 1, 1)
    assert decomposition(16, run) == (8, 1, 2)  # 16 does not divide the 40 x cells


def test_efficiency_and_overhead_per_step_relative_to_one_rank() -> None:
    heights = {"time": 0.05, "n_1": 9240.0, "ymean_1": 0.0123}
    serial, two = _leg(1, 100.0, heights), _leg(2, 62.5, heights, repeats=[62.5, 60.0, 70.0])
    row = scaling_row(two, serial, cores=2)
    assert row["efficiency"] == pytest.approx(100.0 / (2 * 62.5))
    assert row["speedup"] == pytest.approx(1.6)
    assert row["overhead_ms_per_dem_step"] == pytest.approx(1e3 * (125.0 - 100.0) / 1000)
    assert row["coupling_ms_per_step"] == pytest.approx(1e3 * 0.05 * 62.5 / 50)
    assert row["peak_rss_mb_per_rank"] == [100.0, 101.0] and row["peak_rss_mb_max"] == 101.0
    assert row["wall_s_spread"] == pytest.approx(10.0 / 60.0)
    assert row["grid"] == [2, 1, 1] and not row["oversubscribed"] and row["note"] == ""
    assert row["same_as_serial"] is True


def test_rank_counts_above_the_cores_are_correctness_only() -> None:
    heights = {"time": 0.05, "n_1": 9240.0, "ymean_1": 0.0123}
    row = scaling_row(_leg(8, 400.0, heights), _leg(1, 100.0, heights), cores=2)
    assert row["oversubscribed"] and row["note"] == CORRECTNESS_ONLY
    assert row["efficiency"] is None and row["speedup"] is None and row["overhead_ms_per_dem_step"] is None
    assert row["same_as_serial"] is True
    table = "\n".join(format_table({"muller": {"n_particles": 9240, "n_cells": 32768, "sim_time": 0.05, "cores": 2,
                                               "rows": [row]}}))
    assert CORRECTNESS_ONLY in table and "8x1x1" in table


def test_same_bed_needs_equal_counts_and_round_off_close_heights() -> None:
    a = {"time": 0.01, "n_1": 10.0, "ymean_1": 0.02, "n_2": 5.0, "ymean_2": 0.03}
    assert same_bed(a, dict(a, ymean_1=0.02 * (1 + 1e-12))) is True
    assert same_bed(a, dict(a, ymean_1=0.02 * (1 + 1e-4))) is False
    assert same_bed(a, dict(a, n_2=4.0)) is False
    assert same_bed(a, {}) is None


def test_ranks_option_takes_comma_lists() -> None:
    assert _rank_counts("1,2,4,8") == [1, 2, 4, 8]
    assert _rank_counts("2") == [2]
    for bad in ("1,x", "0,2", ""):
        with pytest.raises(argparse.ArgumentTypeError):
            _rank_counts(bad)
