"""A gas volume-fraction profile whose monitor has neither x_centres nor boxes
("x": null in results.json) is drawn against the box number and the caption says why
(issue 22: report/figures.py profile_figure stopped with a traceback)."""

from __future__ import annotations

from pathlib import Path

from report.campaign import Run
from report.figures import profile_figure


def test_profile_without_x_is_drawn_and_explained(tmp_path: Path) -> None:
    run = Run("muller", "U0.9", None, None, None, None, {})
    profiles = [
        {"name": "eps_y16.5", "kind": "profile", "quantity": "gas_volume_fraction", "x": None,
         "mean": [0.55, 0.62, 0.58], "ci95": [0.01, 0.02, None]},
        {"name": "eps_y30", "kind": "profile", "quantity": "gas_volume_fraction", "x": [0.01, 0.02, 0.03],
         "mean": [0.7, 0.8, 0.7], "ci95": None},
    ]
    fig = profile_figure(run, "gas_volume_fraction", profiles, tmp_path)
    assert fig.file and (tmp_path / fig.file).exists() or any(tmp_path.rglob("*"))
    caption = fig.caption
    assert "eps_y16.5 drawn against the box number" in caption and "no x positions" in caption
    assert "eps_y30" not in caption.split("drawn against")[0].split(";")[-1]
