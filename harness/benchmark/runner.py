"""Orchestration of `harness bench`: the legs in a fixed order, then the figures
of issue 3 (wall seconds per simulated second unless named otherwise)."""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from pathlib import Path

from harness.benchmark import legs
from harness.benchmark import muller as bed
from harness.verification.solver import SolverMissing, solver_path

TARGETS = {"overhead_max": 1.15, "speedup_vs_dpmfoam_min": 20.0, "parallel_speedup_min": 1.6}


def estimated_gas_steps(sim_time: float) -> int:
    """Gas steps of the coupled run when it cannot be run: the Courant limit 0.9 at
    the interstitial inlet velocity of a bed at eps = 0.45, capped by maxDeltaT."""
    dx = bed.BOX.lx / bed.BOX.nx
    dt = min(bed.MAX_DELTA_T, 0.9 * dx / (bed.U_IN / 0.45))
    return max(1, math.ceil(sim_time / dt))


MIN_CPU_UTILISATION = 0.85


def starved_legs(results: dict[str, legs.LegResult]) -> dict[str, float]:
    """Legs whose processes got less CPU than their ranks x wall time would give
    (utilisation below MIN_CPU_UTILISATION): other work took their cores."""
    out: dict[str, float] = {}
    for key, r in results.items():
        u = r.extra.get("cpu_utilisation")
        if isinstance(u, float) and u < MIN_CPU_UTILISATION:
            out[key] = u
    return out


def measure_leg(key: str, fn: Callable[[], legs.LegResult], log: Callable[[str], None],
                notes: list[str]) -> legs.LegResult:
    """Run a leg; if other work starved it (utilisation below MIN_CPU_UTILISATION),
    run it once more and keep the faster run (noted)."""
    r = fn()
    u = r.extra.get("cpu_utilisation")
    if isinstance(u, float) and u < MIN_CPU_UTILISATION:
        log(f"[bench] {key}: {r.wall_s:.1f} s wall but CPU utilisation {u:.2f} (other work on the machine); "
            "running it again")
        again = fn()
        notes.append(f"{key} run twice (first run starved: utilisation {u:.2f}, {r.wall_s:.1f} s wall; "
                     f"second {again.wall_s:.1f} s wall); the faster run is kept")
        r = min(r, again, key=lambda x: x.wall_s)
    return r


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or b == 0 else a / b


COMPARISON_RANKS = (1, 2)  # the legs against LIGGGHTS alone, the gas alone and DPMFoam


