"""Agreement of simulated profiles and curves with the experimental data.

contracts/RESULTS.md, "Experiment block": interpolate the simulated profile to the experimental abscissae,
then report the RMS difference, the mean bias (simulation minus experiment) and the
share of experimental points inside the simulated 95 % CI band.

The data files live in the data directory ($HARNESS_DATA_DIR, default
<repo>/../shared/validation-data) and are never copied into the repository. Which file
belongs to which simulated quantity is the declarative table DATA_SOURCES below; a
missing file is not an error, the quantity then has no "experiment" block.
"""

from __future__ import annotations

import csv
import glob
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

REPO_ROOT = Path(__file__).resolve().parents[1]
DATA_DIR_ENV = "HARNESS_DATA_DIR"

# Unit suffixes of abscissa column names (x_m, x_mm, t_s, ...) -> factor to SI.
_ABSCISSA_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "s": 1.0, "ms": 1e-3}
_ELEVATION_IN_NAME = re.compile(r"_y(\d+(?:\.\d+)?)mm")
# Value units a header may name, per SI unit: suffix -> (scale, offset) to SI, value_SI = scale v + offset.
_VALUE_UNITS: dict[str, dict[str, tuple[float, float]]] = {
    "K": {"K": (1.0, 0.0), "C": (1.0, 273.15), "degC": (1.0, 273.15)},
}


@dataclass(frozen=True)
class DataSource:
    """One row of the quantity -> data-file table.

    ``pattern`` is a glob relative to the data directory with ``{tag}`` standing for the
    run's condition tag: the run id, the replicate group, or a prefix from
    ``tag_prefixes`` followed by a numeric condition value (U0.6, X1_0.25). Profiles carry
    ``_y<elevation>mm`` in the file name and the file whose elevation is nearest to the
    monitor's is chosen, if within ``max_elevation_gap`` (m).
    """

    case: str
    quantity: str
    pattern: str
    tag_prefixes: tuple[str, ...] = ()
    max_elevation_gap: float = 0.003
    # The value's SI unit when the file must name its unit in the header (temperature: K
    # or degrees Celsius, `temperature_K` / `temperature_C`); None for unitless or SI-only values.
    value_unit: str | None = None


# Muller: the files of /work/shared/validation-data/README.md. The other cases have no
# data today; these rows say where a user drops a file (columns: abscissa first, e.g.
# x_m or t_s, then the value) for the comparison to appear without code changes.
DATA_SOURCES: tuple[DataSource, ...] = (
    DataSource("muller", "void_fraction", "muller/{tag}_voidfraction_y*mm.csv", ("U",)),
    DataSource("muller", "particle_vertical_velocity", "muller/{tag}_velocity_y*mm.csv", ("U",)),
    DataSource("link", "particle_vertical_velocity", "link/{tag}_velocity_y*mm.csv"),
    DataSource("link", "particle_vertical_velocity_std", "link/{tag}_velocity_std_y*mm.csv"),
    DataSource("goldschmidt", "segregation_index", "goldschmidt/{tag}_segregation_index.csv", ("X1_",)),
    DataSource("patil", "particle_temperature", "patil/{tag}_temperature.csv", value_unit="K"),
    DataSource("li_janssen", "particle_temperature", "li_janssen/{tag}_temperature.csv", value_unit="K"),
)


@dataclass(frozen=True)
class ExperimentData:
    file: str  # relative to the data directory
    x: FloatArray  # abscissa in SI (m for profiles, s for curves)
    value: FloatArray
    x_column: str
    value_column: str
    # the experimental interval per point, when the file gives one (an uncertainty
    # column: value -/+ u; or a lower/upper envelope, e.g. of replicate experiments)
    lower: FloatArray | None = None
    upper: FloatArray | None = None
    interval: str | None = None  # "uncertainty" | "envelope" | None
    interval_columns: tuple[str, ...] = ()
    value_unit: str | None = None  # SI unit of value/lower/upper after conversion (K), when the source names one
    value_unit_in_file: str | None = None  # the unit the header gave (K, C, degC)


