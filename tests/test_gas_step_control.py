"""C++ unit test of the gas step control: coupling/tests/gasStepControlTest drives one
cfdDem::gasStepControl (as both solvers construct it) through sequences of gas steps and
prints the DEM steps taken, the Courant number and the free-running step; compared here
with the rule of coupling/README.md ("Time stepping") evaluated in Python:

- free-running step, OpenFOAM's setDeltaT.H (adjustTimeStep yes):
  Co = CoRate dt_free, f = min(maxCo/(Co + SMALL), 1 + 0.1 maxCo/(Co + SMALL), 1.2),
  dt_wanted = min(f dt_free, maxDeltaT), dt_free' = max(dt_wanted, dt_DEM);
  adjustTimeStep no: dt_wanted = min(deltaT, maxDeltaT), dt_free unchanged;
- N = max(1, floor(dt_wanted/dt_DEM (1 + 1e-9))) (the factor absorbs the round-off of a
  step that is a whole number of DEM steps, 7e-5/1e-5 = 6.999999999999999);
- for each target (endTime, next write) M = round((target - t)/dt_DEM) steps ahead,
  ignored if M < 1: N = M if M <= N, else ceil(M/2) if M < 2N (two halves, no sliver).
"""

from __future__ import annotations

import math
import subprocess
from dataclasses import dataclass

import pytest

from fixtures.built import require_built

from harness.toolchain_env import foam_environment

pytestmark = pytest.mark.toolchain

SMALL = 1e-15  # OpenFOAM's SMALL for double precision
DT_DEM = 1e-5


def _round_half_up(x: float) -> int:
    """std::round for the positive step counts used here (Python's round() is banker's)."""
    return math.floor(x + 0.5)


def dem_steps(dt_wanted: float, dt_dem: float, t: float, targets: tuple[float, ...]) -> int:
    n = max(1, math.floor(dt_wanted / dt_dem * (1 + 1e-9)))
    for target in targets:
        m = _round_half_up((target - t) / dt_dem)
        if m < 1:
            continue
        if m <= n:
            n = m
        elif m < 2 * n:
            n = (m + 1) // 2
    return n


@dataclass
class FreeStep:
    """The Python twin of the controller's state: the free-running step."""

    dt_dem: float
    dt_free: float

    def next_steps(self, adjust: bool, co_rate: float, max_co: float, max_dt: float, fixed_dt: float,
                   t: float, targets: tuple[float, ...]) -> tuple[int, float]:
        co = co_rate * self.dt_free
        if adjust:
            fact = max_co / (co + SMALL)
            dt_wanted = min(min(fact, 1.0 + 0.1 * fact, 1.2) * self.dt_free, max_dt)
            self.dt_free = max(dt_wanted, self.dt_dem)
        else:
            dt_wanted = min(fixed_dt, max_dt)
        return dem_steps(dt_wanted, self.dt_dem, t, targets), co


