"""A second code beside the experiment: another CFD-DEM code's profiles of the same bed,
compared with the same experimental points as this project's, on a common range.

sediFoam (OpenFOAM + LAMMPS) keeps time-averaged profiles of the Müller bed next to the
MRI files it was validated against (cases/muller/data.yaml, ``kind: second_code``;
fetched by `harness data fetch` into ``<data dir>/muller/sediFoam/``). They are another
code's results, not measurements: nothing here puts them in an "experiment" block.

Both codes are compared with the experimental points on COMMON_RANGE_M only: below about
3.5 mm and above 40.5 mm from a wall sediFoam's sampled profiles fall towards the wall
value of the sampling, not the bed's (validation-data README, "Code-to-code reference"),
and expMueller06's profiles start at 4 mm. The figures are postproc/agreement.py's
(agreement_metrics): RMS difference, mean bias (code - experiment) and the share of
experimental points inside the code's 95 % CI (sediFoam gives no CI: None).

``python -m postproc.second_code RESULTS_JSON --out FILE`` writes the comparison of every
profile of a results.json that has an experiment block and a second-code file.
"""

from __future__ import annotations

import argparse
import csv
import datetime as _dt
import glob
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from contracts.results import to_json_safe, write_json_atomic
from postproc.agreement import (_ELEVATION_IN_NAME, DataSource, FloatArray, agreement_metrics, condition_tags,
                                data_dir)

COMMON_RANGE_M = (0.004, 0.040)
SCHEMA = 1


@dataclass(frozen=True)
class SecondCodeSource:
    """Which file of which code gives a simulated quantity, and how to read it.

    ``pattern`` as in postproc/agreement.py (``{tag}``: the run's condition tag, the file
    name carries ``_y<elevation>mm``); ``column`` the CSV column that is the quantity, or
    its complement when ``complement`` (1 - value: a particle volume fraction read as
    void fraction)."""

    case: str
    quantity: str
    code: str
    label: str  # how the report names it: a simulation, never data
    pattern: str
    column: str
    complement: bool = False
    tag_prefixes: tuple[str, ...] = ("U",)
    max_elevation_gap: float = 0.003


SEDIFOAM = "sediFoam"
SEDIFOAM_LABEL = "sediFoam (CFD-DEM, second code)"
SOURCES: tuple[SecondCodeSource, ...] = (
    SecondCodeSource("muller", "void_fraction", SEDIFOAM, SEDIFOAM_LABEL,
                     "muller/sediFoam/{tag}_particle_fraction_y*mm.csv", "particle_volume_fraction", complement=True),
    SecondCodeSource("muller", "particle_vertical_velocity", SEDIFOAM, SEDIFOAM_LABEL,
                     "muller/sediFoam/{tag}_particle_velocity_y*mm.csv", "Uy_m_per_s"),
)


@dataclass(frozen=True)
class SecondCodeProfile:
    code: str
    label: str
    file: str  # relative to the data directory
    column: str  # what was read ("1 - particle_volume_fraction" for a complement)
    elevation: float | None  # m, from the file name
    x: FloatArray  # m
    value: FloatArray


def read_profile(path: Path, source: SecondCodeSource, root: Path) -> SecondCodeProfile:
    """A second-code CSV (header line, x_m first) -> its profile of ``source.quantity``."""
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r]
    header = [h.strip() for h in rows[0]]
    if header[0] != "x_m" or source.column not in header:
        raise ValueError(f"{path}: expected columns x_m and {source.column}, found {header}")
    k = header.index(source.column)
    data = np.array([[float(r[0]), float(r[k])] for r in rows[1:]], dtype=float)
    data = data[np.argsort(data[:, 0], kind="stable")]
    value = 1.0 - data[:, 1] if source.complement else data[:, 1]
    m = _ELEVATION_IN_NAME.search(path.name)
    return SecondCodeProfile(source.code, source.label, str(path.relative_to(root)),
                             f"1 - {source.column}" if source.complement else source.column,
                             float(m.group(1)) * 1e-3 if m else None, data[:, 0], value)


def find_profile(case: str, quantity: str, run_id: str, conditions: Mapping[str, Any], elevation: float | None,
                 root: Path | None = None) -> SecondCodeProfile | None:
    """The second code's profile of a simulated quantity at the nearest elevation, or None."""
    root = root if root is not None else data_dir()
    if root is None or not root.is_dir() or elevation is None:
        return None
    for source in SOURCES:
        if source.case != case or source.quantity != quantity:
            continue
        tags = condition_tags(run_id, conditions, DataSource(case, quantity, source.pattern, source.tag_prefixes))
        for tag in tags:
            by_gap = []
            for f in sorted(glob.glob(str(root / source.pattern.format(tag=glob.escape(tag))))):
                m = _ELEVATION_IN_NAME.search(Path(f).name)
                if m:
                    by_gap.append((abs(float(m.group(1)) * 1e-3 - elevation), f))
            if by_gap:
                gap, best = min(by_gap)
                if gap <= source.max_elevation_gap:
                    return read_profile(Path(best), source, root)
    return None


