"""`harness calibrate`: measure this machine's cost-model coefficients"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import socket
import sys
from collections.abc import Callable
from pathlib import Path

from harness.cost.calibration_file import CostCalibration, default_path, write_calibration
from harness.cost.model import BedState, CostCoefficients
from harness.toolchain_env import REPO_ROOT

HELP = "measure this machine's cost-model coefficients (short coupled runs) -> cost calibration file"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, help=f"calibration file (default {default_path()})")
    parser.add_argument("--sim-time", type=float, default=0.03, metavar="S",
                        help="simulated seconds of each workload (default 0.03)")
    parser.add_argument("--work", type=Path, default=REPO_ROOT / ".cache" / "calibrate" / "runs",
                        help="where the workload run folders are written (kept for inspection)")
    parser.add_argument("--alone", action="store_true",
                        help="time each workload alone on the machine (default: beside one copy of it per other "
                             "core, all cores busy, as a campaign runs)")
    parser.add_argument("--bed-states-from", type=Path, action="append", default=[], metavar="CAMPAIGN",
                        help="also measure the bed state (contact pairs, gas speed) of every finished run of this "
                             "campaign folder, to price later runs of the same case and condition (repeatable)")
    parser.add_argument("--bed-states-only", action="store_true",
                        help="keep the calibration file's coefficients and only add (or replace) the bed states of "
                             "--bed-states-from (what `make nightly` does after each night)")


def run(args: argparse.Namespace) -> int:
    from harness.cost.model import fit
    from harness.cost.workloads import DEFAULT_WORKLOADS, measure
    from harness.execution.campaign_manifest import git_info

    def log(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    out: Path = args.out or default_path()
    if _missing_campaign(args.bed_states_from, log):
        return 2
    if args.bed_states_only:
        return _update_bed_states(out, args.bed_states_from, log)
    from harness.cost.machine_calibration import measure as machine_measure
    from harness.cost.workloads import children_cpu_s

    def machine_calibration() -> tuple[float, float]:
        """(wall calibration_s, CPU seconds per copy): the same workload harness/cost/machine_calibration.py
        times for every campaign; its CPU time does not depend on the load."""
        cpu0 = children_cpu_s()
        cal = machine_measure()
        return cal.calibration_s, (children_cpu_s() - cpu0) / (cal.copies * cal.repeats)

    load_start = os.getloadavg()[0]
    log("[calibrate] machine calibration (harness/cost/machine_calibration.py) before the workloads ...")
    before_wall, before = machine_calibration()
    companions = 0 if args.alone else max(0, (os.cpu_count() or 1) - 1)
    workloads = measure(args.work, args.sim_time, DEFAULT_WORKLOADS, log, companions)
    log("[calibrate] machine calibration after the workloads ...")
    after_wall, after = machine_calibration()
    log(f"[calibrate] machine calibration: CPU {before:.2f} s before, {after:.2f} s after per copy "
        f"(wall {before_wall:.2f} s, {after_wall:.2f} s)")
    coefficients = fit(workloads)
    bed_states = _measure_bed_states(args.bed_states_from, coefficients, log)
    cal = CostCalibration(
        host=socket.gethostname(), date=dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"),
        commit=git_info(REPO_ROOT).commit or "unknown", cores=os.cpu_count() or 1,
        load_average_1min=[load_start, os.getloadavg()[0]],
        measured=(f"one smoke-tier run per case ({', '.join('/'.join(k) for k in DEFAULT_WORKLOADS)}), "
                  f"{args.sim_time:g} s simulated each on 1 rank beside {companions} companion cop"
                  f"{'y' if companions == 1 else 'ies'} of it (the other cores busy, as in a campaign), "
                  "timing.json split of the coupled solver times the "
                  "CPU share the run got (CPU s / wall s); "
                  "contact pairs: LIGGGHTS compute contact/atom (sum / 2) on the initial bed and the final "
                  "restart, mean of the two; coefficients by non-negative least squares on relative errors "
                  "(harness/cost/model.py)"),
        machine_calibration_s=0.5 * (before + after), workloads=workloads, coefficients=coefficients,
        bed_states=bed_states,
    )
    write_calibration(out, cal)
    c = coefficients
    print(f"cost calibration written to {out} (host {cal.host}, {cal.date}, commit {cal.commit})")
    print(f"  DEM        {c.dem_s_per_particle_step:.3g} core-s per particle-step, "
          f"{c.dem_s_per_pair_step:.3g} per contact-pair step "
          f"(packing estimate {c.contact_pairs_per_particle:.2f} pairs per particle)")
    print("  gas        " + ", ".join(f"{s} {v:.3g}" for s, v in c.gas_s_per_cell_step.items())
          + " core-s per cell-step")
    print(f"  coupling   {c.coupling_s_per_cell_step:.3g} core-s per cell-step + "
          f"{c.coupling_s_per_particle_step:.3g} per particle-gas-step")
    print(f"  machine calibration {cal.machine_calibration_s:.2f} CPU s per copy (mean of {before:.2f} before, "
          f"{after:.2f} after; wall {before_wall:.2f} s and {after_wall:.2f} s: load factors "
          f"{before_wall / before:.2f}, {after_wall / after:.2f})")
    print(f"  start-up   {c.startup_s:.2f} s per solver run; Courant velocity factor "
          f"{c.courant_velocity_factor:.2f} x the superficial inlet velocity")
    print(f"  bed states {len(bed_states)} measured runs" + (
        f" from {', '.join(str(p) for p in args.bed_states_from)}" if bed_states else
        " (runs priced with the packing estimate; see --bed-states-from)"))
    return 0


def _update_bed_states(out: Path, campaigns: list[Path], log: Callable[[str], None]) -> int:
    """The bed states of campaigns into an existing calibration, its coefficients kept."""
    from harness.cost.calibration_file import CostCalibrationError, read_calibration

    if not campaigns:
        log("harness calibrate: error: --bed-states-only needs --bed-states-from CAMPAIGN")
        return 2
    try:
        cal = read_calibration(out)
    except CostCalibrationError as exc:
        log(f"harness calibrate: error: no calibration to add bed states to: {exc}")
        return 2
    states = {**cal.bed_states, **_measure_bed_states(campaigns, cal.coefficients, log)}
    write_calibration(out, cal.model_copy(update={"bed_states": states}))
    print(f"bed states of {', '.join(str(c) for c in campaigns)} written to {out} "
          f"({len(states)} runs in all; coefficients of {cal.date} kept)")
    return 0


def _missing_campaign(campaigns: list[Path], log: Callable[[str], None]) -> bool:
    """Said before anything is measured: a --bed-states-from folder that is not there."""
    for campaign in campaigns:
        if not campaign.is_dir():
            log(f"harness calibrate: error: {campaign}: no such campaign folder")
            return True
    return False


def _measure_bed_states(campaigns: list[Path], coefficients: CostCoefficients,
                        log: Callable[[str], None]) -> dict[str, BedState]:
    """The bed states of every finished run of the campaigns, later campaigns winning."""
    from harness.cost.bed_states import measure_campaign

    states: dict[str, BedState] = {}
    for campaign in campaigns:
        states.update(measure_campaign(campaign, coefficients, log))
    return states