def run_program(lines: list[str], dt_start: float, dt_dem: float = DT_DEM) -> list[list[str]]:
    exe = require_built("gasStepControlTest")
    proc = subprocess.run([str(exe), "-dtDem", repr(dt_dem), "-dtStart", repr(dt_start)],
                          input="\n".join(lines) + "\n", env=foam_environment(), capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    rows = [line.split() for line in proc.stdout.splitlines() if line[:2] in ("N ", "D ")]
    assert len(rows) == len(lines), proc.stdout
    return rows


@dataclass(frozen=True)
class Step:
    co_rate: float = 0.0
    max_co: float = 0.5
    max_dt: float = 1e-3
    fixed_dt: float = 1e-4
    adjust: bool = True
    targets: tuple[float, ...] = ()


def check_sequence(steps: list[Step], dt_start: float, dt_dem: float = DT_DEM) -> list[int]:
    """Run the steps through the program and the formula, t advanced by the expected N;
    returns the expected N per step (for the test's own statements)."""
    twin = FreeStep(dt_dem, max(dt_start, dt_dem))
    t = 0.0
    lines, expected = [], []
    for s in steps:
        n, co = twin.next_steps(s.adjust, s.co_rate, s.max_co, s.max_dt, s.fixed_dt, t, s.targets)
        lines.append(" ".join(["step", "1" if s.adjust else "0", *(repr(v) for v in
                                (s.co_rate, s.max_co, s.max_dt, s.fixed_dt, t, *s.targets))]))
        expected.append((n, co, twin.dt_free))
        t += n * dt_dem
    rows = run_program(lines, dt_start, dt_dem)
    for i, (row, (n, co, dt_free)) in enumerate(zip(rows, expected)):
        assert row[0] == "N" and int(row[1]) == n, f"step {i} ({steps[i]}): N {row[1]}, expected {n}"
        assert float(row[2]) == pytest.approx(co, rel=1e-12, abs=1e-300), f"step {i}: CoNum {row[2]} vs {co}"
        assert float(row[3]) == pytest.approx(dt_free, rel=1e-12), f"step {i}: free step {row[3]} vs {dt_free}"
    return [n for n, _, _ in expected]


def test_fixed_step_is_whole_dem_steps_despite_round_off() -> None:
    """adjustTimeStep no: N = deltaT/dt_DEM where that is whole in decimal but not in binary
    (7e-5/1e-5 = 6.999999999999999), capped by maxDeltaT, at least 1 below one DEM step."""
    assert math.floor(7e-5 / 1e-5) == 6  # the round-off the guard is for
    cases = [(3e-5, 1e-3, 3), (1e-4, 1e-3, 10), (7e-5, 1e-3, 7), (2.5e-5, 1e-3, 2), (1e-4, 4e-5, 4), (3e-6, 1e-3, 1)]
    n = check_sequence([Step(adjust=False, fixed_dt=dt, max_dt=cap) for dt, cap, _ in cases], dt_start=1e-4)
    assert n == [expected for _, _, expected in cases]


def test_gas_at_rest_grows_1_2_times_per_step_up_to_max_delta_t() -> None:
    """CoRate 0: f = 1.2 every step, dt_free = 1e-5 1.2^k until maxDeltaT 1e-4
    (k = 13: 1.2^13 = 10.7), then N = 10 for ever."""
    n = check_sequence([Step(co_rate=0.0, max_dt=1e-4)] * 16, dt_start=1e-5)
    assert n[0] == 1 and n[1] == 1 and n[-3:] == [10, 10, 10]
    assert all(b >= a for a, b in zip(n, n[1:]))


def test_courant_number_above_max_co_shrinks_the_step() -> None:
    """Co = 2 maxCo halves the free step (f = maxCo/Co); Co = maxCo/1.5 grows it by the
    damped 1 + 0.1 x 1.5 = 1.15 instead of 1.2; the taken step never drops below 1 DEM step
    and the free step never below dt_DEM (Co = 1e4 maxCo)."""
    dt0 = 1e-4
    max_co = 0.5
    steps = [Step(co_rate=2 * max_co / dt0), Step(co_rate=max_co / 1.5 / (dt0 / 2)),
             Step(co_rate=1e4 * max_co / 1e-5), Step(co_rate=1e4 * max_co / 1e-5)]
    n = check_sequence(steps, dt_start=dt0)
    assert n[:2] == [5, 5] and n[2:] == [1, 1]  # 0.5e-4 = 5 steps; 1.15 x 0.5e-4 = 5.75 -> 5


def test_landing_on_targets_and_splitting_before_a_sliver() -> None:
    """demSteps alone: a target closer than N steps is hit exactly; one between N and 2N
    steps away is reached in two halves (ceil(M/2) now); one at least 2N away, at t or
    behind it, or less than half a DEM step ahead (M = 0) changes nothing; with two
    targets the nearer one sets the step."""
    t = 0.01
    cases = [
        (1e-4, ()),                 # no target: 10
        (1e-4, (t + 4e-5,)),        # M = 4 <= 10: 4
        (1e-4, (t + 1e-4,)),        # M = 10: exactly 10
        (1e-4, (t + 1.1e-4,)),      # M = 11 < 20: 6 then 5
        (1e-4, (t + 1.9e-4,)),      # M = 19: 10 then 9
        (1e-4, (t + 2e-4,)),        # M = 20 = 2N: 10, 10
        (1e-4, (t,)),               # M = 0: ignored
        (1e-4, (t - 1e-3,)),        # behind: ignored
        (1e-4, (t + 4e-6,)),        # M = round(0.4) = 0: ignored
        (1e-4, (t + 6e-6,)),        # M = round(0.6) = 1: 1 step
        (1e-4, (t + 1.5e-4, t + 3e-5)),  # nearer second target: 8 then 3
        (1e-4, (t + 3e-5, t + 1.5e-4)),  # the same, other order: 3
        (1e-4, (t + 2.5e-4, t + 1.3e-4)),  # far first, then M = 13: 7
    ]
    lines = [f"demSteps {dt!r} {DT_DEM!r} {t!r} " + " ".join(repr(x) for x in tg) for dt, tg in cases]
    rows = run_program(lines, dt_start=1e-4)
    expected = [dem_steps(dt, DT_DEM, t, tg) for dt, tg in cases]
    assert expected == [10, 4, 10, 6, 10, 10, 10, 10, 10, 1, 3, 3, 7]
    assert [int(r[1]) for r in rows] == expected


def test_step_recovers_after_landing_on_a_write_time() -> None:
    """A write time 2 DEM steps ahead forces N = 2; the next steps go back to the free
    step's 10 DEM steps (growing from the 2 steps taken, floor(1.2 x 2) = 2, would hold
    the step at 2 for the rest of the run)."""
    steps = [Step(co_rate=0.0, max_dt=1e-4, targets=(2e-5, 1.0))] + [Step(co_rate=0.0, max_dt=1e-4, targets=(1.0,))] * 3
    n = check_sequence(steps, dt_start=1e-4)
    assert n == [2, 10, 10, 10]