def _metrics(x: FloatArray, value: FloatArray, ci95: FloatArray | None, exp_x: FloatArray,
             exp_value: FloatArray) -> dict[str, Any]:
    m = agreement_metrics(x, value, ci95, exp_x, exp_value)
    return {k: m[k] for k in ("n_points", "rms_difference", "mean_bias", "fraction_inside_ci")}


def compare_codes(quantity: Mapping[str, Any], second: SecondCodeProfile,
                  common_range: tuple[float, float] = COMMON_RANGE_M) -> dict[str, Any]:
    """Both codes against the experimental points of ``quantity``'s experiment block that
    lie on ``common_range`` (m): each code's agreement figures, and the RMS difference of
    the two codes from each other at those points."""
    exp = quantity["experiment"]
    ex, ev = np.asarray(exp["x"], dtype=float), np.asarray(exp["value"], dtype=float)
    lo, hi = common_range
    on = (ex >= lo) & (ex <= hi)
    sx, sm = np.asarray(quantity["x"], dtype=float), np.asarray(quantity["mean"], dtype=float)
    sc = None if quantity.get("ci95") is None else np.asarray(
        [np.nan if c is None else c for c in quantity["ci95"]], dtype=float)
    ours = _metrics(sx, sm, sc, ex[on], ev[on])
    theirs = _metrics(second.x, second.value, None, ex[on], ev[on])
    # the codes against each other where both cover the experimental points
    covered = on & (ex >= max(sx.min(), second.x.min())) & (ex <= min(sx.max(), second.x.max()))
    between = (np.interp(ex[covered], sx[np.argsort(sx)], sm[np.argsort(sx)])
               - np.interp(ex[covered], second.x, second.value))
    return {
        "case": None, "run_id": None,  # filled by the caller
        "name": quantity.get("name"), "quantity": quantity.get("quantity"), "unit": quantity.get("unit"),
        "elevation": quantity.get("elevation"), "experiment_file": exp.get("file"),
        "range_m": [lo, hi], "n_experiment_points": int(ex.size), "n_points_in_range": int(on.sum()),
        "this_code": ours,
        "second_code": {"code": second.code, "label": second.label, "file": second.file, "column": second.column,
                        "elevation": second.elevation, "x": second.x.tolist(), "value": second.value.tolist(),
                        **theirs},
        "rms_between_codes": float(np.sqrt(np.mean(between**2))) if between.size else None,
    }


def compare_results(results: Mapping[str, Any], root: Path | None = None,
                    common_range: tuple[float, float] = COMMON_RANGE_M) -> list[dict[str, Any]]:
    """Every profile of a results.json with an experiment block and a second-code file."""
    out = []
    for run in results.get("runs") or []:
        for q in run.get("quantities") or []:
            exp = q.get("experiment") or {}
            if q.get("kind") != "profile" or not exp.get("x") or exp.get("comparable_with_experiment") is False:
                continue
            second = find_profile(str(run.get("case")), str(q.get("quantity")), str(run.get("run_id")),
                                  run.get("conditions") or {}, q.get("elevation"), root)
            if second is None:
                continue
            row = compare_codes(q, second, common_range)
            row.update(case=run.get("case"), run_id=run.get("run_id"))
            out.append(row)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m postproc.second_code", description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a results.json with experiment blocks (a comparable tier's)")
    parser.add_argument("--out", type=Path, required=True, help="the comparison file to write (JSON)")
    args = parser.parse_args(argv)
    import json

    root = data_dir()
    rows = compare_results(json.loads(args.results.read_text()), root)
    if not rows:
        print(f"postproc.second_code: no profile of {args.results} has both an experiment block and a second-code "
              f"file in {root}", file=sys.stderr)
        return 1
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_json_atomic(args.out, to_json_safe({
        "schema": SCHEMA, "results": str(args.results), "data_dir": str(root), "range_m": list(COMMON_RANGE_M),
        "made": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"), "comparisons": rows}))
    print(f"wrote {args.out}: {len(rows)} profiles, both codes against the experiment on "
          f"{1e3 * COMMON_RANGE_M[0]:g}-{1e3 * COMMON_RANGE_M[1]:g} mm")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
