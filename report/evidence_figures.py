"""Figures of the committed evidence that the report draws itself (a blind prediction; a second code beside this project and the experiment)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from report.figures import EXP_STYLE, SIM_COLOUR, _array, _save  # noqa: E402


def prediction_figure(case: str, curves: list[tuple[str, dict[str, Any] | None, dict[str, Any] | None]],
                      provenance: Any, out_dir: Path) -> list[tuple[str, str]]:
    """One figure: per run the predicted particle temperature (batch means with their 95 %
    band) and the outlet gas temperature, and the experimental points where the quantity's
    experiment block holds them. Returns (file relative to the report folder, caption)."""
    drawn = [(run_id, q, outlet) for run_id, q, outlet in curves if q is not None]
    if not drawn:
        return []
    fig, ax = plt.subplots(figsize=(7.5, 3.8))
    colours = plt.get_cmap("tab10")
    with_exp = []
    for i, (run_id, q, outlet) in enumerate(drawn):
        colour = colours(i % 10)
        t, mean, ci = _array(q.get("t")), _array(q.get("mean")), _array(q.get("ci95"))
        if ci.size == 1 and mean.size > 1:
            ci = np.full_like(mean, ci[0])
        ax.plot(t, mean, color=colour, lw=1.4, marker="o", ms=2.5, label=f"prediction {run_id}: particles")
        if ci.size == mean.size and np.isfinite(ci).any():
            ax.fill_between(t, mean - ci, mean + ci, color=colour, alpha=0.25, lw=0,
                            label=f"prediction {run_id}: 95 % CI")
        if outlet is not None:
            ax.plot(_array(outlet.get("t")), _array(outlet.get("mean")), color=colour, lw=1.0, ls="--",
                    label=f"prediction {run_id}: outlet gas")
        exp = q.get("experiment") or {}
        x, v = _array(exp.get("x")), _array(exp.get("value"))
        if x.size:
            with_exp.append(str(exp.get("file")))
            ax.plot(x, v, label=f"experiment {run_id}", **{**EXP_STYLE, "mec": colour})
    ax.set_xlabel("time [s]")
    ax.set_ylabel("temperature [K]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best", ncol=2 if len(drawn) > 2 else 1)
    ax.set_title(f"{case}: prediction (committed, {provenance.label})", fontsize=10)
    fig.tight_layout()
    rel = _save(fig, out_dir, f"evidence_{case}_prediction")
    what = (f"against the experimental points ({', '.join(with_exp)})" if with_exp
            else "no experimental points: a prediction, not a comparison")
    return [(rel, f"Prediction: mean particle temperature (batch means, shaded 95 % CI) and outlet gas "
                                f"temperature (dashed) of the committed runs {', '.join(r for r, _, _ in drawn)}, "
                                f"from {provenance.file}, {provenance.label}; {what}.")]


# A second code is a simulation: a line of its own style, never the experiment's markers.
SECOND_CODE_STYLE: dict[str, Any] = {"color": "#b35806", "ls": "-.", "lw": 1.6, "zorder": 2}
RANGE_STYLE: dict[str, Any] = {"color": "0.45", "ls": ":", "lw": 0.9}


def _profile_axes(ax: Any, q: dict[str, Any]) -> None:
    """Title (quantity, elevation), axis labels and grid of a profile panel."""
    unit = q.get("unit")
    ax.set_title(f"{str(q.get('quantity')).replace('_', ' ')}, y = {1e3 * float(q.get('elevation') or 0):g} mm",
                 fontsize=8.5)
    ax.set_xlabel("x [mm]", fontsize=8)
    ax.set_ylabel(f"[{unit}]" if unit and unit != "-" else "", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)


def code_comparison_figure(case: str, run_id: str, panels: list[tuple[dict[str, Any], dict[str, Any]]],
                           provenance: Any, second_provenance: Any, out_dir: Path) -> tuple[str, str, list[Any]]:
    """One figure per run: per profile (a panel) this project's committed mean with its 95 %
    band, the experimental points, and the second code's profile as a dash-dot line, with
    the common range of the comparison marked. ``panels``: (results.json quantity, its row
    of second_code.json). Returns (file relative to the report folder, caption, the axes:
    the tests read the drawn lines' labels and styles). ``provenance``: of the committed
    runs; ``second_provenance``: of the second code's comparison file."""
    n = len(panels)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 2.7 * rows + 0.5), squeeze=False)
    label = panels[0][1]["second_code"]["label"]
    lo, hi = panels[0][1]["range_m"]
    for ax, (q, row) in zip(axes.flat, panels):
        x, mean, ci = 1e3 * _array(q.get("x")), _array(q.get("mean")), _array(q.get("ci95"))
        ax.plot(x, mean, color=SIM_COLOUR, lw=1.4, label="this project (CFD-DEM), mean")
        if ci.size == mean.size and np.isfinite(ci).any():
            ax.fill_between(x, mean - ci, mean + ci, color=SIM_COLOUR, alpha=0.22, lw=0,
                            label="this project: 95 % CI")
        second = row["second_code"]
        # on the common range only: outside it the second code's sampled profile falls
        # towards the wall value of its sampling, not the bed's (validation-data README)
        sx, sv = _array(second["x"]), _array(second["value"])
        on = (sx >= lo - 1e-9) & (sx <= hi + 1e-9)
        ax.plot(1e3 * sx[on], sv[on], label=label, **SECOND_CODE_STYLE)
        exp = q.get("experiment") or {}
        ax.plot(1e3 * _array(exp.get("x")), _array(exp.get("value")), label="experiment (MRI)", **EXP_STYLE)
        for edge in (lo, hi):
            ax.axvline(1e3 * edge, **RANGE_STYLE)
        _profile_axes(ax, q)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], **RANGE_STYLE))
    labels.append(f"common range {1e3 * lo:g}–{1e3 * hi:g} mm")
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7.5, frameon=False)
    fig.suptitle(f"{case} {run_id}: this project and a second code against the experiment", fontsize=10)
    fig.tight_layout(rect=(0, 0.1 if rows == 1 else 0.06, 1, 0.95))
    drawn_axes = list(axes.flat)[:n]
    rel = _save(fig, out_dir, f"evidence_{case}_{run_id}_second_code")
    caption = (f"{case} {run_id}: the committed validation profiles of this project (line, shaded 95 % CI; "
               f"{provenance.file}, {provenance.label}), the profiles of a second simulation, {label} (dash-dot "
               f"line, drawn on the common range only: another code's results, not data; "
               f"{_files_glob(sorted({r['second_code']['file'] for _, r in panels}))} via {second_provenance.file}, "
               f"{second_provenance.label}), "
               f"and the experimental points (circles). Dotted: the common range {1e3 * lo:g}–{1e3 * hi:g} mm of "
               f"the agreement figures.")
    return rel, caption, drawn_axes


