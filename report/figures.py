"""Figures of the report: matplotlib (Agg), PNG files used by both the HTML and the PDF.

Simulation: mean with 95 % CI error bars (profiles, scalars) or bands (curves).
Experiment: the points of the data file named in the quantity's ``experiment``
block (contracts/RESULTS.md), read from the block, else from the data directory.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from report.campaign import Campaign, Run  # noqa: E402
from report.paths import data_dir  # noqa: E402

SIM_COLOUR = "#1f5fa8"
EXP_STYLE: dict[str, Any] = {"marker": "o", "mfc": "white", "mec": "black", "ls": "none", "ms": 5, "zorder": 3}
DPI = 110


@dataclass(frozen=True)
class Figure:
    file: str  # relative to the report folder
    caption: str
    experiment_files: tuple[str, ...] = ()  # data files whose points are drawn
    n_experiment_points: int = 0


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_")


def _array(values: Any) -> np.ndarray:
    if values is None:
        return np.array([], dtype=float)
    if isinstance(values, (int, float)):
        values = [values]
    return np.asarray([np.nan if v is None else float(v) for v in values], dtype=float)


def _words(quantity: str) -> str:
    return quantity.replace("_", " ")


def _axis_label(q: dict[str, Any]) -> str:
    unit = q.get("unit")
    label = _words(str(q.get("quantity") or q.get("name")))
    return f"{label} [{unit}]" if unit and unit != "-" else label


def experiment_points(q: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, str] | None:
    exp = q.get("experiment")
    if not exp:
        return None
    x, v = _array(exp.get("x")), _array(exp.get("value"))
    if x.size == 0 and exp.get("file") and (root := data_dir()) is not None:
        path = root / str(exp["file"])
        if path.is_file():
            with path.open() as fh:
                rows = [r for r in csv.reader(fh)][1:]
            x = np.asarray([float(r[0]) for r in rows])
            v = np.asarray([float(r[1]) for r in rows])
    if x.size == 0:
        return None
    return x, v, str(exp.get("file") or "experiment")


def _save(fig: plt.Figure, out_dir: Path, name: str) -> str:
    rel = f"figures/{_slug(name)}.png"
    (out_dir / "figures").mkdir(parents=True, exist_ok=True)
    fig.savefig(out_dir / rel, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return rel


def _grid(n: int) -> tuple[plt.Figure, list[plt.Axes]]:
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.3 * nrows), squeeze=False)
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


PIPELINE_CHECK = "pipeline check: not comparable with the experiment"


def _comparability_note(quantities: list[dict[str, Any]]) -> str:
    """Experimental points beside a pipeline-check run are context, not a comparison."""
    flags = [(q.get("experiment") or {}).get("comparable_with_experiment") for q in quantities if q.get("experiment")]
    return f"; {PIPELINE_CHECK}" if any(f is False for f in flags) else ""


def profile_figure(run: Run, quantity: str, profiles: list[dict[str, Any]], out_dir: Path) -> Figure:
    fig, axes = _grid(len(profiles))
    files: list[str] = []
    n_points = 0
    no_x: list[str] = []  # profiles without x positions (a monitor with neither x_centres nor boxes)
    for ax, q in zip(axes, profiles):
        x, mean, ci = _array(q.get("x")) * 1e3, _array(q.get("mean")), _array(q.get("ci95"))
        positioned = x.size == mean.size
        if not positioned:  # drawn against the box number, and said so (issue 22)
            no_x.append(str(q.get("name")))
            x = np.arange(1, mean.size + 1, dtype=float)
        ax.errorbar(x, mean, yerr=ci if ci.size == mean.size else None, color=SIM_COLOUR, marker="s", ms=3.5,
                    lw=1.2, capsize=2.5, label="simulation, 95% CI")
        exp = experiment_points(q) if positioned else None
        if exp:
            files.append(exp[2])
            n_points += exp[0].size
            ax.plot(exp[0] * 1e3, exp[1], label="experiment", **EXP_STYLE)
        ax.set_title(str(q.get("name")), fontsize=10)
        ax.set_xlabel("x [mm]" if positioned else "box number (no x positions)")
        ax.set_ylabel(_axis_label(q))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    fig.suptitle(f"{run.case} {run.run_id}: {_words(quantity)}", fontsize=11)
    fig.tight_layout()
    rel = _save(fig, out_dir, f"{run.case}_{run.run_id}_{quantity}")
    note = (f"against the experimental points ({', '.join(files)}){_comparability_note(profiles)}" if files
            else "simulation alone (no experimental data for these profiles)")
    if no_x:
        note += (f"; {', '.join(no_x)} drawn against the box number: its monitor in run.json has neither "
                 "x_centres nor boxes, so the profile has no x positions (not compared with the experiment)")
    return Figure(rel, f"{run.case} {run.run_id}: {_words(quantity)} profiles, mean with 95% CI error bars, {note}.",
                  tuple(files), n_points)


def curve_figure(case: str, name: str, curves: list[tuple[str, dict[str, Any]]], out_dir: Path, what: str) -> Figure:
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    colours = plt.get_cmap("tab10")
    files: list[str] = []
    n_points = 0
    any_ci = False
    for i, (label, q) in enumerate(curves):
        t, mean, ci = _array(q.get("t")), _array(q.get("mean")), _array(q.get("ci95"))
        colour = colours(i % 10)
        ax.plot(t, mean, color=colour, lw=1.4, label=label)
        if ci.size == mean.size and np.isfinite(ci).any():
            any_ci = True
            ax.fill_between(t, mean - ci, mean + ci, color=colour, alpha=0.2, lw=0)
        exp = experiment_points(q)
        if exp:
            files.append(exp[2])
            n_points += exp[0].size
            ax.plot(exp[0], exp[1], color=colour, label=f"{label} experiment", **{**EXP_STYLE, "mec": colour})
    ax.set_xlabel("time [s]")
    ax.set_ylabel(_axis_label(curves[0][1]))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best", ncol=2 if len(curves) > 4 else 1)
    ax.set_title(f"{case}: {_words(name)}", fontsize=11)
    fig.tight_layout()
    rel = _save(fig, out_dir, f"{case}_{what}_{name}")
    band = "shaded: 95% CI over replicates" if any_ci else "one replicate, no CI band"
    note = (f"against the experimental points ({', '.join(files)}){_comparability_note([q for _, q in curves])}" if files
            else "simulation alone (no experimental data)")
    return Figure(rel, f"{case}: {_words(name)} over time per {what} ({band}), {note}.", tuple(files), n_points)


def scalar_figure(case: str, name: str, points: list[tuple[str, dict[str, Any]]], out_dir: Path) -> Figure:
    fig, ax = plt.subplots(figsize=(max(4.0, 1.1 * len(points) + 2), 3.6))
    labels = [label for label, _ in points]
    mean = np.asarray([_array(q.get("mean"))[0] if _array(q.get("mean")).size else np.nan for _, q in points])
    ci = np.asarray([_array(q.get("ci95"))[0] if _array(q.get("ci95")).size else np.nan for _, q in points])
    pos = np.arange(len(points))
    ax.errorbar(pos, mean, yerr=np.where(np.isfinite(ci), ci, 0.0), color=SIM_COLOUR, marker="s", ls="none",
                capsize=4, label="simulation, 95% CI")
    ax.set_xticks(pos, labels, rotation=20 if len(points) > 3 else 0)
    ax.set_ylabel(_axis_label(points[0][1]))
    ax.grid(alpha=0.3, axis="y")
    ax.set_title(f"{case}: {_words(name)}", fontsize=11)
    ax.legend(fontsize=8)
    fig.tight_layout()
    rel = _save(fig, out_dir, f"{case}_scalar_{name}")
    return Figure(rel, f"{case}: {_words(name)} per run, mean with 95% CI error bars (simulation alone).")


def flat_within_ci(q: dict[str, Any]) -> bool:
    """A profile that one constant fits inside every point's 95 % CI (no CI: not flat)."""
    mean, ci = _array(q.get("mean")), _array(q.get("ci95"))
    ok = np.isfinite(mean) & np.isfinite(ci) if ci.size == mean.size else np.zeros(mean.size, bool)
    if mean.size < 2 or not ok.all():
        return False
    return bool(np.max(mean - ci) <= np.min(mean + ci))


