"""Finding (and, for a new campaign, generating) the run folders of a campaign."""

from __future__ import annotations

import importlib
from pathlib import Path

from harness.execution.run_state import find_run_folders, load_run_spec


class GenerateUnavailable(RuntimeError):
    """`harness.run_folder.generate.generate_campaign` (the case-spec issue) is not there yet."""


class CampaignSpecError(ValueError):
    """A case spec is invalid, so the campaign could not be generated."""


def default_campaign(tier: str) -> Path:
    return Path("campaigns") / tier


def generate_runs(tier: str, out: Path, case: str | None, np: int) -> list[Path]:
    """Write the campaign's run folders with the generator, imported only when
    needed so that running an existing campaign does not depend on it."""
    try:
        generate = importlib.import_module("harness.run_folder.generate")
        generate_campaign = generate.generate_campaign
    except (ImportError, AttributeError) as err:
        raise GenerateUnavailable(
            f"{out} has no run folders and harness.run_folder.generate.generate_campaign is not "
            f"available ({err}); generate the campaign first (harness generate --tier "
            f"{tier} --out {out}) once the case specs have landed"
        ) from None
    try:
        from harness.spec.case_spec import SpecError  # with the generator; absent without it
    except ImportError:
        SpecError = ()  # type: ignore[assignment,misc]
    try:
        written = generate_campaign(tier, out, case=case, np=np, progress=True)
    except SpecError as err:  # type: ignore[misc]
        raise CampaignSpecError(str(err)) from None
    return [Path(p) for p in written]


def campaign_runs(
    campaign: Path, tier: str, case: str | None = None, np: int = 1, generate: bool = True,
    run_id: str | None = None,
) -> list[Path]:
    """The campaign's run folders (only those of ``case`` and ``run_id`` when given),
    generating the campaign first when it has none."""
    def wanted(run_dir: Path) -> bool:
        spec = load_run_spec(run_dir)
        return (case is None or spec.case == case) and (run_id is None or spec.run_id == run_id)

    def selected() -> list[Path]:
        return [r for r in find_run_folders(campaign) if wanted(r)]

    runs = selected()
    if not runs and generate:
        generate_runs(tier, campaign, case, np)
        runs = selected()
    return runs
