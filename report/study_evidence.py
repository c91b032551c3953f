"""A case's committed parameter study: what each variant changed, and the V&V 20 budget (issue 19).

``cases/baselines/validation/<case>/study/`` holds the study campaign's ``results.json``
(the variants' runs, and the base's when it ran there), ``study_results.json``
(postproc/study_results.py: each variant against the base, per point, with Welch's test
and the change of every agreement figure), ``study_budget.json``
(postproc/study_budget.py: the budget per profile) and the ``command`` file that says
how, when and at which commit they were made. The report reads these files only, in
every tier's report (the evidence comes before the campaign's own results).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from report.evidence_files import SECOND_CODE, EvidenceFigure, Provenance, read_json, read_provenance
from report.tables import Table

STUDY_FOLDER = "study"
STUDY_RESULTS = "study_results.json"
STUDY_BUDGET = "study_budget.json"
DASH = "–"


def _signed(v: Any) -> str:
    return DASH if not isinstance(v, (int, float)) or not math.isfinite(float(v)) else f"{float(v):+.3f}"


def _fixed(v: Any) -> str:
    return DASH if not isinstance(v, (int, float)) or not math.isfinite(float(v)) else f"{float(v):.3f}"


def profile_label(name: str) -> str:
    """`void_fraction_y16.5` -> `ε y16.5`, `particle_vertical_velocity_y15.125` -> `v y15.125`."""
    quantity, _, elevation = name.rpartition("_y")
    short = {"void_fraction": "ε", "particle_vertical_velocity": "v"}.get(quantity, quantity.replace("_", " "))
    return f"{short} y{elevation}" if elevation else name


@dataclass
class StudyEvidence:
    case: str
    title: str
    base_id: str
    provenance: Provenance
    plan: dict[str, Any]
    variants: list[dict[str, Any]]  # study_results.json "variants"
    budget: list[dict[str, Any]]  # study_budget.json "profiles"[i]["profile"]
    problems: list[str] = field(default_factory=list)
    figures: list[EvidenceFigure] = field(default_factory=list)

    @property
    def profiles(self) -> list[str]:
        """The profiles compared with the experiment, in the budget's order."""
        return [str(r["quantity"]) for r in self.budget]

    @property
    def finished(self) -> list[str]:
        return [str(v["variant"]) for v in self.variants if v.get("state") == "finished"]

    @property
    def status_text(self) -> str:
        left = [str(v["variant"]) for v in self.variants if v.get("state") != "finished"]
        text = f"{len(self.finished)} of {len(self.variants)} variants finished"
        return text + (f" (not yet: {', '.join(left)})" if left else "")

    def variants_table(self) -> Table:
        """Per variant: the points of the compared profiles it moved (Holm over all the
        variant's points, 5 %) and, per compared profile, the change of the RMS difference
        from the experiment."""
        t = Table(["variant", "state", "points moved (Holm 5 %)", *(f"Δ RMS diff. {profile_label(p)}"
                                                                   for p in self.profiles)],
                  caption=f"Each variant against the base {self.base_id}: points whose difference is significant "
                          f"(Welch on the batch means, Holm over the variant's points) and the change variant − base "
                          f"of the RMS difference from the experiment (negative: closer to the data)")
        for v in self.variants:
            by_name = {q.get("name"): q for q in v.get("quantities") or []}
            sig = [(by_name.get(p) or {}).get("summary") or {} for p in self.profiles]
            n_sig = sum(int(s.get("n_significant") or 0) for s in sig)
            n_tested = sum(int(s.get("n_tested") or 0) for s in sig)
            changes = [_signed(((by_name.get(p) or {}).get("agreement_change") or {}).get("rms_difference", {})
                               .get("change")) for p in self.profiles]
            moved = f"{n_sig} of {n_tested}" if n_tested else DASH
            t.add([str(v.get("variant")), str(v.get("state") or "not run"), moved, *changes],
                  "" if v.get("state") == "finished" else "warn")
        return t

    def budget_table(self) -> Table:
        """Per profile: E and u_val (RMS over the points), the share of points the budget
        cannot explain (|E| > 2 u_val), the dominant term and the terms still missing."""
        t = Table(["profile", "points", "RMS E", "RMS u_val", "|E| > 2 u_val", "dominant term (share of u_val²)",
                   "terms missing"],
                  caption="ASME V&V 20 budget of the base profiles (E = S − D at the experiment's points; "
                          "u_val = sqrt(u_num² + u_input² + u_D²)); a missing term makes u_val a lower bound")
        for r in self.budget:
            n = int(r.get("n_points") or 0)
            share = r.get("share_unexplained")
            unexplained = f"{r.get('n_unexplained')} of {n}" + (
                f" ({100 * float(share):.0f} %)" if isinstance(share, (int, float)) else "")
            dominant = r.get("dominant_term") or DASH
            if isinstance(r.get("dominant_share"), (int, float)):
                dominant += f" ({100 * float(r['dominant_share']):.0f} %)"
            t.add([profile_label(str(r.get("quantity"))), str(n), _fixed(r.get("rms_E")), _fixed(r.get("rms_u_val")),
                   unexplained, dominant, ", ".join(r.get("missing_terms") or []) or "none"],
                  "fail" if isinstance(share, (int, float)) and share > 0.05 else "")
        return t