def _flat_note(run: Run, quantity: str, profiles: list[dict[str, Any]]) -> str:
    means = np.concatenate([_array(q.get("mean")) for q in profiles])
    unit = profiles[0].get("unit")
    unit = f" {unit}" if unit and unit != "-" else ""
    return (f"{run.run_id} {_words(quantity)} ({', '.join(str(q.get('name')) for q in profiles)}): flat within "
            f"its 95 % CI band ({np.nanmin(means):.3g}–{np.nanmax(means):.3g}{unit}): no figure.")


def case_figures(campaign: Campaign, case: str, out_dir: Path, flat_notes: list[str] | None = None) -> list[Figure]:
    """``flat_notes``: when given, a run not comparable with the experiment whose profiles of a
    quantity are all flat within their CI gets a line there instead of a figure."""
    figures: list[Figure] = []
    runs = campaign.runs_of(case)
    curves: dict[str, list[tuple[str, dict[str, Any]]]] = {}
    scalars: dict[str, list[tuple[str, dict[str, Any]]]] = {}
    for run in runs:
        by_quantity: dict[str, list[dict[str, Any]]] = {}
        for q in run.quantities:
            kind = q.get("kind")
            if kind == "profile":
                by_quantity.setdefault(str(q.get("quantity") or q.get("name")), []).append(q)
            elif kind == "curve":
                curves.setdefault(str(q.get("name")), []).append((run.run_id, q))
            elif kind == "scalar":
                scalars.setdefault(str(q.get("name")), []).append((run.run_id, q))
        comparable = (run.results or {}).get("comparable_with_experiment") is True
        for quantity, profiles in by_quantity.items():
            if flat_notes is not None and not comparable and all(flat_within_ci(q) for q in profiles):
                flat_notes.append(_flat_note(run, quantity, profiles))
                continue
            figures.append(profile_figure(run, quantity, profiles, out_dir))
    groups = campaign.replicate_groups(case)
    group_curves: dict[str, list[tuple[str, dict[str, Any]]]] = {}
    for group in groups:
        for q in group.get("quantities", []):
            if q.get("kind") == "curve":
                group_curves.setdefault(str(q.get("name")), []).append((str(group.get("group")), q))
    for name, items in group_curves.items():
        figures.append(curve_figure(case, name, items, out_dir, "replicate group"))
    for name, items in curves.items():
        if name not in group_curves:  # replicate means already show these
            figures.append(curve_figure(case, name, items, out_dir, "run"))
    for name, items in scalars.items():
        figures.append(scalar_figure(case, name, items, out_dir))
    return figures