def data_dir() -> Path | None:
    """$HARNESS_DATA_DIR, else <repo>/../shared/validation-data when it exists, else None."""
    env = os.environ.get(DATA_DIR_ENV)
    if env:
        return Path(env)
    default = REPO_ROOT.parent / "shared" / "validation-data"
    return default if default.is_dir() else None


def _role(column: str) -> str | None:
    """'uncertainty', 'lower' or 'upper' for an interval column (``u``, ``uncertainty``,
    ``<value>_uncertainty``, ``lower``, ``<value>_lower``, ...), else None."""
    name = column.lower()
    for role, words in (("uncertainty", ("uncertainty", "u")), ("lower", ("lower", "lo")), ("upper", ("upper", "hi"))):
        if name in words or any(name.endswith("_" + w) for w in words if len(w) > 2):
            return role
    return None


def header_value_unit(path: Path, header: Sequence[str], columns: Sequence[int], si_unit: str) -> tuple[float, float, str]:
    """(scale, offset, unit) of the value columns, from the unit suffix the header must give
    (`temperature_C`, `temperature_K_lower`, ...); all value and envelope columns share one unit."""
    units = _VALUE_UNITS[si_unit]
    pattern = re.compile(r"_(" + "|".join(map(re.escape, units)) + r")(?:_|$)")
    found = {m.group(1) for i in columns if (m := pattern.search(header[i]))}
    names = " or ".join(f"'<name>_{u}'" for u in units)
    if not found:
        raise ValueError(f"{path}: the header does not say the unit of {[header[i] for i in columns]}: "
                         f"name it in the column ({names})")
    if len(found) > 1:
        raise ValueError(f"{path}: the value columns {[header[i] for i in columns]} mix units {sorted(found)}")
    unit = found.pop()
    scale, offset = units[unit]
    return scale, offset, unit


def read_experiment_csv(path: Path, root: Path | None = None, value_unit: str | None = None) -> ExperimentData:
    """Read a data CSV: header line, abscissa column (x_*/t_*, unit from its suffix), value
    column, and optionally an uncertainty column or a lower and an upper envelope column
    (contracts/RESULTS.md). An envelope without a value column has its mid-point as value.

    With ``value_unit`` (the SI unit of the simulated quantity, K for a temperature) the value
    and envelope columns must name their unit (`temperature_K`, `temperature_C`) and are
    converted to it; an uncertainty column is a difference and is only scaled."""
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    if len(rows) < 2:
        raise ValueError(f"{path}: needs a header line and at least one data row")
    header = [h.strip() for h in rows[0]]
    x_col = next((i for i, h in enumerate(header) if re.match(r"^[xt](_|$)", h)), None)
    if x_col is None:
        raise ValueError(f"{path}: no abscissa column (x_m, x_mm, t_s, ...) in header {header}")
    roles = {i: _role(h) for i, h in enumerate(header) if i != x_col}
    by_role = {role: i for i, role in roles.items() if role is not None}
    v_col = next((i for i, role in roles.items() if role is None), None)
    if "uncertainty" in by_role and ("lower" in by_role or "upper" in by_role):
        raise ValueError(f"{path}: give an uncertainty column or a lower/upper envelope, not both ({header})")
    if ("lower" in by_role) != ("upper" in by_role):
        raise ValueError(f"{path}: an envelope needs both a lower and an upper column ({header})")
    if v_col is None and "lower" not in by_role:
        raise ValueError(f"{path}: no value column in header {header}")
    unit = header[x_col].partition("_")[2] or ("m" if header[x_col].startswith("x") else "s")
    if unit not in _ABSCISSA_UNITS:
        raise ValueError(f"{path}: unknown unit {unit!r} of column {header[x_col]!r}")
    used = [x_col] + ([v_col] if v_col is not None else []) + sorted(by_role.values())
    try:
        data = np.array([[float(r[i]) for i in used] for r in rows[1:]], dtype=float)
    except (ValueError, IndexError) as err:
        raise ValueError(f"{path}: not a number table with the columns {header}: {err}") from None
    order = np.argsort(data[:, 0], kind="stable")
    data = data[order]
    col = {i: k for k, i in enumerate(used)}
    lower = upper = None
    interval = None
    if "uncertainty" in by_role:
        u = np.abs(data[:, col[by_role["uncertainty"]]])
        value = data[:, col[v_col]]  # type: ignore[index]
        lower, upper, interval = value - u, value + u, "uncertainty"
    elif "lower" in by_role:
        lower, upper = data[:, col[by_role["lower"]]], data[:, col[by_role["upper"]]]
        if np.any(lower > upper):
            raise ValueError(f"{path}: lower envelope above the upper one")
        value = data[:, col[v_col]] if v_col is not None else 0.5 * (lower + upper)
        interval = "envelope"
    else:
        value = data[:, col[v_col]]  # type: ignore[index]
    unit_in_file = None
    if value_unit is not None:
        value_columns = ([v_col] if v_col is not None else []) + [by_role[r] for r in ("lower", "upper") if r in by_role]
        scale, offset, unit_in_file = header_value_unit(path, header, value_columns, value_unit)
        value = scale * value + offset
        if interval == "uncertainty":
            lower, upper = value - scale * u, value + scale * u
        elif lower is not None and upper is not None:
            lower, upper = scale * lower + offset, scale * upper + offset
    name = str(path.relative_to(root)) if root is not None else str(path)
    return ExperimentData(
        file=name,
        x=data[:, 0] * _ABSCISSA_UNITS[unit],
        value=value,
        x_column=header[x_col],
        value_column=header[v_col] if v_col is not None else "mid-point of the envelope",
        lower=lower, upper=upper, interval=interval,
        interval_columns=tuple(header[i] for i in sorted(by_role.values())),
        value_unit=value_unit, value_unit_in_file=unit_in_file,
    )


