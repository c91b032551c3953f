"""Trend figures of the nightly history (regression chapter): PNG like the other figures.

Per case one figure, a panel per headline quantity, one series per run: the night's
value with its 95 % CI as error bars against the night (x: the nights in file order,
labelled by date). Then one figure of each run's wall time in calibration units per
night. Nights that the regression flagged carry a distinct marker and are listed in
the caption; a value a night did not record is a gap, and the caption says which.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from report.figures import Figure, _grid, _save, _words  # noqa: E402
from report.history import History, Night  # noqa: E402

FLAG_STYLE = {"marker": "X", "ms": 10, "mfc": "#c0392b", "mec": "black", "mew": 0.6, "ls": "none", "zorder": 4}


@dataclass(frozen=True)
class Series:
    label: str
    mean: np.ndarray  # one per night, NaN where not recorded
    ci95: np.ndarray
    missing: list[str]  # nights (labels) that did not record the value


def _dates(nights: list[Night]) -> list[str]:
    """Tick labels: the date, with the commit where two nights share a date."""
    counts: dict[str, int] = {}
    for n in nights:
        counts[n.date] = counts.get(n.date, 0) + 1
    return [n.label if counts[n.date] > 1 else n.date for n in nights]


def _flag_list(nights: list[Night]) -> str:
    flagged = [n.label for n in nights if n.flagged]
    return (f"flagged nights (red crosses): {', '.join(flagged)}" if flagged
            else "no night in this window was flagged")


def _missing_note(series: list[Series], what: str) -> str:
    parts = [f"{s.label} on {', '.join(s.missing)}" for s in series if s.missing]
    return f"; {what} not recorded: {'; '.join(parts)} (gaps)" if parts else ""


def _x_axis(ax: plt.Axes, labels: list[str]) -> None:
    ax.set_xticks(np.arange(len(labels)), labels, rotation=90, fontsize=6)
    ax.set_xlim(-0.7, len(labels) - 0.3)
    ax.grid(alpha=0.3)


def _draw(ax: plt.Axes, series: list[Series], flagged: np.ndarray) -> None:
    colours = plt.get_cmap("tab10")
    x = np.arange(flagged.size)
    for i, s in enumerate(series):
        colour = colours(i % 10)
        ci = np.where(np.isfinite(s.ci95), s.ci95, 0.0)
        ax.errorbar(x, s.mean, yerr=ci, color=colour, marker="o", ms=3.5, lw=1.0, capsize=2, label=s.label)
        marked = flagged & np.isfinite(s.mean)
        ax.plot(x[marked], s.mean[marked], **FLAG_STYLE)
    if flagged.any():
        ax.plot([], [], label="flagged night", **FLAG_STYLE)


def _headline_series(history: History, case: str) -> dict[str, tuple[str, str | None, list[Series]]]:
    """Per headline quantity name: its quantity (axis label), unit and one series per run of the case."""
    runs = sorted({r.run_id for n in history.nights for r in n.runs if r.case == case})
    names: list[str] = []
    units: dict[str, str | None] = {}
    labels: dict[str, str] = {}
    for n in history.nights:
        for r in n.runs:
            if r.case == case:
                for h in r.headlines:
                    if h.name not in units:
                        names.append(h.name)
                    units[h.name] = units.get(h.name) or h.unit
                    labels[h.name] = labels.get(h.name) or h.quantity or h.name
    out: dict[str, tuple[str, str | None, list[Series]]] = {}
    for name in names:
        series = []
        for run_id in runs:
            mean, ci, missing = [], [], []
            for n in history.nights:
                run = next((r for r in n.runs if r.case == case and r.run_id == run_id), None)
                h = next((h for h in run.headlines if h.name == name), None) if run else None
                mean.append(np.nan if h is None or h.mean is None else h.mean)
                ci.append(np.nan if h is None or h.ci95 is None else h.ci95)
                if h is None or h.mean is None:
                    missing.append(n.label)
            if len(missing) < len(history.nights):  # a run that never had this quantity is no series
                series.append(Series(run_id, np.asarray(mean), np.asarray(ci), missing))
        out[name] = (labels[name], units[name], series)
    return out


def headline_trend_figure(history: History, case: str, out_dir: Path) -> Figure:
    quantities = _headline_series(history, case)
    labels = _dates(history.nights)
    flagged = np.asarray([n.flagged for n in history.nights])
    fig, axes = _grid(max(len(quantities), 1))
    for ax, (name, (quantity, unit, series)) in zip(axes, quantities.items()):
        _draw(ax, series, flagged)
        _x_axis(ax, labels)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel(f"{_words(quantity)} [{unit}]" if unit and unit != "-" else _words(quantity), fontsize=8)
        ax.legend(fontsize=6, loc="best")
    fig.suptitle(f"{case}: headline quantities over the last {len(history.nights)} nights", fontsize=11)
    fig.tight_layout()
    rel = _save(fig, out_dir, f"trend_{case}_headlines")
    missing = "".join(_missing_note(ss, name) for name, (_, _, ss) in quantities.items())
    return Figure(rel, f"{case}: each run's headline quantities per night (mean with 95% CI error bars; a profile "
                       f"as the mean over its points, a curve as its last sample), {_flag_list(history.nights)}"
                       f"{missing}.")


def wall_time_trend_figure(history: History, out_dir: Path) -> Figure:
    keys = sorted({r.key for n in history.nights for r in n.runs})
    labels = _dates(history.nights)
    flagged = np.asarray([n.flagged for n in history.nights])
    series = []
    for key in keys:
        values, missing = [], []
        for n in history.nights:
            run = next((r for r in n.runs if r.key == key), None)
            value = run.calibrated_wall_time if run else None
            values.append(np.nan if value is None else value)
            if value is None:
                missing.append(n.label)
        series.append(Series(key, np.asarray(values), np.full(len(values), np.nan), missing))
    fig, ax = plt.subplots(figsize=(9.0, 4.4))
    _draw(ax, series, flagged)
    _x_axis(ax, labels)
    ax.set_ylabel("wall time / calibration [-]")
    ax.set_title(f"calibrated wall time per run over the last {len(history.nights)} nights", fontsize=11)
    ax.legend(fontsize=7, loc="best", ncol=2 if len(series) > 6 else 1)
    fig.tight_layout()
    rel = _save(fig, out_dir, "trend_calibrated_wall_time")
    return Figure(rel, "Each run's wall time in units of its machine's calibration (wall time / calibration "
                       f"seconds) per night, {_flag_list(history.nights)}{_missing_note(series, 'wall time')}.")


def trend_figures(history: History, out_dir: Path, case_order: list[str]) -> list[Figure]:
    """One headline figure per case (in `case_order`, the campaign's: Campaign.cases;
    cases only the history knows follow by name), then the wall-time figure."""
    present = {r.case for n in history.nights for r in n.runs}
    cases = [c for c in case_order if c in present] + sorted(present - set(case_order))
    figures = [headline_trend_figure(history, case, out_dir) for case in cases
               if any(r.headlines for n in history.nights for r in n.runs if r.case == case)]
    if history.nights and present:
        figures.append(wall_time_trend_figure(history, out_dir))
    return figures
