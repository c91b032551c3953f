"""Strong scaling of the coupled leg: `harness bench --ranks 1,2,4,...`.

The same coupled run (same bed, same simulated time) on each rank count, on the
beds that matter, both written through the harness's own generate path from
their specs and simulated only a few ms: the Muller U = 0.9 m/s release bed (9144
particles, 32 x 128 x 8 cells; its lattice starts to fall) and the Goldschmidt
X1 = 0.75 release bed (94,782 particles, 40 x 187 x 4 cells; seed 1's random bed in
the whole box, falling). Per rank count: wall time, the solver's own split
(timing.json: dem_s, gas_s, coupling_s, max over ranks), peak RSS per rank, the
processor grid, strong-scaling efficiency E_n = T_1 / (n T_n) and two measures of
the communication cost:

- coupling_s per coupling step (deposition, interpolation and their halo and
  reverse communication, once per gas step; coupling/README.md "Parallel design");
- the parallel overhead per DEM step, (n T_n - T_1) / n_dem_steps: the core-seconds
  a step costs on n ranks beyond its serial cost (communication, waiting, imbalance);
- cpu_ratio, the CPU seconds of all n ranks over those of the serial run: the same
  added work counted in CPU time, which a machine loaded by other work does not
  inflate the way it inflates wall times (cpu_utilisation says how loaded it was).

Rank counts above the machine's cores run oversubscribed (Open MPI
rmaps_base_oversubscribe, harness.toolchain_env): their ranks share cores, so their
wall times say nothing about scaling; they are marked "correctness only, not
timing", get no efficiency, and their final particle count and mean heights are
compared with the 1-rank run.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from harness.benchmark import legs
from harness.benchmark.legs import processor_grid
from harness.spec.derived import BoxMonitor

BED_RUNS = {"muller": ("U0.9",), "goldschmidt": ("X1_0.75",)}  # case: the release run measured
BEDS = tuple(BED_RUNS)
HEIGHT_SAMPLES = 4  # typeHeights samples over the leg: the last one is compared across rank counts
CORRECTNESS_ONLY = "correctness only, not timing"


@dataclass(frozen=True)
class ScalingBed:
    """A bed of the scaling study: writes its run folder for a rank count."""

    name: str
    n_particles: int
    n_cells: int
    sim_time: float
    grid: Callable[[int], tuple[int, int, int]]
    write: Callable[[Path, int], None]


def case_bed(case: str, run_prefix: str, sim_time: float, log: Callable[[str], None]) -> ScalingBed:
    """The first release run of a case whose id starts with run_prefix, as `harness
    generate --tier release` writes it (its bed, mesh, inlet and grid rule), ended at
    sim_time; only the typeHeights monitor is kept, sampled HEIGHT_SAMPLES times. The
    release write interval (1 s) is left: no field write in a few ms."""
    from harness.run_folder.generate import decomposition, initial_bed, tier_runs, write_run_folder

    spec_file, run = next((p, r) for p, r in tier_runs("release", case) if r.run_id.startswith(run_prefix))
    heights = BoxMonitor(name="typeHeights", type="particleTypeHeight", quantity="mean_height",
                         interval=sim_time / HEIGHT_SAMPLES)
    short = replace(run, end_time=sim_time, monitors=[heights])
    log(f"[bench] seeding the {case} {run.run_id} bed ({run.n_particles} particles) ...")
    bed = initial_bed(short)

    def grid(np_: int) -> tuple[int, int, int]:
        return decomposition(np_, short)

    def write(folder: Path, np_: int) -> None:
        write_run_folder(folder, short, spec_file, np_, bed)

    return ScalingBed(f"{case}_{run.run_id}", run.n_particles, run.n_cells, sim_time, grid, write)


def run_leg(bed: ScalingBed, work: Path, np_: int, repeat: int) -> legs.LegResult:
    """The bed's run folder written, prepared (blockMesh, decomposePar: not timed) and
    solved from t = 0, `repeat` times; the run of median wall time is kept, with
    every wall time in extra["wall_s_repeats"]."""
    folder = work / f"scaling_{bed.name}_np{np_}"
    runs: list[legs.LegResult] = []
    for k in range(repeat):
        shutil.rmtree(folder, ignore_errors=True)
        bed.write(folder, np_)
        r = legs.coupled_in(folder, bed.sim_time, np_, f"{bed.name} np{np_} ({k + 1}/{repeat})")
        r.extra["final_heights"] = _heights(folder)
        runs.append(r)
    kept = sorted(runs, key=lambda x: x.wall_s)[(len(runs) - 1) // 2]
    kept.extra["wall_s_repeats"] = [x.wall_s for x in runs]
    return kept


def _heights(folder: Path) -> dict[str, float]:
    """The last typeHeights row: n_t and ymean_t per particle type."""
    path = folder / "monitors" / "typeHeights.csv"
    if not path.is_file():
        return {}
    lines = path.read_text().splitlines()
    if len(lines) < 2:
        return {}
    return dict(zip(lines[0].split(","), (float(v) for v in lines[-1].split(","))))


def scaling_row(r: legs.LegResult, serial: legs.LegResult | None, cores: int) -> dict[str, object]:
    """The figures of one rank count (serial: the 1-rank leg of the same bed)."""
    t = r.extra["timing"]
    assert isinstance(t, dict)
    walls = [float(w) for w in r.extra.get("wall_s_repeats", [r.wall_s])]  # type: ignore[union-attr]
    oversubscribed = r.np > cores
    rss = [float(v) for v in t.get("peak_rss_mb", [])]
    gas_steps, dem_steps = int(t["n_gas_steps"]), int(t["n_dem_steps"])
    row: dict[str, object] = {
        "ranks": r.np, "grid": list(r.extra["grid"]), "oversubscribed": oversubscribed,  # type: ignore[arg-type]
        "note": CORRECTNESS_ONLY if oversubscribed else "",
        "wall_s": r.wall_s, "wall_s_repeats": walls,
        "wall_s_spread": (max(walls) - min(walls)) / min(walls) if len(walls) > 1 else None,
        "solver_wall_s": float(t["wall_time_s"]),
        "dem_s": float(t["dem_s"]), "gas_s": float(t["gas_s"]), "coupling_s": float(t["coupling_s"]),
        "io_s": float(t["io_s"]),
        "n_dem_steps": dem_steps, "n_gas_steps": gas_steps,
        "coupling_ms_per_step": 1e3 * float(t["coupling_s"]) / max(1, gas_steps),
        "peak_rss_mb_per_rank": rss, "peak_rss_mb_max": max(rss) if rss else None,
        "cpu_s": r.extra.get("cpu_s"), "cpu_utilisation": r.extra.get("cpu_utilisation"),
        "final_heights": r.extra.get("final_heights", {}),
        "efficiency": None, "speedup": None, "overhead_ms_per_dem_step": None, "cpu_ratio": None,
        "same_as_serial": None,
    }
    if serial is not None:
        if not oversubscribed and serial.np <= cores:
            row["speedup"] = serial.wall_s / r.wall_s
            row["efficiency"] = serial.wall_s / (r.np * r.wall_s)
            row["overhead_ms_per_dem_step"] = 1e3 * (r.np * r.wall_s - serial.wall_s) / max(1, dem_steps)
        cpu_n, cpu_1 = r.extra.get("cpu_s"), serial.extra.get("cpu_s")
        if isinstance(cpu_n, float) and isinstance(cpu_1, float) and cpu_1 > 0:
            # CPU seconds of all ranks over the serial run's: the work a decomposition adds
            # (halo exchange, reductions, spinning at waits); independent of how many
            # cores the machine lent, so it means something on a loaded machine too
            row["cpu_ratio"] = cpu_n / cpu_1
        row["same_as_serial"] = None if serial is r else same_bed(r.extra.get("final_heights", {}), serial.extra.get("final_heights", {}))  # type: ignore[arg-type]
    return row


# Final mean heights after a few ms on different grids differ by round-off and by the
# linear-solver tolerance of the generated runs, grown by the contacts: measured 3e-11
# relative (Goldschmidt X1_0.75, 0.5 ms, 2 vs 1 rank). 1e-6 leaves room for longer legs
# and a collapsing Muller lattice; a lost particle shows in the counts, compared exactly.
HEIGHT_RTOL = 1e-6


def same_bed(a: dict[str, float], b: dict[str, float]) -> bool | None:
    """Same particle count per type, same mean heights to HEIGHT_RTOL; None if unknown."""
    if not a or not b or a.keys() != b.keys():
        return None
    for k in a:
        if k.startswith("n_") and a[k] != b[k]:
            return False
        if k.startswith("ymean_") and not np.isclose(a[k], b[k], rtol=HEIGHT_RTOL, atol=0.0):
            return False
    return True


def run_scaling(work: Path, beds: tuple[str, ...], ranks: tuple[int, ...], muller_time: float,
                goldschmidt_time: float, repeat: int, log: Callable[[str], None]) -> dict[str, object]:
    """Figures per bed: {bed: {n_particles, n_cells, sim_time, rows: [...]}}."""
    cores = os.cpu_count() or 1
    out: dict[str, object] = {}
    for name in beds:
        bed = case_bed(name, *BED_RUNS[name], muller_time if name == "muller" else goldschmidt_time, log)
        results: dict[int, legs.LegResult] = {}
        for n in ranks:
            n_repeat = repeat if n <= cores else 1
            log(f"[bench] scaling {bed.name} np{n} grid {bed.grid(n)}"
                + (f" ({CORRECTNESS_ONLY}: {n} ranks on {cores} cores)" if n > cores else f" x{n_repeat}") + " ...")
            r = run_leg(bed, work, n, n_repeat)
            r.extra["grid"] = bed.grid(n)
            results[n] = r
            row = scaling_row(r, results.get(1), cores)
            log(f"[bench] scaling {bed.name} np{n}: wall {row['wall_s_repeats']} s, dem {row['dem_s']:.1f} "
                f"gas {row['gas_s']:.1f} coupling {row['coupling_s']:.2f} s, {row['n_gas_steps']} gas steps, "
                f"RSS {row['peak_rss_mb_per_rank']} MB, CPU {row['cpu_s']} s "
                f"(utilisation {row['cpu_utilisation']}), final {row['final_heights']}")
        serial = results.get(1)
        out[bed.name] = {
            "n_particles": bed.n_particles, "n_cells": bed.n_cells, "sim_time": bed.sim_time, "cores": cores,
            "rows": [scaling_row(results[n], serial, cores) for n in ranks],
        }
    return out


def format_table(scaling: dict[str, object]) -> list[str]:
    """Plain-text table of run_scaling's figures, one block per bed."""
    lines: list[str] = []
    for name, block in scaling.items():
        assert isinstance(block, dict)
        lines.append(f"scaling {name}: {block['n_particles']} particles, {block['n_cells']} cells, "
                     f"{block['sim_time']:g} s simulated, {block['cores']} cores")
        lines.append(f"  {'ranks':>5} {'grid':>7} {'wall s':>8} {'spread':>7} {'dem s':>8} {'gas s':>8} "
                     f"{'coupl s':>8} {'coupl ms/step':>13} {'RSS MB/rank':>11} {'eff.':>5} "
                     f"{'ovh ms/DEM step':>15} {'CPU util':>8} {'CPU/CPU1':>8}  note")
        for row in block["rows"]:
            def f(v: object, spec: str) -> str:
                return "-" if v is None else format(v, spec)
            grid = "x".join(str(g) for g in row["grid"])
            same = row["same_as_serial"]
            note = row["note"] + ("" if same is None else (", same bed as 1 rank" if same else ", DIFFERS from 1 rank"))
            lines.append(
                f"  {row['ranks']:>5} {grid:>7} {row['wall_s']:>8.1f} {f(row['wall_s_spread'], '.0%'):>7} "
                f"{row['dem_s']:>8.1f} {row['gas_s']:>8.1f} {row['coupling_s']:>8.2f} "
                f"{row['coupling_ms_per_step']:>13.2f} {f(row['peak_rss_mb_max'], '.0f'):>11} "
                f"{f(row['efficiency'], '.2f'):>5} {f(row['overhead_ms_per_dem_step'], '.3f'):>15} "
                f"{f(row['cpu_utilisation'], '.2f'):>8} {f(row['cpu_ratio'], '.2f'):>8}  {note.strip(', ')}")
    return lines
