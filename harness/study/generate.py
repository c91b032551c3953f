"""A study plan -> one ordinary campaign: `<campaign>/<case>/<variant id>/` run folders.

The run folders are written by the one run-folder writer (harness/run_folder/generate.py)
from each member's spec, so a study's folder is an ordinary run folder whose run.json
also names the study, the variant and its overrides (contracts/run_manifest.py
StudyEntry). campaign.json records the study (harness/execution/campaign_manifest.py
StudyRecord) and a pending record per run, so that `harness run`, `submit` and `status`
take the campaign as it is and resume it like any other.

Everything is checked before the first file is written: the plan (plan.py), each run
folder's path and rank grid, each initial bed, and that the campaign folder is new, or
this study's and not yet run.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from contracts.names import NameError_
from harness.cost.calibration_file import CostCalibrationError, CostModelChoice, choose_cost_model
from harness.execution.campaign_manifest import (CampaignStateError, Manifest, StudyMember, StudyRecord,
                                                 load_manifest, new_manifest, update_manifest)
from harness.execution.integrity import check_campaign_state
from harness.execution.local import prepare_manifest
from harness.execution.run_state import STATE_FILE, find_run_folders, run_key
from harness.run_folder.generate import decomposition, initial_bed, run_folder_path, write_run_folder
from harness.spec.case_spec import REPO_ROOT, SpecError
from harness.study.plan import StudyPlan, relative_to_repo
from harness.study.study_file import StudyError


def study_record(plan: StudyPlan, campaign: Path) -> StudyRecord:
    def member(m: Any) -> StudyMember:
        return StudyMember(id=m.id, note=m.note, overrides=dict(m.overrides),
                           run_dirs=[f"{r.case}/{r.run_id}" for r in m.runs])

    s = plan.study
    return StudyRecord(name=s.study, title=s.title, file=relative_to_repo(plan.file), file_hash=plan.file_hash,
                       case=s.case, tier=s.tier, base_run=s.base.run, base=member(plan.base),
                       variants=[member(v) for v in plan.variants], notes=list(s.notes))


def check_study_campaign(plan: StudyPlan, campaign: Path, for_generate: bool) -> Manifest | None:
    """The campaign's manifest when ``campaign`` may hold this study's runs; StudyError
    (one line) when it holds other runs, another study, or this study from another
    version of its file, or (``for_generate``) runs that were started."""
    campaign = Path(campaign)
    if not campaign.exists():
        return None
    if not campaign.is_dir():
        raise StudyError(plan.file, "--campaign", f"{campaign} is not a folder")
    try:
        check_campaign_state(campaign)
        manifest = load_manifest(campaign)
    except CampaignStateError as exc:
        raise StudyError(plan.file, "--campaign", str(exc)) from None
    folders = find_run_folders(campaign)
    if manifest is None or manifest.study is None:
        if folders or manifest is not None:
            raise StudyError(plan.file, "--campaign",
                             f"{campaign} holds a campaign that is not a study (tier "
                             f"{manifest.tier if manifest else '?'}, {len(folders)} run folders); give a new folder")
        return None
    have = manifest.study
    if have.name != plan.study.study or have.case != plan.study.case:
        raise StudyError(plan.file, "--campaign",
                         f"{campaign} holds study {have.name!r} of {have.case}, not {plan.study.study!r}; give a new folder")
    if have.file_hash != plan.file_hash:
        raise StudyError(plan.file, "--campaign",
                         f"{campaign} was generated from another version of the study file "
                         f"({have.file_hash[:19]}..., now {plan.file_hash[:19]}...); give a new folder, "
                         "or restore the file it was generated from")
    if for_generate:
        started = [run_key(campaign, f) for f in folders if (f / STATE_FILE).exists()]
        if started:
            raise StudyError(plan.file, "--campaign",
                             f"{campaign}: {len(started)} run(s) were started (e.g. {started[0]}); "
                             "`harness study run` resumes them, generating again would discard them")
    return manifest


def generate_study(plan: StudyPlan, out: Path, np: int = 1, cost: CostModelChoice | None = None) -> list[Path]:
    """Write the study's run folders under ``out`` and its campaign.json; returns the folders.

    Raises StudyError (nothing written) for a campaign folder that is not this study's,
    a rank count with no grid for a member's mesh, a bed that cannot be seeded or an
    invalid cost calibration file."""
    out = Path(out)
    if np < 1:
        raise StudyError(plan.file, "--np", "must be at least 1")
    if cost is None:
        try:
            cost = choose_cost_model()
        except CostCalibrationError as exc:
            raise StudyError(plan.file, "cost calibration", str(exc)) from None
    check_study_campaign(plan, out, for_generate=True)
    todo = []
    for member in plan.members:  # before anything is written
        for r in member.runs:
            try:
                target = run_folder_path(out, r.case, r.run_id)
                decomposition(np, r)
                bed = initial_bed(r)
            except NameError_ as exc:
                raise StudyError(plan.file, f"variant {member.id}", str(exc)) from None
            except SpecError as exc:
                raise StudyError(plan.file, f"variant {member.id}", f"{exc.key}: {exc.reason}") from None
            except ValueError as exc:
                raise StudyError(plan.file, f"variant {member.id}", f"initial_bed: {exc}") from None
            todo.append((member, r, target, bed))
    written = [write_run_folder(target, r, plan.spec_file, np, bed, cost, plan.run_entry(member))
               for member, r, target, bed in todo]
    record = study_record(plan, out)

    def change(manifest: Manifest | None) -> Manifest:
        manifest = manifest or new_manifest(plan.study.tier, REPO_ROOT)
        manifest.study = record
        return manifest

    update_manifest(out, change)
    prepare_manifest(out, plan.study.tier, written)
    return written
