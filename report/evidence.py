"""The committed validation evidence: what the report shows before this campaign's results.

``cases/baselines/validation/`` (cases/baselines/README.md) holds the results.json of
the validation runs that were compared with an experiment (a campaign results.json,
contracts/RESULTS.md), the ``command`` file that says how, when and at which commit
they were made, the figures made from them (``<case>_*.png``), and per case a folder
(``patil/``) with results of its own (``results.json`` beside its ``command``), a cost
prediction (``cost_prediction.json``, the rows of ``harness cases --json``) and, once
the run finished, the measured cost (``cost_measured.json``), and a second code's
comparison with the same experiment (``second_code.json``, written by ``python -m
postproc.second_code``: both codes' agreement figures on a common range, and the second
code's profiles, which the report draws as a simulation, never as data), and a parameter
study with its V&V 20 budget (``study/``, report/study_evidence.py). The report reads these
files only; every figure it shows says which file it came from.
"""

from __future__ import annotations

import math
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from report.evidence_files import SECOND_CODE, EvidenceFigure, Provenance, read_json, relative_path, read_provenance
from report.paths import REPO_ROOT, data_dir

if TYPE_CHECKING:
    from report.study_evidence import StudyEvidence

EVIDENCE_DIR = REPO_ROOT / "cases" / "baselines" / "validation"
COST_PREDICTION = "cost_prediction.json"
COST_MEASURED = "cost_measured.json"
PHASES = ("dem", "gas", "coupling")
NO_DATA = "no experimental data in the data directory"
NEVER_RUN = "never run as the experiment"

def _finite(values: Any) -> list[float]:
    if values is None:
        return []
    if isinstance(values, (int, float)):
        values = [values]
    return [float(v) for v in values if isinstance(v, (int, float)) and math.isfinite(float(v))]


def _span(values: list[float], fmt: str) -> str:
    lo, hi = min(values), max(values)
    return format(lo, fmt) if format(lo, fmt) == format(hi, fmt) else f"{format(lo, fmt)}–{format(hi, fmt)}"


@dataclass(frozen=True)
class Agreement:
    """One quantity of a committed run against its experimental file."""

    run_id: str
    name: str
    quantity: str
    unit: str
    file: str
    n_points: int | None
    rms: float | None
    bias: float | None
    inside: float | None  # share of the experimental points inside the simulated CI


def _agreements(run: dict[str, Any]) -> list[Agreement]:
    out = []
    for q in run.get("quantities") or []:
        exp = q.get("experiment") or {}
        if not exp or exp.get("comparable_with_experiment") is False or exp.get("rms_difference") is None:
            continue
        out.append(Agreement(str(run.get("run_id")), str(q.get("name")), str(q.get("quantity") or q.get("name")),
                             str(q.get("unit") or ""), str(exp.get("file") or "experiment"), exp.get("n_points"),
                             exp.get("rms_difference"), exp.get("mean_bias"), exp.get("fraction_inside_ci")))
    return out


def headline_text(agreements: list[Agreement]) -> str:
    """Per quantity: the range of RMS differences and of the shares inside the CI."""
    parts = []
    for quantity in dict.fromkeys(a.quantity for a in agreements):
        rows = [a for a in agreements if a.quantity == quantity]
        rms = _finite([a.rms for a in rows])
        inside = _finite([a.inside for a in rows])
        unit = rows[0].unit if rows[0].unit not in ("", "-") else ""
        text = f"{quantity.replace('_', ' ')}: RMS difference {_span(rms, '.3g')}{' ' + unit if unit else ''}" if rms else quantity
        if inside:
            text += f", {_span([100 * v for v in inside], '.0f')} % of points inside the 95 % CI"
        parts.append(f"{text} ({len(rows)} profile{'s' if len(rows) != 1 else ''})" if rows[0].unit != "K"
                     else f"{text} ({len(rows)} curve{'s' if len(rows) != 1 else ''})")
    return "; ".join(parts)