def _files_glob(files: list[str]) -> str:
    """``muller/sediFoam/U0.9_*.csv`` for files of one folder and run, else the list."""
    import os.path

    prefix = os.path.commonprefix(files)
    if len(files) > 1 and "/" in prefix and prefix.endswith("_"):
        return f"{prefix}*.csv ({len(files)} files)"
    return ", ".join(files)


# The variants of a study: thin lines of their own colours, under the base's band.
VARIANT_COLOURS = ("#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22")


def study_figure(case: str, base_id: str, panels: list[tuple[dict[str, Any], list[tuple[str, dict[str, Any]]],
                                                             dict[str, Any] | None]],
                 provenance: Any, out_dir: Path) -> tuple[str, str, list[Any]]:
    """One figure of a study: per profile (a panel) the base's committed mean with its 95 %
    band, each finished variant's mean (a thin line), the experimental points, and the
    second code's profile (dash-dot, on its common range) where there is one. ``panels``:
    (base quantity, [(variant id, its quantity)], the profile's row of second_code.json or
    None). Returns (file relative to the report folder, caption, the drawn axes)."""
    n = len(panels)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 2.6 * rows + 0.7), squeeze=False)
    variant_ids = list(dict.fromkeys(vid for _, variants, _ in panels for vid, _ in variants))
    colour = {vid: VARIANT_COLOURS[i % len(VARIANT_COLOURS)] for i, vid in enumerate(variant_ids)}
    second_label = None
    for ax, (q, variants, second_row) in zip(axes.flat, panels):
        x, mean, ci = 1e3 * _array(q.get("x")), _array(q.get("mean")), _array(q.get("ci95"))
        ax.plot(x, mean, color=SIM_COLOUR, lw=1.6, label=f"base {base_id}, mean", zorder=4)
        if ci.size == mean.size and np.isfinite(ci).any():
            ax.fill_between(x, mean - ci, mean + ci, color=SIM_COLOUR, alpha=0.2, lw=0, label=f"base: 95 % CI")
        for vid, vq in variants:
            ax.plot(1e3 * _array(vq.get("x")), _array(vq.get("mean")), color=colour[vid], lw=0.9, label=vid)
        if second_row is not None:
            second = second_row["second_code"]
            lo, hi = second_row["range_m"]
            sx, sv = _array(second["x"]), _array(second["value"])
            on = (sx >= lo - 1e-9) & (sx <= hi + 1e-9)
            name = str(second.get("label") or second.get("code"))
            second_label = name if "second code" in name else f"{name} (second code)"
            ax.plot(1e3 * sx[on], sv[on], label=second_label, **SECOND_CODE_STYLE)
        exp = q.get("experiment") or {}
        ax.plot(1e3 * _array(exp.get("x")), _array(exp.get("value")), label="experiment (MRI)", **EXP_STYLE)
        _profile_axes(ax, q)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    legend: dict[str, Any] = {}
    for ax in list(axes.flat)[:n]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(lab, h)
    fig.legend(list(legend.values()), list(legend), loc="lower center", ncol=4, fontsize=7, frameon=False)
    fig.suptitle(f"{case} {base_id}: the study's variants against the base, the experiment"
                 + (" and a second code" if second_label else ""), fontsize=10)
    fig.tight_layout(rect=(0, 0.14 if rows == 1 else 0.09, 1, 0.95))
    rel = _save(fig, out_dir, f"evidence_{case}_study")
    caption = (f"{case}: the base run {base_id} (line, shaded 95 % CI) and each finished variant of the study "
               f"({', '.join(variant_ids) or 'none finished yet'}; thin lines), the experimental points (circles)"
               + (f" and {second_label} (dash-dot, on its common range: another code's simulation, not data)"
                  if second_label else "")
               + f"; from {provenance.file}, {provenance.label}.")
    return rel, caption, list(axes.flat)[:n]
