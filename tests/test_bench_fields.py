"""`harness bench` figures: a very short bench on one rank writes every field of
issue 3's JSON with consistent step counts, and each leg records the CPU time it
got, so that a leg slowed by other work on the machine is flagged. Timings are
not checked (they belong to the benchmark itself)."""

from __future__ import annotations

import math
from collections.abc import Callable
import pytest

from fixtures.built import HOW

from harness.benchmark import muller as bed
from harness.benchmark.legs import LegResult
from harness.benchmark.runner import MIN_CPU_UTILISATION, measure_leg, run_bench, starved_legs

SIM_TIME = 0.002
DPMFOAM_TIME = 5e-5
LEGS = ("coupled_np1", "dem_alone_np1", "gas_alone_np1", "dpmfoam_np1")


@pytest.fixture(scope="module")
def figures(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    from harness.verification.solver import SolverMissing, solver_path

    try:
        solver_path()
    except SolverMissing as err:
        pytest.fail(f"{err}: {HOW}", pytrace=False)
    work = tmp_path_factory.mktemp("bench")
    return run_bench(work, SIM_TIME, DPMFOAM_TIME, ranks=(1,), log=lambda _msg: None)


@pytest.mark.integration
def test_bench_json_has_the_issue_fields(figures: dict[str, object]) -> None:
    for key in ("coupled_s_per_s", "dem_alone_s_per_s", "gas_alone_s_per_s", "dpmfoam_s_per_s",
                "coupled_np1_s_per_s", "overhead", "overhead_np1", "speedup_vs_dpmfoam"):
        value = figures[key]
        assert isinstance(value, float) and math.isfinite(value) and value > 0, (key, value)
    a, b, c = (float(figures[k]) for k in ("coupled_s_per_s", "dem_alone_s_per_s", "gas_alone_s_per_s"))  # type: ignore[arg-type]
    assert figures["overhead"] == pytest.approx(a / (b + c))
    # One rank measured: no parallel figure can be formed
    assert figures["parallel_speedup"] is None
    assert figures["dem_steps"] == round(SIM_TIME / (bed.TAU_COLL / 32))
    assert isinstance(figures["gas_steps"], int) and figures["gas_steps"] > 0
    split = figures["cost_split"]
    assert isinstance(split, dict) and set(split) == {"dem", "gas", "coupling", "io"}
    assert sum(split.values()) <= a * SIM_TIME
    rss = figures["peak_rss_mb"]
    assert isinstance(rss, list) and len(rss) == 1 and 10 < rss[0] < 1024


@pytest.mark.integration
def test_each_leg_records_the_cpu_it_got(figures: dict[str, object]) -> None:
    legs = figures["legs"]
    assert isinstance(legs, dict) and set(legs) == set(LEGS)
    for key, leg in legs.items():
        # Busy-waiting MPI ranks count as busy: utilisation cannot much exceed 1
        # per rank (mpirun and orted add a little); zero would mean nothing ran.
        assert 0.05 < leg["cpu_utilisation"] < 1.3, (key, leg["cpu_utilisation"])
        assert leg["cpu_s"] > 0
        assert len(leg["load_average_1min"]) == 2
    assert isinstance(figures["starved_legs"], dict)
    assert set(figures["starved_legs"]) <= set(LEGS)


def _leg(name: str, utilisation: float | None) -> LegResult:
    extra: dict[str, object] = {} if utilisation is None else {"cpu_utilisation": utilisation}
    return LegResult(name, 2, 0.05, 10.0, extra=extra)


def test_starved_legs_are_those_below_the_threshold() -> None:
    results = {
        "coupled_np2": _leg("coupled", 0.4),
        "dem_alone_np2": _leg("dem_alone", 0.97),
        "gas_alone_np2": _leg("gas_alone", MIN_CPU_UTILISATION),
        "dpmfoam_np2": _leg("dpmfoam", None),
    }
    assert starved_legs(results) == {"coupled_np2": 0.4}



def _runs(*legs: LegResult) -> Callable[[], LegResult]:
    """A leg function returning the given runs in turn."""
    queue = list(legs)
    return lambda: queue.pop(0)


def test_a_starved_leg_is_run_again_and_the_faster_run_kept() -> None:
    notes: list[str] = []
    slow = LegResult("coupled", 2, 0.05, 30.0, extra={"cpu_utilisation": 0.5})
    fast = LegResult("coupled", 2, 0.05, 20.0, extra={"cpu_utilisation": 0.97})
    assert measure_leg("coupled_np2", _runs(slow, fast), lambda _m: None, notes) is fast
    assert len(notes) == 1 and "coupled_np2" in notes[0]


def test_a_leg_that_had_its_cores_runs_once() -> None:
    notes: list[str] = []
    ok = LegResult("coupled", 2, 0.05, 20.0, extra={"cpu_utilisation": 0.95})
    assert measure_leg("coupled_np2", _runs(ok), lambda _m: None, notes) is ok  # a second call would fail: empty
    assert notes == []