@dataclass
class Prediction:
    """A committed blind prediction (Patil): curves with their CI band, no experiment yet."""

    runs: list[dict[str, Any]]  # the committed per-run results of the case
    provenance: Provenance
    figures: list[EvidenceFigure] = field(default_factory=list)
    comparison: list[str] = field(default_factory=list)  # one sentence per run ("" when no data)
    has_data: bool = False
    opening: str = ""  # the first words of the comparison section
    energy_rows: list[list[str]] = field(default_factory=list)


@dataclass
class CostRow:
    run_id: str
    np: int | None
    predicted: dict[str, float | None]  # dem, gas, coupling, startup (core-s)
    predicted_core_s: float | None
    predicted_wall_s: float | None
    measured: dict[str, Any] | None  # the row of cost_measured.json, None before the run finished


@dataclass
class CostEvidence:
    case: str
    prediction_file: str
    measured_file: str  # "" when not committed
    provenance: Provenance
    rows: list[CostRow]

    def table(self) -> Any:
        """Per run three rows: predicted, measured (or "run not finished"), measured / predicted;
        columns the phases (core-seconds), the total and the wall time."""
        from report.tables import Table

        t = Table(["run", "ranks", "", "DEM core-s", "gas core-s", "coupling core-s", "start-up core-s",
                   "total core-s", "wall s"])
        for r in self.rows:
            m = r.measured
            pred = [r.predicted.get(p) for p in (*PHASES, "startup")] + [r.predicted_core_s, r.predicted_wall_s]
            t.add([r.run_id, str(r.np), "predicted", *(_num(v) for v in pred)])
            if not m:
                t.add(["", "", "measured", "run not finished", "", "", "", "", ""])
                continue
            phases = m.get("core_s_by_phase") or {}
            meas = [phases.get(p) for p in PHASES] + [None, m.get("core_s"), m.get("wall_s")]
            ratios = [mv / pv if isinstance(mv, (int, float)) and isinstance(pv, (int, float)) and pv else None
                      for mv, pv in zip(meas, pred)]
            segments = m.get("segments")
            t.add(["", "" if m.get("np") in (None, r.np) else f"{m.get('np')} (measured)",
                   f"measured ({segments} segment{'s' if segments != 1 else ''})" if segments is not None else "measured",
                   *(_num(v) if i != 3 else "in the phases" for i, v in enumerate(meas))])
            outside = any(x is not None and abs(x - 1) > 0.25 for x in ratios)
            t.add(["", "", "measured / predicted", *("–" if x is None else f"{x:.2f}" for x in ratios)],
                  "fail" if outside else "pass")
        return t


@dataclass(frozen=True)
class CodeComparison:
    """One profile: this project and the second code against the same experimental points
    on the common range (a row of second_code.json)."""

    run_id: str
    name: str
    unit: str
    experiment_file: str
    n_points: int
    this: dict[str, Any]  # rms_difference, mean_bias, fraction_inside_ci, n_points
    second: dict[str, Any]  # the same, and code, label, file, x, value
    rms_between_codes: float | None


@dataclass
class SecondCodeEvidence:
    label: str  # "sediFoam (CFD-DEM, second code)"
    range_m: tuple[float, float]
    provenance: Provenance
    rows: list[CodeComparison]
    figures: list[EvidenceFigure] = field(default_factory=list)

    @property
    def range_text(self) -> str:
        return f"{1e3 * self.range_m[0]:g}–{1e3 * self.range_m[1]:g} mm"

    def table(self) -> Any:
        """Per profile: the experimental points on the range, each code's RMS difference and
        bias (and this project's share of points inside its CI; the second code gives no CI),
        and the RMS difference of the codes from each other at those points."""
        from report.tables import Table

        code = self.label.split(" (")[0]
        t = Table(["run", "profile", "points on the range", "this project: RMS diff.", "bias", "inside the CI",
                   f"{code} (second code): RMS diff.", "bias", "the codes apart (RMS)"],
                  caption=f"Both codes against the experiment on {self.range_text} (postproc/agreement.py's figures); "
                          f"bias = code − experiment")
        for r in self.rows:
            unit = "" if r.unit in ("", "-") else f" {r.unit}"
            t.add([r.run_id, r.name, str(r.n_points), _fixed(r.this.get("rms_difference")) + unit,
                   _fixed(r.this.get("mean_bias"), True), _share(r.this.get("fraction_inside_ci")),
                   _fixed(r.second.get("rms_difference")) + unit, _fixed(r.second.get("mean_bias"), True),
                   _fixed(r.rms_between_codes) + unit])
        return t