def run_bench(work: Path, sim_time: float, dpmfoam_time: float, ranks: tuple[int, ...] = (1, 2),
              log: Callable[[str], None] = print, scaling_beds: tuple[str, ...] = (),
              goldschmidt_time: float = 2e-3, repeat: int = 1, comparison: bool = True) -> dict[str, object]:
    """The strong-scaling legs of harness.benchmark.scaling on `scaling_beds` at every
    rank count of `ranks`, then the comparison legs (coupled, DEM alone, gas alone,
    DPMFoam) at the rank counts of `ranks` in COMPARISON_RANKS (unless comparison is False)."""
    start = time.monotonic()
    load_start = os.getloadavg()
    work.mkdir(parents=True, exist_ok=True)
    figures: dict[str, object] = {}
    if scaling_beds:
        from harness.benchmark.scaling import run_scaling

        figures["scaling"] = run_scaling(work, scaling_beds, ranks, sim_time, goldschmidt_time, repeat, log)
    ranks = tuple(n for n in ranks if n in COMPARISON_RANKS) if comparison else ()
    if not ranks:
        figures["bench_wall_s"] = time.monotonic() - start
        figures["load_average_1min"] = {"start": load_start[0], "end": os.getloadavg()[0], "cpus": os.cpu_count()}
        figures["notes"] = ["comparison legs not run (--scaling-only, or no rank count among "
                            f"{', '.join(map(str, COMPARISON_RANKS))})"]
        return figures
    positions = bed.settled_bed(log)
    notes: list[str] = [
        f"bed: {bed.N_PARTICLES} particles, settled {bed.SETTLE_TIME} s by LIGGGHTS alone (cached in .cache/bench)",
        "wall times are whole-process wall clock of the solver (its start-up included; blockMesh and decomposePar "
        "not, in every leg) divided by the simulated time",
        "gas alone (c): OpenFOAM pimpleFoam on the same mesh, PIMPLE settings and gas steps, no particles",
        "DEM alone (b) steps the settled bed without gas (lasting contacts throughout); in (a) the gas lifts and "
        "fluidizes the bed, with fewer contacts, so the DEM phase of (a) costs less than (b) and overhead < 1 is possible",
        "cpu_utilisation of a leg = CPU s of its processes / (ranks x wall s); below "
        f"{MIN_CPU_UTILISATION} the leg was slowed by other work (2-rank legs on 2 shared cores are hit hardest)",
        f"DPMFoam (d): measured over {dpmfoam_time} s only (5.8e4 s per simulated s on 1 rank here, 2026-12-13); "
        "pairSpringSliderDashpot with b = 1 and kN = k_n (same undamped collision duration)",
    ]
    results: dict[str, legs.LegResult] = {}

    def leg(key: str, fn: Callable[[], legs.LegResult]) -> None:
        log(f"[bench] {key} ...")
        r = measure_leg(key, fn, log, notes)
        results[key] = r
        log(f"[bench] {key}: {r.wall_s:.1f} s wall for {r.sim_time:g} s simulated = {r.s_per_s:.4g} s/s")

    try:
        solver_path()
        have_solver = True
    except SolverMissing as err:
        have_solver = False
        notes.append(f"coupled legs (a) not run: {err}")
        log(f"[bench] coupled legs skipped: {err}")
    for n in ranks:
        if have_solver:
            leg(f"coupled_np{n}", lambda n=n: legs.coupled(work, positions, sim_time, n))
    for n in ranks:
        leg(f"dem_alone_np{n}", lambda n=n: legs.dem_alone(work, positions, sim_time, n))
    for n in ranks:
        coupled_run = results.get(f"coupled_np{n}")
        gas_steps = coupled_run.gas_steps if coupled_run and coupled_run.gas_steps else estimated_gas_steps(sim_time)
        if not coupled_run:
            notes.append(f"gas alone np{n}: {gas_steps} gas steps estimated from the Courant limit (no coupled run)")
        leg(f"gas_alone_np{n}", lambda n=n, g=gas_steps: legs.gas_alone(work, sim_time, g, n))
    for n in ranks:
        leg(f"dpmfoam_np{n}", lambda n=n: legs.dpmfoam(work, positions, dpmfoam_time, n))

    def sps(key: str) -> float | None:
        return results[key].s_per_s if key in results else None

    for n in ranks:
        a, b, c, d = (sps(f"{k}_np{n}") for k in ("coupled", "dem_alone", "gas_alone", "dpmfoam"))
        figures[f"coupled_np{n}_s_per_s"] = a
        figures[f"dem_alone_np{n}_s_per_s"] = b
        figures[f"gas_alone_np{n}_s_per_s"] = c
        figures[f"dpmfoam_np{n}_s_per_s"] = d
        figures[f"overhead_np{n}"] = _ratio(a, None if b is None or c is None else b + c)
        figures[f"speedup_vs_dpmfoam_np{n}"] = _ratio(d, a)
    main = max(ranks)
    for key in ("coupled", "dem_alone", "gas_alone", "dpmfoam"):
        figures[f"{key}_s_per_s"] = figures[f"{key}_np{main}_s_per_s"]
    figures["overhead"] = figures[f"overhead_np{main}"]
    figures["speedup_vs_dpmfoam"] = figures[f"speedup_vs_dpmfoam_np{main}"]
    figures["rank_count"] = main
    figures["parallel_speedup"] = _ratio(sps("coupled_np1"), sps("coupled_np2"))
    figures["dem_alone_parallel_speedup"] = _ratio(sps("dem_alone_np1"), sps("dem_alone_np2"))
    a_main = results.get(f"coupled_np{main}")
    dem = results[f"dem_alone_np{main}"]
    figures["dem_steps"] = a_main.dem_steps if a_main else dem.dem_steps
    figures["gas_steps"] = a_main.gas_steps if a_main else results[f"gas_alone_np{main}"].gas_steps
    figures["dpmfoam_gas_steps"] = results[f"dpmfoam_np{main}"].gas_steps
    if a_main:
        t = a_main.extra["timing"]
        total = float(t.get("wall_time_s", t.get("wall_s", 0.0))) or 1.0
        figures["cost_split"] = {k: float(t[f"{k}_s"]) for k in ("dem", "gas", "coupling", "io")}
        figures["cost_split_fraction"] = {k: float(t[f"{k}_s"]) / total for k in ("dem", "gas", "coupling", "io")}
        figures["peak_rss_mb"] = t.get("peak_rss_mb")
    else:
        figures["cost_split"] = None
        figures["peak_rss_mb"] = None
    figures["targets"] = TARGETS
    figures["targets_met"] = {
        "overhead": None if figures["overhead"] is None else figures["overhead"] <= TARGETS["overhead_max"],
        "speedup_vs_dpmfoam": None if figures["speedup_vs_dpmfoam"] is None
        else figures["speedup_vs_dpmfoam"] >= TARGETS["speedup_vs_dpmfoam_min"],
        "parallel_speedup": None if figures["parallel_speedup"] is None
        else figures["parallel_speedup"] >= TARGETS["parallel_speedup_min"],
    }
    figures["sim_time"] = sim_time
    figures["dpmfoam_sim_time"] = dpmfoam_time
    figures["legs"] = {
        k: {"np": r.np, "sim_time": r.sim_time, "wall_s": r.wall_s, "s_per_s": r.s_per_s,
            "dem_steps": r.dem_steps, "gas_steps": r.gas_steps,
            **{kk: vv for kk, vv in r.extra.items() if kk != "timing"}}
        for k, r in results.items()
    }
    starved = starved_legs(results)
    figures["starved_legs"] = starved
    if starved:
        notes.append("legs slowed by other work on the machine (CPU time / (ranks x wall) below "
                     f"{MIN_CPU_UTILISATION}): " + ", ".join(f"{k} {u:.2f}" for k, u in starved.items())
                     + "; their wall times, and the ratios built on them, are not representative")
    figures["bench_wall_s"] = time.monotonic() - start
    # Other work on the machine shows up in every wall time: record it.
    figures["load_average_1min"] = {"start": load_start[0], "end": os.getloadavg()[0], "cpus": os.cpu_count()}
    figures["notes"] = notes
    return figures