def condition_tags(run_id: str, conditions: Mapping[str, Any], source: DataSource, extra: Sequence[str] = ()) -> list[str]:
    """Candidate tags naming a run's condition in data-file names, most specific first."""
    tags = [run_id, *extra]
    for value in conditions.values():
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            tags += [f"{prefix}{value:g}" for prefix in source.tag_prefixes]
    return list(dict.fromkeys(tags))


def find_experiment(
    case: str,
    quantity: str,
    run_id: str,
    conditions: Mapping[str, Any],
    elevation: float | None = None,
    extra_tags: Sequence[str] = (),
    root: Path | None = None,
) -> ExperimentData | None:
    """The data file for a simulated quantity, or None when there is none."""
    root = root if root is not None else data_dir()
    if root is None or not root.is_dir():
        return None
    for source in DATA_SOURCES:
        if source.case != case or source.quantity != quantity:
            continue
        for tag in condition_tags(run_id, conditions, source, extra_tags):
            files = sorted(glob.glob(str(root / source.pattern.format(tag=glob.escape(tag)))))
            if not files:
                continue
            if elevation is None:
                return read_experiment_csv(Path(files[0]), root, source.value_unit)
            by_gap = []
            for f in files:
                m = _ELEVATION_IN_NAME.search(Path(f).name)
                if m:
                    by_gap.append((abs(float(m.group(1)) * 1e-3 - elevation), f))
            if by_gap:
                gap, best = min(by_gap)
                if gap <= source.max_elevation_gap:
                    return read_experiment_csv(Path(best), root, source.value_unit)
    return None