def _fixed(v: Any, signed: bool = False) -> str:
    """Three decimals, as the issue's and the README's tables give them."""
    if not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        return "–"
    return f"{float(v):+.3f}" if signed else f"{float(v):.3f}"


def _share(v: Any) -> str:
    return "– (no CI)" if not isinstance(v, (int, float)) else f"{100 * float(v):.0f} %"


def _second_code(case: str, folder: Path, runs: list[dict[str, Any]], runs_provenance: Provenance,
                 out_dir: Path) -> SecondCodeEvidence | None:
    """``<evidence>/<case>/second_code.json`` with the committed profiles it compares, drawn
    one figure per run; None when the case has none."""
    data = read_json(folder / SECOND_CODE)
    if not isinstance(data, dict) or not data.get("comparisons"):
        return None
    from report.evidence_figures import code_comparison_figure  # matplotlib only when there is one

    prov = read_provenance(folder / SECOND_CODE)
    rows_json = [r for r in data["comparisons"] if isinstance(r, dict) and r.get("case", case) == case]
    label = str(rows_json[0]["second_code"].get("label") or rows_json[0]["second_code"].get("code"))
    lo, hi = (data.get("range_m") or rows_json[0].get("range_m"))
    ev = SecondCodeEvidence(label, (float(lo), float(hi)), prov, [
        CodeComparison(str(r.get("run_id")), str(r.get("name")), str(r.get("unit") or ""),
                       str(r.get("experiment_file")), int(r.get("n_points_in_range") or 0), r.get("this_code") or {},
                       r.get("second_code") or {}, r.get("rms_between_codes")) for r in rows_json])
    by_run = {str(r.get("run_id")): r for r in runs}
    for run_id in dict.fromkeys(str(r.get("run_id")) for r in rows_json):
        run = by_run.get(run_id)
        if run is None:
            continue
        panels = [(q, r) for r in rows_json if str(r.get("run_id")) == run_id
                  if (q := _quantity(run, str(r.get("name")))) is not None]
        if panels:
            file, caption, _ = code_comparison_figure(case, run_id, panels, runs_provenance, prov, out_dir)
            ev.figures.append(EvidenceFigure(file, caption))
    return ev


@dataclass
class CaseEvidence:
    case: str
    runs: list[dict[str, Any]]  # committed runs of the case (results.json entries)
    provenance: Provenance | None
    agreements: list[Agreement]
    figures: list[EvidenceFigure]
    prediction: Prediction | None = None
    cost: CostEvidence | None = None
    second_code: SecondCodeEvidence | None = None
    study: StudyEvidence | None = None

    @property
    def compared(self) -> bool:
        return bool(self.agreements)

    @property
    def summary(self) -> str:
        """Page 1's line for the case."""
        if self.prediction is None and self.compared and self.provenance:
            return (f"{self.runs[0].get('tier', 'validation')} tier, {', '.join(str(r.get('run_id')) for r in self.runs)}: "
                    f"{headline_text(self.agreements)}")
        if self.prediction is not None:
            if self.prediction.has_data:  # the comparison's own figures, never "agreement" in words
                return "blind prediction compared with the experiment: " + "; ".join(self.prediction.comparison)
            return (f"blind prediction committed ({', '.join(str(r.get('run_id')) for r in self.prediction.runs)}), "
                    f"{NO_DATA}")
        line = NEVER_RUN
        if self.cost is not None:
            measured = [r for r in self.cost.rows if r.measured]
            line += (f" (full-bed cost prediction committed, {self.cost.provenance.label}; "
                     + ("run measured)" if measured else "run not finished)"))
        return line


