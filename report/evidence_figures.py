"""Figures of the committed evidence that the report draws itself (a blind prediction)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from report.figures import EXP_STYLE, _array, _save  # noqa: E402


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