def agreement_metrics(
    sim_x: ArrayLike, sim_mean: ArrayLike, sim_ci95: ArrayLike | None, exp_x: ArrayLike, exp_value: ArrayLike,
    exp_lower: ArrayLike | None = None, exp_upper: ArrayLike | None = None,
) -> dict[str, Any]:
    """RMS difference, mean bias (sim - exp) and share of experimental points that agree.

    The simulated mean and CI half-width are interpolated linearly to the experimental
    abscissae; experimental points outside the simulated abscissa range are not
    extrapolated to but counted in n_outside_range. Simulated points with nan mean are
    left out of the interpolation.

    A point agrees when the simulated 95 % CI [m - c, m + c] and the experimental interval
    [lower, upper] overlap; without an experimental interval that is |m - value| <= c.
    fraction_inside_ci is the share of agreeing points; it is None when neither side has an
    interval (a single-run curve against bare points). A curve without CI against an
    experimental interval counts the points where the simulated mean lies inside it.
    """
    sx = np.asarray(sim_x, dtype=float)
    sm = np.asarray(sim_mean, dtype=float)
    ok = ~np.isnan(sm)
    sx, sm = sx[ok], sm[ok]
    sc = None if sim_ci95 is None else np.asarray(sim_ci95, dtype=float)[ok]
    order = np.argsort(sx)
    sx, sm = sx[order], sm[order]
    ex = np.asarray(exp_x, dtype=float)
    ev = np.asarray(exp_value, dtype=float)
    has_interval = exp_lower is not None and exp_upper is not None
    lo = np.asarray(exp_lower, dtype=float) if has_interval else ev
    hi = np.asarray(exp_upper, dtype=float) if has_interval else ev
    inside_range = (ex >= sx.min()) & (ex <= sx.max()) if sx.size else np.zeros(ex.shape, bool)
    n = int(inside_range.sum())
    result: dict[str, Any] = {
        "n_points": n,
        "n_outside_range": int(ex.size - n),
        "rms_difference": None,
        "mean_bias": None,
        "fraction_inside_ci": None,
        "simulated_at_x": [None] * ex.size,
    }
    if n == 0:
        return result
    sim_at = np.interp(ex, sx, sm)
    diff = (sim_at - ev)[inside_range]
    result["rms_difference"] = float(np.sqrt(np.mean(diff**2)))
    result["mean_bias"] = float(np.mean(diff))
    result["simulated_at_x"] = [float(v) if inside else None for v, inside in zip(sim_at, inside_range)]
    ci_at = None
    if sc is not None and not np.isnan(sc[order]).all():
        sc = sc[order]
        valid_ci = ~np.isnan(sc)
        ci_at = np.interp(ex, sx[valid_ci], sc[valid_ci])[inside_range]
    elif has_interval:
        ci_at = np.zeros(n)
    if ci_at is not None:
        m = sim_at[inside_range]
        overlap = (m - ci_at <= hi[inside_range]) & (m + ci_at >= lo[inside_range])
        result["fraction_inside_ci"] = float(np.mean(overlap))
    return result


def experiment_block(exp: ExperimentData, sim_x: ArrayLike, sim_mean: ArrayLike, sim_ci95: ArrayLike | None,
                     comparable: bool = True) -> dict[str, Any]:
    """The results.json "experiment" block of a quantity.

    The agreement metrics are there only for a run of a tier comparable with the
    experiment; a pipeline-check run (smoke, nightly) names the data file and its points
    but carries no rms_difference, mean_bias, fraction_inside_ci or simulated_at_x.
    """
    block: dict[str, Any] = {
        "file": exp.file,
        "columns": [exp.x_column, exp.value_column, *exp.interval_columns],
        "x": exp.x.tolist(),
        "value": exp.value.tolist(),
    }
    if exp.value_unit is not None:
        block.update(unit=exp.value_unit, unit_in_file=exp.value_unit_in_file)
    if exp.interval is not None and exp.lower is not None and exp.upper is not None:
        block.update(interval=exp.interval, lower=exp.lower.tolist(), upper=exp.upper.tolist())
    block["comparable_with_experiment"] = comparable
    if comparable:
        block.update(agreement_metrics(sim_x, sim_mean, sim_ci95, exp.x, exp.value, exp.lower, exp.upper))
    else:
        block["n_points"] = int(exp.x.size)
    return block


AGREEMENT_METRICS: tuple[str, ...] = ("rms_difference", "mean_bias", "fraction_inside_ci", "simulated_at_x")