def _results_files(root: Path) -> list[Path]:
    return [p for p in [root / "results.json", *sorted(root.glob("*/results.json"))] if p.is_file()]


def _copy_figures(folder: Path, case: str, out_dir: Path, provenance: Provenance) -> list[EvidenceFigure]:
    figures = []
    for png in sorted(folder.glob(f"{case}_*.png")):
        target = out_dir / "figures" / "evidence" / png.name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(png, target)
        what = png.stem.removeprefix(f"{case}_").replace("_", " ")
        figures.append(EvidenceFigure(f"figures/evidence/{png.name}",
                                      f"Committed validation figure {relative_path(png)} ({what}): simulation with 95 % CIs "
                                      f"against the experimental points; from {provenance.file}, {provenance.label}."))
    return figures


def _quantity(run: dict[str, Any], name: str) -> dict[str, Any] | None:
    return next((q for q in run.get("quantities") or [] if q.get("name") == name), None)


PREDICTED = "mean_particle_temperature_batch_means"
PREDICTED_FALLBACK = "mean_particle_temperature"
OUTLET = ("outlet_gas_temperature_batch_means", "outlet_gas_temperature")


def _num(v: Any) -> str:
    return "–" if not isinstance(v, (int, float)) or not math.isfinite(float(v)) else f"{float(v):,.0f}"


def _fmt(v: Any, digits: int = 4) -> str:
    return "–" if not isinstance(v, (int, float)) or not math.isfinite(float(v)) else f"{float(v):.{digits}g}"


def _prediction(case: str, runs: list[dict[str, Any]], provenance: Provenance, out_dir: Path) -> Prediction:
    from report.evidence_figures import prediction_figure  # matplotlib only when there is one

    pred = Prediction(runs, provenance)
    curves = []
    for run in runs:
        q = _quantity(run, PREDICTED) or _quantity(run, PREDICTED_FALLBACK)
        outlet = next((o for name in OUTLET if (o := _quantity(run, name)) is not None), None)
        curves.append((str(run.get("run_id")), q, outlet))
        exp = (q or {}).get("experiment") or {}
        if q is not None and exp.get("rms_difference") is not None and exp.get("comparable_with_experiment") is not False:
            pred.has_data = True
            inside = exp.get("fraction_inside_ci")
            share = "share inside the CI not defined" if inside is None else f"{100 * inside:.0f} % of points inside the 95 % CI"
            pred.comparison.append(f"{run.get('run_id')}: RMS difference {_fmt(exp.get('rms_difference'), 3)} K, {share} "
                                   f"({exp.get('n_points')} points of {exp.get('file')})")
        balance = run.get("energy_balance")
        if isinstance(balance, dict):
            pred.energy_rows.append([str(run.get("run_id")), f"{_fmt(balance.get('t_start'))}–{_fmt(balance.get('t_end'))} s",
                                     _fmt(balance.get("heat_given_by_particles")), _fmt(balance.get("heat_to_gas")),
                                     _fmt(balance.get("heat_carried_out_by_gas")), _fmt(balance.get("heat_through_walls")),
                                     _fmt(balance.get("residual"), 3),
                                     "–" if balance.get("residual_relative") is None
                                     else f"{100 * float(balance['residual_relative']):.2g} %"])
    pred.figures = [EvidenceFigure(f, c) for f, c in prediction_figure(case, curves, provenance, out_dir)]
    root = data_dir()
    present = [f"{case}/{r.get('run_id')}_temperature.csv" for r in runs
               if root is not None and (root / case / f"{r.get('run_id')}_temperature.csv").is_file()]
    if pred.has_data:
        pred.opening = "Against the experiment (the experiment block of each run's particle temperature): "
    elif present:
        pred.opening = (f"{', '.join(present)} is in the data directory, but the committed results.json was "
                        f"post-processed without it: post-process the campaign again (the command beside "
                        f"{provenance.file}) and commit the new results.json; the comparison then appears here.")
    else:
        pred.opening = (f"{NO_DATA} ({root or 'none found'}): add {case}/<run_id>_temperature.csv "
                        f"(contracts/RESULTS.md, \"Experiment block\"), post-process and commit results.json, and the "
                        f"RMS difference and the share of points inside the CI appear here. This is a prediction: "
                        f"nothing here is agreement with the experiment.")
    return pred