def load_study(case: str, folder: Path, evidence_runs: list[dict[str, Any]], out_dir: Path) -> StudyEvidence | None:
    """``<evidence>/<case>/study/`` as StudyEvidence (with its figure), or None when the case has
    none; the second code's profiles (``<evidence>/<case>/second_code.json``) are drawn beside it."""
    study_dir = folder / STUDY_FOLDER
    results = read_json(study_dir / STUDY_RESULTS)
    if not isinstance(results, dict):
        return None
    budget = read_json(study_dir / STUDY_BUDGET)
    campaign = read_json(study_dir / "results.json")
    prov = read_provenance(study_dir / STUDY_RESULTS)
    base_id = str((results.get("base") or {}).get("id"))
    problems = [str(p) for p in results.get("problems") or []]
    if not isinstance(budget, dict):
        problems.append(f"no {STUDY_BUDGET} beside {STUDY_RESULTS}: no budget")
        budget = {}
    ev = StudyEvidence(case, str(results.get("title") or results.get("study")), base_id, prov,
                       budget.get("plan") or {}, list(results.get("variants") or []),
                       [p["profile"] for p in budget.get("profiles") or [] if isinstance(p, dict)], problems)
    runs = list((campaign or {}).get("runs") or [])
    base = next((r for r in runs if r.get("run_id") == base_id), None) or next(
        (r for r in evidence_runs if r.get("run_id") == base_id), None)
    if base is None:
        ev.problems.append(f"no results of the base run {base_id} in {STUDY_FOLDER}/results.json or the evidence")
        return ev
    finished = {str(r.get("run_id")): r for r in runs if r.get("state") == "finished" and r.get("run_id") != base_id}
    second_code = read_json(folder / SECOND_CODE)
    second = {(str(r.get("run_id")), str(r.get("name"))): r
              for r in (second_code or {}).get("comparisons") or [] if isinstance(r, dict)}
    panels = []
    for name in ev.profiles:
        q = next((q for q in base.get("quantities") or [] if q.get("name") == name), None)
        if q is None:
            continue
        variants = [(vid, vq) for vid, run in finished.items()
                    if (vq := next((x for x in run.get("quantities") or [] if x.get("name") == name), None))]
        panels.append((q, variants, second.get((base_id, name))))
    if panels:
        from report.evidence_figures import study_figure  # matplotlib only when there is one

        file, caption, _ = study_figure(case, base_id, panels, prov, out_dir)
        ev.figures.append(EvidenceFigure(file, caption))
    return ev