def _cost(case: str, folder: Path) -> CostEvidence | None:
    rows = read_json(folder / COST_PREDICTION)
    if not isinstance(rows, list):
        return None
    measured_rows = read_json(folder / COST_MEASURED) if (folder / COST_MEASURED).is_file() else None
    measured = {str(m.get("run_id")): m for m in measured_rows or [] if isinstance(m, dict)}
    out = []
    for r in rows:
        if not isinstance(r, dict) or r.get("case", case) != case:
            continue
        phases = r.get("estimated_core_s_by_phase") or {}
        out.append(CostRow(str(r.get("run_id")), r.get("np"), {k: phases.get(k) for k in (*PHASES, "startup")},
                           r.get("estimated_cost_s"), r.get("estimated_wall_s"), measured.get(str(r.get("run_id")))))
    return CostEvidence(case, relative_path(folder / COST_PREDICTION),
                        relative_path(folder / COST_MEASURED) if measured_rows is not None else "",
                        read_provenance(folder / COST_PREDICTION), out)


def load_evidence(cases: list[str], out_dir: Path, root: Path | None = None) -> dict[str, CaseEvidence]:
    """Per case of ``cases`` its committed evidence (an entry for every case)."""
    root = EVIDENCE_DIR if root is None else root
    runs: dict[str, list[dict[str, Any]]] = {}
    provenance: dict[str, Provenance] = {}
    folders: dict[str, Path] = {}
    for file in _results_files(root) if root.is_dir() else []:
        data = read_json(file)
        if not isinstance(data, dict):
            continue
        for run in data.get("runs") or []:
            case = str(run.get("case"))
            if case not in runs or folders[case] != file.parent:
                if case in runs:
                    continue  # the first file that holds the case is its evidence
                runs[case], provenance[case], folders[case] = [], read_provenance(file), file.parent
            runs[case].append(run)
    out: dict[str, CaseEvidence] = {}
    for case in cases:
        case_runs = runs.get(case, [])
        prov = provenance.get(case)
        predicted = bool(prov) and any(_quantity(r, PREDICTED) for r in case_runs)
        agreements = [] if predicted else [a for r in case_runs for a in _agreements(r)]
        figures = _copy_figures(folders[case], case, out_dir, prov) if prov and agreements else []
        ev = CaseEvidence(case, case_runs, prov, agreements, figures)
        if predicted and prov:
            ev.prediction = _prediction(case, case_runs, prov, out_dir)
        if (root / case).is_dir():
            ev.cost = _cost(case, root / case)
            if agreements:
                ev.second_code = _second_code(case, root / case, case_runs, prov, out_dir)  # type: ignore[arg-type]
                if ev.second_code is not None and ev.second_code.figures:
                    # the drawn figures hold the same committed profiles and points as the
                    # committed PNGs, and the second code: show them instead
                    ev.figures = ev.second_code.figures
                from report.study_evidence import load_study  # it imports this module's types

                ev.study = load_study(case, root / case, case_runs, out_dir)
        out[case] = ev
    return out
